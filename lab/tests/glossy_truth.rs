//! The glossy ground truth (`ReferenceScene::render_glossy`): a mirror is today's truth to the
//! bit, the estimate is deterministic, and its own noise (two seeds against each other) is
//! small beside what roughness does to the picture. All on the CPU: nothing here depends on a
//! GPU driver. The sampler's maths is tested in `lab/src/glossy.rs`.
#![cfg(not(target_arch = "wasm32"))]

use glam::Vec3;
use video_reflection::Scene;
use video_reflection_lab::glossy::GlossyMaterial;
use video_reflection_lab::metrics;
use video_reflection_lab::reference::{GlossySampling, ReferenceScene, VideoFrame};
use video_reflection_lab::test_pattern;

const SIZE: (u32, u32) = (192, 108);
const PATTERN: (u32, u32) = (320, 180);

fn with_pattern<T>(f: impl FnOnce(&VideoFrame) -> T) -> T {
    let rgba = test_pattern::frame_rgba(5, PATTERN.0, PATTERN.1);
    f(&VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: &rgba,
    })
}

const SAMPLING: GlossySampling = GlossySampling {
    samples: 256,
    seed: 1,
};

#[test]
fn a_mirror_floor_is_todays_truth_to_the_bit() {
    with_pattern(|video| {
        for (eye, look_at) in [
            ([0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
            ([3.0, 0.6, 4.0], [-1.0, 0.8, -4.0]),
        ] {
            let mut scene = Scene::default();
            scene.camera.eye = Vec3::from(eye);
            scene.camera.look_at = Vec3::from(look_at);
            let reference = ReferenceScene::new(&scene).unwrap();
            let mirror = reference.render_glossy(SIZE, video, &GlossyMaterial::MIRROR, SAMPLING);
            assert!(
                mirror.full == reference.render(SIZE, video),
                "{eye:?}: not today's truth"
            );
            // Schlick with F0 = 1 reflects everything at every angle: the mirror truth of a
            // floor of reflectivity 1.
            let total = GlossyMaterial {
                fresnel_f0: Some(1.0),
                ..GlossyMaterial::MIRROR
            };
            let mut full_mirror = scene.clone();
            full_mirror.floor.reflectivity = 1.0;
            let expected = ReferenceScene::new(&full_mirror)
                .unwrap()
                .render(SIZE, video);
            assert!(
                reference.render_glossy(SIZE, video, &total, SAMPLING).full == expected,
                "{eye:?}: F0 = 1 is not a perfect mirror"
            );
        }
    });
}

/// The estimator's noise, stated: mean FLIP over the reflection region between two seeds'
/// estimates, at 256 samples a pixel. It must stay far below what it is used to judge: the
/// difference roughness makes (the glossy truth against the mirror one), and the 0.05 the
/// glossy methods will be held to.
#[test]
fn the_glossy_truth_is_deterministic_and_its_noise_is_small() {
    with_pattern(|video| {
        let scene = Scene::default().bare();
        let reference = ReferenceScene::new(&scene).unwrap();
        let regions = reference.regions(SIZE);
        let mirror = reference.render(SIZE, video);
        let rough = GlossyMaterial {
            roughness: 0.3,
            fresnel_f0: None,
        };
        let first = reference.render_glossy(SIZE, video, &rough, SAMPLING).full;
        let again = reference.render_glossy(SIZE, video, &rough, SAMPLING).full;
        assert!(first == again, "the same seed gave another image");
        let other = GlossySampling {
            seed: 2,
            ..SAMPLING
        };
        let second = reference.render_glossy(SIZE, video, &rough, other).full;
        let noise = metrics::flip(&first, &second, SIZE, &regions.reflection);
        let blur = metrics::flip(&mirror, &first, SIZE, &regions.reflection);
        println!(
            "roughness 0.3, {} samples: FLIP seed 1 vs 2 {noise:.4}, glossy vs mirror {blur:.4}",
            SAMPLING.samples
        );
        assert!(
            noise > 0.0,
            "two seeds gave the same image: the seed is not used"
        );
        assert!(noise <= 0.03, "the truth's own noise, FLIP {noise:.4}");
        assert!(
            blur >= 4.0 * noise,
            "roughness changes the picture (FLIP {blur:.4}) hardly more than noise ({noise:.4})"
        );
    });
}

/// Contact hardening, in the truth: a rough floor blurs a reflection more the farther what it
/// reflects stands from the floor. A white screen in a black room (the floor black too, its
/// reflectivity 1, so the floor shows the lobe alone): the reflection of the screen's bottom
/// edge, 1.2 m above the floor, is sharper than that of its top edge, 4.8 m above it, and a
/// mirror draws both sharp. A thin vertical slice of the view through the screen's centre,
/// each row averaged across it.
#[test]
fn the_glossy_truth_blurs_far_edges_more_than_near_ones() {
    const SLICE: (u32, u32) = (24, 256);
    let white = vec![255u8; 4 * 16 * 9];
    let video = VideoFrame {
        width: 16,
        height: 9,
        rgba: &white,
    };
    let mut scene = Scene::default().bare();
    scene.room.wall_color = Vec3::ZERO;
    scene.floor.color = Vec3::ZERO;
    scene.floor.reflectivity = 1.0;
    scene.camera.look_at = Vec3::new(0.0, 0.5, -4.0);
    let reference = ReferenceScene::new(&scene).unwrap();
    let floor = reference.regions(SLICE).floor;
    let profile = |image: &[u8]| metrics::row_profile(image, SLICE, &floor);
    let (mirror_near, mirror_far) =
        metrics::edge_widths(&profile(&reference.render(SLICE, &video)));
    let rough = GlossyMaterial {
        roughness: 0.2,
        fresnel_f0: None,
    };
    let glossy = reference
        .render_glossy(SLICE, &video, &rough, SAMPLING)
        .full;
    let (near, far) = metrics::edge_widths(&profile(&glossy));
    println!("edge widths (rows): mirror {mirror_near:.2} and {mirror_far:.2}, roughness 0.2 {near:.2} near the floor and {far:.2} far from it");
    assert!(
        mirror_near <= 1.5 && mirror_far <= 1.5,
        "a mirror's edges are sharp"
    );
    assert!(
        near >= 2.0 * mirror_near.max(0.5),
        "roughness blurs the near edge ({near:.2} rows)"
    );
    assert!(
        far >= 1.5 * near,
        "the far edge ({far:.2} rows) is not blurred more than the near one ({near:.2})"
    );
}

/// The screen-only image (the geometric method's model): for a mirror in the bare room it is
/// the full truth wherever the floor reflects the screen and the floor's own colour (the truth
/// of a floor that reflects nothing) everywhere else, to the bit. With roughness, part of the
/// lobe leaves the screen and meets the walls, which only the full image shows: the two part
/// more, over the reflection region, the rougher the floor.
#[test]
fn the_screen_only_truth_reflects_the_screen_and_nothing_else() {
    with_pattern(|video| {
        let scene = Scene::default().bare();
        let reference = ReferenceScene::new(&scene).unwrap();
        let regions = reference.regions(SIZE);
        let mirror = reference.render_glossy(SIZE, video, &GlossyMaterial::MIRROR, SAMPLING);
        let mut matte = scene.clone();
        matte.floor.reflectivity = 0.0;
        let unreflecting = ReferenceScene::new(&matte).unwrap().render(SIZE, video);
        for (i, &inside) in regions.reflection.iter().enumerate() {
            let expected = if inside { &mirror.full } else { &unreflecting };
            let pixels = 4 * i..4 * i + 4;
            assert_eq!(
                mirror.screen_only[pixels.clone()],
                expected[pixels],
                "pixel {i} (in the reflection: {inside})"
            );
        }
        let parting = |roughness: f32| {
            let material = GlossyMaterial {
                roughness,
                fresnel_f0: None,
            };
            let images = reference.render_glossy(SIZE, video, &material, SAMPLING);
            metrics::flip(&images.full, &images.screen_only, SIZE, &regions.reflection)
        };
        let (smooth, rough) = (parting(0.15), parting(0.3));
        println!("FLIP full vs screen-only over the reflection: roughness 0.15 {smooth:.4}, 0.3 {rough:.4}");
        assert!(
            smooth > 0.0 && rough > 1.5 * smooth,
            "{smooth:.4}, {rough:.4}"
        );
    });
}
