// The drawing buffer at its limits and a hidden tab, on both backends (issue 5, "canvas
// sizes", "a storm of 200 resizes", "a hidden tab"): sizes 0x0, 1x1 and over the adapter's
// limit are clamped and drawing recovers; after 200 resizes the page holds the GPU objects
// and memory it held before; a hidden tab draws and uploads nothing until it is visible.
//
// GPU objects are counted by the init script `countGpuObjects` (browser.js), GPU validation
// errors come from the device's uncapturederror events, the console and pageerror
// (`watchErrors`). Run by `make test-e2e`.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { brightness, canvasPixels, medianFigures, meanDiff, openDemo, setPageHidden, waitFrames } from './browser.js';
import { closePagesAfterEach, describeEachBackend, serveRepository } from './suite.js';

const VIEWPORT = { width: 640, height: 400 };
const T = { timeout: 180_000 };
// Thresholds. Pixels: mean absolute RGB difference (0-255) between the paused scene before
// and after the size changes; a drawn scene has a brightness spread above 20 (a flat colour
// has 0). Objects: live count per kind after the storm within 2 of before. Memory (wasm, the
// JS values on the heap, texels of live textures; each the median of 3 readings after forced
// GCs): within 5%. V8's used heap, which also holds compiled code that grows as the JIT
// optimises more of the page (see heapBreakdown in browser.js), and whose single readings
// move by about 4% (the soak's series): within 15%, which still catches a real leak.
const SAME_PICTURE = 2;
const SCENE_SPREAD = 20;
const OBJECT_TOLERANCE = 2;
const MEMORY_TOLERANCE = 0.05;
const CODE_TOLERANCE = 0.15;
const STORM = 200;

const server = serveRepository();
const keepPage = closePagesAfterEach();

async function open(browser) {
  const demo = await openDemo(browser, `${server.url}/index.html`, VIEWPORT);
  keepPage(demo.page);
  await demo.page.keyboard.press('h'); // the panel covers nothing of the canvas
  return demo;
}

async function stats(page) {
  return page.evaluate(() => {
    const { width, height, framesDrawn, uploads } = window.videoReflection.view.stats();
    return { width, height, framesDrawn, uploads };
  });
}

/** What must stay empty: errors logged or reported, and the page's own error messages. */
async function problems(page, errors) {
  const shown = await page.$$eval('#messages .message.error', (items) => items.map((i) => `message: ${i.textContent}`));
  const fatal = await page.evaluate(() => document.body.dataset.error);
  return [...(await errors()), ...shown, ...(fatal ? [`fatal: ${fatal}`] : [])];
}

async function pauseVideo(page) {
  await page.evaluate(() => document.getElementById('video').pause());
  await page.waitForTimeout(300);
  await waitFrames(page, 3);
}

describeEachBackend('canvas', (backend, browser) => {

  test('sizes 0x0, 1x1 and over the texture limit are clamped, drawing goes on and recovers', T, async () => {
    const { page, errors } = await open(browser());
    await pauseVideo(page);
    const picture = await canvasPixels(page, `${backend}-sizes-before.png`);
    const max = await page.evaluate(() => window.videoReflection.view.app.maxSize());
    assert.ok(max >= 2048, `the adapter's limit is ${max}`);
    const cases = [
      ['the canvas laid out at 0x0 (fit)', () => Object.assign(document.getElementById('scene').style, { width: '0px', height: '0px' }), [1, 1]],
      ['App.resize(0, 0)', () => window.videoReflection.view.app.resize(0, 0), [1, 1]],
      ['setSize([1, 1])', () => window.videoReflection.view.setSize([1, 1]), [1, 1]],
      ['the canvas element set to 0x0 from outside', () => Object.assign(document.getElementById('scene'), { width: 0, height: 0 }), [1, 1]],
      [`setSize([limit + 1, 3])`, (m) => window.videoReflection.view.setSize([m + 1, 3]), [max, 3]],
      [`setSize([3, 4 x limit])`, (m) => window.videoReflection.view.setSize([3, 4 * m]), [3, max]],
      [
        // A window wider than the limit in device pixels: the layout keeps the canvas
        // inside the 640 px window, so the screen's pixel ratio makes it so.
        'a 640 px wide canvas at devicePixelRatio 20 (fit)',
        () => {
          Object.defineProperty(window, 'devicePixelRatio', { configurable: true, get: () => 20 });
          Object.assign(document.getElementById('scene').style, { width: '100%', height: '4px' });
          window.videoReflection.view.setSize('fit');
        },
        [max, 80],
      ],
    ];
    for (const [what, apply, expected] of cases) {
      await page.evaluate(apply, max);
      await waitFrames(page, 3, undefined, 20_000).catch((err) => assert.fail(`${what}: drawing stopped (${err.message})`));
      const s = await stats(page);
      assert.deepEqual([s.width, s.height], expected, `${what}: the drawing buffer is clamped`);
      assert.deepEqual(await page.evaluate(() => [document.getElementById('scene').width, document.getElementById('scene').height]), expected, `${what}: the canvas element has the clamped size`);
      assert.deepEqual(await problems(page, errors), [], `${what}: no error`);
    }
    // Back to a normal size: the picture is the one from before.
    await page.evaluate(() => {
      delete window.devicePixelRatio;
      Object.assign(document.getElementById('scene').style, { width: '100%', height: '100%' });
      window.videoReflection.view.setSize('fit');
    });
    await waitFrames(page, 3);
    const s = await stats(page);
    assert.deepEqual([s.width, s.height], [VIEWPORT.width, VIEWPORT.height], 'fit: the window size again');
    const again = await canvasPixels(page, `${backend}-sizes-after.png`);
    assert.ok(brightness(again).std > SCENE_SPREAD, 'a scene is drawn, not a flat colour');
    const diff = meanDiff(picture, again);
    assert.ok(diff < SAME_PICTURE, `the same picture as before the size changes (mean difference ${diff.toFixed(2)} of 255)`);
    assert.deepEqual(await problems(page, errors), []);
  });

  test(`a storm of ${STORM} resizes: no error, GPU objects and memory as before`, T, async () => {
    const { page, cdp, errors } = await open(browser());
    // In the page, one animation frame per step: the canvas's CSS size on even steps (what a
    // window resize does; the page's 'fit' follows through a ResizeObserver), the resolution
    // setting (setSize) on odd ones; every third step a second change piles onto the same
    // frame, as a dragged window's do.
    // The methods alternate too: the texture method's targets follow the size (a scale of
    // it, or a fixed square), each replaced target destroyed. Sizes up to 480x360: a resize
    // replaces the same objects at any size, and a software rasteriser's frame costs its
    // pixels (up to 960x720, the storms took twice as long).
    const storm = (steps, seed) =>
      page.evaluate(
        async ([n, s]) => {
          const view = window.videoReflection.view;
          const methods = ['geometric', 'texture@0.5', 'geometric-occluders', 'texture@1', 'texture@256'];
          const canvas = document.getElementById('scene');
          let x = s;
          const random = (k) => {
            x = (x * 1103515245 + 12345) % 2147483648;
            return 1 + Math.floor((x / 2147483648) * k);
          };
          const frame = () => new Promise((resolve) => requestAnimationFrame(resolve));
          let changes = 0; // drawing-buffer sizes seen at frames
          let last = '';
          for (let i = 0; i < n; i += 1) {
            const [w, h] = [random(480), random(360)];
            if (i % 2 === 0) {
              if (view.size !== 'fit') view.setSize('fit');
              Object.assign(canvas.style, { width: `${w}px`, height: `${h}px` });
            } else view.setSize([w, h]);
            view.setMethod(methods[i % methods.length]);
            if (i % 3 === 2) continue;
            await frame();
            const size = `${canvas.width}x${canvas.height}`;
            if (size !== last) changes += 1;
            last = size;
          }
          Object.assign(canvas.style, { width: '100%', height: '100%' });
          view.setSize('fit');
          // Each method drawn once more at the final size, then `geometric` again: a method
          // left frees its targets, so no texture target outlives the storm.
          for (const method of methods) {
            view.setMethod(method);
            await frame();
            await frame();
          }
          view.setMethod('geometric');
          return changes;
        },
        [steps, seed],
      );
    const settle = async () => {
      await waitFrames(page, 5);
      const s = await stats(page);
      assert.deepEqual([s.width, s.height], [VIEWPORT.width, VIEWPORT.height]);
    };
    // Warm-up: first allocations (wasm heap, the allocator's pools, JIT code) are not leaks.
    await storm(50, 1);
    await settle();
    const before = await medianFigures(page, cdp);
    const started = Date.now();
    const changes = await storm(STORM, 12345);
    await settle();
    // Before any forced GC: the textures a resize replaces are destroyed at once, not left
    // to the garbage collector (on WebGPU, 200 dropped depth textures once held ~376 MB).
    const unforced = await page.evaluate(() => window.__gpuObjects());
    const textures = [before.gpu.texture ?? 0, unforced.texture ?? 0];
    assert.ok(textures[1] - textures[0] <= OBJECT_TOLERANCE, `live textures without a GC: ${textures[0]} before, ${textures[1]} after the storm`);
    // Two in three steps wait for a frame, and those nearly all change the size.
    assert.ok(changes >= STORM / 2, `the drawing buffer changed size ${changes} times`);
    const stormMs = Date.now() - started;
    const after = await medianFigures(page, cdp);
    console.log(`# ${backend}: ${STORM} resizes (${changes} sizes drawn) in ${stormMs} ms; before ${JSON.stringify(before)}; after ${JSON.stringify(after)}`);
    assert.deepEqual(await problems(page, errors), [], 'no error during the storm');
    for (const kind of new Set([...Object.keys(before.gpu), ...Object.keys(after.gpu)])) {
      if (kind === 'texels') continue;
      const [a, b] = [before.gpu[kind] ?? 0, after.gpu[kind] ?? 0];
      assert.ok(Math.abs(b - a) <= OBJECT_TOLERANCE, `live GPU ${kind} objects: ${a} before, ${b} after (tolerance ${OBJECT_TOLERANCE})`);
    }
    const within = (a, b) => b <= a * (1 + MEMORY_TOLERANCE);
    assert.ok(Math.abs(after.gpu.texels - before.gpu.texels) <= MEMORY_TOLERANCE * before.gpu.texels, `texels of live textures: ${before.gpu.texels} before, ${after.gpu.texels} after`);
    assert.ok(within(before.wasm, after.wasm), `wasm memory: ${before.wasm} bytes before, ${after.wasm} after`);
    assert.ok(within(before.jsObjects, after.jsObjects), `JS values on the heap: ${before.jsObjects} bytes before, ${after.jsObjects} after`);
    assert.ok(after.jsHeap <= before.jsHeap * (1 + CODE_TOLERANCE), `V8's used heap: ${before.jsHeap} bytes before, ${after.jsHeap} after`);
    const img = await canvasPixels(page, `${backend}-after-storm.png`);
    assert.ok(brightness(img).std > SCENE_SPREAD, 'a scene is drawn after the storm');

    // Part of it again on a rough floor: `geometric` then draws with the prefiltered video
    // chain, freed each time another method is shown and made again on the way back.
    await page.evaluate(() => window.videoReflection.view.setRoughness(0.3));
    await waitFrames(page, 2);
    const rough = await page.evaluate(() => window.videoReflection.view.stats());
    assert.ok(rough.prefilters >= 1, `the rough floor is drawn (${rough.prefilters} prefilters)`);
    await storm(STORM / 4, 777);
    await settle();
    const roughAfter = await page.evaluate(() => window.videoReflection.view.stats());
    assert.ok(roughAfter.framesDrawn > rough.framesDrawn, 'frames keep coming on the rough floor');
    assert.ok(roughAfter.prefilters > rough.prefilters, `the chain was made again on the way back to geometric (${rough.prefilters} -> ${roughAfter.prefilters} prefilters)`);
    assert.ok(roughAfter.prefilters - rough.prefilters <= roughAfter.uploads - rough.uploads + STORM / 4, 'at most one prefilter per video frame per chain made');
    assert.deepEqual(await problems(page, errors), [], 'no error during the storm on the rough floor');
    const roughImg = await canvasPixels(page, `${backend}-after-rough-storm.png`);
    assert.ok(brightness(roughImg).std > SCENE_SPREAD, 'a scene is drawn after the storm on the rough floor');
  });

  test('a hidden tab draws and uploads nothing; visible again, it resumes', T, async () => {
    const { page, errors } = await open(browser());
    await page.waitForFunction(() => window.videoReflection.view.stats().uploads >= 3, null, { timeout: 30_000 });
    await setPageHidden(page, true);
    const hidden = await stats(page);
    const t0 = await page.evaluate(() => document.getElementById('video').currentTime);
    await page.waitForTimeout(800);
    // start() while hidden only marks the loop as running.
    await page.evaluate(() => {
      window.videoReflection.view.stop();
      window.videoReflection.view.start();
    });
    await page.waitForTimeout(800);
    const later = await stats(page);
    const t1 = await page.evaluate(() => document.getElementById('video').currentTime);
    assert.ok(t1 - t0 > 0.5, `the video went on playing while hidden (${t0.toFixed(2)} s -> ${t1.toFixed(2)} s), so there were frames to upload`);
    assert.equal(later.framesDrawn, hidden.framesDrawn, 'no frame drawn while hidden');
    assert.equal(later.uploads, hidden.uploads, 'no video frame uploaded while hidden');
    await setPageHidden(page, false);
    await waitFrames(page, 5, undefined, 10_000);
    await page.waitForFunction((n) => window.videoReflection.view.stats().uploads > n, later.uploads, { timeout: 10_000 });
    const img = await canvasPixels(page, `${backend}-visible-again.png`);
    assert.ok(brightness(img).std > SCENE_SPREAD, 'a scene is drawn again');
    assert.deepEqual(await problems(page, errors), []);
  });
});
