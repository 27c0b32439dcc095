// The comparison with three.js (issue 13, "three.js, side by side"): the same scene drawn by
// our renderer (the lab's wasm module, make web-lab) and by three.js from npm, timed the way
// the in-page benchmark times (lab/src/web_bench.rs): frames submitted back to back in
// batches of 10, each batch forced to finish by one readback, the batch's wall time less the
// cost of an empty readback, over its frame count. Engines and variants alternate: every cell
// is measured in rounds, each round running every variant in an order shuffled by a seeded
// random generator, after one warm-up batch per variant that is discarded.
//
//   const result = await runComparison({ backend: 'webgl2', cells: [{ width: 800, height: 600,
//     vertexBudget: 10494, view: 'b' }], frames: 50, rounds: 5, images: true }, onProgress);
//
// three.js draws on WebGL2 with WebGLRenderer and Reflector (three/addons/objects/Reflector.js)
// and on WebGPU with WebGPURenderer and ReflectorNode (`reflector()` of three/tsl). On WebGPU a
// third three.js variant, NODE_LIGHTING, draws the scene without a reflection through node
// materials that compute our lighting (albedo * (a + (1 - a) * max(n.l, 0)), one constant
// light direction) instead of the stock Lambert material's directional light, whose
// per-fragment view-space transform and normalisation are a third of three.js's frame on a
// software rasteriser: where three.js's time goes, told apart from what any engine pays. Both
// engines draw into an offscreen sRGB RGBA8 target of the cell's size (blending on linear
// values, as ours: an sRGB render target in three.js), and both upload the same video frame
// (the lab's test pattern) every frame.

import initLab, { CompareRenderer, compareCornersPx, compareDefaults, compareScene, testPattern } from './lab-pkg/video_reflection_lab.js';

/** Frames per batch between two forced finishes, as web_bench's BATCH. */
export const BATCH = 10;
/** The paper's sizes and two of its complexities, both views: the comparison's matrix. */
export const CELLS = [[1280, 1024], [1024, 768], [800, 600]].flatMap(([width, height]) =>
  [10494, 100000].flatMap((vertexBudget) => ['a', 'b'].map((view) => ({ width, height, vertexBudget, view }))));
/** Our variants: these names of the registry, those it has. */
const OUR_METHODS = ['none', 'stencil', 'geometric', 'geometric-occluders'];
/** three.js without a reflection, in node materials that do our lighting (WebGPU only). */
export const NODE_LIGHTING = 'three none, our lighting';
/** The floor above the Reflector, as a three.js user lifts it: just enough not to z-fight. */
const FLOOR_LIFT = 1e-3;
const MAX_SIDE = 4096;

let labReady = null;
function loadLab() {
  labReady ??= initLab({ module_or_path: new URL('./lab-pkg/video_reflection_lab_bg.wasm', import.meta.url) });
  return labReady;
}

const now = () => performance.now();
const yieldToEventLoop = () => new Promise((resolve) => setTimeout(resolve, 0));

function median(values) {
  if (!values.length) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  const mid = sorted.length >> 1;
  return sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
}

/** mulberry32: a small seeded generator, so a run's orders can be replayed. */
function seededRandom(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function shuffled(items, random) {
  const out = [...items];
  for (let i = out.length - 1; i > 0; i -= 1) {
    const j = Math.floor(random() * (i + 1));
    [out[i], out[j]] = [out[j], out[i]];
  }
  return out;
}

/** A clear error for bad options, before any GPU work. */
function checkOptions(options) {
  if (typeof options !== 'object' || Array.isArray(options)) throw new Error('comparison options must be an object');
  const known = ['backend', 'cells', 'frames', 'rounds', 'seed', 'images', 'warmup'];
  const unknown = Object.keys(options).filter((k) => !known.includes(k));
  if (unknown.length) throw new Error(`comparison options: unknown ${unknown.join(', ')} (known: ${known.join(', ')})`);
  const { backend = 'webgpu', frames = 50, rounds = 5, seed = 13, warmup = 1 } = options;
  if (!['webgpu', 'webgl2'].includes(backend)) throw new Error(`comparison option backend must be "webgpu" or "webgl2", not ${JSON.stringify(backend)}`);
  const integer = (name, value, low, high) => {
    if (!Number.isInteger(value) || value < low || value > high) throw new Error(`comparison option ${name} must be an integer within ${low}..${high}, not ${JSON.stringify(value)}`);
  };
  integer('frames', frames, BATCH, 100000);
  integer('rounds', rounds, 1, 1000);
  integer('seed', seed, 0, 2 ** 32 - 1);
  integer('warmup', warmup, 1, 100);
  const cells = options.cells ?? CELLS;
  if (!Array.isArray(cells) || !cells.length) throw new Error('comparison option cells must be a non-empty array');
  cells.forEach((cell, i) => {
    if (!cell || typeof cell !== 'object') throw new Error(`comparison cells[${i}] must be { width, height, vertexBudget, view }`);
    integer(`cells[${i}].width`, cell.width, 1, MAX_SIDE);
    integer(`cells[${i}].height`, cell.height, 1, MAX_SIDE);
    integer(`cells[${i}].vertexBudget`, cell.vertexBudget, 1, 4000000);
    if (!['a', 'b'].includes(cell.view)) throw new Error(`comparison cells[${i}].view must be "a" or "b", not ${JSON.stringify(cell.view)}`);
  });
  // images: false, true (the first cell) or the index of the cell to capture.
  const images = options.images ?? true;
  if (images !== false && images !== true && !(Number.isInteger(images) && images >= 0 && images < cells.length)) {
    throw new Error(`comparison option images must be true, false or a cell index below ${cells.length}`);
  }
  return { backend, frames, rounds, seed, warmup, cells, images: images === true ? 0 : images };
}

// --- three.js ------------------------------------------------------------------------------

/** Loads three.js for the backend: WebGLRenderer and Reflector, or WebGPURenderer and TSL. */
async function loadThree(backend) {
  if (backend === 'webgpu') {
    const THREE = await import('three/webgpu');
    const TSL = await import('three/tsl');
    return { THREE, TSL, Reflector: null };
  }
  const THREE = await import('three');
  const { Reflector } = await import('three/addons/objects/Reflector.js');
  return { THREE, TSL: null, Reflector };
}

/**
 * The scene in three.js, built from the very meshes our renderer draws (compareScene), one
 * Mesh per object (walls, bench, pillars: what three.js culls one by one), lit by an ambient
 * and a directional light whose intensities make three.js's Lambert term
 * (albedo / pi * (ambient + direct * n.l)) our albedo * (a + (1 - a) * max(n.l, 0)).
 */
class ThreeEngine {
  static async create(backend, pattern) {
    const lib = await loadThree(backend);
    const engine = new ThreeEngine(backend, lib, pattern);
    await engine.init();
    return engine;
  }

  constructor(backend, lib, pattern) {
    this.backend = backend;
    this.lib = lib;
    const { THREE } = lib;
    this.canvas = document.createElement('canvas');
    if (backend === 'webgpu') {
      // forceWebGL false: a WebGPU device, or a failure we report (no silent WebGL fallback).
      this.renderer = new THREE.WebGPURenderer({ canvas: this.canvas, antialias: false, forceWebGL: false });
    } else {
      this.renderer = new THREE.WebGLRenderer({ canvas: this.canvas, antialias: false });
    }
    this.renderer.setPixelRatio(1);
    const video = new THREE.DataTexture(pattern.rgba, pattern.width, pattern.height, THREE.RGBAFormat, THREE.UnsignedByteType);
    video.colorSpace = THREE.SRGBColorSpace;
    // As our video sampler: bilinear, no mipmaps.
    video.magFilter = THREE.LinearFilter;
    video.minFilter = THREE.LinearFilter;
    video.generateMipmaps = false;
    video.needsUpdate = true;
    this.video = video;
    this.variant = null;
    this.key = null;
  }

  async init() {
    if (this.backend === 'webgpu') {
      await this.renderer.init();
      if (!this.renderer.backend?.isWebGPUBackend) throw new Error('three.js WebGPURenderer did not get a WebGPU device');
    }
  }

  /** The variants this backend has, in the order the tables list them. */
  variants() {
    return this.backend === 'webgpu' ? ['three none', NODE_LIGHTING, 'three reflector'] : ['three none', 'three reflector', 'three reflector@512'];
  }

  info() {
    const r = this.renderer;
    if (this.backend === 'webgpu') return { renderer: 'WebGPURenderer', backend: r.backend?.isWebGPUBackend ? 'WebGPU' : 'WebGL2' };
    const gl = r.getContext();
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    return { renderer: 'WebGLRenderer', backend: 'WebGL2', adapter: ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER) };
  }

  /** Builds (or keeps) the scene of the budget and view, and sizes the targets. */
  setCell({ width, height, vertexBudget, view }) {
    const { THREE } = this.lib;
    const key = `${vertexBudget}:${view}`;
    if (key !== this.key) {
      this.dispose();
      this.build(compareScene(vertexBudget, view));
      this.key = key;
    }
    if (this.size?.[0] !== width || this.size?.[1] !== height) {
      this.renderer.setSize(width, height, false);
      this.target?.dispose();
      const Target = this.backend === 'webgpu' ? THREE.RenderTarget : THREE.WebGLRenderTarget;
      this.target = new Target(width, height, { colorSpace: THREE.SRGBColorSpace, type: THREE.UnsignedByteType, depthBuffer: true, samples: 0 });
      this.size = [width, height];
      // Reflector's target: the drawing size (devicePixelRatio 1); ReflectorNode follows the
      // drawing buffer by itself (resolutionScale 1).
      this.reflectorFull?.getRenderTarget().setSize(width, height);
    }
    // After either change: a rebuilt scene has a new camera (built square), and a cell of
    // another scene at the same size would otherwise be drawn through it, stretched.
    if (this.camera.aspect !== width / height) {
      this.camera.aspect = width / height;
      this.camera.updateProjectionMatrix();
    }
  }

  build(desc) {
    const { THREE, TSL, Reflector } = this.lib;
    this.desc = desc;
    const scene = new THREE.Scene();
    const linear = ([r, g, b]) => new THREE.Color().setRGB(r, g, b, THREE.LinearSRGBColorSpace);
    const { positions, normals, colors, indices, objects } = desc.solids;
    this.solidMeshes = objects.map((object) => {
      const geometry = new THREE.BufferGeometry();
      const range = (array, per) => array.slice(per * object.firstVertex, per * (object.firstVertex + object.vertexCount));
      geometry.setAttribute('position', new THREE.BufferAttribute(range(positions, 3), 3));
      geometry.setAttribute('normal', new THREE.BufferAttribute(range(normals, 3), 3));
      const own = indices.slice(object.firstIndex, object.firstIndex + object.indexCount).map((i) => i - object.firstVertex);
      geometry.setIndex(new THREE.BufferAttribute(own, 1));
      geometry.computeBoundingSphere();
      // One colour per object: the scene gives each object a single albedo.
      const c = 3 * object.firstVertex;
      const albedo = [colors[c], colors[c + 1], colors[c + 2]];
      const mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({ color: linear(albedo) }));
      mesh.name = object.kind;
      if (TSL) mesh.userData.materials = { stock: mesh.material, ours: this.ourLighting(TSL.vec3(...albedo), TSL.normalGeometry, desc.light) };
      scene.add(mesh);
      return mesh;
    });

    // The screen: unlit, the video's own colours; uv (0, 0) at the top-left corner, as ours.
    const screenGeometry = new THREE.BufferGeometry();
    screenGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(desc.screen.flat()), 3));
    screenGeometry.setAttribute('uv', new THREE.BufferAttribute(new Float32Array([0, 0, 1, 0, 1, 1, 0, 1]), 2));
    // Top-left, top-right, bottom-right, bottom-left run clockwise seen from the front.
    screenGeometry.setIndex([0, 3, 2, 0, 2, 1]);
    screenGeometry.computeBoundingSphere();
    this.screen = new THREE.Mesh(screenGeometry, new THREE.MeshBasicMaterial({ map: this.video }));
    scene.add(this.screen);

    // The floor: horizontal only (the default scene's), one-metre checker tiles in a texture.
    const floor = desc.floor;
    if (Math.abs(floor.normal[1] - 1) > 1e-6) throw new Error('the comparison draws a horizontal floor (normal +y) only');
    const xs = floor.corners.map((c) => c[0]);
    const zs = floor.corners.map((c) => c[2]);
    const [x0, x1, z0, z1] = [Math.min(...xs), Math.max(...xs), Math.min(...zs), Math.max(...zs)];
    const y = floor.corners[0][1];
    const checker = this.checkerTexture(x0, x1, z0, z1);
    this.checker = checker;
    const planeGeometry = () => {
      // PlaneGeometry faces +z; turned -90 degrees about x it faces +y, its v along -z.
      const g = new THREE.PlaneGeometry(x1 - x0, z1 - z0);
      const uv = g.getAttribute('uv');
      const pos = g.getAttribute('position');
      const [tx, tz] = [checker.userData.tiles[0], checker.userData.tiles[1]];
      for (let i = 0; i < uv.count; i += 1) {
        const wx = (x0 + x1) / 2 + pos.getX(i);
        const wz = (z0 + z1) / 2 - pos.getY(i);
        uv.setXY(i, (wx - Math.floor(x0)) / tx, (wz - Math.floor(z0)) / tz);
      }
      return g;
    };
    const place = (mesh, lift = 0) => {
      mesh.rotation.x = -Math.PI / 2;
      mesh.position.set((x0 + x1) / 2, y + lift, (z0 + z1) / 2);
      scene.add(mesh);
      return mesh;
    };
    const r = floor.reflectivity;
    this.floorOpaque = place(new THREE.Mesh(planeGeometry(), new THREE.MeshLambertMaterial({ color: linear(floor.color), map: checker })));
    if (TSL) {
      const tiles = TSL.texture(checker).rgb.mul(TSL.vec3(...floor.color));
      this.floorOpaque.userData.materials = { stock: this.floorOpaque.material, ours: this.ourLighting(tiles, TSL.vec3(...floor.normal), desc.light) };
    }
    if (this.backend === 'webgpu') {
      // ReflectorNode in the floor's own material: the floor at (1 - r), the mirror at r,
      // added after lighting (emissive): floor * (1 - r) + mirror * r in one pass.
      const reflection = TSL.reflector({ resolutionScale: 1 });
      reflection.target.rotation.x = -Math.PI / 2;
      reflection.target.position.set(0, y, 0);
      scene.add(reflection.target);
      const material = new THREE.MeshLambertNodeMaterial({ color: linear(floor.color.map((c) => c * (1 - r))), map: checker });
      material.emissiveNode = reflection.mul(r);
      this.floorReflect = place(new THREE.Mesh(planeGeometry(), material));
      this.reflection = reflection;
    } else {
      // Reflector under a transparent floor: the floor blended over the mirror at 1 - r.
      // Reflector tints its picture by blendOverlay(mirror, color): linear grey 0.5 leaves it
      // unchanged (its default 0x7f7f7f, sRGB, would darken the mirror to 42%).
      const tint = new THREE.Color().setRGB(0.5, 0.5, 0.5, THREE.LinearSRGBColorSpace);
      const [width, height] = this.size ?? [512, 512];
      this.reflectorFull = place(new Reflector(planeGeometry(), { color: tint, textureWidth: width, textureHeight: height, multisample: 0 }));
      // Reflector's defaults: a 512 x 512 target, 4x multisampled.
      this.reflectorDefault = place(new Reflector(planeGeometry(), { color: tint }));
      const material = new THREE.MeshLambertMaterial({ color: linear(floor.color), map: checker, transparent: true, opacity: 1 - r });
      this.floorBlend = place(new THREE.Mesh(planeGeometry(), material), FLOOR_LIFT);
    }

    const a = desc.light.ambient;
    scene.add(new THREE.AmbientLight(0xffffff, Math.PI * a));
    const sun = new THREE.DirectionalLight(0xffffff, Math.PI * (1 - a));
    sun.position.set(...desc.light.direction);
    scene.add(sun);
    scene.add(sun.target);

    const cam = desc.camera;
    const camera = new THREE.PerspectiveCamera(cam.fovYDeg, 1, cam.near, cam.far);
    camera.position.set(...cam.eye);
    camera.up.set(0, 1, 0);
    camera.lookAt(...cam.lookAt);
    // Our roll: counter-clockwise about the line of sight as the viewer sees it.
    if (cam.rollDeg) camera.rotateZ((cam.rollDeg * Math.PI) / 180);
    this.camera = camera;
    this.renderer.setClearColor(linear(desc.background), 1);
    this.scene = scene;
    this.variant = null;
  }

  /**
   * A node material that shades as our renderer does (shaders/common.wgsl, `lit`): the linear
   * `albedo` node times ambient + (1 - ambient) * max(n.l, 0), `normal` normalised per fragment
   * (the meshes are in world space: the geometry's normal is the world's), unlit otherwise.
   */
  ourLighting(albedo, normal, light) {
    const { THREE, TSL } = this.lib;
    const towardsLight = TSL.vec3(...light.direction).normalize();
    const diffuse = TSL.max(TSL.dot(normal.normalize(), towardsLight), 0);
    const material = new THREE.MeshBasicNodeMaterial();
    material.colorNode = albedo.mul(TSL.float(light.ambient).add(TSL.float(1 - light.ambient).mul(diffuse)));
    return material;
  }

  /** One-metre tiles: shade 0.8 or 1 (texel bytes 204, 255; linear), nearest filtering. */
  checkerTexture(x0, x1, z0, z1) {
    const { THREE } = this.lib;
    const [ix, iz] = [Math.floor(x0), Math.floor(z0)];
    const [tx, tz] = [Math.max(1, Math.ceil(x1) - ix), Math.max(1, Math.ceil(z1) - iz)];
    if (tx * tz > 4096 * 4096) throw new Error(`the floor is too large for the comparison's checker texture (${tx} x ${tz} tiles)`);
    const data = new Uint8Array(4 * tx * tz);
    for (let j = 0; j < tz; j += 1) {
      for (let i = 0; i < tx; i += 1) {
        const tile = ix + i + iz + j;
        const shade = ((tile % 2) + 2) % 2 === 1 ? 255 : 204;
        data.set([shade, shade, shade, 255], 4 * (j * tx + i));
      }
    }
    const texture = new THREE.DataTexture(data, tx, tz, THREE.RGBAFormat, THREE.UnsignedByteType);
    texture.colorSpace = THREE.NoColorSpace;
    texture.magFilter = THREE.NearestFilter;
    texture.minFilter = THREE.NearestFilter;
    texture.generateMipmaps = false;
    texture.needsUpdate = true;
    texture.userData.tiles = [tx, tz];
    return texture;
  }

  setVariant(name) {
    if (!this.variants().includes(name)) throw new Error(`three.js has no variant ${JSON.stringify(name)} on ${this.backend}: ${this.variants().join(', ')}`);
    const mirror = name !== 'three none' && name !== NODE_LIGHTING;
    this.floorOpaque.visible = !mirror;
    const which = name === NODE_LIGHTING ? 'ours' : 'stock';
    for (const mesh of [...this.solidMeshes, this.floorOpaque]) {
      if (mesh.userData.materials) mesh.material = mesh.userData.materials[which];
    }
    if (this.backend === 'webgpu') {
      this.floorReflect.visible = mirror;
    } else {
      this.floorBlend.visible = mirror;
      this.reflectorFull.visible = name === 'three reflector';
      this.reflectorDefault.visible = name === 'three reflector@512';
    }
    this.variant = name;
  }

  /** The vertices of what the variant draws (every mesh visible, before culling). */
  vertexCount() {
    let n = 0;
    this.scene.traverseVisible((o) => {
      if (o.isMesh) n += o.geometry.getAttribute('position').count;
    });
    return n;
  }

  frame() {
    // A new video frame every frame, as ours uploads the test pattern every frame.
    this.video.needsUpdate = true;
    this.renderer.setRenderTarget(this.target);
    this.renderer.render(this.scene, this.camera);
  }

  /** One texel read back: returns once the GPU has finished what came before. */
  async finish() {
    if (this.backend === 'webgpu') {
      await this.renderer.readRenderTargetPixelsAsync(this.target, 0, 0, 1, 1);
    } else {
      this.renderer.readRenderTargetPixels(this.target, 0, 0, 1, 1, this.texel ??= new Uint8Array(4));
    }
  }

  async batch(frames) {
    const start = now();
    for (let i = 0; i < frames; i += 1) this.frame();
    await this.finish();
    const wall = now() - start;
    await yieldToEventLoop();
    return wall;
  }

  async emptyFinishMs() {
    const samples = [];
    for (let i = 0; i < 8; i += 1) {
      const start = now();
      await this.finish();
      samples.push(now() - start);
    }
    return median(samples);
  }

  /** One frame's pixels: sRGB RGBA8, top row first. */
  async readImage() {
    this.frame();
    const [width, height] = this.size;
    let pixels;
    if (this.backend === 'webgpu') {
      pixels = new Uint8Array((await this.renderer.readRenderTargetPixelsAsync(this.target, 0, 0, width, height)).buffer);
    } else {
      pixels = new Uint8Array(4 * width * height);
      this.renderer.readRenderTargetPixels(this.target, 0, 0, width, height, pixels);
      // WebGL's rows run bottom to top.
      const row = 4 * width;
      const flipped = new Uint8Array(pixels.length);
      for (let yy = 0; yy < height; yy += 1) flipped.set(pixels.subarray(yy * row, (yy + 1) * row), (height - 1 - yy) * row);
      pixels = flipped;
    }
    return pixels.slice(0, 4 * width * height);
  }

  dispose() {
    if (!this.scene) return;
    this.scene.traverse((o) => {
      if (o.isMesh) {
        o.geometry.dispose();
        o.material.dispose();
        for (const m of Object.values(o.userData.materials ?? {})) m.dispose();
      }
      o.dispose?.();
    });
    this.reflection?.dispose?.();
    this.checker?.dispose();
    this.scene = null;
    this.reflection = null;
    this.reflectorFull = null;
    this.reflectorDefault = null;
  }
}

// --- ours ----------------------------------------------------------------------------------

class OurEngine {
  static async create(backend) {
    const engine = new OurEngine();
    engine.renderer = await CompareRenderer.create(backend);
    const known = compareDefaults().methods;
    engine.methods = OUR_METHODS.filter((m) => known.includes(m));
    return engine;
  }

  variants() {
    return this.methods;
  }

  info() {
    return { renderer: 'video-reflection', backend: this.renderer.backend(), adapter: this.renderer.adapter() };
  }

  setCell({ width, height, vertexBudget, view }) {
    this.renderer.setCell(width, height, vertexBudget, view);
  }

  setVariant(name) {
    this.renderer.setMethod(name);
  }

  vertexCount() {
    return this.renderer.vertexCount();
  }

  batch(frames) {
    return this.renderer.batch(frames);
  }

  emptyFinishMs() {
    return this.renderer.emptyFinishMs();
  }

  readImage() {
    return this.renderer.readImage();
  }
}

// --- images --------------------------------------------------------------------------------

/** Mean absolute RGB difference (0-255) over the pixels `mask(x, y)` accepts (all without). */
export function meanAbsDiff(a, b, width, height, mask) {
  let sum = 0;
  let n = 0;
  for (let y = 0; y < height; y += 1) {
    for (let x = 0; x < width; x += 1) {
      if (mask && !mask(x, y)) continue;
      const i = 4 * (y * width + x);
      sum += Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]);
      n += 3;
    }
  }
  return { mean: n ? sum / n : NaN, pixels: n / 3 };
}

/** Whether a pixel centre lies inside the convex polygon, at least `margin` px from its edges. */
export function insideConvex(poly, margin) {
  let area = 0;
  poly.forEach(([x0, y0], i) => {
    const [x1, y1] = poly[(i + 1) % poly.length];
    area += x0 * y1 - x1 * y0;
  });
  const sign = Math.sign(area) || 1;
  const edges = poly.map(([x0, y0], i) => {
    const [x1, y1] = poly[(i + 1) % poly.length];
    const len = Math.hypot(x1 - x0, y1 - y0) || 1;
    return [x0, y0, (x1 - x0) / len, (y1 - y0) / len];
  });
  return (x, y) => edges.every(([x0, y0, dx, dy]) => sign * (dx * (y + 0.5 - y0) - dy * (x + 0.5 - x0)) >= margin);
}

function base64(bytes) {
  let text = '';
  for (let i = 0; i < bytes.length; i += 0x8000) text += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(text);
}

/** The pairs the side-by-side pictures show: [three.js variant, our variant], those of the backend. */
const PAIRS = [['three none', 'none'], [NODE_LIGHTING, 'none'], ['three reflector', 'stencil']];
/** Pixels this far inside the screen and reflection polygons count for the masked figures. */
const MASK_MARGIN = 3;

async function captureImages(three, ours, cell) {
  const { width, height } = cell;
  const corners = compareCornersPx(cell.vertexBudget, cell.view, width, height);
  const masks = {
    screen: corners.screen && insideConvex(corners.screen, MASK_MARGIN),
    reflection: corners.reflection && insideConvex(corners.reflection, MASK_MARGIN),
  };
  const pairs = [];
  for (const [threeVariant, ourVariant] of PAIRS.filter(([t]) => three.variants().includes(t))) {
    three.setVariant(threeVariant);
    ours.setVariant(ourVariant);
    const a = await three.readImage();
    const b = await ours.readImage();
    const diff = { frame: meanAbsDiff(a, b, width, height).mean };
    for (const [name, mask] of Object.entries(masks)) if (mask) diff[name] = meanAbsDiff(a, b, width, height, mask).mean;
    pairs.push({ three: threeVariant, ours: ourVariant, width, height, mean_abs_diff: diff, three_rgba_base64: base64(a), ours_rgba_base64: base64(b) });
  }
  return { cell, corners, mask_margin_px: MASK_MARGIN, pairs };
}

// --- the run -------------------------------------------------------------------------------

function summariseVariant(samples, roundSamples) {
  const rounds = roundSamples.map(median);
  const m = median(samples);
  return {
    frame_ms_median: m,
    frame_ms_round_medians: rounds,
    round_spread: rounds.length > 1 ? (Math.max(...rounds) - Math.min(...rounds)) / m : 0,
    batches: samples.length,
    frames: samples.length * BATCH,
  };
}

/** The ratio of two variants' frame times, round by round: median and range. */
function ratio(variants, top, bottom) {
  const a = variants[top];
  const b = variants[bottom];
  if (!a || !b) return null;
  const perRound = a.frame_ms_round_medians.map((t, i) => t / b.frame_ms_round_medians[i]);
  return { median: median(perRound), range: [Math.min(...perRound), Math.max(...perRound)], per_round: perRound, of_medians: a.frame_ms_median / b.frame_ms_median };
}

/**
 * Runs the comparison; resolves to { machine, options, cells, images }. `onProgress(fraction,
 * label)` is called as it goes. Bad options reject with a message naming the option.
 */
export async function runComparison(rawOptions = {}, onProgress = () => {}) {
  const options = checkOptions(rawOptions ?? {});
  await loadLab();
  const pattern = testPattern();
  const ours = await OurEngine.create(options.backend);
  const three = await ThreeEngine.create(options.backend, pattern);
  const engines = [...three.variants().map((v) => [v, three]), ...ours.variants().map((v) => [v, ours])];
  const batchesPerRound = Math.max(1, Math.ceil(options.frames / BATCH / options.rounds));
  const random = seededRandom(options.seed);
  const cells = [];
  let images = null;
  for (const [index, cell] of options.cells.entries()) {
    const label = `${cell.width}x${cell.height}, ${cell.vertexBudget} vertices, view (${cell.view})`;
    onProgress(index / options.cells.length, label);
    three.setCell(cell);
    ours.setCell(cell);
    const vertices = {};
    for (const [variant, engine] of engines) {
      engine.setVariant(variant);
      vertices[variant] = engine.vertexCount();
      for (let i = 0; i < options.warmup; i += 1) await engine.batch(BATCH);
    }
    // After the warm-up: a target is made on the GPU by its first frame.
    const empty = { three: await three.emptyFinishMs(), ours: await ours.emptyFinishMs() };
    const samples = Object.fromEntries(engines.map(([v]) => [v, []]));
    const roundSamples = Object.fromEntries(engines.map(([v]) => [v, []]));
    const orders = [];
    for (let round = 0; round < options.rounds; round += 1) {
      const order = shuffled(engines, random);
      orders.push(order.map(([v]) => v));
      for (const [variant, engine] of order) {
        engine.setVariant(variant);
        const cost = engine === three ? empty.three : empty.ours;
        const these = [];
        for (let b = 0; b < batchesPerRound; b += 1) {
          const wall = await engine.batch(BATCH);
          these.push(Math.max(0, (wall - cost) / BATCH));
        }
        samples[variant].push(...these);
        roundSamples[variant].push(these);
      }
    }
    const variants = Object.fromEntries(engines.map(([v]) => [v, { ...summariseVariant(samples[v], roundSamples[v]), vertices: vertices[v] }]));
    cells.push({
      ...cell,
      empty_readback_ms: empty,
      orders,
      variants,
      ratios: {
        geometric_over_three_none: ratio(variants, 'geometric', 'three none'),
        stencil_over_three_reflector: ratio(variants, 'stencil', 'three reflector'),
        none_over_three_none: ratio(variants, 'none', 'three none'),
        ...(variants[NODE_LIGHTING] ? { none_over_three_our_lighting: ratio(variants, 'none', NODE_LIGHTING), geometric_over_three_our_lighting: ratio(variants, 'geometric', NODE_LIGHTING) } : {}),
        geometric_over_three_reflector: ratio(variants, 'geometric', 'three reflector'),
        ...(variants['geometric-occluders'] ? { geometric_occluders_over_three_none: ratio(variants, 'geometric-occluders', 'three none') } : {}),
        ...(variants['three reflector@512'] ? { stencil_over_three_reflector_512: ratio(variants, 'stencil', 'three reflector@512') } : {}),
      },
    });
    if (options.images === index) images = await captureImages(three, ours, cell);
  }
  onProgress(1, 'done');
  const result = {
    machine: {
      user_agent: navigator.userAgent,
      ours: ours.info(),
      three: { ...three.info(), version: three.lib.THREE.REVISION },
      timing: `wall time per batch of ${BATCH} frames, less an empty readback, over ${BATCH}; both engines upload the ${pattern.width}x${pattern.height} test pattern every frame and draw into an offscreen sRGB RGBA8 target`,
      notes: [
        'three.js runs with its defaults (frustumCulled true on every mesh, no antialiasing)',
        'three reflector: Reflector (WebGL2) with textureWidth/Height = the drawing size at devicePixelRatio 1 and multisample 0, or ReflectorNode (WebGPU) with resolutionScale 1 (its default) and samples 0 (its default)',
        'three reflector@512: Reflector with every default (512 x 512, multisample 4); WebGL2 only (ReflectorNode has a scale, default 1, not a size)',
        `${NODE_LIGHTING} (WebGPU only): three none with node materials (MeshBasicNodeMaterial) whose colour node computes our lighting, albedo * (ambient + (1 - ambient) * max(n.l, 0)) with one constant light direction, in place of MeshLambertMaterial and its directional light`,
        'WebGL2: the floor is a transparent Lambert plane 1 mm above the Reflector at opacity 1 - reflectivity; WebGPU: the floor\'s Lambert node material has the ReflectorNode times reflectivity as its emissive and its albedo times 1 - reflectivity',
      ],
    },
    options: { ...options, batch: BATCH, batches_per_round: batchesPerRound },
    cells,
    images,
  };
  three.dispose();
  return result;
}
