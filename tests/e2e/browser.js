// Shared set-up for the end-to-end tests: Debian's Chromium driven by playwright-core, with
// the flags of shared/PLATFORM.md. `webgpu` gives SwiftShader's WebGPU adapter; `webgl2`
// launches without --enable-unsafe-webgpu, so navigator.gpu exists but yields no adapter and
// the page must fall back to WebGL2 by itself.

import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { mkdirSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';
export const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const OUT_DIR = process.env.E2E_OUT ? path.resolve(process.env.E2E_OUT) : path.join(ROOT, 'target/e2e');

const COMMON = [
  '--enable-unsafe-swiftshader',
  '--enable-features=Vulkan',
  '--use-vulkan=swiftshader',
  '--use-angle=swiftshader',
  '--autoplay-policy=no-user-gesture-required',
  '--use-fake-ui-for-media-stream',
  '--use-fake-device-for-media-stream',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--no-first-run',
  '--disable-quic',
  '--disable-background-timer-throttling',
  '--disable-renderer-backgrounding',
  '--disable-backgrounding-occluded-windows',
];

export async function launch(backend) {
  const args = backend === 'webgpu' ? ['--enable-unsafe-webgpu', ...COMMON] : COMMON;
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args });
}

/** A browser with WebGL switched off and no WebGPU adapter: nothing to draw with. */
export async function launchWithout3d() {
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args: [...COMMON, '--disable-webgl', '--disable-3d-apis'] });
}

/** Decodes a PNG buffer to { width, height, data: RGBA Uint8Array }. */
export function decodePng(buffer) {
  const png = PNG.sync.read(buffer);
  return { width: png.width, height: png.height, data: png.data };
}

export function saveScreenshot(name, buffer) {
  mkdirSync(OUT_DIR, { recursive: true });
  const file = path.join(OUT_DIR, name);
  writeFileSync(file, buffer);
  return file;
}

/** Mean absolute difference of RGB over the pixels of `mask(x, y)`, 0..255. */
export function meanDiff(a, b, mask) {
  let sum = 0;
  let n = 0;
  for (let y = 0; y < a.height; y += 1) {
    for (let x = 0; x < a.width; x += 1) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * a.width + x);
      sum += Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
      n += 3;
    }
  }
  return n ? sum / n : 0;
}

/** Mean RGB brightness and its spread over `mask`. */
export function brightness(img, mask) {
  let sum = 0;
  let sq = 0;
  let n = 0;
  for (let y = 0; y < img.height; y += 1) {
    for (let x = 0; x < img.width; x += 1) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * img.width + x);
      const v = (img.data[i] + img.data[i + 1] + img.data[i + 2]) / 3;
      sum += v;
      sq += v * v;
      n += 1;
    }
  }
  const mean = n ? sum / n : 0;
  return { mean, std: n ? Math.sqrt(Math.max(0, sq / n - mean * mean)) : 0, n };
}

/** Whether (x, y) is inside the convex polygon `poly` ([[x, y], ...]) shrunk by `margin` px. */
export function insidePolygon(poly, margin = 0) {
  const n = poly.length;
  // Signed area tells the winding.
  let area = 0;
  for (let i = 0; i < n; i += 1) {
    const [x0, y0] = poly[i];
    const [x1, y1] = poly[(i + 1) % n];
    area += x0 * y1 - x1 * y0;
  }
  const sign = Math.sign(area) || 1;
  const edges = poly.map(([x0, y0], i) => {
    const [x1, y1] = poly[(i + 1) % n];
    const len = Math.hypot(x1 - x0, y1 - y0) || 1;
    return { x0, y0, dx: (x1 - x0) / len, dy: (y1 - y0) / len };
  });
  return (x, y) => {
    const px = x + 0.5;
    const py = y + 0.5;
    return edges.every((e) => sign * (e.dx * (py - e.y0) - e.dy * (px - e.x0)) >= margin);
  };
}

// --- stability instrumentation (canvas.test.js, soak.mjs) ---------------------------------

/**
 * An init script (`page.addInitScript(countGpuObjects)`) that counts the GPU objects the page
 * holds: WebGPU textures, buffers, query sets and bind groups; WebGL2 textures, buffers,
 * framebuffers, renderbuffers, vertex arrays, samplers and queries. An object is live from
 * its create call until it is destroyed or deleted, or (WebGPU: wgpu drops its textures and
 * buffers without `destroy()`, leaving them to the garbage collector) until it is collected,
 * so measure after a forced GC (`gpuFigures`). It also tracks the texels of live textures
 * and renderbuffers (WebGPU: the descriptor's size; WebGL2: level 0 of texStorage2D,
 * texImage2D and renderbufferStorage) as a measure of GPU memory, and records WebGPU
 * uncaptured (validation, out-of-memory) errors. Read by `window.__gpuObjects()` and
 * `window.__gpuErrors`.
 */
export function countGpuObjects() {
  const live = new Map(); // kind -> Map(id -> texels)
  const ids = new WeakMap(); // object -> [kind, id]
  const errors = [];
  let next = 0;
  const registry = new FinalizationRegistry(([kind, id]) => live.get(kind)?.delete(id));
  const created = (kind, object, texels = 0) => {
    if (!object || typeof object !== 'object') return object;
    next += 1;
    ids.set(object, [kind, next]);
    if (!live.has(kind)) live.set(kind, new Map());
    live.get(kind).set(next, texels);
    registry.register(object, [kind, next]);
    return object;
  };
  const released = (object) => {
    const entry = object && ids.get(object);
    if (entry) live.get(entry[0])?.delete(entry[1]);
  };
  const setTexels = (object, texels) => {
    const entry = object && ids.get(object);
    if (entry && live.get(entry[0])?.has(entry[1])) live.get(entry[0]).set(entry[1], texels);
  };
  const wrap = (proto, name, replace) => {
    const original = proto && proto[name];
    if (typeof original === 'function') proto[name] = replace(original);
  };
  if (globalThis.GPUDevice) {
    const texels = (d) => {
      const s = d?.size;
      if (!s) return 0;
      if (Array.isArray(s) || typeof s[Symbol.iterator] === 'function') {
        const [w = 1, h = 1, l = 1] = [...s];
        return w * h * l;
      }
      return (s.width ?? 1) * (s.height ?? 1) * (s.depthOrArrayLayers ?? 1);
    };
    wrap(GPUDevice.prototype, 'createTexture', (f) => function (d) { return created('texture', f.call(this, d), texels(d)); });
    for (const [name, kind] of [['createBuffer', 'buffer'], ['createQuerySet', 'querySet'], ['createBindGroup', 'bindGroup']]) {
      wrap(GPUDevice.prototype, name, (f) => function (...a) { return created(kind, f.apply(this, a)); });
    }
    for (const proto of [GPUTexture.prototype, GPUBuffer.prototype, globalThis.GPUQuerySet?.prototype]) {
      wrap(proto, 'destroy', (f) => function (...a) { released(this); return f.apply(this, a); });
    }
    wrap(GPUAdapter.prototype, 'requestDevice', (f) => async function (...a) {
      const device = await f.apply(this, a);
      device.addEventListener('uncapturederror', (e) => errors.push(String(e.error?.message || e.error)));
      return device;
    });
  }
  if (globalThis.WebGL2RenderingContext) {
    const proto = WebGL2RenderingContext.prototype;
    for (const kind of ['Texture', 'Buffer', 'Framebuffer', 'Renderbuffer', 'VertexArray', 'Sampler', 'Query']) {
      wrap(proto, `create${kind}`, (f) => function () { return created(kind.toLowerCase(), f.call(this)); });
      wrap(proto, `delete${kind}`, (f) => function (o) { released(o); return f.call(this, o); });
    }
    // Texels: what is bound where, per context.
    const bound = new WeakMap(); // gl -> { unit, textures: Map('unit:target' -> texture), renderbuffer }
    const state = (gl) => {
      if (!bound.has(gl)) bound.set(gl, { unit: 0, textures: new Map(), renderbuffer: null });
      return bound.get(gl);
    };
    wrap(proto, 'activeTexture', (f) => function (unit) { state(this).unit = unit; return f.call(this, unit); });
    wrap(proto, 'bindTexture', (f) => function (target, t) { state(this).textures.set(`${state(this).unit}:${target}`, t); return f.call(this, target, t); });
    wrap(proto, 'bindRenderbuffer', (f) => function (target, r) { state(this).renderbuffer = r; return f.call(this, target, r); });
    const boundTexture = (gl, target) => {
      // Cube faces are bound as TEXTURE_CUBE_MAP.
      const t = target >= 0x8515 && target <= 0x851a ? 0x8513 : target;
      return state(gl).textures.get(`${state(gl).unit}:${t}`);
    };
    wrap(proto, 'texStorage2D', (f) => function (target, levels, format, w, h) { setTexels(boundTexture(this, target), w * h); return f.apply(this, arguments); });
    wrap(proto, 'texStorage3D', (f) => function (target, levels, format, w, h, d) { setTexels(boundTexture(this, target), w * h * d); return f.apply(this, arguments); });
    wrap(proto, 'texImage2D', (f) => function (target, level, format, w, h) {
      if (level === 0 && arguments.length >= 9) setTexels(boundTexture(this, target), w * h);
      return f.apply(this, arguments);
    });
    wrap(proto, 'renderbufferStorage', (f) => function (target, format, w, h) { setTexels(state(this).renderbuffer, w * h); return f.apply(this, arguments); });
    wrap(proto, 'renderbufferStorageMultisample', (f) => function (target, samples, format, w, h) { setTexels(state(this).renderbuffer, w * h * Math.max(1, samples)); return f.apply(this, arguments); });
  }
  window.__gpuErrors = errors;
  window.__gpuObjects = () => {
    const out = { texels: 0 };
    for (const [kind, objects] of live) {
      out[kind] = objects.size;
      for (const t of objects.values()) out.texels += t;
    }
    return out;
  };
}

/**
 * The page's JS heap from a heap snapshot (CDP HeapProfiler.takeHeapSnapshot, about 0.7 s
 * for this page): `objects`, the self sizes of JavaScript values (objects, arrays, closures,
 * strings, numbers, shapes), and `code`, compiled code and its metadata. V8's used-heap figure
 * counts both, and `code` grows for minutes as more functions are optimised (this page draws
 * only a few frames a second on a software GPU), so a leak of values is told by `objects`.
 */
export async function heapBreakdown(cdp) {
  const chunks = [];
  const collect = (e) => chunks.push(e.chunk);
  cdp.on('HeapProfiler.addHeapSnapshotChunk', collect);
  try {
    await cdp.send('HeapProfiler.takeHeapSnapshot', { reportProgress: false });
  } finally {
    cdp.off('HeapProfiler.addHeapSnapshotChunk', collect);
  }
  const snapshot = JSON.parse(chunks.join(''));
  const fields = snapshot.snapshot.meta.node_fields;
  const types = snapshot.snapshot.meta.node_types[0];
  const [type, size] = [fields.indexOf('type'), fields.indexOf('self_size')];
  const out = { objects: 0, code: 0 };
  for (let i = 0; i < snapshot.nodes.length; i += fields.length) {
    const t = types[snapshot.nodes[i + type]];
    if (t === 'code') out.code += snapshot.nodes[i + size];
    // 'native' is Blink's and the wasm memory's (measured on its own); the rest are values.
    else if (t !== 'native' && t !== 'synthetic' && t !== 'hidden') out.objects += snapshot.nodes[i + size];
  }
  return out;
}

/**
 * Memory and GPU objects of a page made with `countGpuObjects`, after forced garbage
 * collections (twice, with a task between for the finalizers): `{ jsHeap, jsObjects, jsCode,
 * wasm, gpu }` with `jsHeap` V8's used heap (CDP Runtime.getHeapUsage), `jsObjects` and
 * `jsCode` as `heapBreakdown`, `wasm` the module's linear memory (`stats().wasmMemoryBytes`)
 * and `gpu` as `window.__gpuObjects()`. `cdp` is `page.context().newCDPSession(page)`; `expr`
 * evaluates to the VideoReflection.
 */
export async function gpuFigures(page, cdp, expr = 'window.videoReflection.view') {
  for (let i = 0; i < 2; i += 1) {
    await cdp.send('HeapProfiler.collectGarbage');
    await cdpEvaluate(cdp, 'new Promise((resolve) => setTimeout(resolve, 50))');
  }
  const { usedSize } = await cdp.send('Runtime.getHeapUsage');
  const heap = await heapBreakdown(cdp);
  const figures = await cdpEvaluate(cdp, `({ wasm: ${expr}.stats().wasmMemoryBytes, gpu: window.__gpuObjects() })`);
  return { jsHeap: usedSize, jsObjects: heap.objects, jsCode: heap.code, ...figures };
}

/**
 * Evaluates `expression` in the page through CDP and returns its value (promises awaited).
 * For measurements: the same text each time reuses one compiled script, where
 * playwright's `page.evaluate` leaves a little of its own on the heap per call (measured:
 * about 40 kB over 30 calls), which would read as the page's growth.
 */
export async function cdpEvaluate(cdp, expression) {
  const { result, exceptionDetails } = await cdp.send('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true });
  if (exceptionDetails) throw new Error(`${expression}: ${exceptionDetails.exception?.description || exceptionDetails.text}`);
  return result.value;
}

/**
 * Collects what a page reports going wrong: page errors, console errors, WebGL/WebGPU
 * warnings about invalid calls, and (read at the time of the call) WebGPU uncaptured errors
 * from `countGpuObjects`. Returns `async () => [messages]`.
 */
export function watchErrors(page) {
  const problems = [];
  page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
  page.on('console', (m) => {
    const text = m.text();
    if (m.type() === 'error' || /GL_INVALID|INVALID_(VALUE|OPERATION|ENUM|FRAMEBUFFER)|validation/i.test(text)) {
      problems.push(`console.${m.type()}: ${text}`);
    }
  });
  return async () => {
    const gpu = await page.evaluate(() => window.__gpuErrors || []).catch(() => []);
    return [...problems, ...gpu.map((e) => `GPU uncaptured error: ${e}`)];
  };
}

/**
 * Makes the page hidden or visible as a background tab would be: headless Chromium keeps
 * every page visible whatever CDP says (window minimised, Page.setWebLifecycleState, focus
 * emulation: checked), so this overrides document.hidden and document.visibilityState and
 * fires visibilitychange, which is what the page's code reads.
 */
export async function setPageHidden(page, hidden) {
  await page.evaluate((h) => {
    if (h) {
      Object.defineProperty(document, 'hidden', { configurable: true, get: () => true });
      Object.defineProperty(document, 'visibilityState', { configurable: true, get: () => 'hidden' });
    } else {
      delete document.hidden;
      delete document.visibilityState;
    }
    document.dispatchEvent(new Event('visibilitychange'));
  }, hidden);
}

/**
 * Opens the demo page at `url` with `countGpuObjects` and `watchErrors` installed and waits
 * for its first frame; resolves to { page, cdp, errors } (errors: as `watchErrors`).
 */
export async function openDemo(browser, url, viewport = { width: 640, height: 400 }) {
  const page = await browser.newPage({ viewport, deviceScaleFactor: 1 });
  await page.addInitScript(countGpuObjects);
  const errors = watchErrors(page);
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === '1' || document.body.dataset.error, null, { timeout: 90_000 });
  const error = await page.evaluate(() => document.body.dataset.error);
  if (error) {
    await page.close();
    throw new Error(`the page reported: ${error}`);
  }
  const cdp = await page.context().newCDPSession(page);
  return { page, cdp, errors };
}

/**
 * The demo's canvas as pixels (decodePng's), with the panel hidden (H) while it is taken so
 * it covers nothing; saved as `name` under OUT_DIR when given.
 */
export async function canvasPixels(page, name) {
  const hidden = await page.evaluate(() => document.body.classList.contains('hide-ui'));
  if (!hidden) await page.keyboard.press('h');
  await waitFrames(page, 2);
  const png = await page.locator('#scene').screenshot();
  if (!hidden) await page.keyboard.press('h');
  if (name) saveScreenshot(name, png);
  return decodePng(png);
}

/** Waits until `n` more frames have been drawn by the VideoReflection `expr` evaluates to. */
export async function waitFrames(page, n = 2, expr = 'window.videoReflection.view', timeout = 60_000) {
  const start = await page.evaluate(`${expr}.stats().framesDrawn`);
  await page.waitForFunction(`${expr}.stats().framesDrawn >= ${start + n}`, null, { timeout });
}

/** The median, the mean of the two middle values for an even count (as the lab's). */
export function median(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const mid = Math.floor(sorted.length / 2);
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}

/**
 * `gpuFigures` `n` times, `frames` frames apart, and the median of each figure: a single
 * reading of a small heap moves by a few percent with JIT code and GC timing.
 */
export async function medianFigures(page, cdp, n = 3, frames = 5, expr = 'window.videoReflection.view') {
  const samples = [];
  for (let i = 0; i < n; i += 1) {
    if (i) await waitFrames(page, frames, expr);
    samples.push(await gpuFigures(page, cdp, expr));
  }
  const kinds = new Set(samples.flatMap((s) => Object.keys(s.gpu)));
  return {
    jsHeap: median(samples.map((s) => s.jsHeap)),
    jsObjects: median(samples.map((s) => s.jsObjects)),
    jsCode: median(samples.map((s) => s.jsCode)),
    wasm: median(samples.map((s) => s.wasm)),
    gpu: Object.fromEntries([...kinds].map((k) => [k, median(samples.map((s) => s.gpu[k] ?? 0))])),
  };
}
