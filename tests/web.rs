//! In headless Chromium (wasm-bindgen-test), on both the WebGPU and the WebGL2 backend: the
//! renderer starts on a canvas, uploads frames from a real `<video>` element (fed by a
//! canvas's `captureStream()`, so its colours are known), renders each method, and pixels
//! read back prove the reflection is there and shows the video's frame.
#![cfg(target_arch = "wasm32")]

use glam::{Vec2, Vec3};
use video_reflection::geometry::reflection_polygon;
use video_reflection::render::{create_target, read_texture_rgba};
use video_reflection::web::{connect, App, Browser, BrowserGpu, UploadVideoElement};
use video_reflection::{Method, Renderer, Scene};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement};

wasm_bindgen_test_configure!(run_in_browser);

const SIZE: (u32, u32) = (320, 180);
const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The video's colour, sRGB.
const VIDEO_RGB: [u8; 3] = [200, 100, 50];

fn document() -> web_sys::Document {
    web_sys::window().unwrap().document().unwrap()
}

fn canvas(width: u32, height: u32) -> HtmlCanvasElement {
    let canvas: HtmlCanvasElement = document()
        .create_element("canvas")
        .unwrap()
        .dyn_into()
        .unwrap();
    canvas.set_width(width);
    canvas.set_height(height);
    document().body().unwrap().append_child(&canvas).unwrap();
    canvas
}

async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _| {
        web_sys::window()
            .unwrap()
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .unwrap();
    });
    wasm_bindgen_futures::JsFuture::from(promise).await.unwrap();
}

/// The colour the browser itself shows for the video's centre: the element drawn on a 2D
/// canvas and read back (the video's own YUV-to-RGB conversion included).
fn colour_as_the_browser_shows_it(video: &HtmlVideoElement) -> [u8; 3] {
    let probe = canvas(video.video_width(), video.video_height());
    let context: CanvasRenderingContext2d = probe
        .get_context("2d")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    context
        .draw_image_with_html_video_element(video, 0.0, 0.0)
        .unwrap();
    let (x, y) = (
        f64::from(video.video_width() / 2),
        f64::from(video.video_height() / 2),
    );
    let data = context.get_image_data(x, y, 1.0, 1.0).unwrap().data();
    [data[0], data[1], data[2]]
}

/// A playing `<video>` showing a solid `VIDEO_RGB` picture, with its source canvas (kept
/// alive and repainted so the stream keeps producing frames).
async fn solid_colour_video() -> (HtmlVideoElement, HtmlCanvasElement) {
    let source = canvas(160, 90);
    let context: CanvasRenderingContext2d = source
        .get_context("2d")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    let [r, g, b] = VIDEO_RGB;
    context.set_fill_style_str(&format!("rgb({r}, {g}, {b})"));
    context.fill_rect(0.0, 0.0, 160.0, 90.0);
    let video = video_of_canvas(&source, || context.fill_rect(0.0, 0.0, 160.0, 90.0)).await;
    (video, source)
}

/// A muted, playing `<video>` fed by `source`'s `captureStream()`, once it has a frame;
/// `repaint` keeps the source producing frames while waiting.
async fn video_of_canvas(source: &HtmlCanvasElement, repaint: impl Fn()) -> HtmlVideoElement {
    let capture = js_sys::Reflect::get(source, &"captureStream".into()).unwrap();
    let stream = js_sys::Function::from(capture).call0(source).unwrap();
    let video: HtmlVideoElement = document()
        .create_element("video")
        .unwrap()
        .dyn_into()
        .unwrap();
    video.set_muted(true);
    video.set_src_object(Some(&stream.dyn_into().unwrap()));
    document().body().unwrap().append_child(&video).unwrap();
    let _ = video.play().map(wasm_bindgen_futures::JsFuture::from);
    for _ in 0..200 {
        if video.ready_state() >= 2 && video.video_width() > 0 {
            return video;
        }
        repaint();
        sleep_ms(25).await;
    }
    panic!(
        "the video never got a frame (readyState {})",
        video.ready_state()
    );
}

/// A renderer of `scene` for sRGB targets, the kind `render_offscreen` makes.
fn srgb_renderer(gpu: &BrowserGpu, scene: Scene) -> Renderer {
    Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene).unwrap()
}

/// Draws one frame with `method` into a new `size` target and reads it back as RGBA rows.
async fn render_offscreen(
    gpu: &BrowserGpu,
    renderer: &mut Renderer,
    method: Method,
    size: (u32, u32),
) -> Vec<u8> {
    let texture = create_target(
        &gpu.device,
        "test target",
        size,
        TARGET_FORMAT,
        wgpu::TextureUsages::COPY_SRC,
    );
    renderer.set_method(method);
    renderer.render(&texture.create_view(&Default::default()), size);
    read_texture_rgba(&gpu.device, &gpu.queue, &texture, &Browser)
        .await
        .unwrap()
}

fn pixel(image: &[u8], p: Vec2) -> [u8; 3] {
    let i = 4 * (p.y as usize * SIZE.0 as usize + p.x as usize);
    [image[i], image[i + 1], image[i + 2]]
}

fn to_linear(c: u8) -> f32 {
    let c = f32::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn to_srgb(l: f32) -> f32 {
    let s = if l <= 0.003_130_8 {
        l * 12.92
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    s * 255.0
}

fn close(a: [u8; 3], b: [u8; 3], tolerance: u8) -> bool {
    a.iter().zip(b).all(|(&x, y)| x.abs_diff(y) <= tolerance)
}

async fn check_backend(backend: &str) {
    let (video, _source) = solid_colour_video().await;
    let gpu = connect(&canvas(SIZE.0, SIZE.1), Some(backend))
        .await
        .unwrap();
    assert_eq!(gpu.backend.name().to_lowercase(), backend);
    let scene = Scene::default().bare();
    let mut renderer = srgb_renderer(&gpu, scene.clone());
    renderer
        .video_mut()
        .upload_video_element(&gpu.device, &gpu.queue, &video)
        .unwrap();
    assert_eq!(renderer.video().uploads(), 1);

    let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
    let screen_centre = scene
        .camera
        .project_to_pixels(scene.screen.corners.iter().sum::<Vec3>() / 4.0, size)
        .unwrap();
    let polygon = reflection_polygon(
        &scene.floor_rect().unwrap(),
        scene.camera.eye,
        &scene.screen.corners,
    )
    .unwrap();
    let centroid =
        polygon.vertices.iter().map(|v| v.position).sum::<Vec3>() / polygon.vertices.len() as f32;
    let reflection = scene.camera.project_to_pixels(centroid, size).unwrap();

    let shown = colour_as_the_browser_shows_it(&video);
    // WebGL2's texImage2D of a video frame converts its YUV a little differently from the
    // element's own drawing in Chromium's SwiftShader (seen: blue 54 for 50, after another
    // WebGL2 video upload in the same page). A wrong transfer function (the washed-out or
    // darkened picture) would be off by 25 or more.
    let tolerance = if backend == "webgl2" { 6 } else { 2 };
    assert!(
        close(shown, VIDEO_RGB, 8),
        "{backend}: the video element shows {shown:?} for {VIDEO_RGB:?}"
    );
    let none = render_offscreen(&gpu, &mut renderer, Method::NONE, SIZE).await;
    let floor = pixel(&none, reflection);
    let r = scene.floor.reflectivity;
    let expected = [0, 1, 2]
        .map(|c| to_srgb(r * to_linear(shown[c]) + (1.0 - r) * to_linear(floor[c])).round() as u8);
    for method in Method::all() {
        let image = render_offscreen(&gpu, &mut renderer, method, SIZE).await;
        let screen = pixel(&image, screen_centre);
        assert!(
            close(screen, shown, tolerance),
            "{backend} {method}: the screen shows {screen:?}, the video element {shown:?}"
        );
        let reflected = pixel(&image, reflection);
        match method {
            Method::NONE => assert!(!close(reflected, expected, 20), "{backend}: `none` shows a reflection {reflected:?}"),
            _ => assert!(
                close(reflected, expected, 3),
                "{backend} {method}: the reflection is {reflected:?}, expected {expected:?} (the video blended over the floor {floor:?})"
            ),
        }
    }
}

#[wasm_bindgen_test]
async fn webgpu_renders_the_video_and_its_reflection() {
    check_backend("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_renders_the_video_and_its_reflection() {
    check_backend("webgl2").await;
}

async fn app_draws_on_a_canvas(backend: &str) {
    let (video, _source) = solid_colour_video().await;
    let mut app = App::create(canvas(SIZE.0, SIZE.1), video.clone(), Some(backend.into()))
        .await
        .unwrap();
    assert_eq!(app.backend().to_lowercase(), backend);
    // `App.methods()` is the registry, with what the panel shows.
    let names: Vec<String> = App::methods()
        .iter()
        .map(|info| {
            let field = |key: &str| {
                js_sys::Reflect::get(&info, &key.into())
                    .unwrap()
                    .as_string()
                    .unwrap_or_default()
            };
            assert!(!field("label").is_empty() && !field("description").is_empty());
            let rough_floor = js_sys::Reflect::get(&info, &"roughFloor".into())
                .unwrap()
                .as_bool();
            let name = field("name");
            let method = video_reflection::Method::all()
                .find(|m| m.name() == name)
                .expect("a registry name");
            assert_eq!(rough_floor, Some(method.draws_rough_floor()), "{name}");
            name
        })
        .collect();
    assert_eq!(names, video_reflection::Method::names());
    for method in &names {
        app.set_method(method).unwrap();
        for _ in 0..3 {
            app.frame().unwrap();
            sleep_ms(20).await;
        }
    }
    assert!(
        app.uploads() >= 1.0,
        "{backend}: no video frame was uploaded"
    );
    // Never twice for the same frame: a paused video presents nothing new.
    video.pause().unwrap();
    sleep_ms(100).await;
    app.frame().unwrap();
    let before = app.uploads();
    for _ in 0..5 {
        app.frame().unwrap();
        sleep_ms(20).await;
    }
    assert_eq!(
        app.uploads(),
        before,
        "{backend}: frames were uploaded again while the video was paused"
    );
    assert!(
        app.uploads() <= f64::from(app.video_frames_presented()) + 1.0,
        "{backend}: {} uploads for {} presented frames",
        app.uploads(),
        app.video_frames_presented()
    );
    let refused = app
        .set_method("mirror")
        .expect_err("an unknown method is refused");
    let kind = js_sys::Reflect::get(&refused, &"kind".into()).unwrap();
    assert_eq!(
        kind.as_string().as_deref(),
        Some("input"),
        "the error says its kind"
    );
    let last = names.last().unwrap();
    assert_eq!(&app.method(), last, "a refused method changes nothing");
}

#[wasm_bindgen_test]
async fn webgpu_app_draws_on_a_canvas() {
    app_draws_on_a_canvas("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_app_draws_on_a_canvas() {
    app_draws_on_a_canvas("webgl2").await;
}

/// Paints frame `n` of the test pattern (its number in the top band) on the source canvas.
fn paint_pattern(context: &CanvasRenderingContext2d, n: u32, (width, height): (u32, u32)) {
    let pixels = video_reflection_lab::test_pattern::frame_rgba(n, width, height);
    let image = web_sys::ImageData::new_with_u8_clamped_array_and_sh(
        wasm_bindgen::Clamped(&pixels),
        width,
        height,
    )
    .unwrap();
    context.put_image_data(&image, 0.0, 0.0).unwrap();
}

/// The frame numbers read back at the screen and at its reflection.
fn read_numbers(image: &[u8], scene: &Scene, size: (u32, u32)) -> (u32, u32) {
    let pixels = Vec2::new(size.0 as f32, size.1 as f32);
    let [tl, tr, _, bl] = scene.screen.corners;
    let plane = scene.floor_rect().unwrap();
    let sample = |p: Vec3| {
        let q = scene.camera.project_to_pixels(p, pixels).unwrap();
        let i = 4 * (q.y as usize * size.0 as usize + q.x as usize);
        [image[i], image[i + 1], image[i + 2]]
    };
    let points: Vec<Vec3> = video_reflection_lab::test_pattern::frame_bit_centres()
        .map(|(u, v)| tl + u * (tr - tl) + v * (bl - tl))
        .collect();
    let screen =
        video_reflection_lab::test_pattern::decode_frame_number(points.iter().map(|&p| sample(p)));
    let reflected = points.iter().map(|&p| {
        sample(
            video_reflection::geometry::reflection_point(plane.plane(), scene.camera.eye, p)
                .unwrap(),
        )
    });
    (
        screen,
        video_reflection_lab::test_pattern::decode_frame_number(reflected),
    )
}

/// The size of the canvas [`painted_video_in_a_mirror`] streams.
const SOURCE: (u32, u32) = (320, 180);

/// The pattern's frame 1 painted on a canvas streamed into a playing `<video>` (with the
/// canvas's context, to paint other frames), a device on `backend`, and the bare room whose
/// floor is a perfect mirror: the reflection shows the video's own pixels.
async fn painted_video_in_a_mirror(
    backend: &str,
) -> (
    CanvasRenderingContext2d,
    HtmlVideoElement,
    BrowserGpu,
    Scene,
) {
    let source = canvas(SOURCE.0, SOURCE.1);
    let context: CanvasRenderingContext2d = source
        .get_context("2d")
        .unwrap()
        .unwrap()
        .dyn_into()
        .unwrap();
    paint_pattern(&context, 1, SOURCE);
    let video = video_of_canvas(&source, || paint_pattern(&context, 1, SOURCE)).await;
    let gpu = connect(&canvas(8, 8), Some(backend)).await.unwrap();
    let mut scene = Scene::default().bare();
    scene.floor.reflectivity = 1.0;
    (context, video, gpu, scene)
}

/// A renderer of [`painted_video_in_a_mirror`]'s scene with the video's frame uploaded.
async fn renderer_of_the_mirrored_video(backend: &str) -> (BrowserGpu, Scene, Renderer) {
    let (_context, video, gpu, scene) = painted_video_in_a_mirror(backend).await;
    let mut renderer = srgb_renderer(&gpu, scene.clone());
    renderer
        .video_mut()
        .upload_video_element(&gpu.device, &gpu.queue, &video)
        .unwrap();
    (gpu, scene, renderer)
}

/// While a clip that encodes its frame number plays and then pauses, the number read at the
/// screen and at its reflection is the same in every rendered frame, for both methods.
async fn frame_sync(backend: &str) {
    const TARGET: (u32, u32) = (640, 360);
    let (context, video, gpu, scene) = painted_video_in_a_mirror(backend).await;
    let mut renderer = srgb_renderer(&gpu, scene.clone());
    let mut seen = Vec::new();
    for step in 0..16u32 {
        if step == 10 {
            video.pause().unwrap();
        }
        // The source keeps changing; a paused video must keep showing its last frame.
        paint_pattern(&context, 100 + step, SOURCE);
        sleep_ms(60).await;
        renderer
            .video_mut()
            .upload_video_element(&gpu.device, &gpu.queue, &video)
            .unwrap();
        for method in [Method::GEOMETRIC, Method::STENCIL] {
            let image = render_offscreen(&gpu, &mut renderer, method, TARGET).await;
            let (screen, reflection) = read_numbers(&image, &scene, TARGET);
            assert_eq!(screen, reflection, "{backend} {method}, step {step}: the screen shows frame {screen}, its reflection {reflection}");
            seen.push((step, screen));
        }
    }
    let playing: Vec<u32> = seen
        .iter()
        .filter(|(s, _)| *s < 10)
        .map(|&(_, n)| n)
        .collect();
    assert!(
        playing.windows(2).all(|w| w[0] <= w[1]),
        "{backend}: frame numbers went backwards while playing: {playing:?}"
    );
    assert!(
        playing.last() > playing.first(),
        "{backend}: the clip did not advance while playing: {playing:?}"
    );
    // Frame 1 is what the source showed before the loop began painting.
    assert!(
        playing.iter().all(|&n| n == 1 || (100..116).contains(&n)),
        "{backend}: numbers outside the painted frames: {playing:?}"
    );
    let paused: Vec<u32> = seen
        .iter()
        .filter(|(s, _)| *s >= 11)
        .map(|&(_, n)| n)
        .collect();
    assert!(
        paused.windows(2).all(|w| w[0] == w[1]),
        "{backend}: the picture changed while paused: {paused:?}"
    );
}

/// In the browser, with a patterned video in a mirror: the methods that claim the exact
/// reflection draw `stencil`'s pixels over the screen's reflection (the ray tracer's region,
/// 3 px in from its edge), within a mean sRGB difference of 2 (as `tests/every_method.rs`
/// holds them natively), while `geometric-affine`, the paper's affine mapping, is at least 8
/// away: the check can tell a projective mapping from an affine one.
async fn exact_methods_draw_stencils_reflection(backend: &str) {
    let (gpu, scene, mut renderer) = renderer_of_the_mirrored_video(backend).await;
    let mask = video_reflection_lab::reference::ReferenceScene::new(&scene)
        .unwrap()
        .inner_reflection(SIZE, 3);
    let inside = mask.iter().filter(|&&m| m).count();
    assert!(inside > 1000, "{backend}: only {inside} px of reflection");
    let over_mask = |a: &[u8], b: &[u8]| {
        let pick = |image: &[u8]| -> Vec<u8> {
            image
                .chunks_exact(4)
                .zip(&mask)
                .filter(|(_, &m)| m)
                .flat_map(|(p, _)| p.iter().copied())
                .collect()
        };
        mean_difference(&pick(a), &pick(b))
    };
    let stencil = render_offscreen(&gpu, &mut renderer, Method::STENCIL, SIZE).await;
    for method in [
        Method::GEOMETRIC,
        Method::GEOMETRIC_FLOOR,
        Method::GEOMETRIC_OCCLUDERS,
        Method::TEXTURE,
    ] {
        let image = render_offscreen(&gpu, &mut renderer, method, SIZE).await;
        let error = over_mask(&stencil, &image);
        assert!(
            error <= 2.0,
            "{backend} {method}: mean difference {error:.3} from stencil over the reflection"
        );
    }
    let affine = render_offscreen(&gpu, &mut renderer, Method::GEOMETRIC_AFFINE, SIZE).await;
    let error = over_mask(&stencil, &affine);
    assert!(
        error >= 8.0,
        "{backend}: geometric-affine is only {error:.3} from stencil: the check cannot see an affine map"
    );
}

#[wasm_bindgen_test]
async fn webgpu_exact_methods_draw_stencils_reflection() {
    exact_methods_draw_stencils_reflection("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_exact_methods_draw_stencils_reflection() {
    exact_methods_draw_stencils_reflection("webgl2").await;
}

#[wasm_bindgen_test]
async fn webgpu_screen_and_reflection_show_the_same_frame() {
    frame_sync("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_screen_and_reflection_show_the_same_frame() {
    frame_sync("webgl2").await;
}

/// The message of an error the App threw.
fn error_message(error: &wasm_bindgen::JsValue) -> String {
    js_sys::Reflect::get(error, &"message".into())
        .unwrap()
        .as_string()
        .unwrap_or_default()
}

/// A number field of `App.stats()`; `None` where it is `null`.
fn stat(app: &App, field: &str) -> Option<f64> {
    js_sys::Reflect::get(&app.stats(), &field.into())
        .unwrap()
        .as_f64()
}

/// `setRoughness` and `setFresnelF0` take values in [0, 1] (the getters and `stats()` report
/// them; `null` turns Fresnel off), refuse the rest with a message naming the argument, keep
/// the value before; a rough floor on `geometric` prefilters at most once per uploaded video
/// frame, a mirror floor never.
async fn floor_material_setters(backend: &str) {
    let (video, _source) = solid_colour_video().await;
    let mut app = App::create(canvas(SIZE.0, SIZE.1), video.clone(), Some(backend.into()))
        .await
        .unwrap();
    app.set_method("geometric").unwrap();
    assert_eq!(app.roughness(), 0.0, "{backend}: a mirror by default");
    assert_eq!(app.fresnel_f0(), None, "{backend}: Fresnel off by default");
    assert_eq!(
        stat(&app, "fresnelF0"),
        None,
        "{backend}: stats().fresnelF0 is null when off"
    );
    for _ in 0..3 {
        app.frame().unwrap();
        sleep_ms(20).await;
    }
    assert_eq!(
        stat(&app, "prefilters"),
        Some(0.0),
        "{backend}: a mirror floor prefilters nothing"
    );

    let near = |a: f64, b: f64| (a - b).abs() < 1e-6;
    app.set_roughness(0.3).unwrap();
    app.set_fresnel_f0(Some(0.04)).unwrap();
    assert!(
        near(app.roughness(), 0.3),
        "{backend}: roughness() is {}",
        app.roughness()
    );
    assert!(
        near(stat(&app, "roughness").unwrap(), 0.3),
        "{backend}: stats().roughness"
    );
    assert!(
        app.fresnel_f0().is_some_and(|f0| near(f0, 0.04)),
        "{backend}: fresnelF0() is {:?}",
        app.fresnel_f0()
    );
    assert!(
        stat(&app, "fresnelF0").is_some_and(|f0| near(f0, 0.04)),
        "{backend}: stats().fresnelF0"
    );

    for bad in [1.5, -0.1, f64::NAN] {
        let refused = app
            .set_roughness(bad)
            .expect_err("a roughness outside [0, 1] is refused");
        let message = error_message(&refused);
        assert!(
            message.contains("roughness"),
            "{backend}: setRoughness({bad}) says {message:?}"
        );
        assert!(
            !message.contains("floor."),
            "{backend}: in the API's names: {message:?}"
        );
        let kind = js_sys::Reflect::get(&refused, &"kind".into()).unwrap();
        assert_eq!(
            kind.as_string().as_deref(),
            Some("input"),
            "the error says its kind"
        );
        assert!(
            near(app.roughness(), 0.3),
            "{backend}: setRoughness({bad}) changed the roughness to {}",
            app.roughness()
        );
    }
    let message = error_message(&app.set_roughness(1.5).unwrap_err());
    assert_eq!(message, "roughness is 1.5, outside [0, 1]");
    for bad in [2.0, f64::NAN] {
        let refused = app
            .set_fresnel_f0(Some(bad))
            .expect_err("an F0 outside [0, 1] is refused");
        let message = error_message(&refused);
        assert!(
            message.contains("fresnelF0"),
            "{backend}: setFresnelF0({bad}) says {message:?}"
        );
        assert!(
            !message.contains("floor."),
            "{backend}: in the API's names: {message:?}"
        );
        assert!(
            app.fresnel_f0().is_some_and(|f0| near(f0, 0.04)),
            "{backend}: setFresnelF0({bad}) changed F0 to {:?}",
            app.fresnel_f0()
        );
    }

    // Rough on `geometric`: drawn, and prefiltered at most once per video frame uploaded.
    let (uploads, prefilters) = (app.uploads(), stat(&app, "prefilters").unwrap());
    for _ in 0..6 {
        app.frame().unwrap();
        sleep_ms(20).await;
    }
    let (drawn, filtered) = (
        app.uploads() - uploads,
        stat(&app, "prefilters").unwrap() - prefilters,
    );
    assert!(
        filtered >= 1.0,
        "{backend}: a rough floor prefiltered no video frame ({drawn} uploads)"
    );
    assert!(
        filtered <= drawn + 1.0,
        "{backend}: {filtered} prefilters for {drawn} new video frames"
    );

    app.set_fresnel_f0(None).unwrap();
    assert_eq!(app.fresnel_f0(), None, "{backend}: null turns Fresnel off");
    assert_eq!(stat(&app, "fresnelF0"), None);
    app.set_roughness(0.0).unwrap();
    assert_eq!(app.roughness(), 0.0);
    // A mirror again: no more prefiltering.
    let prefilters = stat(&app, "prefilters").unwrap();
    for _ in 0..3 {
        app.frame().unwrap();
        sleep_ms(20).await;
    }
    assert_eq!(
        stat(&app, "prefilters"),
        Some(prefilters),
        "{backend}: a mirror floor prefiltered again"
    );
}

#[wasm_bindgen_test]
async fn webgpu_floor_material_setters() {
    floor_material_setters("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_floor_material_setters() {
    floor_material_setters("webgl2").await;
}

/// Mean absolute difference of two RGBA images' RGB, 0..255.
fn mean_difference(a: &[u8], b: &[u8]) -> f64 {
    let (sum, n) = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .flat_map(|(p, q)| (0..3).map(move |c| p[c].abs_diff(q[c])))
        .fold((0u64, 0u64), |(s, n), d| (s + u64::from(d), n + 1));
    sum as f64 / n.max(1) as f64
}

/// Roughness 0.3 on `geometric` blurs the reflection of a video with sharp edges: the floor's
/// pixels change, the screen's do not, the meshes are the same, and the video is prefiltered
/// once for the one uploaded frame; back at 0 the mirror's pixels come back. The same for
/// `texture@1` and drei's blur but the prefiltering, which they have none of.
async fn rough_floor_pixels(backend: &str) {
    let (gpu, scene, mut renderer) = renderer_of_the_mirrored_video(backend).await;
    let vertices = renderer.vertex_count();
    let mirror = render_offscreen(&gpu, &mut renderer, Method::GEOMETRIC, SIZE).await;
    assert_eq!(
        renderer.prefilters(),
        0,
        "{backend}: a mirror prefilters nothing"
    );

    let mut rough_scene = scene.clone();
    rough_scene.floor.roughness = 0.3;
    renderer.set_scene(rough_scene).unwrap();
    let rough = render_offscreen(&gpu, &mut renderer, Method::GEOMETRIC, SIZE).await;
    let again = render_offscreen(&gpu, &mut renderer, Method::GEOMETRIC, SIZE).await;
    assert_eq!(
        renderer.vertex_count(),
        vertices,
        "{backend}: roughness changed the meshes"
    );
    assert_eq!(
        renderer.prefilters(),
        1,
        "{backend}: one upload, prefiltered once"
    );
    assert_eq!(
        rough, again,
        "{backend}: the same rough frame drawn twice differs"
    );
    let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
    let screen_centre = scene
        .camera
        .project_to_pixels(scene.screen.corners.iter().sum::<Vec3>() / 4.0, size)
        .unwrap();
    assert_eq!(
        pixel(&rough, screen_centre),
        pixel(&mirror, screen_centre),
        "{backend}: the screen itself changed with the floor's roughness"
    );
    let changed = mean_difference(&mirror, &rough);
    assert!(
        changed > 1.0,
        "{backend}: roughness 0.3 changed the picture by {changed:.3} of 255 on average"
    );

    renderer.set_scene(scene.clone()).unwrap();
    let back = render_offscreen(&gpu, &mut renderer, Method::GEOMETRIC, SIZE).await;
    assert_eq!(renderer.vertex_count(), vertices);
    let restored = mean_difference(&mirror, &back);
    assert!(
        restored == 0.0,
        "{backend}: back at roughness 0 the picture differs from the mirror's by {restored:.3}"
    );
    assert_eq!(
        renderer.prefilters(),
        1,
        "{backend}: a mirror again prefilters nothing"
    );
    web_sys::console::log_1(
        &format!("{backend}: roughness 0.3 changed the picture by {changed:.2} of 255 on average")
            .into(),
    );

    // The texture method too, its footprint by depth and drei's blur: the floor blurs, the
    // screen stays, and a mirror again is the mirror's picture exactly.
    for method in [
        Method::TEXTURE,
        Method::TEXTURE_FOOTPRINT,
        Method::TEXTURE_KAWASE,
    ] {
        let mirror = render_offscreen(&gpu, &mut renderer, method, SIZE).await;
        let mut rough_scene = scene.clone();
        rough_scene.floor.roughness = 0.3;
        renderer.set_scene(rough_scene).unwrap();
        let rough = render_offscreen(&gpu, &mut renderer, method, SIZE).await;
        assert_eq!(
            pixel(&rough, screen_centre),
            pixel(&mirror, screen_centre),
            "{backend}: {method}'s screen changed with the floor's roughness"
        );
        let changed = mean_difference(&mirror, &rough);
        assert!(
            changed > 1.0,
            "{backend}: roughness 0.3 changed {method}'s picture by {changed:.3} of 255"
        );
        renderer.set_scene(scene.clone()).unwrap();
        let back = render_offscreen(&gpu, &mut renderer, method, SIZE).await;
        let restored = mean_difference(&mirror, &back);
        assert!(
            restored == 0.0,
            "{backend}: {method} back at roughness 0 differs from the mirror by {restored:.3}"
        );
    }
}

#[wasm_bindgen_test]
async fn webgpu_rough_floor_changes_the_reflection() {
    rough_floor_pixels("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_rough_floor_changes_the_reflection() {
    rough_floor_pixels("webgl2").await;
}
