//! The benchmark: methods x resolutions x scene complexity x the paper's two views. Per cell:
//! frames forced to finish (wall time, and GPU time from timestamp queries where the adapter
//! has them), warm-up discarded, methods interleaved in many short rounds in an order shuffled
//! per round, so that drift and the machine's other loads hit them alike, and compared round
//! by round (`bench::paired`, with bootstrap intervals); the video upload is part of every
//! frame. Accuracy against the CPU ground truth per method, view and resolution.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use plotters::prelude::IntoDrawingArea;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use video_reflection::headless::{render_to_rgba, Gpu, Native, TARGET_FORMAT};
use video_reflection::render::{create_target, PassTimestamps};
use video_reflection::scene::PAPER_VERTEX_COUNT;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::bench::{
    camera, chart, corner_error_px, methods, methods_table, pair_with_none, room, scenes, score,
    summarise, table3, to_csv, Accuracies, Accuracy, Cell, Scores, Summary, Timing, COMPLEXITIES,
    PATTERN, RESOLUTIONS, ROUND_FRAMES, VIDEO_FRAMES, VIEWS,
};
use video_reflection_lab::cli::{method_parser, read_gltf_scene};
use video_reflection_lab::reference::{ReferenceScene, VideoFrame};
use video_reflection_lab::test_pattern;

#[derive(Parser)]
#[command(name = "bench")]
struct Args {
    /// A few cells at 1280x1024 (10,494 and 1,000,000 vertices), for a quick check.
    #[arg(long)]
    quick: bool,
    /// The room with every object in view (b)'s reflection (`bench::room`), at 1280x1024 in
    /// that view, for none, stencil, geometric and geometric-occluders: where mirroring only
    /// what the reflection shows cannot save anything.
    #[arg(long, conflicts_with = "quick")]
    crowded: bool,
    /// The rough floor (`glossy.rs`): `geometric` at roughness 0.15, 0.3 and 0.5 timed
    /// against the mirror, every method scored against the GGX ground truth; with --quick,
    /// one resolution and complexity. Writes results.json and glossy.md.
    #[arg(long, conflicts_with_all = ["crowded", "redraw"])]
    glossy: bool,
    /// A glTF scene (.glb, or .gltf beside its buffers) instead of the paper's room: every
    /// method timed and scored against the ground truth in it, from the file's camera (else a
    /// view that frames its screen), at its own vertex count; with --quick, at 1280x1024 only.
    /// A file has no bare variant, so `flip_reflection_bare` is the scene as it is.
    #[arg(long, conflicts_with_all = ["crowded", "glossy", "redraw"])]
    scene: Option<PathBuf>,
    /// One sweep (`bench::sweep`): `vertices` (the paper's axis, one screen) or `screens`
    /// (1 to 16, at the paper's vertex count), each step timed at 1280x1024 in view (b);
    /// writes results.json, table.md and chart.svg.
    #[arg(long, conflicts_with_all = ["quick", "crowded", "glossy", "scene"])]
    sweep: Option<video_reflection_lab::bench::sweep::Axis>,
    /// Draw the chart and the tables again from `OUT_DIR/results.json`, measuring nothing.
    #[arg(long)]
    redraw: bool,
    /// Only these methods besides none, stencil and geometric (which the summary compares
    /// with), comma-separated: for a quick look at one method.
    #[arg(long, value_delimiter = ',', value_parser = method_parser())]
    methods: Vec<Method>,
    /// Timed frames per method and cell, in rounds of `ROUND_FRAMES`.
    #[arg(long, default_value_t = 100)]
    frames: u32,
    /// Frames discarded per cell before timing.
    #[arg(long, default_value_t = 10)]
    warmup: u32,
    /// Where results.json, results.csv, chart.svg, table.md and methods.md go.
    #[arg(long, default_value = "target/bench")]
    out_dir: PathBuf,
}

/// What every frame of one cell draws with.
pub(crate) struct FrameLoop<'a> {
    pub gpu: &'a Gpu,
    pub target: &'a wgpu::TextureView,
    pub size: (u32, u32),
    pub video: &'a [Vec<u8>],
    /// The video frame the next frame uploads: they cycle across calls, so that every frame
    /// uploads pixels unlike the last.
    pub next_video: std::cell::Cell<usize>,
    pub timer: Option<&'a PassTimestamps>,
}

impl FrameLoop<'_> {
    /// Runs `frames` frames of the renderer's current method: each uploads a new video frame,
    /// renders, submits and waits for the GPU to finish. Recorded into `timing` when given.
    pub fn run(&self, renderer: &mut Renderer, frames: u32, mut timing: Option<&mut Timing>) {
        let gpu = self.gpu;
        let first_timed = timing.as_ref().map(|t| t.frame_ms.len());
        for _ in 0..frames {
            let video_frame = self.next_video.get();
            self.next_video.set((video_frame + 1) % self.video.len());
            let pixels = &self.video[video_frame];
            let start = Instant::now();
            let before = renderer.video().uploads();
            renderer
                .video_mut()
                .upload_rgba(&gpu.device, &gpu.queue, PATTERN.0, PATTERN.1, pixels)
                .expect("the pattern fits");
            renderer.render_timed(self.target, self.size, self.timer.map(|t| (t, 0)));
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            let wall = start.elapsed().as_secs_f64() * 1e3;
            if let Some(timing) = timing.as_deref_mut() {
                timing.frame_ms.push(wall);
                timing.frames += 1;
                timing.uploads += renderer.video().uploads() - before;
                if let Some(timer) = self.timer {
                    timing.gpu_ms.extend(
                        pollster::block_on(timer.read_ms(&gpu.device, &gpu.queue, &Native))
                            .expect("timestamps read back"),
                    );
                }
            }
        }
        if let (Some(timing), Some(first)) = (timing, first_timed) {
            let round = &timing.frame_ms[first..];
            timing
                .round_ms
                .push(round.iter().sum::<f64>() / round.len().max(1) as f64);
        }
    }
}

/// A target of `size` pixels for a cell's frames (the view keeps its texture).
pub(crate) fn bench_target(gpu: &Gpu, size: (u32, u32)) -> wgpu::TextureView {
    create_target(
        &gpu.device,
        "bench target",
        size,
        TARGET_FORMAT,
        wgpu::TextureUsages::empty(),
    )
    .create_view(&Default::default())
}

pub(crate) type View = (&'static str, [f32; 3], [f32; 3]);

/// What one run measures: every method in every cell of views x resolutions x complexities.
struct Matrix {
    room: Scene,
    views: Vec<View>,
    resolutions: Vec<(u32, u32)>,
    complexities: Vec<u32>,
    methods: Vec<Method>,
}

impl Matrix {
    fn of(args: &Args) -> Result<Self, String> {
        if let Some(path) = &args.scene {
            let room = read_gltf_scene("bench", path)?;
            let camera = room.camera;
            return Ok(Self {
                views: vec![("file", camera.eye.to_array(), camera.look_at.to_array())],
                resolutions: if args.quick {
                    vec![(1280, 1024)]
                } else {
                    RESOLUTIONS.to_vec()
                },
                complexities: vec![room.vertex_budget],
                methods: methods()
                    .into_iter()
                    .filter(|m| match m.declines(&room) {
                        Some(why) => {
                            eprintln!("bench: {m} left out: {why}");
                            false
                        }
                        None => true,
                    })
                    .collect(),
                room,
            });
        }
        if args.crowded {
            let shown = [
                Method::NONE,
                Method::STENCIL,
                Method::GEOMETRIC,
                Method::GEOMETRIC_OCCLUDERS,
            ];
            return Ok(Self {
                room: room(true),
                views: vec![VIEWS[1]],
                resolutions: vec![(1280, 1024)],
                complexities: COMPLEXITIES.to_vec(),
                methods: methods()
                    .into_iter()
                    .filter(|m| shown.contains(m))
                    .collect(),
            });
        }
        let (resolutions, complexities) = if args.quick {
            (vec![(1280, 1024)], vec![PAPER_VERTEX_COUNT, 1_000_000])
        } else {
            (RESOLUTIONS.to_vec(), COMPLEXITIES.to_vec())
        };
        let always = [Method::NONE, Method::STENCIL, Method::GEOMETRIC];
        let chosen =
            |m: &Method| args.methods.is_empty() || always.contains(m) || args.methods.contains(m);
        Ok(Self {
            room: room(false),
            views: VIEWS.to_vec(),
            resolutions,
            complexities,
            methods: methods().into_iter().filter(chosen).collect(),
        })
    }
}

/// Every method's accuracy at one view and resolution.
fn accuracy(
    gpu: &Gpu,
    matrix: &Matrix,
    view: &View,
    size: (u32, u32),
    pattern: &[u8],
) -> Vec<(Method, Accuracy)> {
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: pattern,
    };
    let scores_of = |scene: Scene| -> Vec<Scores> {
        let reference = ReferenceScene::new(&scene).expect("a valid scene");
        let truth = reference.render(size, &video);
        let regions = reference.regions(size);
        let mut renderer =
            Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene).expect("a valid scene");
        renderer
            .video_mut()
            .upload_rgba(&gpu.device, &gpu.queue, PATTERN.0, PATTERN.1, pattern)
            .expect("the pattern fits");
        matrix
            .methods
            .iter()
            .map(|&method| {
                renderer.set_method(method);
                let image = render_to_rgba(&mut renderer, size).expect("readback");
                score(&truth, &image, size, &regions)
            })
            .collect()
    };
    let (full, bare) = scenes(&matrix.room, view);
    let corner_error = corner_error_px(&full, size);
    let (full, bare) = (scores_of(full), scores_of(bare));
    matrix
        .methods
        .iter()
        .copied()
        .zip(full.iter().zip(&bare))
        .map(|(method, (full, bare))| (method, Accuracy::new(method, full, bare, corner_error)))
        .collect()
}

fn run(args: &Args) -> Result<(), String> {
    let gpu = Gpu::new().map_err(|e| e.to_string())?;
    if let (true, Some(_)) = (args.redraw, args.sweep) {
        let path = args.out_dir.join("results.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let sweep = serde_json::from_str(&text)
            .map_err(|e| format!("{} is not a sweep's results: {e}", path.display()))?;
        return crate::sweep::write(&sweep, &args.out_dir);
    }
    if args.redraw {
        let path = args.out_dir.join("results.json");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let json: serde_json::Value = serde_json::from_str(&text)
            .map_err(|e| format!("{} is not JSON: {e}", path.display()))?;
        let cells: Vec<Cell> = serde_json::from_value(json["cells"].clone())
            .map_err(|e| format!("{}: cells: {e}", path.display()))?;
        return write_outputs(args, &gpu, &cells, &summarise(&cells));
    }
    if let Some(axis) = args.sweep {
        return crate::sweep::run(&gpu, axis, args.frames, args.warmup, &args.out_dir);
    }
    if args.glossy {
        return crate::glossy::run(&gpu, args.quick, args.frames, args.warmup, &args.out_dir);
    }
    let timer = PassTimestamps::new(&gpu.device, &gpu.queue, 1);
    eprintln!(
        "bench: adapter {:?} ({:?}), GPU timestamps: {}",
        gpu.adapter_info.name,
        gpu.adapter_info.device_type,
        if timer.is_some() {
            "yes"
        } else {
            "no (wall time only)"
        }
    );
    let matrix = Matrix::of(args)?;
    let methods = || matrix.methods.iter().copied();
    // Seeded: the same run shuffles its rounds the same way.
    let mut rng = SmallRng::seed_from_u64(0x726f756e64);
    let video: Vec<Vec<u8>> = (0..VIDEO_FRAMES)
        .map(|f| test_pattern::frame_rgba(f, PATTERN.0, PATTERN.1))
        .collect();
    let mut accuracies = Accuracies::default();
    for view in &matrix.views {
        for &size in &matrix.resolutions {
            eprintln!("bench: accuracy, view ({}), {}x{}", view.0, size.0, size.1);
            for (method, acc) in accuracy(&gpu, &matrix, view, size, &video[0]) {
                accuracies.insert(view.0, size, method, acc);
            }
        }
    }
    let mut cells = Vec::new();
    for &budget in &matrix.complexities {
        for view in &matrix.views {
            let mut scene = Scene {
                vertex_budget: budget,
                ..matrix.room.clone()
            };
            scene.camera = camera(&matrix.room, view);
            let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene)
                .map_err(|e| e.to_string())?;
            for &size in &matrix.resolutions {
                eprintln!(
                    "bench: timing {budget} vertices, view ({}), {}x{}",
                    view.0, size.0, size.1
                );
                let target = bench_target(&gpu, size);
                let mut timings: Vec<Timing> = methods().map(|_| Timing::default()).collect();
                let frame_loop = FrameLoop {
                    gpu: &gpu,
                    target: &target,
                    size,
                    video: &video,
                    next_video: Default::default(),
                    timer: timer.as_ref(),
                };
                for method in methods() {
                    renderer.set_method(method);
                    frame_loop.run(&mut renderer, args.warmup, None);
                }
                let mut order: Vec<usize> = (0..timings.len()).collect();
                for _ in 0..args.frames.div_ceil(ROUND_FRAMES) {
                    order.shuffle(&mut rng);
                    for &i in &order {
                        renderer.set_method(matrix.methods[i]);
                        frame_loop.run(&mut renderer, 1, None);
                        frame_loop.run(&mut renderer, ROUND_FRAMES, Some(&mut timings[i]));
                    }
                }
                for (method, timing) in methods().zip(&mut timings) {
                    let accuracy = accuracies.get(view.0, size, method);
                    let place = ((size, view.0), (budget, renderer.vertex_count()));
                    let cell = Cell::new(method, place.0, place.1, timing, accuracy);
                    cells.push(cell.with_mirrored(method, renderer.scene()));
                }
            }
        }
    }
    pair_with_none(&mut cells);
    let summary = summarise(&cells);
    write_outputs(args, &gpu, &cells, &summary)?;
    println!(
        "{}",
        serde_json::to_string(&summary).map_err(|e| e.to_string())?
    );
    Ok(())
}

fn write_outputs(args: &Args, gpu: &Gpu, cells: &[Cell], summary: &Summary) -> Result<(), String> {
    let fail =
        |e: &dyn std::fmt::Display| format!("cannot write to {}: {e}", args.out_dir.display());
    std::fs::create_dir_all(&args.out_dir).map_err(|e| fail(&e))?;
    let machine = serde_json::json!({
        "adapter": gpu.adapter_info.name,
        "device_type": format!("{:?}", gpu.adapter_info.device_type),
        "driver": gpu.adapter_info.driver_info,
        "cpus": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
        "note": "software rendering: figures compare methods with each other, not with real GPUs",
    });
    let json = serde_json::json!({ "machine": machine, "summary": summary, "cells": cells });
    let path = |name: &str| args.out_dir.join(name);
    std::fs::write(
        path("results.json"),
        serde_json::to_string_pretty(&json).map_err(|e| fail(&e))?,
    )
    .map_err(|e| fail(&e))?;
    std::fs::write(path("results.csv"), to_csv(cells)).map_err(|e| fail(&e))?;
    std::fs::write(path("table.md"), table3(cells)).map_err(|e| fail(&e))?;
    std::fs::write(path("methods.md"), methods_table(summary)).map_err(|e| fail(&e))?;
    let chart_path = path("chart.svg");
    let svg = plotters_svg::SVGBackend::new(&chart_path, (1400, 760)).into_drawing_area();
    let title = format!(
        "Cost against error on the same work, software rendering ({}): frame time relative to none in the same cell",
        gpu.adapter_info.name
    );
    chart::draw(&svg, cells, &title).map_err(|e| fail(&e))?;
    Ok(())
}

pub fn main() -> ExitCode {
    video_reflection::headless::ensure_runtime_dir();
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("bench: {message}");
            ExitCode::FAILURE
        }
    }
}
