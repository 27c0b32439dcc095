//! The benchmark: methods x resolutions x scene complexity x the paper's two views. Per cell:
//! frames forced to finish (wall time, and GPU time from timestamp queries where the adapter
//! has them), warm-up discarded, methods interleaved in rounds so drift hits them alike; the
//! video upload is part of every frame. Accuracy against the CPU ground truth per method,
//! view and resolution.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use plotters::prelude::IntoDrawingArea;
use video_reflection::headless::{render_to_rgba, Gpu, Native, TARGET_FORMAT};
use video_reflection::render::{create_target, PassTimestamps};
use video_reflection::scene::PAPER_VERTEX_COUNT;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::bench::{
    camera, chart, corner_error_px, methods, methods_table, scenes, score, summarise, table3,
    to_csv, Accuracies, Accuracy, Cell, Scores, Summary, Timing, COMPLEXITIES, PATTERN,
    RESOLUTIONS, ROUNDS, VIDEO_FRAMES, VIEWS,
};
use video_reflection_lab::reference::{ReferenceScene, VideoFrame};
use video_reflection_lab::test_pattern;

#[derive(Parser)]
#[command(name = "bench")]
struct Args {
    /// A few cells at 1280x1024 (10,494 and 1,000,000 vertices), for a quick check.
    #[arg(long)]
    quick: bool,
    /// Timed frames per cell.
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
struct FrameLoop<'a> {
    gpu: &'a Gpu,
    target: &'a wgpu::TextureView,
    size: (u32, u32),
    video: &'a [Vec<u8>],
    timer: Option<&'a PassTimestamps>,
}

impl FrameLoop<'_> {
    /// Runs `frames` frames of the renderer's current method: each uploads a new video frame,
    /// renders, submits and waits for the GPU to finish. Recorded into `timing` when given.
    fn run(&self, renderer: &mut Renderer, frames: u32, mut timing: Option<&mut Timing>) {
        let gpu = self.gpu;
        for frame in 0..frames {
            let pixels = &self.video[frame as usize % self.video.len()];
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
    }
}

/// Every method's accuracy at one view and resolution.
fn accuracy(
    gpu: &Gpu,
    view: &(&str, [f32; 3], [f32; 3]),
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
        methods()
            .into_iter()
            .map(|method| {
                renderer.set_method(method);
                let image = render_to_rgba(&mut renderer, size).expect("readback");
                score(&truth, &image, size, &regions)
            })
            .collect()
    };
    let (full, bare) = scenes(view);
    let corner_error = corner_error_px(&full, size);
    let (full, bare) = (scores_of(full), scores_of(bare));
    methods()
        .into_iter()
        .zip(full.iter().zip(&bare))
        .map(|(method, (full, bare))| (method, Accuracy::new(method, full, bare, corner_error)))
        .collect()
}

fn run(args: &Args) -> Result<(), String> {
    let gpu = Gpu::new().map_err(|e| e.to_string())?;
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
    let (resolutions, complexities): (&[(u32, u32)], &[u32]) = if args.quick {
        (&[(1280, 1024)], &[PAPER_VERTEX_COUNT, 1_000_000])
    } else {
        (&RESOLUTIONS, &COMPLEXITIES)
    };
    let video: Vec<Vec<u8>> = (0..VIDEO_FRAMES)
        .map(|f| test_pattern::frame_rgba(f, PATTERN.0, PATTERN.1))
        .collect();
    let mut accuracies = Accuracies::default();
    for view in &VIEWS {
        for &size in resolutions {
            eprintln!("bench: accuracy, view ({}), {}x{}", view.0, size.0, size.1);
            for (method, acc) in accuracy(&gpu, view, size, &video[0]) {
                accuracies.insert(view.0, size, method, acc);
            }
        }
    }
    let mut cells = Vec::new();
    for &budget in complexities {
        for view in &VIEWS {
            let mut scene = Scene {
                vertex_budget: budget,
                ..Scene::default()
            };
            scene.camera = camera(view);
            let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene)
                .map_err(|e| e.to_string())?;
            for &size in resolutions {
                eprintln!(
                    "bench: timing {budget} vertices, view ({}), {}x{}",
                    view.0, size.0, size.1
                );
                let texture = create_target(
                    &gpu.device,
                    "bench target",
                    size,
                    TARGET_FORMAT,
                    wgpu::TextureUsages::empty(),
                );
                let target = texture.create_view(&Default::default());
                let mut timings: Vec<Timing> =
                    methods().iter().map(|_| Timing::default()).collect();
                let frame_loop = FrameLoop {
                    gpu: &gpu,
                    target: &target,
                    size,
                    video: &video,
                    timer: timer.as_ref(),
                };
                for method in methods() {
                    renderer.set_method(method);
                    frame_loop.run(&mut renderer, args.warmup, None);
                }
                for _ in 0..ROUNDS {
                    for (method, timing) in methods().into_iter().zip(&mut timings) {
                        renderer.set_method(method);
                        frame_loop.run(&mut renderer, args.frames.div_ceil(ROUNDS), Some(timing));
                    }
                }
                for (method, timing) in methods().into_iter().zip(&mut timings) {
                    let accuracy = accuracies.get(view.0, size, method);
                    let place = ((size, view.0), (budget, renderer.vertex_count()));
                    cells.push(Cell::new(method, place.0, place.1, timing, accuracy));
                }
            }
        }
    }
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
    let svg = plotters_svg::SVGBackend::new(&chart_path, (1200, 560)).into_drawing_area();
    let title = format!(
        "Frame time against error, software rendering ({}); one point per method, resolution, complexity, view",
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
