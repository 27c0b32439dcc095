//! The render-to-texture method (`texture@…`) on the native software adapter: at full size it
//! draws what the stencil method draws, it lets nothing below the floor into the reflection,
//! and loses nothing standing on the floor near the contact line.
//!
//! Metric: the pixels whose largest sRGB channel difference exceeds [`LEVEL`], anywhere in the
//! frame, as a share of the floor's pixels (the ray tracer's: where a reflection shows). Both
//! methods rasterise the same mirrored triangles with the same cut at the floor, one into the
//! target, the other into a texture sampled at texel centres, so they differ by sRGB rounding
//! and at a few edge pixels: measured on lavapipe and SwiftShader, under 0.02% of the floor,
//! against a bound of 0.5%. Images of the same rasteriser that must be equal to the bit say
//! so. On failure the images go to `target/test-output/`.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{bare_room, pattern_renderer, save_failure, scene_at};
use glam::Vec3;
use video_reflection::headless::render_to_rgba;
use video_reflection::scene::Bench;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::reference::ReferenceScene;

const SIZE: (u32, u32) = (480, 270);
/// A largest-channel difference (of 255) above rounding and bilinear filtering at texel
/// centres, which stay under 3 on both rasterisers.
const LEVEL: u8 = 8;
const SHARE_BOUND: f64 = 0.005;

fn draw(renderer: &mut Renderer, method: Method) -> Vec<u8> {
    renderer.set_method(method);
    render_to_rgba(renderer, SIZE).unwrap()
}

fn largest_difference(a: &[u8], b: &[u8], i: usize) -> u8 {
    (0..3)
        .map(|c| a[4 * i + c].abs_diff(b[4 * i + c]))
        .max()
        .unwrap()
}

/// Pixels whose largest channel difference exceeds [`LEVEL`].
fn differing(a: &[u8], b: &[u8]) -> Vec<bool> {
    (0..a.len() / 4)
        .map(|i| largest_difference(a, b, i) > LEVEL)
        .collect()
}

fn count(mask: &[bool]) -> usize {
    mask.iter().filter(|&&m| m).count()
}

/// The stencil method's poses of `tests/render.rs`, in the full room (pillars and bench,
/// which both methods reflect), and one looking down at a pillar's foot.
const POSES: [([f32; 3], [f32; 3]); 6] = [
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
    ([-3.5, 1.2, 5.0], [0.5, 1.0, -5.0]),
    ([4.0, 3.5, 4.0], [-1.0, 0.5, -5.0]),
    ([0.5, 0.6, 2.0], [0.0, 1.0, -6.0]),
    ([-1.0, 5.0, 6.5], [0.0, 0.0, -4.0]),
    ([-2.0, 2.5, 3.0], [-4.5, 0.0, -2.0]),
];

#[test]
fn texture_at_full_size_draws_what_stencil_draws() {
    for (i, (eye, look_at)) in POSES.into_iter().enumerate() {
        let scene = scene_at(eye, look_at);
        let mut renderer = pattern_renderer(scene);
        let none = draw(&mut renderer, Method::NONE);
        let stencil = draw(&mut renderer, Method::STENCIL);
        let texture = draw(&mut renderer, Method::TEXTURE);
        let reflected = count(&differing(&stencil, &none));
        // Over the floor's pixels (the ray tracer's), where the reflection is: a fault
        // anywhere in the frame counts against them.
        let floor = ReferenceScene::new(&scene_at(eye, look_at))
            .unwrap()
            .regions(SIZE)
            .floor;
        let share = count(&differing(&stencil, &texture)) as f64 / count(&floor) as f64;
        println!(
            "pose {i}: differing pixels between stencil and texture@1: {:.3}% of the floor's {} ({reflected} px reflect something)",
            100.0 * share,
            count(&floor)
        );
        assert!(reflected > 1000, "pose {i}: too little reflection to judge");
        if share > SHARE_BOUND {
            let dir = save_failure(
                &format!("texture-pose{i}"),
                SIZE,
                &[("stencil", &stencil), ("texture", &texture)],
            );
            panic!(
                "pose {i}: {:.3}% of the floor's pixels differ > {}%; images in {}",
                100.0 * share,
                100.0 * SHARE_BOUND,
                dir.display()
            );
        }
    }
}

/// A bright block a metre across at height `y` (its centre) in front of the screen.
fn block(y: f32) -> Bench {
    Bench {
        center: Vec3::new(0.0, y, 0.0),
        size: Vec3::new(1.2, 0.6, 1.2),
        color: Vec3::new(1.0, 0.9, 0.1),
    }
}

#[test]
fn nothing_below_the_floor_leaks_into_the_reflection() {
    // Looking down at the floor: the mirror image of a block buried a metre deep would
    // stand a metre above the floor, in front of floor pixels that sample the reflection.
    let scene = bare_room([0.0, 3.0, 4.5], [0.0, 0.0, -1.5]);
    let mut buried = scene.clone();
    buried.benches.push(block(-1.0));
    let mut floating = scene.clone();
    floating.benches.push(block(1.0));

    let with_buried = draw(&mut pattern_renderer(buried), Method::TEXTURE);
    let without = draw(&mut pattern_renderer(scene.clone()), Method::TEXTURE);
    let worst = (0..without.len() / 4)
        .map(|i| largest_difference(&with_buried, &without, i))
        .max()
        .unwrap();
    if worst != 0 {
        let dir = save_failure(
            "texture-buried",
            SIZE,
            &[("with", &with_buried), ("without", &without)],
        );
        panic!(
            "a block below the floor changes the picture (by up to {worst}); images in {}",
            dir.display()
        );
    }
    // Not vacuous: where a leak would show, in front of the floor, there is room to see it.
    let none = draw(&mut pattern_renderer(scene), Method::NONE);
    let block_in_view = draw(&mut pattern_renderer(floating), Method::NONE);
    let leak_area = count(&differing(&none, &block_in_view));
    assert!(
        leak_area > 2000,
        "the block's mirror image would cover only {leak_area} px: the test shows nothing"
    );
}

#[test]
fn nothing_standing_on_the_floor_is_lost_at_the_contact_line() {
    // A block resting on the floor, seen low and close: its reflection meets it along the
    // contact line, where the cut at the floor plane runs.
    let empty = bare_room([0.0, 0.8, 3.0], [0.0, 0.0, 0.0]);
    let mut scene = empty.clone();
    scene.benches = vec![block(0.3)];
    let floor_alone = draw(&mut pattern_renderer(empty), Method::NONE);
    let mut renderer = pattern_renderer(scene);
    let none = draw(&mut renderer, Method::NONE);
    let stencil = draw(&mut renderer, Method::STENCIL);
    let texture = draw(&mut renderer, Method::TEXTURE);
    let block_itself = differing(&none, &floor_alone);
    let reflected = differing(&stencil, &none);
    let lost = differing(&stencil, &texture);
    // In each column through the block, the rows just below its bottom edge: the mirrored
    // block begins there.
    let (width, height) = (SIZE.0 as usize, SIZE.1 as usize);
    let mut checked = 0;
    for x in width / 2 - 40..width / 2 + 40 {
        let Some(bottom) = (0..height).rev().find(|&y| block_itself[y * width + x]) else {
            continue;
        };
        for y in bottom + 1..(bottom + 7).min(height) {
            let at = y * width + x;
            assert!(
                reflected[at],
                "({x}, {y}): stencil shows no mirrored block below the contact line"
            );
            checked += 1;
            if lost[at] {
                let dir = save_failure(
                    "texture-contact",
                    SIZE,
                    &[("stencil", &stencil), ("texture", &texture)],
                );
                panic!(
                    "({x}, {y}), below the contact line, differs from stencil; images in {}",
                    dir.display()
                );
            }
        }
    }
    assert!(checked > 200, "only {checked} contact-line pixels found");
}

#[test]
fn switching_away_and_back_draws_the_same_picture() {
    // The method left frees its target; drawn again, it makes a new one of the right size.
    let mut renderer = pattern_renderer(Scene::default());
    let first = draw(&mut renderer, Method::TEXTURE);
    draw(&mut renderer, Method::GEOMETRIC);
    let again = draw(&mut renderer, Method::TEXTURE);
    assert!(
        first == again,
        "texture@1 draws another picture after a switch"
    );
}
