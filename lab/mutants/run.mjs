// `make mutants`: shows that the native tests catch deliberately broken methods. For each
// mutant of lab/mutants/mutants.json it replaces one piece of code (which must occur exactly
// once, so that a mutant whose code has moved fails loudly instead of testing nothing), runs
// the test binaries the file names (or the mutant's own `tests`), puts the code back, and records which tests failed.
// The tests are first run unmutated: they must pass, or no result would mean anything.
// Writes docs/mutants.json (docs/tests.md's table is generated from it by `make docs`); exits
// non-zero when a mutant survives or fails to build.
//
//   node lab/mutants/run.mjs [--only NAME[,NAME...]] [--out FILE]
//
// It edits the working tree in place and restores each file before the next mutant, also
// when interrupted; run it on a clean tree.
import { execFileSync, spawnSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';

const { values: args } = parseArgs({
  options: {
    only: { type: 'string' },
    out: { type: 'string', default: 'docs/mutants.json' },
  },
  strict: true,
});
const spec = JSON.parse(readFileSync('lab/mutants/mutants.json', 'utf8'));
const only = args.only ? new Set(args.only.split(',')) : null;
const mutants = spec.mutants.filter((m) => !only || only.has(m.name));
if (only && mutants.length !== only.size) {
  throw new Error(`unknown mutant in --only: ${[...only].filter((n) => !spec.mutants.some((m) => m.name === n))}`);
}

/** Runs the test binaries (a mutant's own, else the spec's); returns the failed tests as
 * 'binary::test' and whether it built. */
function runTests(tests = spec.tests) {
  // 'lib': the crate's own unit tests.
  const testArgs = tests.flatMap((t) => (t === 'lib' ? ['--lib'] : ['--test', t]));
  const started = Date.now();
  // One stream, in order: cargo names each test binary on stderr before its output on stdout.
  const run = spawnSync('sh', ['-c', `cargo test --no-fail-fast ${testArgs.join(' ')} 2>&1`], {
    encoding: 'utf8',
    env: { ...process.env, EXPECT_ADAPTER: process.env.EXPECT_ADAPTER ?? 'llvmpipe' },
    maxBuffer: 256 * 1024 * 1024,
  });
  const output = run.stdout;
  const failed = [];
  let binary = '?';
  for (const line of output.split('\n')) {
    const running = line.match(/Running tests\/(\w+)\.rs/);
    if (running) binary = running[1];
    if (/Running unittests src\/lib\.rs/.test(line)) binary = 'lib';
    const failure = line.match(/^---- (\S+) stdout ----$/);
    if (failure) failed.push(`${binary}::${failure[1]}`);
  }
  const built = /test result:/.test(output);
  return { failed, built, seconds: Math.round((Date.now() - started) / 1000), output };
}

let restore = null;
for (const signal of ['SIGINT', 'SIGTERM']) {
  process.on(signal, () => {
    restore?.();
    process.exit(130);
  });
}

// Every binary a chosen mutant runs.
const allTests = [...new Set(mutants.flatMap((m) => m.tests ?? spec.tests))];
console.log(`baseline: cargo test on ${allTests.join(', ')}`);
const baseline = runTests(allTests);
if (baseline.failed.length || !baseline.built) {
  console.log(baseline.output.slice(-4000));
  throw new Error(`the unmutated tests fail (${baseline.failed.join(', ') || 'build'}): fix them first`);
}

const results = [];
for (const [i, mutant] of mutants.entries()) {
  const original = readFileSync(mutant.file, 'utf8');
  const occurrences = original.split(mutant.find).length - 1;
  if (occurrences !== 1) {
    throw new Error(`mutant ${mutant.name}: its code occurs ${occurrences} times in ${mutant.file}, not once`);
  }
  restore = () => writeFileSync(mutant.file, original);
  writeFileSync(mutant.file, original.replace(mutant.find, mutant.replace));
  let run;
  try {
    console.log(`[${i + 1}/${mutants.length}] ${mutant.name}: ${mutant.what}`);
    run = runTests(mutant.tests);
  } finally {
    restore();
    restore = null;
  }
  const outcome = !run.built ? 'did not build' : run.failed.length ? 'caught' : 'survived';
  console.log(`  ${outcome}${run.failed.length ? ` by ${run.failed.join(', ')}` : ''} (${run.seconds} s)`);
  if (!run.built) console.log(run.output.slice(-3000));
  results.push({ name: mutant.name, what: mutant.what, file: mutant.file, outcome, caught_by: run.failed });
}

const commit = execFileSync('git', ['rev-parse', '--short', 'HEAD'], { encoding: 'utf8' }).trim();
const report = {
  command: 'make mutants',
  commit,
  tests: spec.tests,
  mutants: results,
};
writeFileSync(args.out, `${JSON.stringify(report, null, 2)}\n`);
console.log(`wrote ${args.out}`);
const bad = results.filter((r) => r.outcome !== 'caught');
if (bad.length) {
  console.log(`not caught: ${bad.map((r) => `${r.name} (${r.outcome})`).join(', ')}`);
  process.exit(1);
}
