// Our renderer against three.js (issue 13), part of `make bench`'s browser half: on each
// backend (WebGPU with SwiftShader's flags; WebGL2 with WebGPU unavailable) the page
// www/compare.html times both engines on the same scene in alternating rounds (see
// www/compare.js), and captures one cell's frames from both for side-by-side pictures.
//
//   node tests/e2e/compare.mjs [--quick] [--frames N] [--rounds N] [--backends webgpu,webgl2] [--out docs/bench]
//
// --quick: one cell (800x600, 10,494 vertices, view (b)); --frames: timed frames per variant
// and cell (at least; rounded up to whole batches of 10 in every round). Writes three.json
// (every figure), three.md (the table) and three-<backend>-<pair>.png (three.js left, ours
// right) into --out, and prints a JSON summary as its last line.

import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { PNG } from 'pngjs';
import { launch } from './browser.js';
import { commandLine } from './cli.js';
import { serve } from './server.js';

const USAGE = 'usage: node tests/e2e/compare.mjs [--quick] [--frames N] [--rounds N] [--backends webgpu,webgl2] [--out DIR]';
const args = commandLine(USAGE, {
  quick: { type: 'boolean', default: false },
  frames: { type: 'string', default: '50', integer: true, min: 10 },
  rounds: { type: 'string', default: '5', integer: true, min: 1 },
  backends: { type: 'string', default: 'webgpu,webgl2' },
  out: { type: 'string', default: 'target/bench' },
});
const { quick, frames, rounds } = args;
const backends = args.backends.split(',');
if (backends.some((b) => !['webgpu', 'webgl2'].includes(b))) {
  console.error(`--backends takes webgpu and/or webgl2\n${USAGE}`);
  process.exit(2);
}
const outDir = path.resolve(args.out);

// The cell the pictures come from: view (b) shows the screen and its reflection.
const PICTURE_CELL = { width: 800, height: 600, vertexBudget: 10494, view: 'b' };
/** The pairs compare.js captures, by their three.js variant, and the file name of each picture. */
const PICTURE_NAMES = { 'three none': 'none', 'three none, our lighting': 'our-lighting-none', 'three reflector': 'reflector-stencil' };

function sideBySide(pair) {
  const { width, height } = pair;
  const gap = 8;
  const a = Buffer.from(pair.three_rgba_base64, 'base64');
  const b = Buffer.from(pair.ours_rgba_base64, 'base64');
  if (a.length !== 4 * width * height || b.length !== 4 * width * height) throw new Error(`the ${pair.three} / ${pair.ours} images are not ${width}x${height}`);
  const png = new PNG({ width: 2 * width + gap, height });
  png.data.fill(255);
  for (let y = 0; y < height; y += 1) {
    a.copy(png.data, 4 * y * png.width, 4 * y * width, 4 * (y + 1) * width);
    b.copy(png.data, 4 * (y * png.width + width + gap), 4 * y * width, 4 * (y + 1) * width);
  }
  return PNG.sync.write(png);
}

const ms = (v) => (v === undefined ? '-' : v.frame_ms_median.toFixed(2));
const ratioText = (r) => (r ? `${r.median.toFixed(2)} (${r.range[0].toFixed(2)}-${r.range[1].toFixed(2)})` : '-');

function markdown(report) {
  const lines = [
    '# Our renderer against three.js, in the same page',
    '',
    `Made by \`node tests/e2e/compare.mjs${quick ? ' --quick' : ''} --frames ${frames} --rounds ${rounds}\` ${quick ? '(a short run: one cell; `make bench` runs all twelve)' : '(make bench)'}. ${report.machine.note}; ${report.machine.browser ? `Chromium ${report.machine.browser}` : ''}; three.js r${report.machine.three_version}.`,
    '',
    'Frame times: median ms per frame (batches of 10 frames forced to finish by a one-texel readback, less an empty readback\'s cost; every engine uploads the 640x360 test pattern every frame and draws into an offscreen sRGB RGBA8 target). Engines and variants alternate in rounds, each in an order shuffled by a seeded generator, after a discarded warm-up batch.',
    'Ratios: our frame time over three.js\'s, the median of the per-round ratios, with their range over the rounds in brackets; below 1 our frame is cheaper (its throughput is 1/ratio times three.js\'s). Spread: the largest (max - min) / median of a variant\'s per-round medians in the cell.',
    'three.js runs with its defaults (frustum culling on). "three reflector" is `Reflector` at the drawing size (devicePixelRatio 1, multisample 0) on WebGL2 and `ReflectorNode` (resolutionScale 1, its default) on WebGPU; "three reflector@512" is `Reflector` with all its defaults (512x512, 4x MSAA).',
    '',
  ];
  for (const [backend, b] of Object.entries(report.backends)) {
    const variants = Object.keys(b.cells[0].variants);
    const ourLighting = b.cells[0].ratios.none_over_three_our_lighting !== undefined;
    lines.push(`## ${b.machine.ours.backend} (${backend}): ours on ${b.machine.ours.adapter || 'an adapter the browser does not name'}, three.js ${b.machine.three.renderer}`, '');
    const extra = ourLighting ? ' none / three none, our lighting |' : '';
    lines.push(`| cell | ${variants.map((v) => `${v} ms`).join(' | ')} | geometric / three none | stencil / three reflector | none / three none |${extra} spread |`);
    lines.push(`|${'---|'.repeat(variants.length + 5 + (ourLighting ? 1 : 0))}`);
    for (const c of b.cells) {
      const spread = Math.max(...Object.values(c.variants).map((v) => v.round_spread));
      lines.push(`| ${c.width}x${c.height}, ${c.vertexBudget.toLocaleString('en')}, (${c.view}) | ${variants.map((v) => ms(c.variants[v])).join(' | ')} | ${ratioText(c.ratios.geometric_over_three_none)} | ${ratioText(c.ratios.stencil_over_three_reflector)} | ${ratioText(c.ratios.none_over_three_none)} |${ourLighting ? ` ${ratioText(c.ratios.none_over_three_our_lighting)} |` : ''} ${(100 * spread).toFixed(0)}% |`);
    }
    lines.push('');
    const s = b.summary;
    if (ourLighting) {
      const share = (c) => 1 - c.variants['three none, our lighting'].frame_ms_median / c.variants['three none'].frame_ms_median;
      const shares = b.cells.map(share);
      const ratios = b.cells.map((c) => c.ratios.none_over_three_our_lighting.median);
      const range = (v, f) => `${f(Math.min(...v))}-${f(Math.max(...v))}`;
      const percent = (x) => `${(100 * x).toFixed(0)}%`;
      lines.push(`Where three.js's time goes: "three none, our lighting" is three none with node materials that compute our lighting (albedo times ambient plus (1 - ambient) max(n.l, 0), one constant light direction) in place of \`MeshLambertMaterial\` and its directional light, whose per-fragment view-space light transform and normalisation the stock material pays; the pictures below show the two identical. That shading is ${range(shares, percent)} of three.js's frame here (1 - our lighting / three none, per cell), and against three.js with our lighting our \`none\` costs ${range(ratios, (x) => x.toFixed(2))} of its frame instead of ${range(b.cells.map((c) => c.ratios.none_over_three_none.median), (x) => x.toFixed(2))}: what remains of the gap is not the lighting.`, '');
    }
    lines.push(`geometric no dearer than three.js with no reflection in ${s.geometric_beats_three_none} of ${s.cells} cells (worst ratio ${s.geometric_over_three_none_max.toFixed(2)}); stencil no dearer than three.js's reflector in ${s.stencil_beats_three_reflector} of ${s.cells} (worst ${s.stencil_over_three_reflector_max.toFixed(2)}).`, '');
    if (b.images) {
      const c = b.images.cell;
      lines.push(`Pictures, ${c.width}x${c.height}, ${c.vertexBudget.toLocaleString('en')} vertices, view (${c.view}); three.js left, ours right. Mean absolute RGB difference (0-255) over the whole frame, and over the screen and its reflection (${b.images.mask_margin_px} px inside their outlines):`, '');
      for (const p of b.images.pairs) {
        const d = p.mean_abs_diff;
        const file = `three-${backend}-${PICTURE_NAMES[p.three]}.png`;
        lines.push(`- ${p.three} against our ${p.ours}: ${d.frame.toFixed(3)} over the frame${d.screen !== undefined ? `, ${d.screen.toFixed(3)} on the screen` : ''}${d.reflection !== undefined ? `, ${d.reflection.toFixed(3)} on the reflection` : ''}: ![${p.three} | ${p.ours}](${file})`);
      }
      lines.push('');
    }
  }
  return lines.join('\n');
}

function summarise(cells) {
  const ratios = (key) => cells.map((c) => c.ratios[key]?.median).filter((r) => r !== undefined);
  const g = ratios('geometric_over_three_none');
  const s = ratios('stencil_over_three_reflector');
  return {
    cells: cells.length,
    geometric_over_three_none_max: Math.max(...g),
    geometric_beats_three_none: g.filter((r) => r <= 1).length,
    stencil_over_three_reflector_max: Math.max(...s),
    stencil_beats_three_reflector: s.filter((r) => r <= 1).length,
    round_spread_max: Math.max(...cells.flatMap((c) => Object.values(c.variants).map((v) => v.round_spread))),
  };
}

const server = await serve('.');
const report = { machine: { note: 'headless Chromium, software rendering (SwiftShader)' }, backends: {} };
const pictures = [];
try {
  for (const backend of backends) {
    const browser = await launch(backend);
    report.machine.browser = browser.version();
    try {
      const page = await browser.newPage();
      page.on('pageerror', (e) => console.error(`compare: ${backend}: page error: ${e.message}`));
      await page.goto(`${server.url}/www/compare.html`);
      await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 60000 });
      const cells = await page.evaluate(() => window.compareCells);
      const run = quick ? [PICTURE_CELL] : cells;
      const images = run.findIndex((c) => ['width', 'height', 'vertexBudget', 'view'].every((k) => c[k] === PICTURE_CELL[k]));
      console.error(`compare: ${backend}: ${run.length} cell(s), ${frames} frames, ${rounds} rounds`);
      const started = Date.now();
      const result = await page.evaluate(
        (options) => window.runComparisonPage(options).catch((e) => ({ error: String(e?.message || e) })),
        { backend, cells: run, frames, rounds, images: images >= 0 ? images : 0 },
      );
      if (result.error) throw new Error(`${backend}: the comparison failed: ${result.error}`);
      await page.close();
      for (const p of result.images?.pairs ?? []) {
        pictures.push([`three-${backend}-${PICTURE_NAMES[p.three]}.png`, sideBySide(p)]);
        delete p.three_rgba_base64;
        delete p.ours_rgba_base64;
      }
      report.machine.three_version = result.machine.three.version;
      report.backends[backend] = { ...result, summary: summarise(result.cells) };
      console.error(`compare: ${backend}: ${((Date.now() - started) / 1000).toFixed(0)} s, ${JSON.stringify(report.backends[backend].summary)}`);
    } finally {
      await browser.close();
    }
  }
} finally {
  await server.close();
}
mkdirSync(outDir, { recursive: true });
writeFileSync(path.join(outDir, 'three.json'), `${JSON.stringify(report, null, 2)}\n`);
writeFileSync(path.join(outDir, 'three.md'), `${markdown(report)}\n`);
for (const [name, png] of pictures) writeFileSync(path.join(outDir, name), png);
console.log(JSON.stringify(Object.fromEntries(Object.entries(report.backends).map(([name, b]) => [name, b.summary]))));
