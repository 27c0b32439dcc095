// video-reflection: the embeddable component. A room with a video screen on its back wall
// and the video's reflection on a glossy floor, drawn by WebGPU (or WebGL2 where WebGPU is
// missing) from a Rust/wasm renderer.
//
//   import { createVideoReflection } from './www/video-reflection.js';
//   const view = await createVideoReflection(canvas, { video: 'clip.webm', method: 'geometric' });
//   view.setReflectivity(0.6);
//   view.destroy();
//
// Types: video-reflection.d.ts beside this file. Every call checks its arguments: a bad one
// is refused with an Error naming the argument or scene field at fault, thrown (or, where the
// call returns a Promise, rejected), and nothing changes, the page's own <video> included.
// Every error thrown or rejected with has a `kind` (ErrorKind in the .d.ts, src/web/errors.rs's
// ErrorKind): 'input' for a bad argument or a destroyed instance. Failures while running (a
// video that does not load, a lost GPU context) are reported as 'error' / 'videoerror' events
// and through options.onError; the scene keeps drawing where it can.

import { errorText, failure, inputError, rejected, shown, withKind } from './errors.js';

export { errorText };

// The renderer comes in two builds (make web): WebGPU only, several times smaller, and one
// with the WebGL2 backend too. A page loads the one its browser can use. The imports and the
// .wasm addresses are literal so that a bundler (Vite, Rollup, webpack) sees both builds,
// emits each as a chunk of its own with its .wasm, and still loads only one.
const BUILDS = {
  webgpu: {
    glue: () => import('./pkg-webgpu/video_reflection.js'),
    wasm: () => new URL('./pkg-webgpu/video_reflection_bg.wasm', import.meta.url),
  },
  full: {
    glue: () => import('./pkg/video_reflection.js'),
    wasm: () => new URL('./pkg/video_reflection_bg.wasm', import.meta.url),
  },
};
const BACKENDS = ['webgpu', 'webgl2'];
const MAX_VERTEX_BUDGET = 4_000_000; // src/scene.rs, MAX_VERTEX_BUDGET
const glues = {}; // name -> Promise of the build's JavaScript glue (imported, not initialised)
const builds = {}; // name -> Promise of the initialised module
const loadTimes = {}; // name -> { requested, chosen, ready }: performance.now() of its first load
let current = null; // the module loaded last, for methods() and paperViews()
let autoBuild = null; // the build for the best backend, decided once

// --- errors and argument checks ------------------------------------------------------------

/** An element of another document (a frame's, or one made by DOMImplementation). */
function foreignElement(value) {
  return value !== null && typeof value === 'object' && value.nodeType === 1 && (!(value instanceof Element) || value.ownerDocument !== document);
}

/** `value`, which must be a number (NaN and numbers out of range are the renderer's to refuse,
 * by name); anything else is refused here rather than converted (null would read as 0). */
function numberArg(name, value) {
  if (typeof value !== 'number') throw inputError(`${name} must be a number, got ${shown(value)}`);
  return value;
}

/** The vertex budget: a whole number in [1, MAX_VERTEX_BUDGET]. */
function vertexBudgetArg(value) {
  if (typeof value !== 'number' || !Number.isInteger(value) || value < 1 || value > MAX_VERTEX_BUDGET) {
    throw inputError(`vertexBudget is ${shown(value)}, not a whole number of vertices in [1, ${MAX_VERTEX_BUDGET}]`);
  }
  return value;
}

/** What `source` (named `what` in messages) is as a video: 'element' (a <video> of this
 * page), 'stream' (a MediaStream) or 'url' (a non-empty string); anything else is refused. */
function videoSourceKind(what, source) {
  if (foreignElement(source)) throw inputError(`${what} is an element of another document (${shown(source)}); give one of this page`);
  if (source instanceof HTMLVideoElement) return 'element';
  if (typeof MediaStream !== 'undefined' && source instanceof MediaStream) return 'stream';
  if (typeof source === 'string' && source.trim()) return 'url';
  throw inputError(`${what} must be a <video> element, a URL string or a MediaStream, got ${shown(source)}`);
}

/** loadModule's arguments, checked. */
function checkModuleArgs(wasmUrl, backend) {
  if (backend !== undefined && backend !== null && !BACKENDS.includes(backend)) {
    throw inputError(`backend must be "webgpu" or "webgl2" (or left out: the best available), got ${shown(backend)}`);
  }
  if (wasmUrl === undefined || wasmUrl === null) return;
  if (!(wasmUrl instanceof URL) && !(typeof wasmUrl === 'string' && wasmUrl.trim())) {
    throw inputError(`wasmUrl must be the .wasm file's address (a string or URL), got ${shown(wasmUrl)}`);
  }
  try {
    new URL(wasmUrl, document.baseURI); // eslint-disable-line no-new
  } catch {
    throw inputError(`wasmUrl ${shown(String(wasmUrl))} is not a valid address`);
  }
}

/** createVideoReflection's options, checked for their types before anything starts (the
 * renderer checks the values' ranges, naming them): `{ options, videoKind }`, the options ({}
 * for none) and what options.video is (videoSourceKind's answer, null for none). */
function checkOptions(options) {
  if (options === undefined || options === null) return { options: {}, videoKind: null };
  if (typeof options !== 'object' || Array.isArray(options)) {
    throw inputError(`createVideoReflection's options must be an object, got ${shown(options)}`);
  }
  const check = (name, ok, what) => {
    const value = options[name];
    if (value !== undefined && !ok(value)) throw inputError(`options.${name} must be ${what}, got ${shown(value)}`);
  };
  const videoKind = options.video === undefined || options.video === null ? null : videoSourceKind('options.video', options.video);
  checkModuleArgs(options.wasmUrl, options.backend);
  check('method', (m) => typeof m === 'string', 'a method name (a string)');
  check('glossyEstimate', (e) => e === 'area-light' || e === 'sampled-lobe', "'area-light' or 'sampled-lobe'");
  check('camera', (c) => c !== null && typeof c === 'object' && !Array.isArray(c), 'a camera { eye, lookAt, fovYDeg? }');
  for (const name of ['reflectivity', 'roughness']) if (options[name] !== undefined) numberArg(`options.${name}`, options[name]);
  if (options.fresnelF0 !== undefined && options.fresnelF0 !== null) numberArg('options.fresnelF0', options.fresnelF0);
  if (options.vertexBudget !== undefined) vertexBudgetArg(options.vertexBudget);
  check('scene', (s) => typeof s === 'string' || (s !== null && typeof s === 'object' && !Array.isArray(s)), 'JSON text or an object of the scene\'s shape');
  toSize(options.size);
  check('autoplay', (b) => typeof b === 'boolean', 'true or false');
  check('autostart', (b) => typeof b === 'boolean', 'true or false');
  check('onError', (f) => typeof f === 'function' || f === null, 'a function');
  return { options, videoKind };
}

function glue(build) {
  glues[build] ??= BUILDS[build].glue().catch((err) => {
    delete glues[build];
    throw err;
  });
  return glues[build];
}

async function webgpuAdapterAvailable() {
  try {
    return Boolean(navigator.gpu && (await navigator.gpu.requestAdapter()));
  } catch {
    return false;
  }
}

/** The build for `backend`: WebGPU-only where WebGPU is asked for or the browser gives an
 * adapter; the one with WebGL2 otherwise, or when the page names its own wasm file. */
async function buildFor(backend, wasmUrl) {
  if (wasmUrl || backend === 'webgl2') return 'full';
  if (backend === 'webgpu') return 'webgpu';
  if (!autoBuild) {
    // The first adapter starts the browser's GPU side, the longest wait before the module can
    // load; the WebGPU build's glue, the likely one and small, loads meanwhile.
    if (navigator.gpu) glue('webgpu').catch(() => {});
    autoBuild = webgpuAdapterAvailable().then((available) => (available ? 'webgpu' : 'full'));
  }
  return autoBuild;
}

/** Loads and initialises the wasm module for `backend` ('webgpu', 'webgl2' or the best one)
 * once (later calls for the same build share the first load); resolves to the module. */
export async function loadModule(wasmUrl, backend) {
  checkModuleArgs(wasmUrl, backend);
  const requested = performance.now();
  const build = await buildFor(backend ?? undefined, wasmUrl ?? undefined);
  loadTimes[build] ??= { requested, chosen: performance.now(), ready: null };
  builds[build] ??= (async () => {
    // The .wasm downloads (and compiles, streaming) beside the glue script, not after it.
    const wasm = fetch(wasmUrl || BUILDS[build].wasm());
    wasm.catch(() => {}); // a failure is reported by the init that awaits it
    const module = await glue(build);
    await module.default({ module_or_path: wasm });
    loadTimes[build].ready ??= performance.now();
    return module;
  })().catch((err) => {
    delete builds[build];
    delete loadTimes[build];
    // The renderer cannot start ('gpu': see ErrorKind).
    throw failure('gpu', `could not load the WebAssembly module: ${errorText(err)}`);
  });
  current = await builds[build];
  return current;
}

/** The bytes of an ArrayBuffer, a typed array or a Blob, else null. */
async function bytesOf(source) {
  if (source instanceof ArrayBuffer) return new Uint8Array(source);
  if (ArrayBuffer.isView(source)) return new Uint8Array(source.buffer, source.byteOffset, source.byteLength);
  if (typeof Blob !== 'undefined' && source instanceof Blob) return new Uint8Array(await source.arrayBuffer());
  return null;
}

/** The bytes at `address`; a failure rejects with kind 'input', naming `what`. */
async function fetchBytes(address, what) {
  let response;
  try {
    response = await fetch(address);
  } catch (err) {
    throw inputError(`${what} ${shown(address)} could not be fetched: ${errorText(err)}`);
  }
  if (!response.ok) throw inputError(`${what} ${shown(address)} could not be fetched: HTTP ${response.status} ${response.statusText}`.trim());
  return new Uint8Array(await response.arrayBuffer());
}

/** Whether `file` (a File) is a glTF scene, binary or JSON, by its name or its type: what
 * loadScene takes as the scene among a list of files, and the page routes to loadScene. */
export function isGltfFile(file) {
  return /\.(glb|gltf)$/i.test(file?.name ?? '') || ['model/gltf-binary', 'model/gltf+json'].includes(file?.type);
}

/** Whether `bytes` start as a .glb does. */
function isGlb(bytes) {
  return bytes.length >= 4 && String.fromCharCode(...bytes.subarray(0, 4)) === 'glTF';
}

/** The buffers and the images a .gltf's JSON names by URI, `{ buffers, images }`, data: URIs
 * left out; nothing when it is not JSON (the renderer then says what is wrong). */
function gltfUris(bytes) {
  let document;
  try {
    document = JSON.parse(new TextDecoder().decode(bytes));
  } catch {
    return [];
  }
  const listed = (key) => {
    const uris = (Array.isArray(document?.[key]) ? document[key] : []).map((b) => b?.uri);
    return [...new Set(uris.filter((u) => typeof u === 'string' && !u.startsWith('data:')))];
  };
  return { buffers: listed('buffers'), images: listed('images') };
}

// The renderer's layers (src/scene/images.rs): at most this side, and all of them together at
// most this many bytes, the side halved until they fit.
const MAX_LAYER_SIDE = 1024;
const MAX_LAYER_BYTES = 64 << 20;

/**
 * The base colour images of a glTF file, decoded by the browser as the renderer takes them:
 * `[{ index, width, height, pixels }]` (sRGB RGBA8, no colour conversion, the colour of every
 * texel as the file has it whatever its alpha), or `{ index, error }` for an image the browser
 * cannot decode (its materials then show their colour factor, and the summary's notes say
 * so). One at a time, each shrunk as it is decoded to the largest side the layers can have
 * for this many images, so that the pixels kept stay within the layers' budget however large
 * the files' images are.
 */
async function decodeImages(App, bytes, files) {
  const listed = App.gltfImages(bytes, files);
  let side = MAX_LAYER_SIDE;
  while (side > 1 && (listed.length + 1) * side * side * 4 > MAX_LAYER_BYTES) side /= 2;
  const reader = texelReader();
  const decoded = [];
  const options = { colorSpaceConversion: 'none', premultiplyAlpha: 'none', imageOrientation: 'none' };
  try {
    for (const { index, mimeType, bytes: encoded } of listed) {
      let bitmap;
      try {
        bitmap = await createImageBitmap(new Blob([encoded], mimeType ? { type: mimeType } : {}), options);
        const scale = side / Math.max(bitmap.width, bitmap.height);
        if (scale < 1) {
          const full = bitmap;
          bitmap = await createImageBitmap(full, {
            ...options,
            resizeWidth: Math.max(1, Math.round(full.width * scale)),
            resizeHeight: Math.max(1, Math.round(full.height * scale)),
            resizeQuality: 'high',
          });
          full.close();
        }
        decoded.push({ index, width: bitmap.width, height: bitmap.height, pixels: reader.read(bitmap) });
      } catch (err) {
        decoded.push({ index, error: `the browser cannot decode it: ${errorText(err)}` });
      } finally {
        bitmap?.close();
      }
    }
  } finally {
    reader.close();
  }
  return decoded;
}

/**
 * Reads a bitmap's texels, rows top first. Through a WebGL2 texture read back, which keeps
 * the colour of a texel whose alpha is 0 (the renderer draws no alpha, so such a texel shows
 * its colour, as natively); a 2D canvas, where WebGL2 is missing, keeps its colour
 * premultiplied and would give it black.
 */
function texelReader() {
  let gl = null;
  try {
    gl = new OffscreenCanvas(1, 1).getContext('webgl2');
  } catch {
    // no WebGL2: the canvas below
  }
  const viaWebGl = (bitmap) => {
    const { width, height } = bitmap;
    const texture = gl.createTexture();
    const framebuffer = gl.createFramebuffer();
    try {
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
      gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
      gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, bitmap);
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) return null;
      // The texture's first row (the image's top) is the framebuffer's row 0, read first.
      const pixels = new Uint8Array(width * height * 4);
      gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      return gl.getError() === gl.NO_ERROR ? pixels : null;
    } finally {
      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.deleteFramebuffer(framebuffer);
      gl.deleteTexture(texture);
    }
  };
  return {
    read(bitmap) {
      const pixels = gl && !gl.isContextLost() ? viaWebGl(bitmap) : null;
      if (pixels) return pixels;
      const { width, height } = bitmap;
      const context = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true });
      context.drawImage(bitmap, 0, 0);
      return context.getImageData(0, 0, width, height).data;
    },
    close() {
      gl?.getExtension('WEBGL_lose_context')?.loseContext();
    },
  };
}

/** The reflection methods' names, in their panel order (needs the module loaded). */
export async function methods() {
  return methodInfo((current ?? (await loadModule())).App).map((m) => m.name);
}

/** Every method of the build's registry: { name, label, description, variant, roughFloor },
 * in panel order; variant is { family, familyLabel, label } for one of a family's variants,
 * or null; roughFloor whether it draws a rough floor as such. */
function methodInfo(App) {
  const variantInfo = (v) => v && { family: String(v.family), familyLabel: String(v.familyLabel), label: String(v.label) };
  return Array.from(App.methods(), (m) => ({ name: String(m.name), label: String(m.label), description: String(m.description), variant: variantInfo(m.variant), roughFloor: Boolean(m.roughFloor) }));
}

/** The paper's two views, as the benchmark measures them: [{ key, eye, lookAt }]. */
export async function paperViews() {
  const { App } = current ?? (await loadModule());
  return Array.from(App.paperViews(), (v) => ({ key: v.key, eye: Array.from(v.eye), lookAt: Array.from(v.lookAt) }));
}

const MEDIA_ERRORS = {
  1: 'loading was aborted',
  2: 'a network error interrupted the download',
  3: 'the video could not be decoded',
  4: 'the format or the address is not supported',
};

function isCrossOrigin(url) {
  if (url.protocol === 'blob:' || url.protocol === 'data:') return false;
  return url.origin !== window.location.origin;
}

/**
 * Why `video` failed to load `src`, in words a user can act on. Probes the address with
 * fetch to tell a refused cross-origin request from an unreachable server, a missing file
 * and a format the browser cannot play. `name` names a blob: or data: source (a dropped
 * file's name), whose address means nothing to a user.
 */
export async function explainVideoFailure(video, src, name = '') {
  if (!(video instanceof HTMLVideoElement)) throw inputError(`explainVideoFailure needs the <video> element that failed, got ${shown(video)}`);
  if (typeof src !== 'string') throw inputError(`explainVideoFailure's src must be the address (a string), got ${shown(src)}`);
  if (name !== null && typeof name !== 'string') throw inputError(`explainVideoFailure's name must be a string, got ${shown(name)}`);
  name ??= '';
  const code = video?.error?.code;
  // The browser's own words, where it gives any (Chromium: "DEMUXER_ERROR_NO_SUPPORTED_STREAMS:
  // FFmpegDemuxer: no supported streams"), name the codec or container at fault.
  const said = video?.error?.message ? ` (the browser says: ${video.error.message})` : '';
  const what = (MEDIA_ERRORS[code] || (code ? `media error ${code}` : 'it did not load')) + said;
  let url;
  try {
    url = new URL(src, window.location.href);
  } catch {
    return `"${src}" is not a valid address.`;
  }
  if (url.protocol === 'blob:' || url.protocol === 'data:') {
    return `${name ? `"${name}"` : 'The video'} could not be played: ${what}. Try a WebM (VP8/VP9/AV1) or MP4 (H.264) file.`;
  }
  if (url.protocol !== 'http:' && url.protocol !== 'https:') {
    return `The address ${url} uses ${url.protocol}, which a web page cannot load a video from: use http or https.`;
  }
  if (window.location.protocol === 'https:' && url.protocol === 'http:') {
    return `This page is served over https, so the browser refuses the plain-http address ${url} (mixed content): use an https address.`;
  }
  const probe = async (mode) => {
    const controller = new AbortController();
    const timer = setTimeout(() => controller.abort(), 8000);
    try {
      const response = await fetch(url, { mode, cache: 'no-store', signal: controller.signal });
      return response;
    } finally {
      clearTimeout(timer);
      controller.abort(); // only the headers are needed
    }
  };
  try {
    const response = await probe('cors');
    if (!response.ok) {
      return `The server answered ${response.status}${response.statusText ? ` ${response.statusText}` : ''} for ${url}: check the address.`;
    }
    const type = response.headers.get('content-type') || 'unknown type';
    return `${url} was found (${type}), but this browser cannot play it: ${what}. Use WebM (VP8/VP9/AV1) or MP4 (H.264).`;
  } catch {
    // A network error, or a cross-origin answer without CORS approval: tell them apart.
  }
  if (isCrossOrigin(url)) {
    try {
      await probe('no-cors');
      return (
        `The server at ${url.origin} does not allow other sites to use its video: its answer has no ` +
        'Access-Control-Allow-Origin header, so the browser will not let WebGPU/WebGL read the frames. ' +
        'Download the video and open it as a local file, or serve it with "Access-Control-Allow-Origin: *".'
      );
    } catch {
      // unreachable as well
    }
  }
  return `Could not reach ${url}: the server is down, the address is wrong, or the network is offline.`;
}

/** A hidden <video> that stays rendered (Chromium pauses muted autoplay video it does not render). */
function hiddenVideo() {
  const video = document.createElement('video');
  video.muted = true;
  video.loop = true;
  video.playsInline = true;
  video.autoplay = true;
  video.preload = 'auto';
  video.setAttribute('aria-hidden', 'true');
  video.tabIndex = -1;
  Object.assign(video.style, {
    position: 'fixed',
    left: '0',
    top: '0',
    width: '1px',
    height: '1px',
    opacity: '0',
    pointerEvents: 'none',
    zIndex: '-1',
  });
  document.body.append(video);
  return video;
}

/** Points `video` at `src`, asking for CORS where the address is on another origin. */
export function setVideoSource(video, src) {
  if (!(video instanceof HTMLVideoElement)) throw inputError(`setVideoSource needs a <video> element, got ${shown(video)}`);
  if (typeof src !== 'string' || !src.trim()) throw inputError(`setVideoSource's src must be a video's address (a non-empty string), got ${shown(src)}`);
  let url = null;
  try {
    url = new URL(src, window.location.href);
  } catch {
    // left to the element, which reports an error
  }
  if (url && isCrossOrigin(url)) video.crossOrigin = 'anonymous';
  else video.removeAttribute('crossorigin');
  video.srcObject = null;
  video.src = src;
  video.load();
}

const HISTORY = 240; // frames kept for the frame-time graph and the rates

/** 'fit' or [width, height]: whole pixels, at least 1 (more than the adapter allows is
 * clamped to its limit when drawn; past 2^53 a number is no longer whole and is refused). */
function toSize(size) {
  if (size === undefined || size === null || size === 'fit') return 'fit';
  if (Array.isArray(size) && size.length === 2 && size.every((n) => Number.isSafeInteger(n) && n > 0)) {
    return [size[0], size[1]];
  }
  throw inputError(`size must be "fit" or [width, height] in whole pixels, got ${shown(size)}`);
}

/** A renderer on one canvas. Create with createVideoReflection(). */
export class VideoReflection extends EventTarget {
  #app = null;
  #canvas;
  #video;
  #ownsVideo;
  #options;
  #raf = 0;
  #running = false;
  #destroyed = false;
  #fatal = null;
  #lost = false;
  #rebuilding = null;
  #size = 'fit';
  #observer = null;
  #listeners = new AbortController();
  #videoListeners = new AbortController();
  #samples = []; // { t, ms, uploads, presented }
  #firstFrame = false;
  /** performance.now() after the first frame drawn, at the animation frame after it (the
   * browser has shown it), and after the first frame with a video frame. */
  #firstFrameAt = null;
  #firstFrameShownAt = null;
  #firstVideoFrameAt = null;
  /** The start-up's earlier steps: { requested, chosen, ready } of the module, App.startupMarks(). */
  #loadTime;
  #createMarks;
  /** The app whose methods are all built, and whether a build is scheduled. */
  #allBuiltFor = null;
  #buildScheduled = false;
  #videoSrc = '';
  #videoName = '';
  #sceneFile = null; // { bytes, files } of the glTF scene loadScene drew, for a rebuild after a loss
  /** The wasm module's App class, of the build this instance runs on. */
  #App;
  #videoFailed = false;
  #uploadError = null;

  /** Use createVideoReflection(). */
  constructor(canvas, video, ownsVideo, options, src = '', App, loadTime = null) {
    super();
    this.#App = App;
    this.#loadTime = loadTime;
    this.#videoSrc = src;
    this.#canvas = canvas;
    this.#video = video;
    this.#ownsVideo = ownsVideo;
    this.#options = options;
  }

  async _start(app) {
    this.#app = app;
    this.#createMarks = app.startupMarks();
    const o = this.#options;
    this.#size = toSize(o.size);
    if (o.scene !== undefined) this.setScene(o.scene);
    if (o.method !== undefined) this.setMethod(o.method);
    if (o.camera !== undefined) this.setCamera(o.camera);
    if (o.reflectivity !== undefined) this.setReflectivity(o.reflectivity);
    if (o.roughness !== undefined) this.setRoughness(o.roughness);
    if (o.glossyEstimate !== undefined) this.setGlossyEstimate(o.glossyEstimate);
    if (o.fresnelF0 !== undefined) this.setFresnelF0(o.fresnelF0);
    if (o.vertexBudget !== undefined) this.setVertexBudget(o.vertexBudget);
    const signal = this.#listeners.signal;
    this.#canvas.addEventListener(
      'webglcontextlost',
      (event) => {
        event.preventDefault(); // lets the browser restore it
        this.#lost = true;
        this.#stopLoop();
        this.#report('The WebGL context was lost; waiting for the browser to restore it…', null, false, 'context');
      },
      { signal },
    );
    this.#canvas.addEventListener(
      'webglcontextrestored',
      () => {
        if (this.#lost && !this.#destroyed) this.#rebuild('the WebGL context was restored');
      },
      { signal },
    );
    // A hidden tab draws nothing and uploads no video frame: browsers throttle
    // requestAnimationFrame there, but not all stop it, and each frame would copy a video
    // frame nobody sees. The loop resumes when the tab is visible again.
    document.addEventListener(
      'visibilitychange',
      () => {
        if (document.hidden) this.#stopLoop();
        else if (this.#running && this.#app) this.start();
      },
      { signal },
    );
    this.#watchVideo();
    this.#applySize();
    if (o.autoplay !== false) this.#play();
    if (o.autostart !== false) this.start();
  }

  // --- errors -------------------------------------------------------------

  // kind: 'video' (the video failed; drawing goes on), 'context' (GPU context lost or being
  // restored), 'gpu' (drawing failed), 'internal' (a bug: the renderer stopped).
  #report(message, error, fatal, kind) {
    if (fatal) this.#fatal = message;
    const detail = { message, error, fatal, kind };
    this.dispatchEvent(new CustomEvent('error', { detail }));
    if (this.#options.onError) {
      try {
        this.#options.onError(message, detail);
      } catch (err) {
        console.error(err);
      }
    } else {
      console.error(`video-reflection: ${message}`);
    }
  }

  #alive() {
    if (this.#destroyed) throw inputError('this VideoReflection was destroyed; create a new one');
    if (!this.#app) throw failure('context', 'the renderer is restarting; try again in a moment');
    return this.#app;
  }

  // The listeners are EventTarget's; a refused listener or options says its kind too.
  addEventListener(type, listener, options) {
    try {
      super.addEventListener(type, listener, options);
    } catch (err) {
      throw withKind(err, 'input');
    }
  }

  removeEventListener(type, listener, options) {
    try {
      super.removeEventListener(type, listener, options);
    } catch (err) {
      throw withKind(err, 'input');
    }
  }

  // --- video --------------------------------------------------------------

  #watchVideo() {
    this.#videoListeners.abort();
    this.#videoListeners = new AbortController();
    const video = this.#video;
    const signal = this.#videoListeners.signal;
    this.#videoFailed = false;
    const source = () => this.#videoSrc || video.currentSrc || video.getAttribute('src') || '';
    const onError = async () => {
      if (this.#videoFailed || !video.error) return;
      this.#videoFailed = true;
      const src = source();
      const message = src
        ? await explainVideoFailure(video, src, this.#videoName)
        : `The video could not be played: ${MEDIA_ERRORS[video.error.code] || 'unknown error'}.`;
      if (signal.aborted) return;
      const detail = { message, src };
      this.dispatchEvent(new CustomEvent('videoerror', { detail }));
      this.#report(`${message} The room is still drawn; the screen keeps its last picture.`, video.error, false, 'video');
    };
    video.addEventListener('error', onError, { signal });
    if (video.error) queueMicrotask(onError);
    video.addEventListener(
      'loadeddata',
      () => {
        this.#videoFailed = false;
        this.dispatchEvent(new CustomEvent('videoready', { detail: { src: source() } }));
      },
      { signal },
    );
  }

  #play() {
    const video = this.#video;
    const p = video.play?.();
    if (p && p.catch) {
      p.catch((err) => {
        if (err?.name === 'AbortError' || video.error) return; // a new load, or reported as 'error'
        // NotAllowedError (autoplay refused): start on the first gesture.
        const gesture = new AbortController();
        const retry = () => {
          gesture.abort();
          video.play().catch(() => {});
        };
        window.addEventListener('pointerdown', retry, { signal: gesture.signal });
        window.addEventListener('keydown', retry, { signal: gesture.signal });
        this.#listeners.signal.addEventListener('abort', () => gesture.abort());
      });
    }
  }

  /** The <video> element feeding the screen. */
  get video() {
    return this.#video;
  }

  /**
   * Switches the video: a <video> element (yours: its playback is yours to control), a URL
   * (played in the component's own hidden element), or a MediaStream (e.g. a webcam's).
   * Resolves once the video has a frame; rejects with a specific explanation otherwise (kind
   * 'video'). A bad argument or a destroyed instance rejects (kind 'input') before anything
   * changes: the video shown, and a page's own <video> is never paused, emptied or removed.
   */
  setVideo(source, name = '') {
    let app;
    let type;
    try {
      app = this.#alive();
      type = videoSourceKind("setVideo's source", source);
      if (name !== null && typeof name !== 'string') throw inputError(`setVideo's name must be a string, got ${shown(name)}`);
    } catch (err) {
      return rejected(err);
    }
    // Checked: from here on nothing throws. #ownsVideo is true only while #video is the
    // component's own hidden element.
    this.#videoName = name ?? '';
    let element;
    if (type === 'element') {
      element = source;
      if (element !== this.#video) {
        this.#dropOwnedVideo();
        this.#ownsVideo = false;
        this.#videoSrc = '';
      }
    } else {
      element = this.#ownsVideo ? this.#video : hiddenVideo();
      this.#ownsVideo = true;
      if (type === 'stream') {
        element.removeAttribute('src');
        element.srcObject = source;
        this.#videoSrc = '';
      } else {
        this.#videoSrc = source.trim();
        setVideoSource(element, this.#videoSrc);
      }
    }
    this.#video = element;
    app.setVideo(element);
    this.#watchVideo();
    const ready = new Promise((resolve, reject) => {
      if (element.readyState >= 2) {
        resolve(element);
        return;
      }
      const signal = this.#videoListeners.signal;
      this.addEventListener('videoready', () => resolve(element), { once: true, signal });
      this.addEventListener('videoerror', (e) => reject(failure('video', e.detail.message)), { once: true, signal });
    });
    ready.catch(() => {}); // also reported as an event; callers may ignore the promise
    this.#play();
    return ready;
  }

  #dropOwnedVideo() {
    if (!this.#ownsVideo || !this.#video) return;
    const video = this.#video;
    video.pause();
    video.removeAttribute('src');
    video.srcObject = null;
    video.load();
    video.remove();
  }

  // --- size ---------------------------------------------------------------

  /** 'fit' (the canvas's CSS size times devicePixelRatio, followed) or [width, height]. */
  setSize(size) {
    this.#alive();
    this.#size = toSize(size);
    this.#applySize();
  }

  /** Same as setSize([width, height]). */
  resize(width, height) {
    this.setSize([width, height]);
  }

  get size() {
    return this.#size === 'fit' ? 'fit' : [...this.#size];
  }

  #applySize() {
    if (this.#observer) {
      this.#observer.disconnect();
      this.#observer = null;
    }
    if (this.#size === 'fit') {
      const update = () => {
        if (!this.#app || this.#lost) return;
        const dpr = window.devicePixelRatio || 1;
        const max = this.#app.maxSize();
        const w = Math.min(max, Math.max(1, Math.round(this.#canvas.clientWidth * dpr)));
        const h = Math.min(max, Math.max(1, Math.round(this.#canvas.clientHeight * dpr)));
        this.#app.resize(w, h);
      };
      update();
      if (typeof ResizeObserver === 'function') {
        this.#observer = new ResizeObserver(update);
        this.#observer.observe(this.#canvas);
      }
    } else if (this.#app && !this.#lost) {
      // Clamped here too: App.resize takes 32-bit sizes, which a larger number would wrap.
      const max = this.#app.maxSize();
      this.#app.resize(Math.min(max, this.#size[0]), Math.min(max, this.#size[1]));
    }
  }

  // --- the loop -------------------------------------------------------------

  /**
   * Starts drawing, once per animation frame (createVideoReflection starts it). While the tab
   * is hidden nothing is drawn or uploaded; drawing resumes when it is visible again.
   */
  start() {
    this.#alive();
    this.#running = true;
    // While hidden it only marks the loop running; visibilitychange starts it.
    if (!this.#raf && !this.#fatal && !this.#lost && !document.hidden) this.#raf = requestAnimationFrame((t) => this.#frame(t));
  }

  /** Stops drawing; the last frame stays on the canvas. */
  stop() {
    this.#running = false;
    this.#stopLoop();
  }

  #stopLoop() {
    if (this.#raf) cancelAnimationFrame(this.#raf);
    this.#raf = 0;
  }

  /** Draws one frame now. */
  renderFrame() {
    const app = this.#alive();
    const t0 = performance.now();
    try {
      app.frame();
    } catch (err) {
      throw withKind(err, 'internal'); // the renderer's say 'context' or 'gpu'; a trap is a bug
    }
    const ms = performance.now() - t0;
    const s = this.#samples;
    const uploads = app.uploads();
    s.push({ t: t0, ms, uploads, presented: app.videoFramesPresented() });
    if (s.length > HISTORY) s.splice(0, s.length - HISTORY);
    const t1 = t0 + ms;
    if (this.#firstFrameAt === null) {
      this.#firstFrameAt = t1;
      requestAnimationFrame(() => {
        this.#firstFrameShownAt = performance.now();
      });
    }
    if (uploads > 0) this.#firstVideoFrameAt ??= t1;
    if (this.#allBuiltFor !== app) this.#buildNextMethodSoon(app);
    if (!this.#firstFrame) {
      this.#firstFrame = true;
      this.dispatchEvent(new CustomEvent('ready'));
    }
    this.dispatchEvent(new CustomEvent('frame'));
    const uploadError = app.videoError() ?? null;
    if (uploadError !== this.#uploadError) {
      this.#uploadError = uploadError;
      // A video that failed to load was reported by its 'error' event already.
      if (uploadError && !this.#video.error) this.#report(`The video's frames cannot be used: ${uploadError}`, null, false, 'video');
    }
  }

  /** Whether a frame has been drawn (the 'ready' event has fired). */
  get ready() {
    return this.#firstFrame;
  }

  /**
   * Where this view's start-up went, each a performance.now() time (ms since navigation),
   * null where not reached yet: see StartupProfile in video-reflection.d.ts.
   */
  startupProfile() {
    const wasm = performance
      .getEntriesByType('resource')
      .filter((e) => e.name.endsWith('.wasm'))
      .sort((a, b) => a.startTime - b.startTime)[0];
    return {
      moduleRequested: this.#loadTime?.requested ?? null,
      buildChosen: this.#loadTime?.chosen ?? null,
      wasmFetched: wasm ? wasm.responseEnd : null,
      moduleReady: this.#loadTime?.ready ?? null,
      connected: this.#createMarks?.connected ?? null,
      rendererBuilt: this.#createMarks?.rendererBuilt ?? null,
      firstFrame: this.#firstFrameAt,
      firstFrameShown: this.#firstFrameShownAt,
      firstVideoFrame: this.#firstVideoFrameAt,
    };
  }

  #frame() {
    this.#raf = 0;
    if (!this.#running || this.#destroyed || this.#fatal || this.#lost || !this.#app || document.hidden) return;
    try {
      this.renderFrame();
    } catch (err) {
      const text = errorText(err);
      if (err instanceof WebAssembly.RuntimeError) {
        this.#report(`The renderer stopped on an internal error (${text}); reload the page.`, err, true, 'internal');
        return;
      }
      // The renderer's errors say their kind (src/web/errors.rs, ErrorKind).
      if (err?.kind === 'context') {
        this.#report(`${text}; restarting the renderer…`, err, false, 'context');
        this.#rebuild('the GPU device was lost');
        return;
      }
      this.#report(`Drawing failed: ${text}`, err, true, 'gpu');
      return;
    }
    this.#raf = requestAnimationFrame((t) => this.#frame(t));
  }

  // The methods not shown are built between frames, one after each frame, so that the first
  // frame waits for none of them and, soon after, a switch to any costs nothing.
  #buildNextMethodSoon(app) {
    if (this.#buildScheduled) return;
    this.#buildScheduled = true;
    setTimeout(() => {
      this.#buildScheduled = false;
      if (this.#destroyed || this.#fatal || this.#lost || this.#app !== app) return;
      try {
        if (!app.buildNextMethod()) this.#allBuiltFor = app;
      } catch (err) {
        this.#stopLoop();
        this.#report(`The renderer stopped on an internal error (${errorText(err)}); reload the page.`, err, true, 'internal');
      }
    }, 0);
  }

  #rebuild(why) {
    if (this.#rebuilding) return this.#rebuilding;
    const old = this.#app;
    let state = null;
    try {
      // The same backend again: a canvas keeps its kind of context for life, so a restored
      // WebGL2 canvas need not ask for a WebGPU adapter first.
      state = { method: old.method(), glossyEstimate: old.glossyEstimate(), scene: old.sceneJson(), sceneFile: this.#sceneFile, backend: old.backend().toLowerCase() };
    } catch {
      // keep the defaults
    }
    this.#app = null;
    this.#stopLoop();
    try {
      old.destroy();
    } catch {
      // its GPU objects belonged to the lost context anyway
    }
    this.#rebuilding = this.#App.create(this.#canvas, this.#video, this.#options.backend || state?.backend || undefined)
      .then((app) => {
        if (this.#destroyed) {
          app.destroy();
          return;
        }
        this.#app = app;
        this.#lost = false;
        if (state) {
          try {
            // A glTF scene has no JSON of its triangles: read again from its bytes, with the
            // camera and the floor's settings of the JSON.
            const file = state.sceneFile;
            if (file) app.loadSceneGltf(file.bytes, state.scene, file.files, file.images);
            else app.setScene(state.scene);
          } catch {
            // the new app's default scene
          }
          // Apart from the scene: a scene that failed again keeps the method and the estimate.
          for (const restore of [() => app.setMethod(state.method), () => app.setGlossyEstimate(state.glossyEstimate)]) {
            try {
              restore();
            } catch {
              // the new app's default
            }
          }
        }
        this.#applySize();
        this.dispatchEvent(new CustomEvent('restored', { detail: { why } }));
        if (this.#running) this.start();
      })
      .catch((err) => this.#report(`Could not restart the renderer after ${why}: ${errorText(err)}`, err, true, 'context'))
      .finally(() => {
        this.#rebuilding = null;
      });
    return this.#rebuilding;
  }

  // --- the scene ------------------------------------------------------------

  get backend() {
    return this.#alive().backend();
  }

  get adapter() {
    return this.#alive().adapterName();
  }

  /** The method names, in panel order. */
  get methods() {
    return methodInfo(this.#App).map((m) => m.name);
  }

  /** Every method with its label and one-line description, in panel order. */
  get methodInfo() {
    return methodInfo(this.#App);
  }

  get method() {
    return this.#alive().method();
  }

  /** The methods that cannot draw the current scene, each with why: { name: reason }. */
  get declinedMethods() {
    return Object.fromEntries(Object.entries(this.#alive().declinedMethods()).map(([k, v]) => [k, String(v)]));
  }

  /** 'none', 'stencil', 'geometric', … (see .methods); effective on the next frame. */
  setMethod(name) {
    const app = this.#alive();
    if (typeof name !== 'string') throw inputError(`setMethod takes a method name (a string), got ${shown(name)}`);
    app.setMethod(name);
  }

  /** { eye: [x, y, z], lookAt: [x, y, z], fovYDeg, near, far } */
  get camera() {
    return this.#alive().camera();
  }

  /** setCamera({ eye, lookAt, fovYDeg? }) or setCamera(eye, lookAt, fovYDeg?). */
  setCamera(eyeOrCamera, lookAt, fovYDeg) {
    const app = this.#alive();
    let [eye, at, fov] = [eyeOrCamera, lookAt, fovYDeg];
    if (eyeOrCamera !== null && typeof eyeOrCamera === 'object' && !Array.isArray(eyeOrCamera) && !ArrayBuffer.isView(eyeOrCamera)) {
      if (lookAt !== undefined || fovYDeg !== undefined) {
        throw inputError('setCamera takes a camera { eye, lookAt, fovYDeg? } or eye, lookAt and fovYDeg, not both');
      }
      ({ eye, lookAt: at, fovYDeg: fov } = eyeOrCamera);
    }
    // The renderer checks eye and lookAt (three finite numbers each, apart, not a vertical
    // view) and the field of view's range, naming them; a number is not made of another type.
    if (fov !== undefined && fov !== null) numberArg('fovYDeg', fov);
    app.setCamera(eye, at, fov ?? undefined);
  }

  get reflectivity() {
    return this.#alive().reflectivity();
  }

  /** The floor's reflectivity, in [0, 1]. */
  setReflectivity(value) {
    const app = this.#alive();
    app.setReflectivity(numberArg('reflectivity', value));
  }

  get roughness() {
    return this.#alive().roughness();
  }

  /** The floor's GGX roughness, in [0, 1]: 0 is a mirror. Only the methods whose
   * MethodInfo.roughFloor is set (`geometric` and every `texture@…`) draw it rough; the others
   * keep a mirror floor. Only uniforms change (no meshes are rebuilt). A value that is not a
   * number, NaN or outside [0, 1] throws (kind 'input') and changes nothing, and so does a
   * rough floor the method shown declines (`geometric` under several screens). */
  setRoughness(value) {
    const app = this.#alive();
    app.setRoughness(numberArg('roughness', value));
  }

  /** How `geometric` draws a rough floor: 'area-light' (the default: the screen as an LTC
   * area light, the cheaper) or 'sampled-lobe' (32 directions of the lobe, the reference). */
  get glossyEstimate() {
    return this.#alive().glossyEstimate();
  }

  /** See glossyEstimate; another value throws (kind 'input') and changes nothing. */
  setGlossyEstimate(name) {
    const app = this.#alive();
    if (typeof name !== 'string') throw inputError(`setGlossyEstimate takes 'area-light' or 'sampled-lobe', got ${shown(name)}`);
    app.setGlossyEstimate(name);
  }

  /** Schlick's reflectance at normal incidence, or null when Fresnel is off (the floor
   * reflects its reflectivity at every angle). */
  get fresnelF0() {
    return this.#alive().fresnelF0() ?? null;
  }

  /** Turns Schlick's Fresnel on with this F0 in [0, 1] (0.04: polished stone), or off with
   * null (or undefined). */
  setFresnelF0(value) {
    const app = this.#alive();
    app.setFresnelF0(value === null || value === undefined ? undefined : numberArg('fresnelF0', value));
  }

  get vertexBudget() {
    return this.#alive().vertexBudget();
  }

  /** About how many vertices the scene has: a whole number in [1, 4,000,000] (the paper's
   * is 10,494); anything else throws (kind 'input') and changes nothing. */
  setVertexBudget(n) {
    const app = this.#alive();
    app.setVertexBudget(vertexBudgetArg(n));
  }

  /** The scene as JSON text. */
  sceneJson() {
    return this.#alive().sceneJson();
  }

  /** Replaces the scene: JSON text or an object of the same shape. */
  setScene(scene) {
    const app = this.#alive();
    let text = scene;
    if (scene !== null && typeof scene === 'object' && !Array.isArray(scene)) {
      try {
        text = JSON.stringify(scene);
      } catch (err) {
        throw inputError(`the scene cannot be written as JSON: ${errorText(err)}`);
      }
    }
    if (typeof text !== 'string') throw inputError(`setScene takes JSON text or an object of the scene's shape, got ${shown(scene)}`);
    app.setScene(text);
    this.#sceneFile = null;
  }

  /**
   * Replaces the scene by a glTF 2.0 file: a .glb, or a .gltf with the buffers it names, as
   * an address (string or URL; a .gltf's buffers are then fetched from beside it), an
   * ArrayBuffer, a typed array, a Blob or a File (its buffers in `files`, `{ uri: bytes }`),
   * or a list of files (the .gltf or .glb among them is the scene, the others its files). Its
   * screens play the video; its mirror reflects them; its light and camera are used. Resolves
   * with `{ screens, mirrors, vertices, notes }`: the names of the screen and mirror drawn,
   * the vertices, what was left out. Rejects, the previous scene kept, with kind 'input' and a
   * message naming what is wrong (the address that failed, the part of the file at fault).
   */
  async loadScene(source, files) {
    this.#alive();
    // Several files (a .gltf dropped with its .bin): the .gltf or .glb among them is the scene,
    // the others the files it names.
    if (Array.isArray(source) || (typeof FileList !== 'undefined' && source instanceof FileList)) {
      const all = [...source];
      const notFile = all.find((f) => typeof Blob === 'undefined' || !(f instanceof Blob) || typeof f.name !== 'string');
      if (notFile !== undefined) throw inputError(`loadScene's list of files holds ${shown(notFile)}, not a File`);
      const scene = all.find(isGltfFile);
      if (!scene) throw inputError(`loadScene was given ${all.length} files and none is a .gltf or a .glb: ${all.map((f) => shown(f?.name)).join(', ')}`);
      files = { ...Object.fromEntries(all.filter((f) => f !== scene).map((f) => [f.name, f])), ...(files ?? {}) };
      source = scene;
    }
    if (files !== undefined && (files === null || typeof files !== 'object')) throw inputError(`loadScene's files are an object of { uri: bytes }, got ${shown(files)}`);
    let bytes;
    let base = null; // where a fetched .gltf's relative URIs resolve
    if (source instanceof ArrayBuffer || ArrayBuffer.isView(source) || (typeof Blob !== 'undefined' && source instanceof Blob)) bytes = await bytesOf(source);
    else if (typeof source === 'string' || source instanceof URL) {
      const address = String(source).trim();
      if (!address) throw inputError("loadScene's address is empty");
      bytes = await fetchBytes(address, 'the scene');
      base = new URL(address, document.baseURI);
    } else {
      throw inputError(`loadScene takes a glTF file: an address, an ArrayBuffer, a typed array, a Blob or a File, or a list of files, got ${shown(source)}`);
    }
    const named = {};
    for (const [uri, contents] of Object.entries(files ?? {})) {
      const got = await bytesOf(contents);
      if (!got) throw inputError(`loadScene's file ${shown(uri)} is not bytes (an ArrayBuffer, a typed array or a Blob)`);
      // A copy: kept for a rebuild after a loss, whatever the caller does with its buffer.
      named[uri] = got.slice();
    }
    // A .gltf fetched from an address: the files it names by relative URI, from beside it.
    // A buffer that fails fails the scene; an image that fails is left out (a normal map, or
    // the screen's poster, is not drawn; the import refuses by name a drawn one it lacks).
    if (base && !isGlb(bytes)) {
      const uris = gltfUris(bytes);
      for (const uri of [...uris.buffers, ...uris.images]) {
        if (uri in named) continue;
        let address;
        try {
          address = new URL(uri, base).href;
        } catch {
          throw inputError(`the scene names the file ${shown(uri)}, which is no address`);
        }
        try {
          named[uri] = await fetchBytes(address, `the scene's file ${shown(uri)}`);
        } catch (err) {
          if (uris.buffers.includes(uri)) throw err;
        }
      }
    }
    const images = await decodeImages(this.#App, bytes, named);
    // Checked again after the waits: destroyed meanwhile, nothing is drawn.
    const app = this.#alive();
    const summary = app.loadSceneGltf(bytes, undefined, named, images);
    this.#sceneFile = { bytes: bytes.slice(), files: named, images };
    return summary;
  }

  /** The reflection points of the screen's corners in drawing-buffer pixels, or null. */
  reflectionCornersPx() {
    return this.#alive().reflectionCornersPx() ?? null;
  }

  /** The screen's corners in drawing-buffer pixels, or null. */
  screenCornersPx() {
    return this.#alive().screenCornersPx() ?? null;
  }

  /**
   * Live figures: the App's snapshot (backend, adapter, method, width, height, vertexCount,
   * vertexBudget, reflectivity, roughness, fresnelF0 (null when off), framesDrawn, uploads,
   * prefilters (video frames prefiltered for a rough floor: at most one per new video frame,
   * none while the floor is a mirror), videoFramesPresented, videoError) plus
   * fps, frameMs (mean time between frames), frameTimes (the last frames' intervals, ms),
   * uploadsPerSecond and videoFramesPerSecond over the last second.
   */
  stats() {
    const base = this.#alive().stats();
    const s = this.#samples;
    const out = { ...base, fps: 0, frameMs: 0, frameTimes: [], uploadsPerSecond: 0, videoFramesPerSecond: 0 };
    for (let i = 1; i < s.length; i += 1) out.frameTimes.push(s[i].t - s[i - 1].t);
    if (s.length >= 2) {
      const last = s[s.length - 1];
      let first = s.length - 2;
      while (first > 0 && last.t - s[first - 1].t <= 1000) first -= 1;
      const a = s[first];
      const dt = (last.t - a.t) / 1000;
      if (dt > 0) {
        out.fps = (s.length - 1 - first) / dt;
        out.frameMs = (dt * 1000) / (s.length - 1 - first);
        out.uploadsPerSecond = Math.max(0, last.uploads - a.uploads) / dt;
        out.videoFramesPerSecond = Math.max(0, last.presented - a.presented) / dt;
      }
    }
    return out;
  }

  /** The underlying wasm App (advanced use; do not destroy it yourself). */
  get app() {
    return this.#app;
  }

  get destroyed() {
    return this.#destroyed;
  }

  /** Frees the GPU resources, listeners and the component's own video. Idempotent. */
  destroy() {
    if (this.#destroyed) return;
    this.#destroyed = true;
    this.stop();
    this.#listeners.abort();
    this.#videoListeners.abort();
    if (this.#observer) this.#observer.disconnect();
    this.#observer = null;
    const app = this.#app;
    this.#app = null;
    if (app) {
      try {
        app.destroy();
      } catch {
        // already gone
      }
    }
    this.#dropOwnedVideo();
    this.#samples = [];
  }
}

/**
 * Creates the renderer on `canvas` (an element or a selector).
 * options.video: a <video> element, a URL, or a MediaStream (default: none: a grey screen
 * until setVideo); backend: 'webgpu' | 'webgl2' (default: WebGPU when the browser gives an
 * adapter, else WebGL2); method, camera, reflectivity, roughness, fresnelF0 (null: off),
 * vertexBudget, scene: initial values;
 * size: 'fit' (default) or [width, height]; autoplay (default true): play the video;
 * autostart (default true): start drawing; onError(message, detail); wasmUrl.
 * Rejects with an Error with a `kind`: 'input' for a bad argument (nothing is made, the page's
 * <video> is left alone), 'gpu' when neither backend (or the module) can start.
 */
export async function createVideoReflection(canvas, options = {}) {
  // The arguments' types are checked before anything is made; the values the renderer checks
  // (a camera's, a scene's, the ranges) fail in _start, and what it made is destroyed.
  let target = canvas;
  if (typeof canvas === 'string') {
    try {
      target = document.querySelector(canvas);
    } catch {
      throw inputError(`createVideoReflection's canvas ${shown(canvas)} is not a valid CSS selector`);
    }
    if (!target) throw inputError(`createVideoReflection: no element matches ${shown(canvas)}`);
  }
  if (foreignElement(target)) throw inputError(`createVideoReflection needs a <canvas> element of this page, got one of another document (${shown(target)})`);
  if (!(target instanceof HTMLCanvasElement)) {
    throw inputError(`createVideoReflection needs a <canvas> element or a selector for one, got ${shown(canvas)}${target !== canvas ? ` (${shown(target)})` : ''}`);
  }
  const { options: o, videoKind: type } = checkOptions(options);
  const { App } = await loadModule(o.wasmUrl, o.backend);
  if (o.method !== undefined && !methodInfo(App).some((m) => m.name === o.method)) {
    throw inputError(`options.method ${shown(o.method)} is not a method of this build: ${methodInfo(App).map((m) => m.name).join(', ')}`);
  }
  const loadTime = loadTimes[await buildFor(o.backend ?? undefined, o.wasmUrl ?? undefined)];
  const given = o.video ?? null;
  let video = given;
  let owns = false;
  let src = '';
  if (type !== 'element') {
    video = hiddenVideo();
    owns = true;
    if (type === 'stream') video.srcObject = given;
    else if (type === 'url') {
      src = given.trim();
      setVideoSource(video, src);
    }
  }
  let app;
  try {
    app = await App.create(target, video, o.backend || undefined);
  } catch (err) {
    if (owns) video.remove();
    const which = o.backend ? ` with ${o.backend}` : '';
    throw failure(err?.kind ?? 'internal', `could not start the renderer${which}: ${errorText(err)}`);
  }
  const view = new VideoReflection(target, video, owns, o, src, App, loadTime);
  try {
    await view._start(app);
  } catch (err) {
    view.destroy();
    throw withKind(err, 'internal');
  }
  return view;
}
