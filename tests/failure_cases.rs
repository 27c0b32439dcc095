//! Where the corner computations fail: the exact closed form (`geometric`, and
//! `geometric-affine`, which places the same corners) against the paper's printed equations
//! (`geometric-paper`, solved numerically), case by case. Each case's outcome is asserted, and
//! the table of them is `docs/failure-cases.md`, which this test regenerates with
//! `UPDATE_FAILURE_TABLE=1` (`make failure-table`) and otherwise checks is current.
#![cfg(not(target_arch = "wasm32"))]

use glam::{Vec2, Vec3};
use video_reflection::bench::exact_corners_px;
use video_reflection::geometry::{paper_reflection_point, reflection_polygon};
use video_reflection::Scene;

const SIZE: (u32, u32) = (1280, 720);
/// Corners closer than this to the exact ones count as correct.
const CORRECT_PX: f64 = 0.5;

#[derive(Debug, Clone, PartialEq)]
enum Outcome {
    /// Within half a pixel of the exact reflection (largest corner error given).
    Correct(f64),
    /// The part of the screen above the floor reflected, the rest cut away, as it should be.
    Clipped,
    /// A reflection drawn in the wrong place: the largest corner error, in pixels.
    Degraded(f64),
    /// No reflection drawn, rightly: there is none to see (or only the part above the floor).
    Declines(String),
    /// The input is refused with an error naming the problem.
    Refused(String),
    /// A reflection drawn where there is none, or none where there is one.
    Wrong(String),
}

impl Outcome {
    fn kind(&self) -> &'static str {
        match self {
            Outcome::Correct(_) | Outcome::Clipped => "correct",
            Outcome::Degraded(_) => "degraded",
            Outcome::Declines(_) => "declines",
            Outcome::Refused(_) => "refused",
            Outcome::Wrong(_) => "wrong",
        }
    }

    fn cell(&self) -> String {
        match self {
            Outcome::Correct(px) => format!("correct ({})", px_text(*px)),
            Outcome::Clipped => "correct: clipped to the part above the floor".into(),
            Outcome::Degraded(px) => format!("degraded: off by {}", px_text(*px)),
            Outcome::Declines(why) => format!("declines: {why}"),
            Outcome::Refused(why) => format!("refused: {why}"),
            Outcome::Wrong(why) => format!("wrong: {why}"),
        }
    }
}

fn px_text(px: f64) -> String {
    if px < 0.01 {
        "< 0.01 px".into()
    } else {
        format!("{px:.2} px")
    }
}

fn by_error(px: f64) -> Outcome {
    if px < CORRECT_PX {
        Outcome::Correct(px)
    } else {
        Outcome::Degraded(px)
    }
}

/// What the exact answer reflects.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Truth {
    /// All four corners, beyond the near plane.
    Whole,
    /// All four corners, but nearer to the eye than the near plane: nothing is visible.
    TooNear,
    /// Only the part of the screen above the floor.
    Part,
    /// Nothing: the eye is on or behind the mirror, or the screen is.
    Nothing,
}

fn truth(scene: &Scene) -> Truth {
    let floor = scene.floor_rect().unwrap();
    let plane = floor.plane();
    let above = scene
        .screen
        .corners
        .iter()
        .filter(|&&c| plane.signed_distance(c) > 0.0)
        .count();
    if plane.signed_distance(scene.camera.eye) <= 0.0 || above == 0 {
        return Truth::Nothing;
    }
    if above < 4 {
        return Truth::Part;
    }
    // View depth of the exact reflection points, in f64.
    let (b, n) = (plane.point().as_dvec3(), plane.normal().as_dvec3());
    let eye = scene.camera.eye.as_dvec3();
    let forward = (scene.camera.look_at.as_dvec3() - eye).normalize();
    let all_too_near = scene.screen.corners.iter().all(|c| {
        let p = c.as_dvec3();
        let mirrored = p - 2.0 * (p - b).dot(n) * n;
        let t = (b - eye).dot(n) / (mirrored - eye).dot(n);
        (t * (mirrored - eye)).dot(forward) < f64::from(scene.camera.near)
    });
    if all_too_near {
        Truth::TooNear
    } else {
        Truth::Whole
    }
}

fn closed_form(scene: &Scene) -> Outcome {
    if let Err(e) = scene.validate() {
        return Outcome::Refused(e.to_string());
    }
    let floor = scene.floor_rect().unwrap();
    let polygon = reflection_polygon(&floor, scene.camera.eye, &scene.screen.corners);
    let finite = polygon
        .iter()
        .flat_map(|p| &p.vertices)
        .all(|v| v.position.is_finite() && v.projective_uv.is_finite());
    assert!(finite, "NaN or infinity in the polygon");
    match (truth(scene), polygon) {
        (Truth::Whole, Some(_)) => {
            let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
            let placed = scene
                .reflection_corners_px(size)
                .expect("the corners exist");
            let exact = exact_corners_px(scene, SIZE);
            by_error(
                exact
                    .iter()
                    .zip(placed)
                    .map(|(e, p)| e.distance(p.as_dvec2()))
                    .fold(0.0, f64::max),
            )
        }
        (Truth::TooNear, _) => Outcome::Declines(
            "the reflection lies nearer than the near plane; the GPU clips it".into(),
        ),
        (Truth::Part, Some(p)) => {
            let on_floor = p
                .vertices
                .iter()
                .all(|v| floor.plane().signed_distance(v.position).abs() < 1e-3);
            let upper = p.vertices.iter().all(|v| v.uv().is_finite());
            if on_floor && upper {
                Outcome::Clipped
            } else {
                Outcome::Wrong("polygon off the floor".into())
            }
        }
        (Truth::Whole | Truth::Part, None) => Outcome::Wrong("draws nothing".into()),
        (Truth::Nothing, Some(_)) => {
            Outcome::Wrong("draws a reflection where there is none".into())
        }
        (Truth::Nothing, None) => Outcome::Declines("no reflection to see".into()),
    }
}

fn printed_equations(scene: &Scene) -> Outcome {
    if let Err(e) = scene.validate() {
        return Outcome::Refused(e.to_string());
    }
    let floor = scene.floor_rect().unwrap();
    let up = scene.camera.up();
    let points: Result<Vec<Vec3>, _> = scene
        .screen
        .corners
        .iter()
        .map(|&c| paper_reflection_point(floor.plane(), scene.camera.eye, up, c))
        .collect();
    match (truth(scene), points) {
        (Truth::Whole, Ok(points)) => {
            let size = Vec2::new(SIZE.0 as f32, SIZE.1 as f32);
            let exact = exact_corners_px(scene, SIZE);
            let error = points
                .iter()
                .zip(exact)
                .map(|(&r, e)| match scene.camera.project_to_pixels(r, size) {
                    Some(p) => e.distance(p.as_dvec2()),
                    None => f64::INFINITY,
                })
                .fold(0.0, f64::max);
            if error.is_finite() {
                by_error(error)
            } else {
                Outcome::Wrong("places a corner behind the eye".into())
            }
        }
        (Truth::TooNear, _) => {
            Outcome::Declines("the reflection lies nearer than the near plane".into())
        }
        (Truth::Whole, Err(e)) => Outcome::Wrong(format!("draws nothing ({e})")),
        (Truth::Part, Err(e)) => {
            Outcome::Wrong(format!("draws nothing of the part above the floor ({e})"))
        }
        (Truth::Part, Ok(_)) => Outcome::Wrong("reflects the part below the floor too".into()),
        (Truth::Nothing, Ok(_)) => Outcome::Wrong("draws a reflection where there is none".into()),
        (Truth::Nothing, Err(e)) => Outcome::Declines(e.to_string()),
    }
}

fn looking(eye: [f32; 3], look_at: [f32; 3]) -> Scene {
    let mut scene = Scene::default();
    scene.camera.eye = Vec3::from(eye);
    scene.camera.look_at = Vec3::from(look_at);
    scene
}

fn shifted_screen(dy: f32) -> Scene {
    let mut scene = looking([0.0, 2.0, 6.0], [0.0, 0.5, -4.0]);
    scene.screen.corners.iter_mut().for_each(|c| c.y += dy);
    scene
}

/// (name, scene, expected outcome of the closed form, of the printed equations).
fn cases() -> Vec<(&'static str, Scene, &'static str, &'static str)> {
    let room = Scene::default().room.depth;
    // Level, so that grazing is not confused with pitch.
    let grazing =
        |fraction: f32| looking([0.0, fraction * room, 6.0], [0.0, fraction * room, -6.0]);
    let pitch = |degrees: f32| {
        looking(
            [0.0, 2.0, 6.0],
            [0.0, 2.0 + 10.0 * degrees.to_radians().tan(), -4.0],
        )
    };
    // Rising towards the screen: the eye and the screen both stay on its front.
    let mut ramp = looking([0.0, 4.0, 3.0], [0.0, 0.0, -3.0]);
    ramp.floor.normal = Vec3::new(0.0, 30f32.to_radians().cos(), -(30f32.to_radians().sin()));
    let mut wall_mirror = looking([0.0, 1.6, 4.0], [6.0, 2.0, -3.0]);
    wall_mirror.floor.point = Vec3::new(5.99, 3.0, 0.0);
    wall_mirror.floor.normal = Vec3::NEG_X;
    wall_mirror.floor.size = Vec2::new(14.0, 6.0);
    let mut far = pitch(-10.0);
    let offset = Vec3::new(1e5, 0.0, 1e5);
    far.floor.point += offset;
    far.screen.corners.iter_mut().for_each(|c| *c += offset);
    far.camera.eye += offset;
    far.camera.look_at += offset;
    let mut tiny = pitch(-10.0);
    let centre = tiny.screen.corners.iter().sum::<Vec3>() / 4.0;
    tiny.screen
        .corners
        .iter_mut()
        .for_each(|c| *c = centre + (*c - centre) * (0.0016 / 6.4));
    let mut zero_area = pitch(-10.0);
    zero_area.screen.corners = [centre; 4];
    let mut no_floor = pitch(-10.0);
    no_floor.floor.normal = Vec3::ZERO;
    vec![
        (
            "level camera over a horizontal floor",
            pitch(0.0),
            "correct",
            "correct",
        ),
        (
            "camera pitched 10° down",
            pitch(-10.0),
            "correct",
            "degraded",
        ),
        (
            "camera pitched 25° down",
            pitch(-25.0),
            "correct",
            "degraded",
        ),
        ("camera pitched 10° up", pitch(10.0), "correct", "degraded"),
        ("30° ramp mirror", ramp, "correct", "degraded"),
        ("vertical wall mirror", wall_mirror, "correct", "wrong"),
        (
            "eye 1e-2 of the room above the floor, level",
            grazing(1e-2),
            "correct",
            "correct",
        ),
        (
            "eye 1e-4 of the room above the floor, level",
            grazing(1e-4),
            "declines",
            "declines",
        ),
        (
            "eye 1e-6 of the room above the floor, level",
            grazing(1e-6),
            "declines",
            "declines",
        ),
        (
            "eye on the floor plane",
            grazing(0.0),
            "declines",
            "declines",
        ),
        (
            "eye below the floor",
            grazing(-0.05),
            "declines",
            "declines",
        ),
        (
            "screen crossing the floor",
            shifted_screen(-2.4),
            "correct",
            "wrong",
        ),
        (
            "screen entirely below the floor",
            shifted_screen(-6.0),
            "declines",
            "declines",
        ),
        ("scene 1e5 units from the origin", far, "degraded", "wrong"),
        ("screen 1.6 mm wide, centred", tiny, "correct", "correct"),
        ("zero-area screen", zero_area, "refused", "refused"),
        ("floor with no normal", no_floor, "refused", "refused"),
    ]
}

fn table() -> (String, Vec<String>) {
    let mut out = String::from(
        "# Where the corner computations fail\n\n\
         Generated by `make failure-table` (`tests/failure_cases.rs`, which also asserts every outcome).\n\
         Errors are the largest distance, at 1280x720, between a reflected corner as the method places\n\
         it and the exact one computed in f64; correct means under half a pixel. `geometric-affine`\n\
         places the same corners as `geometric`.\n\n\
         | case | geometric (closed form) | geometric-paper (printed equations, U = view up) |\n|---|---|---|\n",
    );
    let mut mismatches = Vec::new();
    for (name, scene, expect_closed, expect_paper) in cases() {
        let (closed, paper) = (closed_form(&scene), printed_equations(&scene));
        for (method, outcome, expected) in [
            ("geometric", &closed, expect_closed),
            ("geometric-paper", &paper, expect_paper),
        ] {
            if outcome.kind() != expected {
                mismatches.push(format!(
                    "{name}, {method}: expected {expected}, got {}",
                    outcome.cell()
                ));
            }
        }
        out += &format!("| {name} | {} | {} |\n", closed.cell(), paper.cell());
    }
    (out, mismatches)
}

#[test]
fn every_case_has_its_stated_outcome_and_the_table_is_current() {
    let (table, mismatches) = table();
    println!("{table}");
    assert!(
        mismatches.is_empty(),
        "outcomes differ:\n{}",
        mismatches.join("\n")
    );
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/failure-cases.md");
    if std::env::var_os("UPDATE_FAILURE_TABLE").is_some() {
        std::fs::write(&path, &table).unwrap();
    } else {
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert_eq!(
            committed, table,
            "docs/failure-cases.md is stale: run `make failure-table`"
        );
    }
}
