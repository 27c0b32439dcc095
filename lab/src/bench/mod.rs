//! The benchmark's matrix, records and summary, shared by the native `bench` binary and the
//! browser's benchmark: what is measured and how it is scored, apart from how frames are
//! timed on each platform.

pub mod chart;
pub mod paired;
pub mod sweep;

pub use paired::{Ratio, Verdict};

use glam::{Vec2, Vec3};
use serde::{Deserialize, Serialize};

use crate::metrics;
use crate::reference::Regions;
use video_reflection::geometry::{Camera, OccluderVolume};
use video_reflection::scene::PAPER_VERTEX_COUNT;
use video_reflection::{Method, Scene};

/// The paper's two views, the same list the page's view presets use.
pub use video_reflection::scene::PAPER_VIEWS as VIEWS;
pub const RESOLUTIONS: [(u32, u32); 4] = [(800, 600), (1024, 768), (1280, 1024), (1920, 1080)];
pub const COMPLEXITIES: [u32; 3] = [PAPER_VERTEX_COUNT, 100_000, 1_000_000];
pub const PATTERN: (u32, u32) = (640, 360);
/// Distinct video frames cycled through, so every frame uploads new pixels.
pub const VIDEO_FRAMES: u32 = 8;
/// Timed frames of each method per round. A round runs every method in turn, in an order
/// shuffled per round, each after one untimed frame (the switch's own cost, such as the
/// texture method's target allocated again, is not the method's).
pub const ROUND_FRAMES: u32 = 2;

#[derive(Debug, Clone, Serialize, Deserialize)]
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
    /// The method's mean frame time in each round, in the order the rounds ran: what paired
    /// ratios between methods of the same cell are computed from.
    #[serde(default)]
    pub round_ms: Vec<f64>,
    /// Its frame time over `none`'s in the same cell, paired by round, with its interval
    /// (`None` for `none` itself).
    #[serde(default)]
    pub frame_time_over_none: Option<Ratio>,
    /// What the method drew mirrored, where it chooses (`geometric-occluders`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirrored: Option<Mirrored>,
}

/// The objects a method drew mirrored in a cell, and their vertices.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mirrored {
    pub objects: usize,
    pub vertices: usize,
}

impl Mirrored {
    /// What `geometric-occluders` mirrors in `scene`: the objects its selection keeps for
    /// some screen (`geometry::OccluderVolume`, the same test the method runs each frame).
    pub fn by_occluders(scene: &Scene) -> Self {
        let meshes = scene.meshes();
        let floor = scene.floor_rect().expect("a benchmark scene is valid");
        let volumes: Vec<_> = scene
            .screens()
            .filter_map(|s| OccluderVolume::for_reflection(&floor, scene.camera.eye, &s.corners))
            .collect();
        let kept: Vec<_> = meshes
            .objects
            .iter()
            .filter(|o| volumes.iter().any(|v| v.may_hold(&o.bounds)))
            .collect();
        Self {
            objects: kept.len(),
            vertices: kept.iter().map(|o| o.vertex_count as usize).sum(),
        }
    }
}

#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
pub struct Accuracy {
    /// Mean FLIP against the ground truth over the whole visible floor (native only).
    pub flip_floor: Option<f64>,
    /// Mean FLIP over the visible floor where the screen is reflected (native only).
    pub flip_reflection: Option<f64>,
    /// The same in the scene without pillars and bench: the method's own error, with no
    /// mirrored occluder it cannot show (native only).
    pub flip_reflection_bare: Option<f64>,
    pub psnr_reflection_db: f64,
    pub ssim_reflection: f64,
    /// Largest distance, in pixels, between a reflected corner as the method places it and
    /// the exact one (computed in f64); `None` for `none`.
    pub corner_error_px: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct Summary {
    /// Per cell, `geometric`'s frame time over `none`'s (paired by round, the median over
    /// rounds): the largest over the cells, and its 95% interval (the largest of the cells'
    /// lower ends, the largest of their upper ends).
    geometric_over_none_frame_time_max: f64,
    geometric_over_none_frame_time_max_ci95: [f64; 2],
    /// Per cell, `stencil`'s frame time over `geometric`'s: the smallest, likewise.
    geometric_over_stencil_throughput_min: f64,
    geometric_over_stencil_throughput_min_ci95: [f64; 2],
    /// The same over the cells of 1,000,000 vertices.
    geometric_over_stencil_throughput_at_1m: Option<f64>,
    geometric_over_stencil_throughput_at_1m_ci95: Option<[f64; 2]>,
    uploads_per_video_frame: f64,
    stencil_flip_floor_mean: f64,
    geometric_flip_reflection_mean: f64,
    geometric_flip_reflection_bare_mean: f64,
    geometric_affine_flip_reflection_mean: f64,
    corner_error_px_max: f64,
    /// Every benchmarked method but `none`, in the registry's order: where it sits between
    /// cost and accuracy (the texture method's resolution curve among them).
    methods: Vec<MethodSummary>,
    /// `None` when the method was not measured.
    geometric_occluders: Option<OccludersSummary>,
    targets: Targets,
}

/// `geometric-occluders` against its targets: its frame time over `geometric`'s where what it
/// mirrors is under a tenth of the scene's vertices, and its error beside `stencil`'s.
#[derive(Debug, Serialize)]
pub struct OccludersSummary {
    /// The cells where it mirrors under a tenth of the scene's vertices, and the others.
    cells_mirroring_under_a_tenth: usize,
    cells_mirroring_more: usize,
    /// Its frame time over `geometric`'s in the same cell, the largest over the first kind,
    /// with its interval (as `Summary`'s maxima).
    frame_time_over_geometric_max: f64,
    frame_time_over_geometric_max_ci95: [f64; 2],
    /// Per cell of the first kind, whether its interval is within 1.10.
    #[serde(skip)]
    light_verdicts: Vec<Verdict>,
    /// The largest share of the scene's vertices it mirrored in a cell.
    mirrored_vertex_share_max: f64,
    /// Its mean FLIP over the reflected screen minus `stencil`'s (full scene; NaN in a
    /// browser).
    flip_reflection_minus_stencil: f64,
}

/// One method's cost and accuracy over the cells measured.
#[derive(Debug, Serialize)]
pub struct MethodSummary {
    method: String,
    /// Its frame time over `none`'s in the same cell: the median over the cells, and the
    /// smallest and largest.
    frame_time_over_none_median: f64,
    frame_time_over_none_range: [f64; 2],
    /// Its frame time over `stencil`'s in the same cell, likewise.
    frame_time_over_stencil_median: f64,
    frame_time_over_stencil_range: [f64; 2],
    /// Its frame time over `geometric`'s in the same cell, likewise.
    frame_time_over_geometric_median: f64,
    frame_time_over_geometric_range: [f64; 2],
    /// Mean FLIP over the reflected screen, in the full scene and in the bare one (NaN in a
    /// browser, which measures no FLIP).
    flip_reflection_mean: f64,
    flip_reflection_bare_mean: f64,
}

#[derive(Debug, Serialize)]
/// Each target met or not. Those on frame-time ratios are verdicts from the cells' intervals:
/// met only where every cell's whole interval meets it.
pub struct Targets {
    geometric_within_5_percent_of_none: Verdict,
    throughput_at_least_1_30: Verdict,
    throughput_at_1m_at_least_1_8: Option<Verdict>,
    one_upload_per_video_frame: bool,
    /// `None` where FLIP was not measured (a browser).
    stencil_flip_floor_at_most_0_01: Option<bool>,
    geometric_flip_reflection_at_most_0_02: Option<bool>,
    corner_error_under_half_a_pixel: bool,
    /// `None` where `geometric-occluders` was not measured, or FLIP not measured (a browser).
    occluders_within_1_10_of_geometric: Option<Verdict>,
    occluders_flip_within_0_005_of_stencil: Option<bool>,
}

/// The methods the benchmark compares: those the registry marks as benchmarked.
pub fn methods() -> Vec<Method> {
    Method::all().filter(|m| m.benchmarked()).collect()
}

/// The camera of a view (one of [`VIEWS`], or a file's own) through `room`'s lens.
pub fn camera(room: &Scene, view: &(&str, [f32; 3], [f32; 3])) -> Camera {
    Camera {
        eye: Vec3::from(view.1),
        look_at: Vec3::from(view.2),
        ..room.camera
    }
}

pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let index = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[index]
}

/// The median, the mean of the two middle values for an even count (the one median of the
/// lab: the results' medians and the bootstrap's resamples alike); sorts `values`.
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// What one method measured in one cell: frame times (per frame, or per frame of a batch),
/// pass times from timestamp queries where there were any, and the uploads counted.
#[derive(Debug, Clone, Default)]
pub struct Timing {
    pub frame_ms: Vec<f64>,
    /// The mean frame time of each round.
    pub round_ms: Vec<f64>,
    pub gpu_ms: Vec<f64>,
    pub uploads: u64,
    pub frames: u32,
}

/// Every method's accuracy by view and resolution, measured before the timing.
#[derive(Debug, Default)]
pub struct Accuracies(Vec<(String, (u32, u32), Method, Accuracy)>);

impl Accuracies {
    pub fn insert(&mut self, view: &str, size: (u32, u32), method: Method, accuracy: Accuracy) {
        self.0.push((view.into(), size, method, accuracy));
    }

    pub fn get(&self, view: &str, size: (u32, u32), method: Method) -> Accuracy {
        self.0
            .iter()
            .find(|(v, s, m, _)| v == view && *s == size && *m == method)
            .expect("every view and size is scored before it is timed")
            .3
    }
}

impl Cell {
    /// The record of `method` at `size`, `view` and `vertex_budget` (giving `vertices`).
    pub fn new(
        method: Method,
        (size, view): ((u32, u32), &str),
        (vertex_budget, vertices): (u32, usize),
        timing: &mut Timing,
        accuracy: Accuracy,
    ) -> Self {
        let frame_ms_median = median(&mut timing.frame_ms);
        Self {
            method: method.name().into(),
            width: size.0,
            height: size.1,
            vertex_budget,
            vertices,
            view: view.into(),
            frames: timing.frames,
            frame_ms_median,
            frame_ms_p95: percentile(&timing.frame_ms, 0.95),
            fps: 1e3 / frame_ms_median,
            gpu_ms_median: (!timing.gpu_ms.is_empty()).then(|| median(&mut timing.gpu_ms)),
            uploads_per_frame: timing.uploads as f64 / f64::from(timing.frames.max(1)),
            accuracy,
            round_ms: timing.round_ms.clone(),
            frame_time_over_none: None,
            mirrored: None,
        }
    }

    fn same_cell(&self, other: &Cell) -> bool {
        (self.width, self.height, self.vertex_budget, &self.view)
            == (other.width, other.height, other.vertex_budget, &other.view)
    }

    /// This cell's frame time over `base`'s (of the same cell), paired by round; from the
    /// medians alone, with an interval of no width, for records that kept no rounds.
    pub fn over(&self, base: &Cell) -> Ratio {
        Ratio::paired(&self.round_ms, &base.round_ms).unwrap_or_else(|| {
            let r = self.frame_ms_median / base.frame_ms_median;
            Ratio {
                median: r,
                ci95: [r, r],
                rounds: 0,
            }
        })
    }

    /// The record of what `method` mirrored in `scene`, where it chooses.
    pub fn with_mirrored(self, method: Method, scene: &Scene) -> Self {
        Self {
            mirrored: (method == Method::GEOMETRIC_OCCLUDERS)
                .then(|| Mirrored::by_occluders(scene)),
            ..self
        }
    }
}

/// Sets every cell's [`Cell::frame_time_over_none`] from the `none` cell beside it.
pub fn pair_with_none(cells: &mut [Cell]) {
    let ratios: Vec<Option<Ratio>> = cells
        .iter()
        .map(|c| {
            let none = cells
                .iter()
                .find(|o| o.method == Method::NONE.name() && o.same_cell(c))?;
            (c.method != none.method).then(|| c.over(none))
        })
        .collect();
    for (cell, ratio) in cells.iter_mut().zip(ratios) {
        cell.frame_time_over_none = ratio;
    }
}

/// The room the benchmark draws: the default one, or (`crowded`) the same with its pillars and
/// its bench moved between the screen and view (b), so that view's reflection shows every
/// object (the case where `geometric-occluders` has to mirror them all).
pub fn room(crowded: bool) -> Scene {
    let mut scene = Scene::default();
    if crowded {
        for (pillar, x) in scene.pillars.iter_mut().zip([-2.6, -0.9, 0.9, 2.6]) {
            pillar.base = Vec3::new(x, 0.0, -4.5);
        }
        scene.benches[0].center = Vec3::new(0.0, 0.0, -2.5);
    }
    scene
}

/// `room` seen from one of [`VIEWS`], and the same without pillars and benches.
pub fn scenes(room: &Scene, view: &(&str, [f32; 3], [f32; 3])) -> (Scene, Scene) {
    let full = Scene {
        camera: camera(room, view),
        ..room.clone()
    };
    let bare = full.clone().bare();
    (full, bare)
}

impl Accuracy {
    /// A method's accuracy from its scores in the full and the bare scene.
    pub fn new(method: Method, full: &Scores, bare: &Scores, corner_error_px: f64) -> Self {
        Self {
            flip_floor: full.flip_floor,
            flip_reflection: full.flip_reflection,
            flip_reflection_bare: bare.flip_reflection,
            psnr_reflection_db: full.psnr_reflection_db,
            ssim_reflection: full.ssim_reflection,
            corner_error_px: (method != Method::NONE).then_some(corner_error_px),
        }
    }
}

/// One method's image scored against the truth. FLIP where it is available (native).
pub fn score(truth: &[u8], image: &[u8], size: (u32, u32), regions: &Regions) -> Scores {
    #[cfg(not(target_arch = "wasm32"))]
    let flip = |mask: &[bool]| Some(metrics::flip(truth, image, size, mask));
    #[cfg(target_arch = "wasm32")]
    let flip = |_: &[bool]| None;
    Scores {
        flip_floor: flip(&regions.floor),
        flip_reflection: flip(&regions.reflection),
        psnr_reflection_db: metrics::psnr(truth, image, &regions.reflection),
        ssim_reflection: metrics::ssim(truth, image, size, &regions.reflection),
    }
}

/// The scores of one image.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Scores {
    pub flip_floor: Option<f64>,
    pub flip_reflection: Option<f64>,
    pub psnr_reflection_db: f64,
    pub ssim_reflection: f64,
}

/// The lab's mirror oracle: where each screen corner appears reflected in the floor's plane,
/// seen from the eye, in f64: the corner mirrored in the plane, and the point where the line
/// of sight to that mirror image crosses the plane. Independent of the f32 closed form the
/// renderer uses (`geometry::reflection_point`); the tests and the benchmark judge it by this.
pub fn exact_reflection_points(scene: &Scene) -> [glam::DVec3; 4] {
    let (b, n) = (
        scene.floor.point.as_dvec3(),
        scene.floor.normal.as_dvec3().normalize(),
    );
    let eye = scene.camera.eye.as_dvec3();
    scene.screen.corners.map(|p| {
        let p = p.as_dvec3();
        let mirrored = p - 2.0 * (p - b).dot(n) * n;
        let t = (b - eye).dot(n) / (mirrored - eye).dot(n);
        eye + t * (mirrored - eye)
    })
}

/// [`exact_reflection_points`] in pixels of a `size` image (x right, y down), projected in
/// f64.
pub fn exact_corners_px(scene: &Scene, size: (u32, u32)) -> [glam::DVec2; 4] {
    let eye = scene.camera.eye.as_dvec3();
    let view = glam::DMat4::look_at_rh(
        eye,
        scene.camera.look_at.as_dvec3(),
        scene.camera.up().as_dvec3(),
    );
    let projection = glam::DMat4::perspective_rh(
        f64::from(scene.camera.fov_y_deg).to_radians(),
        f64::from(size.0) / f64::from(size.1),
        f64::from(scene.camera.near),
        f64::from(scene.camera.far),
    );
    exact_reflection_points(scene).map(|r| {
        let clip = projection * view * r.extend(1.0);
        glam::DVec2::new(
            (clip.x / clip.w + 1.0) / 2.0 * f64::from(size.0),
            (1.0 - clip.y / clip.w) / 2.0 * f64::from(size.1),
        )
    })
}

/// The corners as the renderer places them (the f32 closed form, projected) against
/// [`exact_corners_px`]: the largest distance in pixels.
pub fn corner_error_px(scene: &Scene, size: (u32, u32)) -> f64 {
    let Some(placed) = scene.reflection_corners_px(Vec2::new(size.0 as f32, size.1 as f32)) else {
        return 0.0;
    };
    exact_corners_px(scene, size)
        .iter()
        .zip(placed)
        .map(|(exact, placed)| exact.distance(placed.as_dvec2()))
        .fold(0.0, f64::max)
}

/// The figures the targets are about, over all cells.
pub fn summarise(cells: &[Cell]) -> Summary {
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
    let over_none: Vec<Ratio> = geometric.iter().map(|c| c.over(find(c, "none"))).collect();
    let throughput = |c: &Cell| find(c, "stencil").over(c);
    let throughputs: Vec<Ratio> = geometric.iter().map(|c| throughput(c)).collect();
    let at_1m: Vec<Ratio> = geometric
        .iter()
        .filter(|c| c.vertex_budget == 1_000_000)
        .map(|c| throughput(c))
        .collect();
    let over_none_max = extreme(&over_none, f64::max).expect("geometric runs in every cell");
    let throughput_min = extreme(&throughputs, f64::min).expect("geometric runs in every cell");
    let at_1m_min = extreme(&at_1m, f64::min);
    let frames: f64 = cells.iter().map(|c| f64::from(c.frames)).sum();
    let uploads: f64 = cells
        .iter()
        .map(|c| c.uploads_per_frame * f64::from(c.frames))
        .sum();
    // NaN where the platform lacks the metric (FLIP in a browser).
    let mean = |method: &str, f: fn(&Accuracy) -> Option<f64>| {
        let values: Vec<f64> = cells
            .iter()
            .filter(|c| c.method == method)
            .map(|c| f(&c.accuracy).unwrap_or(f64::NAN))
            .collect();
        values.iter().sum::<f64>() / values.len() as f64
    };
    let corner_max = cells
        .iter()
        .filter_map(|c| c.accuracy.corner_error_px)
        .fold(0.0, f64::max);
    let ratios = |method: &str, over: &str| {
        let mut r: Vec<f64> = cells
            .iter()
            .filter(|c| c.method == method)
            .map(|c| c.over(find(c, over)).median)
            .collect();
        let m = median(&mut r);
        (m, [r[0], r[r.len() - 1]])
    };
    let method_summaries = methods()
        .into_iter()
        .filter(|&m| m != Method::NONE && cells.iter().any(|c| c.method == m.name()))
        .map(|m| {
            let (over_none, over_none_range) = ratios(m.name(), "none");
            let (over_stencil, over_stencil_range) = ratios(m.name(), "stencil");
            let (over_geometric, over_geometric_range) = ratios(m.name(), "geometric");
            MethodSummary {
                method: m.name().into(),
                frame_time_over_none_median: over_none,
                frame_time_over_none_range: over_none_range,
                frame_time_over_stencil_median: over_stencil,
                frame_time_over_stencil_range: over_stencil_range,
                frame_time_over_geometric_median: over_geometric,
                frame_time_over_geometric_range: over_geometric_range,
                flip_reflection_mean: mean(m.name(), |a| a.flip_reflection),
                flip_reflection_bare_mean: mean(m.name(), |a| a.flip_reflection_bare),
            }
        })
        .collect();
    let stencil_flip_floor = mean("stencil", |a| a.flip_floor);
    let geometric_flip = mean("geometric", |a| a.flip_reflection);
    let occluders = summarise_occluders(cells, &find, &mean);
    Summary {
        geometric_over_none_frame_time_max: over_none_max.median,
        geometric_over_none_frame_time_max_ci95: over_none_max.ci95,
        geometric_over_stencil_throughput_min: throughput_min.median,
        geometric_over_stencil_throughput_min_ci95: throughput_min.ci95,
        geometric_over_stencil_throughput_at_1m: at_1m_min.map(|r| r.median),
        geometric_over_stencil_throughput_at_1m_ci95: at_1m_min.map(|r| r.ci95),
        uploads_per_video_frame: uploads / frames,
        stencil_flip_floor_mean: stencil_flip_floor,
        geometric_flip_reflection_mean: geometric_flip,
        geometric_flip_reflection_bare_mean: mean("geometric", |a| a.flip_reflection_bare),
        geometric_affine_flip_reflection_mean: mean("geometric-affine", |a| a.flip_reflection),
        corner_error_px_max: corner_max,
        methods: method_summaries,
        targets: Targets {
            geometric_within_5_percent_of_none: Verdict::all(
                over_none.iter().map(|r| Verdict::at_most(r, 1.05)),
            )
            .expect("geometric runs in every cell"),
            throughput_at_least_1_30: Verdict::all(
                throughputs.iter().map(|r| Verdict::at_least(r, 1.30)),
            )
            .expect("geometric runs in every cell"),
            throughput_at_1m_at_least_1_8: Verdict::all(
                at_1m.iter().map(|r| Verdict::at_least(r, 1.8)),
            ),
            one_upload_per_video_frame: cells.iter().all(|c| c.uploads_per_frame == 1.0),
            stencil_flip_floor_at_most_0_01: (!stencil_flip_floor.is_nan())
                .then_some(stencil_flip_floor <= 0.01),
            geometric_flip_reflection_at_most_0_02: (!geometric_flip.is_nan())
                .then_some(geometric_flip <= 0.02),
            corner_error_under_half_a_pixel: corner_max < 0.5,
            occluders_within_1_10_of_geometric: occluders
                .as_ref()
                .and_then(|o| Verdict::all(o.light_verdicts.iter().copied())),
            occluders_flip_within_0_005_of_stencil: occluders
                .as_ref()
                .filter(|o| !o.flip_reflection_minus_stencil.is_nan())
                .map(|o| o.flip_reflection_minus_stencil.abs() <= 0.005),
        },
        geometric_occluders: occluders,
    }
}

fn summarise_occluders<'c>(
    cells: &'c [Cell],
    find: &impl Fn(&Cell, &str) -> &'c Cell,
    mean: &impl Fn(&str, fn(&Accuracy) -> Option<f64>) -> f64,
) -> Option<OccludersSummary> {
    let name = Method::GEOMETRIC_OCCLUDERS.name();
    let measured: Vec<(&Cell, f64)> = cells
        .iter()
        .filter(|c| c.method == name)
        .map(|c| {
            let mirrored = c.mirrored.map_or(0, |m| m.vertices);
            (c, mirrored as f64 / c.vertices.max(1) as f64)
        })
        .collect();
    if measured.is_empty() {
        return None;
    }
    let light: Vec<Ratio> = measured
        .iter()
        .filter(|(_, share)| *share < 0.1)
        .map(|(c, _)| c.over(find(c, "geometric")))
        .collect();
    let worst = extreme(&light, f64::max);
    Some(OccludersSummary {
        cells_mirroring_under_a_tenth: light.len(),
        cells_mirroring_more: measured.len() - light.len(),
        frame_time_over_geometric_max: worst.map_or(f64::NAN, |r| r.median),
        frame_time_over_geometric_max_ci95: worst.map_or([f64::NAN; 2], |r| r.ci95),
        light_verdicts: light.iter().map(|r| Verdict::at_most(r, 1.10)).collect(),
        mirrored_vertex_share_max: measured.iter().map(|(_, s)| *s).fold(0.0, f64::max),
        flip_reflection_minus_stencil: mean(name, |a| a.flip_reflection)
            - mean("stencil", |a| a.flip_reflection),
    })
}

/// The largest (`pick` = max) or smallest (min) of several ratios, with an interval from the
/// same pick over the lower ends and over the upper ends.
fn extreme(ratios: &[Ratio], pick: fn(f64, f64) -> f64) -> Option<Ratio> {
    ratios.iter().copied().reduce(|a, b| Ratio {
        median: pick(a.median, b.median),
        ci95: [pick(a.ci95[0], b.ci95[0]), pick(a.ci95[1], b.ci95[1])],
        rounds: a.rounds.min(b.rounds),
    })
}

/// Where each method sits between cost and accuracy ([`Summary`]'s `methods`), as a table:
/// the README's, with the texture method's resolution curve.
pub fn methods_table(summary: &Summary) -> String {
    let mut out = String::from(
        "| method | frame time / none, median (range) | frame time / stencil, median (range) | frame time / geometric, median (range) | FLIP over the reflected screen | the same, bare scene |\n|---|---|---|---|---|---|\n",
    );
    for m in &summary.methods {
        let ratio =
            |median: f64, [low, high]: [f64; 2]| format!("{median:.2} ({low:.2}-{high:.2})");
        out += &format!(
            "| {} | {} | {} | {} | {:.3} | {:.3} |\n",
            m.method,
            ratio(m.frame_time_over_none_median, m.frame_time_over_none_range),
            ratio(
                m.frame_time_over_stencil_median,
                m.frame_time_over_stencil_range
            ),
            ratio(
                m.frame_time_over_geometric_median,
                m.frame_time_over_geometric_range
            ),
            m.flip_reflection_mean,
            m.flip_reflection_bare_mean,
        );
    }
    out
}

/// The paper's Table 3 (32-bit colour) beside our figures at the paper's vertex count.
pub fn table3(cells: &[Cell]) -> String {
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

/// The cells as CSV, one row per cell; optional figures are empty where missing.
pub fn to_csv(cells: &[Cell]) -> String {
    let mut csv = String::from(
        "method,width,height,vertex_budget,vertices,view,frames,frame_ms_median,frame_ms_p95,fps,gpu_ms_median,\
         uploads_per_frame,flip_floor,flip_reflection,flip_reflection_bare,psnr_reflection_db,ssim_reflection,corner_error_px,\
         mirrored_objects,mirrored_vertices\n",
    );
    let optional = |v: Option<f64>| v.map(|v| format!("{v:.6}")).unwrap_or_default();
    for c in cells {
        let a = &c.accuracy;
        csv += &format!(
            "{},{},{},{},{},{},{},{:.4},{:.4},{:.3},{},{},{},{},{},{:.3},{:.5},{},{},{}\n",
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
            optional(a.flip_floor),
            optional(a.flip_reflection),
            optional(a.flip_reflection_bare),
            a.psnr_reflection_db,
            a.ssim_reflection,
            optional(a.corner_error_px),
            c.mirrored
                .map(|m| m.objects.to_string())
                .unwrap_or_default(),
            c.mirrored
                .map(|m| m.vertices.to_string())
                .unwrap_or_default(),
        );
    }
    csv
}
