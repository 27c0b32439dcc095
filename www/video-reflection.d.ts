// Types for video-reflection.js, the embeddable component. The wasm-bindgen output beside it
// (pkg/video_reflection.d.ts) types the lower-level `App` this wraps.

import type { App } from './pkg/video_reflection.js';

/** A point or direction, [x, y, z], in the scene's units (metres; y up). */
export type Vec3 = [number, number, number] | Float32Array | Float64Array;

export interface Camera {
  eye: Vec3;
  lookAt: Vec3;
  /** Vertical field of view in degrees, in (1, 179); kept when left out. */
  fovYDeg?: number;
}

export interface CameraState {
  eye: [number, number, number];
  lookAt: [number, number, number];
  fovYDeg: number;
  near: number;
  far: number;
}

/** 'fit': the canvas's CSS size times devicePixelRatio, followed as it changes; or whole
 * pixels, at least 1 (over the adapter's limit: clamped to it; a number that is not a safe
 * integer, NaN or 0 is refused, kind 'input'). */
export type Size = 'fit' | [width: number, height: number];

/** The methods of the registry (src/render/registry.rs; `tests/registry.rs` checks that this
 * list is the registry's), and any a newer build adds (see `methods`). */
export type MethodName =
  | 'none'
  | 'stencil'
  | 'geometric'
  | 'geometric-floor'
  | 'geometric-affine'
  | 'geometric-occluders'
  | 'geometric-paper'
  | 'texture@1'
  | 'texture@0.5'
  | 'texture@0.25'
  | 'texture@512'
  | 'texture@256'
  | 'texture@1-footprint'
  | 'texture@256-kawase'
  | (string & {});

/** A method of the build's registry, as the panel shows it. */
export interface MethodInfo {
  name: MethodName;
  label: string;
  description: string;
  /** Set for one of several methods that are one method with another parameter (its name
   * is `family@parameter`, as 'texture@0.5'): the panel shows the family as one choice. */
  variant: { family: string; familyLabel: string; label: string } | null;
  /** Whether it draws a rough floor (roughness, Fresnel) as such: `geometric` and every
   * `texture@…`; the others show a mirror. */
  roughFloor: boolean;
}

/** The kind every error the component and the renderer throw (or reject with) carries as its
 * `kind` property (src/web/errors.rs, `ErrorKind`): 'input' (a bad argument or scene, or a call on a
 * destroyed instance; nothing changed), 'video' (the video failed), 'context' (the GPU device
 * or context was lost, or the renderer is restarting after it), 'gpu' (it could not start:
 * neither WebGPU nor WebGL2, or its WebAssembly module did not load; or it failed while
 * drawing), 'internal' (a bug). */
export type ErrorKind = 'input' | 'video' | 'context' | 'gpu' | 'internal';

/** What every call of this module throws or rejects with: the setters, the getters of a
 * destroyed instance, `setVideo`, `createVideoReflection`, `loadModule` and the helpers. */
export interface RendererError extends Error {
  kind: ErrorKind;
}

export interface ErrorDetail {
  message: string;
  error: unknown;
  /** true when drawing stopped. */
  fatal: boolean;
  /** 'video': the video failed (drawing goes on); 'context': GPU context lost or being
   * restored; 'gpu': drawing failed; 'internal': a bug stopped the renderer. */
  kind: 'video' | 'context' | 'gpu' | 'internal';
}

/** How `geometric` draws a rough floor: 'area-light', the screen as a textured area light
 * by linearly transformed cosines (the default, the cheaper), or 'sampled-lobe', 32
 * directions of the GGX lobe each looked up in the blurred video (the reference). */
export type GlossyEstimate = 'area-light' | 'sampled-lobe';

export interface Options {
  /** A <video> element (yours, of this page: the component never pauses, empties or removes
   * it), a URL (played muted and looping in the component's own hidden element), or a
   * MediaStream such as a webcam's. Default: none (a grey screen). */
  video?: HTMLVideoElement | string | MediaStream;
  /** Default: WebGPU when the browser gives an adapter, else WebGL2. */
  backend?: 'webgpu' | 'webgl2';
  method?: MethodName;
  camera?: Camera;
  /** The floor's reflectivity, in [0, 1]. Default 0.45. */
  reflectivity?: number;
  /** The floor's GGX roughness, in [0, 1]; 0 (default) is a mirror. Only `geometric` and
   * the `texture@…` methods draw it rough (`MethodInfo.roughFloor`); the others keep a mirror
   * floor. */
  roughness?: number;
  /** How `geometric` draws a rough floor (default 'area-light'). */
  glossyEstimate?: GlossyEstimate;
  /** Schlick's Fresnel reflectance at normal incidence, in [0, 1] (0.04: polished stone), or
   * null (default): Fresnel off, the reflectivity at every angle. */
  fresnelF0?: number | null;
  /** About how many vertices the scene has: a whole number in [1, 4,000,000]; default 10,494
   * (the paper's). */
  vertexBudget?: number;
  /** A whole scene: JSON text or an object of its shape (see sceneJson()). */
  scene?: string | object;
  /** Default 'fit'. */
  size?: Size;
  /** Play the video on start. Default true. */
  autoplay?: boolean;
  /** Start drawing on start. Default true. */
  autostart?: boolean;
  /** Called for every failure; default: console.error. */
  onError?: (message: string, detail: ErrorDetail) => void;
  /** Where the .wasm file is, if not beside pkg/video_reflection.js. */
  wasmUrl?: string | URL;
}

export interface Stats {
  backend: 'WebGPU' | 'WebGL2';
  adapter: string;
  method: MethodName;
  /** The drawing buffer's size, in pixels. */
  width: number;
  height: number;
  vertexCount: number;
  vertexBudget: number;
  reflectivity: number;
  roughness: number;
  glossyEstimate: GlossyEstimate;
  /** null when Fresnel is off. */
  fresnelF0: number | null;
  framesDrawn: number;
  /** Video frames copied into the texture so far. */
  uploads: number;
  /** Video frames prefiltered for a rough floor so far: at most one per new video frame, none
   * while the floor is a mirror (or the method is not `geometric`). */
  prefilters: number;
  /** Frames the current video element has presented (requestVideoFrameCallback). */
  videoFramesPresented: number;
  /** Why the current video's frames cannot be used, or null. */
  videoError: string | null;
  /** The wasm module's linear memory, bytes (it only grows). */
  wasmMemoryBytes: number;
  /** Over the last second. */
  fps: number;
  /** Mean time between frames over the last second, ms. */
  frameMs: number;
  /** The last frames' intervals, ms, oldest first. */
  frameTimes: number[];
  uploadsPerSecond: number;
  videoFramesPerSecond: number;
}

export type Point = [x: number, y: number];

/** Where a view's start-up went: each a performance.now() time, in ms since the page's
 * navigation started; null where that step has not happened yet. */
export interface StartupProfile {
  /** The wasm module asked for (its first load on this page). */
  moduleRequested: number | null;
  /** Its build chosen (with no backend named: once the browser said whether it gives a
   * WebGPU adapter). */
  buildChosen: number | null;
  /** Its .wasm file downloaded (Resource Timing's responseEnd). */
  wasmFetched: number | null;
  /** Compiled and instantiated. */
  moduleReady: number | null;
  /** The GPU adapter and device obtained. */
  connected: number | null;
  /** The renderer built: the scene's meshes and shared pipelines. */
  rendererBuilt: number | null;
  /** The first frame drawn (the method shown is built by it), its commands given to the
   * browser. */
  firstFrame: number | null;
  /** The animation frame after it: the browser has drawn and shown it. */
  firstFrameShown: number | null;
  /** The first frame drawn with a frame of the video in it. */
  firstVideoFrame: number | null;
}

/** What loadScene found and drew: every screen and every mirror. */
export interface SceneSummary {
  /** The names of the screens drawn (a node's, else its mesh's), the first the one the
   * file's camera, if it has none, frames. */
  screens: string[];
  /** The names of the mirrors drawn, the first the floor (the only one that may be rough),
   * the others perfect mirrors; empty for a file without a mirror, drawn without a
   * reflection (only `none` draws it; the notes say how to mark one). */
  mirrors: string[];
  /** The vertices drawn once per view. */
  vertices: number;
  /** What was read but left out, and why (a rough mirror drawn perfect, lines, a camera roll, a
   * base colour image the browser could not decode, a texture transform). */
  notes: string[];
}

export declare class VideoReflection extends EventTarget {
  readonly backend: 'WebGPU' | 'WebGL2';
  readonly adapter: string;
  readonly methods: MethodName[];
  /** Every method with its label and one-line description, in panel order. */
  readonly methodInfo: MethodInfo[];
  readonly method: MethodName;
  /** The methods that cannot draw the current scene (say, the paper's equations over a wall
   * mirror), each with why; setMethod refuses them, and a scene one of them cannot draw
   * switches it to 'geometric' (loadScene's notes say so). Empty for the built-in room. */
  readonly declinedMethods: Partial<Record<MethodName, string>>;
  readonly camera: CameraState;
  readonly reflectivity: number;
  /** The floor's GGX roughness, in [0, 1]; 0 is a mirror. */
  readonly roughness: number;
  readonly glossyEstimate: GlossyEstimate;
  /** Schlick's F0, or null when Fresnel is off. */
  readonly fresnelF0: number | null;
  readonly vertexBudget: number;
  readonly size: Size;
  readonly video: HTMLVideoElement;
  /** Whether a frame has been drawn (the 'ready' event has fired). */
  readonly ready: boolean;
  readonly destroyed: boolean;
  /** The underlying wasm App (advanced use; do not destroy it yourself). */
  readonly app: App | null;

  // Every call below checks its arguments: a bad one (a wrong type, NaN, out of range) or a
  // destroyed instance throws a RendererError (kind 'input'; setVideo rejects with it) and
  // changes nothing: the frame drawn, the settings, the page's <video>.

  /** Effective on the next frame; an unknown name throws and changes nothing. */
  setMethod(name: MethodName): void;
  setCamera(camera: Camera): void;
  setCamera(eye: Vec3, lookAt: Vec3, fovYDeg?: number): void;
  setReflectivity(value: number): void;
  /** In [0, 1]; only the methods with `roughFloor` draw a rough floor. Outside [0, 1] or NaN throws
   * ("roughness is 1.5, outside [0, 1]") and changes nothing; so does a rough floor the method
   * shown declines (`geometric` under several screens: choose a texture method first). */
  setRoughness(value: number): void;
  /** 'area-light' or 'sampled-lobe'; anything else throws and changes nothing. */
  setGlossyEstimate(name: GlossyEstimate): void;
  /** In [0, 1] turns Fresnel on, null (or undefined) turns it off; a bad value throws
   * ("fresnelF0 is 2, outside [0, 1]") and changes nothing. */
  setFresnelF0(value: number | null | undefined): void;
  /** A whole number in [1, 4,000,000]; anything else throws and changes nothing. */
  setVertexBudget(vertices: number): void;
  /** The whole scene as JSON text. */
  sceneJson(): string;
  /** Errors name the field at fault, e.g. "floor.reflectivity is 3, outside [0, 1]". */
  setScene(scene: string | object): void;
  /** A glTF 2.0 scene: its screens play the video, its mirror reflects them, its light and
   * camera are used. A .glb, or a .gltf with its buffers: from an address (they are fetched
   * from beside it), or given in `files` by the URI it names them with, or as a list of files
   * (a .gltf dropped with its .bin: the .gltf or .glb among them is the scene, the others its
   * files). Rejects (kind 'input'), the previous scene kept, naming what is wrong: the
   * address that failed, a file it names and was not given, or the part of the file at fault
   * ("screen `TV`: it is not planar: ..."). */
  loadScene(
    source: string | URL | ArrayBuffer | ArrayBufferView | Blob | File[] | FileList,
    files?: Record<string, ArrayBuffer | ArrayBufferView | Blob>,
  ): Promise<SceneSummary>;
  /** Resolves once the new video has a frame; rejects with an explanation (kind 'video'). A
   * bad `source` or `name` or a destroyed instance rejects (kind 'input'; never throws) before
   * anything changes. `name`: how failure messages name the video (a dropped file's name: its
   * element only knows a blob: address). */
  setVideo(source: HTMLVideoElement | string | MediaStream, name?: string): Promise<HTMLVideoElement>;
  setSize(size: Size): void;
  /** setSize([width, height]) */
  resize(width: number, height: number): void;
  stats(): Stats;
  startupProfile(): StartupProfile;
  /** The reflection points of the screen's corners (TL, TR, BR, BL) in drawing-buffer pixels, or null. */
  reflectionCornersPx(): [Point, Point, Point, Point] | null;
  screenCornersPx(): [Point, Point, Point, Point] | null;
  /** Starts the requestAnimationFrame loop; nothing is drawn or uploaded while the tab is hidden. */
  start(): void;
  stop(): void;
  /** Draws one frame now (e.g. after stop()). */
  renderFrame(): void;
  /** Frees the GPU resources, listeners and the component's own video; idempotent. */
  destroy(): void;

  addEventListener(type: 'ready', listener: (event: CustomEvent<void>) => void, options?: AddEventListenerOptions | boolean): void;
  /** After every frame drawn (none while the tab is hidden or drawing is stopped). */
  addEventListener(type: 'frame', listener: (event: CustomEvent<void>) => void, options?: AddEventListenerOptions | boolean): void;
  addEventListener(type: 'error', listener: (event: CustomEvent<ErrorDetail>) => void, options?: AddEventListenerOptions | boolean): void;
  addEventListener(type: 'videoerror', listener: (event: CustomEvent<{ message: string; src: string }>) => void, options?: AddEventListenerOptions | boolean): void;
  addEventListener(type: 'videoready', listener: (event: CustomEvent<{ src: string }>) => void, options?: AddEventListenerOptions | boolean): void;
  addEventListener(type: 'restored', listener: (event: CustomEvent<{ why: string }>) => void, options?: AddEventListenerOptions | boolean): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject | null, options?: AddEventListenerOptions | boolean): void;
}

/** Starts the renderer on `canvas` (an element or a CSS selector). Rejects with a
 * RendererError: kind 'input' for a bad argument or option (named; the page's <video> and
 * canvas are left as they were), 'gpu' with a specific message when neither WebGPU nor WebGL2
 * can start. */
export declare function createVideoReflection(canvas: HTMLCanvasElement | string, options?: Options): Promise<VideoReflection>;

/** Loads the wasm module for `backend` once (the WebGPU-only build where WebGPU is asked for or
 * the browser gives an adapter, the one with WebGL2 otherwise, or `wasmUrl`'s);
 * createVideoReflection calls it. Rejects with a RendererError: kind 'input' for a bad
 * argument, 'gpu' when the module does not load. */
export declare function loadModule(wasmUrl?: string | URL, backend?: 'webgpu' | 'webgl2'): Promise<unknown>;

/** The method names this build offers, in panel order. */
export declare function methods(): Promise<MethodName[]>;

/** The paper's two views, the cameras the benchmark measures. */
export declare function paperViews(): Promise<{ key: 'a' | 'b'; eye: [number, number, number]; lookAt: [number, number, number] }[]>;

/** Why `video` failed to load `src`, in words a user can act on (probes the address); `name`
 * names a blob: or data: source (a dropped file's name). Bad arguments reject (kind 'input'). */
export declare function explainVideoFailure(video: HTMLVideoElement, src: string, name?: string): Promise<string>;

/** Points `video` at `src`, asking for CORS where the address is on another origin. Throws
 * (kind 'input'), changing nothing, unless `video` is a <video> and `src` a non-empty string. */
export declare function setVideoSource(video: HTMLVideoElement, src: string): void;

/** An error's message (with its name unless plain `Error`), or any value's text; never throws. */
export declare function errorText(error: unknown): string;

/** Whether a file is a glTF scene (.glb or .gltf, by name or type): the one loadScene takes
 * as the scene among a list of files. */
export declare function isGltfFile(file: Blob | null | undefined): boolean;
