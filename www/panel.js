// The control panel: plain DOM, no framework. It only shows controls and calls back; the
// page (main.js) owns the state and the renderer.
//
//   const panel = buildPanel(container, { methods, resolutions, complexities, views, scenes, on: {...} });
//   panel.set({ method, view, reflectivity, roughness, fresnelF0, resolution, complexity, scene, sceneLabel });
//                                                   // reflect state (fresnelF0 null: off)
//   panel.setVideo({ label, paused, time, duration, loop, loading });
//   panel.setStats(stats);   // VideoReflection.stats()
//   panel.setEnabled(false);
//   panel.methodForKey(n);   // the method key n (1-9) picks

function el(tag, props = {}, children = []) {
  const node = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'text') node.textContent = value;
    else if (key === 'className') node.className = value;
    else node.setAttribute(key, value === true ? '' : value);
  }
  for (const child of children) if (child !== null && child !== undefined) node.append(child);
  return node;
}

function section(title, ...children) {
  return el('fieldset', {}, [el('legend', { text: title }), ...children]);
}

function formatTime(seconds) {
  if (!Number.isFinite(seconds)) return '–:––';
  const s = Math.max(0, Math.floor(seconds));
  return `${Math.floor(s / 60)}:${String(s % 60).padStart(2, '0')}`;
}

const GRAPH_MS = 100; // the graph's full height, ms

/**
 * @param {HTMLElement} container
 * @param {object} o
 * @param {{name: string, label: string, description: string}[]} o.methods  from the registry
 *   (VideoReflection.methodInfo)
 * @param {{key: string, label: string}[]} o.resolutions
 * @param {number[]} o.complexities
 * @param {{key: string, label: string, title: string, shortcut: string}[]} o.views
 * @param {{key: string, label: string}[]} o.scenes  the rooms to choose from ('' is the built-in)
 * @param {object} o.on  callbacks: method(name), view(key), reset(), reflectivity(v),
 *   roughness(v), glossyEstimate(name), fresnel(f0, or null: off), resolution(key), complexity(n), scene(key),
 *   sceneFile(File[]), sample(),
 *   file(File), url(string), webcam(), playPause(), seek(seconds), loop(bool), hide()
 */
export function buildPanel(container, o) {
  const on = o.on;

  // --- method ---------------------------------------------------------------
  // One radio per method, or per family of variants (the texture method at each size),
  // whose list picks the variant. Keys 1-9 pick the radios in order.
  const choices = []; // { names: [...], input, select? }
  for (const info of o.methods) {
    const family = info.variant?.family;
    const existing = family && choices.find((c) => c.family === family);
    if (existing) existing.variants.push(info);
    else choices.push({ family, variants: [info] });
  }
  const methodInputs = new Map(); // method name -> its radio
  const variantSelects = new Map(); // method name -> its family's list
  const methodGroup = el('div', { className: 'choices', role: 'radiogroup' });
  choices.forEach((choice, i) => {
    const first = choice.variants[0];
    const id = `method-${(choice.family ?? first.name).replace(/[^A-Za-z0-9_-]/g, '_')}`;
    const input = el('input', { type: 'radio', name: 'method', id, value: first.name });
    const key = i < 9 ? String(i + 1) : null;
    if (key) input.setAttribute('aria-keyshortcuts', key);
    const text = choice.family ? first.variant.familyLabel : first.label;
    const label = el('label', { for: id, title: first.description }, [
      input,
      key ? el('kbd', { 'aria-hidden': 'true', text: key }) : null,
      text,
    ]);
    choice.pick = () => on.method(choice.select ? choice.select.value : first.name);
    input.addEventListener('change', () => input.checked && choice.pick());
    choice.input = input;
    if (choice.family) {
      const select = el('select', { 'aria-label': `${text}: size`, id: `${id}-variant` });
      for (const v of choice.variants) {
        select.append(el('option', { value: v.name, title: v.description, text: v.variant.label }));
        variantSelects.set(v.name, select);
      }
      select.addEventListener('change', () => {
        input.checked = true;
        label.title = choice.variants.find((v) => v.name === select.value).description;
        on.method(select.value);
      });
      choice.select = select;
      methodGroup.append(el('div', { className: 'variant-choice' }, [label, select]));
    } else {
      methodGroup.append(label);
    }
    for (const v of choice.variants) methodInputs.set(v.name, input);
  });

  /** The method key `n` (1-9) picks: its radio's, with the variant its list shows. */
  function methodForKey(n) {
    const choice = choices[n - 1];
    return choice && (choice.select ? choice.select.value : choice.variants[0].name);
  }

  // --- view -----------------------------------------------------------------
  const viewButtons = new Map();
  const viewRow = el('div', { className: 'buttons' });
  for (const v of o.views) {
    const button = el('button', { type: 'button', title: v.title, 'aria-keyshortcuts': v.shortcut, 'data-view': v.key }, [
      el('kbd', { 'aria-hidden': 'true', text: v.shortcut }),
      v.label,
    ]);
    button.addEventListener('click', () => on.view(v.key));
    viewButtons.set(v.key, button);
    viewRow.append(button);
  }
  const resetButton = el('button', { type: 'button', title: 'Back to the current preset view', 'aria-keyshortcuts': 'R', id: 'reset-view' }, [
    el('kbd', { 'aria-hidden': 'true', text: 'R' }),
    'Reset',
  ]);
  resetButton.addEventListener('click', () => on.reset());
  viewRow.append(resetButton);
  const viewHint = el('p', {
    className: 'hint',
    text: 'Drag to orbit · right-drag or Shift+drag to pan · wheel or pinch to zoom · arrow keys orbit, Shift+arrows pan, +/− zoom',
  });

  // --- floor, resolution, complexity -----------------------------------------
  const reflectivity = el('input', { type: 'range', id: 'reflectivity', min: '0', max: '1', step: '0.01' });
  const reflectivityOut = el('output', { for: 'reflectivity' });
  reflectivity.addEventListener('input', () => {
    reflectivityOut.textContent = Number(reflectivity.value).toFixed(2);
    on.reflectivity(Number(reflectivity.value));
  });

  // The floor's material: roughness (0 is a mirror) and Schlick's Fresnel, off or on with its
  // F0. Only some methods draw it (`roughFloor` in the registry); the hint says which, louder
  // when another is shown.
  const roughness = el('input', { type: 'range', id: 'roughness', min: '0', max: '1', step: '0.01', value: '0', 'aria-describedby': 'roughness-hint' });
  const roughnessOut = el('output', { for: 'roughness', id: 'roughness-value', text: '0.00' });
  roughness.addEventListener('input', () => {
    roughnessOut.textContent = Number(roughness.value).toFixed(2);
    updateMaterialHint();
    on.roughness(Number(roughness.value));
  });
  // How `geometric` draws it: the screen as an area light (fast), or the lobe sampled (the
  // reference).
  const estimate = el('select', { id: 'glossy-estimate', title: 'How geometric draws a rough floor: the screen as an area light (LTC, the faster) or 32 samples of the lobe (the reference)' });
  estimate.append(el('option', { value: 'area-light', text: 'area light (LTC)' }), el('option', { value: 'sampled-lobe', text: 'sampled lobe (reference)' }));
  estimate.addEventListener('change', () => on.glossyEstimate(estimate.value));
  // Inline flex: none, as the slider row's inputs otherwise stretch.
  const fresnel = el('input', { type: 'checkbox', id: 'fresnel', 'aria-describedby': 'roughness-hint', style: 'flex: none; margin: 0' });
  const f0 = el('input', {
    type: 'number',
    id: 'fresnel-f0',
    min: '0',
    max: '1',
    step: '0.01',
    value: '0.04',
    'aria-label': 'Fresnel F0: the reflectance at normal incidence (0.04: polished stone)',
    title: 'F0: the reflectance looking straight down (0.04: polished stone); grazing views reflect more',
    style: 'flex: none; width: 5em',
  });
  // valueAsNumber: NaN for an empty field, which the renderer refuses with a message.
  const fresnelValue = () => (fresnel.checked ? f0.valueAsNumber : null);
  fresnel.addEventListener('change', () => {
    updateMaterialHint();
    on.fresnel(fresnelValue());
  });
  f0.addEventListener('input', () => {
    if (fresnel.checked) on.fresnel(fresnelValue());
  });
  // The methods that draw a rough floor, one name per family ("Geometric, Render to texture").
  const roughLabels = [...new Set(o.methods.filter((m) => m.roughFloor).map((m) => m.variant?.familyLabel ?? m.label))];
  const roughList = roughLabels.join(' and ');
  const materialHint = el('p', { className: 'hint', id: 'roughness-hint', style: 'grid-column: 1 / -1' });
  let shownMethod = null; // the method panel.set last reflected
  function updateMaterialHint() {
    const rough = Number(roughness.value) > 0 || fresnel.checked;
    const shown = o.methods.find((m) => m.name === shownMethod);
    const other = shown !== undefined && !shown.roughFloor;
    const label = shown?.label ?? shownMethod;
    materialHint.textContent = rough && other
      ? `Only ${roughList} draw the floor rough: ${label} shows a mirror.`
      : `Roughness and Fresnel: only ${roughList} draw them; the others show a mirror.`;
    materialHint.dataset.inactive = String(rough && other);
  }
  updateMaterialHint();

  const resolution = el('select', { id: 'resolution', title: 'The drawing buffer size; the canvas is scaled to the window' });
  for (const r of o.resolutions) resolution.append(el('option', { value: r.key, text: r.label }));
  resolution.addEventListener('change', () => on.resolution(resolution.value));

  const complexity = el('select', { id: 'complexity', title: 'About how many vertices the scene has (the pillars are tessellated finer)' });
  const addComplexity = (n, note = '') =>
    complexity.append(el('option', { value: String(n), text: `${n.toLocaleString('en-US')}${note}` }));
  o.complexities.forEach((n, i) => addComplexity(n, i === 0 ? ' (paper)' : ''));
  complexity.addEventListener('change', () => on.complexity(Number(complexity.value)));

  // The scene: the built-in room, a sample glTF scene, or the user's .glb.
  const scene = el('select', { id: 'scene-choice', title: 'The room drawn: the built-in one, or a glTF scene with a screen and a mirror' });
  for (const sc of o.scenes) scene.append(el('option', { value: sc.key, text: sc.label }));
  scene.addEventListener('change', () => on.scene(scene.value));
  // A .glb, or a .gltf chosen with the files it names (its .bin).
  const sceneInput = el('input', { type: 'file', id: 'scene-file', accept: '.glb,.gltf,.bin,model/gltf-binary,model/gltf+json', multiple: true, className: 'visually-hidden' });
  sceneInput.addEventListener('change', () => {
    const files = [...(sceneInput.files || [])];
    if (files.length) on.sceneFile(files);
    sceneInput.value = '';
  });
  const sceneButton = el('label', { for: 'scene-file', className: 'button', role: 'button', tabindex: '0', text: 'glTF…', title: 'Your glTF scene: a .glb, or a .gltf chosen with its .bin; its screen plays the video, its floor mirror reflects it' });
  sceneButton.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      sceneInput.click();
    }
  });

  const settings = el('div', { className: 'grid' }, [
    el('label', { for: 'scene-choice', text: 'Room' }),
    el('span', { className: 'scene-row' }, [scene, sceneButton, sceneInput]),
    el('label', { for: 'reflectivity', text: 'Reflectivity' }),
    el('span', { className: 'slider' }, [reflectivity, reflectivityOut]),
    el('label', { for: 'roughness', text: 'Roughness' }),
    el('span', { className: 'slider' }, [roughness, roughnessOut]),
    el('label', { for: 'glossy-estimate', text: 'Rough by' }),
    estimate,
    el('label', { for: 'fresnel', text: 'Fresnel' }),
    el('span', { className: 'slider' }, [fresnel, el('label', { for: 'fresnel-f0', text: 'F0' }), f0]),
    materialHint,
    el('label', { for: 'resolution', text: 'Resolution' }),
    resolution,
    el('label', { for: 'complexity', text: 'Vertices' }),
    complexity,
  ]);

  // --- video ----------------------------------------------------------------
  const fileInput = el('input', { type: 'file', id: 'video-file', accept: 'video/*', className: 'visually-hidden' });
  fileInput.addEventListener('change', () => {
    const file = fileInput.files && fileInput.files[0];
    if (file) on.file(file);
    fileInput.value = '';
  });
  const sampleButton = el('button', { type: 'button', id: 'video-sample', text: 'Sample' });
  sampleButton.addEventListener('click', () => on.sample());
  const fileButton = el('label', { for: 'video-file', className: 'button', role: 'button', tabindex: '0', text: 'File…' });
  fileButton.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      fileInput.click();
    }
  });
  const webcamButton = el('button', { type: 'button', id: 'video-webcam', text: 'Webcam' });
  webcamButton.addEventListener('click', () => on.webcam());
  const urlInput = el('input', { type: 'url', id: 'video-url', placeholder: 'https://…/video.webm', 'aria-label': 'Video address' });
  const urlForm = el('form', { className: 'url' }, [urlInput, el('button', { type: 'submit', text: 'Load' })]);
  urlForm.addEventListener('submit', (e) => {
    e.preventDefault();
    if (urlInput.value.trim()) on.url(urlInput.value.trim());
  });

  const playButton = el('button', { type: 'button', id: 'play', 'aria-keyshortcuts': 'Space', title: 'Play / pause (Space)', text: 'Pause' });
  playButton.addEventListener('click', () => on.playPause());
  const seek = el('input', { type: 'range', id: 'seek', min: '0', max: '1', step: 'any', value: '0', 'aria-label': 'Position in the video' });
  let seeking = false;
  seek.addEventListener('input', () => {
    seeking = true;
    on.seek(Number(seek.value));
  });
  seek.addEventListener('change', () => {
    seeking = false;
  });
  const timeOut = el('output', { id: 'video-time', text: '–:–– / –:––' });
  const loop = el('input', { type: 'checkbox', id: 'loop' });
  loop.addEventListener('change', () => on.loop(loop.checked));
  const videoLabel = el('p', { className: 'source', id: 'video-label' });
  const videoLoading = el('span', { className: 'spinner small', hidden: true, 'aria-label': 'Loading the video' });

  const videoSection = section(
    'Video',
    el('div', { className: 'buttons' }, [sampleButton, fileButton, fileInput, webcamButton]),
    urlForm,
    el('div', { className: 'transport' }, [
      playButton,
      seek,
      timeOut,
      el('label', { for: 'loop', className: 'check' }, [loop, 'Loop']),
    ]),
    el('div', { className: 'source-row' }, [videoLoading, videoLabel]),
    el('p', { className: 'hint', text: 'Or drop a video file anywhere on the page.' }),
  );

  // --- stats ------------------------------------------------------------------
  const out = {};
  const stat = (key, label) => {
    out[key] = el('dd', { id: `stat-${key}`, text: '–' });
    return [el('dt', { text: label }), out[key]];
  };
  const graph = el('canvas', { className: 'graph', width: '240', height: '48', 'aria-label': 'Frame times over the last seconds', role: 'img' });
  const stats = el('dl', { className: 'stats' }, [
    ...stat('fps', 'Frames/s'),
    ...stat('backend', 'Backend'),
    ...stat('adapter', 'Adapter'),
    ...stat('size', 'Drawing buffer'),
    ...stat('vertices', 'Vertices'),
    ...stat('uploads', 'Video uploads/s'),
  ]);
  const statsSection = section('Statistics', graph, stats);

  // --- shell -----------------------------------------------------------------
  const hideButton = el('button', { type: 'button', className: 'hide', title: 'Hide the panel (H)', 'aria-keyshortcuts': 'H', text: 'Hide' });
  hideButton.addEventListener('click', () => on.hide());
  const body = el('div', { className: 'panel-body' }, [
    section('Reflection method', methodGroup),
    section('View', viewRow, viewHint),
    section('Scene', settings),
    videoSection,
    statsSection,
    el('p', { className: 'hint keys', text: 'Keys: 1–9 method · A/B views · R reset · Space play/pause · H hide the panel' }),
  ]);
  const details = el('details', { open: true }, [
    el('summary', {}, [el('span', { text: 'Video reflection' }), hideButton]),
    body,
  ]);
  container.replaceChildren(details);
  if (window.matchMedia && window.matchMedia('(max-width: 600px)').matches) details.open = false;

  // --- updates -----------------------------------------------------------------
  function set(state) {
    if (state.method !== undefined) {
      for (const input of methodInputs.values()) input.checked = false;
      const input = methodInputs.get(state.method);
      if (input) input.checked = true;
      const select = variantSelects.get(state.method);
      if (select) select.value = state.method;
    }
    if (state.method !== undefined) {
      shownMethod = state.method;
      updateMaterialHint();
    }
    if (state.view !== undefined) {
      for (const [key, button] of viewButtons) button.setAttribute('aria-pressed', String(key === state.view));
    }
    if (state.reflectivity !== undefined && document.activeElement !== reflectivity) {
      reflectivity.value = String(state.reflectivity);
      reflectivityOut.textContent = Number(state.reflectivity).toFixed(2);
    }
    if (state.roughness !== undefined && document.activeElement !== roughness) {
      roughness.value = String(state.roughness);
      roughnessOut.textContent = Number(state.roughness).toFixed(2);
      updateMaterialHint();
    }
    if (state.glossyEstimate !== undefined) estimate.value = state.glossyEstimate;
    // null: Fresnel off; the F0 field keeps its last value for the next time it is turned on.
    if (state.fresnelF0 !== undefined && document.activeElement !== fresnel && document.activeElement !== f0) {
      fresnel.checked = state.fresnelF0 !== null;
      if (state.fresnelF0 !== null) f0.value = String(Math.round(state.fresnelF0 * 1000) / 1000);
      updateMaterialHint();
    }
    if (state.resolution !== undefined) resolution.value = state.resolution;
    if (state.scene !== undefined) {
      // A scene of its own (a file, an address from the URL) gets an entry of its own.
      const value = String(state.scene);
      let option = [...scene.options].find((opt) => opt.value === value);
      if (!option) {
        option = el('option', { value, text: value });
        scene.append(option);
      }
      if (state.sceneLabel && !o.scenes.some((sc) => sc.key === value)) option.textContent = state.sceneLabel;
      scene.value = value;
    }
    if (state.sceneOwnVertices !== undefined) complexity.disabled = state.sceneOwnVertices;
    // The methods the scene declines: their radio (a family's, when all its variants do)
    // or their entry in the family's list disabled, the reason as its tooltip.
    if (state.declined !== undefined) {
      for (const choice of choices) {
        const reasons = choice.variants.map((v) => state.declined[v.name]);
        choice.input.disabled = reasons.every(Boolean);
        choice.input.parentElement.dataset.declined = choice.input.disabled ? reasons[0] : '';
        choice.input.parentElement.title = choice.input.disabled ? `Not for this scene: ${reasons[0]}` : choice.variants[0].description;
        if (choice.select) {
          for (const option of choice.select.options) option.disabled = Boolean(state.declined[option.value]);
        }
      }
    }
    if (state.complexity !== undefined) {
      const value = String(state.complexity);
      if (![...complexity.options].some((opt) => opt.value === value)) addComplexity(state.complexity);
      complexity.value = value;
    }
  }

  function setVideo(v) {
    if (v.label !== undefined) videoLabel.textContent = v.label;
    if (v.loading !== undefined) videoLoading.hidden = !v.loading;
    if (v.paused !== undefined) playButton.textContent = v.paused ? 'Play' : 'Pause';
    if (v.loop !== undefined) loop.checked = v.loop;
    const live = !Number.isFinite(v.duration);
    seek.disabled = live;
    if (!live && !seeking) {
      seek.max = String(v.duration || 1);
      seek.value = String(v.time || 0);
    }
    timeOut.textContent = live ? 'live' : `${formatTime(v.time)} / ${formatTime(v.duration)}`;
  }

  function drawGraph(times) {
    const ctx = graph.getContext('2d');
    if (!ctx) return;
    const { width, height } = graph;
    ctx.clearRect(0, 0, width, height);
    ctx.fillStyle = 'rgba(255,255,255,0.06)';
    ctx.fillRect(0, 0, width, height);
    const y = (ms) => height - Math.min(1, ms / GRAPH_MS) * height;
    ctx.strokeStyle = 'rgba(255,255,255,0.25)';
    ctx.beginPath();
    ctx.moveTo(0, y(1000 / 60) + 0.5);
    ctx.lineTo(width, y(1000 / 60) + 0.5);
    ctx.stroke();
    const n = Math.min(times.length, width / 2);
    const recent = times.slice(times.length - n);
    recent.forEach((ms, i) => {
      ctx.fillStyle = ms > 50 ? '#ff8a7a' : ms > 20 ? '#ffd27a' : '#7cc4ff';
      ctx.fillRect(width - (n - i) * 2, y(ms), 2, height - y(ms));
    });
    const max = recent.length ? Math.max(...recent) : 0;
    ctx.fillStyle = '#c9cbd3';
    ctx.font = '10px ui-monospace, monospace';
    ctx.fillText(`frame ms, max ${max.toFixed(0)} (line: 16.7)`, 4, 11);
  }

  let lastStats = 0;
  function setStats(s) {
    const now = performance.now();
    if (now - lastStats < 250) return;
    lastStats = now;
    out.fps.textContent = s.fps ? `${s.fps.toFixed(s.fps < 10 ? 1 : 0)} (${s.frameMs.toFixed(1)} ms)` : '–';
    out.backend.textContent = s.backend;
    out.adapter.textContent = s.adapter || 'unknown';
    out.size.textContent = `${s.width} × ${s.height}`;
    out.vertices.textContent = Number(s.vertexCount).toLocaleString('en-US');
    out.uploads.textContent = `${s.uploadsPerSecond.toFixed(1)} of ${s.videoFramesPerSecond.toFixed(1)} presented`;
    drawGraph(s.frameTimes || []);
  }

  function setEnabled(enabled) {
    for (const fieldset of body.querySelectorAll('fieldset')) fieldset.disabled = !enabled;
  }

  return { set, setVideo, setStats, setEnabled, methodForKey, element: details };
}
