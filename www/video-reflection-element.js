// <video-reflection>: the component as an HTML element. Importing this module registers it,
// and re-exports everything video-reflection.js exports:
//
//   <script type="module">import 'video-reflection';</script>
//   <video-reflection src="clip.webm" method="geometric" reflectivity="0.6"
//                     style="width: 640px; height: 400px"></video-reflection>
//
// The source is the `src` attribute, or else a <video> child (yours to control). Attributes
// and properties of the same name (properties in camelCase) are kept in sync: method,
// reflectivity, roughness (0 is a mirror; only `geometric` and `texture@…` draw it rough),
// glossy-estimate (how `geometric` draws it: "area-light", the default, or "sampled-lobe"), fresnel-f0
// (Schlick's F0; without the attribute Fresnel is off), camera ("eyeX,eyeY,eyeZ
// lookAtX,lookAtY,lookAtZ [fovYDeg]"), size ("fit" or "WIDTHxHEIGHT"), vertex-budget; backend ("webgpu" or "webgl2") is read when the renderer
// starts. The element is sized by CSS (300x150 by default, like a <video>); its drawing buffer
// follows. It starts the renderer when connected and destroys it when removed, and a move
// within the page keeps it. Failures never throw: they are 'error' events on the element and
// a message shown inside it. A refused property (a wrong type, NaN, out of range) leaves its
// attribute and the renderer as they were (kind 'input', `attribute` naming it); a refused
// attribute keeps the renderer's value; a bad backend attribute keeps the running renderer.
// The component's events ('ready', 'frame', 'error', 'videoready', 'videoerror', 'restored')
// are dispatched again on the element.
//
// It is a thin layer over createVideoReflection (video-reflection.js): the renderer checks
// every value, and the method names are the build's registry's (`methods()`).

import { createVideoReflection } from './video-reflection.js';
import { errorText, shown, withKind } from './errors.js';

export * from './video-reflection.js';

export const TAG_NAME = 'video-reflection';

const FORWARDED_EVENTS = ['ready', 'frame', 'error', 'videoready', 'videoerror', 'restored'];
const BACKENDS = ['webgpu', 'webgl2'];

/** A property's value as its attribute's text, for a setting whose value is a number. */
function formatNumber(property) {
  return (value) => {
    if (typeof value !== 'number') throw new Error(`${property} must be a number, got ${shown(value)}`);
    return String(value);
  };
}

function formatMethod(value) {
  if (typeof value !== 'string') throw new Error(`method must be a method name (a string), got ${shown(value)}`);
  return value;
}

function formatEstimate(value) {
  if (typeof value !== 'string') throw new Error(`glossyEstimate must be 'area-light' or 'sampled-lobe', got ${shown(value)}`);
  return value;
}

function parseNumber(attribute) {
  return (text) => {
    const value = Number(text);
    if (text.trim() === '' || !Number.isFinite(value)) throw new Error(`${attribute}="${text}" is not a number`);
    return value;
  };
}

function parseVec3(text, what) {
  const parts = text.split(',').map((part) => part.trim());
  const values = parts.map(Number);
  if (parts.length !== 3 || parts.some((part) => part === '') || values.some((n) => !Number.isFinite(n))) {
    throw new Error(`the camera's ${what} "${text}" is not three numbers x,y,z`);
  }
  return values;
}

function parseCamera(text) {
  const parts = text.trim().split(/\s+/);
  if (parts.length !== 2 && parts.length !== 3) {
    throw new Error(`camera="${text}" is not "eyeX,eyeY,eyeZ lookAtX,lookAtY,lookAtZ" with an optional field of view in degrees`);
  }
  const camera = { eye: parseVec3(parts[0], 'eye'), lookAt: parseVec3(parts[1], 'look-at point') };
  if (parts.length === 3) camera.fovYDeg = parseNumber('the camera\'s field of view')(parts[2]);
  return camera;
}

function formatCamera(camera) {
  if (camera === null || typeof camera !== 'object' || Array.isArray(camera)) {
    throw new Error(`camera must be { eye, lookAt, fovYDeg? }, got ${shown(camera)}`);
  }
  const vec3 = (v, what) => {
    const values = v && typeof v === 'object' ? Array.from(v) : [];
    if (values.length !== 3) throw new Error(`camera.${what} must be [x, y, z], got ${JSON.stringify(v)}`);
    return values.join(',');
  };
  if (camera.fovYDeg !== undefined && typeof camera.fovYDeg !== 'number') {
    throw new Error(`camera.fovYDeg must be a number of degrees, got ${shown(camera.fovYDeg)}`);
  }
  const fov = camera.fovYDeg === undefined ? '' : ` ${camera.fovYDeg}`;
  return `${vec3(camera?.eye, 'eye')} ${vec3(camera?.lookAt, 'lookAt')}${fov}`;
}

function parseSize(text) {
  const trimmed = text.trim();
  if (trimmed === 'fit') return 'fit';
  const match = /^(\d+)\s*x\s*(\d+)$/i.exec(trimmed);
  if (!match) throw new Error(`size="${text}" is not "fit" or WIDTHxHEIGHT in pixels (e.g. 800x600)`);
  return [Number(match[1]), Number(match[2])];
}

function formatSize(size) {
  if (size === 'fit') return 'fit';
  if (Array.isArray(size) && size.length === 2 && size.every((n) => typeof n === 'number')) return `${size[0]}x${size[1]}`;
  throw new Error(`size must be "fit" or [width, height], got ${shown(size)}`);
}

/**
 * The settings an attribute and a property keep in sync. `parse`: the attribute's text to the
 * value the VideoReflection takes (throws naming the problem); `format`: a property's value to
 * the attribute's text (throws for a value of the wrong type); `apply` and `read`: set and get
 * it on the live VideoReflection, which checks the value itself. A new setting is one more
 * entry here and one line in video-reflection-element.d.ts.
 */
const SETTINGS = [
  { attribute: 'method', property: 'method', parse: (text) => text.trim(), format: formatMethod, apply: (view, name) => view.setMethod(name), read: (view) => view.method },
  { attribute: 'reflectivity', property: 'reflectivity', parse: parseNumber('reflectivity'), format: formatNumber('reflectivity'), apply: (view, r) => view.setReflectivity(r), read: (view) => view.reflectivity },
  { attribute: 'roughness', property: 'roughness', parse: parseNumber('roughness'), format: formatNumber('roughness'), apply: (view, r) => view.setRoughness(r), read: (view) => view.roughness },
  { attribute: 'glossy-estimate', property: 'glossyEstimate', parse: (text) => text.trim(), format: formatEstimate, apply: (view, name) => view.setGlossyEstimate(name), read: (view) => view.glossyEstimate },
  // Removing the attribute (or setting the property to null) turns Fresnel off: its default.
  { attribute: 'fresnel-f0', property: 'fresnelF0', parse: parseNumber('fresnel-f0'), format: formatNumber('fresnelF0'), apply: (view, f0) => view.setFresnelF0(f0), read: (view) => view.fresnelF0 },
  { attribute: 'camera', property: 'camera', parse: parseCamera, format: formatCamera, apply: (view, camera) => view.setCamera(camera), read: (view) => view.camera },
  { attribute: 'size', property: 'size', parse: parseSize, format: formatSize, apply: (view, size) => view.setSize(size), read: (view) => view.size },
  { attribute: 'vertex-budget', property: 'vertexBudget', parse: parseNumber('vertex-budget'), format: formatNumber('vertexBudget'), apply: (view, n) => view.setVertexBudget(n), read: (view) => view.vertexBudget },
];

const STYLE = `
  :host { display: inline-block; position: relative; width: 300px; height: 150px; overflow: hidden; }
  :host([hidden]) { display: none; }
  canvas { display: block; width: 100%; height: 100%; }
  .message { position: absolute; left: 0; right: 0; bottom: 0; margin: 0; padding: 0.5em 0.75em;
    background: rgb(0 0 0 / 0.8); color: #fff; font: 13px/1.4 system-ui, sans-serif; white-space: pre-line; }
  .message[hidden] { display: none; }
  /* A <video> child stays rendered, or Chromium pauses a muted autoplaying one. */
  .source { position: absolute; left: 0; top: 0; width: 1px; height: 1px; overflow: hidden; opacity: 0; pointer-events: none; }
`;

// Where no DOM exists (a bundler or a server importing the module), the class is defined over
// a stand-in and never registered.
const ElementBase = globalThis.HTMLElement ?? class {};

export class VideoReflectionElement extends ElementBase {
  static observedAttributes = ['src', 'scene', 'backend', ...SETTINGS.map((s) => s.attribute)];

  // The settings' properties: the live value while the renderer runs, else the attribute's;
  // setting one sets the attribute, which the element applies.
  static {
    for (const setting of SETTINGS) {
      Object.defineProperty(this.prototype, setting.property, {
        configurable: true,
        enumerable: true,
        get() {
          if (this.#view) return setting.read(this.#view);
          const text = this.getAttribute(setting.attribute);
          try {
            return text === null ? null : setting.parse(text);
          } catch {
            return null;
          }
        },
        set(value) {
          this.#setProperty(setting, value);
        },
      });
    }
  }

  #view = null;
  #canvas = null;
  #builtInScene = ''; // the built-in room's JSON, drawn again when the scene attribute goes
  #sceneQueue = Promise.resolve(); // the scenes asked for, drawn in turn
  #canvasBackend = undefined; // the backend attribute the canvas's context was made for
  #message;
  #slot;
  #starting = false;
  #generation = 0; // a start in flight gives up when this moves on
  #defaults = {}; // property -> the value a removed attribute goes back to
  #appliedFromProperty = null; // the attribute a property set is writing, applied already
  #messages = new Map(); // what went wrong, by cause; shown inside the element

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    const style = document.createElement('style');
    style.textContent = STYLE;
    this.#message = document.createElement('p');
    this.#message.className = 'message';
    this.#message.setAttribute('part', 'message');
    this.#message.setAttribute('role', 'alert');
    this.#message.hidden = true;
    const source = document.createElement('div');
    source.className = 'source';
    this.#slot = document.createElement('slot');
    source.append(this.#slot);
    root.append(style, this.#message, source);
    this.#slot.addEventListener('slotchange', () => this.#sourceChanged());
  }

  /** The VideoReflection drawing in this element, or null while it starts or is removed. */
  get view() {
    return this.#view;
  }

  get src() {
    return this.getAttribute('src') ?? '';
  }

  set src(value) {
    if (value !== null && value !== undefined && typeof value !== 'string' && !(value instanceof URL)) {
      this.#inputError('src', `src must be a video's address (a string or URL), got ${shown(value)}; kept ${shown(this.src)}`);
      return;
    }
    if (this.#messages.delete('attribute:src')) this.#showMessages();
    this.#reflect('src', value, String);
  }

  get scene() {
    return this.getAttribute('scene') ?? '';
  }

  set scene(value) {
    if (value !== null && value !== undefined && typeof value !== 'string' && !(value instanceof URL)) {
      this.#inputError('scene', `scene must be a glTF file's address (a string or URL), got ${shown(value)}; kept ${shown(this.scene)}`);
      return;
    }
    if (this.#messages.delete('attribute:scene')) this.#showMessages();
    // '' is no scene attribute: the built-in room.
    this.#reflect('scene', value === '' ? null : value, String);
  }

  get backend() {
    const value = this.getAttribute('backend');
    return BACKENDS.includes(value) ? value : null;
  }

  set backend(value) {
    if (value !== null && value !== undefined && !BACKENDS.includes(value)) {
      this.#inputError('backend', `backend must be "webgpu" or "webgl2" (or null: the best available), got ${shown(value)}; kept ${shown(this.getAttribute('backend'))}`);
      return;
    }
    if (this.#messages.delete('attribute:backend')) this.#showMessages();
    this.#reflect('backend', value, String);
  }

  // EventTarget's; a listener it refuses is refused with a kind, as the renderer's errors are.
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

  connectedCallback() {
    // Properties set before the element was defined shadow the class's accessors.
    for (const name of ['src', 'scene', 'backend', ...SETTINGS.map((s) => s.property)]) {
      if (Object.hasOwn(this, name)) {
        const value = this[name];
        delete this[name];
        this[name] = value;
      }
    }
    if (!this.#view && !this.#starting) this.#start();
  }

  disconnectedCallback() {
    // Moved within the page (removed and inserted in one task): keep the renderer.
    queueMicrotask(() => {
      if (!this.isConnected) this.#stop();
    });
  }

  attributeChangedCallback(name, previous, value) {
    if (previous === value || !this.#view) return; // a starting renderer reads every attribute
    if (name === this.#appliedFromProperty) return; // #setProperty applied it already
    if (name === 'src') this.#sourceChanged();
    else if (name === 'scene') this.#sceneChanged();
    else if (name === 'backend') {
      if (value !== null && !BACKENDS.includes(value)) {
        this.#inputError('backend', `backend="${value}" is not "webgpu" or "webgl2"; the renderer keeps drawing as it was`);
        return;
      }
      if (this.#messages.delete('attribute:backend')) this.#showMessages();
      if ((this.backend ?? undefined) === this.#canvasBackend) return; // the same backend still
      this.#stop();
      if (this.isConnected) this.#start();
    } else this.#apply(SETTINGS.find((s) => s.attribute === name));
  }

  // --- the renderer's life ------------------------------------------------------------

  async #start() {
    const generation = ++this.#generation;
    this.#starting = true;
    this.#messages.clear();
    this.#showMessages();
    const backendText = this.getAttribute('backend');
    if (backendText !== null && !BACKENDS.includes(backendText)) {
      this.#inputError('backend', `backend="${backendText}" is not "webgpu" or "webgl2"; using the best available`);
    }
    const backend = this.backend ?? undefined;
    if (!this.#canvas || this.#canvasBackend !== backend) {
      // A canvas keeps the kind of context it first gave, so another backend needs another.
      this.#canvas?.remove();
      this.#canvas = document.createElement('canvas');
      this.#canvas.setAttribute('part', 'canvas');
      this.#canvasBackend = backend;
      this.shadowRoot.prepend(this.#canvas);
    }
    let view;
    try {
      view = await createVideoReflection(this.#canvas, {
        video: this.#source(),
        backend,
        autostart: false,
        onError: (message) => console.warn(`<${TAG_NAME}>: ${message}`),
      });
    } catch (err) {
      if (generation !== this.#generation) return;
      this.#starting = false;
      this.#fail('start', { message: errorText(err), error: err, fatal: true, kind: err?.kind ?? 'internal' });
      return;
    }
    if (generation !== this.#generation) {
      view.destroy(); // removed while it started
      return;
    }
    this.#starting = false;
    this.#view = view;
    for (const type of FORWARDED_EVENTS) view.addEventListener(type, (event) => this.#forward(event));
    for (const setting of SETTINGS) this.#defaults[setting.property] = setting.read(view);
    this.#builtInScene = view.sceneJson();
    if (this.hasAttribute('scene')) this.#sceneChanged();
    for (const setting of SETTINGS) if (this.hasAttribute(setting.attribute)) this.#apply(setting);
    view.start();
  }

  /** Draws the `scene` attribute's glTF file, or the built-in room without one, after the
   * scenes asked for before it (so the last one set is the one drawn, whichever file loads
   * faster). */
  #sceneChanged() {
    this.#sceneQueue = this.#sceneQueue.then(() => this.#drawScene());
  }

  /** The `scene` attribute's scene drawn now; a file that fails keeps the scene drawn. The
   * settings' attributes apply to the scene loaded. Never throws. */
  async #drawScene() {
    const view = this.#view;
    if (!view) return;
    const address = this.getAttribute('scene');
    if (this.#messages.delete('attribute:scene')) this.#showMessages();
    if (!address) {
      try {
        view.setScene(this.#builtInScene);
      } catch (err) {
        this.#inputError('scene', `the built-in room could not be drawn again: ${errorText(err)}`, err?.kind);
      }
      return;
    }
    try {
      const summary = await view.loadScene(address);
      if (view !== this.#view) return;
      // The file's camera and floor, then what the element's attributes say.
      for (const setting of SETTINGS) if (this.hasAttribute(setting.attribute) && setting.attribute !== 'vertex-budget') this.#apply(setting);
      this.dispatchEvent(new CustomEvent('sceneload', { detail: summary }));
    } catch (err) {
      if (view === this.#view) this.#inputError('scene', `scene="${address}": ${errorText(err)}; kept the scene drawn`, err?.kind);
    }
  }

  #stop() {
    this.#generation += 1; // a start in flight destroys what it made
    this.#starting = false;
    const view = this.#view;
    this.#view = null;
    view?.destroy();
  }

  // --- attributes and properties ------------------------------------------------------

  #source() {
    const src = this.getAttribute('src')?.trim();
    if (src) return src;
    return this.#slot.assignedElements().find((e) => e instanceof HTMLVideoElement);
  }

  #sourceChanged() {
    const view = this.#view;
    if (!view) return;
    const source = this.#source();
    if (!source || source === view.video) return;
    this.#messages.delete('video');
    this.#showMessages();
    view.setVideo(source).catch(() => {}); // a failure is reported as an 'error' event
  }

  /**
   * A setting's property set to `value`: checked (its type, then the renderer's own check where
   * it runs) before its attribute is written, so that a refused value changes neither; null
   * or undefined removes the attribute (the default again).
   */
  #setProperty(setting, value) {
    if (value === null || value === undefined) {
      this.removeAttribute(setting.attribute);
      return;
    }
    const name = setting.attribute;
    let text;
    let parsed;
    try {
      text = setting.format(value);
      parsed = setting.parse(text);
    } catch (err) {
      this.#inputError(name, `${errorText(err)}; kept ${this.#kept(setting)}`);
      return;
    }
    const view = this.#view;
    if (!view) {
      this.setAttribute(name, text); // checked by the renderer when it starts
      return;
    }
    try {
      setting.apply(view, parsed);
    } catch (err) {
      this.#inputError(name, `${name}="${text}": ${errorText(err)}; kept ${this.#kept(setting)}`, err?.kind);
      return;
    }
    if (this.#messages.delete(`attribute:${name}`)) this.#showMessages();
    this.#appliedFromProperty = name;
    try {
      this.setAttribute(name, text);
    } finally {
      this.#appliedFromProperty = null;
    }
  }

  /** Sets the attribute `name` from a property's value (null or undefined removes it). */
  #reflect(name, value, format) {
    if (value === null || value === undefined) {
      this.removeAttribute(name);
      return;
    }
    let text;
    try {
      text = format(value);
    } catch (err) {
      this.#inputError(name, errorText(err));
      return;
    }
    this.setAttribute(name, text);
  }

  /** Gives the live renderer the attribute's value, or the default when it was removed. */
  #apply(setting) {
    const view = this.#view;
    const text = this.getAttribute(setting.attribute);
    try {
      setting.apply(view, text === null ? this.#defaults[setting.property] : setting.parse(text));
    } catch (err) {
      this.#inputError(setting.attribute, `${setting.attribute}="${text}": ${errorText(err)}; kept ${this.#kept(setting)}`, err?.kind);
      return;
    }
    if (this.#messages.delete(`attribute:${setting.attribute}`)) this.#showMessages();
  }

  // --- events and messages ------------------------------------------------------------

  #forward(event) {
    if (event.type === 'error') this.#messages.set(event.detail.kind, event.detail.message);
    if (event.type === 'videoready') this.#messages.delete('video');
    if (event.type === 'restored') this.#messages.delete('context');
    if (event.type !== 'frame') this.#showMessages();
    this.dispatchEvent(new CustomEvent(event.type, { detail: event.detail }));
  }

  /** The value a refused setting keeps, as a message shows it (never throws: the renderer
   * may be restarting). */
  #kept(setting) {
    try {
      return JSON.stringify(this[setting.property]) ?? 'null';
    } catch {
      return 'the value before';
    }
  }

  /** A refused attribute or property: kind 'input', or the renderer's (say 'context' while it
   * restarts after a lost context). */
  #inputError(attribute, message, kind = 'input') {
    this.#fail(`attribute:${attribute}`, { message, error: null, fatal: false, kind: typeof kind === 'string' ? kind : 'input', attribute });
  }

  #fail(cause, detail) {
    this.#messages.set(cause, detail.message);
    this.#showMessages();
    console.warn(`<${TAG_NAME}>: ${detail.message}`);
    this.dispatchEvent(new CustomEvent('error', { detail }));
  }

  #showMessages() {
    this.#message.textContent = [...this.#messages.values()].join('\n');
    this.#message.hidden = this.#messages.size === 0;
  }
}

if (globalThis.customElements && !customElements.get(TAG_NAME)) customElements.define(TAG_NAME, VideoReflectionElement);
