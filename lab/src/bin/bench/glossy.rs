//! `bench --glossy`: what a rough floor costs and how right it is. Per cell (views x
//! resolutions x complexities) `geometric`, `texture@1`, `texture@1-footprint` (the engines'
//! blur by depth) and `texture@256-kawase` (drei's blur)
//! are timed on the mirror floor and at each roughness, beside `none`, in the same shuffled rounds, and compared round by round
//! (`bench::paired`), `geometric` and `texture@1` also with every pixel computing its own
//! estimate (the coarse estimate off, `Renderer::set_coarse_glossy`); per view and roughness every method's picture is scored against the GGX
//! ground truth, in the full room and the bare one (screen, floor, walls), and `geometric`
//! also against the truth of its own model (the floor reflecting the screen alone). The
//! mirror-only methods are scored as they draw, mirrors: their error grows with roughness, and
//! the table says so.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use serde::Serialize;
use video_reflection::headless::{render_to_rgba, Gpu, TARGET_FORMAT};
use video_reflection::render::GlossyEstimate;
use video_reflection::scene::PAPER_VERTEX_COUNT;
use video_reflection::{Method, Renderer, Scene};
use video_reflection_lab::bench::{
    camera, methods, room, scenes, Ratio, Timing, Verdict, COMPLEXITIES, PATTERN, RESOLUTIONS,
    ROUND_FRAMES, VIDEO_FRAMES, VIEWS,
};
use video_reflection_lab::metrics;
use video_reflection_lab::reference::{GlossyImages, GlossySampling, ReferenceScene, VideoFrame};
use video_reflection_lab::test_pattern;

use crate::{bench_target, FrameLoop, View};

/// The roughnesses timed besides the mirror.
pub const ROUGHNESSES: [f32; 3] = [0.15, 0.3, 0.5];

/// The roughnesses every method's picture is scored at: the mirror too.
const SCORED_ROUGHNESSES: [f32; 4] = [0.0, 0.15, 0.3, 0.5];

/// The targets: glossy `geometric` (the area light) within 0.05 mean FLIP of its model's truth
/// over the reflection, in the bare room, at roughness 0.15 and 0.3 and within 0.04 at 0.5, and
/// within 1.3 times the mirror `geometric`'s frame time; glossy `texture` within 0.05 against
/// the full truth, its cost reported beside it.
const FLIP_TARGET: f64 = 0.05;
const FLIP_TARGET_AT_0_5: f64 = 0.04;
const COST_TARGET: f64 = 1.3;

/// The FLIP target at `roughness`.
fn flip_target(roughness: f32) -> f64 {
    if roughness >= 0.5 {
        FLIP_TARGET_AT_0_5
    } else {
        FLIP_TARGET
    }
}

/// Lobe samples per floor pixel of the truth: its own noise, FLIP between two seeds over the
/// reflection, is about 0.016-0.019 at 256 (`tests/glossy.rs`, `lab/tests/glossy_truth.rs`).
const TRUTH_SAMPLING: GlossySampling = GlossySampling {
    samples: 256,
    seed: 1,
};

/// What a timed or scored entry draws: a method, and for `geometric` its estimate of a rough
/// floor (`Renderer::set_glossy_estimate`).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Drawn {
    method: Method,
    estimate: GlossyEstimate,
}

impl Drawn {
    const fn plain(method: Method) -> Self {
        Self {
            method,
            estimate: GlossyEstimate::AreaLight,
        }
    }

    /// `geometric` with the lobe sampled: the reference estimate.
    const GEOMETRIC_SAMPLED: Self = Self {
        method: Method::GEOMETRIC,
        estimate: GlossyEstimate::SampledLobe,
    };

    fn name(&self) -> String {
        if *self == Self::GEOMETRIC_SAMPLED {
            format!("{}, sampled lobe", self.method)
        } else {
            self.method.name().into()
        }
    }

    fn colour(&self) -> RGBColor {
        let [r, g, b] = self.method.chart_colour();
        if *self == Self::GEOMETRIC_SAMPLED {
            // The area light's hue, darker.
            RGBColor(r / 2, g / 2, b / 2)
        } else {
            RGBColor(r, g, b)
        }
    }
}

/// What is timed on the rough floor: `geometric` (the area light and the sampled lobe),
/// `texture` at full size with the lobe sampled and as the engines' footprint by depth, and
/// drei's blur.
const TIMED: [Drawn; 5] = [
    Drawn::plain(Method::GEOMETRIC),
    Drawn::GEOMETRIC_SAMPLED,
    Drawn::plain(Method::TEXTURE),
    Drawn::plain(Method::TEXTURE_FOOTPRINT),
    Drawn::plain(Method::TEXTURE_KAWASE),
];

/// One cell's timing of one method at one roughness.
#[derive(Debug, Serialize)]
struct GlossyCell {
    method: String,
    /// Whether the rough floor's wide blur was read from the coarse estimate (the default);
    /// false: every pixel computed its own.
    coarse_estimate: bool,
    view: String,
    width: u32,
    height: u32,
    vertex_budget: u32,
    vertices: usize,
    roughness: f32,
    frame_ms_median: f64,
    /// The method at this roughness over the same method on the mirror floor, paired by round
    /// (none for the mirror itself).
    over_mirror: Option<Ratio>,
    /// The same over `none`.
    over_none: Option<Ratio>,
    /// Video frames prefiltered per frame drawn (each frame uploads a new one).
    prefilters_per_frame: f64,
}

/// One method's picture at one view and roughness, against the truths.
#[derive(Debug, Serialize)]
struct GlossyScore {
    view: String,
    roughness: f32,
    method: String,
    /// Mean FLIP over the reflection, against the full room's truth.
    flip_reflection: f64,
    /// The same in the bare room.
    flip_reflection_bare: f64,
    /// In the bare room, against the truth of the screen reflected alone: `geometric`'s model.
    flip_reflection_bare_screen_only: f64,
    /// Over the whole visible floor, full room.
    flip_floor: f64,
}

#[derive(Debug, Serialize)]
struct GlossySummary {
    /// The largest `flip_reflection_bare_screen_only` of `geometric` (the area light) over views,
    /// per scored roughness, and whether each is within its target (0.05, 0.04 at 0.5).
    geometric_flip_max_by_roughness: Vec<(f32, f64)>,
    geometric_flip_within_targets: bool,
    /// The largest `over_mirror` over cells and roughnesses, its interval's largest ends, and
    /// the verdict against 1.3 from the intervals.
    geometric_over_mirror_max: f64,
    geometric_over_mirror_max_ci95: [f64; 2],
    geometric_over_mirror_at_most_1_3: Verdict,
    /// The same of `geometric` with the lobe sampled (the reference estimate).
    geometric_sampled_flip_max_by_roughness: Vec<(f32, f64)>,
    geometric_sampled_over_mirror_max: f64,
    geometric_sampled_over_mirror_max_ci95: [f64; 2],
    /// The largest `flip_reflection_bare` (the full truth) of `texture@1`, and its verdict
    /// against 0.05.
    texture_flip_max: f64,
    texture_flip_at_most_0_05: bool,
    /// The largest `over_mirror` of `texture@1`, and its interval's largest ends.
    texture_over_mirror_max: f64,
    texture_over_mirror_max_ci95: [f64; 2],
}

/// Runs the glossy matrix and writes `results.json` and `glossy.md` into `out_dir`.
pub fn run(gpu: &Gpu, quick: bool, frames: u32, warmup: u32, out_dir: &Path) -> Result<(), String> {
    // A rough frame costs tens of mirror frames on a software rasteriser (32 chain lookups
    // per reflection pixel): the smallest and a large resolution, the paper's complexity and
    // the largest, not the whole matrix.
    let (resolutions, complexities, accuracy_size) = if quick {
        (vec![(1280, 1024)], vec![PAPER_VERTEX_COUNT], (400, 300))
    } else {
        (
            vec![RESOLUTIONS[0], RESOLUTIONS[2]],
            vec![PAPER_VERTEX_COUNT, COMPLEXITIES[2]],
            (800, 600),
        )
    };
    let video: Vec<Vec<u8>> = (0..VIDEO_FRAMES)
        .map(|f| test_pattern::frame_rgba(f, PATTERN.0, PATTERN.1))
        .collect();
    let mut scores = Vec::new();
    for view in &VIEWS {
        for roughness in SCORED_ROUGHNESSES {
            eprintln!(
                "bench --glossy: accuracy, view ({}), roughness {roughness}, {}x{}",
                view.0, accuracy_size.0, accuracy_size.1
            );
            scores.extend(accuracy(gpu, view, roughness, accuracy_size, &video[0]));
        }
    }
    let cells = timing(gpu, &resolutions, &complexities, frames, warmup, &video);
    let summary = summarise(&cells, &scores);
    let fail = |e: &dyn std::fmt::Display| format!("cannot write to {}: {e}", out_dir.display());
    std::fs::create_dir_all(out_dir).map_err(|e| fail(&e))?;
    let machine = serde_json::json!({
        "adapter": gpu.adapter_info.name,
        "device_type": format!("{:?}", gpu.adapter_info.device_type),
        "cpus": std::thread::available_parallelism().map(|n| n.get()).unwrap_or(0),
        "accuracy_size": [accuracy_size.0, accuracy_size.1],
        "truth_samples": TRUTH_SAMPLING.samples,
    });
    let json = serde_json::json!({
        "machine": machine, "summary": summary, "cells": cells, "scores": scores,
    });
    std::fs::write(
        out_dir.join("results.json"),
        serde_json::to_string_pretty(&json).map_err(|e| fail(&e))?,
    )
    .map_err(|e| fail(&e))?;
    std::fs::write(
        out_dir.join("glossy.md"),
        table(&cells, &scores, &summary, gpu),
    )
    .map_err(|e| fail(&e))?;
    let chart_path = out_dir.join("chart.svg");
    let svg = plotters_svg::SVGBackend::new(&chart_path, (1400, 520)).into_drawing_area();
    let title = format!(
        "A rough floor: cost against error, per roughness ({}, {} cores)",
        gpu.adapter_info.name,
        std::thread::available_parallelism().map_or(0, |n| n.get())
    );
    chart(&svg, &cells, &scores, &title).map_err(|e| fail(&e))?;
    println!(
        "{}",
        serde_json::to_string(&summary).map_err(|e| e.to_string())?
    );
    Ok(())
}

/// Every benchmarked method's picture at `view` and `roughness`, and drei's blur's, scored.
fn accuracy(
    gpu: &Gpu,
    view: &View,
    roughness: f32,
    size: (u32, u32),
    pattern: &[u8],
) -> Vec<GlossyScore> {
    let video = VideoFrame {
        width: PATTERN.0,
        height: PATTERN.1,
        rgba: pattern,
    };
    let (mut full, mut bare) = scenes(&room(false), view);
    full.floor.roughness = roughness;
    bare.floor.roughness = roughness;
    // The two truths, one per core. A mirror's is exact; in the reflection region it is the
    // screen's reflection alone too.
    let truth = |scene: &Scene| {
        let reference = ReferenceScene::new(scene).expect("a valid scene");
        let images = if scene.floor.is_mirror() {
            let mirror = reference.render(size, &video);
            GlossyImages {
                full: mirror.clone(),
                screen_only: mirror,
            }
        } else {
            reference.render_glossy(size, &video, &scene.floor.material(), TRUTH_SAMPLING)
        };
        (images, reference.regions(size))
    };
    let ((full_truth, full_regions), (bare_truth, bare_regions)) = std::thread::scope(|s| {
        let full_job = s.spawn(|| truth(&full));
        let bare = truth(&bare);
        (full_job.join().expect("the truth renders"), bare)
    });
    let draw = |scene: &Scene, drawn: Drawn| {
        let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene.clone())
            .expect("a valid scene");
        renderer.set_glossy_estimate(drawn.estimate);
        renderer
            .video_mut()
            .upload_rgba(&gpu.device, &gpu.queue, PATTERN.0, PATTERN.1, pattern)
            .expect("the pattern fits");
        renderer.set_method(drawn.method);
        render_to_rgba(&mut renderer, size).expect("readback")
    };
    // The benchmarked methods, `geometric` with the lobe sampled too, and those left out of the
    // mirror's matrix that draw a rough floor their own way (drei's blur).
    methods()
        .into_iter()
        .chain(Method::all().filter(|m| m.draws_rough_floor() && !m.benchmarked()))
        .flat_map(|method| {
            let sampled = (method == Method::GEOMETRIC).then_some(Drawn::GEOMETRIC_SAMPLED);
            std::iter::once(Drawn::plain(method)).chain(sampled)
        })
        .map(|drawn| {
            let (image, image_bare) = (draw(&full, drawn), draw(&bare, drawn));
            let region = |truth: &[u8], image: &[u8], mask: &[bool]| {
                metrics::flip_of_region(truth, image, size, mask)
            };
            GlossyScore {
                view: view.0.into(),
                roughness,
                method: drawn.name(),
                flip_reflection: region(&full_truth.full, &image, &full_regions.reflection),
                flip_reflection_bare: region(
                    &bare_truth.full,
                    &image_bare,
                    &bare_regions.reflection,
                ),
                flip_reflection_bare_screen_only: region(
                    &bare_truth.screen_only,
                    &image_bare,
                    &bare_regions.reflection,
                ),
                flip_floor: metrics::flip(&full_truth.full, &image, size, &full_regions.floor),
            }
        })
        .collect()
}

/// What is timed in each cell: `none`, `stencil` (a mirror at every roughness), then each of
/// [`TIMED`] on the mirror floor and at each roughness.
/// What one timed entry draws.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    drawn: Drawn,
    roughness: f32,
    /// See [`GlossyCell::coarse_estimate`].
    coarse: bool,
}

/// What is timed with the coarse estimate off too.
const TIMED_EVERY_PIXEL: [Drawn; 3] = [
    Drawn::plain(Method::GEOMETRIC),
    Drawn::GEOMETRIC_SAMPLED,
    Drawn::plain(Method::TEXTURE),
];

fn entries() -> Vec<Entry> {
    let entry = |drawn, roughness, coarse| Entry {
        drawn,
        roughness,
        coarse,
    };
    let mut entries = vec![
        entry(Drawn::plain(Method::NONE), 0.0, true),
        entry(Drawn::plain(Method::STENCIL), 0.0, true),
    ];
    for drawn in TIMED {
        // One mirror per method: the estimates differ on rough floors only.
        if !entries.iter().any(|e| e.drawn.method == drawn.method) {
            entries.push(entry(drawn, 0.0, true));
        }
        entries.extend(ROUGHNESSES.map(|r| entry(drawn, r, true)));
        if TIMED_EVERY_PIXEL.contains(&drawn) {
            entries.extend(ROUGHNESSES.map(|r| entry(drawn, r, false)));
        }
    }
    entries
}

/// Switches to an entry: the method, the floor's roughness (uniforms only) and the coarse
/// estimate.
fn switch_to(renderer: &mut Renderer, entry: Entry) {
    let mut scene = renderer.scene().clone();
    scene.floor.roughness = entry.roughness;
    renderer.set_scene(scene).expect("a valid roughness");
    renderer.set_method(entry.drawn.method);
    renderer.set_glossy_estimate(entry.drawn.estimate);
    renderer.set_coarse_glossy(entry.coarse);
}

fn timing(
    gpu: &Gpu,
    resolutions: &[(u32, u32)],
    complexities: &[u32],
    frames: u32,
    warmup: u32,
    video: &[Vec<u8>],
) -> Vec<GlossyCell> {
    let entries = entries();
    let mut rng = SmallRng::seed_from_u64(0x676c6f737379);
    let mut cells = Vec::new();
    for &budget in complexities {
        for view in &VIEWS {
            let mut scene = Scene {
                vertex_budget: budget,
                ..room(false)
            };
            scene.camera = camera(&scene, view);
            let mut renderer = Renderer::new(&gpu.device, &gpu.queue, TARGET_FORMAT, scene)
                .expect("a valid scene");
            for &size in resolutions {
                eprintln!(
                    "bench --glossy: timing {budget} vertices, view ({}), {}x{}",
                    view.0, size.0, size.1
                );
                let target = bench_target(gpu, size);
                let frame_loop = FrameLoop {
                    gpu,
                    target: &target,
                    size,
                    video,
                    next_video: Default::default(),
                    timer: None,
                };
                let mut timings: Vec<Timing> = entries.iter().map(|_| Timing::default()).collect();
                let mut prefilters = vec![0u64; entries.len()];
                for &entry in &entries {
                    switch_to(&mut renderer, entry);
                    frame_loop.run(&mut renderer, warmup, None);
                }
                let mut order: Vec<usize> = (0..entries.len()).collect();
                for _ in 0..frames.div_ceil(ROUND_FRAMES) {
                    order.shuffle(&mut rng);
                    for &i in &order {
                        switch_to(&mut renderer, entries[i]);
                        // The switch's own frame (a new lobe table, the chain's first fill) is
                        // not the method's.
                        frame_loop.run(&mut renderer, 1, None);
                        let before = renderer.prefilters();
                        frame_loop.run(&mut renderer, ROUND_FRAMES, Some(&mut timings[i]));
                        prefilters[i] += renderer.prefilters() - before;
                    }
                }
                let none = &timings[0];
                for (i, &entry) in entries.iter().enumerate().skip(1) {
                    let Entry {
                        drawn,
                        roughness,
                        coarse,
                    } = entry;
                    let mirror = entries
                        .iter()
                        .position(|e| e.drawn.method == drawn.method && e.roughness == 0.0)
                        .filter(|_| roughness > 0.0)
                        .map(|m| &timings[m]);
                    let timing = &timings[i];
                    let mut sorted = timing.frame_ms.clone();
                    cells.push(GlossyCell {
                        method: drawn.name(),
                        coarse_estimate: coarse,
                        view: view.0.into(),
                        width: size.0,
                        height: size.1,
                        vertex_budget: budget,
                        vertices: renderer.vertex_count(),
                        roughness,
                        frame_ms_median: video_reflection_lab::bench::median(&mut sorted),
                        over_mirror: mirror
                            .and_then(|m| Ratio::paired(&timing.round_ms, &m.round_ms)),
                        over_none: Ratio::paired(&timing.round_ms, &none.round_ms),
                        prefilters_per_frame: prefilters[i] as f64 / timing.frames.max(1) as f64,
                    });
                }
            }
        }
    }
    cells
}

fn summarise(cells: &[GlossyCell], scores: &[GlossyScore]) -> GlossySummary {
    let flip_max = |drawn: Drawn, score: fn(&GlossyScore) -> f64, roughness: f32| {
        scores
            .iter()
            .filter(|s| s.method == drawn.name() && s.roughness == roughness)
            .map(score)
            .fold(0.0, f64::max)
    };
    let by_roughness = |drawn: Drawn| -> Vec<(f32, f64)> {
        ROUGHNESSES
            .iter()
            .map(|&r| {
                (
                    r,
                    flip_max(drawn, |s| s.flip_reflection_bare_screen_only, r),
                )
            })
            .collect()
    };
    let texture_flip_max = SCORED_ROUGHNESSES
        .iter()
        .map(|&r| flip_max(Drawn::plain(Method::TEXTURE), |s| s.flip_reflection_bare, r))
        .fold(0.0, f64::max);
    let ratios = |drawn: Drawn| -> Vec<Ratio> {
        cells
            .iter()
            .filter(|c| c.method == drawn.name() && c.coarse_estimate)
            .filter_map(|c| c.over_mirror)
            .collect()
    };
    let worst = |ratios: &[Ratio]| ratios.iter().map(|r| r.median).fold(f64::NAN, f64::max);
    let largest = |ratios: &[Ratio]| {
        let end = |e: usize| ratios.iter().map(|r| r.ci95[e]).fold(0.0, f64::max);
        [end(0), end(1)]
    };
    let geometric = Drawn::plain(Method::GEOMETRIC);
    let (area_light, sampled, texture) = (
        ratios(geometric),
        ratios(Drawn::GEOMETRIC_SAMPLED),
        ratios(Drawn::plain(Method::TEXTURE)),
    );
    let geometric_flip_max_by_roughness = by_roughness(geometric);
    GlossySummary {
        geometric_flip_within_targets: geometric_flip_max_by_roughness
            .iter()
            .all(|&(r, flip)| flip <= flip_target(r)),
        geometric_flip_max_by_roughness,
        geometric_over_mirror_max: worst(&area_light),
        geometric_over_mirror_max_ci95: largest(&area_light),
        geometric_over_mirror_at_most_1_3: Verdict::all(
            area_light.iter().map(|r| Verdict::at_most(r, COST_TARGET)),
        )
        .unwrap_or(Verdict::Undecided),
        geometric_sampled_flip_max_by_roughness: by_roughness(Drawn::GEOMETRIC_SAMPLED),
        geometric_sampled_over_mirror_max: worst(&sampled),
        geometric_sampled_over_mirror_max_ci95: largest(&sampled),
        texture_flip_max,
        texture_flip_at_most_0_05: texture_flip_max <= FLIP_TARGET,
        texture_over_mirror_max: worst(&texture),
        texture_over_mirror_max_ci95: largest(&texture),
    }
}

/// The Markdown tables: accuracy per method and roughness, then cost per cell.
fn table(
    cells: &[GlossyCell],
    scores: &[GlossyScore],
    summary: &GlossySummary,
    gpu: &Gpu,
) -> String {
    let mut out = format!(
        "Generated by `make bench` (`bench --glossy`) on {}: mean FLIP over the reflection \
         against the GGX ground truth ({} lobe samples per pixel), per view and roughness; \
         `geometric` also against the truth of the screen reflected alone, its model, as an \
         LTC area light (its default) and with the lobe sampled. Only `geometric` and the \
         `texture@…` methods draw the floor rough; the others draw a mirror at every \
         roughness.\n\n",
        gpu.adapter_info.name, TRUTH_SAMPLING.samples
    );
    out += "| method | view | roughness | full room | bare room | bare, screen alone |\n";
    out += "|---|---|---|---|---|---|\n";
    for s in scores {
        out += &format!(
            "| {} | ({}) | {} | {:.3} | {:.3} | {:.3} |\n",
            s.method,
            s.view,
            s.roughness,
            s.flip_reflection,
            s.flip_reflection_bare,
            s.flip_reflection_bare_screen_only
        );
    }
    let per_roughness = |flips: &[(f32, f64)]| {
        flips
            .iter()
            .map(|(r, flip)| format!("{flip:.3} at {r}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    out += &format!(
        "\n`geometric`'s largest FLIP against its model's truth: {} (targets 0.05, 0.04 at \
         0.5: {}); with the lobe sampled: {}.\n\n",
        per_roughness(&summary.geometric_flip_max_by_roughness),
        if summary.geometric_flip_within_targets {
            "met"
        } else {
            "missed"
        },
        per_roughness(&summary.geometric_sampled_flip_max_by_roughness),
    );
    out += &format!(
        "`texture@1`'s largest FLIP against the full truth, bare room: {:.3} (target 0.05: \
         {}).\n\n",
        summary.texture_flip_max,
        if summary.texture_flip_at_most_0_05 {
            "met"
        } else {
            "missed"
        }
    );
    out += "Frame time of each method on the rough floor over its own on the mirror floor \
            (and over `none`'s), median over rounds with its 95% bootstrap interval; each \
            frame uploads a new video frame, which `geometric` prefilters. \"every pixel\": \
            the coarse estimate off, each pixel computing its own.\n\n";
    out += "| method | view | size | vertices | roughness | over mirror | over none | prefilters/frame |\n";
    out += "|---|---|---|---|---|---|---|---|\n";
    let ratio = |r: &Option<Ratio>| {
        r.map_or("-".into(), |r| {
            format!("{:.2} ({:.2}-{:.2})", r.median, r.ci95[0], r.ci95[1])
        })
    };
    for c in cells {
        out += &format!(
            "| {}{} | ({}) | {}x{} | {} | {} | {} | {} | {:.2} |\n",
            c.method,
            if c.coarse_estimate {
                ""
            } else {
                ", every pixel"
            },
            c.view,
            c.width,
            c.height,
            c.vertices,
            c.roughness,
            ratio(&c.over_mirror),
            ratio(&c.over_none),
            c.prefilters_per_frame
        );
    }
    out += &format!(
        "\n`geometric`'s worst cell over the mirror: {:.2}, interval ends up to {:.2}-{:.2} \
         (target 1.3: {:?}); with the lobe sampled: {:.2}, up to {:.2}-{:.2}. `texture@1`'s: \
         {:.2}, up to {:.2}-{:.2}.\n",
        summary.geometric_over_mirror_max,
        summary.geometric_over_mirror_max_ci95[0],
        summary.geometric_over_mirror_max_ci95[1],
        summary.geometric_over_mirror_at_most_1_3,
        summary.geometric_sampled_over_mirror_max,
        summary.geometric_sampled_over_mirror_max_ci95[0],
        summary.geometric_sampled_over_mirror_max_ci95[1],
        summary.texture_over_mirror_max,
        summary.texture_over_mirror_max_ci95[0],
        summary.texture_over_mirror_max_ci95[1],
    );
    out
}

/// One panel per scored roughness: for each method, its frame time over `none`'s in the same
/// cell (the median over the cells, with a bar over their range) against its mean FLIP over
/// the reflection in the bare room, against the full truth (the walls' blurred reflection
/// too); one point per view, the large marker their median. A mirror method costs what it
/// costs on the mirror floor (`stencil`, and every method at roughness 0).
fn chart<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cells: &[GlossyCell],
    scores: &[GlossyScore],
    title: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (heading, body) = root.split_vertically(40);
    heading.titled(title, ("sans-serif", 16))?;
    let methods: Vec<Drawn> = std::iter::once(Drawn::plain(Method::STENCIL))
        .chain(TIMED)
        .collect();
    // The cells' cost of `drawn` at `roughness`: its own entry, or its method's mirror's.
    let costs = |drawn: Drawn, roughness: f32, view: &str| -> Vec<f64> {
        let (name, at) = if drawn.method == Method::STENCIL || roughness == 0.0 {
            (drawn.method.name().to_string(), 0.0)
        } else {
            (drawn.name(), roughness)
        };
        cells
            .iter()
            .filter(|c| {
                c.method == name && c.coarse_estimate && c.roughness == at && c.view == view
            })
            .filter_map(|c| c.over_none.map(|r| r.median))
            .collect()
    };
    let error = |drawn: Drawn, roughness: f32, view: &str| {
        scores
            .iter()
            .find(|s| s.method == drawn.name() && s.roughness == roughness && s.view == view)
            .map(|s| s.flip_reflection_bare)
    };
    let all_costs: Vec<f64> = cells
        .iter()
        .filter_map(|c| c.over_none.map(|r| r.median))
        .collect();
    let max_cost = all_costs.iter().copied().fold(2.0, f64::max) * 1.3;
    let max_error = scores
        .iter()
        .map(|s| s.flip_reflection_bare)
        .fold(0.1, f64::max)
        * 1.1;
    let (panels_area, legend_area) = body.split_horizontally(body.dim_in_pixel().0 as i32 - 200);
    let panels = panels_area.split_evenly((1, SCORED_ROUGHNESSES.len()));
    for (panel, &roughness) in panels.iter().zip(&SCORED_ROUGHNESSES) {
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("roughness {roughness}"), ("sans-serif", 14))
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(48)
            .build_cartesian_2d((0.8..max_cost).log_scale(), 0.0..max_error)?;
        chart
            .configure_mesh()
            .x_desc("frame time / none's (log)")
            .y_desc("mean FLIP, reflection, bare room")
            .x_label_formatter(&|x| format!("{x:.1}"))
            .draw()?;
        for &method in &methods {
            let colour = method.colour();
            let mut points = Vec::new();
            for view in &VIEWS {
                let mut view_costs = costs(method, roughness, view.0);
                let (Some(err), false) = (error(method, roughness, view.0), view_costs.is_empty())
                else {
                    continue;
                };
                let lowest = view_costs.iter().copied().fold(f64::INFINITY, f64::min);
                let highest = view_costs.iter().copied().fold(0.0, f64::max);
                let cost = video_reflection_lab::bench::median(&mut view_costs);
                chart.draw_series([PathElement::new(
                    [(lowest, err), (highest, err)],
                    colour.mix(0.5).stroke_width(2),
                )])?;
                chart.draw_series([Circle::new((cost, err), 3, colour.mix(0.7).filled())])?;
                points.push((cost, err));
            }
            if !points.is_empty() {
                let mut xs: Vec<f64> = points.iter().map(|p| p.0).collect();
                let mut ys: Vec<f64> = points.iter().map(|p| p.1).collect();
                let centre = (
                    video_reflection_lab::bench::median(&mut xs),
                    video_reflection_lab::bench::median(&mut ys),
                );
                chart.draw_series([Circle::new(centre, 6, colour.filled())])?;
            }
        }
    }
    let mut y = 20;
    for &method in &methods {
        legend_area.draw(&Circle::new((14, y), 6, method.colour().filled()))?;
        legend_area.draw(&Text::new(
            method.name(),
            (26, y - 7),
            ("sans-serif", 13).into_font(),
        ))?;
        y += 20;
    }
    y += 10;
    for line in [
        "large marker: median over",
        "the two views; small: one",
        "view, its bar the range over",
        "the view's cells; stencil is",
        "a mirror at every roughness",
    ] {
        legend_area.draw(&Text::new(line, (8, y), ("sans-serif", 12).into_font()))?;
        y += 16;
    }
    root.present()
}
