//! The benchmark in a browser, on the live backend: the same matrix, scoring and summary as
//! the native `bench` (see [`crate::bench`]), with PSNR and SSIM for accuracy (FLIP is native
//! only). Nothing is paced by requestAnimationFrame: frames are submitted back to back in
//! batches, each batch forced to finish by one readback; a batch's wall time, less the
//! measured cost of an empty readback, over its frame count is the frame time. Per-frame GPU
//! pass times come from timestamp queries where the adapter has them.

use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use serde::Deserialize;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use web_sys::HtmlVideoElement;

use crate::bench::{
    camera, chart, corner_error_px, median, methods, pair_with_none, room, scenes, score,
    summarise, to_csv, Accuracies, Accuracy, Cell, Scores, Timing, COMPLEXITIES, PATTERN,
    RESOLUTIONS, VIEWS,
};
use crate::reference::{ReferenceScene, VideoFrame};
use crate::test_pattern;
use video_reflection::render::{create_target, read_texture_rgba, PassTimestamps};
use video_reflection::scene::PAPER_VERTEX_COUNT;
use video_reflection::web::{connect, now_ms, yield_to_event_loop, BrowserGpu};
use video_reflection::web::{Browser, UploadVideoElement};
use video_reflection::{Method, Renderer, Scene};

/// Frames per batch between two forced finishes: one batch per method and round.
const BATCH: u32 = 5;
const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

#[derive(Debug, Deserialize)]
#[serde(default, deny_unknown_fields)]
struct Options {
    /// "webgpu", "webgl2", or none for the best available.
    backend: Option<String>,
    /// 1280x1024 with 10,494 and 1,000,000 vertices only.
    quick: bool,
    frames: u32,
    warmup: u32,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            backend: None,
            quick: true,
            frames: 100,
            warmup: BATCH,
        }
    }
}

fn js_error(message: impl std::fmt::Display) -> JsError {
    JsError::new(&message.to_string())
}

fn offscreen(gpu: &BrowserGpu, size: (u32, u32), usage: wgpu::TextureUsages) -> wgpu::Texture {
    create_target(&gpu.device, "benchmark target", size, TARGET_FORMAT, usage)
}

/// A device on `backend` ("webgpu", "webgl2", or none for the best available), through a
/// canvas of its own that is never shown: the lab draws into offscreen targets.
pub(crate) async fn connect_offscreen(backend: Option<&str>) -> Result<BrowserGpu, JsError> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| js_error("no document"))?;
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .map_err(|_| js_error("cannot create a canvas"))?
        .dyn_into()
        .map_err(|_| js_error("cannot create a canvas"))?;
    connect(&canvas, backend).await.map_err(js_error)
}

/// Runs the benchmark; resolves to `{ machine, summary, cells, csv }`. `onProgress(fraction,
/// label)` is called as it goes.
#[wasm_bindgen(js_name = runBenchmark)]
pub async fn run_benchmark(
    video: Option<HtmlVideoElement>,
    options: JsValue,
    on_progress: Option<js_sys::Function>,
) -> Result<JsValue, JsError> {
    let options: Options = if options.is_undefined() || options.is_null() {
        Options::default()
    } else {
        let text = js_sys::JSON::stringify(&options)
            .map_err(|_| js_error("benchmark options must be a plain object"))?;
        serde_json::from_str(&String::from(text))
            .map_err(|e| js_error(format!("benchmark options: {e}")))?
    };
    if options.frames < BATCH || options.frames > 10_000 {
        return Err(js_error(format!(
            "benchmark option `frames` must be within {BATCH}..=10000"
        )));
    }
    let gpu = connect_offscreen(options.backend.as_deref()).await?;
    let mut bench = Benchmark {
        timer: PassTimestamps::new(&gpu.device, &gpu.queue, BATCH),
        finish_probe: offscreen(&gpu, (1, 1), wgpu::TextureUsages::COPY_SRC),
        gpu,
        video,
        pattern: test_pattern::frame_rgba(0, PATTERN.0, PATTERN.1),
        on_progress,
        done: 0,
        total: 0,
    };
    let (resolutions, complexities): (&[(u32, u32)], &[u32]) = if options.quick {
        (&[(1280, 1024)], &[PAPER_VERTEX_COUNT, 1_000_000])
    } else {
        (&RESOLUTIONS, &COMPLEXITIES)
    };
    bench.total = VIEWS.len() * resolutions.len() * (1 + complexities.len());
    let mut accuracies = Accuracies::default();
    for view in &VIEWS {
        for &size in resolutions {
            bench.progress(&format!(
                "accuracy, view ({}), {}x{}",
                view.0, size.0, size.1
            ));
            for entry in bench.accuracy(view, size).await? {
                accuracies.insert(view.0, size, entry.0, entry.1);
            }
        }
    }
    let empty_finish_ms = bench.empty_finish_ms().await?;
    let mut cells = Vec::new();
    // Seeded: the same run shuffles its rounds the same way.
    let mut rng = SmallRng::seed_from_u64(0x726f756e64);
    for &budget in complexities {
        for view in &VIEWS {
            let scene = Scene {
                vertex_budget: budget,
                camera: camera(&Scene::default(), view),
                ..Scene::default()
            };
            let mut renderer =
                Renderer::new(&bench.gpu.device, &bench.gpu.queue, TARGET_FORMAT, scene)
                    .map_err(js_error)?;
            for &size in resolutions {
                bench.progress(&format!(
                    "timing {budget} vertices, view ({}), {}x{}",
                    view.0, size.0, size.1
                ));
                let target = offscreen(&bench.gpu, size, wgpu::TextureUsages::empty());
                let view_target = target.create_view(&Default::default());
                let mut timings: Vec<Timing> =
                    methods().iter().map(|_| Timing::default()).collect();
                for method in methods() {
                    renderer.set_method(method);
                    bench
                        .batch(&mut renderer, &view_target, size, options.warmup)
                        .await?;
                }
                // Rounds of one batch per method, in an order shuffled per round, each after
                // one untimed frame (the switch's own cost is not the method's).
                let mut order: Vec<usize> = (0..timings.len()).collect();
                for _ in 0..options.frames.div_ceil(BATCH) {
                    order.shuffle(&mut rng);
                    for &i in &order {
                        let timing = &mut timings[i];
                        renderer.set_method(methods()[i]);
                        bench.batch(&mut renderer, &view_target, size, 1).await?;
                        let before = renderer.video().uploads();
                        let (batch_ms, pass_ms) = bench
                            .batch(&mut renderer, &view_target, size, BATCH)
                            .await?;
                        timing.uploads += renderer.video().uploads() - before;
                        let frame_ms = ((batch_ms - empty_finish_ms) / f64::from(BATCH)).max(0.0);
                        timing.frame_ms.push(frame_ms);
                        timing.round_ms.push(frame_ms);
                        timing.frames += BATCH;
                        timing.gpu_ms.extend(pass_ms);
                    }
                }
                for (method, timing) in methods().into_iter().zip(&mut timings) {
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
    let info = bench.gpu.adapter.get_info();
    let result = serde_json::json!({
        "machine": {
            "backend": bench.gpu.backend.name(),
            "adapter": info.name,
            "user_agent": web_sys::window().and_then(|w| w.navigator().user_agent().ok()),
            "timing": if bench.timer.is_some() { "wall time per batch of 5 frames, less an empty readback; GPU pass time from timestamp queries" } else { "wall time per batch of 5 frames, less an empty readback" },
            "video_source": if bench.video_ready() { "the page's <video>, uploaded every frame" } else { "the generated test pattern, uploaded every frame" },
            "empty_readback_ms": empty_finish_ms,
        },
        "summary": summary,
        "cells": cells,
        "csv": to_csv(&cells),
    });
    js_sys::JSON::parse(&result.to_string()).map_err(|_| js_error("the results do not serialise"))
}

/// Draws the chart of `results` (as `runBenchmark` gave them) into the `<canvas>` with id
/// `canvas_id`, with the same code as the native SVG chart.
#[wasm_bindgen(js_name = drawBenchmarkChart)]
pub fn draw_benchmark_chart(canvas_id: &str, results: JsValue) -> Result<(), JsError> {
    let text = js_sys::JSON::stringify(&results)
        .map_err(|_| js_error("results must be the object runBenchmark gave"))?;
    let value: serde_json::Value = serde_json::from_str(&String::from(text)).map_err(js_error)?;
    let cells: Vec<Cell> = serde_json::from_value(value["cells"].clone())
        .map_err(|e| js_error(format!("results.cells: {e}")))?;
    let backend = plotters_canvas::CanvasBackend::new(canvas_id)
        .ok_or_else(|| js_error(format!("no <canvas id={canvas_id:?}>")))?;
    use plotters::prelude::IntoDrawingArea;
    let root = backend.into_drawing_area();
    let title = format!(
        "Frame time against error in this browser ({})",
        value["machine"]["backend"].as_str().unwrap_or("?")
    );
    chart::draw(&root, &cells, &title).map_err(js_error)
}

/// Table 3 of the paper beside these results, as Markdown.
#[wasm_bindgen(js_name = benchmarkTable)]
pub fn benchmark_table(results: JsValue) -> Result<String, JsError> {
    let text = js_sys::JSON::stringify(&results)
        .map_err(|_| js_error("results must be the object runBenchmark gave"))?;
    let value: serde_json::Value = serde_json::from_str(&String::from(text)).map_err(js_error)?;
    let cells: Vec<Cell> = serde_json::from_value(value["cells"].clone())
        .map_err(|e| js_error(format!("results.cells: {e}")))?;
    Ok(crate::bench::table3(&cells))
}

struct Benchmark {
    gpu: BrowserGpu,
    timer: Option<PassTimestamps>,
    finish_probe: wgpu::Texture,
    video: Option<HtmlVideoElement>,
    pattern: Vec<u8>,
    on_progress: Option<js_sys::Function>,
    done: usize,
    total: usize,
}

impl Benchmark {
    fn progress(&mut self, label: &str) {
        if let Some(callback) = &self.on_progress {
            let fraction = self.done as f64 / self.total.max(1) as f64;
            let _ = callback.call2(&JsValue::NULL, &fraction.into(), &label.into());
        }
        self.done += 1;
    }

    fn video_ready(&self) -> bool {
        self.video.as_ref().is_some_and(|v| {
            v.error().is_none()
                && v.ready_state() >= 2
                && v.video_width() > 0
                && video_reflection::web::may_read_pixels(v)
        })
    }

    /// One frame's upload: the page's video where it can be read, else the test pattern.
    fn upload(&self, renderer: &mut Renderer) -> Result<(), JsError> {
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        match (&self.video, self.video_ready()) {
            (Some(video), true) => renderer
                .video_mut()
                .upload_video_element(device, queue, video),
            _ => {
                renderer
                    .video_mut()
                    .upload_rgba(device, queue, PATTERN.0, PATTERN.1, &self.pattern)
            }
        }
        .map_err(js_error)
    }

    /// Waits until the GPU has finished everything submitted so far.
    async fn finish(&self) -> Result<(), JsError> {
        read_texture_rgba(
            &self.gpu.device,
            &self.gpu.queue,
            &self.finish_probe,
            &Browser,
        )
        .await
        .map_err(js_error)?;
        Ok(())
    }

    /// The cost of a finish with nothing to wait for: the readback's own latency.
    async fn empty_finish_ms(&self) -> Result<f64, JsError> {
        let mut samples = Vec::new();
        for _ in 0..8 {
            let start = now_ms();
            self.finish().await?;
            samples.push(now_ms() - start);
        }
        Ok(median(&mut samples))
    }

    /// `frames` frames back to back, then a finish: the wall time, and each frame's pass time
    /// where timestamps exist.
    async fn batch(
        &self,
        renderer: &mut Renderer,
        target: &wgpu::TextureView,
        size: (u32, u32),
        frames: u32,
    ) -> Result<(f64, Vec<f64>), JsError> {
        let start = now_ms();
        for frame in 0..frames {
            self.upload(renderer)?;
            let writes = self
                .timer
                .as_ref()
                .filter(|t| frame < t.frames())
                .map(|t| (t, frame));
            renderer.render_timed(target, size, writes);
        }
        let pass_ms = match &self.timer {
            Some(timer) if frames == timer.frames() => timer
                .read_ms(&self.gpu.device, &self.gpu.queue, &Browser)
                .await
                .map_err(js_error)?,
            _ => {
                self.finish().await?;
                Vec::new()
            }
        };
        let wall = now_ms() - start;
        yield_to_event_loop().await;
        Ok((wall, pass_ms))
    }

    /// Every method's accuracy at one view and resolution, against the CPU ground truth.
    async fn accuracy(
        &self,
        view: &(&str, [f32; 3], [f32; 3]),
        size: (u32, u32),
    ) -> Result<Vec<(Method, Accuracy)>, JsError> {
        let (full, bare) = scenes(&room(false), view);
        let corner_error = corner_error_px(&full, size);
        let full_scores = self.scores(full, size).await?;
        let bare_scores = self.scores(bare, size).await?;
        Ok(methods()
            .into_iter()
            .zip(full_scores.iter().zip(&bare_scores))
            .map(|(method, (full, bare))| (method, Accuracy::new(method, full, bare, corner_error)))
            .collect())
    }

    async fn scores(&self, scene: Scene, size: (u32, u32)) -> Result<Vec<Scores>, JsError> {
        let video = VideoFrame {
            width: PATTERN.0,
            height: PATTERN.1,
            rgba: &self.pattern,
        };
        let reference = ReferenceScene::new(&scene).map_err(js_error)?;
        let truth = reference.render(size, &video);
        let regions = reference.regions(size);
        yield_to_event_loop().await;
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        let mut renderer = Renderer::new(device, queue, TARGET_FORMAT, scene).map_err(js_error)?;
        renderer
            .video_mut()
            .upload_rgba(device, queue, PATTERN.0, PATTERN.1, &self.pattern)
            .map_err(js_error)?;
        let target = offscreen(&self.gpu, size, wgpu::TextureUsages::COPY_SRC);
        let view = target.create_view(&Default::default());
        let mut scores = Vec::new();
        for method in methods() {
            renderer.set_method(method);
            renderer.render(&view, size);
            let image = read_texture_rgba(device, queue, &target, &Browser)
                .await
                .map_err(js_error)?;
            scores.push(score(&truth, &image, size, &regions));
        }
        Ok(scores)
    }
}
