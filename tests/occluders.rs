//! `geometric-occluders`: which objects it mirrors (on the CPU, judged by the ray tracer), and
//! what it draws (on the native software adapter, against `stencil` and `geometric`).
//!
//! Selection: an object whose mirror image hides a pixel of the screen's reflection must be
//! selected, in random rooms seen from random poses. The judge is the ray tracer
//! (`ReferenceScene::objects_hiding_the_reflection`), at pixel centres.
//!
//! Pixels: over the reflection region (the ray tracer's mask), the share of pixels whose
//! largest sRGB channel difference with `stencil` exceeds [`LEVEL`]. Both draw the same
//! mirrored triangles with the same cuts, `stencil` the mirrored screen where this method draws
//! the polygon; they differ by rounding, at the polygon's edge pixels and, on SwiftShader, along
//! the floor's tile edges (its floor coordinates, interpolated across the floor's large
//! triangles, drift by a fraction of a pixel, and this method blends in the floor at the point
//! it computes): measured 0.000% of the region on lavapipe and up to 2.0% on SwiftShader,
//! against a bound of 3%, or half of what `geometric` misses where that is less.
//! `geometric`, which misses the occluders, differs there in 5% to 47% of it (over 4% is
//! checked in each scene, so that the comparison is not vacuous), so a fault that loses half
//! of the occluders' images fails in every scene. Where nothing is selected the method is `geometric`, to the bit.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{bare_room, pattern_renderer, pose, save_failure, scene_at};
use glam::Vec3;
use proptest::prelude::*;
use video_reflection::geometry::OccluderVolume;
use video_reflection::headless::render_to_rgba;
use video_reflection::scene::{Bench, Pillar};
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::reference::ReferenceScene;

const SIZE: (u32, u32) = (480, 270);
/// A largest-channel difference (of 255) above rounding, which stays under 3 on both
/// rasterisers away from edges.
const LEVEL: u8 = 8;
const SHARE_BOUND: f64 = 0.03;

/// The objects (numbered as `SceneMeshes::objects`) that the method mirrors for `scene`.
fn selected(scene: &Scene) -> Vec<usize> {
    let floor = scene.floor_rect().unwrap();
    let Some(volume) =
        OccluderVolume::for_reflection(&floor, scene.camera.eye, &scene.screen.corners)
    else {
        return vec![];
    };
    let meshes = scene.meshes();
    (0..meshes.objects.len())
        .filter(|&i| volume.may_hold(&meshes.objects[i].bounds))
        .collect()
}

fn hiding(scene: &Scene, size: (u32, u32)) -> Vec<usize> {
    let traced = ReferenceScene::new(scene).unwrap();
    traced
        .objects_hiding_the_reflection(size)
        .into_iter()
        .collect()
}

/// The paper's views in the default room select the bench alone (objects 0-2 are the walls,
/// 3 the bench, 4-7 the pillars), and the ray tracer sees its mirror image hide part of the
/// reflection in both: the judge of the property test below does find what it looks for.
#[test]
fn in_the_paper_views_only_the_bench_is_mirrored() {
    for (eye, look_at) in video_reflection::scene::PAPER_VIEWS.map(|(_, e, l)| (e, l)) {
        let scene = scene_at(eye, look_at);
        assert_eq!(selected(&scene), vec![3], "from {eye:?}");
        assert_eq!(hiding(&scene, (160, 90)), vec![3], "from {eye:?}");
    }
}

prop_compose! {
    fn bench()(x in -5.0f32..5.0, z in -6.5f32..6.0, w in 0.2f32..3.0, h in 0.1f32..2.0,
               d in 0.2f32..2.0) -> Bench {
        Bench {
            center: Vec3::new(x, 0.0, z),
            size: Vec3::new(w, h, d),
            color: Vec3::new(0.9, 0.6, 0.2),
        }
    }
}

prop_compose! {
    fn pillar()(x in -5.5f32..5.5, z in -6.5f32..6.5, radius in 0.1f32..0.6,
                height in 0.3f32..6.0) -> Pillar {
        Pillar {
            base: Vec3::new(x, 0.0, z),
            radius,
            height,
            color: Vec3::new(0.6, 0.6, 0.5),
        }
    }
}

prop_compose! {
    fn room()(eye in (-5.5f32..5.5, 0.1f32..5.0, -6.0f32..6.5),
              look_at in (-6.0f32..6.0, 0.0f32..4.0, -7.0f32..7.0),
              benches in prop::collection::vec(bench(), 0..4),
              pillars in prop::collection::vec(pillar(), 0..4)) -> Scene {
        let mut scene = Scene {
            benches,
            pillars,
            vertex_budget: 2_000,
            ..Scene::default()
        };
        scene.camera.eye = Vec3::new(eye.0, eye.1, eye.2);
        scene.camera.look_at = Vec3::new(look_at.0, look_at.1, look_at.2);
        scene
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Never skip an object whose mirror image hides a pixel of the reflection.
    #[test]
    fn every_object_hiding_the_reflection_is_selected(scene in room()) {
        prop_assume!(scene.validate().is_ok());
        let selected = selected(&scene);
        for object in hiding(&scene, (160, 90)) {
            prop_assert!(
                selected.contains(&object),
                "object {object} hides part of the reflection but is not selected ({selected:?})"
            );
        }
    }
}

fn draw(renderer: &mut Renderer, method: Method) -> Vec<u8> {
    renderer.set_method(method);
    render_to_rgba(renderer, SIZE).unwrap()
}

/// Pixels of `mask` whose largest channel difference exceeds [`LEVEL`].
fn differing(a: &[u8], b: &[u8], mask: &[bool]) -> usize {
    (0..a.len() / 4)
        .filter(|&i| mask[i] && (0..3).any(|c| a[4 * i + c].abs_diff(b[4 * i + c]) > LEVEL))
        .count()
}

/// Scenes where an object's mirror image hides part of the reflection, each with what it
/// shows: the paper's view (a), the failure table's bench standing on the reflection (and the
/// same with a box in front hiding part of its mirror image), a shelf
/// under the screen that reaches into the wall (the part beyond the screen's plane must stay
/// hidden), a pillar's foot seen from beside it, a half-buried block, and the benchmark's
/// crowded room (the bench's mirror image in front of the pillars').
fn hidden_reflections() -> Vec<(&'static str, Scene)> {
    let bench = |center: [f32; 3], size: [f32; 3]| Bench {
        center: Vec3::from(center),
        size: Vec3::from(size),
        color: Vec3::new(0.9, 0.6, 0.2),
    };
    let mut standing = bare_room([0.0, 2.0, 6.0], [0.0, 0.24, -4.0]);
    standing.benches = vec![bench([0.0, 0.0, -2.5], [2.4, 0.6, 0.4])];
    let mut shelf = bare_room([0.0, 2.0, 6.0], [0.0, 0.24, -4.0]);
    shelf.benches = vec![bench([0.0, 0.0, -6.9], [2.0, 1.6, 0.4])];
    let mut pillar = bare_room([-1.0, 1.0, 3.0], [0.0, 0.5, -6.0]);
    pillar.pillars = vec![Pillar {
        base: Vec3::new(-0.3, 0.0, -3.0),
        radius: 0.3,
        height: 6.0,
        color: Vec3::new(0.62, 0.58, 0.52),
    }];
    let mut behind_a_box = standing.clone();
    behind_a_box
        .benches
        .push(bench([0.6, 0.0, 1.0], [1.0, 0.9, 0.3]));
    let mut buried = bare_room([0.0, 2.0, 6.0], [0.0, 0.24, -4.0]);
    buried.benches = vec![bench([1.0, -0.4, -3.0], [2.0, 1.0, 1.0])];
    vec![
        ("view (a)", scene_at([0.0, 0.8, 2.0], [0.0, 0.0, 0.6])),
        ("a bench on the reflection", standing),
        ("the same, behind a box", behind_a_box),
        ("a shelf into the wall", shelf),
        ("a pillar", pillar),
        ("a half-buried block", buried),
        (
            "every object in the reflection",
            Scene {
                camera: pose([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
                ..video_reflection_lab::bench::room(true)
            },
        ),
    ]
}

#[test]
fn it_draws_what_stencil_draws_over_the_reflection() {
    for (name, scene) in hidden_reflections() {
        let region = ReferenceScene::new(&scene)
            .unwrap()
            .regions(SIZE)
            .reflection;
        let area = region.iter().filter(|&&r| r).count();
        let mut renderer = pattern_renderer(scene);
        let stencil = draw(&mut renderer, Method::STENCIL);
        let geometric = draw(&mut renderer, Method::GEOMETRIC);
        let occluders = draw(&mut renderer, Method::GEOMETRIC_OCCLUDERS);
        let share = |image: &[u8]| differing(&stencil, image, &region) as f64 / area as f64;
        let (missed, left) = (share(&geometric), share(&occluders));
        println!(
            "{name}: {area} px of reflection; differing from stencil: geometric {:.2}%, geometric-occluders {:.3}%",
            100.0 * missed,
            100.0 * left
        );
        assert!(
            missed > 0.04,
            "{name}: geometric differs from stencil in only {:.2}% of the reflection: nothing hides it",
            100.0 * missed
        );
        // Half of what `geometric` misses, where that is less than the bound: then a fault
        // that loses even half of the occluders' images fails in every scene, the scene where
        // `geometric` misses least (about 5%, the shelf) included.
        let bound = SHARE_BOUND.min(missed / 2.0);
        if left > bound {
            let dir = save_failure(
                &format!("occluders-{}", name.replace(' ', "-")),
                SIZE,
                &[("stencil", &stencil), ("occluders", &occluders)],
            );
            panic!(
                "{name}: {:.3}% of the reflection differs from stencil > {:.2}%; images in {}",
                100.0 * left,
                100.0 * bound,
                dir.display()
            );
        }
    }
}

/// With nothing to mirror (the bare room, or the room with its pillars, which stand beside the
/// reflection, from view (b)), the frame is the geometric method's.
#[test]
fn with_nothing_to_mirror_it_draws_what_geometric_draws() {
    for (name, scene) in [
        (
            "pillars, view (b)",
            Scene {
                benches: vec![],
                ..scene_at([0.0, 2.0, 6.0], [0.0, 1.4, -4.0])
            },
        ),
        (
            "bare, from the side",
            bare_room([-3.5, 1.2, 5.0], [0.5, 1.0, -5.0]),
        ),
        (
            "bare, from above",
            bare_room([-1.0, 5.0, 6.5], [0.0, 0.0, -4.0]),
        ),
    ] {
        assert_eq!(selected(&scene), Vec::<usize>::new(), "{name}");
        let mut renderer = pattern_renderer(scene);
        let geometric = draw(&mut renderer, Method::GEOMETRIC);
        let occluders = draw(&mut renderer, Method::GEOMETRIC_OCCLUDERS);
        assert!(geometric == occluders, "{name}: the images differ");
    }
}

/// Outside the reflection (the rest of the floor, and everything standing in front of the
/// reflection, the real bench among them), the picture is the geometric method's: the
/// occluders are drawn only where the floor shows the reflection.
#[test]
fn outside_the_reflection_the_picture_is_the_geometric_methods() {
    for (name, scene) in hidden_reflections().into_iter().take(3) {
        let regions = ReferenceScene::new(&scene).unwrap().regions(SIZE);
        let outside: Vec<bool> = regions.reflection.iter().map(|&r| !r).collect();
        let mut renderer = pattern_renderer(scene);
        let geometric = draw(&mut renderer, Method::GEOMETRIC);
        let occluders = draw(&mut renderer, Method::GEOMETRIC_OCCLUDERS);
        let px = outside.iter().filter(|&&o| o).count();
        let differ = differing(&geometric, &occluders, &outside);
        println!("{name}: {differ} of {px} px outside the reflection differ");
        // The polygon's edge pixels, at most: a few per row it crosses.
        if differ * 500 >= px {
            let dir = save_failure(
                &format!("occluders-outside-{}", name.replace(' ', "-")),
                SIZE,
                &[("geometric", &geometric), ("occluders", &occluders)],
            );
            panic!(
                "{name}: {differ} of {px} px differ; images in {}",
                dir.display()
            );
        }
    }
}
