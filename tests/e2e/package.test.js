// The npm package as a web developer uses it (issue 15): the tarball `make package` writes,
// installed offline into a fresh project in the temporary folder, then (1) a plain HTML page
// with an import map and (2) a Vite production build of a page (Vite from the repository's
// devDependencies) each show <video-reflection> with only `import 'video-reflection'`, on
// WebGPU and on WebGL2. In each: the attributes reach the renderer; every method of the
// build's registry is accepted from the `method` attribute and an unknown one is an 'error'
// event and a message in the element; `method` changes the picture; removing the element
// frees its GPU objects; added again, it draws again; then frees them again. Also: a <video>
// child as the source, and a browser with neither WebGPU nor WebGL2, where the element shows
// why and dispatches an 'error' event, with no uncaught exception.
//
// Pixels: mean absolute RGB difference (0-255) between geometric and none with the video
// paused, inside the projected reflection polygon shrunk by 4 px (> 8: a reflection is drawn)
// and inside the screen's (< 1.5: the screen itself is untouched), the page tests' bounds.
// GPU objects: `countGpuObjects` (browser.js); after removal and forced garbage collections
// each kind's live count is within OBJECT_TOLERANCE of the count before the element started
// (none). Run by `make test-e2e`, which makes the package first.

import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { brightness, cdpEvaluate, countGpuObjects, decodePng, insidePolygon, launchWithout3d, meanDiff, ROOT, saveScreenshot, watchErrors } from './browser.js';
import { closePagesAfterEach, describeEachBackend } from './suite.js';
import { serve } from './server.js';

const T = { timeout: 120_000 };
const SIZE = { width: 640, height: 360 };
const REFLECTION_DRAWN = 8;
const SCREEN_UNTOUCHED = 1.5;
const SCENE_SPREAD = 20;
const OBJECT_TOLERANCE = 0;
const PACKAGE_DIR = path.join(ROOT, 'target/package');
// What the tarball is made from: a tarball older than any of these is stale.
const SOURCES = ['www/video-reflection.js', 'www/video-reflection.d.ts', 'www/video-reflection-element.js', 'www/video-reflection-element.d.ts', 'www/pkg/video_reflection_bg.wasm', 'www/pkg-webgpu/video_reflection_bg.wasm', 'package/package.json', 'package/README.md', 'package/pack.mjs'];

function findTarball() {
  const tarballs = existsSync(PACKAGE_DIR) ? readdirSync(PACKAGE_DIR).filter((f) => /^video-reflection-.*\.tgz$/.test(f)) : [];
  assert.equal(tarballs.length, 1, `one tarball in target/package/ (found ${tarballs.length}): run make package`);
  const tarball = path.join(PACKAGE_DIR, tarballs[0]);
  const made = statSync(tarball).mtimeMs;
  for (const source of SOURCES) {
    assert.ok(statSync(path.join(ROOT, source)).mtimeMs <= made, `${source} is newer than ${path.relative(ROOT, tarball)}: run make package`);
  }
  return tarball;
}

const elementPage = (importScript) => `<!doctype html>
<html lang="en">
<head><meta charset="utf-8"><title>video-reflection from npm</title><link rel="icon" href="data:,">
<style>body { margin: 0; background: #222; } video-reflection { width: ${SIZE.width}px; height: ${SIZE.height}px; }</style>
${importScript}
</head>
<body><video-reflection src="sample.webm" method="geometric" reflectivity="0.6" camera="0,2,6 0,1.4,-4"></video-reflection></body>
</html>
`;

// The user's project: the tarball installed offline, a plain page and a Vite build.
let project;
let site;
let listing;

before(async () => {
  const tarball = findTarball();
  listing = execFileSync('tar', ['-tzf', tarball], { encoding: 'utf8' }).trim().split('\n');
  project = mkdtempSync(path.join(os.tmpdir(), 'video-reflection-package-'));
  writeFileSync(path.join(project, 'package.json'), JSON.stringify({ name: 'package-user', private: true, type: 'module' }, null, 2));
  copyFileSync(tarball, path.join(project, path.basename(tarball)));
  const started = Date.now();
  execFileSync('npm', ['install', '--offline', '--no-audit', '--no-fund', `./${path.basename(tarball)}`], { cwd: project, stdio: 'pipe' });
  const installMs = Date.now() - started;

  mkdirSync(path.join(project, 'plain'));
  copyFileSync(path.join(ROOT, 'www/media/sample.webm'), path.join(project, 'plain/sample.webm'));
  const importMap = JSON.stringify({ imports: { 'video-reflection': '/node_modules/video-reflection/video-reflection-element.js' } });
  writeFileSync(path.join(project, 'plain/index.html'), elementPage(`<script type="importmap">${importMap}</script>\n<script type="module">import 'video-reflection';</script>`));

  writeFileSync(
    path.join(project, 'plain/child.html'),
    elementPage(`<script type="importmap">${importMap}</script>\n<script type="module">import 'video-reflection';</script>`).replace(
      '<video-reflection src="sample.webm" method="geometric" reflectivity="0.6" camera="0,2,6 0,1.4,-4"></video-reflection>',
      '<video-reflection><video src="sample.webm" muted loop autoplay playsinline></video></video-reflection>',
    ),
  );

  mkdirSync(path.join(project, 'public'));
  copyFileSync(path.join(ROOT, 'www/media/sample.webm'), path.join(project, 'public/sample.webm'));
  writeFileSync(path.join(project, 'main.js'), "import 'video-reflection';\n");
  writeFileSync(path.join(project, 'index.html'), elementPage('<script type="module" src="./main.js"></script>'));
  const { build } = await import('vite');
  const buildStarted = Date.now();
  await build({ root: project, base: '/dist/', configFile: false, logLevel: 'warn', build: { outDir: 'dist', emptyOutDir: true } });
  console.log(`# npm install --offline: ${installMs} ms; vite build: ${Date.now() - buildStarted} ms`);
  site = await serve(project);
});

after(async () => {
  await site?.close();
  if (project) rmSync(project, { recursive: true, force: true });
});

describe('the package', () => {
  test('holds the element, the component, their types, both builds and the licence; no lab code', () => {
    const files = listing.map((f) => f.replace(/^package\//, ''));
    for (const file of ['package.json', 'README.md', 'LICENSE', 'video-reflection-element.js', 'video-reflection-element.d.ts', 'video-reflection.js', 'video-reflection.d.ts', 'pkg/video_reflection.js', 'pkg/video_reflection_bg.wasm', 'pkg-webgpu/video_reflection.js', 'pkg-webgpu/video_reflection_bg.wasm']) {
      assert.ok(files.includes(file), `${file} is in the tarball`);
    }
    assert.deepEqual(files.filter((f) => /lab/i.test(f)), [], 'no lab code');
    const manifest = JSON.parse(execFileSync('npm', ['pkg', 'get', '--json'], { cwd: path.join(project, 'node_modules/video-reflection'), encoding: 'utf8' }));
    assert.equal(manifest.type, 'module');
    assert.equal(manifest.license, 'MIT');
    assert.equal(manifest.exports['.'].default, './video-reflection-element.js');
    assert.equal(manifest.types, './video-reflection-element.d.ts');
    const assets = readdirSync(path.join(project, 'dist/assets'));
    assert.equal(assets.filter((f) => f.endsWith('.wasm')).length, 2, `the Vite build emits both builds' .wasm (${assets.join(', ')})`);
  });
});

const keepPage = closePagesAfterEach();

/** The element's picture, as pixels; saved under target/e2e/. */
async function elementPixels(page, name) {
  await framesDrawn(page, 3);
  const png = await page.locator('video-reflection').screenshot();
  saveScreenshot(name, png);
  return decodePng(png);
}

/** Waits until the element's renderer has drawn `n` more frames. */
async function framesDrawn(page, n) {
  const start = await page.evaluate(() => document.querySelector('video-reflection').view.stats().framesDrawn);
  await page.waitForFunction((s) => document.querySelector('video-reflection').view?.stats().framesDrawn >= s, start + n, { timeout: 30_000 });
}

/** Waits for the element's first frame; fails with the message it shows, if it shows one. */
async function elementReady(page) {
  await page.waitForFunction(() => {
    const room = document.querySelector('video-reflection');
    return room?.view?.ready || (room?.shadowRoot && !room.shadowRoot.querySelector('.message').hidden);
  }, null, { timeout: 90_000 });
  const shown = await page.evaluate(() => {
    const message = document.querySelector('video-reflection').shadowRoot.querySelector('.message');
    return message.hidden ? '' : message.textContent;
  });
  assert.equal(shown, '', 'the element shows no error');
}

/** Live GPU objects after forced garbage collections (twice, a task between for finalizers). */
async function liveGpuObjects(cdp) {
  for (let i = 0; i < 2; i += 1) {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdpEvaluate(cdp, 'new Promise((resolve) => setTimeout(resolve, 50))');
  }
  const { texels, ...objects } = await cdpEvaluate(cdp, 'window.__gpuObjects()');
  return objects;
}

function assertFreed(objects, when) {
  for (const [kind, count] of Object.entries(objects)) {
    assert.ok(count <= OBJECT_TOLERANCE, `${when}: ${count} live GPU ${kind} objects (tolerance ${OBJECT_TOLERANCE})`);
  }
}

describeEachBackend('the packed element', (backend, browser) => {
  for (const [label, pagePath] of [['a plain page with an import map', '/plain/index.html'], ['a Vite production build', '/dist/index.html']]) {
    test(`${label}: draws, follows its method attribute, frees its GPU objects when removed`, T, async () => {
      const page = keepPage(await browser().newPage({ viewport: { width: 800, height: 500 }, deviceScaleFactor: 1 }));
      await page.addInitScript(countGpuObjects);
      const errors = watchErrors(page);
      const wasm = [];
      page.on('request', (r) => {
        if (r.url().endsWith('.wasm')) wasm.push(new URL(r.url()).pathname);
      });
      await page.goto(`${site.url}${pagePath}`);
      await elementReady(page);
      const cdp = await page.context().newCDPSession(page);
      const slug = `package-${pagePath.split('/')[1]}-${backend}`;

      const state = await page.evaluate(() => {
        const room = document.querySelector('video-reflection');
        const { backend: drawnWith, width, height } = room.view.stats();
        return { backend: drawnWith, width, height, method: room.method, reflectivity: room.reflectivity, eye: Array.from(room.camera.eye), methods: room.view.methods };
      });
      assert.equal(state.backend, backend === 'webgpu' ? 'WebGPU' : 'WebGL2');
      assert.deepEqual([state.width, state.height], [SIZE.width, SIZE.height], 'the drawing buffer is the CSS size');
      assert.equal(state.method, 'geometric');
      assert.ok(Math.abs(state.reflectivity - 0.6) < 1e-6, `reflectivity ${state.reflectivity}`);
      assert.deepEqual(state.eye, [0, 2, 6]);
      assert.equal(wasm.length, 1, `one .wasm downloaded: ${wasm.join(', ')}`);
      if (pagePath.startsWith('/plain/')) assert.match(wasm[0], backend === 'webgpu' ? /\/pkg-webgpu\// : /\/pkg\//);

      // Every method of the registry from the attribute, then an unknown one refused.
      const accepted = await page.evaluate((names) => {
        const room = document.querySelector('video-reflection');
        return names.map((name) => {
          room.setAttribute('method', name);
          return room.method;
        });
      }, state.methods);
      assert.deepEqual(accepted, state.methods, 'each registry method set by the attribute is the renderer\'s');
      const refused = await page.evaluate(async () => {
        const room = document.querySelector('video-reflection');
        room.setAttribute('method', 'stencil');
        const event = new Promise((resolve) => room.addEventListener('error', (e) => resolve(e.detail), { once: true }));
        room.setAttribute('method', 'no-such-method');
        const detail = await event;
        const message = room.shadowRoot.querySelector('.message');
        const shown = message.hidden ? '' : message.textContent;
        room.method = 'geometric';
        return { kind: detail.kind, attribute: detail.attribute, method: room.method, shown, cleared: message.hidden, attributeNow: room.getAttribute('method') };
      });
      assert.equal(refused.kind, 'input');
      assert.equal(refused.attribute, 'method');
      assert.equal(refused.method, 'geometric');
      assert.equal(refused.attributeNow, 'geometric', 'the property sets the attribute');
      assert.match(refused.shown, /no-such-method/, 'the element shows the refusal');
      for (const name of state.methods) assert.ok(refused.shown.includes(name), `the message names ${name}: ${refused.shown}`);
      assert.ok(refused.cleared, 'a valid method clears the message');

      // The picture: geometric against none, the video paused.
      await page.evaluate(() => document.querySelector('video-reflection').view.video.pause());
      await page.waitForTimeout(300);
      const corners = await page.evaluate(() => {
        const view = document.querySelector('video-reflection').view;
        return { reflection: view.reflectionCornersPx(), screen: view.screenCornersPx() };
      });
      assert.ok(corners.reflection && corners.screen, 'the reflection and the screen are in view');
      const geometric = await elementPixels(page, `${slug}-geometric.png`);
      assert.ok(brightness(geometric).std > SCENE_SPREAD, 'a scene is drawn');
      await page.evaluate(() => document.querySelector('video-reflection').setAttribute('method', 'none'));
      const none = await elementPixels(page, `${slug}-none.png`);
      const inReflection = meanDiff(geometric, none, insidePolygon(corners.reflection, 4));
      const onScreen = meanDiff(geometric, none, insidePolygon(corners.screen, 4));
      assert.ok(inReflection > REFLECTION_DRAWN, `method="none" removes the reflection (mean difference ${inReflection.toFixed(2)})`);
      assert.ok(onScreen < SCREEN_UNTOUCHED, `and leaves the screen alone (${onScreen.toFixed(2)})`);

      // Removed: its GPU objects go; added again: it draws again ('ready' on the element).
      const running = await liveGpuObjects(cdp);
      assert.ok((running.texture ?? 0) > 0, `GPU objects are counted while it runs: ${JSON.stringify(running)}`);
      await page.evaluate(() => {
        const room = document.querySelector('video-reflection');
        window.readyEvents = 0;
        room.addEventListener('ready', () => { window.readyEvents += 1; });
        window.removedRoom = room;
        room.remove();
      });
      assert.equal(await page.evaluate(() => window.removedRoom.view), null, 'removed, it has no renderer');
      assertFreed(await liveGpuObjects(cdp), 'removed');
      await page.evaluate(() => document.body.append(window.removedRoom));
      await page.waitForFunction(() => window.readyEvents === 1, null, { timeout: 60_000 });
      await elementReady(page);
      const again = await elementPixels(page, `${slug}-again.png`);
      assert.ok(brightness(again).std > SCENE_SPREAD, 'added again, it draws');
      await page.evaluate(() => window.removedRoom.remove());
      assertFreed(await liveGpuObjects(cdp), 'removed again');
      console.log(`# ${label}, ${backend}: live GPU objects while running ${JSON.stringify(running)}; mean difference geometric-none ${inReflection.toFixed(2)} in the reflection, ${onScreen.toFixed(2)} on the screen`);
      assert.deepEqual(await errors(), [], 'no page error, console error or GPU error');
    });
  }

  test('a <video> child is the source', T, async () => {
    const page = keepPage(await browser().newPage({ viewport: { width: 800, height: 500 }, deviceScaleFactor: 1 }));
    const errors = watchErrors(page);
    await page.goto(`${site.url}/plain/child.html`);
    await elementReady(page);
    await page.waitForFunction(() => document.querySelector('video-reflection').view.stats().uploads >= 2, null, { timeout: 30_000 });
    const usesChild = await page.evaluate(() => {
      const room = document.querySelector('video-reflection');
      return room.view.video === room.querySelector('video') && !room.view.video.paused;
    });
    assert.ok(usesChild, 'the renderer uploads the playing <video> child');
    assert.deepEqual(await errors(), []);
  });
});

describe('the packed element without WebGPU and WebGL2', () => {
  let browser;
  before(async () => {
    browser = await launchWithout3d();
  });
  after(async () => {
    await browser?.close();
  });

  test('says so inside the element and in an error event, and throws nothing', T, async () => {
    const page = keepPage(await browser.newPage());
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(e.message));
    await page.addInitScript(() => {
      window.elementErrors = [];
      document.addEventListener('DOMContentLoaded', () => {
        document.querySelector('video-reflection').addEventListener('error', (e) => window.elementErrors.push(e.detail));
      });
    });
    await page.goto(`${site.url}/plain/index.html`);
    await page.waitForFunction(() => window.elementErrors.length > 0, null, { timeout: 60_000 });
    const { detail, shown, visible } = await page.evaluate(() => {
      const message = document.querySelector('video-reflection').shadowRoot.querySelector('.message');
      return { detail: window.elementErrors[0], shown: message.textContent, visible: !message.hidden && message.getBoundingClientRect().height > 0 };
    });
    assert.equal(detail.fatal, true);
    assert.match(detail.message, /WebGPU|WebGL/);
    assert.equal(shown, detail.message, 'the element shows the message');
    assert.ok(visible, 'the message is visible');
    assert.deepEqual(pageErrors, [], 'no uncaught exception');
  });
});
