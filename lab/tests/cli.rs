//! The `render` command as scripts use it: its report, its scene dump, its errors.
#![cfg(not(target_arch = "wasm32"))]

use std::process::{Command, Output};

use glam::Vec3;
use serde_json::Value;
use video_reflection::Scene;
use video_reflection_lab::bench::exact_corners_px;

/// The sample scene `make scenes` writes.
const PAPER_ROOM: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../www/scenes/paper-room.glb");

/// Runs `render` as a user would by hand: with no `XDG_RUNTIME_DIR`, which it must cope with
/// quietly.
fn render(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_render"))
        .args(args)
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .expect("the render binary runs")
}

/// Runs `render` with `args`, which must succeed, and parses the report on its last line.
fn report(args: &[&str]) -> Value {
    let run = render(args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(
        !stderr.contains("XDG_RUNTIME_DIR"),
        "a run without XDG_RUNTIME_DIR warns about it: {stderr}"
    );
    let stdout = String::from_utf8(run.stdout).unwrap();
    serde_json::from_str(stdout.lines().last().unwrap()).unwrap()
}

fn out_path(name: &str) -> String {
    // Cargo's scratch folder for integration tests, in the workspace's target/.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("test-output");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).display().to_string()
}

/// The `reflection_corners_px` that `render --report` gives for `method` at `size`.
fn reported_corners(
    method: &str,
    size: &str,
    eye: &str,
    look_at: &str,
    out: &str,
) -> Vec<[f32; 2]> {
    let args = [
        "--method",
        method,
        "--size",
        size,
        "--eye",
        eye,
        "--look-at",
        look_at,
        "--out",
        out,
        "--report",
    ];
    serde_json::from_value(report(&args)["reflection_corners_px"].clone()).unwrap()
}

#[test]
fn reported_corners_agree_with_an_independent_computation() {
    let dump = render(&["--dump-scene"]);
    assert!(
        dump.status.success(),
        "{}",
        String::from_utf8_lossy(&dump.stderr)
    );
    // The dumped scene is all the lab's f64 mirror oracle needs.
    let dumped = Scene::from_json(&String::from_utf8(dump.stdout).unwrap()).unwrap();
    for (eye, look_at) in [
        ("0,2,6", "0,1.4,-4"),
        ("-3,1,4", "1,0.5,-6"),
        ("2.5,4,5", "0,0,-5"),
    ] {
        let out = out_path("cli-report.png");
        let reported = reported_corners("geometric", "320x200", eye, look_at, &out);
        let parse = |s: &str| {
            Vec3::from_slice(
                &s.split(',')
                    .map(|v| v.parse().unwrap())
                    .collect::<Vec<f32>>(),
            )
        };
        let mut scene = dumped.clone();
        (scene.camera.eye, scene.camera.look_at) = (parse(eye), parse(look_at));
        let expected = exact_corners_px(&scene, (320, 200));
        for (r, e) in reported.iter().zip(&expected) {
            assert!(
                (f64::from(r[0]) - e.x).abs() < 0.01 && (f64::from(r[1]) - e.y).abs() < 0.01,
                "eye {eye}: reported {r:?}, expected {e:?}"
            );
        }
        assert!(
            std::fs::metadata(&out).unwrap().len() > 1000,
            "no PNG written"
        );
    }
}

#[test]
fn no_reflection_reports_null_corners() {
    let out = out_path("cli-below.png");
    for args in [
        vec!["--method", "geometric", "--eye", "0,-1,5"],
        vec!["--method", "none", "--eye", "0,2,6"],
    ] {
        let mut all = args.clone();
        all.extend([
            "--size",
            "64x36",
            "--look-at",
            "0,1,-5",
            "--out",
            &out,
            "--report",
        ]);
        let report = report(&all);
        assert_eq!(report["reflection_corners_px"], Value::Null, "{args:?}");
    }
}

#[test]
fn bad_input_gets_a_clear_error_and_no_panic() {
    let bad_scene = out_path("cli-bad-scene.json");
    let mut scene: Value = serde_json::from_slice(&render(&["--dump-scene"]).stdout).unwrap();
    scene["floor"]["reflectivity"] = 3.0.into();
    std::fs::write(&bad_scene, scene.to_string()).unwrap();
    let not_json = out_path("cli-not-json.json");
    std::fs::write(&not_json, "{ this is not json").unwrap();
    let not_glb = out_path("cli-not-gltf.glb");
    std::fs::write(&not_glb, "glTF, or so it says").unwrap();
    // The paper's room without its screen: the floor alone marked.
    let no_screen = out_path("cli-no-screen.glb");
    let mut room = video_reflection_lab::glb::from_scene(&Scene::default());
    room.meshes.retain(|m| m.name != "screen");
    std::fs::write(&no_screen, video_reflection_lab::glb::write_glb(&room)).unwrap();
    let wall_mirror = out_path("cli-wall-mirror.glb");
    let room = video_reflection_lab::showroom::showroom_with_a_wall_mirror();
    std::fs::write(&wall_mirror, video_reflection_lab::glb::write_glb(&room)).unwrap();
    let out = out_path("cli-bad.png");
    let base = ["--size", "64x36", "--out", out.as_str()];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--method", "mirror"], "mirror"),
        (vec!["--method", "geometric", "--size", "0x36"], "size"),
        (
            vec!["--method", "geometric", "--eye", "1,2"],
            "three numbers",
        ),
        (
            vec!["--method", "geometric", "--eye", "1,nan,2"],
            "not finite",
        ),
        (
            vec![
                "--method",
                "geometric",
                "--scene",
                "/nonexistent/scene.json",
            ],
            "cannot read scene",
        ),
        (
            vec!["--method", "geometric", "--scene", &bad_scene],
            "floor.reflectivity",
        ),
        (
            vec!["--method", "geometric", "--scene", &not_json],
            "scene JSON",
        ),
        (
            vec!["--method", "geometric", "--look-at", "0,2,6"],
            "camera.look_at",
        ),
        // The same rule as the page's setCamera (one place: Scene::validate).
        (
            vec![
                "--method",
                "geometric",
                "--eye",
                "0,3,0",
                "--look-at",
                "0,0,0",
            ],
            "cannot be vertical",
        ),
        // The floor's material: checked as the scene's fields are.
        (
            vec![
                "--method",
                "stencil",
                "--ground-truth",
                "--roughness",
                "1.5",
            ],
            "`floor.roughness` is 1.5",
        ),
        (
            vec!["--method", "geometric", "--fresnel-f0", "-0.1"],
            "`floor.fresnel_f0` is -0.1",
        ),
        // A glTF scene: a file that is none, and one without a screen.
        (
            vec!["--method", "geometric", "--scene", &not_glb],
            "not a glTF 2.0 file",
        ),
        (
            vec!["--method", "geometric", "--scene", &no_screen],
            "no screen found",
        ),
        // A method that declines the scene (the registry's `declines`).
        (
            vec!["--method", "geometric-paper", "--scene", &wall_mirror],
            "geometric-paper cannot draw this scene: the paper's equations are for a floor",
        ),
    ];
    for (args, expected) in cases {
        let mut all: Vec<&str> = base.to_vec();
        all.extend(args.iter().copied());
        let run = render(&all);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?} succeeded");
        assert!(
            stderr.contains(expected),
            "{args:?}: stderr does not name {expected:?}: {stderr}"
        );
        assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
    }
}

/// Each method's report gives the corners that method places: `geometric-paper`'s own (from
/// the printed equations), which agree with the closed form only for a level camera over a
/// horizontal floor.
#[test]
fn reported_corners_are_the_chosen_methods_own() {
    let out = out_path("cli-paper.png");
    let corners = |method: &str, eye: &str, look_at: &str| {
        reported_corners(method, "320x180", eye, look_at, &out)
    };
    let largest_gap = |a: &[[f32; 2]], b: &[[f32; 2]]| {
        a.iter()
            .zip(b)
            .map(|(p, q)| (p[0] - q[0]).hypot(p[1] - q[1]))
            .fold(0.0, f32::max)
    };
    // Level: the printed equations are right, to well under a pixel.
    let level = ("0,2,6", "0,2,-4");
    let gap = largest_gap(
        &corners("geometric-paper", level.0, level.1),
        &corners("geometric", level.0, level.1),
    );
    assert!(
        gap < 0.05,
        "level camera: paper and closed form differ by {gap} px"
    );
    // Pitched and off-centre: they are not, by many pixels (the failure table has the figures).
    let pitched = ("1.5,1.2,2", "0,0,-4");
    let gap = largest_gap(
        &corners("geometric-paper", pitched.0, pitched.1),
        &corners("geometric", pitched.0, pitched.1),
    );
    assert!(
        gap > 2.0,
        "pitched camera: paper's corners reported as the closed form's ({gap} px apart)"
    );
    assert_eq!(
        corners("stencil", pitched.0, pitched.1),
        corners("geometric", pitched.0, pitched.1),
        "stencil's mirrored screen lands on the closed form's corners"
    );
}

/// `render --scene paper-room.glb` draws what `render` draws of the built-in room: the same
/// PNG, byte for byte, for the method and pose a script would give (the file's camera
/// replaced by `--eye` and `--look-at`, as for a JSON scene); and `--ground-truth` traces it.
#[test]
fn a_gltf_scene_renders_as_the_built_in_room() {
    let built_in = out_path("cli-built-in.png");
    let from_file = out_path("cli-from-glb.png");
    let pose = [
        "--method",
        "stencil",
        "--size",
        "96x54",
        "--eye",
        "0,2,6",
        "--look-at",
        "0,1.4,-4",
    ];
    for (out, scene) in [(&built_in, None), (&from_file, Some(PAPER_ROOM))] {
        let mut args: Vec<&str> = pose.to_vec();
        args.extend(["--out", out.as_str()]);
        if let Some(scene) = scene {
            args.extend(["--scene", scene]);
        }
        let run = render(&args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let (a, b) = (
        std::fs::read(&built_in).unwrap(),
        std::fs::read(&from_file).unwrap(),
    );
    assert!(a == b, "{built_in} and {from_file} differ");

    // And its ground truth, traced on the file's triangles (tests/scene_import.rs compares it
    // with the built-in room's).
    let truth = out_path("cli-glb-truth.png");
    let mut args: Vec<&str> = pose.to_vec();
    args.extend([
        "--ground-truth",
        "--scene",
        PAPER_ROOM,
        "--out",
        truth.as_str(),
    ]);
    let run = render(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let written = std::fs::read(&truth).unwrap();
    assert!(written.starts_with(b"\x89PNG"), "{truth} is not a PNG");
}
