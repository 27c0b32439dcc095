// Control panel: reflection-method radios, backend/adapter readout, live FPS and
// video uploads per second. Plain DOM, no framework.
//
//   const panel = buildPanel(container, app, { methods, onStatus, onMethodChange });
//   panel.tick(rafTimestamp);   // once per frame, after app.frame()
//   panel.setApp(newApp);       // after the renderer was rebuilt
//   panel.setEnabled(false);    // after a fatal error
//   panel.destroy();

const LABELS = {
  none: 'None',
  stencil: 'Stencil',
  geometric: 'Geometric',
};

const SAMPLE_MS = 500;

function labelFor(name) {
  if (Object.hasOwn(LABELS, name)) return LABELS[name];
  const words = String(name).replace(/[-_]+/g, ' ').trim();
  return words.charAt(0).toUpperCase() + words.slice(1);
}

function errorText(err) {
  if (err instanceof Error) return err.message || err.name;
  return String(err);
}

function el(tag, props = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (key === 'text') node.textContent = value;
    else if (key === 'className') node.className = value;
    else node.setAttribute(key, value);
  }
  for (const child of children) node.append(child);
  return node;
}

// Keys that must not trigger shortcuts: the user is typing somewhere.
function isTypingTarget(target) {
  if (!(target instanceof Element)) return false;
  if (target.isContentEditable) return true;
  if (target instanceof HTMLTextAreaElement || target instanceof HTMLSelectElement) return true;
  if (target instanceof HTMLInputElement) {
    return !['radio', 'checkbox', 'button', 'submit', 'reset', 'range'].includes(target.type);
  }
  return false;
}

/**
 * Builds the panel into `container` (its previous content is replaced).
 * @param {HTMLElement} container
 * @param {object} app  the wasm App
 * @param {object} [options]
 * @param {string[]} [options.methods]  defaults to App.methods() via app.constructor
 * @param {(text: string, kind?: string) => void} [options.onStatus]  shows a message
 * @param {(name: string) => void} [options.onMethodChange]  after a successful switch
 */
export function buildPanel(container, app, options = {}) {
  const methods = Array.from(options.methods ?? app.constructor.methods(), String);
  const onStatus = options.onStatus ?? ((text) => console.warn(text));
  const onMethodChange = options.onMethodChange ?? (() => {});

  let current = app;
  let lastError = false; // whether the status line holds one of our errors

  // --- Reflection method -------------------------------------------------
  const fieldset = el('fieldset');
  fieldset.append(el('legend', { text: 'Reflection method' }));
  const group = el('div', { className: 'methods' });
  fieldset.append(group);

  const inputs = new Map();
  methods.forEach((name, i) => {
    const id = `method-${name.replace(/[^A-Za-z0-9_-]/g, '_')}`;
    const input = el('input', { type: 'radio', name: 'method', id, value: name });
    const label = el('label', { for: id });
    if (i < 9) {
      input.setAttribute('aria-keyshortcuts', String(i + 1));
      label.append(input, el('kbd', { 'aria-hidden': 'true', text: String(i + 1) }), labelFor(name));
    } else {
      label.append(input, labelFor(name));
    }
    input.addEventListener('change', () => {
      if (input.checked) select(name);
    });
    inputs.set(name, input);
    group.append(label);
  });

  // --- Readouts ------------------------------------------------------------
  const backendOut = el('dd');
  const adapterOut = el('dd');
  const fpsOut = el('dd', { text: '–' });
  const uploadsOut = el('dd', { text: '–' });
  const info = el('dl', {}, [
    el('dt', { text: 'Backend' }), backendOut,
    el('dt', { text: 'Adapter' }), adapterOut,
    el('dt', { text: 'Frames/s' }), fpsOut,
    el('dt', { text: 'Uploads/s' }), uploadsOut,
  ]);

  container.replaceChildren(fieldset, info);

  function showIdentity() {
    backendOut.textContent = safeCall(() => current.backend(), '?');
    const adapter = safeCall(() => current.adapterName(), '');
    adapterOut.textContent = adapter || 'unknown';
  }

  function safeCall(fn, fallback) {
    try {
      return fn();
    } catch {
      return fallback;
    }
  }

  // Checks the radio of the app's current method.
  function sync() {
    const active = safeCall(() => current.method(), null);
    for (const [name, input] of inputs) input.checked = name === active;
  }

  function select(name) {
    try {
      current.setMethod(name);
    } catch (err) {
      lastError = true;
      onStatus(`Could not switch to the "${name}" reflection method: ${errorText(err)}`, 'error');
      sync();
      return;
    }
    if (lastError) {
      lastError = false;
      onStatus('');
    }
    const input = inputs.get(name);
    if (input && !input.checked) input.checked = true;
    onMethodChange(name);
  }

  // --- Keyboard shortcuts: 1..9 pick the n-th method -----------------------
  function onKeyDown(event) {
    if (event.defaultPrevented || event.repeat) return;
    if (event.ctrlKey || event.altKey || event.metaKey) return;
    if (fieldset.disabled || isTypingTarget(event.target)) return;
    if (!/^[1-9]$/.test(event.key)) return;
    const name = methods[Number(event.key) - 1];
    if (name === undefined) return;
    event.preventDefault();
    select(name);
  }
  window.addEventListener('keydown', onKeyDown);

  // --- FPS / uploads per second from rAF timestamps ------------------------
  let sampleStart = null;
  let sampleFrames = 0;
  let sampleUploads = 0;

  function resetSample() {
    sampleStart = null;
    sampleFrames = 0;
  }

  function tick(timestamp) {
    const uploads = safeCall(() => current.uploads(), 0);
    if (sampleStart === null) {
      sampleStart = timestamp;
      sampleFrames = 0;
      sampleUploads = uploads;
      return;
    }
    sampleFrames += 1;
    const elapsed = timestamp - sampleStart;
    if (elapsed < SAMPLE_MS) return;
    const fps = (sampleFrames * 1000) / elapsed;
    const ups = (Math.max(0, uploads - sampleUploads) * 1000) / elapsed;
    fpsOut.textContent = fps.toFixed(fps < 10 ? 1 : 0);
    uploadsOut.textContent = ups.toFixed(ups < 10 && ups > 0 ? 1 : 0);
    sampleStart = timestamp;
    sampleFrames = 0;
    sampleUploads = uploads;
  }

  // A long gap (tab hidden, rAF paused) would show a bogus low rate: restart.
  function onVisibility() {
    if (document.visibilityState === 'visible') resetSample();
  }
  document.addEventListener('visibilitychange', onVisibility);

  showIdentity();
  sync();

  return {
    tick,
    sync,
    setApp(newApp) {
      current = newApp;
      resetSample();
      showIdentity();
      sync();
    },
    setEnabled(enabled) {
      fieldset.disabled = !enabled;
      if (!enabled) {
        fpsOut.textContent = '–';
        uploadsOut.textContent = '–';
        resetSample();
      }
    },
    destroy() {
      window.removeEventListener('keydown', onKeyDown);
      document.removeEventListener('visibilitychange', onVisibility);
      container.replaceChildren();
    },
  };
}
