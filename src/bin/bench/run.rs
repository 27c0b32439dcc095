//! The benchmark: methods x resolutions x scene complexity x the paper's two views. Per cell:
//! frames forced to finish (wall time, and GPU time from timestamp queries where the adapter
//! has them), warm-up discarded, methods interleaved in rounds so drift hits them alike; the
//! video upload is part of every frame. Accuracy against the CPU ground truth per method,
//! view and resolution.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use glam::{DVec3, Vec2, Vec3};
use serde::Serialize;
use video_reflection::geometry::Camera;
use video_reflection::headless::{render_to_rgba, Gpu, TARGET_FORMAT};
use video_reflection::reference::{ReferenceScene, VideoFrame};
use video_reflection::scene::PAPER_VERTEX_COUNT;
use video_reflection::{metrics, test_pattern, Method, Renderer, Scene};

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
    /// Where results.json, results.csv, chart.svg and table.md go.
    #[arg(long, default_value = "target/bench")]
    out_dir: PathBuf,
}

/// The paper's two views: (a) only the reflection of the video visible on the floor, (b) the
/// video on the wall and its reflection.
pub const VIEWS: [(&str, [f32; 3], [f32; 3]); 2] = [
    ("a", [0.0, 0.8, 2.0], [0.0, 0.0, 0.6]),
    ("b", [0.0, 2.0, 6.0], [0.0, 1.4, -4.0]),
];
const RESOLUTIONS: [(u32, u32); 4] = [(800, 600), (1024, 768), (1280, 1024), (1920, 1080)];
const COMPLEXITIES: [u32; 3] = [PAPER_VERTEX_COUNT, 100_000, 1_000_000];
const PATTERN: (u32, u32) = (640, 360);
/// Distinct video frames cycled through, so every frame uploads new pixels.
const VIDEO_FRAMES: u32 = 8;
/// Timed frames are split into this many rounds, each running every method in turn.
const ROUNDS: u32 = 4;

#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    pub method: String,
    pub width: u32,
    pub height: u32,
    pub vertex_budget: u32,
    pub vertices: usize,
    pub view: String,
    pub frames: u32,
    pub frame_ms_median: f64,
    pub frame_ms_p95: f64,
    pub fps: f64,
    pub gpu_ms_median: Option<f64>,
    pub uploads_per_frame: f64,
    pub accuracy: Accuracy,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct Accuracy {
    /// Mean FLIP against the ground truth over the whole visible floor.
    pub flip_floor: f64,
    /// Mean FLIP over the visible floor where the screen is reflected.
    pub flip_reflection: f64,
    /// The same in the scene without pillars and bench: the method's own error, with no
    /// mirrored occluder it cannot show.
    pub flip_reflection_bare: f64,
    pub psnr_reflection_db: f64,
    pub ssim_reflection: f64,
    /// Largest distance, in pixels, between a reflected corner as the method places it and
    /// the exact one (computed in f64); `None` for `none`.
    pub corner_error_px: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Summary {
    geometric_over_none_frame_time_max: f64,
    geometric_over_stencil_throughput_min: f64,
    geometric_over_stencil_throughput_at_1m: Option<f64>,
    uploads_per_video_frame: f64,
    stencil_flip_floor_mean: f64,
    geometric_flip_reflection_mean: f64,
    geometric_flip_reflection_bare_mean: f64,
    geometric_affine_flip_reflection_mean: f64,
    corner_error_px_max: f64,
    targets: Targets,
}

#[derive(Debug, Serialize)]
struct Targets {
    geometric_within_5_percent_of_none: bool,
    throughput_at_least_1_30: bool,
    throughput_at_1m_at_least_1_8: Option<bool>,
    one_upload_per_video_frame: bool,
    stencil_flip_floor_at_most_0_01: bool,
    geometric_flip_reflection_at_most_0_02: bool,
    corner_error_under_half_a_pixel: bool,
}

fn camera(view: &(&str, [f32; 3], [f32; 3])) -> Camera {
    Camera {
        eye: Vec3::from(view.1),
        look_at: Vec3::from(view.2),
        ..Scene::default().camera
    }
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    let index = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[index]
}

/// Two timestamps around the frame's pass, resolved and read back.
struct GpuTimer {
    queries: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    period_ns: f64,
}

impl GpuTimer {
    fn new(gpu: &Gpu) -> Option<Self> {
        if !gpu
            .device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
        {
            return None;
        }
        let buffer = |label, usage| {
            gpu.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            queries: gpu.device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("frame timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buffer(
                "timestamps: resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "timestamps: read",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            period_ns: f64::from(gpu.queue.get_timestamp_period()),
        })
    }

    fn writes(&self) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.queries,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }

    /// After the frame's submission: the pass's GPU time in milliseconds.
    fn read_ms(&self, gpu: &Gpu) -> f64 {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        encoder.resolve_query_set(&self.queries, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16);
        gpu.queue.submit([encoder.finish()]);
        let slice = self.read.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
        let ticks: [u64; 2] = {
            let data = slice.get_mapped_range().expect("mapped");
            *bytemuck::from_bytes(&data[..16])
        };
        self.read.unmap();
        ticks[1].saturating_sub(ticks[0]) as f64 * self.period_ns / 1e6
    }
}

struct Timing {
    wall_ms: Vec<f64>,
    gpu_ms: Vec<f64>,
    uploads: u64,
}

/// What every frame of one cell draws with.
struct FrameLoop<'a> {
    gpu: &'a Gpu,
    target: &'a wgpu::TextureView,
    size: (u32, u32),
    video: &'a [Vec<u8>],
    timer: Option<&'a GpuTimer>,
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
            renderer.render_timed(self.target, self.size, self.timer.map(GpuTimer::writes));
            let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
            let wall = start.elapsed().as_secs_f64() * 1e3;
            if let Some(timing) = timing.as_deref_mut() {
                timing.wall_ms.push(wall);
                timing.uploads += renderer.video().uploads() - before;
                if let Some(timer) = self.timer {
                    timing.gpu_ms.push(timer.read_ms(gpu));
                }
            }
        }
    }
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    percentile(values, 0.5)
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
    let score = |scene: Scene| {
        let reference = ReferenceScene::new(&scene).expect("a valid scene");
        let truth = reference.render(size, &video);
        let regions = reference.regions(size);
        let mut renderer =
            Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene).expect("a valid scene");
        renderer
            .video_mut()
            .upload_rgba(&gpu.device, &gpu.queue, PATTERN.0, PATTERN.1, pattern)
            .expect("the pattern fits");
        Method::ALL.map(|method| {
            renderer.set_method(method);
            let image = render_to_rgba(&mut renderer, size).expect("readback");
            (truth.clone(), image, regions.clone())
        })
    };
    let full = Scene {
        camera: camera(view),
        ..Scene::default()
    };
    let bare = Scene {
        pillars: vec![],
        benches: vec![],
        ..full.clone()
    };
    let corner_error = corner_error_px(&full, size);
    let scored_full = score(full);
    let scored_bare = score(bare);
    Method::ALL
        .iter()
        .zip(scored_full.iter().zip(&scored_bare))
        .map(
            |(&method, ((truth, image, regions), (bare_truth, bare_image, bare_regions)))| {
                (
                    method,
                    Accuracy {
                        flip_floor: metrics::flip(truth, image, size, &regions.floor),
                        flip_reflection: metrics::flip(truth, image, size, &regions.reflection),
                        flip_reflection_bare: metrics::flip(
                            bare_truth,
                            bare_image,
                            size,
                            &bare_regions.reflection,
                        ),
                        psnr_reflection_db: metrics::psnr(truth, image, &regions.reflection),
                        ssim_reflection: metrics::ssim(truth, image, size, &regions.reflection),
                        corner_error_px: (method != Method::None).then_some(corner_error),
                    },
                )
            },
        )
        .collect()
}

/// The corners as the renderer places them (the f32 closed form, projected) against the
/// exact reflection points computed in f64 from the line of sight to the mirrored corner.
fn corner_error_px(scene: &Scene, size: (u32, u32)) -> f64 {
    let pixels = Vec2::new(size.0 as f32, size.1 as f32);
    let Some(placed) = scene.reflection_corners_px(pixels) else {
        return 0.0;
    };
    let (b, n) = (
        scene.floor.point.as_dvec3(),
        scene.floor.normal.as_dvec3().normalize(),
    );
    let eye = scene.camera.eye.as_dvec3();
    let view = glam::DMat4::look_at_rh(eye, scene.camera.look_at.as_dvec3(), DVec3::Y);
    let projection = glam::DMat4::perspective_rh(
        f64::from(scene.camera.fov_y_deg).to_radians(),
        f64::from(size.0) / f64::from(size.1),
        f64::from(scene.camera.near),
        f64::from(scene.camera.far),
    );
    scene
        .screen
        .corners
        .iter()
        .zip(placed)
        .map(|(p, placed)| {
            let p = p.as_dvec3();
            let mirrored = p - 2.0 * (p - b).dot(n) * n;
            let t = (b - eye).dot(n) / (mirrored - eye).dot(n);
            let clip = projection * view * (eye + t * (mirrored - eye)).extend(1.0);
            let exact = glam::DVec2::new(
                (clip.x / clip.w + 1.0) / 2.0 * f64::from(size.0),
                (1.0 - clip.y / clip.w) / 2.0 * f64::from(size.1),
            );
            exact.distance(placed.as_dvec2())
        })
        .fold(0.0, f64::max)
}

fn run(args: &Args) -> Result<(), String> {
    let gpu = Gpu::new().map_err(|e| e.to_string())?;
    let timer = GpuTimer::new(&gpu);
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
    let mut accuracies = Vec::new();
    for view in &VIEWS {
        for &size in resolutions {
            eprintln!("bench: accuracy, view ({}), {}x{}", view.0, size.0, size.1);
            for (method, acc) in accuracy(&gpu, view, size, &video[0]) {
                accuracies.push((view.0, size, method, acc));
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
                let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
                    label: Some("bench target"),
                    size: wgpu::Extent3d {
                        width: size.0,
                        height: size.1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D2,
                    format: TARGET_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                });
                let target = texture.create_view(&Default::default());
                let mut timings: Vec<Timing> = Method::ALL
                    .iter()
                    .map(|_| Timing {
                        wall_ms: vec![],
                        gpu_ms: vec![],
                        uploads: 0,
                    })
                    .collect();
                let frame_loop = FrameLoop {
                    gpu: &gpu,
                    target: &target,
                    size,
                    video: &video,
                    timer: timer.as_ref(),
                };
                for &method in &Method::ALL {
                    renderer.set_method(method);
                    frame_loop.run(&mut renderer, args.warmup, None);
                }
                for _ in 0..ROUNDS {
                    for (&method, timing) in Method::ALL.iter().zip(&mut timings) {
                        renderer.set_method(method);
                        frame_loop.run(&mut renderer, args.frames.div_ceil(ROUNDS), Some(timing));
                    }
                }
                for (&method, timing) in Method::ALL.iter().zip(&mut timings) {
                    let frames = timing.wall_ms.len();
                    let frame_ms_median = median(&mut timing.wall_ms);
                    let accuracy = accuracies
                        .iter()
                        .find(|(v, s, m, _)| *v == view.0 && *s == size && *m == method)
                        .expect("measured above")
                        .3;
                    cells.push(Cell {
                        method: method.name().into(),
                        width: size.0,
                        height: size.1,
                        vertex_budget: budget,
                        vertices: renderer.vertex_count(),
                        view: view.0.into(),
                        frames: frames as u32,
                        frame_ms_median,
                        frame_ms_p95: percentile(&timing.wall_ms, 0.95),
                        fps: 1e3 / frame_ms_median,
                        gpu_ms_median: (!timing.gpu_ms.is_empty())
                            .then(|| median(&mut timing.gpu_ms)),
                        uploads_per_frame: timing.uploads as f64 / frames as f64,
                        accuracy,
                    });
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

fn summarise(cells: &[Cell]) -> Summary {
    let find = |c: &Cell, method: &str| {
        cells
            .iter()
            .find(|o| {
                o.method == method
                    && o.width == c.width
                    && o.height == c.height
                    && o.vertex_budget == c.vertex_budget
                    && o.view == c.view
            })
            .expect("every method runs in every cell")
    };
    let geometric: Vec<&Cell> = cells.iter().filter(|c| c.method == "geometric").collect();
    let over_none = geometric
        .iter()
        .map(|c| c.frame_ms_median / find(c, "none").frame_ms_median)
        .fold(0.0, f64::max);
    let throughput = |c: &&&Cell| find(c, "stencil").frame_ms_median / c.frame_ms_median;
    let throughput_min = geometric
        .iter()
        .map(|c| throughput(&c))
        .fold(f64::INFINITY, f64::min);
    let at_1m = geometric
        .iter()
        .filter(|c| c.vertex_budget == 1_000_000)
        .map(|c| throughput(&c))
        .reduce(f64::min);
    let frames: f64 = cells.iter().map(|c| f64::from(c.frames)).sum();
    let uploads: f64 = cells
        .iter()
        .map(|c| c.uploads_per_frame * f64::from(c.frames))
        .sum();
    let mean = |method: &str, f: fn(&Accuracy) -> f64| {
        let values: Vec<f64> = cells
            .iter()
            .filter(|c| c.method == method)
            .map(|c| f(&c.accuracy))
            .collect();
        values.iter().sum::<f64>() / values.len() as f64
    };
    let corner_max = cells
        .iter()
        .filter_map(|c| c.accuracy.corner_error_px)
        .fold(0.0, f64::max);
    let stencil_flip_floor = mean("stencil", |a| a.flip_floor);
    let geometric_flip = mean("geometric", |a| a.flip_reflection);
    Summary {
        geometric_over_none_frame_time_max: over_none,
        geometric_over_stencil_throughput_min: throughput_min,
        geometric_over_stencil_throughput_at_1m: at_1m,
        uploads_per_video_frame: uploads / frames,
        stencil_flip_floor_mean: stencil_flip_floor,
        geometric_flip_reflection_mean: geometric_flip,
        geometric_flip_reflection_bare_mean: mean("geometric", |a| a.flip_reflection_bare),
        geometric_affine_flip_reflection_mean: mean("geometric-affine", |a| a.flip_reflection),
        corner_error_px_max: corner_max,
        targets: Targets {
            geometric_within_5_percent_of_none: over_none <= 1.05,
            throughput_at_least_1_30: throughput_min >= 1.30,
            throughput_at_1m_at_least_1_8: at_1m.map(|t| t >= 1.8),
            one_upload_per_video_frame: cells.iter().all(|c| c.uploads_per_frame == 1.0),
            stencil_flip_floor_at_most_0_01: stencil_flip_floor <= 0.01,
            geometric_flip_reflection_at_most_0_02: geometric_flip <= 0.02,
            corner_error_under_half_a_pixel: corner_max < 0.5,
        },
    }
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
    let mut csv = String::from("method,width,height,vertex_budget,vertices,view,frames,frame_ms_median,frame_ms_p95,fps,gpu_ms_median,uploads_per_frame,flip_floor,flip_reflection,flip_reflection_bare,psnr_reflection_db,ssim_reflection,corner_error_px\n");
    for c in cells {
        let a = &c.accuracy;
        let optional = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
        csv += &format!(
            "{},{},{},{},{},{},{},{:.4},{:.4},{:.3},{},{},{:.5},{:.5},{:.5},{:.3},{:.5},{}\n",
            c.method,
            c.width,
            c.height,
            c.vertex_budget,
            c.vertices,
            c.view,
            c.frames,
            c.frame_ms_median,
            c.frame_ms_p95,
            c.fps,
            optional(c.gpu_ms_median),
            c.uploads_per_frame,
            a.flip_floor,
            a.flip_reflection,
            a.flip_reflection_bare,
            a.psnr_reflection_db,
            a.ssim_reflection,
            optional(a.corner_error_px)
        );
    }
    std::fs::write(path("results.csv"), csv).map_err(|e| fail(&e))?;
    std::fs::write(path("table.md"), table3(cells)).map_err(|e| fail(&e))?;
    super::chart::draw(&path("chart.svg"), cells, &gpu.adapter_info.name).map_err(|e| fail(&e))?;
    Ok(())
}

/// The paper's Table 3 (32-bit colour) beside our figures at the paper's vertex count.
fn table3(cells: &[Cell]) -> String {
    const PAPER: [((u32, u32), [f64; 4]); 3] = [
        // stencil (a), stencil (b), proposed (a), proposed (b)
        ((800, 600), [46.27, 30.14, 60.26, 60.28]),
        ((1024, 768), [28.97, 19.68, 30.00, 29.99]),
        ((1280, 1024), [15.03, 12.01, 26.57, 23.62]),
    ];
    let mut out = String::from(
        "| resolution | view | paper stencil fps | paper proposed fps | paper ratio | our stencil fps | our geometric fps | our ratio |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (size, paper) in PAPER {
        for (v, view) in ["a", "b"].iter().enumerate() {
            let fps = |method: &str| {
                cells
                    .iter()
                    .find(|c| {
                        c.method == method
                            && (c.width, c.height) == size
                            && c.view == *view
                            && c.vertex_budget == PAPER_VERTEX_COUNT
                    })
                    .map(|c| c.fps)
            };
            let ours = match (fps("stencil"), fps("geometric")) {
                (Some(s), Some(g)) => format!("{s:.1} | {g:.1} | {:.2}", g / s),
                _ => "not measured | not measured | ".into(),
            };
            out += &format!(
                "| {}x{} | ({view}) | {:.2} | {:.2} | {:.2} | {ours} |\n",
                size.0,
                size.1,
                paper[v],
                paper[2 + v],
                paper[2 + v] / paper[v]
            );
        }
    }
    out
}

pub fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("bench: {message}");
            ExitCode::FAILURE
        }
    }
}
