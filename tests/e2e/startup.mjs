// Start-up, step by step: the demo page opened afresh in headless Chromium on each backend
// (WebGPU on SwiftShader; WebGL2 with WebGPU unavailable), the served (optimised) wasm, and
// where the time from navigation to the first frame on the screen went (and when the first
// frame with the video in it was drawn), from the component's startupProfile() (see StartupProfile in
// www/video-reflection.d.ts). Each page is a new browser context, so nothing is cached.
//
//   node tests/e2e/startup.mjs [--starts N] [--out docs/bench]
//
// Writes startup.json (every start) and startup.md (the medians, step by step).

import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { launch, median } from './browser.js';
import { commandLine } from './cli.js';
import { serve } from './server.js';

const args = commandLine('usage: node tests/e2e/startup.mjs [--starts N] [--out DIR]', {
  starts: { type: 'string', default: '5', integer: true, min: 1 },
  out: { type: 'string', default: 'target/bench' },
});
const { starts } = args;
const outDir = path.resolve(args.out);

// The profile's marks in the order they happen, and what the step ending at each one does.
const STEPS = [
  ['moduleRequested', 'the page and its scripts loaded, the module asked for'],
  ['buildChosen', 'the build chosen (is there a WebGPU adapter?)'],
  ['wasmFetched', 'the .wasm downloaded'],
  ['moduleReady', 'the wasm compiled and instantiated'],
  ['connected', 'GPU adapter and device'],
  ['rendererBuilt', 'the renderer: meshes, shared pipelines'],
  ['firstFrame', 'the first frame: the method shown built, its commands given'],
  ['firstFrameShown', 'the first frame drawn by the GPU and shown'],
];


async function profileOnce(browser, url) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 720 } });
  try {
    const page = await context.newPage();
    await page.goto(url);
    await page.waitForFunction(
      () => {
        const profile = window.videoReflection?.view?.startupProfile();
        return document.body.dataset.error || (profile?.firstVideoFrame != null && profile?.firstFrameShown != null);
      },
      null,
      { polling: 'raf', timeout: 120000 },
    );
    return await page.evaluate(() => ({
      error: document.body.dataset.error || null,
      backend: window.videoReflection?.view?.backend ?? null,
      profile: window.videoReflection?.view?.startupProfile() ?? null,
    }));
  } finally {
    await context.close();
  }
}

const server = await serve('.');
const report = { machine: { note: 'headless Chromium, software rendering (SwiftShader)' }, starts, backends: {} };
try {
  for (const backend of ['webgpu', 'webgl2']) {
    const browser = await launch(backend);
    report.machine.browser = browser.version();
    try {
      const runs = [];
      // One start first, not counted: the server's and the disk's caches warmed.
      for (let i = 0; i <= starts; i += 1) {
        const run = await profileOnce(browser, `${server.url}/`);
        if (run.error) throw new Error(`${backend}: the page failed: ${run.error}`);
        if (i > 0) runs.push(run);
      }
      const marks = [...STEPS.map(([mark]) => mark), 'firstVideoFrame'];
      const medians = Object.fromEntries(marks.map((mark) => [mark, median(runs.map((r) => r.profile[mark]))]));
      report.backends[backend] = { page_backend: runs[0].backend, medians, runs: runs.map((r) => r.profile) };
      console.error(`startup: ${backend} (${runs[0].backend}): first frame shown ${medians.firstFrameShown.toFixed(0)} ms, first video frame drawn ${medians.firstVideoFrame.toFixed(0)} ms`);
    } finally {
      await browser.close();
    }
  }
} finally {
  await server.close();
}

const backends = Object.keys(report.backends);
const rows = STEPS.map(([mark, what], i) => {
  const cells = backends.map((b) => {
    const m = report.backends[b].medians;
    const step = m[mark] - (i > 0 ? m[STEPS[i - 1][0]] : 0);
    return `${step.toFixed(0)} (${m[mark].toFixed(0)})`;
  });
  return `| ${what} | ${cells.join(' | ')} |`;
});
const table = [
  `Start-up of the demo page, median of ${starts} fresh starts per backend (${report.machine.browser}, ${report.machine.note}),`,
  'by `tests/e2e/startup.mjs`: each step in ms (the difference of its median from the one before), and in brackets the time since navigation.',
  '',
  `| step | ${backends.map((b) => report.backends[b].page_backend).join(' | ')} |`,
  `|---|${backends.map(() => '---:').join('|')}|`,
  ...rows,
  '',
  `The first frame with the video in it was drawn at ${backends.map((b) => `${report.backends[b].medians.firstVideoFrame.toFixed(0)} ms (${report.backends[b].page_backend})`).join(' and ')}.`,
  '',
].join('\n');
mkdirSync(outDir, { recursive: true });
writeFileSync(path.join(outDir, 'startup.json'), JSON.stringify(report, null, 2));
writeFileSync(path.join(outDir, 'startup.md'), table);
console.log(table);
