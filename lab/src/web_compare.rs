//! The comparison with three.js (www/compare.html): what the page needs from our side to draw
//! the same scene in both engines and to time ours the way the in-page benchmark does.
//!
//! - [`compare_scene`] gives the default scene at a vertex budget and one of the paper's views
//!   as the meshes our renderer draws (positions, normals, colours, indices, one range per
//!   object), so three.js builds its geometry from the very same vertices rather than from a
//!   re-implementation of our tessellation.
//! - [`test_pattern`] is the video frame both engines show.
//! - [`CompareRenderer`] is our renderer on its own canvas and device, timed as
//!   `web_bench` times: frames submitted back to back, a batch forced to finish by one
//!   readback, and the cost of an empty readback measured so the page can subtract it.

use std::cell::RefCell;
use std::rc::Rc;

use glam::Vec2;
use wasm_bindgen::prelude::*;
use wasm_bindgen_futures::future_to_promise;

use crate::bench::PATTERN;
use crate::test_pattern;
use video_reflection::geometry::Camera;
use video_reflection::render::{create_target, read_texture_rgba};
use video_reflection::scene::{PAPER_VERTEX_COUNT, PAPER_VIEWS};
use video_reflection::web::{now_ms, set_field, yield_to_event_loop, Browser, BrowserGpu};

use crate::web_bench::connect_offscreen;
use video_reflection::{Method, Renderer, Scene};

/// The format web_bench draws into: an sRGB target, so blending happens on linear values.
const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The largest side the page may ask for: far above the paper's sizes, and below every
/// adapter's `max_texture_dimension_2d` (8192 on SwiftShader).
const MAX_SIDE: u32 = 4096;
/// The most frames one batch may hold: a batch is a few frames between two readbacks.
const MAX_BATCH: u32 = 1000;

fn js_error(message: impl std::fmt::Display) -> JsError {
    JsError::new(&message.to_string())
}

fn js_value_error(message: impl std::fmt::Display) -> JsValue {
    JsValue::from(js_sys::Error::new(&message.to_string()))
}

fn triple(v: glam::Vec3) -> js_sys::Array {
    v.to_array().iter().map(|&c| JsValue::from(c)).collect()
}

/// The default scene at `vertex_budget` vertices seen from the paper's view `view` ("a" or
/// "b"): the scene the comparison draws in both engines.
fn cell_scene(vertex_budget: u32, view: &str) -> Result<Scene, String> {
    let (_, eye, look_at) = PAPER_VIEWS
        .iter()
        .find(|(key, _, _)| *key == view)
        .ok_or_else(|| {
            let keys: Vec<&str> = PAPER_VIEWS.iter().map(|v| v.0).collect();
            format!("unknown view {view:?}: expected one of {}", keys.join(", "))
        })?;
    let base = Scene::default();
    let scene = Scene {
        vertex_budget,
        camera: Camera {
            eye: (*eye).into(),
            look_at: (*look_at).into(),
            ..base.camera
        },
        ..base
    };
    scene.validate().map_err(|e| e.to_string())?;
    Ok(scene)
}

fn check_size(width: u32, height: u32) -> Result<(), String> {
    if (1..=MAX_SIDE).contains(&width) && (1..=MAX_SIDE).contains(&height) {
        Ok(())
    } else {
        Err(format!(
            "size {width}x{height}: each side must be within 1..={MAX_SIDE}"
        ))
    }
}

/// The scene of one comparison cell, for three.js: `{ sceneJson, vertexCount, camera, light,
/// floor, screen, background, solids: { positions, normals, colors, indices, objects } }`.
/// `positions`, `normals` and `colors` are `Float32Array`s (3 per vertex, colours linear),
/// `indices` a `Uint32Array`; `objects` lists each wall, bench and pillar as `{ kind,
/// firstVertex, vertexCount, firstIndex, indexCount }`, its indices into the whole arrays.
/// `floor` is `{ corners, color, reflectivity, normal }`, `screen` its four corners
/// (top-left, top-right, bottom-right, bottom-left). An unknown view or a budget out of range
/// is an error naming it.
#[wasm_bindgen(js_name = compareScene)]
pub fn compare_scene(vertex_budget: u32, view: &str) -> Result<JsValue, JsError> {
    let scene = cell_scene(vertex_budget, view).map_err(js_error)?;
    let meshes = scene.meshes();
    let out = js_sys::Object::new();
    set_field(&out, "sceneJson", scene.to_json_pretty());
    set_field(&out, "vertexCount", meshes.vertex_count() as f64);

    let camera = js_sys::Object::new();
    set_field(&camera, "eye", triple(scene.camera.eye));
    set_field(&camera, "lookAt", triple(scene.camera.look_at));
    set_field(&camera, "fovYDeg", scene.camera.fov_y_deg);
    set_field(&camera, "near", scene.camera.near);
    set_field(&camera, "far", scene.camera.far);
    set_field(&camera, "rollDeg", scene.camera.roll_deg);
    set_field(&out, "camera", camera);

    // The shaders light with the unit vector; the scene stores any length.
    let light = js_sys::Object::new();
    let towards = scene.light.direction.normalize_or(glam::Vec3::Y);
    set_field(&light, "direction", triple(towards));
    set_field(&light, "ambient", scene.light.ambient);
    set_field(&out, "light", light);

    let floor = js_sys::Object::new();
    // The peer draws the built-in room, whose one mirror is the floor.
    let corners: js_sys::Array = meshes.mirrors[0].iter().map(|&c| triple(c)).collect();
    set_field(&floor, "corners", corners);
    set_field(
        &floor,
        "normal",
        triple(scene.floor.normal.normalize_or_zero()),
    );
    set_field(&floor, "color", triple(scene.floor.color));
    set_field(&floor, "reflectivity", scene.floor.reflectivity);
    set_field(&out, "floor", floor);

    // The peer draws the built-in room, whose one screen is the first.
    let screen: js_sys::Array = meshes.screens[0].iter().map(|&c| triple(c)).collect();
    set_field(&out, "screen", screen);
    set_field(
        &out,
        "background",
        triple(video_reflection::scene::BACKGROUND),
    );

    let solids = &meshes.solids;
    let flat = |pick: fn(&video_reflection::scene::MeshVertex) -> [f32; 3]| {
        let values: Vec<f32> = solids.vertices.iter().flat_map(pick).collect();
        js_sys::Float32Array::from(values.as_slice())
    };
    let arrays = js_sys::Object::new();
    set_field(&arrays, "positions", flat(|v| v.position));
    set_field(&arrays, "normals", flat(|v| v.normal));
    set_field(&arrays, "colors", flat(|v| v.color));
    set_field(
        &arrays,
        "indices",
        js_sys::Uint32Array::from(solids.indices.as_slice()),
    );
    // The objects are in the order `Scene::meshes` pushes them: walls, benches, pillars; each
    // object's vertices follow the previous one's.
    let kinds = std::iter::repeat_n("wall", 3)
        .chain(std::iter::repeat_n("bench", scene.benches.len()))
        .chain(std::iter::repeat_n("pillar", scene.pillars.len()));
    let mut first_vertex = 0u32;
    let objects: js_sys::Array = meshes
        .objects
        .iter()
        .zip(kinds)
        .map(|(object, kind)| {
            let entry = js_sys::Object::new();
            set_field(&entry, "kind", kind);
            set_field(&entry, "firstVertex", first_vertex);
            set_field(&entry, "vertexCount", object.vertex_count);
            set_field(&entry, "firstIndex", object.indices.start);
            set_field(
                &entry,
                "indexCount",
                object.indices.end - object.indices.start,
            );
            first_vertex += object.vertex_count;
            JsValue::from(entry)
        })
        .collect();
    set_field(&arrays, "objects", objects);
    set_field(&out, "solids", arrays);
    Ok(out.into())
}

/// Where the screen's corners and their reflections in the floor land in a `width` x
/// `height` image of the cell (x right, y down, pixels): `{ screen, reflection }`, each four
/// `[x, y]` or `null` where a corner is behind the eye or there is no reflection. The
/// comparison's masks (and the test's) are these polygons.
#[wasm_bindgen(js_name = compareCornersPx)]
pub fn compare_corners_px(
    vertex_budget: u32,
    view: &str,
    width: u32,
    height: u32,
) -> Result<JsValue, JsError> {
    check_size(width, height).map_err(js_error)?;
    let scene = cell_scene(vertex_budget, view).map_err(js_error)?;
    let size = Vec2::new(width as f32, height as f32);
    let polygon = |points: Option<[Vec2; 4]>| -> JsValue {
        points.map_or(JsValue::NULL, |points| {
            points
                .iter()
                .map(|p| JsValue::from(js_sys::Array::of2(&p.x.into(), &p.y.into())))
                .collect::<js_sys::Array>()
                .into()
        })
    };
    let screen = scene
        .screen
        .corners
        .map(|c| scene.camera.project_to_pixels(c, size));
    let screen = match screen {
        [Some(a), Some(b), Some(c), Some(d)] => Some([a, b, c, d]),
        _ => None,
    };
    let out = js_sys::Object::new();
    set_field(&out, "screen", polygon(screen));
    set_field(
        &out,
        "reflection",
        polygon(scene.reflection_corners_px(size)),
    );
    Ok(out.into())
}

/// The video frame both engines show: `{ width, height, rgba }`, sRGB RGBA8, top row first
/// (frame 0 of the lab's test pattern, as the in-page benchmark uploads it).
#[wasm_bindgen(js_name = testPattern)]
pub fn test_pattern() -> JsValue {
    let out = js_sys::Object::new();
    set_field(&out, "width", PATTERN.0);
    set_field(&out, "height", PATTERN.1);
    let rgba = test_pattern::frame_rgba(0, PATTERN.0, PATTERN.1);
    set_field(&out, "rgba", js_sys::Uint8Array::from(rgba.as_slice()));
    out.into()
}

/// The paper's views' keys, and the budget of the paper's model.
#[wasm_bindgen(js_name = compareDefaults)]
pub fn compare_defaults() -> JsValue {
    let out = js_sys::Object::new();
    let views: js_sys::Array = PAPER_VIEWS.iter().map(|v| JsValue::from(v.0)).collect();
    set_field(&out, "views", views);
    set_field(&out, "paperVertexCount", PAPER_VERTEX_COUNT);
    let methods: js_sys::Array = Method::names().into_iter().map(JsValue::from).collect();
    set_field(&out, "methods", methods);
    out.into()
}

struct Inner {
    gpu: BrowserGpu,
    renderer: Renderer,
    /// Drawn into while timing: RENDER_ATTACHMENT only, as web_bench's target.
    target: wgpu::Texture,
    /// Copied from for `readImage`.
    image_target: wgpu::Texture,
    size: (u32, u32),
    /// What a finish reads: one texel, never drawn to, so a readback waits only for the
    /// work before it.
    probe: wgpu::Texture,
    pattern: Vec<u8>,
    /// Set while a promise of this renderer is pending: two at once would interleave their
    /// frames and readbacks and time nothing meaningful.
    busy: bool,
}

/// Our renderer on a canvas of its own (a device of its own), for the comparison page.
/// Create with `await CompareRenderer.create(backend)`; then `setCell`, `setMethod`, and the
/// promises `batch(frames)`, `emptyFinishMs()`, `readImage()`, one at a time.
#[wasm_bindgen]
pub struct CompareRenderer {
    inner: Rc<RefCell<Inner>>,
}

/// Marks the renderer busy for the life of the guard.
struct Busy(Rc<RefCell<Inner>>);

impl Busy {
    fn take(inner: &Rc<RefCell<Inner>>) -> Result<Self, JsValue> {
        let mut state = inner
            .try_borrow_mut()
            .map_err(|_| js_value_error("CompareRenderer is in use"))?;
        if state.busy {
            return Err(js_value_error(
                "CompareRenderer: await the previous batch, emptyFinishMs or readImage first",
            ));
        }
        state.busy = true;
        drop(state);
        Ok(Self(Rc::clone(inner)))
    }
}

impl Drop for Busy {
    fn drop(&mut self) {
        self.0.borrow_mut().busy = false;
    }
}

impl Inner {
    /// One frame as every frame is timed: the test pattern uploaded, then the current method
    /// drawn into `target`.
    fn draw_frame(&mut self, target: &wgpu::TextureView) -> Result<(), JsValue> {
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        self.renderer
            .video_mut()
            .upload_rgba(device, queue, PATTERN.0, PATTERN.1, &self.pattern)
            .map_err(js_value_error)?;
        self.renderer.render(target, self.size);
        Ok(())
    }

    fn finish_parts(&self) -> (wgpu::Device, wgpu::Queue, wgpu::Texture) {
        (
            self.gpu.device.clone(),
            self.gpu.queue.clone(),
            self.probe.clone(),
        )
    }
}

async fn finish(parts: &(wgpu::Device, wgpu::Queue, wgpu::Texture)) -> Result<(), JsValue> {
    read_texture_rgba(&parts.0, &parts.1, &parts.2, &Browser)
        .await
        .map(|_| ())
        .map_err(js_value_error)
}

fn target(
    gpu: &BrowserGpu,
    label: &str,
    size: (u32, u32),
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    create_target(&gpu.device, label, size, TARGET_FORMAT, usage)
}

#[wasm_bindgen]
impl CompareRenderer {
    /// Connects to `backend` ("webgpu", "webgl2", or none for the best available) on a
    /// canvas of its own and builds the renderer for the paper's model in view (b) at
    /// 800x600; `setCell` changes that.
    pub async fn create(backend: Option<String>) -> Result<CompareRenderer, JsError> {
        let gpu = connect_offscreen(backend.as_deref()).await?;
        let size = (800, 600);
        let scene = cell_scene(PAPER_VERTEX_COUNT, "b").map_err(js_error)?;
        let renderer =
            Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene).map_err(js_error)?;
        let inner = Inner {
            target: target(&gpu, "compare target", size, wgpu::TextureUsages::empty()),
            image_target: target(&gpu, "compare image", size, wgpu::TextureUsages::COPY_SRC),
            probe: target(
                &gpu,
                "compare finish probe",
                (1, 1),
                wgpu::TextureUsages::COPY_SRC,
            ),
            size,
            renderer,
            gpu,
            pattern: test_pattern::frame_rgba(0, PATTERN.0, PATTERN.1),
            busy: false,
        };
        Ok(Self {
            inner: Rc::new(RefCell::new(inner)),
        })
    }

    /// "WebGPU" or "WebGL2".
    pub fn backend(&self) -> String {
        self.inner.borrow().gpu.backend.name().to_owned()
    }

    /// The adapter's name.
    pub fn adapter(&self) -> String {
        self.inner.borrow().gpu.adapter.get_info().name
    }

    /// The vertices of the scene's meshes (walls, bench, pillars, floor, screen).
    #[wasm_bindgen(js_name = vertexCount)]
    pub fn vertex_count(&self) -> f64 {
        self.inner.borrow().renderer.vertex_count() as f64
    }

    /// The cell: the drawing size, the vertex budget and the view ("a" or "b"). Rebuilds the
    /// meshes only when the budget changed. On error nothing changes.
    #[wasm_bindgen(js_name = setCell)]
    pub fn set_cell(
        &self,
        width: u32,
        height: u32,
        vertex_budget: u32,
        view: &str,
    ) -> Result<(), JsError> {
        check_size(width, height).map_err(js_error)?;
        let scene = cell_scene(vertex_budget, view).map_err(js_error)?;
        let mut inner = self
            .inner
            .try_borrow_mut()
            .map_err(|_| js_error("CompareRenderer is in use"))?;
        if inner.busy {
            return Err(js_error(
                "CompareRenderer: a promise of it is still pending",
            ));
        }
        inner.renderer.set_scene(scene).map_err(js_error)?;
        if inner.size != (width, height) {
            let size = (width, height);
            let (old, old_image) = (inner.target.clone(), inner.image_target.clone());
            inner.target = target(
                &inner.gpu,
                "compare target",
                size,
                wgpu::TextureUsages::empty(),
            );
            inner.image_target = target(
                &inner.gpu,
                "compare image",
                size,
                wgpu::TextureUsages::COPY_SRC,
            );
            inner.size = size;
            // Freed at once rather than when JavaScript collects them (WebGPU).
            old.destroy();
            old_image.destroy();
        }
        Ok(())
    }

    /// The reflection method by its registry name; an unknown name lists the known ones.
    #[wasm_bindgen(js_name = setMethod)]
    pub fn set_method(&self, name: &str) -> Result<(), JsError> {
        let method: Method = name.parse().map_err(js_error)?;
        let mut inner = self
            .inner
            .try_borrow_mut()
            .map_err(|_| js_error("CompareRenderer is in use"))?;
        inner.renderer.set_method(method);
        Ok(())
    }

    /// `frames` frames back to back (each uploads the test pattern, as web_bench's do), then
    /// one readback that waits for them: resolves to the wall time in ms, readback included
    /// (subtract `emptyFinishMs`).
    pub fn batch(&self, frames: u32) -> js_sys::Promise {
        let inner = Rc::clone(&self.inner);
        future_to_promise(async move {
            if !(1..=MAX_BATCH).contains(&frames) {
                return Err(js_value_error(format!(
                    "batch: frames must be within 1..={MAX_BATCH}, not {frames}"
                )));
            }
            let busy = Busy::take(&inner)?;
            let start = now_ms();
            let parts = {
                let mut state = inner.borrow_mut();
                let view = state.target.create_view(&Default::default());
                for _ in 0..frames {
                    state.draw_frame(&view)?;
                }
                state.finish_parts()
            };
            finish(&parts).await?;
            let wall = now_ms() - start;
            drop(busy);
            // As web_bench: let the event loop run between batches, outside the timing.
            yield_to_event_loop().await;
            Ok(JsValue::from(wall))
        })
    }

    /// The median cost of a readback with nothing to wait for (8 samples), in ms.
    #[wasm_bindgen(js_name = emptyFinishMs)]
    pub fn empty_finish_ms(&self) -> js_sys::Promise {
        let inner = Rc::clone(&self.inner);
        future_to_promise(async move {
            let busy = Busy::take(&inner)?;
            let parts = inner.borrow().finish_parts();
            let mut samples = Vec::new();
            for _ in 0..8 {
                let start = now_ms();
                finish(&parts).await?;
                samples.push(now_ms() - start);
            }
            drop(busy);
            samples.sort_by(f64::total_cmp);
            Ok(JsValue::from(samples[samples.len() / 2]))
        })
    }

    /// Draws one frame of the current method and resolves to its pixels: a `Uint8Array` of
    /// sRGB RGBA8, top row first, `width * height * 4` bytes.
    #[wasm_bindgen(js_name = readImage)]
    pub fn read_image(&self) -> js_sys::Promise {
        let inner = Rc::clone(&self.inner);
        future_to_promise(async move {
            let busy = Busy::take(&inner)?;
            let (device, queue, texture) = {
                let mut state = inner.borrow_mut();
                let view = state.image_target.create_view(&Default::default());
                state.draw_frame(&view)?;
                let gpu = &state.gpu;
                (
                    gpu.device.clone(),
                    gpu.queue.clone(),
                    state.image_target.clone(),
                )
            };
            let pixels = read_texture_rgba(&device, &queue, &texture, &Browser)
                .await
                .map_err(js_value_error)?;
            drop(busy);
            Ok(js_sys::Uint8Array::from(pixels.as_slice()).into())
        })
    }
}
