//! The ground-truth ray tracer, tested against analytic cases and against the stencil method
//! on the GPU (exact for a planar mirror, apart from rasterisation).
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::renderer_showing;
use glam::{Vec2, Vec3};
use video_reflection::headless::render_to_rgba;
use video_reflection::{Method, Scene};
use video_reflection_lab::reference::{linear_to_srgb, srgb_to_linear, ReferenceScene, VideoFrame};
use video_reflection_lab::{metrics, test_pattern};

const SIZE: (u32, u32) = (400, 240);
const PATTERN: (u32, u32) = (320, 180);

fn pixel(image: &[u8], p: Vec2) -> [u8; 3] {
    let i = 4 * (p.y as usize * SIZE.0 as usize + p.x as usize);
    [image[i], image[i + 1], image[i + 2]]
}

/// The tracer and these expectations both run on the CPU, but `powf` and the trigonometry come
/// from the system's libm, whose last bit may differ between CPUs (glibc picks code paths by
/// CPU features): a value that lands on a rounding edge may round either way, by one level.
fn assert_within_one(actual: [u8; 3], expected: [u8; 3], what: &str) {
    assert!(
        actual
            .iter()
            .zip(expected)
            .all(|(&a, e)| a.abs_diff(e) <= 1),
        "{what}: {actual:?}, expected {expected:?}"
    );
}

#[test]
fn srgb_round_trips() {
    for c in 0..=255u8 {
        assert_eq!(linear_to_srgb(srgb_to_linear(c)), c);
    }
}

#[test]
fn the_screen_shows_the_video_and_a_matte_floor_is_lit_as_stated() {
    let mut scene = Scene::default();
    scene.floor.reflectivity = 0.0;
    let colour = [200u8, 100, 50, 255];
    let frame: Vec<u8> = colour.iter().copied().cycle().take(4 * 16 * 9).collect();
    let video = VideoFrame {
        width: 16,
        height: 9,
        rgba: &frame,
    };
    let reference = ReferenceScene::new(&scene).unwrap();
    let image = reference.render(SIZE, &video);
    let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
    let centre = scene.screen.corners.iter().sum::<Vec3>() / 4.0;
    let p = scene.camera.project_to_pixels(centre, size).unwrap();
    assert_within_one(pixel(&image, p), [200, 100, 50], "the screen");
    // A tile's centre in the open: its albedo is 0.8 or 1.0 times the floor colour by the
    // tiles' parity, lit by ambient + (1 - ambient) n.l.
    let point = Vec3::new(-2.5, 0.0, 0.5);
    let p = scene.camera.project_to_pixels(point, size).unwrap();
    let bright = (point.x.floor() + point.z.floor()).rem_euclid(2.0);
    let n_dot_l = Vec3::Y.dot(scene.light.direction.normalize());
    let lit = scene.floor.color
        * (0.8 + 0.2 * bright)
        * (scene.light.ambient + (1.0 - scene.light.ambient) * n_dot_l);
    let expected = lit.to_array().map(linear_to_srgb);
    assert_within_one(pixel(&image, p), expected, "a lit tile");
}

/// The poses the accuracy figures use: the paper's two views and three more.
pub const POSES: [([f32; 3], [f32; 3]); 4] = [
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
    ([0.0, 3.0, 5.0], [0.0, 0.0, -1.0]),
    ([-3.5, 1.2, 5.0], [0.5, 1.0, -5.0]),
    ([4.0, 3.5, 4.0], [-1.0, 0.5, -5.0]),
];

/// Mean FLIP over the floor allowed between the stencil method and the truth: the stencil
/// method is exact for a planar mirror but for rasterisation and tessellated pillars. Measured
/// over these poses: 0.0055-0.0088 on lavapipe, 0.0025-0.0056 on SwiftShader (the two differ
/// by up to 0.005). Any real error is far above it: no reflection scores 0.30, `geometric`
/// (which mirrors no walls) 0.21.
const STENCIL_FLIP_FLOOR: f64 = 0.02;

#[test]
fn stencil_agrees_with_the_ground_truth_over_the_floor() {
    let pattern = test_pattern::frame_rgba(5, PATTERN.0, PATTERN.1);
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &pattern,
    };
    for (eye, look_at) in POSES {
        let mut scene = Scene::default();
        scene.camera.eye = Vec3::from(eye);
        scene.camera.look_at = Vec3::from(look_at);
        let reference = ReferenceScene::new(&scene).unwrap();
        let truth = reference.render(SIZE, &video);
        let regions = reference.regions(SIZE);
        let mut renderer = renderer_showing(scene, PATTERN, &pattern);
        for method in Method::all() {
            renderer.set_method(method);
            let image = render_to_rgba(&mut renderer, SIZE).unwrap();
            let flip_floor = metrics::flip(&truth, &image, SIZE, &regions.floor);
            let flip_reflection = metrics::flip(&truth, &image, SIZE, &regions.reflection);
            let psnr = metrics::psnr(&truth, &image, &regions.reflection);
            let ssim = metrics::ssim(&truth, &image, SIZE, &regions.reflection);
            println!("{eye:?} {method}: FLIP floor {flip_floor:.4} reflection {flip_reflection:.4} PSNR {psnr:.2} SSIM {ssim:.4}");
            if method == Method::STENCIL {
                assert!(
                    flip_floor <= STENCIL_FLIP_FLOOR,
                    "pose {eye:?}: stencil vs truth, mean FLIP over the floor {flip_floor:.4}"
                );
            }
        }
    }
}
