// Entry point: loads the wasm renderer, wires the canvas, the hidden <video>, the
// panel and the status line, and runs the requestAnimationFrame loop.
//
// URL parameters:  ?backend=webgpu|webgl2  (default: WebGPU if usable, else WebGL2)
//                  ?method=<name>          (one of App.methods(); default: the app's)
//
// Once the first frame is drawn: window.videoReflection = { app, ready: true } and
// document.body.dataset.ready = "1". A fatal error sets document.body.dataset.error.

import { buildPanel } from './panel.js';

const PKG_URL = './pkg/video_reflection.js';
const BACKENDS = ['webgpu', 'webgl2'];
const BACKEND_NAMES = { webgpu: 'WebGPU', webgl2: 'WebGL2' };

const canvas = document.getElementById('scene');
const video = document.getElementById('video');
const panelBox = document.getElementById('panel');
const statusEl = document.getElementById('status');

let App = null; // the wasm App class
let app = null; // the current App instance
let panel = null;
let backendParam = ''; // '' (automatic), 'webgpu' or 'webgl2'
let rafId = 0;
let ready = false;
let fatal = false;
let contextLost = false;
let size = null; // last drawing-buffer size sent to app.resize: [w, h]

// --- Status line -------------------------------------------------------------

let statusKind = '';
let panelMessage = ''; // the panel's last error, cleared by its next success

function errorText(err) {
  if (err instanceof Error) {
    const message = err.message || String(err);
    return err.name && err.name !== 'Error' ? `${err.name}: ${message}` : message;
  }
  return String(err);
}

function setStatus(text, kind = 'info') {
  statusEl.textContent = text;
  statusEl.className = text ? `status ${kind}` : 'status';
  statusKind = text ? kind : '';
}

// Non-fatal messages never hide a fatal one.
function notify(text, kind = 'warn') {
  if (!fatal) setStatus(text, kind);
}

function fail(text) {
  if (fatal) return;
  fatal = true;
  setStatus(text, 'error');
  document.body.dataset.error = text;
  stopLoop();
  if (panel) panel.setEnabled(false);
  console.error(`video-reflection: ${text}`);
}

// --- Video -------------------------------------------------------------------

const MEDIA_ERRORS = {
  1: 'loading was aborted',
  2: 'a network error occurred',
  3: 'the video could not be decoded',
  4: 'the video format or its address is not supported',
};

let videoErrorShown = false;

function reportVideoError() {
  if (videoErrorShown) return;
  videoErrorShown = true;
  const err = video.error;
  const what = err ? MEDIA_ERRORS[err.code] || `error code ${err.code}` : 'unknown error';
  const detail = err && err.message ? ` (${err.message})` : '';
  const src = video.getAttribute('src') || video.currentSrc;
  notify(`The video ${src} could not be played: ${what}${detail}. The room is drawn without it.`);
}

function startVideo() {
  let playPromise;
  try {
    playPromise = video.play();
  } catch (err) {
    notify(`The video did not start: ${errorText(err)}`);
    return;
  }
  if (!playPromise) return;
  playPromise.catch((err) => {
    if (video.error || err.name === 'NotSupportedError') {
      reportVideoError();
      return;
    }
    if (err.name === 'AbortError') return; // interrupted by a new load; not a failure
    // Most likely NotAllowedError (autoplay blocked): retry on the first user gesture.
    const message = `The video did not start playing (${errorText(err)}). Click or press a key to start it.`;
    notify(message);
    const gesture = new AbortController();
    const retry = () => {
      gesture.abort();
      video.play().then(
        () => {
          if (statusEl.textContent === message) setStatus('');
        },
        (again) => notify(`The video still did not start: ${errorText(again)}`),
      );
    };
    window.addEventListener('pointerdown', retry, { signal: gesture.signal });
    window.addEventListener('keydown', retry, { signal: gesture.signal });
  });
}

video.addEventListener('error', reportVideoError);

// --- Drawing-buffer size -----------------------------------------------------

function clampDim(n) {
  return Math.max(1, Math.round(Number.isFinite(n) ? n : 1));
}

function cssSize() {
  const dpr = window.devicePixelRatio || 1;
  return [canvas.clientWidth * dpr, canvas.clientHeight * dpr];
}

function applySize(w, h, force = false) {
  const next = [clampDim(w), clampDim(h)];
  if (!force && size && size[0] === next[0] && size[1] === next[1]) return;
  size = next;
  if (!app || fatal || contextLost) return;
  try {
    app.resize(next[0], next[1]);
  } catch (err) {
    fail(`Could not resize the drawing buffer to ${next[0]}×${next[1]}: ${errorText(err)}`);
  }
}

function watchSize() {
  const update = () => applySize(...cssSize());
  if (typeof ResizeObserver === 'function') new ResizeObserver(update).observe(canvas);
  else window.addEventListener('resize', update);
  // devicePixelRatio changes (zoom, another monitor) without a CSS-size change.
  const watchRatio = () => {
    const query = window.matchMedia(`(resolution: ${window.devicePixelRatio || 1}dppx)`);
    query.addEventListener(
      'change',
      () => {
        update();
        watchRatio();
      },
      { once: true },
    );
  };
  if (typeof window.matchMedia === 'function') watchRatio();
}

// --- Frame loop --------------------------------------------------------------

function markReady() {
  ready = true;
  window.videoReflection = { app, ready: true };
  document.body.dataset.ready = '1';
  if (statusKind === 'loading') setStatus('');
}

function frame(timestamp) {
  rafId = 0;
  if (!app || fatal || contextLost) return;
  try {
    app.frame();
  } catch (err) {
    fail(`Drawing failed: ${errorText(err)}`);
    return;
  }
  if (panel) panel.tick(timestamp);
  if (!ready) markReady();
  rafId = requestAnimationFrame(frame);
}

function startLoop() {
  if (!rafId) rafId = requestAnimationFrame(frame);
}

function stopLoop() {
  if (rafId) cancelAnimationFrame(rafId);
  rafId = 0;
}

// --- Renderer ----------------------------------------------------------------

async function createApp() {
  return App.create(canvas, video, backendParam || undefined);
}

function rememberMethod(name) {
  const url = new URL(window.location.href);
  if (url.searchParams.get('method') === name) return;
  url.searchParams.set('method', name);
  try {
    history.replaceState(history.state, '', url);
  } catch {
    // Not essential (e.g. a sandboxed frame): the method still changed.
  }
}

// WebGL context loss: wgpu does not recover by itself, so stop drawing, and
// rebuild the App when the browser restores the context.
canvas.addEventListener('webglcontextlost', (event) => {
  event.preventDefault(); // allows the context to be restored
  if (fatal || !app) return;
  contextLost = true;
  stopLoop();
  notify('The WebGL context was lost; waiting for the browser to restore it…');
});

canvas.addEventListener('webglcontextrestored', () => {
  if (!contextLost || fatal) return;
  rebuild().catch((err) => fail(`Could not restart the renderer: ${errorText(err)}`));
});

async function rebuild() {
  const old = app;
  let method = null;
  try {
    method = old.method();
  } catch {
    // keep the new app's default
  }
  app = null;
  try {
    old.free();
  } catch {
    // its GPU objects belong to the lost context anyway
  }
  try {
    app = await createApp();
  } catch (err) {
    fail(`Could not restart the renderer after the WebGL context was restored: ${errorText(err)}`);
    return;
  }
  if (method) {
    try {
      app.setMethod(method);
    } catch {
      // the new app keeps its default method; the panel shows it
    }
  }
  contextLost = false;
  applySize(...(size || cssSize()), true);
  if (panel) panel.setApp(app);
  if (ready) window.videoReflection = { app, ready: true };
  setStatus('');
  startLoop();
}

async function main() {
  setStatus('Loading…', 'loading');

  const params = new URLSearchParams(window.location.search);
  backendParam = (params.get('backend') || '').trim().toLowerCase();
  const methodParam = (params.get('method') || '').trim();
  if (backendParam && !BACKENDS.includes(backendParam)) {
    fail(
      `Unknown backend "${params.get('backend')}" in the URL: use ?backend=webgpu or ?backend=webgl2, ` +
        'or leave it out to pick one automatically.',
    );
    return;
  }

  startVideo();

  let wasm;
  try {
    wasm = await import(PKG_URL);
  } catch (err) {
    fail(
      `Could not load the WebAssembly module (www/pkg/video_reflection.js): ${errorText(err)}. ` +
        'Has it been built?',
    );
    return;
  }
  try {
    await wasm.default();
  } catch (err) {
    fail(`Could not initialise the WebAssembly module: ${errorText(err)}`);
    return;
  }
  App = wasm.App;

  try {
    app = await createApp();
  } catch (err) {
    const which = backendParam ? ` with ${BACKEND_NAMES[backendParam]}` : '';
    fail(`Could not start the renderer${which}: ${errorText(err)}`);
    return;
  }

  let methods;
  try {
    methods = Array.from(App.methods(), String);
  } catch (err) {
    fail(`Could not list the reflection methods: ${errorText(err)}`);
    return;
  }

  let methodWarning = '';
  if (methodParam) {
    try {
      app.setMethod(methodParam);
    } catch (err) {
      let current = '';
      try {
        current = app.method();
      } catch {
        // leave it unnamed
      }
      methodWarning =
        `Unknown reflection method "${methodParam}" in the URL (${errorText(err)}); ` +
        `available: ${methods.join(', ')}.` +
        (current ? ` Using "${current}".` : '');
    }
  }

  try {
    panel = buildPanel(panelBox, app, {
      methods,
      onStatus: (text, kind) => {
        if (text) {
          panelMessage = text;
          notify(text, kind);
        } else if (!fatal && panelMessage && statusEl.textContent === panelMessage) {
          setStatus('');
        }
      },
      onMethodChange: rememberMethod,
    });
  } catch (err) {
    fail(`Could not build the control panel: ${errorText(err)}`);
    return;
  }

  applySize(...cssSize(), true);
  watchSize();
  if (methodWarning) notify(methodWarning);
  startLoop();
}

main().catch((err) => fail(`Unexpected error while starting: ${errorText(err)}`));
