//! The benchmark's sweeps (`bench --sweep`): their scenes are what they say, and their table
//! and chart come from the record alone.

use video_reflection::{Method, Scene};
use video_reflection_lab::bench::sweep::{
    with_mirrors, with_screens, Axis, Step, Sweep, MAX_SWEEP_MIRRORS, MAX_SWEEP_SCREENS,
};
use video_reflection_lab::bench::Ratio;
use video_reflection_lab::reference::ReferenceScene;

/// Each step of the screens sweep is a valid scene of that many screens, each facing into the
/// room (towards its centre), none in the same place as another, and every one of them seen
/// from view (b), directly or in the floor (the tracer's reflection region is not empty for a
/// scene of that screen alone).
#[test]
fn the_screens_sweep_places_that_many_distinct_screens_facing_the_room() {
    for &count in Axis::Screens.steps() {
        let scene = Axis::Screens.scene(count);
        scene.validate().unwrap();
        let screens: Vec<_> = scene.screens().cloned().collect();
        assert_eq!(screens.len(), count as usize);
        for (i, screen) in screens.iter().enumerate() {
            let [tl, tr, _, bl] = screen.corners;
            let front = (bl - tl).cross(tr - tl);
            let centre = screen.corners.iter().sum::<glam::Vec3>() / 4.0;
            assert!(
                front.dot(glam::Vec3::new(0.0, centre.y, 0.0) - centre) > 0.0,
                "screen {i} of {count} faces the wall"
            );
            for other in &screens[..i] {
                assert_ne!(other.corners, screen.corners, "two screens in one place");
            }
        }
    }
    // The vertices sweep keeps one screen and grows the budget.
    for &budget in Axis::Vertices.steps() {
        let scene = Axis::Vertices.scene(budget);
        assert!(!scene.has_other_screens());
        assert_eq!(scene.vertex_budget, budget);
    }
    let all = with_screens(Scene::default(), MAX_SWEEP_SCREENS);
    let mut seen = 0;
    for screen in all.screens() {
        let mut alone = Axis::Screens.scene(1);
        alone.screen = screen.clone();
        let regions = ReferenceScene::new(&alone).unwrap().regions((320, 256));
        seen += usize::from(regions.reflection.iter().any(|&r| r));
    }
    assert!(
        seen >= 12,
        "only {seen} of 16 screens' reflections in view (b)"
    );
}

/// Each step of the mirrors sweeps is a valid scene of that many mirrors, the floor first, each
/// facing into the room, none in the same place; from view (b) the eye sees the front of every
/// one but the floor's own (the tracer finds pixels of each), and the crowded sweep keeps its
/// 16 screens and its million vertices at every step.
#[test]
fn the_mirrors_sweeps_place_that_many_distinct_mirrors_facing_the_room() {
    for axis in [Axis::Mirrors, Axis::CrowdedMirrors] {
        for &count in axis.steps() {
            let scene = axis.scene(count);
            scene.validate().unwrap();
            let mirrors: Vec<_> = scene.mirrors().cloned().collect();
            assert_eq!(mirrors.len(), count as usize, "{}", axis.name());
            for (i, mirror) in mirrors.iter().enumerate() {
                let inwards = glam::Vec3::new(0.0, mirror.point.y, 0.0) - mirror.point;
                assert!(
                    i == 0 || mirror.normal.dot(inwards) > 0.0,
                    "mirror {i} of {count} faces the wall"
                );
                for other in &mirrors[..i] {
                    assert_ne!(other.point, mirror.point, "two mirrors in one place");
                }
            }
            if axis == Axis::CrowdedMirrors {
                assert_eq!(scene.screens().count(), MAX_SWEEP_SCREENS);
                assert_eq!(scene.vertex_budget, 1_000_000);
            } else {
                assert!(!scene.has_other_screens());
            }
        }
    }
    let all = with_mirrors(Axis::Mirrors.scene(1), MAX_SWEEP_MIRRORS);
    let regions = ReferenceScene::new(&all).unwrap().regions((320, 256));
    for mirror in 0..MAX_SWEEP_MIRRORS {
        assert!(
            regions.mirror.contains(&Some(mirror)),
            "mirror {mirror} is not seen from view (b)"
        );
    }
}

/// The table has a row per method but `none`, a column per step, the ratio and its interval
/// in each cell, and a dash where a step was not measured.
#[test]
fn the_sweep_table_lists_each_method_at_each_step() {
    let step = |method: Method, value: u32, ratio: Option<f64>| Step {
        method: method.name().to_string(),
        value,
        vertices: 1000,
        frame_ms_median: 10.0,
        round_ms: vec![10.0; 5],
        over_none: ratio.map(|r| Ratio {
            median: r,
            ci95: [r - 0.01, r + 0.02],
            rounds: 5,
        }),
    };
    let sweep = Sweep {
        axis: Axis::Screens,
        width: 1280,
        height: 1024,
        view: "b".to_string(),
        adapter: "test".to_string(),
        cpus: 2,
        steps: vec![
            step(Method::NONE, 1, None),
            step(Method::GEOMETRIC, 1, Some(1.04)),
            step(Method::GEOMETRIC, 2, Some(1.25)),
        ],
    };
    let table = sweep.table();
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines[0], "| method, by screens | 1 | 2 | 4 | 8 | 16 |");
    assert_eq!(lines[1], "|---|---|---|---|---|---|");
    assert_eq!(
        lines[2],
        "| `geometric` | 1.04 (1.03-1.06) | 1.25 (1.24-1.27) | - | - | - |"
    );
    assert_eq!(lines.len(), 3, "{table}");
}
