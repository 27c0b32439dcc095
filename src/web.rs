//! Browser glue (wasm32 only): the canvas surface, the `<video>` element's frames, and the
//! JS-facing `App`. The renderer itself knows nothing of the browser.

use std::cell::{Cell, RefCell};
use std::rc::Rc;
use std::sync::{Arc, Mutex};

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlVideoElement};

use crate::render::VideoError;
use crate::{Method, Renderer, Scene};

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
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
    fn candidates(choice: Option<&str>) -> Result<&'static [Backend], String> {
        match choice.map(str::to_ascii_lowercase).as_deref() {
            None | Some("") | Some("auto") => Ok(&[Backend::WebGpu, Backend::WebGl2]),
            Some("webgpu") => Ok(&[Backend::WebGpu]),
            Some("webgl2") => Ok(&[Backend::WebGl2]),
            Some(other) => Err(format!(
                "unknown backend {other:?}: expected \"webgpu\", \"webgl2\" or nothing"
            )),
        }
    }
}

/// A device on a canvas: what the renderer needs, plus the surface to present to.
pub struct BrowserGpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub surface: wgpu::Surface<'static>,
    pub adapter: wgpu::Adapter,
    pub backend: Backend,
}

/// Gets a device for `canvas`: WebGPU where the browser gives an adapter, else WebGL2
/// (`choice` narrows this to one). A canvas takes one kind of context for life, so WebGPU's
/// adapter is asked for before the canvas is touched.
pub async fn connect(
    canvas: &HtmlCanvasElement,
    choice: Option<&str>,
) -> Result<BrowserGpu, String> {
    let mut failures = Vec::new();
    for &backend in Backend::candidates(choice)? {
        match connect_with(canvas, backend).await {
            Ok(gpu) => return Ok(gpu),
            Err(reason) => failures.push(format!("{}: {reason}", backend.name())),
        }
    }
    Err(format!(
        "no GPU backend is available ({})",
        failures.join("; ")
    ))
}

async fn connect_with(canvas: &HtmlCanvasElement, backend: Backend) -> Result<BrowserGpu, String> {
    let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle();
    descriptor.backends = match backend {
        Backend::WebGpu => wgpu::Backends::BROWSER_WEBGPU,
        Backend::WebGl2 => wgpu::Backends::GL,
    };
    let instance = wgpu::Instance::new(descriptor);
    let (adapter, surface) = match backend {
        Backend::WebGpu => {
            let adapter = instance
                .request_adapter(&wgpu::RequestAdapterOptions::default())
                .await
                .map_err(|e| format!("no adapter ({e})"))?;
            let surface = instance
                .create_surface(wgpu::SurfaceTarget::Canvas(canvas.clone()))
                .map_err(|e| e.to_string())?;
            (adapter, surface)
        }
        Backend::WebGl2 => {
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
            (adapter, surface)
        }
    };
    let (device, queue) = adapter
        .request_device(&wgpu::DeviceDescriptor {
            label: Some(backend.name()),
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
    })
}

/// Yields to the browser's event loop once (a zero-delay timer), so GPU callbacks can run.
pub(crate) async fn yield_to_event_loop() {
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

/// Whether the browser lets a texture read this video's pixels: same origin, a blob, data
/// or stream source, or a CORS request (a refused CORS request fails the load instead).
pub(crate) fn may_read_pixels(video: &HtmlVideoElement) -> bool {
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
#[wasm_bindgen]
pub struct App {
    renderer: Renderer,
    gpu: BrowserGpu,
    config: wgpu::SurfaceConfiguration,
    view_format: wgpu::TextureFormat,
    canvas: HtmlCanvasElement,
    video: HtmlVideoElement,
    frames: FrameWatcher,
    video_error: Option<String>,
    device_error: Arc<Mutex<Option<String>>>,
}

fn js_error(message: impl std::fmt::Display) -> JsError {
    JsError::new(&message.to_string())
}

#[wasm_bindgen]
impl App {
    /// Starts on `canvas` with `backend` ("webgpu", "webgl2", or nothing for the best one).
    pub async fn create(
        canvas: HtmlCanvasElement,
        video: HtmlVideoElement,
        backend: Option<String>,
    ) -> Result<App, JsError> {
        let gpu = connect(&canvas, backend.as_deref())
            .await
            .map_err(js_error)?;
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
        let (width, height) = clamp_size(&gpu.device, canvas.width(), canvas.height());
        let capabilities = gpu.surface.get_capabilities(&gpu.adapter);
        let format = capabilities
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or(capabilities.formats.first().copied())
            .ok_or_else(|| js_error("the canvas offers no texture format"))?;
        let view_format = format.add_srgb_suffix();
        let mut config = gpu
            .surface
            .get_default_config(&gpu.adapter, width, height)
            .ok_or_else(|| js_error("the canvas cannot be configured for this adapter"))?;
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
            .map_err(js_error)?;
        Ok(App {
            renderer,
            frames: FrameWatcher::new(&video),
            gpu,
            config,
            view_format,
            canvas,
            video,
            video_error: None,
            device_error,
        })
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

    /// Every method's name, in the panel's order.
    pub fn methods() -> Vec<String> {
        Method::ALL.iter().map(|m| m.name().to_owned()).collect()
    }

    pub fn method(&self) -> String {
        self.renderer.method().name().into()
    }

    /// Takes effect on the next frame; an unknown name throws and changes nothing.
    #[wasm_bindgen(js_name = setMethod)]
    pub fn set_method(&mut self, name: &str) -> Result<(), JsError> {
        self.renderer.set_method(name.parse().map_err(js_error)?);
        Ok(())
    }

    /// Sets the drawing buffer's size in device pixels, clamped to [1, the adapter's limit].
    pub fn resize(&mut self, width: u32, height: u32) {
        let (width, height) = clamp_size(&self.gpu.device, width, height);
        if (width, height) != (self.config.width, self.config.height) {
            self.config.width = width;
            self.config.height = height;
            self.canvas.set_width(width);
            self.canvas.set_height(height);
            self.gpu.surface.configure(&self.gpu.device, &self.config);
        }
    }

    /// Video frames uploaded so far: one per new frame the video presents.
    pub fn uploads(&self) -> f64 {
        self.renderer.video().uploads() as f64
    }

    /// Frames the video element has presented since the app started (0 where the browser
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

    /// Uploads the video's new frame if it has one, draws, presents. Call once per
    /// animation frame.
    pub fn frame(&mut self) -> Result<(), JsError> {
        if let Some(error) = self.device_error.lock().ok().and_then(|mut e| e.take()) {
            return Err(js_error(format!("GPU error: {error}")));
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
                return Err(js_error("the canvas surface reported a validation error"))
            }
        };
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(self.view_format),
            ..Default::default()
        });
        self.renderer
            .render(&view, (self.config.width, self.config.height));
        self.gpu.queue.present(texture);
        Ok(())
    }

    fn upload_new_video_frame(&mut self) {
        if !self.frames.has_new_frame() {
            return;
        }
        let (device, queue) = (self.gpu.device.clone(), self.gpu.queue.clone());
        match self
            .renderer
            .video_mut()
            .upload_video_element(&device, &queue, &self.video)
        {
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
