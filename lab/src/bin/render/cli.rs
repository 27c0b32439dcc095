//! The `render` command line: parse, render one frame, write the PNG and the report.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use glam::{Vec2, Vec3};
use video_reflection::geometry::paper_reflection_corners;
use video_reflection::headless::{render_to_rgba, Gpu};
use video_reflection::render::registry::PlacedCorners;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::cli::{is_gltf, method_parser, read_gltf_scene};
use video_reflection_lab::reference::{GlossySampling, ReferenceScene, VideoFrame};
use video_reflection_lab::{png_file, test_pattern};

/// Draws one frame of a reflection method to a PNG (the camera's up is world +y).
#[derive(Parser)]
#[command(name = "render")]
struct Args {
    /// The reflection method.
    #[arg(long, required_unless_present = "dump_scene", value_parser = method_parser())]
    method: Option<Method>,
    /// Image size, WIDTHxHEIGHT.
    #[arg(long, value_parser = parse_size, required_unless_present = "dump_scene")]
    size: Option<(u32, u32)>,
    /// Eye position X,Y,Z (default: the scene's camera).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    eye: Option<Vec3>,
    /// Point looked at X,Y,Z (default: the scene's camera).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    look_at: Option<Vec3>,
    /// A scene: a glTF 2.0 file (.glb, or .gltf beside its buffers) with a screen and a mirror
    /// (src/scene/gltf.rs says how they are found), or a scene description (JSON); the
    /// built-in scene when absent.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Frame number of the test pattern that plays the video's role.
    #[arg(long, default_value_t = 0)]
    frame: u32,
    /// Where to write the PNG.
    #[arg(long, required_unless_present = "dump_scene")]
    out: Option<PathBuf>,
    /// Draw the CPU ray-traced ground truth instead of the method (the report still
    /// describes the method's corners).
    #[arg(long)]
    ground_truth: bool,
    /// The floor's GGX roughness (default: the scene's, a mirror in the built-in scene).
    #[arg(long, allow_hyphen_values = true)]
    roughness: Option<f32>,
    /// Schlick's Fresnel with this reflectance at normal incidence (0.04 for polished stone)
    /// instead of the scene's constant reflectivity.
    #[arg(long, allow_hyphen_values = true)]
    fresnel_f0: Option<f32>,
    /// With --ground-truth and a rough floor: samples of the lobe per floor pixel, and the
    /// seed of their per-pixel shifts.
    #[arg(long, requires = "ground_truth", default_value_t = 1024)]
    samples: u32,
    #[arg(long, requires = "ground_truth", default_value_t = 1)]
    seed: u32,
    /// With --ground-truth: the floor reflecting the screen alone (the geometric method's
    /// model, against which it is judged) instead of the whole room.
    #[arg(long, requires = "ground_truth")]
    screen_only: bool,
    /// Print a JSON report as the last line on stdout; its `reflection_corners_px` are the
    /// screen's reflected corners where the chosen method places them.
    #[arg(long)]
    report: bool,
    /// Print the resolved scene JSON and exit.
    #[arg(long)]
    dump_scene: bool,
}

/// The test pattern's size: 16:9, like the screen.
const PATTERN_SIZE: (u32, u32) = (640, 360);

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let (w, h) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WIDTHxHEIGHT, got {text:?}"))?;
    let parse = |s: &str| match s.trim().parse::<u32>() {
        Ok(v @ 1..=8192) => Ok(v),
        _ => Err(format!("size {s:?} must be a whole number from 1 to 8192")),
    };
    Ok((parse(w)?, parse(h)?))
}

fn parse_vec3(text: &str) -> Result<Vec3, String> {
    let parts: Vec<f32> = text
        .split(',')
        .map(|p| p.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("expected X,Y,Z numbers, got {text:?}: {e}"))?;
    match parts[..] {
        [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vec3::new(x, y, z)),
        [_, _, _] => Err(format!("{text:?} has a value that is not finite")),
        _ => Err(format!("expected three numbers X,Y,Z, got {}", parts.len())),
    }
}

fn run(args: Args) -> Result<(), String> {
    let mut scene = match &args.scene {
        Some(path) if is_gltf(path) => {
            let scene = read_gltf_scene("render", path)?;
            if args.dump_scene {
                return Err(format!(
                    "{}: a glTF scene's triangles have no JSON description to dump",
                    path.display()
                ));
            }
            scene
        }
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| format!("cannot read scene {}: {e}", path.display()))?;
            Scene::from_json(&text).map_err(|e| format!("{}: {e}", path.display()))?
        }
        None => Scene::default(),
    };
    scene.camera.eye = args.eye.unwrap_or(scene.camera.eye);
    scene.camera.look_at = args.look_at.unwrap_or(scene.camera.look_at);
    scene.floor.roughness = args.roughness.unwrap_or(scene.floor.roughness);
    scene.floor.fresnel_f0 = args.fresnel_f0.or(scene.floor.fresnel_f0);
    scene.validate().map_err(|e| e.to_string())?;
    if args.dump_scene {
        println!("{}", scene.to_json_pretty());
        return Ok(());
    }
    let (method, size, out) = match (args.method, args.size, &args.out) {
        (Some(m), Some(s), Some(o)) => (m, s, o),
        _ => unreachable!("clap requires them without --dump-scene"),
    };
    // The ground truth draws any scene; a method that declines one says why.
    if !args.ground_truth {
        method.draws(&scene).map_err(|e| e.to_string())?;
    }
    let gpu = Gpu::new().map_err(|e| e.to_string())?;
    let mut renderer = Renderer::new(
        &gpu.device,
        &gpu.queue,
        video_reflection::headless::TARGET_FORMAT,
        scene,
    )
    .map_err(|e| e.to_string())?;
    renderer.set_method(method);
    let (pw, ph) = PATTERN_SIZE;
    let pattern = test_pattern::frame_rgba(args.frame, pw, ph);
    renderer
        .video_mut()
        .upload_rgba(&gpu.device, &gpu.queue, pw, ph, &pattern)
        .map_err(|e| e.to_string())?;
    let pixels = if args.ground_truth {
        let video = VideoFrame {
            width: pw,
            height: ph,
            rgba: &pattern,
        };
        let material = renderer.scene().floor.material();
        let sampling = GlossySampling {
            samples: args.samples,
            seed: args.seed,
        };
        let images = ReferenceScene::new(renderer.scene())
            .map_err(|e| e.to_string())?
            .render_glossy(size, &video, &material, sampling);
        if args.screen_only {
            images.screen_only
        } else {
            images.full
        }
    } else {
        render_to_rgba(&mut renderer, size).map_err(|e| e.to_string())?
    };
    write_png(out, size, &pixels)?;
    if args.report {
        let corners = corners_placed_by(method, renderer.scene(), size);
        let report = serde_json::json!({
            "method": method.name(),
            "size": [size.0, size.1],
            "eye": renderer.scene().camera.eye.to_array(),
            "look_at": renderer.scene().camera.look_at.to_array(),
            "frame": args.frame,
            "vertex_count": renderer.vertex_count(),
            "adapter": gpu.adapter_info.name,
            "out": out.display().to_string(),
            "reflection_corners_px": corners.map(|c| c.map(|p| [p.x, p.y])),
        });
        println!("{report}");
    }
    Ok(())
}

/// Where `method` itself places the screen's four reflected corners, in pixels, before any
/// clipping (the registry says how it places them): the closed form for `stencil` (whose
/// mirrored screen lands exactly there), `geometric` and `geometric-affine`; the printed
/// equations for `geometric-paper`. `None` when the method draws no reflection or a corner has
/// no point in front of the eye.
fn corners_placed_by(method: Method, scene: &Scene, (w, h): (u32, u32)) -> Option<[Vec2; 4]> {
    let size = Vec2::new(w as f32, h as f32);
    match method.placed_corners() {
        PlacedCorners::NoReflection => None,
        PlacedCorners::Exact => scene.reflection_corners_px(size),
        PlacedCorners::PrintedEquations => {
            let (floor, camera) = (scene.floor_rect().ok()?, &scene.camera);
            let points = paper_reflection_corners(
                floor.plane(),
                camera.eye,
                camera.up(),
                &scene.screen.corners,
            )
            .ok()?;
            let px = points.map(|r| camera.project_to_pixels(r, size));
            Some([px[0]?, px[1]?, px[2]?, px[3]?])
        }
    }
}

fn write_png(path: &std::path::Path, size: (u32, u32), rgba: &[u8]) -> Result<(), String> {
    png_file::write_rgba(path, size, rgba)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

pub fn main() -> ExitCode {
    video_reflection::headless::ensure_runtime_dir();
    let args = Args::parse();
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("render: {message}");
            ExitCode::FAILURE
        }
    }
}
