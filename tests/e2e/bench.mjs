// The browser half of `make bench`: on each backend (WebGPU with SwiftShader's flags; WebGL2
// with WebGPU unavailable), the benchmark of www/benchmark.html (the same matrix and scoring
// as the native one, in wasm). The start-up is tests/e2e/startup.mjs's.
//
//   node tests/e2e/bench.mjs [--full] [--frames N] [--out docs/bench]

import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { launch } from './browser.js';
import { commandLine } from './cli.js';
import { serve } from './server.js';

const args = commandLine('usage: node tests/e2e/bench.mjs [--full] [--frames N] [--out DIR]', {
  full: { type: 'boolean', default: false },
  frames: { type: 'string', default: '100', integer: true, min: 1 },
  out: { type: 'string', default: 'target/bench' },
});
const { full, frames } = args;
const outDir = path.resolve(args.out);

const server = await serve('.');
const report = { machine: { note: 'headless Chromium, software rendering (SwiftShader)' }, backends: {} };
try {
  for (const backend of ['webgpu', 'webgl2']) {
    const browser = await launch(backend);
    report.machine.browser = browser.version();
    try {
      const page = await browser.newPage();
      page.on('pageerror', (e) => console.error(`bench: ${backend}: page error: ${e.message}`));
      await page.goto(`${server.url}/www/benchmark.html?autorun=1&quick=${full ? 0 : 1}&frames=${frames}`);
      await page.waitForFunction(() => window.benchmarkResult || window.benchmarkError, null, { polling: 1000, timeout: 0 });
      const result = await page.evaluate(() => window.benchmarkResult || { error: window.benchmarkError });
      if (result.error) throw new Error(`${backend}: the benchmark failed: ${result.error}`);
      await page.close();
      report.backends[backend] = { benchmark: result };
      console.error(`bench: ${backend}: ${JSON.stringify(result.summary)}`);
    } finally {
      await browser.close();
    }
  }
} finally {
  await server.close();
}
mkdirSync(outDir, { recursive: true });
writeFileSync(path.join(outDir, 'browser.json'), JSON.stringify(report, null, 2));
const summary = Object.fromEntries(
  Object.entries(report.backends).map(([name, b]) => [name, {
    backend: b.benchmark.machine.backend,
    geometric_over_stencil_throughput_min: b.benchmark.summary.geometric_over_stencil_throughput_min,
    geometric_over_none_frame_time_max: b.benchmark.summary.geometric_over_none_frame_time_max,
  }]),
);
console.log(JSON.stringify(summary));
