//! The glossy floor on the GPU against the GGX ground truth (`ReferenceScene::render_glossy`):
//! `geometric` on a rough floor, as an LTC area light (its default) and with the lobe sampled,
//! matches the truth of its own model (the floor reflecting the screen alone) and blurs far
//! edges more than near ones as the truth does; roughness is a
//! uniform, so a dragged slider rebuilds nothing and roughness 0 is the mirror again, exactly;
//! the video is prefiltered once per new frame.
#![cfg(not(target_arch = "wasm32"))]

mod common;

use common::{bare_room, gpu, renderer_showing, save_failure};
use glam::Vec3;
use video_reflection::headless::render_to_rgba;
use video_reflection::render::GlossyEstimate;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::metrics;
use video_reflection_lab::reference::{GlossyImages, GlossySampling, ReferenceScene, VideoFrame};
use video_reflection_lab::test_pattern;

const SIZE: (u32, u32) = (240, 144);
const PATTERN: (u32, u32) = (320, 180);

/// Samples of the lobe per floor pixel of the truth. Its own noise, FLIP between two seeds over
/// the reflection at roughness 0.3, is 0.019 at 256 samples (`glossy_truth.rs`), about 1.4
/// times one estimate's error: some 0.013, a quarter of the 0.05 target.
const SAMPLING: GlossySampling = GlossySampling {
    samples: 256,
    seed: 1,
};

/// The rough floors the accuracy tests draw, in the bare room: the paper's view (b) at three
/// roughnesses and with Schlick's Fresnel, and a view from higher up. Eye, look-at point,
/// roughness, F0.
#[allow(clippy::type_complexity)]
const ROUGH_CASES: [([f32; 3], [f32; 3], f32, Option<f32>); 5] = [
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0], 0.15, None),
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0], 0.3, None),
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0], 0.5, None),
    ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0], 0.3, Some(0.04)),
    ([0.0, 3.0, 5.0], [0.0, 0.0, -1.0], 0.3, None),
];

/// One of [`ROUGH_CASES`] set up: the rough scene and its mirror, the reflection region, and
/// the truth of the rough one at `size`.
#[derive(Clone)]
struct RoughCase {
    eye: [f32; 3],
    fresnel_f0: Option<f32>,
    scene: Scene,
    mirror_scene: Scene,
    region: Vec<bool>,
    truth: GlossyImages,
}

fn rough_case(
    eye: [f32; 3],
    look_at: [f32; 3],
    roughness: f32,
    fresnel_f0: Option<f32>,
    size: (u32, u32),
    video: &VideoFrame,
) -> RoughCase {
    let mirror_scene = bare_room(eye, look_at);
    let mut scene = mirror_scene.clone();
    scene.floor.roughness = roughness;
    scene.floor.fresnel_f0 = fresnel_f0;
    let reference = ReferenceScene::new(&scene).unwrap();
    RoughCase {
        eye,
        fresnel_f0,
        region: reference.regions(size).reflection,
        truth: reference.render_glossy(size, video, &scene.floor.material(), SAMPLING),
        scene,
        mirror_scene,
    }
}

/// Every one of [`ROUGH_CASES`] at `size`. At the tests' own size the truths are traced once
/// per test binary: both of `geometric`'s estimates are judged by the same ones.
fn rough_cases(size: (u32, u32), video: &VideoFrame) -> std::borrow::Cow<'static, [RoughCase]> {
    static AT_SIZE: std::sync::OnceLock<Vec<RoughCase>> = std::sync::OnceLock::new();
    let make = || {
        ROUGH_CASES
            .iter()
            .map(|&(eye, look_at, roughness, f0)| {
                rough_case(eye, look_at, roughness, f0, size, video)
            })
            .collect::<Vec<_>>()
    };
    if size == SIZE {
        std::borrow::Cow::Borrowed(AT_SIZE.get_or_init(make))
    } else {
        std::borrow::Cow::Owned(make())
    }
}

/// The target for glossy `geometric` against its model's truth, over the reflection: what the
/// sampled lobe and `texture@1` are held to.
const GLOSSY_FLIP_TARGET: f64 = 0.05;

/// `texture@1-footprint`'s bound over the reflection against the full truth. Measured 0.045 to
/// 0.094 over ROUGH_CASES on llvmpipe (worst at roughness 0.3 seen from 3 m up), and
/// 0.044 to 0.091 on SwiftShader: the two differ by under 0.005 in each case.
const FOOTPRINT_FLIP_BOUND: f64 = 0.1;

/// The bound on `geometric` as an LTC area light, per roughness: at 0.15 and 0.3 just over the
/// 0.05 target, where it measures 0.039-0.051 on llvmpipe and 0.040-0.050 on SwiftShader (the
/// fit's and the texture term's error, see shaders/geometric_ltc.wgsl); 0.04 at 0.5, where it
/// measures 0.027 and 0.029. The margin over the worst measured, 0.006, is three times the
/// largest difference between the two rasterisers' scores of a case (0.002).
fn area_light_bound(roughness: f32) -> f64 {
    if roughness >= 0.5 {
        0.04
    } else {
        0.057
    }
}

fn pattern() -> Vec<u8> {
    test_pattern::frame_rgba(5, PATTERN.0, PATTERN.1)
}

fn draw(
    method: Method,
    scene: &Scene,
    size: (u32, u32),
    rgba: &[u8],
    video_size: (u32, u32),
) -> Vec<u8> {
    draw_estimated(
        method,
        GlossyEstimate::default(),
        scene,
        size,
        rgba,
        video_size,
    )
}

fn draw_estimated(
    method: Method,
    estimate: GlossyEstimate,
    scene: &Scene,
    size: (u32, u32),
    rgba: &[u8],
    video_size: (u32, u32),
) -> Vec<u8> {
    let mut renderer = renderer_showing(scene.clone(), video_size, rgba);
    renderer.set_method(method);
    renderer.set_glossy_estimate(estimate);
    render_to_rgba(&mut renderer, size).unwrap()
}

/// One of [`ROUGH_CASES`] drawn by a method on its mirror floor, scored (mean FLIP over the
/// reflection region) against the rough truth the test judges by: whether the judge can tell
/// roughness at all.
struct MirrorScore {
    case: String,
    roughness: f32,
    mirror_score: f64,
}

/// Draws every one of [`ROUGH_CASES`] with `method` (and `estimate`) at `size`, rough and as a
/// mirror, and scores both against the truth that `judged_by` picks (named `truth_name` in the
/// output). Returns the mirrors' scores and the rough drawings over `bound` at their roughness,
/// whose images are saved.
fn score_rough_cases(
    (method, estimate): (Method, GlossyEstimate),
    size: (u32, u32),
    truth_name: &str,
    judged_by: fn(&GlossyImages) -> &[u8],
    bound: fn(f32) -> f64,
) -> (Vec<MirrorScore>, Vec<String>) {
    let rgba = pattern();
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &rgba,
    };
    let mut mirrors = Vec::new();
    let mut failures = Vec::new();
    for case in rough_cases(size, &video).iter() {
        let RoughCase {
            eye,
            fresnel_f0,
            scene,
            mirror_scene,
            region,
            truth,
        } = case;
        let roughness = scene.floor.roughness;
        let truth = judged_by(truth);
        let glossy = draw_estimated(method, estimate, scene, size, &rgba, PATTERN);
        let score = metrics::flip_of_region(truth, &glossy, size, region);
        let mirror = draw(method, mirror_scene, size, &rgba, PATTERN);
        let mirror_score = metrics::flip_of_region(truth, &mirror, size, region);
        let case = format!(
            "{method} ({estimate:?}), eye {eye:?}, roughness {roughness}, F0 {fresnel_f0:?}"
        );
        println!(
            "{case}: FLIP {score:.4} against the {truth_name} truth; the mirror drawing \
             {mirror_score:.4}"
        );
        if score > bound(roughness) {
            let dir = save_failure(
                &format!("glossy-{method}-{estimate:?}-{roughness}-{}", eye[1]),
                size,
                &[("truth", truth), (&method.to_string(), &glossy)],
            );
            failures.push(format!("{case}: {score:.4} (images in {})", dir.display()));
        }
        mirrors.push(MirrorScore {
            case,
            roughness,
            mirror_score,
        });
    }
    (mirrors, failures)
}

/// `geometric` against the screen-only truth (it never draws the walls' reflection) with
/// `estimate`, within `bound`; not vacuous: the mirror drawing scores well over the bound
/// against the rough truth.
fn geometric_matches_the_screen_alone(estimate: GlossyEstimate, bound: fn(f32) -> f64) {
    let (mirrors, failures) = score_rough_cases(
        (Method::GEOMETRIC, estimate),
        SIZE,
        "screen-only",
        |t| &t.screen_only,
        bound,
    );
    for s in mirrors.iter().filter(|s| s.roughness >= 0.3) {
        assert!(
            s.mirror_score > 1.5 * bound(s.roughness),
            "{}: the mirror scores {:.4}: the judge cannot tell roughness",
            s.case,
            s.mirror_score
        );
    }
    assert!(failures.is_empty(), "over the bound: {failures:?}");
}

/// In the bare room, the paper's view (b) and a view from higher up, at three roughnesses and
/// with Schlick's Fresnel: `geometric` as an LTC area light, mean FLIP over the reflection
/// region against the screen-only truth within [`area_light_bound`].
#[test]
fn rough_geometric_as_an_area_light_matches_the_truth_of_the_screen_reflected_alone() {
    geometric_matches_the_screen_alone(GlossyEstimate::AreaLight, area_light_bound);
}

/// The same cases with the lobe sampled (the reference estimate), within the 0.05 target.
#[test]
fn rough_geometric_with_the_lobe_sampled_matches_the_truth_of_the_screen_reflected_alone() {
    geometric_matches_the_screen_alone(GlossyEstimate::SampledLobe, |_| GLOSSY_FLIP_TARGET);
}

/// The texture method on a rough floor against the full truth (it reflects the walls too), in
/// the bare room, within the target. At twice the size of the `geometric` test: its
/// lookups read a picture of the scene rasterised at the drawing's resolution, which at 240x144
/// aliases the screen's one-pixel grid lines (FLIP 0.08 there at roughness 0.15, 0.045 at
/// 480x288). Not vacuous: the mirror drawing scores over 0.25 against every rough truth.
#[test]
fn rough_texture_matches_the_truth_of_the_room() {
    let (mirrors, failures) = score_rough_cases(
        (Method::TEXTURE, GlossyEstimate::default()),
        (480, 288),
        "full",
        |t| &t.full,
        |_| GLOSSY_FLIP_TARGET,
    );
    for s in &mirrors {
        assert!(
            s.mirror_score > 0.25,
            "{}: the mirror scores {:.4}: the judge cannot tell roughness",
            s.case,
            s.mirror_score
        );
    }
    assert!(
        failures.is_empty(),
        "over {GLOSSY_FLIP_TARGET}: {failures:?}"
    );
}

/// `texture@1-footprint`, the engines' blur by depth with the lobe as four lookups, against
/// the full truth: within FOOTPRINT_FLIP_BOUND, twice the 32-sample lobe's target. It buys
/// its cost with that (see the README's glossy table); the bound keeps it there, and under
/// drei's blur, which scores 0.24 to 0.38.
#[test]
fn rough_footprint_texture_stays_near_the_truth_of_the_room() {
    let (_, failures) = score_rough_cases(
        (Method::TEXTURE_FOOTPRINT, GlossyEstimate::default()),
        (480, 288),
        "full",
        |t| &t.full,
        |_| FOOTPRINT_FLIP_BOUND,
    );
    assert!(
        failures.is_empty(),
        "over {FOOTPRINT_FLIP_BOUND}: {failures:?}"
    );
}

/// Contact hardening, measured as the issue states it: a white screen in a black room, its
/// reflection's edge nearest the floor (the screen's bottom, 1.2 m up) and farthest from it
/// (its top, 4.8 m up), each as the 20%-80% width of the brightness down a thin vertical slice
/// through the screen's centre; `geometric`'s and `texture`'s widths within 20% of the
/// truth's. Not vacuous: the truth's far edge is wider than its near one by half again, and
/// the mirror's are sharp. drei's blur (`texture@256-kawase`) is one size near and far: its
/// failure, measured (its far edge over its near one well under the truth's ratio).
#[test]
fn rough_floors_blur_far_edges_more_than_near_ones_as_the_truth_does() {
    const SLICE: (u32, u32) = (24, 256);
    let white = vec![255u8; 4 * 640 * 360];
    let video = VideoFrame {
        width: 640,
        height: 360,
        rgba: &white,
    };
    for roughness in [0.15, 0.25] {
        let mut scene = bare_room([0.0, 2.0, 6.0], [0.0, 0.5, -4.0]);
        scene.room.wall_color = Vec3::ZERO;
        scene.floor.color = Vec3::ZERO;
        scene.floor.reflectivity = 1.0;
        scene.floor.roughness = roughness;
        let reference = ReferenceScene::new(&scene).unwrap();
        let floor = reference.regions(SLICE).floor;
        let sampling = GlossySampling {
            samples: 1024,
            seed: 1,
        };
        let truth = reference.render_glossy(SLICE, &video, &scene.floor.material(), sampling);
        let (truth_near, truth_far) =
            metrics::edge_widths(&metrics::row_profile(&truth.screen_only, SLICE, &floor));
        assert!(
            truth_far >= 1.5 * truth_near,
            "the truth's contact hardening: {truth_near:.2} and {truth_far:.2}"
        );
        // drei's blur is one size near and far: no contact hardening.
        let kawase = draw(Method::TEXTURE_KAWASE, &scene, SLICE, &white, (640, 360));
        let (kawase_near, kawase_far) =
            metrics::edge_widths(&metrics::row_profile(&kawase, SLICE, &floor));
        println!(
            "{}, roughness {roughness}: edge widths near {kawase_near:.2}, far {kawase_far:.2}",
            Method::TEXTURE_KAWASE
        );
        assert!(
            kawase_far / kawase_near < 0.75 * truth_far / truth_near,
            "drei's blur grows with distance: {kawase_near:.2} and {kawase_far:.2} rows"
        );
        // The engines' blur by depth has it, as a ratio: its near edge is wider than the
        // truth's (by 27% at roughness 0.15 on llvmpipe), its four lookups' blur the same
        // every way.
        let footprint = draw(Method::TEXTURE_FOOTPRINT, &scene, SLICE, &white, (640, 360));
        let (footprint_near, footprint_far) =
            metrics::edge_widths(&metrics::row_profile(&footprint, SLICE, &floor));
        println!(
            "{}, roughness {roughness}: edge widths near {footprint_near:.2}, far \
             {footprint_far:.2}",
            Method::TEXTURE_FOOTPRINT
        );
        assert!(
            footprint_far / footprint_near >= 0.75 * truth_far / truth_near,
            "{}'s blur does not grow with distance as the truth's: {footprint_near:.2} and \
             {footprint_far:.2} rows",
            Method::TEXTURE_FOOTPRINT
        );
        // The room is black: the full truth is the screen's alone, whichever method draws.
        for (method, estimate) in [
            (Method::GEOMETRIC, GlossyEstimate::AreaLight),
            (Method::GEOMETRIC, GlossyEstimate::SampledLobe),
            (Method::TEXTURE, GlossyEstimate::default()),
        ] {
            let glossy = draw_estimated(method, estimate, &scene, SLICE, &white, (640, 360));
            let (near, far) = metrics::edge_widths(&metrics::row_profile(&glossy, SLICE, &floor));
            println!(
                "{method} ({estimate:?}), roughness {roughness}: edge widths (rows) near the \
                 floor {near:.2} (truth {truth_near:.2}), far from it {far:.2} (truth \
                 {truth_far:.2})"
            );
            for (what, drawn, expected) in [("near", near, truth_near), ("far", far, truth_far)] {
                assert!(
                    (drawn / expected - 1.0).abs() <= 0.2,
                    "{method} ({estimate:?}), roughness {roughness}, the {what} edge: {drawn:.2} \
                     rows, the truth's {expected:.2}: not within 20% (images in {})",
                    save_failure(
                        &format!("glossy-contact-{method}-{estimate:?}-{roughness}"),
                        SLICE,
                        &[("truth", &truth.screen_only), ("drawn", &glossy)],
                    )
                    .display()
                );
            }
        }
    }
}

fn rendered(renderer: &mut Renderer) -> Vec<u8> {
    render_to_rgba(renderer, SIZE).unwrap()
}

/// Roughness and Fresnel live in uniforms: changing them keeps the meshes, and setting the
/// mirror back draws exactly what a new renderer of the mirror draws. A barely rough floor is
/// barely different from the mirror (the slider is continuous at 0), and the video is
/// prefiltered once per new frame while the floor is rough, never while it is a mirror.
#[test]
fn roughness_is_a_uniform_and_zero_is_the_mirror_exactly() {
    let rgba = pattern();
    let mirror = bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]);
    let mut renderer = renderer_showing(mirror.clone(), PATTERN, &rgba);
    renderer.set_method(Method::GEOMETRIC);
    let before = rendered(&mut renderer);
    let vertices = renderer.vertex_count();
    assert_eq!(renderer.prefilters(), 0);

    let mut rough = mirror.clone();
    rough.floor.roughness = 0.3;
    renderer.set_scene(rough.clone()).unwrap();
    let glossy = rendered(&mut renderer);
    rendered(&mut renderer);
    assert_eq!(
        renderer.prefilters(),
        1,
        "one video frame, prefiltered once"
    );
    assert_ne!(glossy, before, "roughness changes the picture");
    assert_eq!(renderer.vertex_count(), vertices);
    let gpu = gpu();
    renderer
        .video_mut()
        .upload_rgba(&gpu.device, &gpu.queue, PATTERN.0, PATTERN.1, &rgba)
        .unwrap();
    rendered(&mut renderer);
    assert_eq!(
        renderer.prefilters(),
        2,
        "a new video frame, prefiltered again"
    );

    let mut barely = mirror.clone();
    barely.floor.roughness = 0.02;
    renderer.set_scene(barely).unwrap();
    let nearly = rendered(&mut renderer);
    let differing = nearly
        .chunks_exact(4)
        .zip(before.chunks_exact(4))
        .filter(|(a, b)| (0..3).any(|c| a[c].abs_diff(b[c]) > 8))
        .count();
    assert!(
        differing * 200 <= nearly.len() / 4,
        "roughness 0.02: {differing} pixels differ from the mirror's by more than 8 levels"
    );

    renderer.set_scene(mirror.clone()).unwrap();
    let prefilters = renderer.prefilters();
    assert_eq!(rendered(&mut renderer), before, "roughness 0 is the mirror");
    assert_eq!(
        renderer.prefilters(),
        prefilters,
        "a mirror prefilters nothing"
    );
}

/// `geometric`'s estimate of a rough floor is a setting of its own: the area light unless told
/// otherwise, the sampled lobe on request, and the two draw the same rough floor differently
/// (each bounded against the truth above); `texture` ignores it, and so does a mirror floor.
#[test]
fn the_glossy_estimate_is_a_setting_of_geometric_alone() {
    let rgba = pattern();
    let mirror = bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]);
    let mut rough = mirror.clone();
    rough.floor.roughness = 0.3;
    let region = ReferenceScene::new(&rough)
        .unwrap()
        .regions(SIZE)
        .reflection;
    let drawn = |method, estimate, scene: &Scene| {
        draw_estimated(method, estimate, scene, SIZE, &rgba, PATTERN)
    };
    let area_light = drawn(Method::GEOMETRIC, GlossyEstimate::AreaLight, &rough);
    assert_eq!(
        draw(Method::GEOMETRIC, &rough, SIZE, &rgba, PATTERN),
        area_light
    );
    let sampled = drawn(Method::GEOMETRIC, GlossyEstimate::SampledLobe, &rough);
    let differing = region
        .iter()
        .enumerate()
        .filter(|&(i, &r)| r && area_light[4 * i..4 * i + 3] != sampled[4 * i..4 * i + 3])
        .count() as f64
        / region.iter().filter(|&&r| r).count() as f64;
    assert!(
        differing > 0.5,
        "only {:.0}% of the reflection differs between the estimates",
        100.0 * differing
    );
    for (method, scene) in [(Method::TEXTURE, &rough), (Method::GEOMETRIC, &mirror)] {
        assert_eq!(
            drawn(method, GlossyEstimate::AreaLight, scene),
            drawn(method, GlossyEstimate::SampledLobe, scene),
            "{method}, roughness {}",
            scene.floor.roughness
        );
    }
}

/// drei's blur is a variant of `texture@256` for rough floors only: on a mirror it draws
/// `texture@256`'s pixels exactly, and on a rough floor it blurs the reflection (the picture
/// moves towards the blurred one by `mixBlur * roughness`) and leaves all but the floor as it
/// is.
#[test]
fn kawase_variant_is_texture_256_on_a_mirror_and_blurs_a_rough_floor() {
    let rgba = pattern();
    let mirror = bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]);
    let texture_256 = Method::all()
        .find(|m| m.name() == "texture@256")
        .expect("in the registry");
    assert_eq!(
        draw(Method::TEXTURE_KAWASE, &mirror, SIZE, &rgba, PATTERN),
        draw(texture_256, &mirror, SIZE, &rgba, PATTERN),
        "a mirror floor"
    );
    let mut rough = mirror.clone();
    rough.floor.roughness = 0.5;
    let sharp = draw(texture_256, &rough, SIZE, &rgba, PATTERN);
    let blurred = draw(Method::TEXTURE_KAWASE, &rough, SIZE, &rgba, PATTERN);
    let reference = ReferenceScene::new(&rough).unwrap();
    let regions = reference.regions(SIZE);
    let differing = |mask: &[bool]| {
        mask.iter()
            .enumerate()
            .filter(|&(i, &m)| m && sharp[4 * i..4 * i + 3] != blurred[4 * i..4 * i + 3])
            .count() as f64
            / mask.iter().filter(|&&m| m).count().max(1) as f64
    };
    let in_reflection = differing(&regions.reflection);
    assert!(
        in_reflection > 0.5,
        "only {:.0}% of the reflection's pixels changed",
        100.0 * in_reflection
    );
    let off_floor: Vec<bool> = regions.floor.iter().map(|&f| !f).collect();
    assert_eq!(
        differing(&off_floor),
        0.0,
        "something besides the floor changed"
    );
}

/// Every glossy estimate (`geometric`'s two and `texture`'s) reads a rough floor's wide blur
/// from the coarse estimate
/// (`src/render/coarse.rs`), and it changes the picture by little against every pixel computing
/// its own (`Renderer::set_coarse_glossy(false)`): FLIP between the two over the reflection
/// under a third of the 0.05 budget the accuracy tests above hold the whole to. Not vacuous:
/// over 5% of the reflection's pixels differ between the two (where the estimate is smooth
/// the two often round to the same bytes), so the coarse estimate is what is drawn there.
#[test]
fn rough_floors_read_the_coarse_estimate_where_the_blur_is_wide() {
    const COARSE_SIZE: (u32, u32) = (480, 288);
    let rgba = pattern();
    let mut scene = bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]);
    scene.floor.roughness = 0.3;
    let region = ReferenceScene::new(&scene)
        .unwrap()
        .regions(COARSE_SIZE)
        .reflection;
    let region_pixels = region.iter().filter(|&&r| r).count() as f64;
    for (method, estimate) in [
        (Method::GEOMETRIC, GlossyEstimate::AreaLight),
        (Method::GEOMETRIC, GlossyEstimate::SampledLobe),
        (Method::TEXTURE, GlossyEstimate::default()),
    ] {
        let mut renderer = renderer_showing(scene.clone(), PATTERN, &rgba);
        renderer.set_method(method);
        renderer.set_glossy_estimate(estimate);
        let coarse = render_to_rgba(&mut renderer, COARSE_SIZE).unwrap();
        renderer.set_coarse_glossy(false);
        let every_pixel = render_to_rgba(&mut renderer, COARSE_SIZE).unwrap();
        let differing = region
            .iter()
            .enumerate()
            .filter(|&(i, &r)| r && coarse[4 * i..4 * i + 3] != every_pixel[4 * i..4 * i + 3])
            .count() as f64
            / region_pixels;
        let score = metrics::flip_of_region(&every_pixel, &coarse, COARSE_SIZE, &region);
        println!(
            "{method} ({estimate:?}), roughness 0.3: {:.0}% of the reflection differs with the \
             coarse estimate, FLIP {score:.4} against every pixel's own",
            100.0 * differing
        );
        assert!(
            differing > 0.05,
            "{method} ({estimate:?}): only {:.0}% of the reflection's pixels differ with the \
             coarse estimate",
            100.0 * differing
        );
        assert!(
            score <= GLOSSY_FLIP_TARGET / 3.0,
            "{method} ({estimate:?}): the coarse estimate scores {score:.4} against every \
             pixel's own (images in {})",
            save_failure(
                &format!("glossy-coarse-{method}-{estimate:?}"),
                COARSE_SIZE,
                &[("every-pixel", &every_pixel), ("coarse", &coarse)],
            )
            .display()
        );
    }
}

/// A rough floor beside perfect wall mirrors (the mirrors sweep's two facing wall mirrors), in
/// the bare room from the paper's view (b) at roughness 0.5: `texture@1` draws the floor from
/// its own chain, within the 0.05 target against the full truth over the floor's reflection,
/// and each wall mirror sharp, against the same truth (a perfect mirror's one ray) over the
/// screen's reflection in it: mean absolute sRGB difference within 2.0, the exact methods'
/// bound in `tests/every_method.rs`. Measured: FLIP 0.039 (lavapipe) and 0.038 (SwiftShader)
/// on the floor, 0.29 and 0.44 on the walls. The wall mirrors' reflection covers over 1,000
/// px, so the sharp bound is not met by an empty region.
#[test]
fn rough_texture_beside_wall_mirrors_draws_the_floor_rough_and_the_wall_mirrors_sharp() {
    let size = (480, 288);
    let mut scene = video_reflection_lab::bench::sweep::with_mirrors(
        bare_room([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
        3,
    );
    scene.floor.roughness = 0.5;
    let rgba = pattern();
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &rgba,
    };
    let reference = ReferenceScene::new(&scene).unwrap();
    let regions = reference.regions(size);
    let truth = reference.render_glossy(size, &video, &scene.floor.material(), SAMPLING);
    let in_mirror = |wanted: fn(usize) -> bool| -> Vec<bool> {
        let own = (regions.reflection.iter().zip(&regions.mirror))
            .map(|(&r, m)| r && m.is_some_and(wanted))
            .collect::<Vec<bool>>();
        metrics::eroded(&own, size, 3)
    };
    let (floor, walls) = (in_mirror(|m| m == 0), in_mirror(|m| m > 0));
    let wall_pixels = walls.iter().filter(|&&w| w).count();
    assert!(
        wall_pixels > 1000,
        "only {wall_pixels} px of the wall mirrors' reflection"
    );
    let drawn = draw(Method::TEXTURE, &scene, size, &rgba, PATTERN);
    let flip = metrics::flip_of_region(&truth.full, &drawn, size, &floor);
    let sharp = metrics::mean_abs_difference(&truth.full, &drawn, &walls);
    println!("texture@1 beside wall mirrors: floor FLIP {flip:.4}, wall mirrors {sharp:.3} of 255 over {wall_pixels} px");
    if flip > GLOSSY_FLIP_TARGET || sharp > 2.0 {
        save_failure(
            "glossy-texture-wall-mirrors",
            size,
            &[("truth", &truth.full), ("drawn", &drawn)],
        );
    }
    assert!(
        flip <= GLOSSY_FLIP_TARGET,
        "the rough floor: FLIP {flip:.4}"
    );
    assert!(sharp <= 2.0, "the wall mirrors: {sharp:.3} of 255");
}
