//! The GPU connection: the backend chosen (WebGPU, else WebGL2), the canvas surface and the
//! device, and the drawing size a device allows.

use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, WebGl2RenderingContext};

use super::js_values::set_field;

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

pub(crate) fn clamp_size(device: &wgpu::Device, width: u32, height: u32) -> (u32, u32) {
    let max = device.limits().max_texture_dimension_2d;
    (width.clamp(1, max), height.clamp(1, max))
}
