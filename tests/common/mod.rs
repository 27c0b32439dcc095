//! Shared by the native rendering tests.

use std::path::PathBuf;
use std::sync::OnceLock;

use video_reflection::geometry::Camera;
use video_reflection::headless::{Gpu, TARGET_FORMAT};
use video_reflection::{Renderer, Scene};
use video_reflection_lab::reference::ReferenceScene;
use video_reflection_lab::{png_file, test_pattern};

/// One device on the native (software) adapter for all tests of a binary. `make test` runs
/// these tests twice, on lavapipe and on SwiftShader (`VK_ICD_FILENAMES` picks the driver),
/// and names the adapter each run must get in `EXPECT_ADAPTER`, so that a driver missing or
/// ignored cannot pass for the other unnoticed.
pub fn gpu() -> &'static Gpu {
    static GPU: OnceLock<Gpu> = OnceLock::new();
    GPU.get_or_init(|| {
        let gpu = Gpu::new().expect("a Vulkan adapter (install mesa-vulkan-drivers)");
        if let Ok(expected) = std::env::var("EXPECT_ADAPTER") {
            let name = &gpu.adapter_info.name;
            assert!(
                name.to_lowercase().contains(&expected.to_lowercase()),
                "EXPECT_ADAPTER={expected}, but the tests run on {name}"
            );
        }
        gpu
    })
}

/// A renderer of `scene` on [`gpu`] whose video texture holds the `size` pixel frame `rgba`.
pub fn renderer_showing(scene: Scene, (width, height): (u32, u32), rgba: &[u8]) -> Renderer {
    let gpu = gpu();
    let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene).unwrap();
    renderer
        .video_mut()
        .upload_rgba(&gpu.device, &gpu.queue, width, height, rgba)
        .unwrap();
    renderer
}

/// The size of the test-pattern frame [`pattern_renderer`] shows.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub const PATTERN: (u32, u32) = (320, 180);

/// A renderer of `scene` showing test-pattern frame 37.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn pattern_renderer(scene: Scene) -> Renderer {
    renderer_showing(
        scene,
        PATTERN,
        &test_pattern::frame_rgba(37, PATTERN.0, PATTERN.1),
    )
}

/// The default camera moved to `eye`, looking at `look_at`.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn pose(eye: [f32; 3], look_at: [f32; 3]) -> Camera {
    Camera {
        eye: glam::Vec3::from(eye),
        look_at: glam::Vec3::from(look_at),
        ..Scene::default().camera
    }
}

/// The default scene seen from `eye`, looking at `look_at`.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn scene_at(eye: [f32; 3], look_at: [f32; 3]) -> Scene {
    Scene {
        camera: pose(eye, look_at),
        ..Scene::default()
    }
}

/// The bare room ([`Scene::bare`]) seen from `eye`, looking at `look_at`.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn bare_room(eye: [f32; 3], look_at: [f32; 3]) -> Scene {
    scene_at(eye, look_at).bare()
}

/// Writes `images` (RGBA, `size` pixels) to `target/test-output/NAME-SUFFIX.png` for people
/// to look at, and the largest channel difference of the first two, times 8, as
/// `NAME-difference.png`; returns the folder.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn save_failure(name: &str, size: (u32, u32), images: &[(&str, &[u8])]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/test-output");
    std::fs::create_dir_all(&dir).unwrap();
    let write = |suffix: &str, rgba: &[u8]| {
        png_file::write_rgba(&dir.join(format!("{name}-{suffix}.png")), size, rgba).unwrap();
    };
    for (suffix, rgba) in images {
        write(suffix, rgba);
    }
    if let [(_, a), (_, b), ..] = images {
        let difference: Vec<u8> = a
            .chunks_exact(4)
            .zip(b.chunks_exact(4))
            .flat_map(|(x, y)| {
                let d = (0..3).map(|c| x[c].abs_diff(y[c])).max().unwrap();
                [
                    d.saturating_mul(8),
                    d.saturating_mul(8),
                    d.saturating_mul(8),
                    255,
                ]
            })
            .collect();
        write("difference", &difference);
    }
    dir
}

/// The pixels of a `size` image of `scene` that show the screen's reflection, as the lab's ray
/// tracer finds them (not the code under test), `edge` pixels in from the region's edge,
/// where a ray through a pixel centre and a rasterised edge may disagree.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn reflection_region(scene: &Scene, size: (u32, u32), edge: usize) -> Vec<bool> {
    ReferenceScene::new(scene)
        .unwrap()
        .inner_reflection(size, edge)
}

/// A sample scene we ship (www/scenes/NAME, written by `make scenes`), read as a user's file
/// is, and the notes on what it leaves out.
#[allow(
    dead_code,
    reason = "each test binary compiles this module; not all use it"
)]
pub fn sample_scene(name: &str) -> (Scene, Vec<String>) {
    let path = format!("{}/www/scenes/{name}", env!("CARGO_MANIFEST_DIR"));
    let bytes =
        std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e} (make scenes writes it)"));
    video_reflection_lab::scene_file::scene_from_gltf(&bytes, &std::collections::HashMap::new())
        .unwrap_or_else(|e| panic!("{path}: {e}"))
}
