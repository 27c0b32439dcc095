//! `geometric-floor` (the reflection evaluated in the floor's fragment stage) against
//! `geometric` (the same reflection as a polygon over the floor), on the native software
//! adapter. Both map the same exact corners projectively; one tests each floor pixel's centre
//! against the screen, the other rasterises the polygon at pixel centres, so they agree but
//! for rounding (the polygon blends over the floor stored in 8-bit sRGB, the floor stage mixes
//! before storing) and a few edge pixels. Two metrics, so that a fault anywhere shows:
//! - over the screen's reflection (the ray tracer's region), the mean absolute sRGB
//!   difference, at most [`MEAN_BOUND`]: a share of pixels would count SwiftShader's drift
//!   (its coordinates, interpolated across the floor's large triangles, move by a fraction of
//!   a texel, see `tests/failure_cases.rs`), which shifts the test pattern's one-pixel lines
//!   by a pixel in up to 4% of the reflection while its mean stays small;
//! - outside it, the share of the frame's pixels whose largest channel difference exceeds 8
//!   (of 255), at most 0.5%.
//!
//! `cargo test --test floor_mapped -- --nocapture` prints both for each scene. The reflection
//! is checked to be there (geometric differs from none in thousands of pixels), so that
//! agreement is not vacuous.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{bare_room, pattern_renderer, pose, save_failure, scene_at};
use glam::Vec3;
use video_reflection::geometry::reflection_polygon;
use video_reflection::headless::render_to_rgba;
use video_reflection::{Method, Scene};
use video_reflection_lab::metrics::mean_abs_difference;
use video_reflection_lab::reference::ReferenceScene;

const SIZE: (u32, u32) = (480, 270);
const LEVEL: u8 = 8;
const SHARE_BOUND: f64 = 0.005;
/// Over the reflection: the bound `tests/every_method.rs` holds the exact methods to.
const MEAN_BOUND: f64 = 2.0;

/// Pixels of `mask` whose largest channel difference exceeds [`LEVEL`].
fn differing_in(a: &[u8], b: &[u8], mask: &[bool]) -> usize {
    (0..a.len() / 4)
        .filter(|&i| mask[i] && (0..3).any(|c| a[4 * i + c].abs_diff(b[4 * i + c]) > LEVEL))
        .count()
}

/// Pixels whose largest channel difference exceeds [`LEVEL`].
fn differing(a: &[u8], b: &[u8]) -> usize {
    differing_in(a, b, &vec![true; a.len() / 4])
}

/// The poses of `tests/texture.rs`, and three of the failure table's scenes: the screen
/// crossing the floor (the part below is clipped), the reflection partly off the floor, and
/// a 30° ramp for a floor.
fn scenes() -> Vec<(String, Scene)> {
    let poses = [
        ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
        ([-3.5, 1.2, 5.0], [0.5, 1.0, -5.0]),
        ([4.0, 3.5, 4.0], [-1.0, 0.5, -5.0]),
        ([0.5, 0.6, 2.0], [0.0, 1.0, -6.0]),
        ([-1.0, 5.0, 6.5], [0.0, 0.0, -4.0]),
        ([0.0, 0.8, 2.0], [0.0, 0.0, 0.6]),
    ];
    let mut scenes: Vec<(String, Scene)> = poses
        .iter()
        .enumerate()
        .map(|(i, &(eye, look_at))| {
            let scene = scene_at(eye, look_at);
            (format!("pose {i}"), scene)
        })
        .collect();
    let view_b = Scene::default();
    let mut crossing = view_b.clone();
    crossing.camera.look_at = Vec3::new(0.0, 0.5, -4.0);
    crossing.screen.corners.iter_mut().for_each(|c| c.y -= 2.4);
    let mut part_off = view_b.clone();
    part_off.floor.point.z = 3.5;
    part_off.floor.size.y = 7.0;
    let mut ramp = view_b.clone();
    ramp.camera = pose([0.0, 4.0, 3.0], [0.0, 1.2, 2.0]);
    let tilt = std::f32::consts::FRAC_PI_6;
    ramp.floor.normal = Vec3::new(0.0, tilt.cos(), -tilt.sin());
    scenes.push(("screen crossing the floor".into(), crossing));
    scenes.push(("reflection partly off the floor".into(), part_off));
    scenes.push(("a 30° ramp".into(), ramp));
    scenes
}

#[test]
fn in_the_floors_shader_it_draws_what_the_polygon_draws() {
    for (name, scene) in scenes() {
        let floor = scene.floor_rect().unwrap();
        let has_reflection =
            reflection_polygon(&floor, scene.camera.eye, &scene.screen.corners).is_some();
        let mut renderer = pattern_renderer(scene.clone());
        let mut draw = |method| {
            renderer.set_method(method);
            render_to_rgba(&mut renderer, SIZE).unwrap()
        };
        let (none, geometric, floor_mapped) = (
            draw(Method::NONE),
            draw(Method::GEOMETRIC),
            draw(Method::GEOMETRIC_FLOOR),
        );
        let reflected = differing(&none, &geometric);
        let region = ReferenceScene::new(&scene)
            .unwrap()
            .regions(SIZE)
            .reflection;
        let outside: Vec<bool> = region.iter().map(|&r| !r).collect();
        let area = region.iter().filter(|&&r| r).count();
        let error = mean_abs_difference(&geometric, &floor_mapped, &region);
        let share_outside =
            differing_in(&geometric, &floor_mapped, &outside) as f64 / (SIZE.0 * SIZE.1) as f64;
        println!(
            "{name}: mean difference {error:.3} over the reflection's {area} px, {:.3}% of the frame outside it differs ({reflected} px reflect the screen)",
            100.0 * share_outside
        );
        assert!(
            has_reflection && reflected > 1000,
            "{name}: too little reflection to judge"
        );
        if error > MEAN_BOUND || share_outside > SHARE_BOUND {
            let dir = save_failure(
                &format!("floor-mapped-{}", name.replace(' ', "-")),
                SIZE,
                &[("geometric", &geometric), ("floor", &floor_mapped)],
            );
            panic!(
                "{name}: mean difference {error:.3} over the reflection (bound {MEAN_BOUND}), {:.3}% of the frame outside it differs; images in {}",
                100.0 * share_outside,
                dir.display()
            );
        }
    }
}

/// With no reflection (the eye below the floor), the floor is the plain floor.
#[test]
fn with_no_reflection_the_floor_is_plain() {
    let scene = scene_at([0.0, -0.5, 6.0], [0.0, 1.0, -4.0]);
    let mut renderer = pattern_renderer(scene);
    renderer.set_method(Method::NONE);
    let none = render_to_rgba(&mut renderer, SIZE).unwrap();
    renderer.set_method(Method::GEOMETRIC_FLOOR);
    let floor_mapped = render_to_rgba(&mut renderer, SIZE).unwrap();
    assert_eq!(differing(&none, &floor_mapped), 0);
}

/// A screen lying flat, facing up: the mirror shows its back, which the polygon methods cull
/// (as the screen itself is culled from behind). The floor's stage must reflect nothing
/// either; before it checked which side the mirror sees, it drew the pattern there.
#[test]
fn a_screen_seen_from_behind_in_the_mirror_is_not_reflected() {
    let mut scene = bare_room([0.0, 2.0, 6.0], [0.0, -0.68, -4.0]);
    scene.screen.corners = [
        Vec3::new(-3.2, 3.0, -4.8),
        Vec3::new(3.2, 3.0, -4.8),
        Vec3::new(3.2, 3.0, -1.2),
        Vec3::new(-3.2, 3.0, -1.2),
    ];
    let mut renderer = pattern_renderer(scene.clone());
    let mut draw = |method| {
        renderer.set_method(method);
        render_to_rgba(&mut renderer, SIZE).unwrap()
    };
    let none = draw(Method::NONE);
    assert_eq!(differing(&none, &draw(Method::GEOMETRIC)), 0);
    assert_eq!(differing(&none, &draw(Method::GEOMETRIC_FLOOR)), 0);
    // Facing down, the same screen is reflected: the check above is not vacuous.
    scene.screen.corners.swap(0, 3);
    scene.screen.corners.swap(1, 2);
    let mut renderer = pattern_renderer(scene);
    renderer.set_method(Method::GEOMETRIC_FLOOR);
    let facing_down = render_to_rgba(&mut renderer, SIZE).unwrap();
    assert!(differing(&none, &facing_down) > 1000);
}
