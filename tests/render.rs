//! Rendering on a native software adapter (lavapipe): the methods' pixels, read back.
//!
//! Metric for "matches": per-pixel mean absolute difference of sRGB 8-bit channels, over the
//! reflected-screen region (the ray tracer's) shrunk by 3 pixels (rasterisation of the region's edges differs
//! between a mirrored render and a textured polygon). Methods are compared with each other in
//! one run on one rasteriser, never with figures from another machine; where two images of
//! the same rasteriser must be equal to the bit (the same draw reached two ways), the test
//! says so. On failure the images and their difference are written to `target/test-output/`
//! for people to look at.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{bare_room, pattern_renderer, reflection_region, renderer_showing, save_failure};
use glam::{Vec2, Vec3};
use video_reflection::headless::render_to_rgba;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::metrics::mean_abs_difference;

const SIZE: (u32, u32) = (480, 270);

fn draw(renderer: &mut Renderer, method: Method) -> Vec<u8> {
    renderer.set_method(method);
    render_to_rgba(renderer, SIZE).unwrap()
}

/// Pixels at least `margin` inside the screen's reflection, as the ray tracer finds it (not
/// the geometry under test).
fn reflection_mask(scene: &Scene, margin: usize) -> Vec<bool> {
    reflection_region(scene, SIZE, margin)
}

fn max_abs_difference(a: &[u8], b: &[u8]) -> u8 {
    a.iter()
        .zip(b)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

const POSES: [([f32; 3], [f32; 3]); 5] = [
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
    ([-3.5, 1.2, 5.0], [0.5, 1.0, -5.0]),
    ([4.0, 3.5, 4.0], [-1.0, 0.5, -5.0]),
    ([0.5, 0.6, 2.0], [0.0, 1.0, -6.0]),
    ([-1.0, 5.0, 6.5], [0.0, 0.0, -4.0]),
];

/// Mean absolute sRGB difference allowed inside the reflected screen. Measured: 0.18-0.21 on
/// both lavapipe and SwiftShader (the two differ by at most 0.01 here). Real faults are far
/// above it (tried: one reflected corner moved 2 cm gives 2.6, an affine instead of a
/// projective mapping for `geometric` 22.8).
const MATCH_THRESHOLD: f64 = 1.0;

#[test]
fn geometric_matches_stencil_inside_the_reflected_screen() {
    for (i, (eye, look_at)) in POSES.into_iter().enumerate() {
        let scene = bare_room(eye, look_at);
        let mask = reflection_mask(&scene, 3);
        let inside = mask.iter().filter(|&&m| m).count();
        assert!(
            inside > 500,
            "pose {i}: only {inside} pixels of reflection in view"
        );
        let mut renderer = pattern_renderer(scene);
        let stencil = draw(&mut renderer, Method::STENCIL);
        let geometric = draw(&mut renderer, Method::GEOMETRIC);
        let error = mean_abs_difference(&stencil, &geometric, &mask);
        println!("pose {i}: mean |stencil - geometric| = {error:.3} over {inside} pixels");
        if error > MATCH_THRESHOLD {
            let dir = save_failure(
                &format!("pose{i}"),
                SIZE,
                &[("stencil", &stencil), ("geometric", &geometric)],
            );
            panic!(
                "pose {i}: mean difference {error:.3} > {MATCH_THRESHOLD}; images in {}",
                dir.display()
            );
        }
    }
}

#[test]
fn none_shows_no_reflection() {
    let scene = Scene::default().bare();
    let mask = reflection_mask(&scene, 3);
    let mut renderer = pattern_renderer(scene.clone());
    let none = draw(&mut renderer, Method::NONE);
    let geometric = draw(&mut renderer, Method::GEOMETRIC);
    let stencil = draw(&mut renderer, Method::STENCIL);
    // The reflection is there in both methods, and not in `none`...
    assert!(mean_abs_difference(&none, &geometric, &mask) > 10.0);
    assert!(mean_abs_difference(&none, &stencil, &mask) > 10.0);
    // ...and `none` is exactly the floor a zero reflectivity gives.
    let mut matte = scene;
    matte.floor.reflectivity = 0.0;
    let mut matte_renderer = pattern_renderer(matte);
    for method in [Method::GEOMETRIC, Method::STENCIL] {
        let image = draw(&mut matte_renderer, method);
        let worst = max_abs_difference(&none, &image);
        if worst > 1 {
            let dir = save_failure(
                &format!("matte-{method}"),
                SIZE,
                &[("none", &none), (method.name(), &image)],
            );
            panic!(
                "{method} with reflectivity 0 differs from none by {worst}; images in {}",
                dir.display()
            );
        }
    }
}

#[test]
fn eye_below_the_floor_shows_no_reflection() {
    let scene = bare_room([0.0, -1.0, 5.0], [0.0, 1.0, -5.0]);
    let mut renderer = pattern_renderer(scene);
    let none = draw(&mut renderer, Method::NONE);
    for method in [Method::GEOMETRIC, Method::STENCIL] {
        let image = draw(&mut renderer, method);
        assert_eq!(
            max_abs_difference(&none, &image),
            0,
            "{method} draws something from below the floor"
        );
    }
}

#[test]
fn occluders_on_the_floor_hide_the_geometric_reflection() {
    // The default bench stands on the floor in front of the screen, over part of its
    // reflection: where the bench is drawn, no reflection may show through it.
    let scene = Scene::default();
    let mut renderer = pattern_renderer(scene.clone());
    let none = draw(&mut renderer, Method::NONE);
    let geometric = draw(&mut renderer, Method::GEOMETRIC);
    let mut no_bench = scene;
    no_bench.benches.clear();
    // Where the screen's reflection would be without the bench (the ray tracer's region
    // leaves out what the bench itself covers).
    let mask = reflection_mask(&no_bench, 1);
    let mut bare = pattern_renderer(no_bench);
    let bare_none = draw(&mut bare, Method::NONE);
    // Bench pixels: where the bench changes the `none` image.
    let bench: Vec<bool> = none
        .chunks_exact(4)
        .zip(bare_none.chunks_exact(4))
        .zip(&mask)
        .map(|((a, b), &m)| m && (0..3).any(|c| a[c].abs_diff(b[c]) > 8))
        .collect();
    let count = bench.iter().filter(|&&b| b).count();
    assert!(
        count > 100,
        "the bench covers only {count} pixels of the reflection"
    );
    let error = mean_abs_difference(&none, &geometric, &bench);
    println!("mean |none - geometric| over {count} bench pixels: {error:.3}");
    if error >= 0.5 {
        let dir = save_failure(
            "occluder",
            SIZE,
            &[("none", &none), ("geometric", &geometric)],
        );
        panic!("the reflection shows through the bench: mean difference {error:.3} over {count} pixels; images in {}", dir.display());
    }
}

#[test]
fn the_unlit_screen_shows_the_videos_srgb_values() {
    let colour = [200u8, 100, 50, 255];
    let frame: Vec<u8> = colour.iter().copied().cycle().take(4 * 64 * 36).collect();
    let mut renderer = renderer_showing(Scene::default().bare(), (64, 36), &frame);
    let scene = renderer.scene().clone();
    let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
    let centre = scene.screen.corners.iter().sum::<Vec3>() / 4.0;
    let p = scene.camera.project_to_pixels(centre, size).unwrap();
    for method in Method::all() {
        let image = draw(&mut renderer, method);
        let i = 4 * (p.y as usize * SIZE.0 as usize + p.x as usize);
        let pixel = &image[i..i + 3];
        assert!(
            pixel.iter().zip(colour).all(|(&a, b)| a.abs_diff(b) <= 1),
            "{method}: screen shows {pixel:?}, the video is {colour:?}"
        );
    }
}

/// `set_scene` keeps the meshes when only uniforms change (reflectivity, light, camera) and
/// rebuilds them when the geometry changes: either way the picture equals a renderer made
/// with that scene from the start, pixel for pixel.
#[test]
fn a_changed_scene_draws_as_a_new_renderer_would() {
    let mut reflective = Scene::default();
    reflective.floor.reflectivity = 0.9;
    reflective.light.ambient = 0.6;
    let mut moved = Scene::default();
    moved.benches[0].center.x -= 1.5;
    assert!(reflective.has_meshes_of(&Scene::default()));
    assert!(!moved.has_meshes_of(&Scene::default()));
    for changed in [reflective, moved] {
        let mut reused = pattern_renderer(Scene::default());
        reused.set_scene(changed.clone()).unwrap();
        let mut fresh = pattern_renderer(changed);
        for method in [Method::STENCIL, Method::GEOMETRIC] {
            let (a, b) = (draw(&mut reused, method), draw(&mut fresh, method));
            let largest = max_abs_difference(&a, &b);
            if largest != 0 {
                let path = save_failure("set-scene", SIZE, &[("reused", &a), ("fresh", &b)]);
                panic!(
                    "{method}: differs by up to {largest}; see {}",
                    path.display()
                );
            }
        }
    }
}

/// Start-up builds only the method drawn; the others are built between frames, one a call. A
/// method drawn on the frame that built it draws what it draws once every method is built, to
/// the bit (the same pipelines on the same rasteriser).
#[test]
fn methods_are_built_when_first_drawn_or_asked_for_and_draw_alike() {
    let count = Method::all().count();
    let mut warm = pattern_renderer(Scene::default());
    assert_eq!(warm.methods_built(), 0, "built before any frame");
    draw(&mut warm, Method::GEOMETRIC);
    assert_eq!(warm.methods_built(), 1, "only the method drawn");
    for built in 2..=count {
        assert!(warm.build_next_method());
        assert_eq!(warm.methods_built(), built);
    }
    assert!(!warm.build_next_method(), "all were built");
    for method in Method::all() {
        let mut fresh = pattern_renderer(Scene::default());
        let first = draw(&mut fresh, method);
        assert_eq!(fresh.methods_built(), 1);
        let late = draw(&mut warm, method);
        let largest = max_abs_difference(&first, &late);
        if largest != 0 {
            let path = save_failure("built-late", SIZE, &[("fresh", &first), ("warm", &late)]);
            panic!(
                "{method}: differs by up to {largest}; see {}",
                path.display()
            );
        }
    }
}
