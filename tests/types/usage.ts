// Type-checked, never run: the component's public API (www/video-reflection.d.ts) and its
// element (www/video-reflection-element.d.ts) used the way an embedding page uses them (see
// www/embed.html, www/main.js and package/README.md). `make test-types` checks it
// with `tsc --strict`; each @ts-expect-error line is wrong usage the declarations must refuse,
// so the check fails if they loosen into `any`.

import {
  createVideoReflection,
  errorText,
  explainVideoFailure,
  isGltfFile,
  loadModule,
  methods,
  paperViews,
  setVideoSource,
  VideoReflection,
} from '../../www/video-reflection.js';
import { createVideoReflection as elementApi, TAG_NAME, VideoReflectionElement } from '../../www/video-reflection-element.js';
import type { ElementErrorDetail } from '../../www/video-reflection-element.js';
import type { Camera, CameraState, ErrorDetail, ErrorKind, GlossyEstimate, MethodInfo, RendererError, MethodName, Options, Point, SceneSummary, Size, StartupProfile, Stats, Vec3 } from '../../www/video-reflection.js';

export async function embed(canvas: HTMLCanvasElement, clip: HTMLVideoElement): Promise<void> {
  await loadModule();
  await loadModule(new URL('pkg/video_reflection_bg.wasm', document.baseURI));
  await loadModule(undefined, 'webgl2');
  // @ts-expect-error: a backend is 'webgpu' or 'webgl2'
  await loadModule(undefined, 'webgl');

  const names: MethodName[] = await methods();
  const views = await paperViews();
  const viewB = views.find((v) => v.key === 'b') ?? views[0];

  const onError = (message: string, detail: ErrorDetail): void => {
    console.warn(message, detail.fatal);
  };
  const options: Options = {
    video: clip,
    backend: 'webgl2',
    method: 'geometric',
    camera: { eye: [4, 2.5, 5], lookAt: [0, 1.2, -4] },
    reflectivity: 0.7,
    roughness: 0.3,
    fresnelF0: 0.04,
    vertexBudget: 100_000,
    size: 'fit',
    autoplay: true,
    autostart: false,
    onError,
    wasmUrl: 'pkg/video_reflection_bg.wasm',
  };
  const a: VideoReflection = await createVideoReflection(canvas, options);
  const b = await createVideoReflection('#b', { video: 'media/sample.webm', method: 'stencil', size: [640, 360] });
  const c = await createVideoReflection('#c', { scene: a.sceneJson(), fresnelF0: null, glossyEstimate: 'sampled-lobe' });
  const estimate: GlossyEstimate = c.glossyEstimate;
  c.setGlossyEstimate(estimate === 'area-light' ? 'sampled-lobe' : 'area-light');
  // @ts-expect-error: the estimates are named
  c.setGlossyEstimate('blurry');

  // Methods: the build's names and any string (new methods need no new types).
  for (const name of a.methods) a.setMethod(name);
  // The registry's labels and descriptions, as the panel shows them.
  const info: MethodInfo[] = a.methodInfo;
  // The methods the scene declines, with why.
  const declined: string | undefined = a.declinedMethods['geometric-paper'];
  console.log(declined);
  // @ts-expect-error: the scene decides which methods decline it
  a.declinedMethods = {};
  try {
    a.setMethod('mirror');
  } catch (err) {
    const kind: ErrorKind = (err as RendererError).kind;
    console.log(kind);
  }
  const titles: string[] = info.map(({ label, description }) => `${label}: ${description}`);
  console.log(titles);
  // Which methods draw a rough floor, as the panel's hint names them.
  const rough: string[] = info.filter((m) => m.roughFloor).map((m) => m.label);
  console.log(rough);
  a.setMethod('none');
  a.setMethod(names[names.length - 1]);
  a.setMethod('a-method-a-later-build-adds');
  const method: MethodName = a.method;

  // Cameras: an object, or eye and lookAt as arrays or typed arrays.
  const camera: Camera = { eye: [0, 2, 6], lookAt: [0, 1.4, -4], fovYDeg: 50 };
  a.setCamera(camera);
  a.setCamera({ eye: viewB.eye, lookAt: viewB.lookAt });
  a.setCamera([0, 2, 6], [0, 1.4, -4]);
  a.setCamera(new Float32Array([0, 2, 6]), new Float64Array([0, 1.4, -4]), 60);
  const state: CameraState = a.camera;
  const eye: Vec3 = state.eye;
  const [x, y, z] = state.eye;
  console.log(eye, x + y + z, state.fovYDeg, state.near, state.far);

  a.setReflectivity(0.6);
  // The floor's material: roughness (0 is a mirror), Fresnel's F0 or null (off).
  a.setRoughness(0.3);
  a.setFresnelF0(0.04);
  a.setFresnelF0(null);
  a.setFresnelF0(undefined);
  const roughness: number = a.roughness;
  const f0: number | null = a.fresnelF0;
  console.log(roughness.toFixed(2), f0 === null ? 'Fresnel off' : f0.toFixed(2));
  a.setVertexBudget(1_000_000);
  a.setScene(JSON.parse(a.sceneJson()) as object);
  a.setScene(b.sceneJson());
  // A glTF scene: an address, a file, bytes; the summary names what was drawn.
  const summary: SceneSummary = await a.loadScene('/www/scenes/paper-room.glb');
  console.log(summary.screens[0], summary.mirrors.join(', '), summary.vertices.toFixed(0), summary.notes.length);
  await a.loadScene(new URL('scenes/paper-room.glb', location.href));
  await a.loadScene(new Uint8Array(8)).catch((err: unknown) => console.warn(errorText(err)));
  await a.loadScene(new Blob([new ArrayBuffer(8)]));
  // A .gltf with its buffer, given by the URI it names it with, or both as a list of files.
  await a.loadScene(new Blob(['{}']), { 'room.bin': new ArrayBuffer(8) });
  const dropped = [new File(['{}'], 'room.gltf'), new File([new ArrayBuffer(8)], 'room.bin')];
  if (dropped.some(isGltfFile)) await a.loadScene(dropped);
  a.setSize([800, 600]);
  a.setSize('fit');
  a.resize(1280, 720);
  const size: Size = a.size;
  if (size !== 'fit') console.log(size[0] * size[1]);
  const video: HTMLVideoElement = await b.setVideo('media/other.webm');
  await b.setVideo(clip).catch((err: unknown) => errorText(err));
  // Every refusal is a RendererError with its kind ('input': a bad argument, nothing changed);
  // setVideo rejects rather than throws.
  await b.setVideo('  ', 'nothing').catch((err: unknown) => {
    const refusal = err as RendererError;
    const kind: ErrorKind = refusal.kind;
    console.log(kind === 'input', refusal.message);
  });
  try {
    a.setVertexBudget(0);
  } catch (err) {
    if ((err as RendererError).kind === 'input') console.warn(errorText(err));
  }
  console.log(video.currentSrc, a.video.paused, a.backend, a.adapter, a.reflectivity, a.vertexBudget, method);

  // Events: the error kinds, and the other named events with their details.
  a.addEventListener('error', (event) => {
    const detail: ErrorDetail = event.detail;
    switch (detail.kind) {
      case 'video':
        console.warn('video failed, still drawing:', detail.message);
        break;
      case 'context':
      case 'gpu':
      case 'internal':
        if (detail.fatal) console.error(detail.message, errorText(detail.error));
        break;
      default: {
        const never: never = detail.kind;
        throw new Error(never);
      }
    }
  });
  a.addEventListener('ready', () => console.log('first frame, ready =', a.ready), { once: true });
  a.addEventListener('frame', () => console.log(a.stats()));
  a.addEventListener('videoerror', (event) => console.warn(event.detail.message, event.detail.src));
  a.addEventListener('videoready', (event) => console.log(event.detail.src.length));
  a.addEventListener('restored', (event) => console.log(event.detail.why));
  a.addEventListener('somethingelse', (event: Event) => console.log(event.type));

  // Stats and geometry.
  const stats: Stats = a.stats();
  const backend: 'WebGPU' | 'WebGL2' = stats.backend;
  console.log(backend, stats.fps.toFixed(1), stats.frameMs, Math.max(...stats.frameTimes), stats.videoError?.length);
  const statsF0: number | null = stats.fresnelF0;
  console.log(stats.roughness.toFixed(2), statsF0 ?? 'off', stats.prefilters <= stats.uploads);
  const corners: [Point, Point, Point, Point] | null = a.reflectionCornersPx();
  if (corners) {
    const [[left, top]] = corners;
    console.log(left + top);
  }
  console.log(a.screenCornersPx()?.[2][1]);

  // The loop and the wasm App underneath.
  a.stop();
  a.renderFrame();
  a.start();
  a.app?.frame();

  // The helpers main.js uses.
  setVideoSource(clip, 'https://example.org/clip.webm');
  const why: string = await explainVideoFailure(clip, clip.currentSrc);
  console.log(why);

  a.destroy();
  a.destroy(); // idempotent
  const gone: boolean = a.destroyed;
  console.log(gone);
  b.destroy();
  c.destroy();
}

// Wrong usage the declarations refuse.
export async function refused(canvas: HTMLCanvasElement, view: VideoReflection): Promise<void> {
  // @ts-expect-error reflectivity is a number
  await createVideoReflection(canvas, { reflectivity: '0.5' });
  // @ts-expect-error there is no 'webgl' backend
  await createVideoReflection(canvas, { backend: 'webgl' });
  // @ts-expect-error the canvas is an element or a selector
  await createVideoReflection(42);
  // @ts-expect-error size is 'fit' or [width, height]
  await createVideoReflection(canvas, { size: [640] });
  // @ts-expect-error a camera needs three numbers
  view.setCamera([0, 2], [0, 1.4, -4]);
  // @ts-expect-error a glTF scene is a file or its address, not a number
  await view.loadScene(42);
  // @ts-expect-error a .gltf's files are bytes by URI
  await view.loadScene('room.gltf', { 'room.bin': 'not bytes' });
  // @ts-expect-error a camera object needs lookAt
  view.setCamera({ eye: [0, 2, 6] });
  // @ts-expect-error the method is read-only; setMethod changes it
  view.method = 'stencil';
  // @ts-expect-error setMethod takes a name
  view.setMethod(1);
  // @ts-expect-error not an ErrorDetail kind
  const kind: ErrorDetail['kind'] = 'network';
  console.log(kind);
  view.addEventListener('error', (event) => {
    // @ts-expect-error ErrorDetail has no code
    console.log(event.detail.code);
  });
  // @ts-expect-error stats() has no fps100
  console.log(view.stats().fps100);
  // @ts-expect-error roughness is a number
  await createVideoReflection(canvas, { roughness: '0.3' });
  // @ts-expect-error fresnelF0 is a number or null
  await createVideoReflection(canvas, { fresnelF0: true });
  // @ts-expect-error fresnelF0 may be null: not a number to compute with
  console.log(view.fresnelF0.toFixed(2));
  // @ts-expect-error the roughness is read-only; setRoughness changes it
  view.roughness = 0.3;
  // @ts-expect-error the F0 is read-only; setFresnelF0 changes it
  view.fresnelF0 = 0.04;
  // @ts-expect-error setRoughness takes a number
  view.setRoughness('0.3');
  // @ts-expect-error setFresnelF0 takes a number or null, not a flag
  view.setFresnelF0(false);
  // @ts-expect-error stats().fresnelF0 may be null too
  console.log(view.stats().fresnelF0.toFixed(2));
  // @ts-expect-error prefilters is a count
  const prefilters: string = view.stats().prefilters;
  console.log(prefilters);
  const startup: StartupProfile = view.startupProfile();
  const shown: number | null = startup.firstFrameShown;
  console.log(shown === null ? 'not yet' : shown - (startup.moduleRequested ?? 0));
  // @ts-expect-error a step not yet reached is null: not a number to compute with
  console.log(startup.firstVideoFrame.toFixed(0));
  // @ts-expect-error not an ErrorKind
  const badKind: ErrorKind = 'network';
  console.log(badKind);
  // @ts-expect-error vertexBudget is a number
  await createVideoReflection(canvas, { vertexBudget: '10000' });
  // @ts-expect-error setVideo takes an element, a URL or a MediaStream
  await view.setVideo(42);
  // @ts-expect-error setVideo's name is a string
  await view.setVideo('clip.webm', 7);
  // @ts-expect-error setVideoSource's address is a string
  setVideoSource(document.createElement('video'), 42);
  // @ts-expect-error setVideo resolves to the element, not a string
  const src: string = await view.setVideo('clip.webm');
  console.log(src);
}

// The <video-reflection> element (www/video-reflection-element.d.ts), which re-exports the API.
export function element(parent: HTMLElement): void {
  const room = document.createElement('video-reflection');
  const same: VideoReflectionElement | null = document.querySelector('video-reflection');
  console.log(same?.tagName, TAG_NAME, elementApi === createVideoReflection);
  room.src = 'media/sample.webm';
  room.method = 'geometric';
  room.method = null; // back to the default
  room.reflectivity = 0.6;
  room.roughness = null; // back to the default
  room.roughness = 0.3;
  room.fresnelF0 = null; // Fresnel off
  room.fresnelF0 = 0.04;
  room.camera = { eye: [0, 2, 6], lookAt: [0, 1.4, -4], fovYDeg: 50 };
  room.size = [800, 600];
  room.size = 'fit';
  room.vertexBudget = 100_000;
  room.backend = 'webgl2';
  const method: MethodName | null = room.method;
  const camera: Camera | null = room.camera;
  console.log(method, camera?.eye, room.reflectivity?.toFixed(2), room.size, room.vertexBudget);
  console.log(room.roughness?.toFixed(2), room.fresnelF0?.toFixed(2));
  room.addEventListener('error', (event) => {
    const detail: ElementErrorDetail = event.detail;
    if (detail.kind === 'input') console.warn(detail.attribute, detail.message);
  });
  room.addEventListener('ready', () => console.log(room.view?.stats().fps));
  room.addEventListener('videoerror', (event) => console.warn(event.detail.src));
  room.addEventListener('click', (event: MouseEvent) => console.log(event.button));
  const view: VideoReflection | null = room.view;
  view?.setMethod('stencil');
  parent.append(room);
  room.remove();

  // @ts-expect-error reflectivity is a number
  room.reflectivity = '0.6';
  // @ts-expect-error roughness is a number
  room.roughness = '0.3';
  // @ts-expect-error fresnelF0 is a number (null: off)
  room.fresnelF0 = false;
  // @ts-expect-error a camera is { eye, lookAt }
  room.camera = [0, 2, 6];
  // @ts-expect-error there is no 'webgl' backend
  room.backend = 'webgl';
  // @ts-expect-error the view is read-only
  room.view = null;
  room.addEventListener('error', (event) => {
    // @ts-expect-error the element's error detail has no code
    console.log(event.detail.code);
  });
}
