//! `bench --sweep AXIS`: the methods of `bench::sweep::METHODS` timed at each step of the axis,
//! in shuffled rounds, each paired with `none` at the same step; writes results.json,
//! table.md and chart.svg (see `video_reflection_lab::bench::sweep`).

use std::path::Path;

use plotters::prelude::IntoDrawingArea;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use video_reflection::headless::{Gpu, TARGET_FORMAT};
use video_reflection::Renderer;
use video_reflection_lab::bench::sweep::{Axis, Step, Sweep, METHODS, SIZE};
use video_reflection_lab::bench::{median, Timing, PATTERN, ROUND_FRAMES, VIDEO_FRAMES, VIEWS};
use video_reflection_lab::test_pattern;

use crate::{bench_target, FrameLoop};

pub fn run(gpu: &Gpu, axis: Axis, frames: u32, warmup: u32, out_dir: &Path) -> Result<(), String> {
    // Seeded: the same run shuffles its rounds the same way.
    let mut rng = SmallRng::seed_from_u64(0x7377656570);
    let video: Vec<Vec<u8>> = (0..VIDEO_FRAMES)
        .map(|f| test_pattern::frame_rgba(f, PATTERN.0, PATTERN.1))
        .collect();
    let target = bench_target(gpu, SIZE);
    let mut steps = Vec::new();
    for &value in axis.steps() {
        eprintln!("bench: sweep {}, {value}", axis.name());
        let scene = axis.scene(value);
        for method in METHODS {
            if let Some(why) = method.declines(&scene) {
                return Err(format!("{method} declines the sweep's scene: {why}"));
            }
        }
        let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene)
            .map_err(|e| e.to_string())?;
        let frame_loop = FrameLoop {
            gpu,
            target: &target,
            size: SIZE,
            video: &video,
            next_video: Default::default(),
            timer: None,
        };
        for method in METHODS {
            renderer.set_method(method);
            frame_loop.run(&mut renderer, warmup, None);
        }
        let mut timings: Vec<Timing> = METHODS.iter().map(|_| Timing::default()).collect();
        let mut order: Vec<usize> = (0..METHODS.len()).collect();
        for _ in 0..frames.div_ceil(ROUND_FRAMES) {
            order.shuffle(&mut rng);
            for &i in &order {
                renderer.set_method(METHODS[i]);
                frame_loop.run(&mut renderer, 1, None);
                frame_loop.run(&mut renderer, ROUND_FRAMES, Some(&mut timings[i]));
            }
        }
        for (method, timing) in METHODS.iter().zip(&mut timings) {
            steps.push(Step {
                method: method.name().to_string(),
                value,
                vertices: renderer.vertex_count(),
                frame_ms_median: median(&mut timing.frame_ms),
                round_ms: timing.round_ms.clone(),
                over_none: None,
            });
        }
    }
    let mut sweep = Sweep {
        axis,
        width: SIZE.0,
        height: SIZE.1,
        view: VIEWS[1].0.to_string(),
        adapter: gpu.adapter_info.name.clone(),
        cpus: std::thread::available_parallelism().map_or(0, |n| n.get()),
        steps,
    };
    sweep.pair_with_none();
    write(&sweep, out_dir)?;
    print!("{}", sweep.table());
    Ok(())
}

/// results.json, table.md and chart.svg into `out_dir`.
pub fn write(sweep: &Sweep, out_dir: &Path) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write to {}: {e}", out_dir.display());
    std::fs::create_dir_all(out_dir).map_err(|e| fail(&e))?;
    let json = serde_json::to_string_pretty(sweep).map_err(|e| fail(&e))?;
    std::fs::write(out_dir.join("results.json"), json).map_err(|e| fail(&e))?;
    std::fs::write(out_dir.join("table.md"), sweep.table()).map_err(|e| fail(&e))?;
    let chart_path = out_dir.join("chart.svg");
    let svg = plotters_svg::SVGBackend::new(&chart_path, (960, 560)).into_drawing_area();
    sweep.draw(&svg).map_err(|e| fail(&e))
}
