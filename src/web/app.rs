//! `App`, the JS-facing API: one renderer on one canvas, its video, its scene, its settings,
//! each argument checked before anything changes.

use std::sync::{Arc, Mutex};

use glam::Vec2;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::{HtmlCanvasElement, HtmlVideoElement};

use super::errors::{failure, in_api_names, js_error, ErrorKind};
use super::gpu::{clamp_size, connect, BrowserGpu, ConnectError};
use super::js_values::{points_to_js, set_field, vec3_arg, vec_to_js};
use super::platform::now_ms;
use super::video::{FrameWatcher, PixelAccess, UploadVideoElement};
use crate::render::VideoError;
use crate::{Method, Renderer, Scene};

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

impl App {
    /// The scene changed by `change`, through the renderer's checks: on error the message
    /// names the setter's argument and the previous scene stays. A change the method shown
    /// would decline (a rough floor under several screens, for `geometric`) is refused too,
    /// saying why: the method is the user's choice, and switching it behind a slider would
    /// leave the panel showing another.
    fn change_scene(&mut self, change: impl FnOnce(&mut Scene)) -> Result<(), JsValue> {
        let mut scene = self.renderer.scene().clone();
        change(&mut scene);
        self.renderer.method().draws(&scene).map_err(js_error)?;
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
        method.draws(self.renderer.scene()).map_err(js_error)?;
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

    /// After a new scene: a method that declines it gives way to `geometric`, else to the
    /// first in the panel's order that draws it (on a rough floor, the first that draws it
    /// rough), else to `none` (a scene without a mirror), and the note says so.
    fn keep_a_method_that_draws(&mut self, notes: &mut Vec<String>) {
        let method = self.renderer.method();
        let scene = self.renderer.scene();
        if let Some(why) = method.declines(scene) {
            let rough = !scene.floor.is_mirror();
            let others = Method::all().filter(|&m| m != Method::NONE);
            let (drawing_rough, the_rest): (Vec<_>, Vec<_>) =
                others.partition(|m| !rough || m.draws_rough_floor());
            let instead = std::iter::once(Method::GEOMETRIC)
                .chain(drawing_rough)
                .chain(the_rest)
                .find(|m| m.declines(scene).is_none())
                .unwrap_or(Method::NONE);
            self.renderer.set_method(instead);
            notes.push(format!(
                "{method} cannot draw this scene ({why}): {instead} draws it"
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

    /// How `geometric` draws a rough floor: `'area-light'` (the default: the screen as an LTC
    /// area light, the cheaper) or `'sampled-lobe'` (32 directions of the lobe, the reference).
    #[wasm_bindgen(js_name = glossyEstimate)]
    pub fn glossy_estimate(&self) -> String {
        self.renderer.glossy_estimate().name().into()
    }

    /// See `glossyEstimate`; another name throws and changes nothing.
    #[wasm_bindgen(js_name = setGlossyEstimate)]
    pub fn set_glossy_estimate(&mut self, name: &str) -> Result<(), JsValue> {
        self.renderer
            .set_glossy_estimate(name.parse().map_err(js_error)?);
        Ok(())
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
    /// it): its screens, mirrors, light and camera, found as src/scene/gltf.rs says. Returns
    /// what was found, `{ screens, mirrors, vertices, notes }` (names, the vertex count, what
    /// was left out); an error names the part at fault and keeps the previous scene.
    /// `settings`, the JSON of a scene (`sceneJson`), gives the camera and the floor's
    /// reflectivity, roughness and Fresnel in place of the file's: a rebuild after a lost GPU
    /// keeps what the user had set. `files`, for a .gltf, holds the files it names by their
    /// URI, `{ uri: Uint8Array }` (a missing one is refused by name).
    ///
    /// `images` are the base colour images [`App::gltf_images`] listed, as the page decoded
    /// them: `[{ index, width, height, pixels }]` (sRGB RGBA8), or `{ index, error }` for one
    /// the browser could not decode; an image not given draws its materials' colour factor.
    #[wasm_bindgen(js_name = loadSceneGltf)]
    pub fn load_scene_gltf(
        &mut self,
        bytes: &[u8],
        settings: Option<String>,
        files: Option<js_sys::Object>,
        images: Option<js_sys::Array>,
    ) -> Result<JsValue, JsValue> {
        let named = given_files(files)?;
        let mut imported = crate::scene::gltf::import_gltf(
            bytes,
            &named,
            &crate::scene::gltf::ImportOptions::default(),
        )
        .map_err(js_error)?;
        let mut decoded = decoded_images(images);
        imported.decode_images(|image| {
            let given = decoded.iter().position(|(index, _)| *index == image.index);
            match given {
                Some(at) => decoded.swap_remove(at).1,
                None => Err("the page gave no pixels for it".to_string()),
            }
        });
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
        // What is drawn: every screen and every mirror.
        let summary = js_sys::Object::new();
        set_field(
            &summary,
            "screens",
            names(imported.screens.iter().map(|s| s.name.as_str()).collect()),
        );
        set_field(
            &summary,
            "mirrors",
            names(imported.mirrors.iter().map(|m| m.name.as_str()).collect()),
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

    /// The base colour images of a glTF file (`bytes`, with `files` as `loadSceneGltf` takes
    /// them), for the page to decode: `[{ index, name, mimeType, bytes }]`, `mimeType` null
    /// where the file states none. An error names what is wrong with the file.
    #[wasm_bindgen(js_name = gltfImages)]
    pub fn gltf_images(
        bytes: &[u8],
        files: Option<js_sys::Object>,
    ) -> Result<js_sys::Array, JsValue> {
        let named = given_files(files)?;
        let images = crate::scene::gltf::read_images(bytes, &named).map_err(js_error)?;
        Ok(images
            .iter()
            .map(|image| {
                let entry = js_sys::Object::new();
                set_field(&entry, "index", image.index as f64);
                set_field(&entry, "name", image.name.as_str());
                set_field(
                    &entry,
                    "mimeType",
                    image
                        .mime_type
                        .as_deref()
                        .map_or(JsValue::NULL, JsValue::from),
                );
                set_field(
                    &entry,
                    "bytes",
                    js_sys::Uint8Array::from(image.bytes.as_slice()),
                );
                JsValue::from(entry)
            })
            .collect())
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
        self.frames.presented()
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
    /// vertexCount, vertexBudget, reflectivity, roughness, glossyEstimate, fresnelF0,
    /// framesDrawn, uploads, prefilters, videoFramesPresented, videoError, wasmMemoryBytes }` (`fresnelF0` and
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
        set_field(&out, "glossyEstimate", self.glossy_estimate());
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

/// The files a .gltf names, `{ uri: Uint8Array }`, by URI.
fn given_files(
    files: Option<js_sys::Object>,
) -> Result<std::collections::HashMap<String, Vec<u8>>, JsValue> {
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
    Ok(named)
}

/// The page's decoded images with their index in the file: the pixels, or why there are none.
fn decoded_images(
    images: Option<js_sys::Array>,
) -> Vec<(usize, Result<crate::scene::Rgba8Image, String>)> {
    let number = |entry: &JsValue, key: &str| {
        js_sys::Reflect::get(entry, &key.into())
            .ok()
            .and_then(|v| v.as_f64())
    };
    let mut decoded = Vec::new();
    for entry in images.iter().flat_map(js_sys::Array::iter) {
        let Some(index) = number(&entry, "index") else {
            continue;
        };
        let error = js_sys::Reflect::get(&entry, &"error".into())
            .ok()
            .and_then(|e| e.as_string());
        let pixels = js_sys::Reflect::get(&entry, &"pixels".into()).ok();
        let image = match (error, pixels) {
            (Some(why), _) => Err(why),
            (None, Some(pixels))
                if pixels.is_instance_of::<js_sys::Uint8ClampedArray>()
                    || pixels.is_instance_of::<js_sys::Uint8Array>() =>
            {
                let bytes = js_sys::Uint8Array::new(&pixels).to_vec();
                let (width, height) = (number(&entry, "width"), number(&entry, "height"));
                crate::scene::Rgba8Image::new(
                    width.unwrap_or(0.0) as u32,
                    height.unwrap_or(0.0) as u32,
                    bytes,
                )
                .ok_or_else(|| "its pixels do not fill its width and height".to_string())
            }
            _ => Err("the page gave no pixels for it".to_string()),
        };
        decoded.push((index as usize, image));
    }
    decoded
}
