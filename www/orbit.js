// Orbit, pan and zoom of a look-at camera by mouse, touch and keyboard. The camera turns
// about its look-at point; its up is world +y. Plain DOM (Pointer Events), no framework.
//
//   const orbit = attachOrbit(canvas, { getCamera, setCamera });
//   orbit.orbit(dx, dy) / orbit.pan(dx, dy) / orbit.zoom(factor)   // keyboard or buttons
//   orbit.destroy();
//
// Mouse: left-drag orbits, right-drag (or Shift/Ctrl + drag) pans, the wheel zooms.
// Touch: one finger orbits, two fingers pinch to zoom and drag to pan.

const ORBIT_PER_PX = 0.006; // radians per CSS pixel
const MIN_PITCH = -0.35; // radians: a little from below the look-at point
const MAX_PITCH = 1.45; // almost straight down, never vertical (up is +y)
const MIN_DISTANCE = 0.4;
const MAX_DISTANCE = 60;
const MIN_EYE_HEIGHT = 0.05; // stay above the floor, where there is a reflection to see

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const length = (a) => Math.hypot(a[0], a[1], a[2]);
const normalize = (a) => scale(a, 1 / (length(a) || 1));

/** { eye, lookAt } -> { target, distance, yaw, pitch } */
export function toSpherical(camera) {
  const offset = sub(camera.eye, camera.lookAt);
  const distance = length(offset) || 1;
  return {
    target: [...camera.lookAt],
    distance,
    yaw: Math.atan2(offset[0], offset[2]),
    pitch: Math.asin(Math.max(-1, Math.min(1, offset[1] / distance))),
  };
}

/** The inverse of toSpherical, with the limits applied. */
export function fromSpherical({ target, distance, yaw, pitch }) {
  const p = Math.max(MIN_PITCH, Math.min(MAX_PITCH, pitch));
  const d = Math.max(MIN_DISTANCE, Math.min(MAX_DISTANCE, distance));
  const eye = add(target, [d * Math.cos(p) * Math.sin(yaw), d * Math.sin(p), d * Math.cos(p) * Math.cos(yaw)]);
  if (eye[1] < MIN_EYE_HEIGHT) eye[1] = MIN_EYE_HEIGHT;
  return { eye, lookAt: [...target] };
}

export function attachOrbit(element, { getCamera, setCamera, onStart = () => {} }) {
  const pointers = new Map(); // pointerId -> { x, y, pan }
  let pinch = null; // { distance, mid }

  function apply(change) {
    const camera = getCamera();
    if (!camera) return;
    const s = toSpherical(camera);
    change(s, camera);
    const next = fromSpherical(s);
    setCamera({ eye: next.eye, lookAt: next.lookAt, fovYDeg: camera.fovYDeg });
  }

  /** Turns by dx, dy CSS pixels' worth. */
  function orbit(dx, dy) {
    apply((s) => {
      s.yaw -= dx * ORBIT_PER_PX;
      s.pitch += dy * ORBIT_PER_PX;
    });
  }

  /** Slides the camera and its target across the view by dx, dy CSS pixels. */
  function pan(dx, dy) {
    apply((s, camera) => {
      const forward = normalize(sub(camera.lookAt, camera.eye));
      const right = normalize(cross(forward, [0, 1, 0]));
      const up = cross(right, forward);
      const fov = ((camera.fovYDeg || 55) * Math.PI) / 180;
      const perPx = (2 * s.distance * Math.tan(fov / 2)) / Math.max(1, element.clientHeight);
      const move = add(scale(right, -dx * perPx), scale(up, dy * perPx));
      s.target = add(s.target, move);
      if (s.target[1] < 0) s.target[1] = 0;
    });
  }

  /** Multiplies the distance to the target by `factor` (< 1 comes closer). */
  function zoom(factor) {
    apply((s) => {
      s.distance *= factor;
    });
  }

  const controller = new AbortController();
  const { signal } = controller;

  element.addEventListener(
    'pointerdown',
    (event) => {
      if (event.pointerType === 'mouse' && event.button !== 0 && event.button !== 2) return;
      element.setPointerCapture?.(event.pointerId);
      const panning = event.button === 2 || event.shiftKey || event.ctrlKey || event.metaKey;
      pointers.set(event.pointerId, { x: event.clientX, y: event.clientY, pan: panning });
      pinch = null;
      onStart();
      event.preventDefault();
    },
    { signal },
  );

  element.addEventListener(
    'pointermove',
    (event) => {
      const p = pointers.get(event.pointerId);
      if (!p) return;
      if (pointers.size >= 2) {
        const [a, b] = [...pointers.values()];
        p.x = event.clientX;
        p.y = event.clientY;
        const distance = Math.hypot(a.x - b.x, a.y - b.y);
        const mid = [(a.x + b.x) / 2, (a.y + b.y) / 2];
        if (pinch && distance > 0) {
          zoom(pinch.distance / distance);
          pan(mid[0] - pinch.mid[0], mid[1] - pinch.mid[1]);
        }
        pinch = { distance, mid };
        return;
      }
      const dx = event.clientX - p.x;
      const dy = event.clientY - p.y;
      p.x = event.clientX;
      p.y = event.clientY;
      if (p.pan) pan(dx, dy);
      else orbit(dx, dy);
    },
    { signal },
  );

  const release = (event) => {
    pointers.delete(event.pointerId);
    pinch = null;
  };
  element.addEventListener('pointerup', release, { signal });
  element.addEventListener('pointercancel', release, { signal });
  element.addEventListener('contextmenu', (event) => event.preventDefault(), { signal });
  element.addEventListener(
    'wheel',
    (event) => {
      event.preventDefault();
      onStart();
      const lines = event.deltaMode === 1 ? 16 : event.deltaMode === 2 ? 400 : 1;
      zoom(Math.exp(event.deltaY * lines * 0.0015));
    },
    { signal, passive: false },
  );

  return {
    orbit,
    pan,
    zoom,
    destroy: () => controller.abort(),
  };
}
