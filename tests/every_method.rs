//! Every method of the registry, held in pixels to what it claims. The claims are listed here,
//! by name, and `every_method_in_the_registry_has_a_claim` fails for a method added to the
//! registry without one, so that no method ships untested.
//!
//! The judge is the lab's ray tracer (`ReferenceScene`), not the code under test: its image is
//! the truth, and its `regions` say which pixels show the screen's reflection (the mask every
//! bound is taken over, shrunk by [`EDGE`] pixels, where a ray through a pixel centre and a
//! rasterised edge may disagree). The floor is a perfect mirror (reflectivity 1) unless a claim
//! says otherwise, so that an error in the reflection reaches the pixels undiluted.
//!
//! Metric: the mean absolute difference of the sRGB channels (0-255) over the mask. Every
//! figure is printed (`cargo test --test every_method -- --nocapture`); docs/tests.md gives
//! them for both rasterisers and says why each bound has room for the other CPU's.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{
    bare_room, pattern_renderer, reflection_region, sample_scene, save_failure, scene_at, PATTERN,
};
use glam::{Vec2, Vec3};
use video_reflection::geometry::Camera;
use video_reflection::headless::render_to_rgba;
use video_reflection::scene::Bench;
use video_reflection::{Method, Scene};
use video_reflection_lab::bench::sweep::with_mirrors;
use video_reflection_lab::metrics::{eroded, mean_abs_difference};
use video_reflection_lab::reference::{opaque_srgb, ReferenceScene, VideoFrame};
use video_reflection_lab::test_pattern;

/// What a method claims to draw, and so what it is tested against.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Claim {
    /// The floor alone: the matte floor's truth, wherever the mirror would show the screen.
    NoReflection,
    /// The exact mirror image of the screen, in the bare room; with `full_room`, also in the
    /// full room, where pillars and the bench are reflected too (or hide the screen's image),
    /// and beside a block sunk into the floor, of which only what stands above is reflected.
    Exact { full_room: bool },
    /// Exact only for a level camera, where the paper's equations hold; from a pitched camera,
    /// wrong by far more than the exact methods' bound.
    ExactOnlyWhenLevel,
    /// The paper's texture mapping: (u, v) given at the reflected corners and interpolated
    /// affinely over the floor, a fan of triangles from the first corner. It is what
    /// [`affine_model`] computes, and that is wrong everywhere: the map from the floor to the
    /// mirrored screen is a central projection between planes that are not parallel.
    AffineOnTheFloor,
    /// The mirror drawn at `scale` times the drawing's width and height (in the square test
    /// view), sampled bilinearly: nearer the stencil image drawn at that scale than at any
    /// other of [`SCALES`].
    Resolution { scale: f32 },
    /// As `Resolution` on a mirror; on a rough floor a blur of that, the same picture softer.
    BlursOnRoughFloor { scale: f32 },
}

/// The claim of each method of the registry, by name.
fn claim(method: Method) -> Option<Claim> {
    use Claim::*;
    Some(match method.name() {
        "none" => NoReflection,
        // `texture@1-footprint` is `texture@1` on a mirror.
        "stencil" | "texture@1" | "texture@1-footprint" | "geometric-occluders" => {
            Exact { full_room: true }
        }
        "geometric" | "geometric-floor" => Exact { full_room: false },
        "geometric-paper" => ExactOnlyWhenLevel,
        "geometric-affine" => AffineOnTheFloor,
        "texture@0.5" => Resolution { scale: 0.5 },
        "texture@0.25" => Resolution { scale: 0.25 },
        // In the 512x512 test view these squares are scales 1 and 1/2 of the drawing.
        "texture@512" => Resolution { scale: 1.0 },
        "texture@256" => Resolution { scale: 0.5 },
        "texture@256-kawase" => BlursOnRoughFloor { scale: 0.5 },
        _ => return None,
    })
}

/// The methods of the registry that make `claim`, which must be some.
fn methods_claiming(matches: impl Fn(Claim) -> bool) -> Vec<(Method, Claim)> {
    let methods: Vec<(Method, Claim)> = Method::all()
        .filter_map(|m| claim(m).map(|c| (m, c)))
        .filter(|&(_, c)| matches(c))
        .collect();
    assert!(!methods.is_empty(), "no method makes this claim");
    methods
}

const SIZE: (u32, u32) = (480, 270);
/// Pixels this close to the reflection's edge are left out of every mask.
const EDGE: usize = 3;

/// Mean absolute sRGB difference allowed over the reflection for an exact method (and for the
/// affine method against its model). Measured 0.11-0.21 on lavapipe and 0.15-0.96 on
/// SwiftShader (the tracer's bilinear video against the GPU's; `geometric-floor`'s per-pixel
/// map is the worst on SwiftShader), so the bound leaves more room above the worst than the
/// two rasterisers differ by. Faults are far above it: a mapping one texel off or a corner
/// moved 2 cm give several levels, swapped corners or an affine map tens.
const EXACT_BOUND: f64 = 2.0;
/// The least error a method that is meant to be wrong must show there. Measured 47-72 (the
/// affine map, the printed equations from a pitched camera) on both rasterisers.
const WRONG_AT_LEAST: f64 = 4.0 * EXACT_BOUND;

/// Level: the reflected screen is parallel to the image plane. Pitched: from high up.
const LEVEL: ([f32; 3], [f32; 3]) = ([0.0, 1.0, 6.0], [0.0, 1.0, -4.0]);
const PITCHED: [([f32; 3], [f32; 3]); 2] = [
    ([-1.0, 5.0, 6.5], [0.0, 0.0, -4.0]),
    ([0.0, 3.5, 5.0], [0.0, 0.5, -4.0]),
];
/// Poses for the exact claims: the paper's view (b), from the side, low and close, high.
const POSES: [([f32; 3], [f32; 3]); 4] = [
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
    ([-3.5, 1.2, 5.0], [0.5, 1.0, -5.0]),
    ([0.5, 0.6, 2.0], [0.0, 1.0, -6.0]),
    ([-1.0, 5.0, 6.5], [0.0, 0.0, -4.0]),
];

fn mirror(mut scene: Scene) -> Scene {
    scene.floor.reflectivity = 1.0;
    scene
}

fn pattern() -> Vec<u8> {
    test_pattern::frame_rgba(37, PATTERN.0, PATTERN.1)
}

/// The ray tracer's image of `scene` showing [`pattern`].
fn truth(scene: &Scene, size: (u32, u32)) -> Vec<u8> {
    let rgba = pattern();
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &rgba,
    };
    ReferenceScene::new(scene).unwrap().render(size, &video)
}

/// The ray tracer's pixels showing the screen's reflection, [`EDGE`] pixels in from its edge.
fn reflection_mask(scene: &Scene, size: (u32, u32)) -> Vec<bool> {
    reflection_region(scene, size, EDGE)
}

fn pixels_in(mask: &[bool]) -> usize {
    mask.iter().filter(|&&m| m).count()
}

fn draw(scene: &Scene, method: Method, size: (u32, u32)) -> Vec<u8> {
    let mut renderer = pattern_renderer(scene.clone());
    renderer.set_method(method);
    render_to_rgba(&mut renderer, size).unwrap()
}

/// `method`'s mean error against the truth over the screen's reflection in `scene`, with the
/// mask's size; saves the images when `bound` says it failed.
fn error_against_truth(scene: &Scene, method: Method, name: &str) -> (f64, usize) {
    let mask = reflection_mask(scene, SIZE);
    let inside = pixels_in(&mask);
    assert!(
        inside > 2000,
        "{name}: only {inside} px of reflection in view"
    );
    let expected = truth(scene, SIZE);
    let drawn = draw(scene, method, SIZE);
    let error = mean_abs_difference(&expected, &drawn, &mask);
    println!("{method} {name}: mean |truth - drawn| = {error:.3} over {inside} px");
    if error > EXACT_BOUND {
        save_failure(
            &format!("every-method-{}-{name}", method.name().replace('@', "")),
            SIZE,
            &[("truth", &expected), ("drawn", &drawn)],
        );
    }
    (error, inside)
}

#[test]
fn every_method_in_the_registry_has_a_claim() {
    let missing: Vec<&str> = Method::all()
        .filter(|&m| claim(m).is_none())
        .map(Method::name)
        .collect();
    assert!(
        missing.is_empty(),
        "no pixel test says what these methods draw: {missing:?} (add a claim in tests/every_method.rs)"
    );
}

#[test]
fn methods_that_reflect_nothing_draw_the_matte_floor() {
    let scene = Scene::default().bare();
    let mut matte = scene.clone();
    matte.floor.reflectivity = 0.0;
    let mask = reflection_mask(&scene, SIZE);
    let matte_truth = truth(&matte, SIZE);
    // Not vacuous: the mirror changes these pixels.
    let reflecting = mean_abs_difference(&matte_truth, &truth(&scene, SIZE), &mask);
    assert!(
        reflecting > 10.0,
        "the reflection changes only {reflecting:.2}"
    );
    for (method, _) in methods_claiming(|c| c == Claim::NoReflection) {
        let drawn = draw(&scene, method, SIZE);
        let error = mean_abs_difference(&matte_truth, &drawn, &mask);
        println!("{method}: mean |matte truth - drawn| = {error:.3} (the mirror: {reflecting:.1})");
        assert!(
            error <= EXACT_BOUND,
            "{method} is not the matte floor: {error:.3} > {EXACT_BOUND}"
        );
    }
}

/// `scene` with a block sunk into the floor between the eye and the screen's reflection, 0.1 m
/// of it above: the mirrored passes must cut away the 0.9 m below, whose mirror image would
/// otherwise stand on the floor and hide much of the reflection behind it (culling cannot
/// drop a block that crosses the floor).
fn with_buried_block(mut scene: Scene) -> Scene {
    scene.benches.push(Bench {
        // `center` is the middle of its base: the block spans heights -0.9 to 0.1.
        center: Vec3::new(0.0, -0.9, 3.5),
        size: Vec3::new(2.0, 1.0, 0.6),
        color: Vec3::new(1.0, 0.9, 0.1),
    });
    scene
}

/// Each method that claims the exact mirror, against the truth in the rooms `rooms_of(eye,
/// look_at, full_room)` gives from each of `poses` (`full_room`: the method claims the full
/// room), its images named `{prefix}{room}-pose{i}`: every case over [`EXACT_BOUND`]. Only
/// `may_decline` may decline a room, which is then skipped; any other that declines fails.
fn exact_failures(
    poses: &[([f32; 3], [f32; 3])],
    prefix: &str,
    may_decline: Option<Method>,
    rooms_of: impl Fn([f32; 3], [f32; 3], bool) -> Vec<(&'static str, Scene)>,
) -> Vec<String> {
    let mut failures = Vec::new();
    for (method, claim) in methods_claiming(|c| matches!(c, Claim::Exact { .. })) {
        let full_room = claim == Claim::Exact { full_room: true };
        for (i, &(eye, look_at)) in poses.iter().enumerate() {
            for (room, scene) in rooms_of(eye, look_at, full_room) {
                if let Some(why) = method.declines(&scene) {
                    assert_eq!(Some(method), may_decline, "{method} declines: {why}");
                    continue;
                }
                let name = format!("{prefix}{room}-pose{i}");
                let (error, _) = error_against_truth(&scene, method, &name);
                if error > EXACT_BOUND {
                    failures.push(format!("{method}, {room} room, pose {i}: {error:.3}"));
                }
            }
        }
    }
    failures
}

#[test]
fn exact_methods_draw_the_ray_traced_mirror() {
    let failures = exact_failures(&POSES, "", None, |eye, look_at, full_room| {
        let mut rooms = vec![("bare", mirror(bare_room(eye, look_at)))];
        if full_room {
            rooms.push(("full", mirror(scene_at(eye, look_at))));
            rooms.push(("buried", mirror(with_buried_block(bare_room(eye, look_at)))));
        }
        rooms
    });
    assert!(
        failures.is_empty(),
        "over {EXACT_BOUND} from the truth (images in target/test-output/): {failures:#?}"
    );
}

/// Poses in the showroom: the file's own camera, and low from the left.
const SHOWROOM_POSES: [Option<([f32; 3], [f32; 3])>; 2] =
    [None, Some(([-1.8, 1.1, 3.6], [0.4, 0.6, -3.0]))];

/// A glTF scene of ours, read as a user's file is: the showroom (www/scenes/showroom.glb),
/// whose three stands hide parts of the main screen's reflection (it has a second screen on
/// the left wall). The methods that claim the full room draw it as the truth traced on the
/// file's own triangles; those that reflect the screens alone draw them over the stands'
/// mirror images, and miss by more than a wrong method must (so the test sees what the stands
/// hide). Measured 0.15-0.16 on lavapipe and 0.31-0.40 on SwiftShader for `stencil`,
/// `texture@1` and `geometric-occluders` (bound [`EXACT_BOUND`]), 26-29 for `geometric` (at
/// least [`WRONG_AT_LEAST`]); the truth traced with back faces for front ones puts the exact
/// methods at 7.8. `geometric-floor` declines the showroom's two screens.
#[test]
fn exact_methods_draw_a_gltf_scene_as_the_truth_traced_on_its_triangles() {
    let (showroom, _) = sample_scene("showroom.glb");
    let mut failures = Vec::new();
    for (i, chosen) in SHOWROOM_POSES.iter().enumerate() {
        let mut scene = mirror(showroom.clone());
        if let Some((eye, look_at)) = chosen {
            scene.camera = Camera {
                eye: Vec3::from(*eye),
                look_at: Vec3::from(*look_at),
                ..scene.camera
            };
        }
        let hiding = ReferenceScene::new(&scene)
            .unwrap()
            .objects_hiding_the_reflection(SIZE);
        assert!(!hiding.is_empty(), "pose {i}: nothing hides the reflection");
        for (method, claim) in methods_claiming(|c| matches!(c, Claim::Exact { .. })) {
            // The showroom has two screens, which the floor's shader cannot map.
            if let Some(why) = method.declines(&scene) {
                assert_eq!(method, Method::GEOMETRIC_FLOOR, "{method} declines: {why}");
                continue;
            }
            let (error, _) = error_against_truth(&scene, method, &format!("showroom-pose{i}"));
            if claim == (Claim::Exact { full_room: true }) {
                if error > EXACT_BOUND {
                    failures.push(format!("{method}, pose {i}: {error:.3} > {EXACT_BOUND}"));
                }
            } else if error < WRONG_AT_LEAST {
                failures.push(format!(
                    "{method}, pose {i}: only {error:.3} off, under {WRONG_AT_LEAST}, though it draws the screen over the stands' images"
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "the showroom (images in target/test-output/): {failures:#?}"
    );
}

/// The showroom's walls carry two base colour images of the file (soft panels, soft tiles).
/// Where the eye sees a wall, directly (every method draws it; `none` here) or in the mirror
/// floor (the methods that draw the full room), it is drawn as the truth samples the image:
/// the file's colour factor times the texel, lit. The masks are the pixels showing a textured
/// object, [`EDGE`] in from their edges. Not vacuous: the truth without the images differs
/// there by far more than the bound. Measured 0.14-0.16 (lavapipe) and 0.16-0.18 (SwiftShader)
/// against 11.3-11.4 without the images; the solids' shader sampling no image fails at 11.2-11.4.
#[test]
fn textured_walls_are_drawn_as_the_truth_samples_their_images() {
    let (showroom, _) = sample_scene("showroom.glb");
    let scene = mirror(showroom);
    let solids = scene.imported.clone().expect("a glTF scene");
    let drawn_objects: Vec<_> = solids
        .objects
        .iter()
        .filter(|o| !o.indices.is_empty())
        .collect();
    let textured: Vec<bool> = drawn_objects
        .iter()
        .map(|o| o.vertices.iter().any(|v| v.image != 0))
        .collect();
    assert!(
        textured.iter().filter(|&&t| t).count() >= 3 && solids.images.len() == 2,
        "the showroom's three walls show its two images"
    );
    let reference = ReferenceScene::new(&scene).unwrap();
    let on_floor = reference.regions(SIZE).floor;
    let showing_an_image: Vec<bool> = reference
        .objects_seen(SIZE)
        .iter()
        .map(|seen| seen.is_some_and(|o| textured[o]))
        .collect();
    let mask = |floor: bool| {
        let wanted: Vec<bool> = showing_an_image
            .iter()
            .zip(&on_floor)
            .map(|(&image, &f)| image && f == floor)
            .collect();
        eroded(&wanted, SIZE, EDGE)
    };
    let (direct, reflected) = (mask(false), mask(true));
    let expected = truth(&scene, SIZE);
    let mut untextured = scene.clone();
    untextured.imported = Some(std::sync::Arc::new(
        video_reflection::scene::ImportedSolids {
            objects: solids
                .objects
                .iter()
                .map(|o| video_reflection::scene::ImportedObject {
                    vertices: o
                        .vertices
                        .iter()
                        .map(|v| video_reflection::scene::MeshVertex { image: 0, ..*v })
                        .collect(),
                    ..o.clone()
                })
                .collect(),
            images: Vec::new(),
        },
    ));
    let plain = truth(&untextured, SIZE);
    let mut failures = Vec::new();
    let full_room = methods_claiming(|c| c == Claim::Exact { full_room: true });
    let cases = std::iter::once((Method::NONE, "seen directly", &direct)).chain(
        full_room
            .iter()
            .filter(|(m, _)| *m != Method::GEOMETRIC_OCCLUDERS)
            .map(|&(m, _)| (m, "in the floor", &reflected)),
    );
    for (method, where_, mask) in cases {
        let inside = pixels_in(mask);
        assert!(inside > 2000, "{where_}: only {inside} px show an image");
        let without_images = mean_abs_difference(&expected, &plain, mask);
        assert!(
            without_images > WRONG_AT_LEAST,
            "{where_}: the images change only {without_images:.2}"
        );
        let drawn = draw(&scene, method, SIZE);
        let error = mean_abs_difference(&expected, &drawn, mask);
        println!("{method} {where_}: mean |truth - drawn| = {error:.3} over {inside} px (without the images: {without_images:.2})");
        if error > EXACT_BOUND {
            save_failure(
                &format!("textured-{}", method.name().replace('@', "")),
                SIZE,
                &[("truth", &expected), ("drawn", &drawn)],
            );
            failures.push(format!("{method} {where_}: {error:.3} > {EXACT_BOUND}"));
        }
    }
    assert!(
        failures.is_empty(),
        "the textured walls (images in target/test-output/): {failures:#?}"
    );
}

#[test]
fn level_only_methods_are_exact_when_level_and_wrong_when_pitched() {
    for (method, _) in methods_claiming(|c| c == Claim::ExactOnlyWhenLevel) {
        let (level, _) = error_against_truth(&mirror(bare_room(LEVEL.0, LEVEL.1)), method, "level");
        assert!(
            level <= EXACT_BOUND,
            "{method} from a level camera: {level:.3} > {EXACT_BOUND}"
        );
        for (i, &(eye, look_at)) in PITCHED.iter().enumerate() {
            let scene = mirror(bare_room(eye, look_at));
            let (pitched, _) = error_against_truth(&scene, method, &format!("pitched{i}"));
            assert!(
                pitched >= WRONG_AT_LEAST,
                "{method} from pitched camera {i}: {pitched:.3}, where it is meant to be wrong by at least {WRONG_AT_LEAST}"
            );
        }
    }
}

/// The scales the resolution claims choose among.
const SCALES: [f32; 3] = [1.0, 0.5, 0.25];
/// The square view of the resolution claims, where a square target is a plain scale.
const SQUARE: (u32, u32) = (512, 512);

/// `image` (`size`) resampled to [`SQUARE`] as a texture is sampled: bilinearly, on linear
/// values, with clamp-to-edge, at each output pixel's centre.
fn upsampled(image: &[u8], size: (u32, u32)) -> Vec<u8> {
    let frame = VideoFrame {
        width: size.0,
        height: size.1,
        rgba: image,
    };
    let (w, h) = SQUARE;
    (0..w * h)
        .flat_map(|i| {
            let uv = Vec2::new(
                ((i % w) as f32 + 0.5) / w as f32,
                ((i / w) as f32 + 0.5) / h as f32,
            );
            opaque_srgb(frame.sample(uv))
        })
        .collect()
}

/// The stencil method's mirror drawn at each of [`SCALES`] and resampled to [`SQUARE`]: what
/// a reflection drawn at that scale looks like.
fn stencil_at_scales(scene: &Scene) -> Vec<(f32, Vec<u8>)> {
    SCALES
        .iter()
        .map(|&scale| {
            let side = (SQUARE.0 as f32 * scale).round() as u32;
            let small = draw(scene, Method::STENCIL, (side, side));
            (scale, upsampled(&small, (side, side)))
        })
        .collect()
}

/// The scale whose stencil image is nearest `drawn` over `mask`, checked against `scale`:
/// its error within `bound` and every other scale's at least 1.5 times it.
fn check_resolution(
    method: Method,
    scale: f32,
    drawn: &[u8],
    references: &[(f32, Vec<u8>)],
    mask: &[bool],
) {
    let errors: Vec<(f32, f64)> = references
        .iter()
        .map(|(s, image)| (*s, mean_abs_difference(image, drawn, mask)))
        .collect();
    println!("{method}: mean difference from the stencil image at each scale {errors:?}");
    let own = errors.iter().find(|(s, _)| *s == scale).unwrap().1;
    for &(other, error) in errors.iter().filter(|(s, _)| *s != scale) {
        assert!(
            error >= 1.5 * own,
            "{method} claims scale {scale} ({own:.3} from it), but is {error:.3} from scale {other}"
        );
    }
}

#[test]
fn texture_sizes_draw_the_mirror_at_their_resolution() {
    let scene = mirror(bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]));
    let mask = reflection_mask(&scene, SQUARE);
    assert!(pixels_in(&mask) > 10_000);
    let references = stencil_at_scales(&scene);
    for (method, claim) in methods_claiming(|c| {
        matches!(
            c,
            Claim::Resolution { .. } | Claim::BlursOnRoughFloor { .. }
        )
    }) {
        let (Claim::Resolution { scale } | Claim::BlursOnRoughFloor { scale }) = claim else {
            unreachable!()
        };
        let drawn = draw(&scene, method, SQUARE);
        check_resolution(method, scale, &drawn, &references, &mask);
    }
}

/// Mean absolute difference between horizontally neighbouring pixels, both in `mask`: how much
/// detail the picture holds there.
fn sharpness(image: &[u8], width: usize, mask: &[bool]) -> f64 {
    let (mut sum, mut count) = (0u64, 0u64);
    for i in 0..mask.len() - 1 {
        if mask[i] && mask[i + 1] && (i + 1) % width != 0 {
            sum += (0..3)
                .map(|c| u64::from(image[4 * i + c].abs_diff(image[4 * i + 4 + c])))
                .sum::<u64>();
            count += 3;
        }
    }
    sum as f64 / count as f64
}

/// The picture's mean sRGB colour over `mask`.
fn mean_colour(image: &[u8], mask: &[bool]) -> [f64; 3] {
    let mut sum = [0.0; 3];
    for (p, _) in image.chunks_exact(4).zip(mask).filter(|(_, &m)| m) {
        for c in 0..3 {
            sum[c] += f64::from(p[c]);
        }
    }
    let n = pixels_in(mask) as f64;
    sum.map(|s| s / n)
}

#[test]
fn blurring_methods_soften_a_rough_floor_and_keep_its_picture() {
    // drei's blur mixes in `roughness` of the blurred target: at 0.6 the detail left is at most
    // 0.4 + 0.6 * (the blurred target's), bounded here by 1 - 0.6 / 2.
    const ROUGHNESS: f32 = 0.6;
    let mirror_scene = bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]);
    let mut rough_scene = mirror_scene.clone();
    rough_scene.floor.roughness = ROUGHNESS;
    let mask = reflection_mask(&mirror_scene, SIZE);
    for (method, _) in methods_claiming(|c| matches!(c, Claim::BlursOnRoughFloor { .. })) {
        let sharp = draw(&mirror_scene, method, SIZE);
        let rough = draw(&rough_scene, method, SIZE);
        let (before, after) = (
            sharpness(&sharp, SIZE.0 as usize, &mask),
            sharpness(&rough, SIZE.0 as usize, &mask),
        );
        let (sharp_mean, rough_mean) = (mean_colour(&sharp, &mask), mean_colour(&rough, &mask));
        let shift = (0..3)
            .map(|c| (sharp_mean[c] - rough_mean[c]).abs())
            .fold(0.0, f64::max);
        println!(
            "{method}: detail {before:.2} on the mirror, {after:.2} at roughness {ROUGHNESS}; mean colour moved {shift:.2}"
        );
        assert!(
            after <= (1.0 - f64::from(ROUGHNESS) / 2.0) * before,
            "{method} does not blur a rough floor: detail {after:.2} against {before:.2} on the mirror"
        );
        // A blur moves light about, it does not add or remove it: the mean stays, up to the
        // floor's light blurred in across the region's edge.
        assert!(
            shift <= 6.0,
            "{method}'s rough reflection is another picture: mean colour moved {shift:.2}"
        );
    }
}

/// The image the paper's affine mapping gives over `mask`, computed here from the scene alone:
/// each screen corner's reflection point (where the line from the eye's mirror image to the
/// corner meets the floor), the (u, v) of the corners interpolated over the fan of triangles
/// from the first, in the floor's plane, as the GPU interpolates a vertex attribute; the video
/// sampled there, on a perfect mirror. Pixels outside `mask` are black.
fn affine_model(scene: &Scene, size: (u32, u32), mask: &[bool]) -> Vec<u8> {
    let rgba = pattern();
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &rgba,
    };
    let (point, normal) = (scene.floor.point, scene.floor.normal.normalize());
    let above = |p: Vec3| (p - point).dot(normal);
    let mirrored_eye = scene.camera.eye - 2.0 * above(scene.camera.eye) * normal;
    let corners = scene.screen.corners.map(|corner| {
        let t = above(mirrored_eye) / (above(mirrored_eye) - above(corner));
        mirrored_eye + t * (corner - mirrored_eye)
    });
    // Top left, top right, bottom right, bottom left: rows of the video top first.
    let uvs = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
    let camera = &scene.camera;
    let world_from_clip = camera
        .clip_from_world(size.0 as f32 / size.1 as f32)
        .inverse();
    let mut image = vec![0u8; 4 * mask.len()];
    for (i, _) in mask.iter().enumerate().filter(|(_, &m)| m) {
        let (x, y) = ((i as u32 % size.0) as f32, (i as u32 / size.0) as f32);
        let ndc = Vec2::new(
            (x + 0.5) / size.0 as f32 * 2.0 - 1.0,
            1.0 - (y + 0.5) / size.1 as f32 * 2.0,
        );
        let direction = world_from_clip.project_point3(ndc.extend(0.5)) - camera.eye;
        let on_floor = camera.eye - direction * above(camera.eye) / direction.dot(normal);
        let uv = [[0, 1, 2], [0, 2, 3]].iter().find_map(|&[a, b, c]| {
            // Barycentric weights of the floor point in triangle a, b, c.
            let (e1, e2, p) = (
                corners[b] - corners[a],
                corners[c] - corners[a],
                on_floor - corners[a],
            );
            let (d11, d12, d22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
            let (dp1, dp2) = (p.dot(e1), p.dot(e2));
            let det = d11 * d22 - d12 * d12;
            let wb = (d22 * dp1 - d12 * dp2) / det;
            let wc = (d11 * dp2 - d12 * dp1) / det;
            let wa = 1.0 - wb - wc;
            (wa >= -1e-4 && wb >= -1e-4 && wc >= -1e-4)
                .then(|| wa * uvs[a] + wb * uvs[b] + wc * uvs[c])
        });
        if let Some(uv) = uv {
            image[4 * i..4 * i + 4].copy_from_slice(&opaque_srgb(video.sample(uv)));
        }
    }
    image
}

#[test]
fn affine_methods_draw_the_papers_mapping_and_miss_the_truth_by_its_error() {
    for (method, _) in methods_claiming(|c| c == Claim::AffineOnTheFloor) {
        for (i, &(eye, look_at)) in POSES.iter().chain([&LEVEL]).enumerate() {
            let scene = mirror(bare_room(eye, look_at));
            let mask = reflection_mask(&scene, SIZE);
            let drawn = draw(&scene, method, SIZE);
            let model = affine_model(&scene, SIZE, &mask);
            let from_model = mean_abs_difference(&model, &drawn, &mask);
            let from_truth = mean_abs_difference(&truth(&scene, SIZE), &drawn, &mask);
            println!(
                "{method} pose {i}: mean |affine model - drawn| = {from_model:.3}, |truth - drawn| = {from_truth:.3}"
            );
            if from_model > EXACT_BOUND {
                save_failure(
                    &format!("every-method-affine-pose{i}"),
                    SIZE,
                    &[("model", &model), ("drawn", &drawn)],
                );
            }
            assert!(
                from_model <= EXACT_BOUND,
                "{method}, pose {i}: {from_model:.3} from the paper's affine mapping"
            );
            assert!(
                from_truth >= WRONG_AT_LEAST,
                "{method}, pose {i}: only {from_truth:.3} from the truth, where the affine map is meant to be wrong"
            );
        }
    }
}

/// A mirror that does not face up: the showroom with its wall mirror the one drawn
/// (`showroom_with_a_wall_mirror`), seen from across the room. The methods that claim the
/// full room draw it as the truth; `geometric-paper`, whose printed equations are for a floor,
/// declines it (the registry's `declines`) rather than draw nothing or a wrong picture.
/// Measured 0.16 for `stencil`, `texture@1` and `geometric-occluders` on lavapipe, 0.29 on
/// SwiftShader.
#[test]
fn a_wall_mirror_is_drawn_as_the_truth_and_declined_by_the_floor_only_method() {
    let bytes = video_reflection_lab::glb::write_glb(
        &video_reflection_lab::showroom::showroom_with_a_wall_mirror(),
    );
    let (scene, _) =
        video_reflection_lab::scene_file::scene_from_gltf(&bytes, &Default::default()).unwrap();
    assert!(
        scene.floor.normal.y.abs() < 1e-3,
        "the mirror is a wall: {:?}",
        scene.floor
    );
    let scene = mirror(scene);
    let mut failures = Vec::new();
    for method in Method::all() {
        assert_eq!(
            method.declines(&Scene::default()),
            None,
            "{method}: the built-in room"
        );
        // The paper's equations need a floor; the floor's shader maps one screen, and the
        // showroom has two.
        let declines = method.declines(&scene);
        assert_eq!(
            declines.is_some(),
            [Method::GEOMETRIC_PAPER, Method::GEOMETRIC_FLOOR].contains(&method),
            "{method} declines a wall mirror: {declines:?}"
        );
    }
    for (method, _) in methods_claiming(|c| c == Claim::Exact { full_room: true }) {
        let (error, _) = error_against_truth(&scene, method, "wall-mirror");
        if error > EXACT_BOUND {
            failures.push(format!("{method}: {error:.3} > {EXACT_BOUND}"));
        }
    }
    assert!(
        failures.is_empty(),
        "a wall mirror (images in target/test-output/): {failures:#?}"
    );
}

/// The bare room with two more screens: a small one standing before the back wall's, low
/// enough that their reflections overlap on the floor (where the eye sees the nearer, and
/// the back screen's own image is hidden by it), and one on the left wall, facing across the
/// room. The scene the several-screens claims are tested in.
fn with_two_more_screens(mut scene: Scene) -> Scene {
    use video_reflection::scene::Screen;
    let standing = |x: (f32, f32), y: (f32, f32), z: f32| Screen {
        corners: [
            Vec3::new(x.0, y.1, z),
            Vec3::new(x.1, y.1, z),
            Vec3::new(x.1, y.0, z),
            Vec3::new(x.0, y.0, z),
        ],
    };
    // Seen from +x, its right is -z.
    let (x, top, bottom) = (-scene.room.width / 2.0 + 0.02, 2.5, 1.0);
    let side = Screen {
        corners: [
            Vec3::new(x, top, -2.0),
            Vec3::new(x, top, -5.0),
            Vec3::new(x, bottom, -5.0),
            Vec3::new(x, bottom, -2.0),
        ],
    };
    scene.other_screens = vec![standing((-1.0, 1.5), (0.4, 1.6), -4.0), side];
    scene
}

/// The bare room with a small screen standing before the back wall's, listed first, and a tall
/// bench between the two, to the side: its mirror image hides part of the back screen's
/// reflection, and it stands beyond the small screen's plane, so it must be cut at the back
/// screen's plane, not the small one's (where it would be cut away whole).
fn with_a_bench_behind_a_screen(eye: [f32; 3], look_at: [f32; 3]) -> Scene {
    let mut scene = bare_room(eye, look_at);
    let back = scene.screen.clone();
    let (y, z) = ((0.6, 1.95), -3.0);
    scene.screen = video_reflection::scene::Screen {
        corners: [
            Vec3::new(-1.2, y.1, z),
            Vec3::new(1.2, y.1, z),
            Vec3::new(1.2, y.0, z),
            Vec3::new(-1.2, y.0, z),
        ],
    };
    scene.other_screens = vec![back];
    scene.benches = vec![Bench {
        center: Vec3::new(2.0, 0.0, -5.0),
        size: Vec3::new(2.4, 1.2, 0.6),
        color: Vec3::new(0.45, 0.25, 0.12),
    }];
    scene
}

/// Several screens: every method that claims the exact mirror draws each screen's reflection
/// as the truth does, the nearer screen's where two overlap, in the bare room (and the full
/// room for those that claim it); the floor's shader declines the scene. Measured 0.16-0.19
/// on lavapipe and 0.43-0.83 on SwiftShader; the bound is [`EXACT_BOUND`]. Not vacuous: the
/// back screen's reflection drawn over the small screen's where they overlap (the polygons
/// drawn farthest first) gives 13-17 (`make mutants`, `screens-far-first`).
#[test]
fn exact_methods_draw_several_screens_the_nearer_in_front_where_reflections_overlap() {
    let two_poses = &POSES[..2];
    let failures = exact_failures(
        two_poses,
        "screens-",
        Some(Method::GEOMETRIC_FLOOR),
        |eye, look_at, full_room| {
            let mut rooms = vec![(
                "bare",
                mirror(with_two_more_screens(bare_room(eye, look_at))),
            )];
            if full_room {
                rooms.push((
                    "full",
                    mirror(with_two_more_screens(scene_at(eye, look_at))),
                ));
                rooms.push(("behind", mirror(with_a_bench_behind_a_screen(eye, look_at))));
            }
            rooms
        },
    );
    assert!(
        failures.is_empty(),
        "several screens, over {EXACT_BOUND} from the truth (images in target/test-output/): {failures:#?}"
    );
}

/// The room with three mirrors: the floor and the benchmark's mirrors sweep's first two wall
/// mirrors, on the right wall and on the left, facing each other across the room, so that
/// each is seen in the other.
fn with_wall_mirrors(scene: Scene) -> Scene {
    with_mirrors(scene, 3)
}

/// Several mirrors: every method that claims the exact mirror draws the screen's reflection in
/// each of them as the truth does (the floor's and the wall mirrors', in the bare room, and
/// the full room for those that claim it), and the methods that draw the whole mirrored scene
/// (`stencil`, `texture@1`) draw one wall mirror seen in the other as the truth's one bounce:
/// its own surface. Not vacuous: the wall mirrors' own share of the reflection is asserted,
/// and the mirror-in-mirror pixels are compared too.
#[test]
fn exact_methods_draw_the_screen_in_every_mirror_and_a_mirror_seen_in_another() {
    let two_poses = &POSES[..2];
    let rooms_of = |eye, look_at, full_room| {
        let mut rooms = vec![("bare", mirror(with_wall_mirrors(bare_room(eye, look_at))))];
        if full_room {
            rooms.push(("full", mirror(with_wall_mirrors(scene_at(eye, look_at)))));
        }
        rooms
    };
    for &(eye, look_at) in two_poses {
        let scene = with_wall_mirrors(bare_room(eye, look_at));
        let regions = ReferenceScene::new(&scene).unwrap().regions(SIZE);
        let in_walls = (regions.reflection.iter().zip(&regions.mirror))
            .filter(|&(&r, m)| r && m.is_some_and(|m| m > 0))
            .count();
        assert!(
            in_walls > 1500,
            "pose {eye:?}: only {in_walls} px of the screen in the wall mirrors"
        );
    }
    let failures = exact_failures(
        two_poses,
        "mirrors-",
        Some(Method::GEOMETRIC_FLOOR),
        rooms_of,
    );
    let mut failures = failures;
    for method in [Method::STENCIL, Method::TEXTURE] {
        for (i, &(eye, look_at)) in two_poses.iter().enumerate() {
            let scene = mirror(with_wall_mirrors(scene_at(eye, look_at)));
            let regions = ReferenceScene::new(&scene).unwrap().regions(SIZE);
            let mask = eroded(&regions.mirror_in_mirror, SIZE, EDGE);
            let inside = pixels_in(&mask);
            assert!(
                inside > 1000,
                "pose {i}: only {inside} px of a mirror in a mirror"
            );
            let (expected, drawn) = (truth(&scene, SIZE), draw(&scene, method, SIZE));
            let error = mean_abs_difference(&expected, &drawn, &mask);
            println!("{method} mirror in mirror, pose {i}: mean |truth - drawn| = {error:.3} over {inside} px");
            if error > EXACT_BOUND {
                let name = format!(
                    "every-method-{}-mirror-in-mirror-pose{i}",
                    method.name().replace('@', "")
                );
                save_failure(&name, SIZE, &[("truth", &expected), ("drawn", &drawn)]);
                failures.push(format!("{method}, mirror in mirror, pose {i}: {error:.3}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "several mirrors, over {EXACT_BOUND} from the truth (images in target/test-output/): {failures:#?}"
    );
}

/// A perfect mirror panel of `size` centred on `centre`, facing +z (the poses' eyes), a little
/// darker than the floor.
fn panel_facing_the_eye(centre: Vec3, size: Vec2) -> video_reflection::scene::Floor {
    video_reflection::scene::Floor {
        point: centre,
        normal: Vec3::Z,
        size,
        reflectivity: 0.7,
        color: Vec3::new(0.5, 0.45, 0.4),
        roughness: 0.0,
        fresnel_f0: None,
    }
}

/// The wall mirrors of [`with_wall_mirrors`] and a mirror panel standing on the floor between
/// the eye and the screen's reflection there, facing the eye: a nearer mirror over part of a
/// farther one's reflection.
fn with_a_panel_before_the_floors_reflection(scene: Scene) -> Scene {
    let mut scene = with_wall_mirrors(scene);
    scene.other_mirrors.push(panel_facing_the_eye(
        Vec3::new(0.0, 0.7, -1.0),
        Vec2::new(3.0, 1.3),
    ));
    scene
}

/// Over every pixel where a mirror is seen (not only where it shows the screen), the methods
/// that draw the whole mirrored scene (`stencil`, `texture@1`) draw the truth, and the
/// geometric methods (`geometric`, `geometric-occluders`, in the bare room) draw the
/// screens-alone truth, their model: each mirror its own surface with the screen's reflection
/// over it. So a nearer mirror is drawn over a farther one's reflection, never under it. Not
/// vacuous: the panel covers part of the floor's reflection, and the mirrors drawn farthest
/// first put that part over the panel.
#[test]
fn every_mirror_is_drawn_whole_a_nearer_one_over_a_farther_ones_reflection() {
    use video_reflection::glossy::GlossyMaterial;
    use video_reflection_lab::reference::GlossySampling;
    let (eye, look_at) = POSES[0];
    let scene = mirror(with_a_panel_before_the_floors_reflection(bare_room(
        eye, look_at,
    )));
    let reference = ReferenceScene::new(&scene).unwrap();
    let regions = reference.regions(SIZE);
    let on_panel = regions.mirror.iter().filter(|&&m| m == Some(3)).count();
    assert!(on_panel > 5000, "only {on_panel} px of the panel in view");
    // Each mirror's own pixels, judged apart: a fault in one is not averaged away by the others.
    let masks: Vec<Vec<bool>> = (0..scene.mirrors().count())
        .map(|m| {
            let own: Vec<bool> = regions.mirror.iter().map(|&seen| seen == Some(m)).collect();
            eroded(&own, SIZE, EDGE)
        })
        .collect();
    let rgba = pattern();
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &rgba,
    };
    let sampling = GlossySampling {
        samples: 1,
        seed: 0,
    };
    let images = reference.render_glossy(SIZE, &video, &GlossyMaterial::MIRROR, sampling);
    let mut failures = Vec::new();
    for (method, expected) in [
        (Method::STENCIL, &images.full),
        (Method::TEXTURE, &images.full),
        (Method::GEOMETRIC, &images.screen_only),
        (Method::GEOMETRIC_OCCLUDERS, &images.screen_only),
    ] {
        let drawn = draw(&scene, method, SIZE);
        for (m, mask) in masks.iter().enumerate() {
            let error = mean_abs_difference(expected, &drawn, mask);
            println!(
                "{method} mirror {m}: mean |truth - drawn| = {error:.3} over {} px",
                pixels_in(mask)
            );
            if error > EXACT_BOUND {
                let name = format!("every-method-{}-mirror{m}", method.name().replace('@', ""));
                save_failure(&name, SIZE, &[("truth", expected), ("drawn", &drawn)]);
                failures.push(format!("{method}, mirror {m}: {error:.3}"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "every mirror's pixels, over {EXACT_BOUND} from the truth (images in target/test-output/): {failures:#?}"
    );
}

/// The full room, its floor a mirror, with a low mirror panel standing on the floor near the
/// eye, facing it, over where the floor shows the screen and the bench's mirror image: the
/// screen is behind the panel, which reflects none of it.
fn with_a_low_panel_over_the_benchs_image(eye: [f32; 3], look_at: [f32; 3]) -> Scene {
    let mut scene = mirror(scene_at(eye, look_at));
    scene.other_mirrors.push(panel_facing_the_eye(
        Vec3::new(1.8, 0.5, 2.0),
        Vec2::new(2.5, 1.0),
    ));
    scene
}

/// [`with_a_low_panel_over_the_benchs_image`]: `geometric-occluders` draws the panel's own
/// pixels as `geometric` does. The floor's polygon beneath the panel marks the stencil, and
/// the occluders selected for it (the bench's mirror image) are drawn over that mark: the
/// panel, a nearer mirror, must clear it. Both draw the panel with the one pipeline on the one
/// rasteriser, so the bound, 0.5 of 255, leaves room for nothing but that; measured 0. Not
/// vacuous: with the panel keeping the marks beneath it (`make mutants`,
/// `mirror-keeps-farther-marks`) the bench's mirror image shows on it.
#[test]
fn occluders_of_a_farther_mirror_never_show_on_a_nearer_one() {
    let (eye, look_at) = POSES[0];
    let scene = with_a_low_panel_over_the_benchs_image(eye, look_at);
    let regions = ReferenceScene::new(&scene).unwrap().regions(SIZE);
    let panel: Vec<bool> = regions.mirror.iter().map(|&m| m == Some(1)).collect();
    let panel = eroded(&panel, SIZE, EDGE);
    assert!(pixels_in(&panel) > 2000, "the panel is out of view");
    let geometric = draw(&scene, Method::GEOMETRIC, SIZE);
    let occluders = draw(&scene, Method::GEOMETRIC_OCCLUDERS, SIZE);
    let error = mean_abs_difference(&geometric, &occluders, &panel);
    println!(
        "the panel, geometric-occluders against geometric: {error:.3} over {} px",
        pixels_in(&panel)
    );
    if error > 0.5 {
        save_failure(
            "every-method-occluders-on-the-panel",
            SIZE,
            &[("geometric", &geometric), ("occluders", &occluders)],
        );
    }
    assert!(error <= 0.5, "occluders on the panel: {error:.3}");
}
