// Bad arguments to every public call of the component (www/video-reflection.js) and of the
// <video-reflection> element, walking their declarations (www/video-reflection.d.ts,
// www/video-reflection-element.d.ts): wrong types, NaN, negative and huge numbers, elements
// of another document, a destroyed instance. Each refusal has a `kind` and the form the
// declarations give: thrown, rejected (setVideo, createVideoReflection, loadModule,
// explainVideoFailure) or, on the element, an 'error' event and never an exception. And
// nothing of the page's changes: each view keeps its settings and goes on drawing (its canvas
// read back), and the page's own <video>, which feeds the views, stays in the document,
// playing, with its src.
//
// One browser (with WebGPU where E2E_BACKENDS has it), one page load: a view per backend of
// E2E_BACKENDS on it, fed by the page's <video>, and a <video-reflection> element. The tests
// share that page and run in order. Run by `make test-e2e`.

import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { brightness, decodePng, launch, saveScreenshot, watchErrors } from './browser.js';
import { BACKENDS, serveRepository } from './suite.js';

const T = { timeout: 180_000 };
const SCENE_SPREAD = 20; // a drawn scene's brightness spread; a flat colour has 0
const CLIP = '/www/media/sample.webm';
const OTHER_CLIP = '/tests/e2e/media/frame-numbers.webm';

const server = serveRepository();

// The page: the page's own playing <video>, a canvas per backend and a spare one (for the
// createVideoReflection calls that must fail), the element, an about:blank frame whose
// elements belong to another document, and the helpers the tests call (window.t).
const html = (backends) => `<!doctype html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,">
<style>body { margin: 0; display: flex; flex-wrap: wrap; gap: 4px; } canvas, video-reflection, video { width: 160px; height: 100px; display: block; }</style>
</head><body>
<video id="clip" src="${CLIP}" muted loop playsinline autoplay></video>
${backends.map((b) => `<canvas id="${b}"></canvas><canvas id="spare-${b}"></canvas>`).join('\n')}
<video-reflection id="room" src="${CLIP}" method="geometric"></video-reflection>
<iframe id="frame" style="width: 8px; height: 8px"></iframe>
<script type="module">
  const api = await import('/www/video-reflection-element.js');
  const clip = document.getElementById('clip');
  const room = document.getElementById('room');
  const foreign = document.getElementById('frame').contentDocument; // another realm
  const inert = document.implementation.createHTMLDocument(''); // this realm, another document
  window.roomErrors = [];
  room.addEventListener('error', (e) => window.roomErrors.push(e.detail));
  const views = {};
  for (const backend of ${JSON.stringify(backends)}) {
    views[backend] = await api.createVideoReflection('#' + backend, { video: clip, backend, method: 'geometric' });
  }
  window.t = {
    api, clip, room, views, foreign, inert,
    /** A value as a case's name shows it. */
    label: (x) => (typeof x === 'number' || x === undefined ? String(x) : JSON.stringify(x) ?? String(x)),
    /** \`promise\`, or a rejection with { pending: true } after \`ms\`: what hangs is reported. */
    bounded(promise, ms = 20000) {
      let timer;
      const late = new Promise((resolve, reject) => { timer = setTimeout(() => reject({ pending: true }), ms); });
      return Promise.race([promise, late]).finally(() => clearTimeout(timer));
    },
    /** What a call did: 'thrown', 'rejected', 'returned', 'resolved' or 'pending' (its Promise
     * unsettled after 20 s), with the error's kind and message. A VideoReflection it made by
     * mistake is destroyed. */
    async attempt(call) {
      let form;
      let error;
      let value;
      try {
        value = call();
        if (value && typeof value.then === 'function') {
          try {
            value = await this.bounded(value);
            form = 'resolved';
          } catch (err) {
            form = err?.pending ? 'pending' : 'rejected';
            error = err?.pending ? undefined : err;
          }
        } else form = 'returned';
      } catch (err) {
        form = 'thrown';
        error = err;
      }
      if (value instanceof api.VideoReflection) value.destroy();
      return { form, kind: error?.kind ?? null, message: error === undefined ? null : api.errorText(error) };
    },
    /** A view's settings. */
    settings(view) {
      return JSON.stringify({ method: view.method, camera: view.camera, reflectivity: view.reflectivity, roughness: view.roughness, fresnelF0: view.fresnelF0, vertexBudget: view.vertexBudget, size: view.size, scene: view.sceneJson(), video: view.video === clip });
    },
    /** What of the page's must not change. */
    page() {
      return JSON.stringify({
        clip: { connected: clip.isConnected, paused: clip.paused, src: clip.getAttribute('src'), srcObject: clip.srcObject, error: clip.error?.code ?? null },
        videos: document.querySelectorAll('video').length,
        canvases: [...document.querySelectorAll('canvas')].map((c) => [c.id, c.width, c.height]),
        room: room.view !== null,
      });
    },
    /** Runs each [name, expected form, call] case, each checked against the state before it. */
    async run(cases, views = Object.values(this.views)) {
      const out = [];
      for (const [name, expected, call] of cases) {
        const before = { page: this.page(), views: views.map((v) => this.settings(v)) };
        const result = await this.attempt(call);
        const changed = [];
        if (this.page() !== before.page) changed.push('page: ' + before.page + ' -> ' + this.page());
        views.forEach((v, i) => {
          const now = this.settings(v);
          if (now !== before.views[i]) changed.push('view ' + v.backend + ': ' + before.views[i].slice(0, 300) + ' -> ' + now.slice(0, 300));
        });
        out.push({ name, expected, ...result, changed });
      }
      return out;
    },
  };
  window.started = true;
</script></body></html>`;

/** The `box` ({ x, y, width, height }, CSS pixels at scale 1) of a decoded screenshot. */
function crop(img, box) {
  const data = new Uint8Array(box.width * box.height * 4);
  for (let y = 0; y < box.height; y += 1) {
    const from = 4 * ((box.y + y) * img.width + box.x);
    data.set(img.data.subarray(from, from + 4 * box.width), 4 * y * box.width);
  }
  return { width: box.width, height: box.height, data };
}

/** The problems in `results` (t.run's): each call in the expected form, a refusal (thrown or
 * rejected) of kind 'input', nothing changed. */
function refusals(results) {
  const problems = [];
  for (const r of results) {
    const what = `${r.name}: ${r.form}${r.message ? ` "${r.message}"` : ''}`;
    if (r.form !== r.expected) problems.push(`${what}; expected ${r.expected}`);
    const kind = r.expected === 'thrown' || r.expected === 'rejected' ? 'input' : null;
    if (r.kind !== kind) problems.push(`${what}; kind ${r.kind}, expected ${kind}`);
    for (const change of r.changed) problems.push(`${r.name} changed ${change}`);
  }
  return problems;
}

describe('the component API refuses bad arguments, with a kind, and changes nothing', () => {
  let browser;
  let page;
  let errors;
  let framesAtStart;

  before(async () => {
    browser = await launch(BACKENDS.includes('webgpu') ? 'webgpu' : 'webgl2');
    page = await browser.newPage({ viewport: { width: 720, height: 400 }, deviceScaleFactor: 1 });
    errors = watchErrors(page);
    const address = `${server.url}/component-api.html`;
    await page.route(address, (route) => route.fulfill({ contentType: 'text/html', body: html(BACKENDS) }));
    await page.goto(address);
    await page.waitForFunction(
      () => window.started && !t.clip.paused && Object.values(t.views).every((v) => v.stats().uploads >= 1) && t.room.view?.stats().uploads >= 1,
      null,
      { timeout: 90_000 },
    );
    framesAtStart = await page.evaluate(() => [...Object.values(t.views), t.room.view].map((v) => v.stats().framesDrawn));
  });

  after(async () => {
    await browser?.close();
  });

  for (const backend of BACKENDS) {
    test(`a VideoReflection on ${backend}: every setter, setVideo and the listeners refuse bad input (thrown; setVideo rejects); the page's <video> is kept`, T, async () => {
      const results = await page.evaluate(async (b) => {
        const v = t.views[b];
        const eye = [0, 2, 6];
        const at = [0, 1.4, -4];
        const cyclic = {};
        cyclic.self = cyclic;
        const badFloor = JSON.parse(v.sceneJson());
        badFloor.floor.reflectivity = 3;
        const cases = [
          ['setMethod("mirror")', 'thrown', () => v.setMethod('mirror')],
          ['setMethod(1)', 'thrown', () => v.setMethod(1)],
          ['setMethod(null)', 'thrown', () => v.setMethod(null)],
          ['setMethod()', 'thrown', () => v.setMethod()],
          ['setCamera()', 'thrown', () => v.setCamera()],
          ['setCamera(null)', 'thrown', () => v.setCamera(null)],
          ['setCamera("front")', 'thrown', () => v.setCamera('front')],
          ['setCamera({ eye })', 'thrown', () => v.setCamera({ eye })],
          ['setCamera({ eye, lookAt }, lookAt)', 'thrown', () => v.setCamera({ eye, lookAt: at }, at)],
          ['setCamera([0, 2], lookAt)', 'thrown', () => v.setCamera([0, 2], at)],
          ['setCamera(["0", 2, 6], lookAt)', 'thrown', () => v.setCamera(['0', 2, 6], at)],
          ['setCamera([NaN, 2, 6], lookAt)', 'thrown', () => v.setCamera([NaN, 2, 6], at)],
          ['setCamera(eye, [0, Infinity, -4])', 'thrown', () => v.setCamera(eye, [0, Infinity, -4])],
          ['setCamera([1e30, 2, 6], lookAt)', 'thrown', () => v.setCamera([1e30, 2, 6], at)],
          ['setCamera(eye, eye)', 'thrown', () => v.setCamera(eye, eye)],
          ['setCamera(eye, straight up)', 'thrown', () => v.setCamera(eye, [0, 9, 6])],
          ['setCamera(eye, lookAt, 500)', 'thrown', () => v.setCamera(eye, at, 500)],
          ['setCamera(eye, lookAt, -10)', 'thrown', () => v.setCamera(eye, at, -10)],
          ['setCamera(eye, lookAt, NaN)', 'thrown', () => v.setCamera(eye, at, NaN)],
          ['setCamera(eye, lookAt, "50")', 'thrown', () => v.setCamera(eye, at, '50')],
          ['setCamera({ eye, lookAt, fovYDeg: "50" })', 'thrown', () => v.setCamera({ eye, lookAt: at, fovYDeg: '50' })],
          ...[2, -0.5, NaN, Infinity, 1e308, '0.5', null, undefined, true].map((x) => [`setReflectivity(${t.label(x)})`, 'thrown', () => v.setReflectivity(x)]),
          ...[1.5, -0.1, NaN, '0.3', null, true].map((x) => [`setRoughness(${t.label(x)})`, 'thrown', () => v.setRoughness(x)]),
          ...[2, -1, NaN, Infinity, true, '0.04', {}].map((x) => [`setFresnelF0(${t.label(x)})`, 'thrown', () => v.setFresnelF0(x)]),
          ...[0, -3, NaN, 1.5, 1e12, 4_000_001, Infinity, '20000', null, undefined].map((x) => [`setVertexBudget(${t.label(x)})`, 'thrown', () => v.setVertexBudget(x)]),
          ['setScene("{")', 'thrown', () => v.setScene('{')],
          ['setScene(\'{"room": 1}\')', 'thrown', () => v.setScene('{"room": 1}')],
          ['setScene(floor.reflectivity 3)', 'thrown', () => v.setScene(badFloor)],
          ['setScene(a cyclic object)', 'thrown', () => v.setScene(cyclic)],
          ['setScene(42)', 'thrown', () => v.setScene(42)],
          ['setScene(null)', 'thrown', () => v.setScene(null)],
          ['setScene([])', 'thrown', () => v.setScene([])],
          ['setScene()', 'thrown', () => v.setScene()],
          ...[[0, 0], [-1, 100], [1.5, 100], [NaN, 100], [1e300, 100], [100], 'big', 42, {}].map((x) => [`setSize(${x[0] !== x[0] ? '[NaN, 100]' : t.label(x)})`, 'thrown', () => v.setSize(x)]),
          ['resize(0, 100)', 'thrown', () => v.resize(0, 100)],
          ['resize(NaN, NaN)', 'thrown', () => v.resize(NaN, NaN)],
          ['resize("800", "600")', 'thrown', () => v.resize('800', '600')],
          ['resize()', 'thrown', () => v.resize()],
          ['addEventListener("frame", 42)', 'thrown', () => v.addEventListener('frame', 42)],
          // The declarations: a Promise that rejects, never a throw; nothing changes first.
          ['setVideo(42)', 'rejected', () => v.setVideo(42)],
          ['setVideo("")', 'rejected', () => v.setVideo('')],
          ['setVideo("   ")', 'rejected', () => v.setVideo('   ')],
          ['setVideo(null)', 'rejected', () => v.setVideo(null)],
          ['setVideo()', 'rejected', () => v.setVideo()],
          ['setVideo({})', 'rejected', () => v.setVideo({})],
          ['setVideo(a <canvas>)', 'rejected', () => v.setVideo(document.createElement('canvas'))],
          ["setVideo(a frame's <video>)", 'rejected', () => v.setVideo(t.foreign.createElement('video'))],
          ["setVideo(another document's <video>)", 'rejected', () => v.setVideo(t.inert.createElement('video'))],
          ['setVideo(a URL, 7)', 'rejected', () => v.setVideo('/tests/e2e/media/frame-numbers.webm', 7)],
          // A glTF scene: what is no file, a file that is not glTF, an address that fails.
          ...[42, null, undefined, {}, ''].map((x) => [`loadScene(${t.label(x)})`, 'rejected', () => v.loadScene(x)]),
          ['loadScene(three bytes)', 'rejected', () => v.loadScene(new Uint8Array([1, 2, 3]))],
          ['loadScene(a JSON scene)', 'rejected', () => v.loadScene(new Blob([v.sceneJson()]))],
          ['loadScene(a missing address)', 'rejected', () => v.loadScene('/www/scenes/missing.glb')],
        ];
        return t.run(cases, [v]);
      }, backend);
      assert.ok(results.length > 80, `${results.length} cases`);
      assert.deepEqual(refusals(results), []);

      // Switched to a URL and back: the component plays the URL in its own element, and the
      // page's <video> is left as it was (after the bad setVideo calls above too).
      const switched = await page.evaluate(async ([b, other]) => {
        const v = t.views[b];
        const before = t.page();
        const element = await t.bounded(v.setVideo(other));
        const own = { isClip: element === t.clip, page: t.page() };
        const back = await t.attempt(() => v.setVideo(t.clip));
        return { before, own, back: back.form, onClip: v.video === t.clip, page: t.page(), ownGone: !element.isConnected };
      }, [backend, OTHER_CLIP]);
      assert.equal(switched.own.isClip, false, 'a URL plays in the component\'s own element, not the page\'s');
      const clipOf = (state) => JSON.parse(state).clip;
      assert.deepEqual(clipOf(switched.own.page), clipOf(switched.before), 'the page\'s <video> is untouched while the URL plays');
      assert.deepEqual([switched.back, switched.onClip], ['resolved', true], 'back on the page\'s <video>, which has a frame');
      assert.equal(switched.ownGone, true, 'the component\'s own element is removed when it is left');
      assert.equal(switched.page, switched.before, 'the page\'s <video> is in the document, playing, with its src');
    });
  }

  test('a destroyed VideoReflection: every call refuses with kind input (thrown; setVideo rejects); its page <video> stays', T, async () => {
    const results = await page.evaluate(async (b) => {
      const spent = await t.api.createVideoReflection('#spare-' + b, { video: t.clip, backend: b });
      // Refused before it is destroyed: destroy() must still leave the page's <video> alone.
      const early = await t.run([
        ['setVideo(42) before destroy()', 'rejected', () => spent.setVideo(42)],
        ['setVideo("") before destroy()', 'rejected', () => spent.setVideo('')],
      ], [spent]);
      const cases = [
        ['destroy()', 'returned', () => spent.destroy()],
        ['destroy() again', 'returned', () => spent.destroy()],
        ['stop()', 'returned', () => spent.stop()],
        ['setMethod("geometric")', 'thrown', () => spent.setMethod('geometric')],
        ['setCamera({ eye, lookAt })', 'thrown', () => spent.setCamera({ eye: [0, 2, 6], lookAt: [0, 1.4, -4] })],
        ['setCamera(eye, lookAt, 50)', 'thrown', () => spent.setCamera([0, 2, 6], [0, 1.4, -4], 50)],
        ['setReflectivity(0.5)', 'thrown', () => spent.setReflectivity(0.5)],
        ['setRoughness(0.2)', 'thrown', () => spent.setRoughness(0.2)],
        ['setFresnelF0(0.04)', 'thrown', () => spent.setFresnelF0(0.04)],
        ['setFresnelF0(null)', 'thrown', () => spent.setFresnelF0(null)],
        ['setVertexBudget(20000)', 'thrown', () => spent.setVertexBudget(20000)],
        ['sceneJson()', 'thrown', () => spent.sceneJson()],
        ['setScene("{}")', 'thrown', () => spent.setScene('{}')],
        ['loadScene(the paper room)', 'rejected', () => spent.loadScene('/www/scenes/paper-room.glb')],
        ['setSize("fit")', 'thrown', () => spent.setSize('fit')],
        ['resize(100, 100)', 'thrown', () => spent.resize(100, 100)],
        ['stats()', 'thrown', () => spent.stats()],
        ['reflectionCornersPx()', 'thrown', () => spent.reflectionCornersPx()],
        ['screenCornersPx()', 'thrown', () => spent.screenCornersPx()],
        ['start()', 'thrown', () => spent.start()],
        ['renderFrame()', 'thrown', () => spent.renderFrame()],
        ...['backend', 'adapter', 'method', 'camera', 'reflectivity', 'roughness', 'fresnelF0', 'vertexBudget'].map((p) => [`.${p}`, 'thrown', () => spent[p]]),
        ['setVideo(the page\'s <video>)', 'rejected', () => spent.setVideo(t.clip)],
        ['setVideo(a URL)', 'rejected', () => spent.setVideo('/tests/e2e/media/frame-numbers.webm')],
        // What needs no renderer still answers.
        ...['methods', 'methodInfo', 'size', 'video', 'ready', 'destroyed', 'app'].map((p) => [`.${p}`, 'returned', () => spent[p]]),
        ['startupProfile()', 'returned', () => spent.startupProfile()],
      ];
      return { early, cases: await t.run(cases, []), video: spent.video === t.clip, destroyed: spent.destroyed };
    }, BACKENDS[0]);
    assert.deepEqual(refusals(results.early), []);
    assert.deepEqual(refusals(results.cases), []);
    assert.equal(results.destroyed, true);
    assert.equal(results.video, true, 'its video is still the page\'s');
  });

  test('<video-reflection>: bad properties and attributes are error events (kind input, the attribute named), never exceptions; the renderer and its values are kept', T, async () => {
    const results = await page.evaluate(async () => {
      const room = t.room;
      const view = room.view;
      const attributes = () => JSON.stringify(room.constructor.observedAttributes.map((a) => [a, room.getAttribute(a)]));
      const loose = document.createElement('video-reflection'); // never connected: no renderer
      const looseErrors = [];
      loose.addEventListener('error', (e) => looseErrors.push(e.detail));
      const ATTRIBUTES = { fresnelF0: 'fresnel-f0', vertexBudget: 'vertex-budget' };
      const property = (name, value) => [`room.${name} = ${t.label(value)}`, ATTRIBUTES[name] ?? name, () => { room[name] = value; }, true];
      const cases = [
        ...[2, -1, NaN, Infinity, '0.5', true].map((x) => property('reflectivity', x)),
        ...[1.5, -0.1, NaN, '0.3'].map((x) => property('roughness', x)),
        ...[2, true, 'shiny'].map((x) => property('fresnelF0', x)),
        ...[0, -1, 1.5, 1e12, NaN, '20000'].map((x) => property('vertexBudget', x)),
        ...[[0, 2, 6], 'front', { eye: [0, 2, 6] }, { eye: [NaN, 2, 6], lookAt: [0, 1.4, -4] }, { eye: [0, 2, 6], lookAt: [0, 2, 6] }, { eye: [0, 2, 6], lookAt: [0, 1.4, -4], fovYDeg: 500 }].map((x) => property('camera', x)),
        ...['big', [0, 0], [1.5, 2], [1e300, 1], [100], 42].map((x) => property('size', x)),
        ...['mirror', 42].map((x) => property('method', x)),
        property('backend', 'webgl'),
        property('backend', 42),
        property('src', 42),
        property('src', {}),
        property('scene', 42),
        property('scene', {}),
        ...[['reflectivity', '2'], ['reflectivity', 'x'], ['roughness', '-1'], ['fresnel-f0', 'NaN'], ['camera', '1,2 3'], ['size', '0x0'], ['vertex-budget', '0'], ['method', 'mirror'], ['backend', 'webgl']].map(([a, text]) => [`setAttribute("${a}", "${text}")`, a, () => room.setAttribute(a, text), false]),
      ];
      const out = [];
      for (const [name, attribute, call, keepsAttribute] of cases) {
        const before = { settings: t.settings(view), page: t.page(), attributes: attributes() };
        const n = window.roomErrors.length;
        const result = await t.attempt(call);
        const events = window.roomErrors.slice(n).map((d) => ({ kind: d.kind, attribute: d.attribute, message: d.message }));
        const changed = [];
        if (room.view !== view) changed.push('the renderer was replaced');
        if (t.settings(view) !== before.settings) changed.push(`the renderer's settings: ${before.settings.slice(0, 200)} -> ${t.settings(view).slice(0, 200)}`);
        if (t.page() !== before.page) changed.push(`the page: ${before.page} -> ${t.page()}`);
        if (keepsAttribute && attributes() !== before.attributes) changed.push(`the attributes: ${before.attributes} -> ${attributes()}`);
        out.push({ name, attribute, ...result, events, changed });
      }
      // The renderer's own values again (the bad attributes above stay as written).
      for (const a of ['reflectivity', 'roughness', 'fresnel-f0', 'camera', 'size', 'vertex-budget', 'backend']) room.removeAttribute(a);
      room.setAttribute('method', 'geometric');
      room.src = room.src; // eslint-disable-line no-self-assign -- a valid src clears its refusal's message
      room.scene = room.scene; // eslint-disable-line no-self-assign -- the same for the scene
      const message = room.shadowRoot.querySelector('.message');
      const cleared = message.hidden ? '' : message.textContent;
      const listener = await t.attempt(() => room.addEventListener('error', 42));
      // A detached element: the same refusals as events, no exception, no renderer.
      const detached = [];
      for (const [name, value] of [['reflectivity', 'abc'], ['roughness', NaN], ['camera', 'front'], ['size', 'big'], ['backend', 'webgl'], ['vertexBudget', true], ['src', 42]]) {
        const n = looseErrors.length;
        const result = await t.attempt(() => { loose[name] = value; });
        detached.push({ name, ...result, events: looseErrors.slice(n).map((d) => d.kind), attributes: loose.getAttributeNames() });
      }
      return { out, listener, detached, cleared, looseView: loose.view, sameView: room.view === view };
    });
    const problems = [];
    for (const r of results.out) {
      const what = `${r.name}: ${r.form}${r.message ? ` "${r.message}"` : ''}`;
      if (r.form !== 'returned') problems.push(`${what}; expected no exception`);
      if (r.events.length !== 1 || r.events[0].kind !== 'input' || r.events[0].attribute !== r.attribute) {
        problems.push(`${r.name}: error events ${JSON.stringify(r.events)}; expected one of kind input for ${r.attribute}`);
      }
      for (const change of r.changed) problems.push(`${r.name} changed ${change}`);
    }
    assert.deepEqual(problems, []);
    assert.deepEqual([results.listener.form, results.listener.kind], ['thrown', 'input'], `addEventListener("error", 42): ${JSON.stringify(results.listener)}`);
    for (const r of results.detached) {
      assert.equal(r.form, 'returned', `detached: ${r.name} threw ${r.message}`);
      assert.deepEqual(r.events, ['input'], `detached: ${r.name} is one error event of kind input`);
      assert.deepEqual(r.attributes, [], `detached: ${r.name} wrote no attribute`);
    }
    assert.equal(results.cleared, '', 'valid values again clear the messages of the refusals');
    assert.equal(results.looseView, null);
    assert.equal(results.sameView, true, 'the element kept its renderer');
  });

  test('the module\'s functions refuse bad arguments with kind input, rejected or thrown as declared; createVideoReflection makes nothing', T, async () => {
    const results = await page.evaluate(async (backends) => {
      const { api, clip } = t;
      const b = backends[0];
      const spare = '#spare-' + b;
      const create = (options) => api.createVideoReflection(spare, { backend: b, ...options });
      const cases = [
        ['createVideoReflection(42)', 'rejected', () => api.createVideoReflection(42)],
        ['createVideoReflection()', 'rejected', () => api.createVideoReflection()],
        ['createVideoReflection("#no-such-canvas")', 'rejected', () => api.createVideoReflection('#no-such-canvas')],
        ['createVideoReflection("##bad")', 'rejected', () => api.createVideoReflection('##bad')],
        ['createVideoReflection("#clip"), a <video>', 'rejected', () => api.createVideoReflection('#clip', { backend: b })],
        ['createVideoReflection(a detached <div>)', 'rejected', () => api.createVideoReflection(document.createElement('div'))],
        ["createVideoReflection(a frame's <canvas>)", 'rejected', () => api.createVideoReflection(t.foreign.createElement('canvas'), { backend: b })],
        ["createVideoReflection(another document's <canvas>)", 'rejected', () => api.createVideoReflection(t.inert.createElement('canvas'), { backend: b })],
        ['createVideoReflection(canvas, 42)', 'rejected', () => api.createVideoReflection(spare, 42)],
        ['createVideoReflection(canvas, "fit")', 'rejected', () => api.createVideoReflection(spare, 'fit')],
        ['createVideoReflection(canvas, [])', 'rejected', () => api.createVideoReflection(spare, [])],
        ...[42, '', {}, document.createElement('canvas'), t.foreign.createElement('video')].map((video) => [`options.video ${video?.localName ? `<${video.localName}>${video.ownerDocument === document ? '' : ' of a frame'}` : t.label(video)}`, 'rejected', () => create({ video })]),
        ...['webgl', '', 1].map((backend) => [`options.backend ${JSON.stringify(backend)}`, 'rejected', () => api.createVideoReflection(spare, { video: clip, backend })]),
        ...['mirror', 1].map((method) => [`options.method ${JSON.stringify(method)}`, 'rejected', () => create({ video: clip, method })]),
        ...['front', [0, 2, 6]].map((camera) => [`options.camera ${JSON.stringify(camera)}`, 'rejected', () => create({ video: clip, camera })]),
        ...['0.5', null, true].map((reflectivity) => [`options.reflectivity ${JSON.stringify(reflectivity)}`, 'rejected', () => create({ video: clip, reflectivity })]),
        ['options.roughness true', 'rejected', () => create({ video: clip, roughness: true })],
        ['options.fresnelF0 "0.04"', 'rejected', () => create({ video: clip, fresnelF0: '0.04' })],
        ...[0, -5, NaN, 1.5, 1e12, 4_000_001, '20000', null].map((vertexBudget) => [`options.vertexBudget ${t.label(vertexBudget)}`, 'rejected', () => create({ video: clip, vertexBudget })]),
        ...[42, []].map((scene) => [`options.scene ${JSON.stringify(scene)}`, 'rejected', () => create({ video: clip, scene })]),
        ...[[0, 0], 'big', [1e300, 10]].map((size) => [`options.size ${JSON.stringify(size)}`, 'rejected', () => create({ video: clip, size })]),
        ['options.autoplay "yes"', 'rejected', () => create({ video: clip, autoplay: 'yes' })],
        ['options.autostart 1', 'rejected', () => create({ video: clip, autostart: 1 })],
        ['options.onError "console"', 'rejected', () => create({ video: clip, onError: 'console' })],
        ...[42, ''].map((wasmUrl) => [`options.wasmUrl ${JSON.stringify(wasmUrl)}`, 'rejected', () => create({ video: clip, wasmUrl })]),
        // Values the renderer checks, once it has started: what it made is destroyed.
        ...backends.flatMap((backend) => [
          [`${backend}: options.camera with lookAt = eye`, 'rejected', () => api.createVideoReflection('#spare-' + backend, { video: clip, backend, camera: { eye: [0, 2, 6], lookAt: [0, 2, 6] } })],
          [`${backend}: options.reflectivity 2`, 'rejected', () => api.createVideoReflection('#spare-' + backend, { video: clip, backend, reflectivity: 2 })],
          [`${backend}: options.scene "{"`, 'rejected', () => api.createVideoReflection('#spare-' + backend, { video: clip, backend, scene: '{' })],
        ]),
        ['loadModule(42)', 'rejected', () => api.loadModule(42)],
        ['loadModule("")', 'rejected', () => api.loadModule('')],
        ['loadModule("http://[")', 'rejected', () => api.loadModule('http://[')],
        ['loadModule(undefined, "webgl")', 'rejected', () => api.loadModule(undefined, 'webgl')],
        ['loadModule(undefined, 1)', 'rejected', () => api.loadModule(undefined, 1)],
        ['methods()', 'resolved', () => api.methods()],
        ['paperViews()', 'resolved', () => api.paperViews()],
        ['explainVideoFailure(42, "x.webm")', 'rejected', () => api.explainVideoFailure(42, 'x.webm')],
        ['explainVideoFailure(null, "x.webm")', 'rejected', () => api.explainVideoFailure(null, 'x.webm')],
        ['explainVideoFailure(clip, 42)', 'rejected', () => api.explainVideoFailure(clip, 42)],
        ['explainVideoFailure(clip, "x.webm", 7)', 'rejected', () => api.explainVideoFailure(clip, 'x.webm', 7)],
        ['setVideoSource(42, "x.webm")', 'thrown', () => api.setVideoSource(42, 'x.webm')],
        ['setVideoSource(null, "x.webm")', 'thrown', () => api.setVideoSource(null, 'x.webm')],
        ["setVideoSource(a frame's <video>, \"x.webm\")", 'thrown', () => api.setVideoSource(t.foreign.createElement('video'), 'x.webm')],
        ...[42, '', null, undefined].map((src) => [`setVideoSource(clip, ${t.label(src)})`, 'thrown', () => api.setVideoSource(clip, src)]),
        ...[Object.create(null), undefined, Symbol('s'), { toString() { throw new Error('no'); } }].map((value, i) => [`errorText(odd value #${i})`, 'returned', () => api.errorText(value)]),
      ];
      return t.run(cases);
    }, BACKENDS);
    assert.ok(results.length > 70, `${results.length} cases`);
    assert.deepEqual(refusals(results), []);
  });

  test('after every refusal: each view and the element still draw, the page\'s <video> plays in the document with its src', T, async () => {
    const state = await page.evaluate(async () => {
      const all = [...Object.values(t.views), t.room.view];
      const frames = all.map((v) => v.stats().framesDrawn);
      const time = t.clip.currentTime;
      const deadline = performance.now() + 30_000;
      while (performance.now() < deadline && all.some((v, i) => v.stats().framesDrawn < frames[i] + 3)) await new Promise((r) => setTimeout(r, 50));
      while (performance.now() < deadline && t.clip.currentTime === time) await new Promise((r) => setTimeout(r, 50));
      return {
        drawn: all.map((v, i) => v.stats().framesDrawn - frames[i]),
        total: all.map((v) => v.stats().framesDrawn),
        clip: { connected: t.clip.isConnected, paused: t.clip.paused, src: t.clip.getAttribute('src'), advanced: t.clip.currentTime !== time, error: t.clip.error?.code ?? null },
        views: Object.values(t.views).map((v) => ({ backend: v.backend, video: v.video === t.clip, videoError: v.stats().videoError })),
      };
    });
    assert.deepEqual(state.clip, { connected: true, paused: false, src: CLIP, advanced: true, error: null }, 'the page\'s <video>');
    state.drawn.forEach((n, i) => assert.ok(n >= 3, `view ${i} drew ${n} frames in the last wait`));
    state.total.forEach((n, i) => assert.ok(n > framesAtStart[i], `view ${i}: ${framesAtStart[i]} frames at the start, ${n} now`));
    assert.deepEqual(state.views.map((v) => v.backend), BACKENDS.map((b) => ({ webgpu: 'WebGPU', webgl2: 'WebGL2' })[b]));
    for (const v of state.views) {
      assert.equal(v.video, true, `${v.backend}: fed by the page's <video>`);
      assert.equal(v.videoError, null, `${v.backend}: no video error`);
    }
    // Read back with the views stopped (the last frame stays on each canvas): one capture of
    // the page, cut into the canvases, is several times faster than one per canvas while three
    // renderers share the software GPU.
    const selectors = [...BACKENDS.map((b) => `#${b}`), '#room'];
    const boxes = await page.evaluate((list) => {
      for (const v of [...Object.values(t.views), t.room.view]) v.stop();
      return list.map((s) => {
        const r = document.querySelector(s).getBoundingClientRect();
        return { x: Math.round(r.x), y: Math.round(r.y), width: Math.round(r.width), height: Math.round(r.height) };
      });
    }, selectors);
    const png = await page.screenshot();
    saveScreenshot('component-api.png', png);
    const shot = decodePng(png);
    selectors.forEach((selector, i) => {
      const img = crop(shot, boxes[i]);
      const spread = brightness(img).std;
      assert.ok(spread > SCENE_SPREAD, `${selector}: a scene is drawn (brightness spread ${spread.toFixed(1)})`);
    });
    const problems = (await errors()).filter((e) => !/^console\.error: Failed to load resource/.test(e));
    assert.deepEqual(problems, [], 'no page error, console error or GPU error');
  });
});
