//! Browser glue (wasm32 only): the canvas surface, the `<video>` element's frames, and the
//! JS-facing `App`. The renderer itself knows nothing of the browser.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::sync::{Arc, Mutex};

use glam::{Vec2, Vec3};
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{
    CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement, WebGl2RenderingContext,
};

use crate::render::{Platform, VideoError, VideoTexture};
use crate::{Method, Renderer, Scene};

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
    // wgpu says what it works around or refuses through `log`; without a logger it is lost.
    // An error here means a logger is already installed, which then hears it.
    let _ = console_log::init_with_level(log::Level::Warn);
}

/// Which browser API draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    WebGpu,
    WebGl2,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::WebGpu => "WebGPU",
            Backend::WebGl2 => "WebGL2",
        }
    }

    /// `None`, "webgpu" or "webgl2": the backends to try, in order.
    fn candidates(choice: Option<&str>) -> Result<&'static [Backend], ConnectError> {
        match choice.map(str::to_ascii_lowercase).as_deref() {
            None | Some("") | Some("auto") => Ok(&[Backend::WebGpu, Backend::WebGl2]),
            Some("webgpu") => Ok(&[Backend::WebGpu]),
            Some("webgl2") => Ok(&[Backend::WebGl2]),
            Some(other) => Err(ConnectError::UnknownBackend(other.to_owned())),
        }
    }
}

/// Why [`connect`] gave no device.
#[derive(Debug, thiserror::Error)]
pub enum ConnectError {
    /// The choice names no backend: the caller's input.
    #[error("unknown backend {0:?}: expected \"webgpu\", \"webgl2\" or nothing")]
    UnknownBackend(String),
    /// Every backend tried failed, each for the reason given.
    #[error("no GPU backend is available ({0})")]
    Unavailable(String),
}

/// A device on a canvas: what the renderer needs, plus the surface to present to.
pub struct BrowserGpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub surface: wgpu::Surface<'static>,
    pub adapter: wgpu::Adapter,
    pub backend: Backend,
    /// The canvas's WebGL2 context, on that backend: asked whether it is lost.
    webgl: Option<WebGl2RenderingContext>,
}

impl BrowserGpu {
    /// Whether the browser has lost the WebGL2 context. It says so at once, and fires
    /// `webglcontextlost` only later, from a task of its own: in between, shaders built on
    /// the lost context fail to compile, and wgpu reports each as a validation error, which
    /// `frame()` would throw as a drawing failure instead of waiting for the restore.
    /// (A lost WebGPU device says so through its lost callback.)
    pub fn context_lost(&self) -> bool {
        self.webgl.as_ref().is_some_and(|gl| gl.is_context_lost())
    }
}

/// Gets a device for `canvas`: WebGPU where the browser gives an adapter, else WebGL2
/// (`choice` narrows this to one). A canvas takes one kind of context for life, so WebGPU's
/// adapter is asked for before the canvas is touched.
pub async fn connect(
    canvas: &HtmlCanvasElement,
    choice: Option<&str>,
) -> Result<BrowserGpu, ConnectError> {
    let mut failures = Vec::new();
    for &backend in Backend::candidates(choice)? {
        match connect_with(canvas, backend).await {
            Ok(gpu) => return Ok(gpu),
            Err(reason) => failures.push(format!("{}: {reason}", backend.name())),
        }
    }
    Err(ConnectError::Unavailable(failures.join("; ")))
}

async fn connect_with(canvas: &HtmlCanvasElement, backend: Backend) -> Result<BrowserGpu, String> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = match backend {
        Backend::WebGpu => wgpu::Backends::BROWSER_WEBGPU,
        Backend::WebGl2 => wgpu::Backends::GL,
    };
    let instance = wgpu::Instance::new(descriptor);
    let (adapter, surface, webgl) = match backend {
        Backend::WebGpu => {
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions::default())
                .await
                .map_err(|e| format!("no adapter ({e})"))?;
            let surface = instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
                .map_err(|e| e.to_string())?;
            (adapter, surface, None)
        }
        Backend::WebGl2 => {
            // wgpu asks for the context with only `antialias: false`, so the canvas keeps an
            // alpha channel, and the renderer leaves alpha 0: the page composites the picture
            // as if transparent (additively over what is behind it) and drawImage, toDataURL
            // and captureStream of the canvas read black. Creating the context first, opaque,
            // makes wgpu's getContext return this one (as on a restore after a loss).
            let options = js_sys::Object::new();
            set_field(&options, "antialias", false);
            set_field(&options, "alpha", false);
            let context = canvas
                .get_context_with_context_options("webgl2", &options)
                .map_err(|e| format!("canvas.getContext(\"webgl2\") threw {e:?}"))?
                .ok_or("canvas.getContext(\"webgl2\") gave nothing: the canvas has another kind of context, or WebGL2 is off")?
                .dyn_into::<WebGl2RenderingContext>()
                .map_err(|_| "canvas.getContext(\"webgl2\") gave something other than a WebGL2 context")?;
            // wgpu's WebGL2 backend finds an adapter only through a canvas surface.
            let surface = instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
                .map_err(|e| e.to_string())?;
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    compatible_surface: Some(&surface),
                    ..Default::default()
                })
                .await
                .map_err(|e| format!("no adapter ({e})"))?;
            (adapter, surface, Some(context))
        }
    };
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some(backend.name()),
            // For the in-page benchmark, where the adapter has them.
            required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
            required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                .using_resolution(adapter.limits()),
            ..Default::default()
        })
        .await
        .map_err(|e| format!("no device ({e})"))?;
    Ok(BrowserGpu {
        device,
        queue,
        surface,
        adapter,
        backend,
        webgl,
    })
}

/// The scene's fields as the setters' arguments name them.
const API_NAMES: [(&str, &str); 7] = [
    ("scene field `camera.look_at`", "lookAt"),
    ("`camera.eye`", "eye"),
    ("scene field `camera.fov_y_deg`", "fovYDeg"),
    ("scene field `floor.reflectivity`", "reflectivity"),
    ("scene field `floor.roughness`", "roughness"),
    ("scene field `floor.fresnel_f0`", "fresnelF0"),
    ("scene field `vertex_budget`", "vertexBudget"),
];

/// A setter's error in the names of its arguments: `reflectivity is 1.5, outside [0, 1]`
/// rather than the scene's `floor.reflectivity`, with the same rule behind it.
fn in_api_names(error: crate::RenderError) -> JsValue {
    let message = API_NAMES
        .iter()
        .fold(error.to_string(), |m, (field, name)| m.replace(field, name));
    js_error(message)
}

/// The browser as the renderer's platform: nothing may block.
pub struct Browser;

impl Platform for Browser {
    async fn wait_for_gpu(&self, device: &wgpu::Device) {
        let _ = device.poll(wgpu::PollType::Poll);
        yield_to_event_loop().await;
    }
}

/// Uploading an `HTMLVideoElement`'s current frame into the renderer's video texture, with
/// every condition checked under which the browser would throw (and wgpu would panic on the
/// exception): a media error, no current frame yet, pixels of another origin.
///
/// The checks must come first: the exception cannot be caught. wgpu unwraps the `Result` of
/// WebGPU's `copyExternalImageToTexture` (wgpu's `backend/webgpu.rs`) and glow that of
/// WebGL2's `texSubImage2D` (glow's `web_sys.rs`, run by `queue.submit`), so the browser's
/// `SecurityError` becomes a Rust panic, a wasm trap (`RuntimeError: unreachable`) that
/// leaves the `App` borrowed: every later call of it throws "recursive use of an object
/// detected" and the page stops.
pub trait UploadVideoElement {
    /// Asks the browser whether the pixels may be read once per loaded source, through a
    /// [`PixelAccess`] for the element of the last call (held until a call with another
    /// element; asking is a canvas draw and read of the frame, measured at 1.4 ms for a
    /// 640x360 frame on SwiftShader). A caller feeding several elements keeps a `PixelAccess`
    /// for each and calls [`UploadVideoElement::upload_video_element_with`].
    fn upload_video_element(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        video: &HtmlVideoElement,
    ) -> Result<(), VideoError> {
        thread_local! {
            static LAST: RefCell<Option<PixelAccess>> = const { RefCell::new(None) };
        }
        LAST.with(|last| {
            let mut last = last.borrow_mut();
            let access = match &mut *last {
                Some(access) if access.video == *video => access,
                slot => slot.insert(PixelAccess::new(video)),
            };
            self.upload_video_element_with(device, queue, access)
        })
    }

    /// As `upload_video_element`, for the element of `access`, which tells whether the
    /// browser lets its pixels be read (asked only once it has a current frame).
    fn upload_video_element_with(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        access: &mut PixelAccess,
    ) -> Result<(), VideoError>;
}

impl UploadVideoElement for VideoTexture {
    fn upload_video_element_with(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        access: &mut PixelAccess,
    ) -> Result<(), VideoError> {
        let video = &access.video.clone();
        if let Some(error) = video.error() {
            return Err(VideoError::Media {
                code: error.code(),
                message: error.message(),
            });
        }
        let ready = video.ready_state();
        if ready < web_sys::HtmlMediaElement::HAVE_CURRENT_DATA {
            return Err(VideoError::NotReady(ready));
        }
        if !access.readable() {
            return Err(VideoError::CrossOrigin(video.current_src()));
        }
        let source = wgpu::ExternalImageSource::HTMLVideoElement(video.clone());
        self.upload_external(
            device,
            queue,
            source,
            (video.video_width(), video.video_height()),
        )
    }
}

/// Yields to the browser's event loop once (a zero-delay timer), so GPU callbacks can run.
pub async fn yield_to_event_loop() {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        let global = js_sys::global();
        let set_timeout = js_sys::Reflect::get(&global, &"setTimeout".into())
            .ok()
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok());
        let scheduled = set_timeout.and_then(|f| f.call2(&global, &resolve, &0.into()).ok());
        if scheduled.is_none() {
            let _ = resolve.call0(&JsValue::NULL);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Whether the browser lets a texture read this video's pixels, as far as its address tells:
/// same origin, a blob, data or stream source, or a CORS request (a refused CORS request
/// fails the load instead). False means another origin's pixels; true is not enough to
/// upload: `currentSrc` stays the address asked for when the server redirects to another
/// origin, whose pixels are then unreadable all the same ([`pixels_readable`] asks the
/// browser).
pub fn may_read_pixels(video: &HtmlVideoElement) -> bool {
    if video.cross_origin().is_some() {
        return true;
    }
    let source = video.current_src();
    if source.is_empty() || source.starts_with("blob:") || source.starts_with("data:") {
        return true;
    }
    let page = web_sys::window().and_then(|w| w.location().origin().ok());
    let video_origin = web_sys::Url::new(&source).ok().map(|u| u.origin());
    matches!((page, video_origin), (Some(a), Some(b)) if a == b)
}

/// Whether the browser lets a texture read this video's current frame, by the browser's own
/// rule: the frame is drawn into a 1x1 2D canvas and read back, which throws (a
/// `SecurityError`, caught here, unlike the texture upload's) where the element is tainted
/// by another origin's data, e.g. a same-origin address redirected to another origin
/// without CORS. Canvas, WebGL and WebGPU uploads ask the element the same question. Where
/// the address already tells another origin ([`may_read_pixels`]), no canvas is drawn; where
/// no canvas can be made, the address decides. Meant for an element with a current frame
/// (`readyState` >= HAVE_CURRENT_DATA); before that there is nothing to draw and the address
/// decides.
pub fn pixels_readable(video: &HtmlVideoElement) -> bool {
    thread_local! {
        // Kept while clean; a tainted canvas stays tainted, so it is dropped then.
        static PROBE: RefCell<Option<CanvasRenderingContext2d>> = const { RefCell::new(None) };
    }
    if !may_read_pixels(video) {
        return false;
    }
    if video.ready_state() < web_sys::HtmlMediaElement::HAVE_CURRENT_DATA {
        return true;
    }
    PROBE.with(|slot| {
        let Some(context) = slot.borrow_mut().take().or_else(probe_canvas) else {
            return true;
        };
        // A video element draws without throwing (nothing before its first frame).
        if context
            .draw_image_with_html_video_element_and_dw_and_dh(video, 0.0, 0.0, 1.0, 1.0)
            .is_err()
        {
            *slot.borrow_mut() = Some(context);
            return true;
        }
        let clean = context.get_image_data(0.0, 0.0, 1.0, 1.0).is_ok();
        if clean {
            *slot.borrow_mut() = Some(context);
        }
        clean
    })
}

/// A detached 1x1 canvas's 2D context, for [`pixels_readable`].
fn probe_canvas() -> Option<CanvasRenderingContext2d> {
    let canvas = web_sys::window()?
        .document()?
        .create_element("canvas")
        .ok()?
        .dyn_into::<HtmlCanvasElement>()
        .ok()?;
    canvas.set_width(1);
    canvas.set_height(1);
    let options = js_sys::Object::new();
    set_field(&options, "willReadFrequently", true);
    canvas
        .get_context_with_context_options("2d", &options)
        .ok()??
        .dyn_into::<CanvasRenderingContext2d>()
        .ok()
}

/// The events with which an element starts loading a source: a new `src`, `load()`, the
/// same address again (whose server may now answer otherwise).
const LOAD_EVENTS: [&str; 2] = ["loadstart", "emptied"];

/// [`pixels_readable`] for one element, asked once per loaded source rather than every frame
/// (it draws and reads a canvas): the verdict holds until the element starts another load
/// (`loadstart`, `emptied`) or its `currentSrc` changes. Within a load the origin of the
/// data cannot change unseen: Chromium fails a load whose later range requests are
/// answered from another origin (a media error, which the upload checks first).
pub struct PixelAccess {
    video: HtmlVideoElement,
    loads: Rc<Cell<u32>>,
    on_load: Closure<dyn FnMut()>,
    /// The loads counted and `currentSrc` when it was asked, and the verdict.
    verdict: Option<(u32, String, bool)>,
}

impl PixelAccess {
    pub fn new(video: &HtmlVideoElement) -> Self {
        let loads = Rc::new(Cell::new(0u32));
        let counter = Rc::clone(&loads);
        let on_load =
            Closure::<dyn FnMut()>::new(move || counter.set(counter.get().wrapping_add(1)));
        for event in LOAD_EVENTS {
            let _ = video.add_event_listener_with_callback(event, on_load.as_ref().unchecked_ref());
        }
        Self {
            video: video.clone(),
            loads,
            on_load,
            verdict: None,
        }
    }

    /// Whether this one's element may be read into a texture now.
    pub fn readable(&mut self) -> bool {
        let video = &self.video;
        let (loads, source) = (self.loads.get(), video.current_src());
        if let Some((l, s, verdict)) = &self.verdict {
            if *l == loads && *s == source {
                return *verdict;
            }
        }
        let verdict = pixels_readable(video);
        // Only a verdict on a frame holds: before one, there was nothing to draw.
        if video.ready_state() >= web_sys::HtmlMediaElement::HAVE_CURRENT_DATA {
            self.verdict = Some((loads, source, verdict));
        }
        verdict
    }
}

impl Drop for PixelAccess {
    fn drop(&mut self) {
        for event in LOAD_EVENTS {
            let _ = self
                .video
                .remove_event_listener_with_callback(event, self.on_load.as_ref().unchecked_ref());
        }
    }
}

/// Calls a method of `target` by name (APIs newer than web-sys's stable bindings).
fn call_method(target: &JsValue, name: &str, args: &[&JsValue]) -> Option<JsValue> {
    let function = js_sys::Reflect::get(target, &name.into())
        .ok()?
        .dyn_into::<js_sys::Function>()
        .ok()?;
    let args: js_sys::Array = args.iter().copied().collect();
    function.apply(target, &args).ok()
}

/// `requestVideoFrameCallback`'s callback: (now, metadata).
type FrameCallback = Closure<dyn FnMut(f64, JsValue)>;

/// Tells when the video has a frame not yet uploaded, by `requestVideoFrameCallback` (one
/// callback per presented frame); where that is missing, by a change of `currentTime`.
struct FrameWatcher {
    video: HtmlVideoElement,
    pending: Rc<Cell<bool>>,
    presented: Rc<Cell<u32>>,
    handle: Rc<Cell<u32>>,
    callback: Rc<RefCell<Option<FrameCallback>>>,
    last_time: f64,
}

impl FrameWatcher {
    fn new(video: &HtmlVideoElement) -> Self {
        let watcher = Self {
            video: video.clone(),
            // The first frame counts as new once the element has one.
            pending: Rc::new(Cell::new(true)),
            presented: Rc::new(Cell::new(0)),
            handle: Rc::new(Cell::new(0)),
            callback: Rc::new(RefCell::new(None)),
            last_time: f64::NAN,
        };
        let (pending, presented, handle) = (
            watcher.pending.clone(),
            watcher.presented.clone(),
            watcher.handle.clone(),
        );
        let slot = Rc::downgrade(&watcher.callback);
        let element = video.clone();
        let closure = Closure::new(move |_now: f64, _metadata: JsValue| {
            pending.set(true);
            presented.set(presented.get() + 1);
            if let Some(slot) = slot.upgrade() {
                if let Some(callback) = slot.borrow().as_ref() {
                    handle.set(request_frame(&element, callback).unwrap_or(0));
                }
            }
        });
        if let Some(id) = request_frame(video, &closure) {
            watcher.handle.set(id);
            *watcher.callback.borrow_mut() = Some(closure);
        }
        watcher
    }

    fn watches_frames(&self) -> bool {
        self.callback.borrow().is_some()
    }

    /// Whether a frame has been presented since the last [`FrameWatcher::uploaded`].
    fn has_new_frame(&self) -> bool {
        if self.watches_frames() {
            self.pending.get()
        } else {
            self.video.current_time() != self.last_time
        }
    }

    fn uploaded(&mut self) {
        self.pending.set(false);
        self.last_time = self.video.current_time();
    }
}

fn request_frame(
    video: &HtmlVideoElement,
    callback: &Closure<dyn FnMut(f64, JsValue)>,
) -> Option<u32> {
    call_method(video, "requestVideoFrameCallback", &[callback.as_ref()])?
        .as_f64()
        .map(|id| id as u32)
}

impl Drop for FrameWatcher {
    fn drop(&mut self) {
        call_method(
            &self.video,
            "cancelVideoFrameCallback",
            &[&self.handle.get().into()],
        );
        self.callback.borrow_mut().take();
    }
}

/// The demo and embedding API: a renderer on a canvas, fed by a `<video>` element.
///
/// Every method that takes input checks it first and throws an `Error` naming the argument
/// or scene field at fault; on error nothing changes.
#[wasm_bindgen]
pub struct App {
    renderer: Renderer,
    gpu: BrowserGpu,
    config: wgpu::SurfaceConfiguration,
    view_format: wgpu::TextureFormat,
    canvas: HtmlCanvasElement,
    video: HtmlVideoElement,
    frames: FrameWatcher,
    pixel_access: PixelAccess,
    frames_drawn: u64,
    video_error: Option<String>,
    device_error: Arc<Mutex<Option<String>>>,
    device_lost: Arc<Mutex<Option<String>>>,
    /// When `create` had its device, and when its renderer (`performance.now()`, ms).
    startup: [(&'static str, f64); 2],
}

/// `performance.now()`: milliseconds since the page's navigation started (`Date.now()`
/// where there is no window or no `performance`).
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or_else(js_sys::Date::now, |p| p.now())
}

/// What kind of failure an error thrown to JavaScript is, as its `kind` property says, so
/// that the component acts on it without reading the message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// A bad argument or scene: nothing changed, the previous state keeps working.
    Input,
    /// The video failed; drawing goes on with its last picture.
    Video,
    /// The GPU device or context was lost: rebuild on a new one.
    Context,
    /// The GPU could not start, or reported an error while drawing.
    Gpu,
    /// A bug.
    Internal,
}

impl ErrorKind {
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::Input => "input",
            ErrorKind::Video => "video",
            ErrorKind::Context => "context",
            ErrorKind::Gpu => "gpu",
            ErrorKind::Internal => "internal",
        }
    }
}

/// A JavaScript `Error` with `message` and a `kind` property.
fn failure(kind: ErrorKind, message: impl std::fmt::Display) -> JsValue {
    let error = js_sys::Error::new(&message.to_string());
    let _ = js_sys::Reflect::set(&error, &"kind".into(), &kind.name().into());
    error.into()
}

/// An error in the caller's input.
fn js_error(message: impl std::fmt::Display) -> JsValue {
    failure(ErrorKind::Input, message)
}

/// Reads `[x, y, z]` (an array or typed array of three finite numbers) named `name`.
fn vec3_arg(value: &JsValue, name: &str) -> Result<Vec3, JsValue> {
    let shape = || {
        js_error(format!(
            "{name} must be an array of three numbers [x, y, z]"
        ))
    };
    if !value.is_object() {
        return Err(shape());
    }
    let length = js_sys::Reflect::get(value, &"length".into())
        .ok()
        .and_then(|l| l.as_f64());
    if length != Some(3.0) {
        return Err(shape());
    }
    let mut out = [0.0f32; 3];
    for (i, slot) in out.iter_mut().enumerate() {
        let item = js_sys::Reflect::get_u32(value, i as u32).unwrap_or(JsValue::UNDEFINED);
        let number = item
            .as_f64()
            .ok_or_else(|| js_error(format!("{name}[{i}] is not a number")))?;
        let single = number as f32;
        if !number.is_finite() || !single.is_finite() {
            return Err(js_error(format!(
                "{name}[{i}] is {number}, not a finite number"
            )));
        }
        *slot = single;
    }
    Ok(Vec3::from_array(out))
}

/// Sets `object[key] = value` (on a plain object just made, which cannot fail).
pub fn set_field(object: &js_sys::Object, key: &str, value: impl Into<JsValue>) {
    let _ = js_sys::Reflect::set(object, &key.into(), &value.into());
}

fn vec_to_js(values: impl IntoIterator<Item = f32>) -> js_sys::Array {
    values
        .into_iter()
        .map(|v| JsValue::from(v as f64))
        .collect()
}

fn points_to_js(points: &[Vec2]) -> js_sys::Array {
    points
        .iter()
        .map(|p| JsValue::from(vec_to_js([p.x, p.y])))
        .collect()
}

impl App {
    /// The scene changed by `change`, through the renderer's checks: on error the message
    /// names the setter's argument and the previous scene stays.
    fn change_scene(&mut self, change: impl FnOnce(&mut Scene)) -> Result<(), JsValue> {
        let mut scene = self.renderer.scene().clone();
        change(&mut scene);
        self.renderer.set_scene(scene).map_err(in_api_names)
    }
}

#[wasm_bindgen]
impl App {
    /// Starts on `canvas` with `backend` ("webgpu", "webgl2", or nothing for the best one).
    pub async fn create(
        canvas: HtmlCanvasElement,
        video: HtmlVideoElement,
        backend: Option<String>,
    ) -> Result<App, JsValue> {
        let gpu = connect(&canvas, backend.as_deref())
            .await
            .map_err(|e| match e {
                ConnectError::UnknownBackend(_) => js_error(e),
                ConnectError::Unavailable(_) => failure(ErrorKind::Gpu, e),
            })?;
        let connected = now_ms();
        let device_error = Arc::new(Mutex::new(None));
        let sink = Arc::clone(&device_error);
        // Report validation and out-of-memory errors through `frame()` instead of panicking.
        gpu.device
            .on_uncaptured_error(Arc::new(move |error: wgpu::Error| {
                web_sys::console::error_1(&error.to_string().into());
                if let Ok(mut slot) = sink.lock() {
                    slot.get_or_insert_with(|| error.to_string());
                }
            }));
        let device_lost = Arc::new(Mutex::new(None));
        let lost = Arc::clone(&device_lost);
        // Any loss, `destroy()` from outside included (`App::destroy` consumes the app, so
        // its own never reaches `frame()`): the page rebuilds on a new device.
        gpu.device
            .set_device_lost_callback(move |reason, message: String| {
                if let Ok(mut slot) = lost.lock() {
                    slot.get_or_insert(format!("{message} ({reason:?})"));
                }
            });
        let (width, height) = clamp_size(&gpu.device, canvas.width(), canvas.height());
        let capabilities = gpu.surface.get_capabilities(&gpu.adapter);
        let format = capabilities
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or(capabilities.formats.first().copied())
            .ok_or_else(|| failure(ErrorKind::Gpu, "the canvas offers no texture format"))?;
        let view_format = format.add_srgb_suffix();
        let mut config = gpu
            .surface
            .get_default_config(&gpu.adapter, width, height)
            .ok_or_else(|| {
                failure(
                    ErrorKind::Gpu,
                    "the canvas cannot be configured for this adapter",
                )
            })?;
        config.format = format;
        config.view_formats = if view_format == format {
            vec![]
        } else {
            vec![view_format]
        };
        if capabilities
            .alpha_modes
            .contains(&wgpu::CompositeAlphaMode::Opaque)
        {
            config.alpha_mode = wgpu::CompositeAlphaMode::Opaque;
        }
        gpu.surface.configure(&gpu.device, &config);
        let renderer = Renderer::new(&gpu.device, &gpu.queue, view_format, Scene::default())
            .map_err(|e| failure(ErrorKind::Gpu, e))?;
        let startup = [("connected", connected), ("rendererBuilt", now_ms())];
        Ok(App {
            startup,
            renderer,
            frames: FrameWatcher::new(&video),
            pixel_access: PixelAccess::new(&video),
            gpu,
            config,
            view_format,
            canvas,
            video,
            frames_drawn: 0,
            video_error: None,
            device_error,
            device_lost,
        })
    }

    /// When [`App::create`] reached its steps, in `performance.now()` milliseconds:
    /// `{ connected }` (adapter and device), `{ rendererBuilt }` (the scene's pipelines and
    /// meshes; each method's own are built by its first frame).
    #[wasm_bindgen(js_name = startupMarks)]
    pub fn startup_marks(&self) -> js_sys::Object {
        let marks = js_sys::Object::new();
        for (name, ms) in self.startup {
            set_field(&marks, name, ms);
        }
        marks
    }

    /// Builds one method not built yet (each is built by its first frame otherwise, which a
    /// switch to it would wait for); false when all were (true, building nothing, while the
    /// WebGL2 context is lost). The component calls it between frames until it returns false.
    #[wasm_bindgen(js_name = buildNextMethod)]
    pub fn build_next_method(&mut self) -> bool {
        // A lost WebGL2 context compiles nothing; the restored renderer builds them.
        if self.gpu.context_lost() {
            return true;
        }
        self.renderer.build_next_method()
    }

    /// How many methods are built, of [`App::methods`]'s.
    #[wasm_bindgen(js_name = methodsBuilt)]
    pub fn methods_built(&self) -> usize {
        self.renderer.methods_built()
    }

    /// "WebGPU" or "WebGL2".
    pub fn backend(&self) -> String {
        self.gpu.backend.name().into()
    }

    /// The adapter's name; browsers often withhold it on WebGPU.
    #[wasm_bindgen(js_name = adapterName)]
    pub fn adapter_name(&self) -> String {
        let info = self.gpu.adapter.get_info();
        match (info.name.is_empty(), info.device_type) {
            (false, _) => info.name,
            (true, wgpu::DeviceType::Cpu) => {
                "not disclosed by the browser (fallback adapter)".into()
            }
            (true, _) => "not disclosed by the browser".into(),
        }
    }

    /// Every method of the registry, in the panel's order: `[{ name, label, description,
    /// variant, roughFloor }]`, `variant` being `{ family, familyLabel, label }` or null,
    /// `roughFloor` whether it draws a rough floor as such (the others show a mirror).
    pub fn methods() -> js_sys::Array {
        Method::all()
            .map(|m| {
                let info = js_sys::Object::new();
                set_field(&info, "name", m.name());
                set_field(&info, "label", m.label());
                set_field(&info, "description", m.description());
                let variant = m.variant().map_or(JsValue::NULL, |v| {
                    let variant = js_sys::Object::new();
                    set_field(&variant, "family", v.family);
                    set_field(&variant, "familyLabel", v.family_label);
                    set_field(&variant, "label", v.label);
                    variant.into()
                });
                set_field(&info, "variant", variant);
                set_field(&info, "roughFloor", m.draws_rough_floor());
                JsValue::from(info)
            })
            .collect()
    }

    /// The paper's two views, the cameras the benchmark measures: `[{ key, eye, lookAt }]`.
    #[wasm_bindgen(js_name = paperViews)]
    pub fn paper_views() -> js_sys::Array {
        crate::scene::PAPER_VIEWS
            .iter()
            .map(|(key, eye, look_at)| {
                let view = js_sys::Object::new();
                set_field(&view, "key", *key);
                set_field(&view, "eye", vec_to_js(*eye));
                set_field(&view, "lookAt", vec_to_js(*look_at));
                JsValue::from(view)
            })
            .collect()
    }

    pub fn method(&self) -> String {
        self.renderer.method().name().into()
    }

    /// Takes effect on the next frame; an unknown name, or a method that declines the scene
    /// (see `declinedMethods`), throws and changes nothing.
    #[wasm_bindgen(js_name = setMethod)]
    pub fn set_method(&mut self, name: &str) -> Result<(), JsValue> {
        let method: Method = name.parse().map_err(js_error)?;
        if let Some(why) = method.declines(self.renderer.scene()) {
            return Err(js_error(format!("{method} cannot draw this scene: {why}")));
        }
        self.renderer.set_method(method);
        Ok(())
    }

    /// The methods that cannot draw the current scene, each with why: `{ name: reason }`
    /// (empty for the built-in room, where every method draws).
    #[wasm_bindgen(js_name = declinedMethods)]
    pub fn declined_methods(&self) -> js_sys::Object {
        let declined = js_sys::Object::new();
        for method in Method::all() {
            if let Some(why) = method.declines(self.renderer.scene()) {
                set_field(&declined, method.name(), why);
            }
        }
        declined
    }

    /// After a new scene: a method that declines it gives way to `geometric`, and the note
    /// says so.
    fn keep_a_method_that_draws(&mut self, notes: &mut Vec<String>) {
        let method = self.renderer.method();
        if let Some(why) = method.declines(self.renderer.scene()) {
            self.renderer.set_method(Method::GEOMETRIC);
            notes.push(format!(
                "{method} cannot draw this scene ({why}): {} draws it",
                Method::GEOMETRIC
            ));
        }
    }

    /// Moves the camera: `eye` and `lookAt` are `[x, y, z]` in the scene's units (y up);
    /// `fovYDeg`, the vertical field of view, stays as it is when left out. A non-finite
    /// number, a look-at point equal to the eye or a vertical view throws, naming the
    /// argument, and keeps the previous camera.
    #[wasm_bindgen(js_name = setCamera)]
    pub fn set_camera(
        &mut self,
        eye: JsValue,
        #[wasm_bindgen(js_name = lookAt)] look_at: JsValue,
        #[wasm_bindgen(js_name = fovYDeg)] fov_y_deg: Option<f64>,
    ) -> Result<(), JsValue> {
        let mut camera = self.renderer.scene().camera;
        camera.eye = vec3_arg(&eye, "eye")?;
        camera.look_at = vec3_arg(&look_at, "lookAt")?;
        if let Some(fov) = fov_y_deg {
            camera.fov_y_deg = fov as f32;
        }
        // The scene's rules decide, as for `setScene`, the URL and the CLI.
        self.renderer.set_camera(camera).map_err(in_api_names)
    }

    /// The camera: `{ eye: [x, y, z], lookAt: [x, y, z], fovYDeg, near, far }`.
    pub fn camera(&self) -> js_sys::Object {
        let camera = self.renderer.scene().camera;
        let out = js_sys::Object::new();
        set_field(&out, "eye", vec_to_js(camera.eye.to_array()));
        set_field(&out, "lookAt", vec_to_js(camera.look_at.to_array()));
        set_field(&out, "fovYDeg", camera.fov_y_deg as f64);
        set_field(&out, "near", camera.near as f64);
        set_field(&out, "far", camera.far as f64);
        out
    }

    /// The fraction of the mirrored light the floor shows, in [0, 1].
    pub fn reflectivity(&self) -> f64 {
        self.renderer.scene().floor.reflectivity as f64
    }

    /// Sets the floor's reflectivity; outside [0, 1] (or not a number) throws and changes
    /// nothing.
    #[wasm_bindgen(js_name = setReflectivity)]
    pub fn set_reflectivity(&mut self, reflectivity: f64) -> Result<(), JsValue> {
        self.change_scene(|scene| scene.floor.reflectivity = reflectivity as f32)
    }

    /// The floor's GGX roughness in [0, 1]: 0 is a mirror.
    pub fn roughness(&self) -> f64 {
        self.renderer.scene().floor.roughness as f64
    }

    /// Sets the floor's roughness; outside [0, 1] (or not a number) throws and changes
    /// nothing. Only uniforms change: a dragged slider rebuilds no meshes.
    #[wasm_bindgen(js_name = setRoughness)]
    pub fn set_roughness(&mut self, roughness: f64) -> Result<(), JsValue> {
        self.change_scene(|scene| scene.floor.roughness = roughness as f32)
    }

    /// Schlick's reflectance at normal incidence, or `null` when the floor reflects its
    /// constant reflectivity at every angle.
    #[wasm_bindgen(js_name = fresnelF0)]
    pub fn fresnel_f0(&self) -> Option<f64> {
        self.renderer.scene().floor.fresnel_f0.map(f64::from)
    }

    /// Turns Schlick's Fresnel on with this reflectance at normal incidence (0.04 for polished
    /// stone), or off with `null`; a value outside [0, 1] throws and changes nothing.
    #[wasm_bindgen(js_name = setFresnelF0)]
    pub fn set_fresnel_f0(&mut self, f0: Option<f64>) -> Result<(), JsValue> {
        self.change_scene(|scene| scene.floor.fresnel_f0 = f0.map(|f0| f0 as f32))
    }

    /// The scene's `vertex_budget`: about how many vertices its meshes have.
    #[wasm_bindgen(js_name = vertexBudget)]
    pub fn vertex_budget(&self) -> u32 {
        self.renderer.scene().vertex_budget
    }

    /// Regenerates the meshes for about `budget` vertices (the pillars' tessellation grows);
    /// a budget that is not a whole number in [1, 4,000,000] throws and changes nothing.
    #[wasm_bindgen(js_name = setVertexBudget)]
    pub fn set_vertex_budget(&mut self, budget: f64) -> Result<(), JsValue> {
        // A JavaScript number becomes a count here; the scene's rules decide the rest.
        if !(budget.is_finite() && budget >= 0.0 && budget.fract() == 0.0) {
            return Err(js_error(format!(
                "vertexBudget is {budget}, not a whole number of vertices"
            )));
        }
        if self.renderer.scene().imported.is_some() {
            return Err(js_error(
                "vertexBudget: a glTF scene's vertices are its own (the budget tessellates the built-in room)",
            ));
        }
        self.change_scene(|scene| scene.vertex_budget = budget.min(f64::from(u32::MAX)) as u32)
    }

    /// The vertices of the scene's meshes, drawn once per view.
    #[wasm_bindgen(js_name = vertexCount)]
    pub fn vertex_count(&self) -> f64 {
        self.renderer.vertex_count() as f64
    }

    /// The whole scene as JSON (the format `setScene` takes; see `render --dump-scene`).
    #[wasm_bindgen(js_name = sceneJson)]
    pub fn scene_json(&self) -> String {
        self.renderer.scene().to_json_pretty()
    }

    /// Replaces the scene by a JSON description; an error names the field at fault (e.g.
    /// `floor.reflectivity is 3, outside [0, 1]`) and keeps the previous scene.
    #[wasm_bindgen(js_name = setScene)]
    pub fn set_scene(&mut self, json: &str) -> Result<(), JsValue> {
        let scene = Scene::from_json(json).map_err(js_error)?;
        self.renderer.set_scene(scene).map_err(js_error)?;
        // A scene description's floor may face any way: the method gives way as for a file.
        self.keep_a_method_that_draws(&mut Vec::new());
        Ok(())
    }

    /// Replaces the scene by a user's glTF 2.0 file, a .glb (or a .gltf whose buffers are in
    /// it): its screen, mirror, light and camera, found as src/scene_import.rs says. Returns
    /// what was found, `{ screens, mirrors, vertices, notes }` (names, the vertex count, what
    /// was left out); an error names the part at fault and keeps the previous scene.
    /// `settings`, the JSON of a scene (`sceneJson`), gives the camera and the floor's
    /// reflectivity, roughness and Fresnel in place of the file's: a rebuild after a lost GPU
    /// keeps what the user had set. `files`, for a .gltf, holds the files it names by their
    /// URI, `{ uri: Uint8Array }` (a missing one is refused by name).
    #[wasm_bindgen(js_name = loadSceneGltf)]
    pub fn load_scene_gltf(
        &mut self,
        bytes: &[u8],
        settings: Option<String>,
        files: Option<js_sys::Object>,
    ) -> Result<JsValue, JsValue> {
        let mut named = std::collections::HashMap::new();
        for entry in files
            .map(|f| js_sys::Object::entries(&f))
            .into_iter()
            .flatten()
        {
            let entry: js_sys::Array = entry.unchecked_into();
            let uri = entry.get(0).as_string().unwrap_or_default();
            let contents = entry.get(1);
            if !contents.is_instance_of::<js_sys::Uint8Array>() {
                return Err(js_error(format!(
                    "the file {uri:?} is not bytes (a Uint8Array)"
                )));
            }
            named.insert(
                uri,
                contents.unchecked_into::<js_sys::Uint8Array>().to_vec(),
            );
        }
        let imported = crate::scene_import::import_gltf(
            bytes,
            &named,
            &crate::scene_import::ImportOptions::default(),
        )
        .map_err(js_error)?;
        let (mut scene, notes) = imported.to_scene().map_err(js_error)?;
        if let Some(settings) = settings {
            let kept = Scene::from_json(&settings).map_err(js_error)?;
            scene.camera = kept.camera;
            scene.floor.reflectivity = kept.floor.reflectivity;
            scene.floor.roughness = kept.floor.roughness;
            scene.floor.fresnel_f0 = kept.floor.fresnel_f0;
        }
        let names = |names: Vec<&str>| {
            names
                .into_iter()
                .map(JsValue::from)
                .collect::<js_sys::Array>()
        };
        // What is drawn: the first of each (one screen and one mirror for now; the notes say so).
        let summary = js_sys::Object::new();
        set_field(
            &summary,
            "screens",
            names(
                imported
                    .screens
                    .iter()
                    .take(1)
                    .map(|s| s.name.as_str())
                    .collect(),
            ),
        );
        set_field(
            &summary,
            "mirrors",
            names(
                imported
                    .mirrors
                    .iter()
                    .take(1)
                    .map(|m| m.name.as_str())
                    .collect(),
            ),
        );
        self.renderer.set_scene(scene).map_err(js_error)?;
        let mut notes = notes;
        self.keep_a_method_that_draws(&mut notes);
        set_field(&summary, "vertices", self.renderer.vertex_count() as f64);
        set_field(
            &summary,
            "notes",
            names(notes.iter().map(String::as_str).collect()),
        );
        Ok(summary.into())
    }

    /// Feeds the screen from another `<video>` element (its next frame is uploaded).
    #[wasm_bindgen(js_name = setVideo)]
    pub fn set_video(&mut self, video: HtmlVideoElement) {
        self.frames = FrameWatcher::new(&video);
        self.pixel_access = PixelAccess::new(&video);
        self.video = video;
        self.video_error = None;
    }

    /// The `<video>` element that feeds the screen.
    pub fn video(&self) -> HtmlVideoElement {
        self.video.clone()
    }

    /// Sets the drawing buffer's size in device pixels, clamped to [1, the adapter's limit].
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = clamp_size(&self.gpu.device, width, height);
        // The element even when the surface has this size already: code outside may have
        // changed its width or height (see `frame`).
        if (self.canvas.width(), self.canvas.height()) != (width, height) {
            self.canvas.set_width(width);
            self.canvas.set_height(height);
        }
        if (width, height) != (self.config.width, self.config.height) {
            self.config.width = width;
            self.config.height = height;
            self.gpu.surface.configure(&self.gpu.device, &self.config);
        }
    }

    /// The largest drawing buffer side the adapter allows.
    #[wasm_bindgen(js_name = maxSize)]
    pub fn max_size(&self) -> u32 {
        self.gpu.device.limits().max_texture_dimension_2d
    }

    /// Video frames uploaded so far: one per new frame the video presents.
    pub fn uploads(&self) -> f64 {
        self.renderer.video().uploads() as f64
    }

    /// Frames the current video element has presented since it was set (0 where the browser
    /// lacks `requestVideoFrameCallback`).
    #[wasm_bindgen(js_name = videoFramesPresented)]
    pub fn video_frames_presented(&self) -> u32 {
        self.frames.presented.get()
    }

    /// The last reason a video frame could not be used, if any.
    #[wasm_bindgen(js_name = videoError)]
    pub fn video_error(&self) -> Option<String> {
        self.video_error.clone()
    }

    /// The four reflection points of the screen's corners (top-left, top-right,
    /// bottom-right, bottom-left) in drawing-buffer pixels, `[[x, y], ...]` (x right, y down),
    /// unclipped; `null` when nothing is reflected.
    #[wasm_bindgen(js_name = reflectionCornersPx)]
    pub fn reflection_corners_px(&self) -> Option<js_sys::Array> {
        self.renderer
            .scene()
            .reflection_corners_px(self.size())
            .map(|corners| points_to_js(&corners))
    }

    /// The screen's four corners in drawing-buffer pixels, as `reflectionCornersPx`; `null`
    /// when one is behind the eye.
    #[wasm_bindgen(js_name = screenCornersPx)]
    pub fn screen_corners_px(&self) -> Option<js_sys::Array> {
        let scene = self.renderer.scene();
        let size = self.size();
        let px: Option<Vec<Vec2>> = scene
            .screen
            .corners
            .iter()
            .map(|&c| scene.camera.project_to_pixels(c, size))
            .collect();
        px.map(|corners| points_to_js(&corners))
    }

    /// A snapshot, as a plain object: `{ backend, adapter, method, width, height,
    /// vertexCount, vertexBudget, reflectivity, roughness, fresnelF0, framesDrawn, uploads,
    /// prefilters, videoFramesPresented, videoError, wasmMemoryBytes }` (`fresnelF0` and
    /// `videoError` are `null` when there is none; `prefilters` counts the video frames
    /// prefiltered for a rough floor;
    /// `wasmMemoryBytes` is the module's linear memory, which only grows: a leak shows there).
    pub fn stats(&self) -> js_sys::Object {
        let out = js_sys::Object::new();
        set_field(&out, "backend", self.backend());
        set_field(&out, "adapter", self.adapter_name());
        set_field(&out, "method", self.method());
        set_field(&out, "width", self.config.width);
        set_field(&out, "height", self.config.height);
        set_field(&out, "vertexCount", self.vertex_count());
        set_field(&out, "vertexBudget", self.vertex_budget());
        set_field(&out, "reflectivity", self.reflectivity());
        set_field(&out, "roughness", self.roughness());
        set_field(
            &out,
            "fresnelF0",
            self.fresnel_f0().map_or(JsValue::NULL, JsValue::from),
        );
        set_field(&out, "framesDrawn", self.frames_drawn as f64);
        set_field(&out, "uploads", self.uploads());
        set_field(&out, "prefilters", self.renderer.prefilters() as f64);
        set_field(&out, "videoFramesPresented", self.video_frames_presented());
        set_field(
            &out,
            "wasmMemoryBytes",
            (core::arch::wasm32::memory_size::<0>() * 65536) as f64,
        );
        set_field(
            &out,
            "videoError",
            self.video_error
                .as_deref()
                .map_or(JsValue::NULL, JsValue::from),
        );
        out
    }

    /// Uploads the video's new frame if it has one, draws, presents. Call once per
    /// animation frame. Throws when the GPU reported an error or the device was lost.
    pub fn frame(&mut self) -> Result<(), JsValue> {
        // Until the browser's `webglcontextlost` event stops the loop, draw nothing: what the
        // lost context reports is the loss, not a fault (`BrowserGpu::context_lost`).
        if self.gpu.context_lost() {
            return Ok(());
        }
        if let Some(reason) = self.device_lost.lock().ok().and_then(|l| l.clone()) {
            return Err(failure(
                ErrorKind::Context,
                format!("the GPU device was lost: {reason}"),
            ));
        }
        if let Some(error) = self.device_error.lock().ok().and_then(|mut e| e.take()) {
            return Err(failure(ErrorKind::Gpu, format!("GPU error: {error}")));
        }
        // Code outside may set the canvas element's width or height (0 included): the
        // surface follows, clamped. Otherwise WebGPU gives a texture of the element's size
        // (none at 0x0: drawing stopped) and WebGL2 stretches the picture.
        let element = (self.canvas.width(), self.canvas.height());
        if element != (self.config.width, self.config.height) {
            self.resize(element.0, element.1);
        }
        self.upload_new_video_frame();
        let texture = match self.gpu.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.gpu.surface.configure(&self.gpu.device, &self.config);
                return Ok(());
            }
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(())
            }
            wgpu::CurrentSurfaceTexture::Validation => {
                return Err(failure(
                    ErrorKind::Gpu,
                    "the canvas surface reported a validation error",
                ))
            }
        };
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..Default::default()
        });
        self.renderer
            .render(&view, (self.config.width, self.config.height));
        self.gpu.queue.present(texture);
        self.frames_drawn += 1;
        Ok(())
    }

    /// Frees the GPU resources and stops watching the video. The object is unusable
    /// afterwards; `App.create` on the same or another canvas starts again.
    pub fn destroy(self) {
        let App { renderer, gpu, .. } = self;
        drop(renderer);
        gpu.device.destroy();
    }

    fn size(&self) -> Vec2 {
        Vec2::new(self.config.width as f32, self.config.height as f32)
    }

    fn upload_new_video_frame(&mut self) {
        if !self.frames.has_new_frame() {
            return;
        }
        let (device, queue) = (self.gpu.device.clone(), self.gpu.queue.clone());
        match self.renderer.video_mut().upload_video_element_with(
            &device,
            &queue,
            &mut self.pixel_access,
        ) {
            Ok(()) => {
                self.video_error = None;
                self.frames.uploaded();
            }
            // Not a fault: the first frame has not arrived; try again next frame.
            Err(VideoError::NotReady(_)) => {}
            Err(error) => {
                self.video_error = Some(error.to_string());
                self.frames.uploaded();
            }
        }
    }
}

fn clamp_size(device: &wgpu::Device, width: u32, height: u32) -> (u32, u32) {
    let max = device.limits().max_texture_dimension_2d;
    (width.clamp(1, max), height.clamp(1, max))
}
