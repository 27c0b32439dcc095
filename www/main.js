// The demo page: the component (video-reflection.js) on the full-window canvas, the panel,
// camera controls, video sources, and the page's state in the URL.
//
// URL parameters (all optional; a bad one is reported and its default used):
//   backend=webgpu|webgl2   method=<a name of App.methods()>   view=a|b
//   eye=x,y,z&at=x,y,z      (a camera of your own; overrides view)
//   res=fit|800x600|1024x768|1280x1024|1920x1080   verts=<vertex budget>   refl=<0..1>
//   rough=<0..1>            (the floor's roughness; left out: 0, a mirror; only geometric and
//                           the texture methods draw it rough)
//   f0=<0..1>               (Schlick's Fresnel with this F0, e.g. 0.04; left out: Fresnel off)
//   est=area-light|sampled-lobe  (how geometric draws a rough floor; left out: area-light)
//
// For tests and the curious: window.videoReflection = { view, ready, state } and
// document.body.dataset.ready = "1" once the first frame is drawn; a fatal error sets
// document.body.dataset.error.

import { createVideoReflection, errorText, isGltfFile, loadModule, paperViews, setVideoSource } from './video-reflection.js';
import { buildPanel } from './panel.js';
import { attachOrbit } from './orbit.js';

const SAMPLE = 'www/media/sample.webm';
const BACKENDS = ['webgpu', 'webgl2'];
const ESTIMATES = ['area-light', 'sampled-lobe'];
const RESOLUTIONS = [
  { key: 'fit', label: 'Fit window' },
  { key: '800x600', label: '800 × 600' },
  { key: '1024x768', label: '1024 × 768' },
  { key: '1280x1024', label: '1280 × 1024' },
  { key: '1920x1080', label: '1920 × 1080' },
];
const COMPLEXITIES = [10494, 25000, 50000, 100000, 250000, 500000, 1000000];
// The paper's two views: (a) only the reflection on the floor, the screen out of view;
// (b) the screen and its reflection. Their cameras come from the module (paperViews()), so
// that the page shows what the benchmark measures.
const VIEWS = {
  a: { label: '(a) Reflection', title: 'The paper’s view (a): looking down at the floor, only the reflection in view' },
  b: { label: '(b) Screen + reflection', title: 'The paper’s view (b): the screen and its reflection' },
};
const DEFAULTS = { method: 'geometric', view: 'b', res: 'fit', verts: 10494, refl: 0.45, rough: 0, f0: null, est: 'area-light', scene: '' };
/** The rooms the panel offers: '' the built-in one, else a glTF scene's address (make scenes). */
const SCENES = [
  { key: '', label: 'Paper room (built in)' },
  { key: 'www/scenes/paper-room.glb', label: 'Paper room (glTF)' },
  { key: 'www/scenes/showroom.glb', label: 'Showroom (glTF)' },
];

const canvas = document.getElementById('scene');
const stage = document.getElementById('stage');
const video = document.getElementById('video');
const panelBox = document.getElementById('panel');
const messagesBox = document.getElementById('messages');
const loading = document.getElementById('loading');
const loadingText = document.getElementById('loading-text');

let view = null; // the VideoReflection
let panel = null;
let fatal = false;
const state = { ...DEFAULTS, camera: null, backend: '' };

// --- messages ------------------------------------------------------------------

const messages = new Map(); // key -> element

function showMessage(key, text, kind = 'warn') {
  let item = messages.get(key);
  if (!item) {
    item = document.createElement('li');
    item.dataset.key = key;
    const body = document.createElement('span');
    const close = document.createElement('button');
    close.type = 'button';
    close.className = 'close';
    close.setAttribute('aria-label', 'Dismiss');
    close.textContent = '×';
    close.addEventListener('click', () => clearMessage(key));
    item.append(body, close);
    messages.set(key, item);
    messagesBox.append(item);
  }
  item.className = `message ${kind}`;
  item.firstChild.textContent = text;
}

function clearMessage(key) {
  const item = messages.get(key);
  if (item) item.remove();
  messages.delete(key);
}

function fail(text) {
  if (fatal) return;
  fatal = true;
  showMessage('fatal', text, 'error');
  document.body.dataset.error = text;
  setLoading('');
  if (panel) panel.setEnabled(false);
  console.error(`video-reflection: ${text}`);
}

function setLoading(text) {
  loading.hidden = !text;
  loadingText.textContent = text;
}

// --- URL state -------------------------------------------------------------------

function parseVec(text) {
  const parts = String(text).split(',').map((s) => Number(s.trim()));
  return parts.length === 3 && parts.every(Number.isFinite) ? parts : null;
}

const round = (n) => Math.round(n * 1000) / 1000;

function readUrl() {
  const params = new URLSearchParams(window.location.search);
  const warnings = [];
  const backend = (params.get('backend') || '').trim().toLowerCase();
  if (backend && !BACKENDS.includes(backend)) {
    warnings.push(`backend=${params.get('backend')} is not webgpu or webgl2; choosing automatically.`);
  } else state.backend = backend;
  if (params.has('method')) state.method = params.get('method').trim();
  if (params.has('scene')) state.scene = params.get('scene').trim();
  state.viewGiven = params.has('view') || params.has('eye') || params.has('at');
  if (params.has('view')) {
    const v = params.get('view').trim().toLowerCase();
    if (Object.hasOwn(VIEWS, v)) state.view = v;
    else warnings.push(`view=${params.get('view')} is not a or b; using view (b).`);
  }
  if (params.has('eye') || params.has('at')) {
    const eye = parseVec(params.get('eye') ?? '');
    const at = parseVec(params.get('at') ?? '');
    if (eye && at) {
      state.camera = { eye, lookAt: at };
      state.view = 'custom';
    } else warnings.push('eye= and at= must both be three numbers, x,y,z; using the preset view.');
  }
  if (params.has('res')) {
    const r = params.get('res').trim().toLowerCase();
    if (RESOLUTIONS.some((x) => x.key === r)) state.res = r;
    else warnings.push(`res=${params.get('res')} is none of ${RESOLUTIONS.map((x) => x.key).join(', ')}; fitting the window.`);
  }
  if (params.has('verts')) {
    const n = Number(params.get('verts'));
    if (Number.isInteger(n) && n >= 0) state.verts = n;
    else warnings.push(`verts=${params.get('verts')} is not a whole number of vertices; using 10,494.`);
  }
  if (params.has('refl')) {
    const r = Number(params.get('refl'));
    if (Number.isFinite(r) && r >= 0 && r <= 1) state.refl = r;
    else warnings.push(`refl=${params.get('refl')} is outside 0..1; using ${DEFAULTS.refl}.`);
  }
  // As refl, and a blank value is refused too (Number('') is 0).
  const unit = (name) => {
    const text = params.get(name);
    const v = Number(text);
    return text.trim() !== '' && Number.isFinite(v) && v >= 0 && v <= 1 ? v : null;
  };
  if (params.has('rough')) {
    const r = unit('rough');
    if (r !== null) state.rough = r;
    else warnings.push(`rough=${params.get('rough')} is outside 0..1; using ${DEFAULTS.rough} (a mirror floor).`);
  }
  if (params.has('est')) {
    const est = params.get('est');
    if (ESTIMATES.includes(est)) state.est = est;
    else warnings.push(`est=${est} is not ${ESTIMATES.join(' or ')}; using ${DEFAULTS.est}.`);
  }
  if (params.has('f0')) {
    const f0 = unit('f0');
    if (f0 !== null) state.f0 = f0;
    else warnings.push(`f0=${params.get('f0')} is outside 0..1; using no Fresnel (off).`);
  }
  return warnings;
}

let urlTimer = 0;
function writeUrl() {
  clearTimeout(urlTimer);
  urlTimer = setTimeout(() => {
    const params = new URLSearchParams();
    if (state.backend) params.set('backend', state.backend);
    params.set('method', state.method);
    // A scene from a file (dropped, chosen) has no address to write.
    if (state.scene && !state.sceneIsFile) params.set('scene', state.scene);
    if (state.view === 'custom' && state.camera) {
      params.set('eye', state.camera.eye.map(round).join(','));
      params.set('at', state.camera.lookAt.map(round).join(','));
    } else params.set('view', state.view);
    params.set('res', state.res);
    // A glTF scene's vertices are its own.
    if (!state.scene) params.set('verts', String(state.verts));
    params.set('refl', String(round(state.refl)));
    // Left out at their defaults: a mirror floor, Fresnel off.
    if (state.rough) params.set('rough', String(round(state.rough)));
    if (state.f0 !== null) params.set('f0', String(round(state.f0)));
    if (state.est !== DEFAULTS.est) params.set('est', state.est);
    const url = `${window.location.pathname}?${params}${window.location.hash}`;
    try {
      history.replaceState(history.state, '', url);
    } catch {
      // not essential (a sandboxed frame)
    }
  }, 150);
}

// --- layout: the drawing buffer and the canvas's CSS size --------------------------

function layoutCanvas() {
  if (state.res === 'fit') {
    canvas.style.width = '100%';
    canvas.style.height = '100%';
    return;
  }
  const [w, h] = state.res.split('x').map(Number);
  const k = Math.min(stage.clientWidth / w, stage.clientHeight / h);
  canvas.style.width = `${Math.max(1, Math.floor(w * k))}px`;
  canvas.style.height = `${Math.max(1, Math.floor(h * k))}px`;
}

// --- actions ---------------------------------------------------------------------

function guarded(key, what, fn) {
  try {
    fn();
    clearMessage(key);
    return true;
  } catch (err) {
    showMessage(key, `${what}: ${errorText(err)}`, 'error');
    return false;
  }
}

function setMethod(name) {
  if (guarded('method', `Could not switch to the "${name}" method`, () => view.setMethod(name))) {
    state.method = name;
    writeUrl();
  }
  panel.set({ method: view.method });
}

function applyCamera(camera, viewKey) {
  const ok = guarded('camera', 'Could not move the camera', () => view.setCamera(camera));
  if (ok) {
    state.camera = { eye: [...camera.eye], lookAt: [...camera.lookAt] };
    state.view = viewKey;
    panel.set({ view: viewKey });
    writeUrl();
  }
  return ok;
}

function setView(key) {
  applyCamera(VIEWS[key], key);
  lastPreset = key;
}

let lastPreset = 'b';
function resetView() {
  setView(lastPreset);
}

/**
 * `apply(value)` coalesced to one call per animation frame, with the latest value, while a
 * slider moves (its input events come faster than frames are drawn).
 */
function perFrame(apply) {
  let pending;
  let scheduled = false;
  return (value) => {
    pending = value;
    if (scheduled) return;
    scheduled = true;
    requestAnimationFrame(() => {
      scheduled = false;
      apply(pending);
    });
  };
}

const setReflectivity = perFrame((v) => {
  if (guarded('reflectivity', 'Could not set the reflectivity', () => view.setReflectivity(v))) {
    state.refl = v;
    writeUrl();
  }
});

// Only uniforms change (no meshes are rebuilt); only geometric and the texture methods draw
// it rough.
const setRoughness = perFrame((v) => {
  if (guarded('roughness', 'Could not set the roughness', () => view.setRoughness(v))) {
    state.rough = view.roughness;
    writeUrl();
  }
});

function setGlossyEstimate(name) {
  if (guarded('estimate', 'Could not change how the rough floor is drawn', () => view.setGlossyEstimate(name))) {
    state.est = view.glossyEstimate;
    writeUrl();
  }
  panel.set({ glossyEstimate: view.glossyEstimate });
}

/** f0: Schlick's F0 in [0, 1], or null: Fresnel off. */
const setFresnel = perFrame((f0) => {
  if (guarded('fresnel', 'Could not set Fresnel', () => view.setFresnelF0(f0))) {
    state.f0 = view.fresnelF0;
    writeUrl();
  }
});

function setResolution(key) {
  const size = key === 'fit' ? 'fit' : key.split('x').map(Number);
  const previous = state.res;
  state.res = key;
  layoutCanvas(); // first: 'fit' measures the canvas's CSS size
  if (guarded('resolution', `Could not set the resolution ${key}`, () => view.setSize(size))) writeUrl();
  else {
    state.res = previous;
    layoutCanvas();
  }
  panel.set({ resolution: state.res });
}

function setComplexity(n) {
  setLoading(`Building the scene with ${n.toLocaleString('en-US')} vertices…`);
  // Let the indicator paint before the (synchronous) mesh generation.
  requestAnimationFrame(() =>
    setTimeout(() => {
      if (guarded('complexity', 'Could not change the scene complexity', () => view.setVertexBudget(n))) {
        state.verts = n;
        writeUrl();
      }
      panel.set({ complexity: state.verts });
      setLoading('');
    }, 0),
  );
}

// --- the scene: the built-in room, or a glTF file ---------------------------------------

let builtInScene = ''; // the built-in room's JSON, to go back to it

/** What the page shows of the scene drawn: the panel's choice and the floor's settings. */
function showScene(label) {
  state.refl = view.reflectivity;
  state.rough = view.roughness;
  state.f0 = view.fresnelF0;
  // A method that declines the scene has given way to geometric (the summary's notes say so).
  state.method = view.method;
  panel?.set({ scene: state.sceneIsFile ? 'file' : state.scene, sceneLabel: label, sceneOwnVertices: Boolean(state.scene), reflectivity: state.refl, roughness: state.rough, fresnelF0: state.f0, view: state.view, complexity: view.vertexBudget, method: view.method, declined: view.declinedMethods });
  writeUrl();
}

/** Names quoted and listed as a sentence does: `"a"`, `"a" and "b"`, `"a", "b" and "c"`. */
function inWords(names) {
  const quoted = names.map((name) => `"${name}"`);
  return quoted.length > 1 ? `${quoted.slice(0, -1).join(', ')} and ${quoted.at(-1)}` : quoted.join('');
}

/** Draws the glTF scene `source` (an address or a File), named `label`; on failure says why and
 * keeps the scene drawn. Resolves to whether it was drawn. */
async function loadScene(source, label, isFile) {
  setLoading(`Loading the scene ${label}…`);
  try {
    const summary = await view.loadScene(source);
    state.scene = isFile ? 'file' : source;
    state.sceneIsFile = isFile;
    // The file's own camera, a custom view.
    state.view = 'custom';
    state.camera = { eye: view.camera.eye, lookAt: view.camera.lookAt };
    clearMessage('scene');
    const notes = summary.notes.length ? ` Left out: ${summary.notes.join('; ')}.` : '';
    const reflected = summary.mirrors.length ? `reflected in ${inWords(summary.mirrors)}` : 'with no mirror to reflect it';
    showMessage('scene', `Scene ${label}: the video plays on ${inWords(summary.screens)}, ${reflected}; ${summary.vertices.toLocaleString('en-US')} vertices.${notes}`, 'info');
    showScene(label);
    return true;
  } catch (err) {
    showMessage('scene', `Could not load the scene ${label}: ${errorText(err)}. The room drawn before is kept.`, 'error');
    showScene();
    return false;
  } finally {
    setLoading('');
  }
}

function setScene(key) {
  if (key) {
    loadScene(key, key, false);
    return;
  }
  if (!guarded('scene', 'Could not go back to the built-in room', () => view.setScene(builtInScene))) return;
  clearMessage('scene');
  Object.assign(state, { scene: '', sceneIsFile: false, verts: view.vertexBudget, view: 'b' });
  view.setCamera(VIEWS.b);
  state.camera = { eye: view.camera.eye, lookAt: view.camera.lookAt };
  showScene();
}

/** A scene from files (a list): a .glb, or a .gltf with the files it names (its .bin). */
function useSceneFile(files) {
  const scene = files.find(isGltfFile);
  if (scene) loadScene(files, `"${scene.name}"`, true);
}

// --- video sources ------------------------------------------------------------------

let webcamStream = null;
let objectUrl = '';
let sourceLabel = 'Sample video';
let videoFailed = false;

function releaseSource() {
  if (webcamStream) {
    for (const track of webcamStream.getTracks()) track.stop();
    webcamStream = null;
  }
  if (objectUrl) {
    URL.revokeObjectURL(objectUrl);
    objectUrl = '';
  }
}

function useSource(label, name, apply) {
  releaseSource();
  clearMessage('video');
  videoFailed = false;
  sourceLabel = label;
  apply();
  try {
    view.setVideo(video, name); // restarts the frame watcher on the same element
  } catch {
    // restarting after a lost context: the new renderer takes this element anyway
  }
  video.play().catch(() => {});
  updateVideo();
}

function useSample() {
  useSource('Sample video (www/media/sample.webm)', SAMPLE, () => {
    video.loop = true;
    setVideoSource(video, SAMPLE);
  });
}

function useFile(file) {
  if (!file) return;
  if (file.type && !file.type.startsWith('video/') && !file.type.startsWith('audio/')) {
    showMessage('video', `"${file.name}" is not a video (${file.type}). Choose a WebM or MP4 file.`, 'error');
    return;
  }
  useSource(`File: ${file.name}`, file.name, () => {
    objectUrl = URL.createObjectURL(file);
    setVideoSource(video, objectUrl);
  });
}

function useUrl(url) {
  let parsed;
  try {
    parsed = new URL(url, window.location.href);
  } catch {
    showMessage('video', `"${url}" is not a valid address.`, 'error');
    return;
  }
  useSource(`URL: ${parsed}`, String(parsed), () => setVideoSource(video, String(parsed)));
}

async function useWebcam() {
  if (!navigator.mediaDevices || !navigator.mediaDevices.getUserMedia) {
    showMessage('video', 'The webcam needs a secure page (https, or http://localhost / 127.0.0.1) and a browser with getUserMedia.', 'error');
    return;
  }
  let stream;
  try {
    stream = await navigator.mediaDevices.getUserMedia({ video: true, audio: false });
  } catch (err) {
    const reasons = {
      NotAllowedError: 'permission to use the camera was refused (check the address bar or the site settings)',
      NotFoundError: 'no camera was found',
      NotReadableError: 'the camera is in use by another application or could not be started',
      OverconstrainedError: 'the camera cannot give the requested picture',
      SecurityError: 'the page is not allowed to use the camera',
    };
    showMessage('video', `Could not start the webcam: ${reasons[err.name] || errorText(err)}.`, 'error');
    return;
  }
  useSource('Webcam', 'webcam', () => {
    video.removeAttribute('src');
    video.srcObject = stream;
  });
  webcamStream = stream;
}

// The Benchmark action: the matrix on the live backend, the demo paused while it runs, the
// chart and table in a dialog over the scene.
function mountBenchmarkSection() {
  const body = panelBox.querySelector('.panel-body');
  if (!body) return;
  const section = document.createElement('fieldset');
  section.append(Object.assign(document.createElement('legend'), { textContent: 'Benchmark' }));
  body.append(section);
  const dialog = document.createElement('dialog');
  dialog.className = 'bench-dialog';
  dialog.setAttribute('aria-label', 'Benchmark results');
  const close = Object.assign(document.createElement('button'), { type: 'button', textContent: 'Close' });
  close.addEventListener('click', () => dialog.close());
  dialog.append(close);
  document.body.append(dialog);
  import('./benchmark.js')
    .then(({ mountBenchmark }) =>
      mountBenchmark(section, {
        video,
        backend: view ? view.backend.toLowerCase() : undefined,
        onStart: () => view && view.stop(),
        onEnd: () => view && view.start(),
        resultsIn: dialog,
        onDone: () => dialog.showModal(),
      }),
    )
    .catch((err) => showMessage('benchmark', `The benchmark could not be loaded: ${errorText(err)}`, 'warn'));
}

function updateVideo() {
  if (!panel) return;
  const loadingVideo = !videoFailed && !video.error && video.readyState < 2 && (video.currentSrc || video.srcObject);
  panel.setVideo({
    label: videoFailed ? `${sourceLabel} (failed)` : sourceLabel,
    loading: Boolean(loadingVideo),
    paused: video.paused,
    loop: video.loop,
    time: video.currentTime,
    duration: video.srcObject ? Infinity : video.duration,
  });
}

function togglePlay() {
  if (video.paused) video.play().catch((err) => showMessage('video', `The video did not start: ${errorText(err)}`, 'warn'));
  else video.pause();
  updateVideo();
}

function watchVideoElement() {
  for (const type of ['loadstart', 'loadeddata', 'waiting', 'playing', 'pause', 'play', 'timeupdate', 'durationchange', 'seeked', 'emptied']) {
    video.addEventListener(type, updateVideo);
  }
  video.addEventListener('loadeddata', () => clearMessage('video'));
  watchPlayback();
}

// Playback that stops without an error: a download that stalls, the end with loop off. The
// screen keeps the last frame the video showed (the texture is only written with new ones),
// and the page says why it does not move.
function watchPlayback() {
  const say = (text, kind) => {
    if (!video.error) showMessage('playback', text, kind);
  };
  let waitTimer = 0;
  const clear = () => {
    clearTimeout(waitTimer);
    clearMessage('playback');
  };
  // Every seek waits a moment for its frame: only a wait that lasts is worth a message.
  video.addEventListener('waiting', () => {
    clearTimeout(waitTimer);
    waitTimer = setTimeout(() => {
      if (video.readyState < HTMLMediaElement.HAVE_FUTURE_DATA) {
        say('The video is waiting for data (buffering); the screen shows its last frame until more arrives.', 'warn');
      }
    }, 500);
  });
  video.addEventListener('stalled', () => {
    if (video.readyState < HTMLMediaElement.HAVE_FUTURE_DATA) {
      say('The video’s download has stalled: no data has arrived for a few seconds. The screen shows its last frame; playback resumes when data comes.', 'warn');
    }
  });
  video.addEventListener('ended', () => say('The video has ended; the screen shows its last frame. Play starts it again (or turn Loop on).', 'info'));
  for (const type of ['playing', 'canplay', 'seeking', 'loadstart', 'emptied', 'error']) video.addEventListener(type, clear);
}

// Drag and drop a file anywhere on the page.
function watchDrops() {
  let depth = 0;
  const hasFiles = (e) => [...(e.dataTransfer?.types || [])].includes('Files');
  window.addEventListener('dragenter', (e) => {
    if (!hasFiles(e)) return;
    depth += 1;
    document.body.classList.add('dragging');
  });
  window.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (!depth) document.body.classList.remove('dragging');
  });
  window.addEventListener('dragover', (e) => {
    if (hasFiles(e)) e.preventDefault();
  });
  window.addEventListener('drop', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    depth = 0;
    document.body.classList.remove('dragging');
    // A scene may come with its files (a .gltf and its .bin); a video comes alone.
    const files = [...e.dataTransfer.files];
    if (files.some(isGltfFile)) useSceneFile(files);
    else useFile(files[0]);
  });
}

// --- keyboard -----------------------------------------------------------------------

function isTyping(target) {
  if (!(target instanceof Element)) return false;
  if (target.isContentEditable) return true;
  if (target instanceof HTMLTextAreaElement || target instanceof HTMLSelectElement) return true;
  if (target instanceof HTMLInputElement) return !['radio', 'checkbox', 'button', 'range', 'file'].includes(target.type);
  return false;
}

function onKey(event, orbit) {
  if (fatal || event.defaultPrevented || event.ctrlKey || event.altKey || event.metaKey) return;
  if (isTyping(event.target)) return;
  const key = event.key;
  const step = 24; // px of drag per key press
  let handled = true;
  if (/^[1-9]$/.test(key) && !event.repeat) {
    const name = panel.methodForKey(Number(key));
    if (name) setMethod(name);
    else handled = false;
  } else if ((key === 'a' || key === 'A') && !event.repeat) setView('a');
  else if ((key === 'b' || key === 'B') && !event.repeat) setView('b');
  else if ((key === 'r' || key === 'R') && !event.repeat) resetView();
  else if ((key === 'h' || key === 'H') && !event.repeat) togglePanel();
  else if (key === ' ' && !(event.target instanceof HTMLButtonElement)) togglePlay();
  else if (key.startsWith('Arrow')) {
    // Range inputs use the arrows themselves.
    if (event.target instanceof HTMLInputElement && event.target.type === 'range') return;
    const dx = key === 'ArrowLeft' ? -step : key === 'ArrowRight' ? step : 0;
    const dy = key === 'ArrowUp' ? -step : key === 'ArrowDown' ? step : 0;
    if (event.shiftKey) orbit.pan(dx, dy);
    else orbit.orbit(dx, dy);
  } else if (key === '+' || key === '=' || key === 'PageUp') orbit.zoom(0.9);
  else if (key === '-' || key === '_' || key === 'PageDown') orbit.zoom(1 / 0.9);
  else handled = false;
  if (handled) event.preventDefault();
}

function togglePanel() {
  document.body.classList.toggle('hide-ui');
}

// --- start -----------------------------------------------------------------------------

async function main() {
  const warnings = readUrl();
  setLoading('Loading the renderer (WebAssembly)…');
  watchVideoElement();
  video.play().catch(() => {});

  try {
    await loadModule(undefined, state.backend || undefined);
    for (const { key, eye, lookAt } of await paperViews()) Object.assign(VIEWS[key], { eye, lookAt });
  } catch (err) {
    fail(`${errorText(err)}. Has it been built (make web)?`);
    return;
  }
  setLoading('Starting the GPU…');
  if (!('gpu' in navigator) && !document.createElement('canvas').getContext('webgl2')) {
    fail('This browser offers neither WebGPU nor WebGL2, so the scene cannot be drawn. Try a current Chrome, Edge, Firefox or Safari, and check that hardware acceleration is on.');
    return;
  }
  layoutCanvas();
  try {
    view = await createVideoReflection(canvas, {
      video,
      backend: state.backend || undefined,
      size: state.res === 'fit' ? 'fit' : state.res.split('x').map(Number),
      onError: (message, detail) => {
        // The component explains video failures: a video that does not load, or frames the
        // GPU cannot take.
        if (detail.kind === 'video') {
          if (video.error) videoFailed = true;
          showMessage(video.error ? 'video' : 'upload', message, 'error');
          updateVideo();
          return;
        }
        if (detail.fatal) fail(message);
        else showMessage('renderer', message, 'warn');
      },
    });
  } catch (err) {
    const text = errorText(err);
    const hint = err?.kind === 'gpu'
      ? ' Neither WebGPU nor WebGL2 could start: check that hardware acceleration is enabled in the browser settings.'
      : '';
    fail(`Could not start: ${text}.${hint}`);
    return;
  }
  view.addEventListener('restored', () => clearMessage('renderer'));
  builtInScene = view.sceneJson();
  // A glTF scene from the address first: its camera and its floor are then the defaults that
  // the rest of the address changes.
  const fromUrl = { ...state };
  state.scene = '';
  if (fromUrl.scene && (await loadScene(fromUrl.scene, fromUrl.scene, false))) {
    // The address's own method too: set below, where one the scene declines is explained.
    Object.assign(state, { method: fromUrl.method, refl: fromUrl.refl, rough: fromUrl.rough, f0: fromUrl.f0 });
    if (!fromUrl.viewGiven) Object.assign(state, { view: 'custom', camera: { eye: view.camera.eye, lookAt: view.camera.lookAt } });
    else Object.assign(state, { view: fromUrl.view, camera: fromUrl.camera });
  }

  // Initial state from the URL; each part that fails is reported and left at its default.
  const methodProblem = view.methods.includes(state.method)
    ? `The method "${state.method}" in the URL cannot draw this scene`
    : `Unknown reflection method "${state.method}" in the URL (available: ${view.methods.join(', ')})`;
  if (!guarded('method', methodProblem, () => view.setMethod(state.method))) {
    state.method = view.method;
  }
  if (state.refl !== DEFAULTS.refl && !guarded('reflectivity', 'refl in the URL', () => view.setReflectivity(state.refl))) state.refl = view.reflectivity;
  state.refl = view.reflectivity;
  if (state.rough !== DEFAULTS.rough && !guarded('roughness', 'rough in the URL', () => view.setRoughness(state.rough))) state.rough = view.roughness;
  state.rough = view.roughness;
  if (state.f0 !== DEFAULTS.f0 && !guarded('fresnel', 'f0 in the URL', () => view.setFresnelF0(state.f0))) state.f0 = view.fresnelF0;
  state.f0 = view.fresnelF0;
  if (state.est !== DEFAULTS.est && !guarded('estimate', 'est in the URL', () => view.setGlossyEstimate(state.est))) state.est = view.glossyEstimate;
  state.est = view.glossyEstimate;
  if (!state.scene && state.verts !== view.vertexBudget) {
    setLoading(`Building the scene with ${state.verts.toLocaleString('en-US')} vertices…`);
    if (!guarded('complexity', 'verts in the URL', () => view.setVertexBudget(state.verts))) state.verts = view.vertexBudget;
  }
  const camera = state.view === 'custom' ? state.camera : VIEWS[state.view];
  if (!guarded('camera', 'The camera in the URL', () => view.setCamera(camera))) {
    state.view = 'b';
    view.setCamera(VIEWS.b);
  }
  state.camera = { eye: view.camera.eye, lookAt: view.camera.lookAt };
  if (state.view !== 'custom') lastPreset = state.view;

  panel = buildPanel(panelBox, {
    methods: view.methodInfo,
    resolutions: RESOLUTIONS,
    complexities: COMPLEXITIES,
    views: Object.entries(VIEWS).map(([key, v]) => ({ key, label: v.label, title: v.title, shortcut: key.toUpperCase() })),
    scenes: SCENES,
    on: {
      method: setMethod,
      scene: setScene,
      sceneFile: useSceneFile,
      view: setView,
      reset: resetView,
      reflectivity: setReflectivity,
      roughness: setRoughness,
      glossyEstimate: setGlossyEstimate,
      fresnel: setFresnel,
      resolution: setResolution,
      complexity: setComplexity,
      sample: useSample,
      file: useFile,
      url: useUrl,
      webcam: useWebcam,
      playPause: togglePlay,
      seek: (t) => {
        if (Number.isFinite(video.duration)) video.currentTime = t;
      },
      loop: (on) => {
        video.loop = on;
        updateVideo();
      },
      hide: togglePanel,
    },
  });
  panel.set({ method: view.method, declined: view.declinedMethods, view: state.view, reflectivity: state.refl, roughness: state.rough, glossyEstimate: state.est, fresnelF0: state.f0, resolution: state.res, complexity: view.vertexBudget, scene: state.scene, sceneLabel: state.scene, sceneOwnVertices: Boolean(state.scene) });
  updateVideo();
  mountBenchmarkSection();

  const orbit = attachOrbit(canvas, {
    getCamera: () => (view && view.app ? view.camera : null), // null while restarting
    setCamera: (c) => applyCamera(c, 'custom'),
  });
  window.addEventListener('keydown', (e) => onKey(e, orbit));
  window.addEventListener('resize', layoutCanvas);
  watchDrops();
  for (const w of warnings) showMessage(`url-${w}`, `In the address: ${w}`, 'warn');
  writeUrl();

  const ready = () => {
    setLoading('');
    document.body.dataset.ready = '1';
    window.videoReflection.ready = true;
  };
  // Drawn already while a glTF scene from the address loaded: ready now.
  if (view.ready) queueMicrotask(ready);
  else view.addEventListener('ready', ready, { once: true });
  // The panel follows the component's frames: none are drawn while the tab is hidden.
  view.addEventListener('frame', () => {
    const s = view.stats();
    panel.setStats(s);
    if (!s.videoError) clearMessage('upload');
  });
  window.videoReflection = { view, ready: false, state, views: VIEWS };
}

main().catch((err) => fail(`Unexpected error while starting: ${errorText(err)}`));
