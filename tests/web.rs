//! In headless Chromium (wasm-bindgen-test), on both the WebGPU and the WebGL2 backend: the
//! renderer starts on a canvas, uploads frames from a real `<video>` element (fed by a
//! canvas's `captureStream()`, so its colours are known), renders each method, and pixels
//! read back prove the reflection is there and shows the video's frame.
#![cfg(target_arch = "wasm32")]

use glam::{Vec2, Vec3};
use video_reflection::geometry::reflection_polygon;
use video_reflection::render::read_texture_rgba;
use video_reflection::web::{connect, App, BrowserGpu};
use video_reflection::{Method, Renderer, Scene};
use wasm_bindgen::JsCast;
use wasm_bindgen_test::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement, HtmlVideoElement};

wasm_bindgen_test_configure!(run_in_browser);

const SIZE: (u32, u32) = (320, 180);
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
    let capture = js_sys::Reflect::get(&source, &"captureStream".into()).unwrap();
    let stream = js_sys::Function::from(capture).call0(&source).unwrap();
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
            return (video, source);
        }
        context.fill_rect(0.0, 0.0, 160.0, 90.0);
        sleep_ms(25).await;
    }
    panic!(
        "the video never got a frame (readyState {})",
        video.ready_state()
    );
}

fn bare_scene() -> Scene {
    Scene {
        pillars: vec![],
        benches: vec![],
        ..Scene::default()
    }
}

async fn render_offscreen(gpu: &BrowserGpu, renderer: &mut Renderer, method: Method) -> Vec<u8> {
    let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("test target"),
        size: wgpu::Extent3d {
            width: SIZE.0,
            height: SIZE.1,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    renderer.set_method(method);
    renderer.render(&texture.create_view(&Default::default()), SIZE);
    read_texture_rgba(&gpu.device, &gpu.queue, &texture)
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
    let scene = bare_scene();
    let mut renderer = Renderer::new(
        &gpu.device,
        &gpu.queue,
        wgpu::TextureFormat::Rgba8UnormSrgb,
        scene.clone(),
    )
    .unwrap();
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

    let none = render_offscreen(&gpu, &mut renderer, Method::None).await;
    let floor = pixel(&none, reflection);
    let r = scene.floor.reflectivity;
    let expected = [0, 1, 2].map(|c| {
        to_srgb(r * to_linear(VIDEO_RGB[c]) + (1.0 - r) * to_linear(floor[c])).round() as u8
    });
    for method in Method::ALL {
        let image = render_offscreen(&gpu, &mut renderer, method).await;
        let screen = pixel(&image, screen_centre);
        assert!(
            close(screen, VIDEO_RGB, 2),
            "{backend} {method}: the screen shows {screen:?}, the video is {VIDEO_RGB:?}"
        );
        let reflected = pixel(&image, reflection);
        match method {
            Method::None => assert!(!close(reflected, expected, 20), "{backend}: `none` shows a reflection {reflected:?}"),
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
        .map_err(wasm_bindgen::JsValue::from)
        .unwrap();
    assert_eq!(app.backend().to_lowercase(), backend);
    for method in App::methods() {
        app.set_method(&method)
            .map_err(wasm_bindgen::JsValue::from)
            .unwrap();
        for _ in 0..3 {
            app.frame().map_err(wasm_bindgen::JsValue::from).unwrap();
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
    app.frame().map_err(wasm_bindgen::JsValue::from).unwrap();
    let before = app.uploads();
    for _ in 0..5 {
        app.frame().map_err(wasm_bindgen::JsValue::from).unwrap();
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
    assert!(
        app.set_method("mirror").is_err(),
        "an unknown method is refused"
    );
    assert_eq!(
        app.method(),
        "geometric",
        "a refused method changes nothing"
    );
}

#[wasm_bindgen_test]
async fn webgpu_app_draws_on_a_canvas() {
    app_draws_on_a_canvas("webgpu").await;
}

#[wasm_bindgen_test]
async fn webgl2_app_draws_on_a_canvas() {
    app_draws_on_a_canvas("webgl2").await;
}
