// The three.js comparison page (www/compare.html, issue 13) on both backends, on two small
// cells of one size with few frames: both engines draw the same scene (their frames read back
// agree on the screen and on its reflection, and the reflection variants really reflect),
// every variant times positive, finite frames, and bad options are refused with a message,
// not an uncaught exception. Run by `make test-e2e`.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { brightness, insidePolygon, meanDiff, saveScreenshot } from './browser.js';
import { closePagesAfterEach, describeEachBackend, serveRepository } from './suite.js';
import { PNG } from 'pngjs';

const CELL = { width: 320, height: 240, vertexBudget: 10494, view: 'b' };
// Drawn first, at the same size: the pictures come from a scene built again without a resize,
// as most cells of `make bench`'s run are (three.js's camera, made anew, once kept a square
// aspect there and drew the room stretched).
const BEFORE = { ...CELL, view: 'a' };
const T = { timeout: 90_000 };
// Mean absolute RGB difference (0-255) between three.js's frame and ours, 3 px inside the
// screen's outline and inside its reflection's. Measured: 0.000 (screen) and 0.05-0.2
// (reflection: the mirror's half-float target against our direct draw, and checker-tile edges
// under nearest sampling); a mismatch of camera, colour space, lighting or video orientation
// gives tens.
const SAME_PICTURE = 2;
// Over the whole frame (measured: under 0.03); a pillar or the bench out of place costs more.
const SAME_FRAME = 1;
// The reflection drawn: on the reflection's polygon three.js's reflector frame differs from
// its frame without one by more than this (measured: about 30).
const REFLECTED = 5;
// A scene drawn, not a flat colour: the spread of brightness over the frame (0-255).
const SCENE_SPREAD = 20;

const server = serveRepository();
const keepPage = closePagesAfterEach();

function image(base64, width, height) {
  const data = Buffer.from(base64, 'base64');
  assert.equal(data.length, 4 * width * height, 'an image has width x height RGBA pixels');
  return { width, height, data };
}

function save(name, img) {
  const png = new PNG({ width: img.width, height: img.height });
  img.data.copy(png.data);
  saveScreenshot(name, PNG.sync.write(png));
}

async function openPage(browser) {
  const page = keepPage(await browser.newPage());
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${server.url}/www/compare.html`);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 30_000 });
  return { page, errors };
}

describeEachBackend('three.js comparison', (backend, browser) => {
  test('both engines draw the same scene and every variant times positive, finite frames', T, async () => {
    const { page, errors } = await openPage(browser());
    const result = await page.evaluate(
      (options) => window.runComparisonPage(options).catch((e) => ({ error: String(e?.message || e) })),
      { backend, cells: [BEFORE, CELL], frames: 10, rounds: 2, images: 1 },
    );
    assert.equal(result.error, undefined, `the comparison failed: ${result.error}`);
    assert.deepEqual(errors, []);

    // The engines the backend calls for.
    assert.equal(result.machine.ours.backend, backend === 'webgpu' ? 'WebGPU' : 'WebGL2');
    assert.equal(result.machine.three.renderer, backend === 'webgpu' ? 'WebGPURenderer' : 'WebGLRenderer');
    assert.equal(result.machine.three.backend, backend === 'webgpu' ? 'WebGPU' : 'WebGL2');

    const [, cell] = result.cells;
    const names = Object.keys(cell.variants);
    // On WebGPU also three.js with our lighting in node materials: where its time goes.
    const ourLighting = backend === 'webgpu' ? ['three none, our lighting'] : [];
    for (const required of ['three none', 'three reflector', 'none', 'stencil', 'geometric', ...ourLighting]) {
      assert.ok(names.includes(required), `variant ${required} is timed (got ${names.join(', ')})`);
    }
    for (const [name, v] of Object.entries(cell.variants)) {
      for (const ms of [v.frame_ms_median, ...v.frame_ms_round_medians]) {
        assert.ok(Number.isFinite(ms) && ms > 0, `${name}: frame time ${ms} ms is positive and finite`);
      }
      assert.equal(v.frame_ms_round_medians.length, 2, `${name} ran in both rounds`);
      assert.ok(v.frames >= 10, `${name}: ${v.frames} frames timed`);
    }
    // The same vertices, give or take the mirror planes three.js adds (4 each).
    assert.ok(Math.abs(cell.variants['three none'].vertices - cell.variants.none.vertices) <= 8, `vertex counts: three.js ${cell.variants['three none'].vertices}, ours ${cell.variants.none.vertices}`);
    for (const key of ['geometric_over_three_none', 'stencil_over_three_reflector']) {
      assert.ok(Number.isFinite(cell.ratios[key].median) && cell.ratios[key].median > 0, `${key} is a positive ratio`);
    }

    const { width, height } = CELL;
    const { corners, pairs } = result.images;
    // The lighting variant must draw our picture to be a fair account of three.js's time.
    assert.deepEqual(pairs.map((p) => p.three), ['three none', ...ourLighting, 'three reflector'], 'the pictures compared');
    assert.ok(corners.screen && corners.reflection, 'view (b) shows the screen and its reflection');
    const masks = { screen: insidePolygon(corners.screen, 3), reflection: insidePolygon(corners.reflection, 3) };
    const frames = {};
    for (const p of pairs) {
      const three = image(p.three_rgba_base64, width, height);
      const ours = image(p.ours_rgba_base64, width, height);
      save(`${backend}-compare-${p.three.replace(/ /g, '-')}.png`, three);
      save(`${backend}-compare-${p.ours}.png`, ours);
      frames[p.three] = three;
      for (const [who, img] of [['three.js', three], ['ours', ours]]) {
        const spread = brightness(img).std;
        assert.ok(spread > SCENE_SPREAD, `${who} (${p.three} / ${p.ours}) drew a scene: brightness spread ${spread.toFixed(1)}`);
      }
      for (const [name, mask] of Object.entries(masks)) {
        const diff = meanDiff(three, ours, mask);
        assert.ok(diff <= SAME_PICTURE, `${p.three} against ${p.ours} on the ${name}: mean difference ${diff.toFixed(3)} > ${SAME_PICTURE}`);
      }
      const whole = meanDiff(three, ours);
      console.log(`# ${backend}: ${p.three} against our ${p.ours}: ${whole.toFixed(3)} over the frame`);
      assert.ok(whole <= SAME_FRAME, `${p.three} against ${p.ours} over the frame: mean difference ${whole.toFixed(3)} > ${SAME_FRAME}`);
      // The page's own figure is the same measure.
      assert.ok(Math.abs(p.mean_abs_diff.frame - whole) < 1e-6, 'the page reports the frame difference computed here');
    }
    const reflected = meanDiff(frames['three none'], frames['three reflector'], masks.reflection);
    assert.ok(reflected > REFLECTED, `three.js's reflector changes the floor under the screen's reflection (mean difference ${reflected.toFixed(1)})`);
  });

  test('bad options are refused with a message naming them', T, async () => {
    const { page, errors } = await openPage(browser());
    const cases = [
      [{ backend, frames: 3 }, /frames/],
      [{ backend: 'metal' }, /backend/],
      [{ backend, cells: [{ ...CELL, view: 'c' }] }, /cells\[0\]\.view/],
      [{ backend, cells: [{ ...CELL, width: 0 }] }, /cells\[0\]\.width/],
      [{ backend, colour: 'red' }, /unknown colour/],
    ];
    for (const [options, pattern] of cases) {
      const message = await page.evaluate((o) => window.runComparisonPage(o).then(() => null, (e) => String(e?.message || e)), options);
      assert.match(message ?? 'resolved', pattern, `options ${JSON.stringify(options)}`);
      assert.match(await page.textContent('#status'), /The comparison failed/);
    }
    assert.deepEqual(errors, [], 'no uncaught exception');
  });
});
