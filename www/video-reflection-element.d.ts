// Types for video-reflection-element.js: the <video-reflection> element, registered by
// importing the module, which also re-exports the component's API (video-reflection.js).

import type { Camera, ErrorKind, GlossyEstimate, MethodName, SceneSummary, Size, VideoReflection } from './video-reflection.js';

export * from './video-reflection.js';

export declare const TAG_NAME: 'video-reflection';

/** An 'error' event's detail on the element: the renderer's (ErrorDetail), or the element's
 * own: kind 'input' for an attribute or property it refused (`attribute` names it; the value
 * before stays), or the start failing (fatal). */
export interface ElementErrorDetail {
  message: string;
  error: unknown;
  /** true when nothing is drawn any more. */
  fatal: boolean;
  kind: ErrorKind;
  /** The attribute at fault, for kind 'input'. */
  attribute?: string;
}

export interface VideoReflectionElementEventMap extends Omit<HTMLElementEventMap, 'error'> {
  ready: CustomEvent<void>;
  frame: CustomEvent<void>;
  error: CustomEvent<ElementErrorDetail>;
  videoready: CustomEvent<{ src: string }>;
  videoerror: CustomEvent<{ message: string; src: string }>;
  restored: CustomEvent<{ why: string }>;
  /** The `scene` attribute's glTF file drawn: what was found in it. */
  sceneload: CustomEvent<SceneSummary>;
}

/**
 * `<video-reflection src scene method reflectivity roughness glossy-estimate fresnel-f0 camera size
 * vertex-budget backend>`. Each setting
 * is an attribute and a property kept in sync; a property reads the live value while the
 * renderer runs (else the attribute's, or null), and setting it sets the attribute. A refused
 * value is an 'error' event (kind 'input') and a message in the element, never an exception.
 */
export declare class VideoReflectionElement extends HTMLElement {
  static readonly observedAttributes: string[];
  /** The video's address; '' when the source is a <video> child (or none). */
  src: string;
  /** A glTF scene's address (.glb): its screen plays the video, its mirror reflects it; ''
   * (no attribute): the built-in room. A file that fails is an 'error' event (kind 'input',
   * attribute 'scene'), the scene drawn kept; one drawn is a 'sceneload' event. */
  scene: string;
  /** Read when the renderer starts (changing it restarts it); null: the best available. */
  get backend(): 'webgpu' | 'webgl2' | null;
  set backend(value: 'webgpu' | 'webgl2' | null);
  get method(): MethodName | null;
  set method(value: MethodName | null);
  get reflectivity(): number | null;
  set reflectivity(value: number | null);
  /** The floor's GGX roughness in [0, 1] (0, the default, is a mirror); only `geometric`
   * and the `texture@…` methods draw it rough. */
  get roughness(): number | null;
  set roughness(value: number | null);
  /** The attribute: glossy-estimate, how `geometric` draws a rough floor ('area-light', the
   * default, or 'sampled-lobe'); null: the default. */
  get glossyEstimate(): GlossyEstimate | null;
  set glossyEstimate(value: GlossyEstimate | null);
  /** The attribute: fresnel-f0, Schlick's F0 in [0, 1]; null (no attribute): Fresnel off. */
  get fresnelF0(): number | null;
  set fresnelF0(value: number | null);
  /** The attribute: "eyeX,eyeY,eyeZ lookAtX,lookAtY,lookAtZ [fovYDeg]". */
  get camera(): Camera | null;
  set camera(value: Camera | null);
  /** The attribute: "fit" or "WIDTHxHEIGHT". */
  get size(): Size | null;
  set size(value: Size | null);
  /** The attribute: vertex-budget. */
  get vertexBudget(): number | null;
  set vertexBudget(value: number | null);
  /** The renderer drawing in the element, or null while it starts or once removed. */
  readonly view: VideoReflection | null;

  addEventListener<K extends keyof VideoReflectionElementEventMap>(
    type: K,
    listener: (this: VideoReflectionElement, event: VideoReflectionElementEventMap[K]) => void,
    options?: boolean | AddEventListenerOptions,
  ): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof VideoReflectionElementEventMap>(
    type: K,
    listener: (this: VideoReflectionElement, event: VideoReflectionElementEventMap[K]) => void,
    options?: boolean | EventListenerOptions,
  ): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'video-reflection': VideoReflectionElement;
  }
}
