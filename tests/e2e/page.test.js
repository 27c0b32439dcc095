// End-to-end tests of the demo page (index.html), the component (www/video-reflection.js)
// and www/embed.html, in Debian's Chromium driven by playwright-core, on both backends:
// WebGPU (SwiftShader) and WebGL2 (a browser without --enable-unsafe-webgpu, where
// navigator.gpu yields no adapter and the page must fall back by itself).
//
// Run by `make test-e2e` (and `make test`). Screenshots go to target/e2e/.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { readFileSync } from 'node:fs';
import { launch, launchWithout3d as chromiumWithout3d, canvasPixels, ROOT, saveScreenshot, meanDiff, brightness, insidePolygon, waitFrames } from './browser.js';
import { BACKENDS, closePagesAfterEach, describeEachBackend, serveRepository } from './suite.js';

const SAMPLE = path.join(ROOT, 'www/media/sample.webm');
// Wider than the phone breakpoint (600 px), so the panel starts open.
const VIEWPORT = { width: 640, height: 400 };
const EXPECTED = { webgpu: 'WebGPU', webgl2: 'WebGL2' };
const T = { timeout: 180_000 };

const server = serveRepository(); // the page's origin
const other = serveRepository(); // a second origin that sends no CORS headers

// --- helpers -------------------------------------------------------------------------

const keepPage = closePagesAfterEach();

async function newPage(browser, viewport = VIEWPORT) {
  return keepPage(await browser.newPage({ viewport, deviceScaleFactor: 1 }));
}

async function openPage(browser, query = '', viewport = VIEWPORT) {
  const page = await newPage(browser, viewport);
  const problems = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.problems = problems;
  await page.goto(`${server.url}/index.html${query}`);
  await page.waitForFunction(() => document.body.dataset.ready === '1' || document.body.dataset.error, null, { timeout: 90_000 });
  const error = await page.evaluate(() => document.body.dataset.error);
  assert.equal(error, undefined, `the page reported: ${error}`);
  return page;
}

async function stats(page) {
  return page.evaluate(() => {
    const s = window.videoReflection.view.stats();
    delete s.frameTimes;
    return s;
  });
}

async function messages(page) {
  return page.$$eval('#messages .message', (items) => items.map((i) => i.textContent));
}

/** Pauses the video through the panel and waits until it holds still. */
async function pauseVideo(page) {
  if ((await page.textContent('#play')).trim() === 'Pause') await page.click('#play');
  await page.waitForFunction(() => document.getElementById('video').paused);
  await page.evaluate(() => new Promise((r) => setTimeout(r, 300)));
  await waitFrames(page, 2);
}

/** Deep equality of number arrays within float32 rounding. */
function near(actual, expected, message) {
  assert.equal(actual.length, expected.length, message);
  actual.forEach((a, i) => assert.ok(Math.abs(a - expected[i]) < 1e-5, `${message}: ${actual} vs ${expected}`));
}

async function regions(page) {
  return page.evaluate(() => ({
    reflection: window.videoReflection.view.reflectionCornersPx(),
    screen: window.videoReflection.view.screenCornersPx(),
  }));
}

// --- the tests, once per backend ------------------------------------------------------

describeEachBackend('page', (backend, browser) => {

  test('the page loads and draws its first frame', T, async () => {
    const page = await openPage(browser());
    const s = await stats(page);
    assert.equal(s.backend, EXPECTED[backend], 'picked the backend by itself');
    // The renderer's build the browser can use: the WebGPU-only one where it gives a WebGPU
    // adapter, the one with WebGL2 otherwise; only that one is downloaded.
    const modules = await page.evaluate(() => performance.getEntriesByType('resource')
      .map((e) => new URL(e.name).pathname.split('/').slice(-2).join('/'))
      .filter((path) => path.endsWith('.wasm')));
    const build = backend === 'webgpu' ? 'pkg-webgpu' : 'pkg';
    assert.deepEqual(modules, [`${build}/video_reflection_bg.wasm`], `loads the ${build} build only`);
    assert.deepEqual([s.width, s.height], [VIEWPORT.width, VIEWPORT.height], 'fit window: the drawing buffer is the CSS size');
    assert.ok(s.framesDrawn >= 1);
    await waitFrames(page, 3);
    const after = await stats(page);
    assert.ok(after.uploads > s.uploads || after.uploads >= 3, `video frames are uploaded (${s.uploads} -> ${after.uploads})`);
    // The start-up's steps, each reached, in the order they happen.
    await page.waitForFunction(() => window.videoReflection.view.startupProfile().firstFrameShown !== null);
    const profile = await page.evaluate(() => window.videoReflection.view.startupProfile());
    const order = ['moduleRequested', 'buildChosen', 'moduleReady', 'connected', 'rendererBuilt', 'firstFrame', 'firstFrameShown'];
    assert.ok(profile.firstFrame <= profile.firstVideoFrame, JSON.stringify(profile));
    for (const mark of [...order, 'wasmFetched', 'firstVideoFrame']) assert.equal(typeof profile[mark], 'number', `startupProfile().${mark}: ${JSON.stringify(profile)}`);
    order.slice(1).forEach((mark, i) => assert.ok(profile[order[i]] <= profile[mark], `${order[i]} before ${mark}: ${JSON.stringify(profile)}`));
    assert.ok(profile.moduleRequested <= profile.wasmFetched && profile.wasmFetched <= profile.moduleReady, JSON.stringify(profile));
    // The first frame built the method shown only; the others are built between frames.
    await page.waitForFunction(() => window.videoReflection.view.app.methodsBuilt() === window.videoReflection.view.methods.length, null, { timeout: 60000 });
    assert.equal(await page.isHidden('#loading'), true, 'the loading indicator is gone');
    const img = await canvasPixels(page, `${backend}-first-frame.png`);
    assert.ok(brightness(img).std > 20, 'the canvas shows a scene, not a flat colour');
    assert.match(await page.textContent('#stat-backend'), new RegExp(EXPECTED[backend]));
    assert.equal(await page.textContent('#stat-vertices'), s.vertexCount.toLocaleString('en-US'));
    assert.match(await page.textContent('#stat-size'), /640 × 400/);
    assert.deepEqual(await messages(page), []);
    assert.deepEqual(page.problems, []);
    await page.close();
  });

  test('each method, chosen in the panel, changes the reflection region as expected', T, async () => {
    const page = await openPage(browser());
    await pauseVideo(page);
    const infos = await page.evaluate(() => window.videoReflection.view.methodInfo);
    const methods = infos.map((m) => m.name);
    assert.ok(methods.includes('none') && methods.includes('stencil') && methods.includes('geometric'));
    assert.ok(methods.includes('texture@1') && methods.includes('texture@0.25'));
    const { reflection, screen } = await regions(page);
    assert.ok(reflection && screen, 'the default view shows the screen and its reflection');
    const images = {};
    for (const { name, variant } of infos) {
      // A family's variants (the texture method's sizes) share one radio and a list.
      if (variant) await page.selectOption(`#method-${variant.family}-variant`, name);
      else await page.click(`#method-${name}`);
      assert.equal(await page.evaluate(() => window.videoReflection.view.method), name);
      if (variant) assert.equal(await page.isChecked(`#method-${variant.family}`), true);
      images[name] = await canvasPixels(page, `${backend}-${name}.png`);
    }
    const inReflection = insidePolygon(reflection, 4);
    const onScreen = insidePolygon(screen, 4);
    const d = (a, b, mask) => meanDiff(images[a], images[b], mask);
    for (const name of methods.filter((m) => m !== 'none')) {
      assert.ok(d('none', name, inReflection) > 8, `${name} draws a reflection where none has none (${d('none', name, inReflection).toFixed(2)})`);
      assert.ok(d('none', name, onScreen) < 1.5, `${name} leaves the screen itself alone (${d('none', name, onScreen).toFixed(2)})`);
    }
    // The stencil method also mirrors the bench and the walls into that region; the
    // geometric method only the video. They agree far more than either agrees with none.
    const sg = d('stencil', 'geometric', inReflection);
    const ng = d('none', 'geometric', inReflection);
    assert.ok(sg < 0.5 * ng, `stencil and geometric agree inside the reflected screen (${sg.toFixed(2)} vs none ${ng.toFixed(2)})`);
    // The texture method at full size draws the mirrored scene as stencil does, sampled at
    // texel centres: on both backends they differ by rounding alone.
    const st = d('stencil', 'texture@1', inReflection);
    assert.ok(st < 1, `texture@1 draws what stencil draws (mean difference ${st.toFixed(2)})`);
    // From the default view the bench's mirror image hides part of the reflected screen:
    // geometric-occluders draws it, through the target's alpha, as stencil does.
    const so = d('stencil', 'geometric-occluders', inReflection);
    assert.ok(so < 1 && so < 0.5 * sg, `geometric-occluders draws what stencil draws (mean difference ${so.toFixed(2)}, geometric ${sg.toFixed(2)})`);
    // Keys 1-9 pick the panel's radios in order; a family's key picks the variant its list
    // shows (the last chosen above).
    await page.keyboard.press('1');
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), methods[0]);
    await page.keyboard.press(String(methods.indexOf('geometric') + 1));
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), 'geometric');
    assert.equal(await page.isChecked('#method-geometric'), true);
    const textureKey = new Set(infos.slice(0, methods.indexOf('texture@1')).map((m) => m.variant?.family ?? m.name)).size + 1;
    await page.keyboard.press(String(textureKey));
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), infos.at(-1).name);
    await page.close();
  });

  test('the preset views render, and mouse and keys move the camera', T, async () => {
    const page = await openPage(browser());
    await pauseVideo(page);
    const views = await page.evaluate(() => window.videoReflection.views);
    const size = [VIEWPORT.width, VIEWPORT.height];
    const inImage = ([x, y]) => x >= 0 && y >= 0 && x <= size[0] && y <= size[1];

    await page.keyboard.press('a');
    let camera = await page.evaluate(() => window.videoReflection.view.camera);
    near(camera.eye, views.a.eye, 'view (a) eye');
    near(camera.lookAt, views.a.lookAt, 'view (a) look-at');
    let r = await regions(page);
    assert.ok(r.reflection.every(inImage), 'view (a): the whole reflection is in view');
    assert.ok(!r.screen || r.screen.every(([, y]) => y < 0), 'view (a): the screen is above the top edge');
    const aGeo = await canvasPixels(page, `${backend}-view-a-geometric.png`);
    await page.click('#method-none');
    const aNone = await canvasPixels(page, `${backend}-view-a-none.png`);
    const da = meanDiff(aGeo, aNone, insidePolygon(r.reflection, 4));
    assert.ok(da > 8, `view (a) shows the reflection (${da.toFixed(2)})`);
    await page.click('#method-geometric');

    await page.click('[data-view="b"]');
    camera = await page.evaluate(() => window.videoReflection.view.camera);
    near(camera.eye, views.b.eye, 'view (b) eye');
    r = await regions(page);
    assert.ok(r.reflection.every(inImage) && r.screen.every(inImage), 'view (b): screen and reflection in view');
    const b = await canvasPixels(page, `${backend}-view-b.png`);
    assert.ok(meanDiff(aGeo, b) > 5, 'the two views differ');
    assert.match(await page.evaluate(() => location.search), /view=b/);

    // Orbit by dragging on the canvas.
    await page.keyboard.press('h');
    await page.mouse.move(420, 200);
    await page.mouse.down();
    await page.mouse.move(480, 190, { steps: 4 });
    await page.mouse.up();
    camera = await page.evaluate(() => window.videoReflection.view.camera);
    assert.notDeepEqual(camera.eye, views.b.eye, 'dragging orbits');
    near(camera.lookAt, views.b.lookAt, 'orbiting keeps the target');
    await page.waitForFunction(() => /eye=/.test(location.search));
    // Zoom by the wheel: closer to the target.
    const dist = (c) => Math.hypot(...c.eye.map((e, i) => e - c.lookAt[i]));
    const before = dist(camera);
    await page.mouse.wheel(0, -200);
    camera = await page.evaluate(() => window.videoReflection.view.camera);
    assert.ok(dist(camera) < before, 'the wheel zooms in');
    // Pan by Shift+arrow: target moves.
    await page.keyboard.press('Shift+ArrowLeft');
    camera = await page.evaluate(() => window.videoReflection.view.camera);
    assert.notDeepEqual(camera.lookAt, views.b.lookAt, 'Shift+arrow pans');
    await waitFrames(page, 1);
    // Reset.
    await page.keyboard.press('r');
    camera = await page.evaluate(() => window.videoReflection.view.camera);
    near(camera.eye, views.b.eye, 'R resets to the preset');
    await page.keyboard.press('h');
    await page.close();
  });

  test('resolution, complexity and reflectivity from the panel', T, async () => {
    const page = await openPage(browser());
    await page.selectOption('#resolution', '800x600');
    let s = await stats(page);
    assert.deepEqual([s.width, s.height], [800, 600]);
    const box = await page.locator('#scene').boundingBox();
    assert.ok(Math.abs(box.width / box.height - 800 / 600) < 0.01, 'the canvas keeps the buffer aspect');
    assert.ok(box.width <= VIEWPORT.width + 0.5 && box.height <= VIEWPORT.height + 0.5, 'and fits the window');
    await waitFrames(page, 1);
    await page.selectOption('#resolution', 'fit');
    s = await stats(page);
    assert.deepEqual([s.width, s.height], [VIEWPORT.width, VIEWPORT.height]);

    await page.selectOption('#complexity', '100000');
    await page.waitForFunction(() => window.videoReflection.view.vertexBudget === 100000);
    await waitFrames(page, 1);
    s = await stats(page);
    assert.ok(Math.abs(s.vertexCount - 100000) / 100000 < 0.01, `about 100,000 vertices (${s.vertexCount})`);
    await page.waitForFunction(
      (n) => Number(document.getElementById('stat-vertices').textContent.replace(/,/g, '')) === n,
      s.vertexCount,
    );

    await page.locator('#reflectivity').fill('0.9');
    await page.waitForFunction(() => Math.abs(window.videoReflection.view.reflectivity - 0.9) < 1e-6);
    await page.waitForFunction(() => /refl=0\.9/.test(location.search));
    assert.deepEqual(await messages(page), []);
    await page.close();
  });

  test('roughness and Fresnel from the panel and the URL: the floor blurs, the meshes stay', T, async () => {
    const page = await openPage(browser());
    assert.equal(await page.inputValue('#roughness'), '0');
    assert.equal(await page.textContent('#roughness-value'), '0.00');
    assert.equal(await page.isChecked('#fresnel'), false);
    assert.equal(await page.inputValue('#fresnel-f0'), '0.04');
    await pauseVideo(page);
    const s0 = await stats(page);
    assert.equal(s0.method, 'geometric');
    assert.equal(s0.roughness, 0);
    assert.equal(s0.fresnelF0, null);
    assert.equal(s0.prefilters, 0, 'a mirror floor prefilters nothing');
    const { reflection, screen } = await regions(page);
    const mirror = await canvasPixels(page, `${backend}-roughness-0.png`);

    // Drag the slider's thumb: many input events, coalesced into one update per frame.
    await page.evaluate(() => {
      const view = window.videoReflection.view;
      const set = view.setRoughness.bind(view);
      window.roughnessCalls = 0;
      window.roughnessInputs = 0;
      window.framesAtDrag = view.stats().framesDrawn;
      view.setRoughness = (v) => {
        window.roughnessCalls += 1;
        set(v);
      };
      document.getElementById('roughness').addEventListener('input', () => (window.roughnessInputs += 1));
    });
    await page.locator('#roughness').scrollIntoViewIfNeeded();
    const track = await page.locator('#roughness').boundingBox();
    const y = track.y + track.height / 2;
    await page.mouse.move(track.x + 2, y);
    await page.mouse.down();
    await page.mouse.move(track.x + 0.35 * track.width, y, { steps: 12 });
    await page.mouse.up();
    await page.waitForFunction(() => Math.abs(window.videoReflection.view.roughness - Number(document.getElementById('roughness').value)) < 1e-6);
    const drag = await page.evaluate(() => ({
      calls: window.roughnessCalls,
      inputs: window.roughnessInputs,
      frames: window.videoReflection.view.stats().framesDrawn - window.framesAtDrag,
      value: Number(document.getElementById('roughness').value),
      shown: document.getElementById('roughness-value').textContent,
    }));
    assert.ok(drag.value > 0.1 && drag.value < 0.6, `the drag moved the slider to ${drag.value}`);
    assert.equal(drag.shown, drag.value.toFixed(2), 'the output shows the value to 2 decimals');
    assert.ok(drag.calls >= 1 && drag.calls <= drag.inputs, `${drag.calls} updates for ${drag.inputs} input events`);
    assert.ok(drag.calls <= drag.frames + 2, `coalesced per frame: ${drag.calls} updates over ${drag.frames} frames`);

    await page.locator('#roughness').fill('0.3');
    await page.waitForFunction(() => Math.abs(window.videoReflection.view.roughness - 0.3) < 1e-6);
    assert.equal(await page.textContent('#roughness-value'), '0.30');
    await page.waitForFunction(() => /[?&]rough=0\.3(&|$)/.test(location.search));
    await waitFrames(page, 2);
    const rough = await canvasPixels(page, `${backend}-roughness-0.3.png`);
    const s1 = await stats(page);
    assert.equal(s1.vertexCount, s0.vertexCount, 'roughness rebuilds no meshes');
    const inReflection = insidePolygon(reflection, 4);
    const floorChange = meanDiff(mirror, rough, inReflection);
    const screenChange = meanDiff(mirror, rough, insidePolygon(screen, 4));
    console.log(`# ${backend}: roughness 0.3 changes the reflection by ${floorChange.toFixed(2)}, the screen by ${screenChange.toFixed(2)} (of 255)`);
    assert.ok(floorChange > 2, `the floor's reflection blurs (mean difference ${floorChange.toFixed(2)})`);
    assert.ok(screenChange < 1.5, `the screen itself stays (mean difference ${screenChange.toFixed(2)})`);
    // Paused: the one video frame is prefiltered once, however many frames are drawn.
    assert.ok(s1.prefilters >= 1, `prefiltered once rough (${s1.prefilters})`);
    await waitFrames(page, 4);
    const paused = await stats(page);
    assert.equal(paused.prefilters - s1.prefilters, paused.uploads - s1.uploads, 'no new video frame, no new prefilter');

    // Playing: at most one prefilter per new video frame.
    await page.click('#play');
    await page.waitForFunction(() => !document.getElementById('video').paused);
    await waitFrames(page, 2);
    const p0 = await stats(page);
    await page.waitForFunction((n) => window.videoReflection.view.stats().uploads >= n + 4, p0.uploads, { timeout: 60_000 });
    await waitFrames(page, 1);
    const p1 = await stats(page);
    const [prefiltered, uploaded] = [p1.prefilters - p0.prefilters, p1.uploads - p0.uploads];
    assert.ok(prefiltered >= 1 && prefiltered <= uploaded, `${prefiltered} prefilters for ${uploaded} new video frames`);
    assert.equal(p1.vertexCount, s0.vertexCount);

    // Fresnel on with the panel's F0, then off.
    await page.check('#fresnel');
    await page.waitForFunction(() => Math.abs(window.videoReflection.view.fresnelF0 - 0.04) < 1e-6);
    await page.waitForFunction(() => /[?&]f0=0\.04(&|$)/.test(location.search));
    await page.locator('#fresnel-f0').fill('0.1');
    await page.waitForFunction(() => Math.abs(window.videoReflection.view.fresnelF0 - 0.1) < 1e-6);
    await page.uncheck('#fresnel');
    await page.waitForFunction(() => window.videoReflection.view.fresnelF0 === null);
    await page.waitForFunction(() => !/[?&]f0=/.test(location.search));
    assert.equal((await stats(page)).fresnelF0, null);
    // Another method keeps a mirror floor, and the hint says so.
    assert.equal(await page.getAttribute('#roughness-hint', 'data-inactive'), 'false');
    await page.click('#method-stencil');
    assert.equal(await page.getAttribute('#roughness-hint', 'data-inactive'), 'true');
    assert.match(await page.textContent('#roughness-hint'), /only .*rough/i);
    // The texture method draws it rough too (the registry's roughFloor).
    await page.click('#method-texture');
    assert.equal(await page.getAttribute('#roughness-hint', 'data-inactive'), 'false');
    await page.click('#method-geometric');
    assert.equal(await page.getAttribute('#roughness-hint', 'data-inactive'), 'false');
    await waitFrames(page, 2);
    assert.equal((await stats(page)).vertexCount, s0.vertexCount);
    assert.deepEqual(await messages(page), []);
    assert.deepEqual(page.problems, []);
    await page.close();

    // From the address: both set, the panel shows them.
    const linked = await openPage(browser(), '?rough=0.3&f0=0.04');
    const s2 = await stats(linked);
    assert.ok(Math.abs(s2.roughness - 0.3) < 1e-6, `rough=0.3 gives ${s2.roughness}`);
    assert.ok(Math.abs(s2.fresnelF0 - 0.04) < 1e-6, `f0=0.04 gives ${s2.fresnelF0}`);
    assert.equal(await linked.inputValue('#roughness'), '0.3');
    assert.equal(await linked.textContent('#roughness-value'), '0.30');
    assert.equal(await linked.isChecked('#fresnel'), true);
    assert.equal(await linked.inputValue('#fresnel-f0'), '0.04');
    await linked.waitForFunction(() => window.videoReflection.view.stats().prefilters >= 1, null, { timeout: 30_000 });
    assert.match(await linked.evaluate(() => location.search), /rough=0\.3&f0=0\.04/);
    assert.deepEqual(await messages(linked), []);
    await linked.close();

    // A bad value: a warning naming it and the default used.
    const bad = await openPage(browser(), '?rough=7&f0=-1');
    const text = (await messages(bad)).join(' ');
    assert.match(text, /rough=7 is outside 0\.\.1; using 0/, text);
    assert.match(text, /f0=-1 is outside 0\.\.1; using no Fresnel/, text);
    const s3 = await stats(bad);
    assert.equal(s3.roughness, 0);
    assert.equal(s3.fresnelF0, null);
    assert.equal(await bad.inputValue('#roughness'), '0');
    await waitFrames(bad, 2);
    assert.doesNotMatch(await bad.evaluate(() => location.search), /rough=|f0=/, 'the defaults are left out of the address');
    await bad.close();
  });

  test('the rough floor estimate from the panel and the URL: the sampled lobe and the area light draw the same blur, apart by little', T, async () => {
    const page = await openPage(browser(), '?rough=0.3&est=sampled-lobe');
    assert.equal((await stats(page)).glossyEstimate, 'sampled-lobe');
    assert.equal(await page.inputValue('#glossy-estimate'), 'sampled-lobe');
    await pauseVideo(page);
    await page.waitForFunction(() => window.videoReflection.view.stats().prefilters >= 1, null, { timeout: 30_000 });
    const { reflection } = await regions(page);
    const sampled = await canvasPixels(page, `${backend}-estimate-sampled.png`);
    await page.selectOption('#glossy-estimate', 'area-light');
    await page.waitForFunction(() => window.videoReflection.view.glossyEstimate === 'area-light');
    await page.waitForFunction(() => !/[?&]est=/.test(location.search));
    await waitFrames(page, 2);
    const area = await canvasPixels(page, `${backend}-estimate-area-light.png`);
    // Two estimates of one integral: apart by a few levels over the reflection (natively, FLIP
    // 0.02-0.05 between them), not by what a mirror differs from a blur (tens).
    const apart = meanDiff(sampled, area, insidePolygon(reflection, 4));
    console.log(`# ${backend}: the two estimates differ by ${apart.toFixed(2)} of 255 over the reflection`);
    assert.ok(apart > 0.05 && apart < 8, `the estimates differ by ${apart.toFixed(2)}`);
    assert.deepEqual(await messages(page), []);
    await page.close();
    const bad = await openPage(browser(), '?rough=0.3&est=blurry');
    assert.match((await messages(bad)).join(' '), /est=blurry is not area-light or sampled-lobe; using area-light/);
    assert.equal((await stats(bad)).glossyEstimate, 'area-light');
    await bad.close();
  });

  test('<video-reflection>: the roughness and fresnel-f0 attributes, kept in sync with their properties', T, async () => {
    const page = await newPage(browser());
    const problems = [];
    page.on('pageerror', (e) => problems.push(e.message));
    // A page of the test server's origin, which imports the element from www/.
    const address = `${server.url}/element-material.html`;
    await page.route(address, (route) => route.fulfill({ contentType: 'text/html', body: `<!doctype html><body>
      <video-reflection src="/www/media/sample.webm" method="geometric" roughness="0.3" fresnel-f0="0.04" style="width: 320px; height: 200px"></video-reflection>
      <script type="module">
        import '/www/video-reflection-element.js';
        const room = document.querySelector('video-reflection');
        window.elementErrors = [];
        room.addEventListener('error', (e) => window.elementErrors.push(e.detail));
      </script></body>` }));
    await page.goto(address);
    await page.waitForFunction(() => document.querySelector('video-reflection').view?.stats().prefilters >= 1, null, { timeout: 90_000 });
    const result = await page.evaluate(async () => {
      const room = document.querySelector('video-reflection');
      const frame = () => new Promise((resolve) => requestAnimationFrame(resolve));
      const out = { start: { roughness: room.roughness, fresnelF0: room.fresnelF0, stats: room.view.stats().roughness } };
      room.setAttribute('roughness', '1.5');
      out.refused = { roughness: room.roughness, errors: window.elementErrors.map((d) => [d.kind, d.attribute, d.message]) };
      room.setAttribute('fresnel-f0', 'shiny');
      out.refusedF0 = { fresnelF0: room.fresnelF0, errors: window.elementErrors.slice(1).map((d) => [d.kind, d.attribute, d.message]) };
      room.roughness = 0.5;
      room.fresnelF0 = 0.1;
      out.set = { roughness: room.roughness, fresnelF0: room.fresnelF0, attributes: [room.getAttribute('roughness'), room.getAttribute('fresnel-f0')] };
      room.removeAttribute('fresnel-f0');
      room.roughness = null;
      await frame();
      out.defaults = { roughness: room.roughness, fresnelF0: room.fresnelF0, attributes: [room.getAttribute('roughness'), room.getAttribute('fresnel-f0')] };
      // How geometric draws the rough floor: the attribute, the property, a refused name.
      out.estimates = [room.glossyEstimate];
      room.setAttribute('glossy-estimate', 'sampled-lobe');
      out.estimates.push(room.glossyEstimate, room.view.stats().glossyEstimate);
      room.setAttribute('glossy-estimate', 'blurry');
      out.estimates.push(room.glossyEstimate, window.elementErrors.at(-1)?.message);
      room.glossyEstimate = 'area-light';
      out.estimates.push(room.getAttribute('glossy-estimate'), room.view.glossyEstimate);
      return out;
    });
    const near = (a, b) => typeof a === 'number' && Math.abs(a - b) < 1e-6;
    assert.ok(near(result.start.roughness, 0.3) && near(result.start.stats, 0.3), JSON.stringify(result.start));
    assert.ok(near(result.start.fresnelF0, 0.04), JSON.stringify(result.start));
    assert.ok(near(result.refused.roughness, 0.3), `a refused roughness keeps the value: ${JSON.stringify(result.refused)}`);
    assert.equal(result.refused.errors.length, 1);
    assert.deepEqual(result.refused.errors[0].slice(0, 2), ['input', 'roughness']);
    assert.match(result.refused.errors[0][2], /roughness="1\.5": roughness is 1\.5, outside \[0, 1\]; kept 0\.3/);
    assert.ok(near(result.refusedF0.fresnelF0, 0.04), JSON.stringify(result.refusedF0));
    assert.deepEqual(result.refusedF0.errors.map((e) => e.slice(0, 2)), [['input', 'fresnel-f0']]);
    assert.match(result.refusedF0.errors[0][2], /fresnel-f0="shiny" is not a number/);
    assert.ok(near(result.set.roughness, 0.5) && near(result.set.fresnelF0, 0.1), JSON.stringify(result.set));
    assert.deepEqual(result.set.attributes, ['0.5', '0.1']);
    assert.deepEqual(result.defaults, { roughness: 0, fresnelF0: null, attributes: [null, null] }, 'without the attributes: a mirror, Fresnel off');
    const [first, set, drawn, kept, refusal, attribute, back] = result.estimates;
    assert.deepEqual([first, set, drawn, kept, attribute, back], ['area-light', 'sampled-lobe', 'sampled-lobe', 'sampled-lobe', 'area-light', 'area-light'], JSON.stringify(result.estimates));
    assert.match(refusal, /glossy-estimate="blurry": unknown glossy estimate "blurry": expected "area-light" or "sampled-lobe"/);
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('a local file and the webcam play on the screen', T, async () => {
    const page = await openPage(browser());
    const before = (await stats(page)).uploads;
    await page.setInputFiles('#video-file', SAMPLE);
    await page.waitForFunction(() => document.getElementById('video').currentSrc.startsWith('blob:'));
    await page.waitForFunction(() => document.getElementById('video').readyState >= 2);
    await waitFrames(page, 3);
    const s = await stats(page);
    assert.ok(s.uploads > before, 'frames of the file are uploaded');
    assert.equal(s.videoError, null);
    assert.match(await page.textContent('#video-label'), /File: sample\.webm/);
    assert.deepEqual(await messages(page), []);

    await page.click('#video-webcam');
    await page.waitForFunction(() => document.getElementById('video').srcObject && document.getElementById('video').readyState >= 2, null, { timeout: 30_000 });
    const u0 = (await stats(page)).uploads;
    await waitFrames(page, 4);
    assert.ok((await stats(page)).uploads > u0, 'webcam frames are uploaded');
    assert.match(await page.textContent('#video-label'), /Webcam/);
    await page.click('#video-sample');
    await page.waitForFunction(() => /sample\.webm$/.test(document.getElementById('video').currentSrc));
    await page.close();
  });

  test('a local file that cannot be played is named in the one message about it', T, async () => {
    const page = await openPage(browser());
    await page.setInputFiles('#video-file', path.join(ROOT, 'tests/e2e/media/unsupported-ffv1.mkv'));
    await page.waitForSelector('#messages .message.error', { timeout: 30_000 });
    const text = (await messages(page)).join(' ');
    assert.match(text, /"unsupported-ffv1\.mkv" could not be played/, text);
    assert.doesNotMatch(text, /blob:/, 'the file is named, not its blob: address');
    assert.equal((await messages(page)).length, 1, `one message for one fault: ${text}`);
    const s0 = await stats(page);
    await waitFrames(page, 3);
    assert.ok((await stats(page)).framesDrawn >= s0.framesDrawn + 3, 'the scene keeps rendering');
    await page.close();
  });

  test('a broken or refused URL is explained and the scene keeps rendering', T, async () => {
    const page = await openPage(browser());
    await page.fill('#video-url', `${server.url}/www/media/no-such-video.webm`);
    await page.press('#video-url', 'Enter');
    await page.waitForSelector('#messages .message.error', { timeout: 30_000 });
    let text = (await messages(page)).join(' ');
    assert.match(text, /404/, text);
    assert.match(text, /no-such-video\.webm/);
    const s0 = await stats(page);
    await waitFrames(page, 3);
    const img = await canvasPixels(page, `${backend}-broken-url.png`);
    assert.ok(brightness(img).std > 20, 'the room is still drawn');
    assert.ok((await stats(page)).framesDrawn >= s0.framesDrawn + 3);

    // Another origin that sends no Access-Control-Allow-Origin.
    await page.fill('#video-url', `${other.url}/www/media/sample.webm`);
    await page.press('#video-url', 'Enter');
    await page.waitForFunction(() => /Access-Control-Allow-Origin/.test(document.getElementById('messages').textContent), null, { timeout: 30_000 });
    text = (await messages(page)).join(' ');
    assert.match(text, /does not allow other sites/);
    await waitFrames(page, 2);
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
    await page.close();
  });

  test('the page state round-trips through the URL', T, async () => {
    const query = '?method=stencil&eye=1,2.5,5&at=0,1,-4&res=800x600&verts=50000&refl=0.7';
    const page = await openPage(browser(), query);
    const s = await stats(page);
    assert.equal(s.method, 'stencil');
    assert.deepEqual([s.width, s.height], [800, 600]);
    assert.equal(s.vertexBudget, 50000);
    assert.ok(Math.abs(s.reflectivity - 0.7) < 1e-6);
    const camera = await page.evaluate(() => window.videoReflection.view.camera);
    near(camera.eye, [1, 2.5, 5], 'eye from the URL');
    near(camera.lookAt, [0, 1, -4], 'look-at from the URL');
    assert.equal(await page.isChecked('#method-stencil'), true);
    assert.equal(await page.inputValue('#resolution'), '800x600');
    assert.equal(await page.inputValue('#complexity'), '50000');
    // Change it in the panel; the new URL reproduces the new state in a fresh page.
    await page.click('#method-none');
    await page.keyboard.press('a');
    await page.waitForFunction(() => /method=none/.test(location.search) && /view=a/.test(location.search));
    const url = await page.evaluate(() => location.href);
    await page.close();
    const again = await openPage(browser(), new URL(url).search);
    const s2 = await stats(again);
    assert.equal(s2.method, 'none');
    assert.deepEqual([s2.width, s2.height], [800, 600]);
    assert.equal(s2.vertexBudget, 50000);
    const views = await again.evaluate(() => window.videoReflection.views);
    near((await again.evaluate(() => window.videoReflection.view.camera)).eye, views.a.eye, 'view (a) from the URL');
    // A bad parameter is reported, the rest still applies.
    await again.close();
    const bad = await openPage(browser(), '?method=mirror&refl=3&method2=x');
    const text = (await messages(bad)).join(' ');
    assert.match(text, /mirror/);
    assert.match(text, /refl=3/);
    assert.equal((await stats(bad)).method, 'geometric');
    await bad.close();
  });

  test('the API checks its input and keeps the previous state', T, async () => {
    const page = await openPage(browser());
    const result = await page.evaluate(() => {
      const v = window.videoReflection.view;
      const vertices = v.stats().vertexCount;
      const attempt = (fn) => {
        try {
          fn();
          return 'no error';
        } catch (e) {
          return e.message;
        }
      };
      const camera = v.camera;
      return {
        nan: attempt(() => v.setCamera([NaN, 1, 1], [0, 1, 0])),
        inf: attempt(() => v.setCamera([0, 1, 1], [0, Infinity, 0])),
        shape: attempt(() => v.setCamera([0, 1], [0, 1, 0])),
        same: attempt(() => v.setCamera([0, 1, 1], [0, 1, 1])),
        kept: JSON.stringify(v.camera) === JSON.stringify(camera),
        refl: attempt(() => v.setReflectivity(1.5)),
        reflKept: v.reflectivity,
        rough: [1.5, -0.1, NaN].map((r) => attempt(() => v.setRoughness(r))),
        roughKept: v.roughness,
        f0: [2, NaN].map((f0) => attempt(() => v.setFresnelF0(f0))),
        f0Kept: v.fresnelF0,
        budget: attempt(() => v.setVertexBudget(-3)),
        scene: attempt(() => v.setScene('{"room": 1}')),
        sceneField: attempt(() => {
          const s = JSON.parse(v.sceneJson());
          s.floor.reflectivity = 3;
          v.setScene(s);
        }),
        method: attempt(() => v.setMethod('mirror')),
        methodKept: v.method,
        verticesKept: v.stats().vertexCount === vertices,
      };
    });
    assert.match(result.nan, /eye\[0\]/);
    assert.match(result.inf, /lookAt\[1\]/);
    assert.match(result.shape, /eye must be an array of three numbers/);
    assert.match(result.same, /lookAt is the same point as eye/);
    assert.equal(result.kept, true);
    assert.match(result.refl, /reflectivity is 1\.5, outside \[0, 1\]/);
    assert.ok(Math.abs(result.reflKept - 0.45) < 1e-6);
    assert.match(result.rough[0], /roughness is 1\.5, outside \[0, 1\]/);
    for (const message of result.rough) assert.match(message, /^roughness /);
    assert.equal(result.roughKept, 0);
    assert.match(result.f0[0], /fresnelF0 is 2, outside \[0, 1\]/);
    for (const message of result.f0) assert.match(message, /^fresnelF0 /);
    assert.equal(result.f0Kept, null);
    assert.match(result.budget, /vertexBudget/);
    assert.match(result.scene, /room/);
    assert.match(result.sceneField, /floor\.reflectivity/);
    assert.match(result.method, /mirror/);
    assert.equal(result.methodKept, 'geometric');
    assert.equal(result.verticesKept, true);
    await waitFrames(page, 2);
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
    await page.close();
  });

  test('embed.html: two independent instances; destroy and create again', T, async () => {
    const html = readFileSync(path.join(ROOT, 'www/embed.html'), 'utf8');
    const script = html.slice(html.indexOf('<script type="module">'), html.indexOf('</script>'));
    assert.ok(script.split('\n').length - 1 < 20, 'embed.html has under 20 lines of script');
    const page = await newPage(browser(), { width: 720, height: 600 });
    const problems = [];
    page.on('pageerror', (e) => problems.push(e.message));
    await page.goto(`${server.url}/www/embed.html`);
    await page.waitForFunction(() => window.embedded && window.embedded.every((v) => v.stats().framesDrawn > 2 && v.stats().uploads > 1), null, { timeout: 90_000 });
    const info = await page.evaluate(() => window.embedded.map((v) => ({ ...v.stats(), frameTimes: 0, camera: v.camera })));
    assert.equal(info[0].backend, EXPECTED[backend]);
    assert.equal(info[1].backend, EXPECTED[backend]);
    assert.deepEqual([info[0].method, info[1].method], ['geometric', 'stencil']);
    assert.notDeepEqual(info[0].camera.eye, info[1].camera.eye);
    assert.ok(Math.abs(info[1].reflectivity - 0.7) < 1e-6 && Math.abs(info[0].reflectivity - 0.45) < 1e-6);
    saveScreenshot(`${backend}-embed.png`, await page.screenshot());

    // Independent: changing one leaves the other.
    const after = await page.evaluate(() => {
      const [a, b] = window.embedded;
      a.setMethod('none');
      a.setReflectivity(0.1);
      return [a.method, b.method, b.reflectivity];
    });
    assert.deepEqual(after.slice(0, 2), ['none', 'stencil']);
    assert.ok(Math.abs(after[2] - 0.7) < 1e-6);

    // Destroy the first; the second keeps drawing; create again on the same canvas and
    // on a new one.
    const result = await page.evaluate(async () => {
      const { createVideoReflection } = await import('./video-reflection.js');
      const [a, b] = window.embedded;
      a.destroy();
      a.destroy(); // idempotent
      let usable;
      try {
        a.setMethod('stencil');
        usable = 'still usable';
      } catch (e) {
        usable = e.message;
      }
      const n = b.stats().framesDrawn;
      const wait = (pred) =>
        new Promise((resolve, reject) => {
          const t0 = performance.now();
          const step = () => {
            if (pred()) resolve();
            else if (performance.now() - t0 > 60000) reject(new Error('timed out'));
            else setTimeout(step, 50);
          };
          step();
        });
      await wait(() => b.stats().framesDrawn >= n + 2);
      const again = await createVideoReflection('#a', { video: 'media/sample.webm', method: 'stencil' });
      await wait(() => again.stats().framesDrawn >= 3 && again.stats().uploads >= 1);
      const canvas = document.createElement('canvas');
      canvas.style.cssText = 'width: 200px; height: 120px';
      document.body.append(canvas);
      const fresh = await createVideoReflection(canvas, { video: 'media/sample.webm' });
      await wait(() => fresh.stats().framesDrawn >= 3);
      const videosBefore = document.querySelectorAll('video').length;
      fresh.destroy();
      const videosAfter = document.querySelectorAll('video').length;
      await wait(() => b.stats().framesDrawn >= n + 6);
      return {
        usable,
        again: again.stats().framesDrawn,
        againMethod: again.method,
        fresh: fresh.destroyed,
        videosBefore,
        videosAfter,
        b: b.stats().framesDrawn - n,
      };
    });
    assert.match(result.usable, /destroyed/);
    assert.ok(result.again >= 3);
    assert.equal(result.againMethod, 'stencil');
    assert.equal(result.fresh, true);
    assert.equal(result.videosAfter, result.videosBefore - 1, 'destroy removes the component’s own video');
    assert.ok(result.b >= 6, 'the other instance kept drawing');
    assert.deepEqual(problems, []);
    await page.close();
  });

  test('touch: one finger orbits, two fingers pinch to zoom', T, async () => {
    const context = await browser().newContext({ viewport: { width: 640, height: 400 }, deviceScaleFactor: 1, hasTouch: true });
    try {
      const touch = await context.newPage();
      await touch.goto(`${server.url}/index.html`);
      await touch.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
      await touch.keyboard.press('h');
      const cdp = await context.newCDPSession(touch);
      const send = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
      const camera = () => touch.evaluate(() => window.videoReflection.view.camera);
      const dist = (c) => Math.hypot(...c.eye.map((e, i) => e - c.lookAt[i]));
      const c0 = await camera();
      await send('touchStart', [[400, 200]]);
      for (const x of [410, 430, 450]) await send('touchMove', [[x, 200]]);
      await send('touchEnd', []);
      const c1 = await camera();
      assert.ok(Math.abs(c1.eye[0] - c0.eye[0]) > 0.1, 'one finger orbits');
      near(c1.lookAt, c0.lookAt, 'about the same target');
      await send('touchStart', [[380, 200], [420, 200]]);
      for (const d of [30, 60, 90]) await send('touchMove', [[380 - d, 200], [420 + d, 200]]);
      await send('touchEnd', []);
      const c2 = await camera();
      assert.ok(dist(c2) < 0.8 * dist(c1), `spreading two fingers zooms in (${dist(c1).toFixed(2)} -> ${dist(c2).toFixed(2)})`);
    } finally {
      await context.close();
    }
  });

  test('a phone viewport: the panel fits and opens', T, async () => {
    const page = await openPage(browser(), '', { width: 390, height: 760 });
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(width <= 390, `no horizontal scrolling (${width})`);
    const panel = await page.locator('#panel').boundingBox();
    assert.ok(panel.x >= 0 && panel.x + panel.width <= 390, 'the panel is within the width');
    await page.click('#panel summary');
    await page.waitForSelector('#method-none', { state: 'visible' });
    const open = await page.locator('#panel').boundingBox();
    assert.ok(open.y >= 0 && open.y + open.height <= 760, 'the open panel is within the height');
    // Its content too: the texture method's list once widened the method choices past the
    // panel's edge, cutting off labels (at every window size: the panel is 22rem at most).
    const [contentWidth, panelWidth] = await page.evaluate(() => {
      const panel = document.getElementById('panel');
      return [panel.scrollWidth, panel.clientWidth];
    });
    assert.ok(contentWidth <= panelWidth, `the panel's content (${contentWidth} px) fits its width (${panelWidth} px)`);
    const scene = await page.locator('#scene').boundingBox();
    assert.ok(scene.y + scene.height <= open.y + 1 && scene.height >= 0.4 * 760, 'the scene stays visible above the panel');
    await waitFrames(page, 2);
    const s = await stats(page);
    assert.equal(s.height, Math.round(scene.height), 'the drawing buffer follows the canvas');
    await page.click('#method-none');
    assert.equal(await page.evaluate(() => window.videoReflection.view.method), 'none');
    saveScreenshot(`${backend}-phone.png`, await page.screenshot());
    await page.close();
  });
});

describe('failures of the GPU', () => {
  // Losses in a row, so that a leak per rebuild would show; the wasm memory after the last
  // must equal that after the first (it grows in 64 KiB pages and never shrinks).
  const LOSSES = 3;
  // Not a speed target (software rendering, a shared machine): a bound that catches a hang.
  const RESTORE_BOUND_MS = 20_000;
  const CAMERA = { eye: [1.5, 2.5, 5], lookAt: [0, 1, -4] };

  /** Sets a custom camera and checks that the video uploads frames. */
  async function prepare(page) {
    await page.evaluate((c) => window.videoReflection.view.setCamera(c), CAMERA);
    await page.waitForFunction(() => window.videoReflection.view.stats().uploads >= 2, null, { timeout: 30_000 });
  }

  /**
   * Runs `restore` in the page (what brings the GPU back, or loses it where the page rebuilds
   * by itself), waits for the rebuild and returns the time from `restore` to the first frame
   * drawn again, and the state after it.
   */
  async function restoreAndTime(page, restore) {
    const { ms, stuck } = await page.evaluate(
      async ({ source, bound }) => {
        const view = window.videoReflection.view;
        const restored = new Promise((resolve) => view.addEventListener('restored', resolve, { once: true }));
        const start = performance.now();
        // A hang says where it stopped and what the page showed, rather than running out
        // the test's time.
        const stuck = (step) => ({
          stuck: `${step} ${bound} ms after the restore; the page says: ${document.getElementById('messages').textContent.trim() || 'nothing'}`,
        });
        await new Function(`return (${source})()`)();
        const late = new Promise((resolve) => setTimeout(resolve, bound, 'late'));
        if ((await Promise.race([restored, late])) === 'late') return stuck('no "restored" event');
        while (!(view.app && view.stats().framesDrawn > 0)) {
          if (performance.now() - start > bound) return stuck('no frame drawn');
          await new Promise((r) => requestAnimationFrame(r));
        }
        return { ms: performance.now() - start };
      },
      { source: restore.toString(), bound: RESTORE_BOUND_MS },
    );
    assert.equal(stuck, undefined);
    const uploads = (await stats(page)).uploads;
    await page.waitForFunction((n) => window.videoReflection.view.stats().uploads > n + 1, uploads, { timeout: 30_000 });
    return { ms, stats: await stats(page), camera: await page.evaluate(() => window.videoReflection.view.camera) };
  }

  function assertKept(after, expected) {
    for (const [key, value] of Object.entries(expected)) assert.deepEqual(after.stats[key], value, key);
    for (const k of ['eye', 'lookAt']) {
      after.camera[k].forEach((v, i) => assert.ok(Math.abs(v - CAMERA[k][i]) < 1e-5, `camera ${k} kept: ${after.camera[k]}`));
    }
    assert.ok(after.ms < RESTORE_BOUND_MS, `drawing again ${after.ms.toFixed(0)} ms after the restore`);
  }

  /** After all the losses: their times logged, wasm memory flat, the scene drawn, no fatal error. */
  async function assertRecovered(page, rounds, what, screenshot) {
    console.log(`# ${what}: ${rounds.map((r) => `${r.ms.toFixed(0)} ms`).join(', ')} to the first frame; wasm ${rounds.map((r) => r.stats.wasmMemoryBytes).join(', ')} bytes`);
    assert.equal(rounds.at(-1).stats.wasmMemoryBytes, rounds[0].stats.wasmMemoryBytes, 'wasm memory flat across rebuilds');
    const img = await canvasPixels(page, screenshot);
    assert.ok(brightness(img).std > 20, 'drawing again');
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
  }

  /** The floor's roughness (0.3 from the address) kept by a rebuild. */
  function assertRough(round) {
    assert.ok(Math.abs(round.stats.roughness - 0.3) < 1e-6, `roughness kept: ${round.stats.roughness}`);
  }

  /** Switches to `geometric`, the method that draws the rough floor, and waits until it has. */
  async function drawRough(page) {
    await page.evaluate(() => window.videoReflection.view.setMethod('geometric'));
    await page.waitForFunction(() => window.videoReflection.view.stats().prefilters >= 1, null, { timeout: 30_000 });
  }

  /** After a loss on the rough `geometric`: the new renderer draws it rough again, no error. */
  async function assertRoughAgain(page, round, backend) {
    assertKept(round, { method: 'geometric', backend });
    assertRough(round);
    await page.waitForFunction(() => window.videoReflection.view.stats().prefilters >= 1, null, { timeout: 30_000 });
    const img = await canvasPixels(page, `${backend.toLowerCase()}-after-loss-rough.png`);
    assert.ok(brightness(img).std > 20, 'drawing again, rough');
    assert.equal(await page.evaluate(() => document.body.dataset.error), undefined);
    assert.deepEqual(page.problems ?? [], []);
  }

  /** The test options for a test that needs `backend`: skipped, and reported so, where E2E_BACKENDS leaves it out. */
  const needs = (backend) => ({ ...T, skip: !BACKENDS.includes(backend) && `E2E_BACKENDS leaves out ${backend}` });

  test('a lost WebGL context is reported, then rebuilt with method, camera and video kept, and no leak', needs('webgl2'), async () => {
    const browser = await launch('webgl2');
    try {
      const page = await openPage(browser, '?method=texture@0.5&refl=0.8&rough=0.3');
      // The browser marks a context lost at once and fires 'webglcontextlost' later, from a
      // task of its own. Methods built and a frame drawn in between (as the page's loop
      // may) must take the loss for what it is: no drawing failure, drawn again once
      // restored. Right after the first frame, when most methods are not built yet.
      const gap = await page.evaluate(() => {
        const view = window.videoReflection.view;
        const before = view.app.methodsBuilt();
        window.loseContext = document.getElementById('scene').getContext('webgl2').getExtension('WEBGL_lose_context');
        window.loseContext.loseContext();
        // As the page would between frames, once for each method (it returns true while
        // the context is lost: nothing built).
        for (const _ of view.methods) view.app.buildNextMethod();
        try {
          view.renderFrame();
        } catch (err) {
          return { before, threw: String(err?.message ?? err) };
        }
        return { before, total: view.methods.length };
      });
      assert.equal(gap.threw, undefined, 'a frame drawn before the loss event');
      assert.ok(gap.before < gap.total, `methods left to build in the gap: ${gap.before} of ${gap.total} built`);
      await page.waitForFunction(() => /WebGL context was lost/.test(document.getElementById('messages').textContent));
      await restoreAndTime(page, () => window.loseContext.restoreContext());
      await prepare(page);
      const rounds = [];
      for (let i = 0; i < LOSSES; i += 1) {
        await page.evaluate(() => {
          const gl = document.getElementById('scene').getContext('webgl2');
          window.loseContext = gl.getExtension('WEBGL_lose_context');
          window.loseContext.loseContext();
        });
        await page.waitForFunction(() => /WebGL context was lost/.test(document.getElementById('messages').textContent));
        const round = await restoreAndTime(page, () => window.loseContext.restoreContext());
        await page.waitForFunction(() => !/WebGL context was lost/.test(document.getElementById('messages').textContent), null, { timeout: 10_000 });
        assertKept(round, { method: 'texture@0.5', backend: 'WebGL2' });
        assert.ok(Math.abs(round.stats.reflectivity - 0.8) < 1e-6);
        assertRough(round);
        rounds.push(round);
      }
      await assertRecovered(page, rounds, 'WebGL2 context restores', 'webgl2-after-context-restore.png');
      // Lost while the floor is drawn rough (the prefiltered chain on the GPU): rebuilt rough.
      await drawRough(page);
      await page.evaluate(() => window.loseContext.loseContext());
      await page.waitForFunction(() => /WebGL context was lost/.test(document.getElementById('messages').textContent));
      await assertRoughAgain(page, await restoreAndTime(page, () => window.loseContext.restoreContext()), 'WebGL2');
      assert.deepEqual(page.problems, []);
    } finally {
      await browser.close();
    }
  });

  test('a lost WebGPU device is reported, then rebuilt with method, camera and video kept, and no leak', needs('webgpu'), async () => {
    const browser = await launch('webgpu');
    try {
      const page = await newPage(browser);
      // Keep hold of the devices the page asks for, to destroy one from outside.
      await page.addInitScript(() => {
        window.gpuDevices = [];
        const request = GPUAdapter.prototype.requestDevice;
        GPUAdapter.prototype.requestDevice = async function requestDevice(...args) {
          const device = await request.apply(this, args);
          window.gpuDevices.push(device);
          return device;
        };
      });
      await page.goto(`${server.url}/index.html?method=texture@256&verts=25000&rough=0.3`);
      await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 90_000 });
      await prepare(page);
      const rounds = [];
      for (let i = 0; i < LOSSES; i += 1) {
        // The loss and the restore are one: the page rebuilds by itself.
        const round = await restoreAndTime(page, () => window.gpuDevices.at(-1).destroy());
        assert.equal(await page.evaluate(() => window.gpuDevices.length), i + 2, 'a new device each time');
        assertKept(round, { method: 'texture@256', backend: 'WebGPU', vertexBudget: 25000 });
        assertRough(round);
        rounds.push(round);
      }
      await assertRecovered(page, rounds, 'WebGPU device rebuilds', 'webgpu-after-device-loss.png');
      // Lost while the floor is drawn rough (the prefiltered chain on the GPU): rebuilt rough.
      await drawRough(page);
      await assertRoughAgain(page, await restoreAndTime(page, () => window.gpuDevices.at(-1).destroy()), 'WebGPU');
    } finally {
      await browser.close();
    }
  });

  test('with neither WebGPU nor WebGL2 the page says so', T, async () => {
    const browser = await chromiumWithout3d();
    try {
      const page = await newPage(browser);
      await page.goto(`${server.url}/index.html`);
      await page.waitForFunction(() => document.body.dataset.error, null, { timeout: 60_000 });
      const error = await page.evaluate(() => document.body.dataset.error);
      assert.match(error, /WebGPU/);
      assert.match(error, /WebGL2/);
      assert.ok(await page.isVisible('#messages .message.error'), 'shown on the page');
      assert.equal(await page.isHidden('#loading'), true);
    } finally {
      await browser.close();
    }
  });
});
