//! The `<video>` element's frames: uploading one into the video texture, whether its pixels
//! may be read (CORS), and the watcher that says when a new frame is presented.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement};

use super::js_values::set_field;
use crate::render::{VideoError, VideoTexture};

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
pub(crate) struct FrameWatcher {
    video: HtmlVideoElement,
    pending: Rc<Cell<bool>>,
    presented: Rc<Cell<u32>>,
    handle: Rc<Cell<u32>>,
    callback: Rc<RefCell<Option<FrameCallback>>>,
    last_time: f64,
}

impl FrameWatcher {
    pub(crate) fn new(video: &HtmlVideoElement) -> Self {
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
    pub(crate) fn has_new_frame(&self) -> bool {
        if self.watches_frames() {
            self.pending.get()
        } else {
            self.video.current_time() != self.last_time
        }
    }

    /// How many frames the video has presented since it was watched.
    pub(crate) fn presented(&self) -> u32 {
        self.presented.get()
    }

    pub(crate) fn uploaded(&mut self) {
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
