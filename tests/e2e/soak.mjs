// The soak (issue 5): the demo plays in headless Chromium while the methods and the views
// are switched through the page's keys, and the floor's roughness through the panel's slider
// (0 and 0.3 in turn, every third switch: not a divisor of the methods' count, so that
// `geometric` is shown both rough and a mirror), on each backend in turn; wasm memory, the JS heap
// and the live GPU objects are sampled (after forced garbage collections) and must stay flat
// after a warm-up, and nothing may be logged as an error.
//
//   node tests/e2e/soak.mjs            # SOAK_SECONDS (default 600) split over the backends
//   SOAK_SECONDS=60 node tests/e2e/soak.mjs   # the one-minute version `make test` runs
//   SOAK_BACKENDS=webgl2 ...           # one backend
//
// Prints one JSON line per backend and exits non-zero when a figure leaves its tolerance.
// SOAK_OUT=path also writes the backends' reports there, as a JSON array (`make soak` writes
// docs/bench/soak.json, the table in docs/tests.md comes from it by `make docs`).

import { writeFileSync } from 'node:fs';
import { cdpEvaluate, gpuFigures, launch, openDemo } from './browser.js';
import { serve } from './server.js';

const SECONDS = Number(process.env.SOAK_SECONDS || 600);
const BACKENDS = (process.env.SOAK_BACKENDS || 'webgpu,webgl2').split(',');
const SWITCH_MS = 1500; // one method switch (and a view switch every other time) this often
// Warm-up: the first quarter (JIT feedback, allocator pools, the statistics' history filling).
const WARMUP = 0.25;
// Tolerances after warm-up: memory (wasm, the JS values on the heap, texels of live textures)
// within 5%; live GPU objects of each kind within 5% or 2 objects, whichever is more. V8's
// used heap also holds compiled code, which grows for minutes as the JIT optimises more of
// the page at a few frames a second (see heapBreakdown in browser.js): within 10%.
const MEMORY_TOLERANCE = 0.05;
const CODE_TOLERANCE = 0.1;
const OBJECT_TOLERANCE = 2;
// The panel's Roughness slider moved as a user's drag moves it (its input event), 0 to 0.3 or
// back. Through CDP with one text, as the samples are taken: Playwright's locator actions
// would inject their own script into the page at the first use, about 0.5 MB of JS values
// that would read as the page's growth.
const TOGGLE_ROUGHNESS = `(() => {
  const slider = document.getElementById('roughness');
  slider.value = Number(slider.value) > 0 ? '0' : '0.3';
  slider.dispatchEvent(new Event('input', { bubbles: true }));
  return Number(slider.value);
})()`;

if (!(SECONDS > 0)) {
  console.error(`SOAK_SECONDS=${process.env.SOAK_SECONDS} is not a positive number of seconds`);
  process.exit(2);
}

const server = await serve(new URL('../..', import.meta.url).pathname);
const failures = [];

async function soak(backend, seconds) {
  const browser = await launch(backend);
  try {
    const { page, cdp, errors } = await openDemo(browser, `${server.url}/index.html`, { width: 800, height: 600 });
    let crashed = false;
    page.on('crash', () => {
      crashed = true;
    });
    // The panel's radios, one per method or family of variants (keys 1-9 pick them).
    const choices = await page.evaluate(() => new Set(window.videoReflection.view.methodInfo.map((m) => m.variant?.family ?? m.name)).size);
    // The key of `geometric`, the method that draws a rough floor rough.
    const geometricKey = await page.evaluate(() => [...new Set(window.videoReflection.view.methodInfo.map((m) => m.variant?.family ?? m.name))].indexOf('geometric') + 1);
    const sampleMs = Math.max(2000, Math.min(15_000, (seconds * 1000) / 20));
    const samples = [];
    // Sampled with the first method (`none`) drawn: a method left frees the targets of its
    // own (the texture method's), so every sample counts the same GPU objects, and a target
    // not freed shows as growth.
    const sample = async (t) => {
      await page.keyboard.press('1');
      await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
      const figures = await gpuFigures(page, cdp);
      const s = await cdpEvaluate(cdp, '(({ framesDrawn, uploads, prefilters, method }) => ({ framesDrawn, uploads, prefilters, method }))(window.videoReflection.view.stats())');
      samples.push({ t, ...figures, ...s });
    };
    const start = Date.now();
    let switches = 0;
    let roughToggles = 0;
    let roughGeometric = 0; // switches to `geometric` on a rough floor
    let nextSample = 0;
    while (Date.now() - start < seconds * 1000 && !crashed) {
      const t = Date.now() - start;
      if (t >= nextSample) {
        await sample(t);
        nextSample += sampleMs;
      }
      // The page's own keys: 1-9 pick a method, A and B the paper's views.
      const key = (switches % Math.min(choices, 9)) + 1;
      await page.keyboard.press(String(key));
      if (switches % 2 === 1) await page.keyboard.press(switches % 4 === 1 ? 'a' : 'b');
      // The panel's Roughness slider: a rough floor (`geometric` draws it with the prefiltered
      // video chain, freed when another method is shown) and back to a mirror.
      if (switches % 3 === 2) {
        roughToggles += 1;
        await cdpEvaluate(cdp, TOGGLE_ROUGHNESS);
      }
      if (key === geometricKey && roughToggles % 2 === 1) roughGeometric += 1;
      switches += 1;
      await page.waitForTimeout(SWITCH_MS);
    }
    if (!crashed) await sample(Date.now() - start);
    const problems = crashed ? ['the page crashed'] : await errors();

    // Flat after warm-up. GPU objects: every later sample against the first one after it.
    // Memory: medians of three successive samples against the first such median (a single
    // reading of a 2-3 MB heap moves by a few percent with GC timing and JIT code).
    const after = samples.filter((s) => s.t >= WARMUP * seconds * 1000);
    const base = after[0] ?? samples[samples.length - 1];
    const median3 = (i, key) => [after[i - 2], after[i - 1], after[i]].map((s) => s[key]).sort((a, b) => a - b)[1];
    const memoryKeys = ['wasm', 'jsObjects', 'jsHeap'];
    const baseMemory = Object.fromEntries(memoryKeys.map((k) => [k, after.length >= 3 ? median3(2, k) : base[k]]));
    const deviation = {};
    const check = (name, value, baseline, allowed) => {
      const d = value - baseline;
      if (!deviation[name] || Math.abs(d) > Math.abs(deviation[name].worst)) deviation[name] = { baseline, worst: d, allowed };
      if (Math.abs(d) > allowed) problems.push(`${name}: ${value} against ${baseline} after warm-up (allowed ±${allowed})`);
    };
    for (let i = 2; i < after.length; i += 1) {
      check('wasmBytes', median3(i, 'wasm'), baseMemory.wasm, MEMORY_TOLERANCE * baseMemory.wasm);
      check('jsObjectBytes', median3(i, 'jsObjects'), baseMemory.jsObjects, MEMORY_TOLERANCE * baseMemory.jsObjects);
      check('jsHeapBytes', median3(i, 'jsHeap'), baseMemory.jsHeap, CODE_TOLERANCE * baseMemory.jsHeap);
    }
    if (after.length < 3) problems.push(`only ${after.length} samples after warm-up: run longer`);
    for (const s of after) {
      for (const kind of new Set([...Object.keys(base.gpu), ...Object.keys(s.gpu)])) {
        const [b, v] = [base.gpu[kind] ?? 0, s.gpu[kind] ?? 0];
        check(`gpu.${kind}`, v, b, kind === 'texels' ? MEMORY_TOLERANCE * b : Math.max(OBJECT_TOLERANCE, MEMORY_TOLERANCE * b));
      }
    }
    // A video frame is prefiltered at most once (a chain made again on the way back to
    // `geometric` prefilters the frame it finds).
    const [prefiltered, uploaded] = ['prefilters', 'uploads'].map((k) => samples[samples.length - 1][k] - samples[0][k]);
    if (prefiltered > uploaded + switches) problems.push(`${prefiltered} prefilters for ${uploaded} uploads and ${switches} switches`);
    if (roughGeometric > 0 && prefiltered === 0) problems.push(`geometric was shown ${roughGeometric} times on a rough floor, and prefiltered nothing`);
    // Drawing and uploading went on between every two samples.
    for (let i = 1; i < samples.length; i += 1) {
      if (samples[i].framesDrawn <= samples[i - 1].framesDrawn) problems.push(`no frame drawn between ${samples[i - 1].t} ms and ${samples[i].t} ms`);
      if (samples[i].uploads <= samples[i - 1].uploads) problems.push(`no video frame uploaded between ${samples[i - 1].t} ms and ${samples[i].t} ms`);
    }
    const last = samples[samples.length - 1];
    const first = samples[0];
    const report = {
      backend,
      seconds: Math.round((last.t - first.t) / 100) / 10,
      warmupSeconds: Math.round(WARMUP * seconds * 10) / 10,
      switches,
      roughToggles,
      roughGeometric,
      prefilters: last.prefilters - first.prefilters,
      samples: samples.length,
      framesDrawn: last.framesDrawn - first.framesDrawn,
      uploads: last.uploads - first.uploads,
      baseline: { wasmBytes: baseMemory.wasm, jsObjectBytes: baseMemory.jsObjects, jsHeapBytes: baseMemory.jsHeap, gpu: base.gpu },
      worstDeviation: Object.fromEntries(Object.entries(deviation).map(([k, v]) => [k, v.worst])),
      worstDeviationPercent: Object.fromEntries(
        Object.entries(deviation).map(([k, v]) => [k, v.baseline ? Math.round((1000 * v.worst) / v.baseline) / 10 : 0]),
      ),
      series: Object.fromEntries(['jsHeap', 'jsObjects', 'jsCode'].map((k) => [k, samples.map((s) => s[k])])),
      problems,
    };
    console.log(JSON.stringify(report));
    reports.push({ ...report, series: undefined });
    for (const p of problems) failures.push(`${backend}: ${p}`);
  } finally {
    await browser.close();
  }
}

const reports = [];
try {
  for (const backend of BACKENDS) await soak(backend, SECONDS / BACKENDS.length);
  if (process.env.SOAK_OUT) {
    const browser = await launch(BACKENDS[0]);
    const version = browser.version();
    await browser.close();
    const machine = 'the 2-core build machine: Debian 12, no GPU, headless Chromium with SwiftShader';
    writeFileSync(process.env.SOAK_OUT, `${JSON.stringify({ command: `SOAK_SECONDS=${SECONDS} node tests/e2e/soak.mjs`, machine, chromium: version, date: new Date().toISOString().slice(0, 10), reports }, null, 1)}\n`);
  }
} catch (err) {
  failures.push(`the soak could not run: ${err.stack || err}`);
} finally {
  await server.close();
}
if (failures.length) {
  console.error(`soak: FAILED\n  ${failures.join('\n  ')}`);
  process.exit(1);
}
console.log(`soak: ok (${SECONDS} s over ${BACKENDS.join(', ')})`);
