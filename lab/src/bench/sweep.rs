//! The benchmark's sweeps (`bench --sweep AXIS`): each method's frame time over `none`'s as one
//! thing about the scene grows and nothing else changes: the scene's vertices (the paper's
//! axis), its screens, or its mirrors. One resolution and one view (the paper's view (b), where the screens
//! and their reflections are seen), methods timed in the same shuffled rounds at each step and
//! paired with `none` round by round (`bench::paired`). The scenes are the built-in room and
//! generated variants of it ([`with_screens`], [`with_mirrors`]).

use glam::{Vec2, Vec3};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

use super::{camera, room, Ratio, VIEWS};
use crate::docs::thousands;
use video_reflection::scene::{Screen, PAPER_VERTEX_COUNT};
use video_reflection::{Method, Scene};

/// What grows along a sweep.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// The scene's vertices, one screen: the paper's complexity axis.
    Vertices,
    /// Screens showing the video, at the paper's vertex count.
    Screens,
    /// Mirrors (the floor and wall mirrors), one screen, at the paper's vertex count.
    Mirrors,
    /// Mirrors again, in the crowded scene: 16 screens and a million vertices (the issue's
    /// target cell is its 4 mirrors).
    CrowdedMirrors,
}

impl std::str::FromStr for Axis {
    type Err = String;

    fn from_str(name: &str) -> Result<Self, String> {
        match name {
            "vertices" => Ok(Axis::Vertices),
            "screens" => Ok(Axis::Screens),
            "mirrors" => Ok(Axis::Mirrors),
            "crowded-mirrors" => Ok(Axis::CrowdedMirrors),
            _ => Err(format!(
                "unknown sweep {name:?}: expected vertices, screens, mirrors or crowded-mirrors"
            )),
        }
    }
}

impl Axis {
    /// Its name on the command line and in results.json.
    pub fn name(self) -> &'static str {
        match self {
            Axis::Vertices => "vertices",
            Axis::Screens => "screens",
            Axis::Mirrors => "mirrors",
            Axis::CrowdedMirrors => "crowded-mirrors",
        }
    }

    /// The steps, smallest first.
    pub fn steps(self) -> &'static [u32] {
        match self {
            Axis::Vertices => &[PAPER_VERTEX_COUNT, 30_000, 100_000, 300_000, 1_000_000],
            Axis::Screens => &[1, 2, 4, 8, 16],
            Axis::Mirrors | Axis::CrowdedMirrors => &[1, 2, 4, 8],
        }
    }

    /// The x axis's label.
    pub fn label(self) -> &'static str {
        match self {
            Axis::Vertices => "scene vertices (the vertex budget)",
            Axis::Screens => "screens",
            Axis::Mirrors => "mirrors (the floor and wall mirrors)",
            Axis::CrowdedMirrors => "mirrors, with 16 screens and 1,000,000 vertices",
        }
    }

    /// The scene of one step: the built-in room seen from view (b), grown along the axis.
    pub fn scene(self, step: u32) -> Scene {
        let mut scene = room(false);
        scene.camera = camera(&scene, &VIEWS[1]);
        match self {
            Axis::Vertices => scene.vertex_budget = step,
            Axis::Screens => scene = with_screens(scene, step as usize),
            Axis::Mirrors => scene = with_mirrors(scene, step as usize),
            Axis::CrowdedMirrors => {
                scene = with_screens(scene, MAX_SWEEP_SCREENS);
                scene.vertex_budget = 1_000_000;
                scene = with_mirrors(scene, step as usize);
            }
        }
        scene
    }
}

/// The drawing size of every sweep.
pub const SIZE: (u32, u32) = (1280, 1024);

/// The methods a sweep times: `none` (the base), the scene-redrawing methods, and the
/// geometric ones.
pub const METHODS: [Method; 5] = [
    Method::NONE,
    Method::STENCIL,
    Method::TEXTURE,
    Method::GEOMETRIC,
    Method::GEOMETRIC_OCCLUDERS,
];

/// The most screens [`with_screens`] places.
pub const MAX_SWEEP_SCREENS: usize = 16;

/// The room's screen replaced by `count` (at most [`MAX_SWEEP_SCREENS`]) screens of 1.6 m by
/// 0.9 m, an exhibition's: the back wall's lower row from the middle out, its upper row, then
/// the side walls, two by two, front and back. Each is its own screen with its own
/// reflection; none overlaps another.
pub fn with_screens(mut scene: Scene, count: usize) -> Scene {
    let size = Vec2::new(1.6, 0.9);
    let (half_width, half_depth) = (scene.room.width / 2.0, scene.room.depth / 2.0);
    let off_wall = 0.01;
    let rows = [1.9, 3.4];
    let mut screens = Vec::new();
    // Facing +z on the back wall, its right is +x.
    for y in rows {
        for x in [-1.4, 1.4, -4.2, 4.2] {
            let centre = Vec3::new(x, y, -half_depth + off_wall);
            screens.push(screen_at(centre, Vec3::X, size));
        }
    }
    // Facing +x on the left wall, its right is -z; facing -x on the right wall, +z.
    for y in rows {
        for z in [-4.5, -2.0] {
            let left = Vec3::new(-half_width + off_wall, y, z);
            let right = Vec3::new(half_width - off_wall, y, z);
            screens.push(screen_at(left, Vec3::NEG_Z, size));
            screens.push(screen_at(right, Vec3::Z, size));
        }
    }
    assert!(
        (1..=screens.len()).contains(&count),
        "1 to {} screens, not {count}",
        screens.len()
    );
    screens.truncate(count);
    scene.screen = screens.remove(0);
    scene.other_screens = screens;
    scene
}

/// The most mirrors [`with_mirrors`] places, the floor among them.
pub const MAX_SWEEP_MIRRORS: usize = 8;

/// The room with `count` mirrors (at most [`MAX_SWEEP_MIRRORS`]): the floor, then wall
/// mirrors 2 cm off the walls, a gallery's: the right wall's, the left wall's (facing it: each
/// is seen in the other), the back wall's either side of the screen, the side walls' upper
/// row, and a band above the screen. Perfect mirrors, a little tinted, each with its own
/// reflectivity; none overlaps another. In the crowded sweep the walls' mirrors hang over some
/// of [`with_screens`]' screens, 1 cm before them: those are hidden in the real view but still
/// drawn, and reflected in the floor.
pub fn with_mirrors(mut scene: Scene, count: usize) -> Scene {
    let (half_width, half_depth) = (scene.room.width / 2.0, scene.room.depth / 2.0);
    let off_wall = 0.02;
    let (right, left, back) = (
        half_width - off_wall,
        -half_width + off_wall,
        -half_depth + off_wall,
    );
    // (centre, facing, size along the plane's axes: z and y on a side wall, x and y on the
    // back wall).
    let walls = [
        (
            Vec3::new(right, 1.8, -3.5),
            Vec3::NEG_X,
            Vec2::new(5.0, 2.6),
        ),
        (Vec3::new(left, 1.8, -3.5), Vec3::X, Vec2::new(5.0, 2.6)),
        (Vec3::new(-4.6, 2.5, back), Vec3::Z, Vec2::new(2.2, 3.6)),
        (Vec3::new(4.6, 2.5, back), Vec3::Z, Vec2::new(2.2, 3.6)),
        (
            Vec3::new(right, 4.4, -3.5),
            Vec3::NEG_X,
            Vec2::new(5.0, 2.0),
        ),
        (Vec3::new(left, 4.4, -3.5), Vec3::X, Vec2::new(5.0, 2.0)),
        (Vec3::new(0.0, 5.45, back), Vec3::Z, Vec2::new(8.0, 0.8)),
    ];
    assert!(
        (1..=walls.len() + 1).contains(&count),
        "1 to {} mirrors, not {count}",
        walls.len() + 1
    );
    scene.other_mirrors = walls[..count - 1]
        .iter()
        .enumerate()
        .map(
            |(i, &(point, normal, size))| video_reflection::scene::Floor {
                point,
                normal,
                size,
                reflectivity: 0.8 + 0.02 * i as f32,
                color: Vec3::new(0.55, 0.57, 0.6),
                roughness: 0.0,
                fresnel_f0: None,
            },
        )
        .collect();
    scene
}

/// An upright screen centred on `centre`, its top edge along `right`.
fn screen_at(centre: Vec3, right: Vec3, size: Vec2) -> Screen {
    let (across, up) = (right * size.x / 2.0, Vec3::Y * size.y / 2.0);
    Screen {
        corners: [
            centre - across + up,
            centre + across + up,
            centre + across - up,
            centre - across - up,
        ],
    }
}

/// One method at one step of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Step {
    pub method: String,
    /// The axis's value: vertices asked for, or screens.
    pub value: u32,
    /// The vertices the scene drew.
    pub vertices: usize,
    pub frame_ms_median: f64,
    /// The method's mean frame time in each round, in the order the rounds ran.
    pub round_ms: Vec<f64>,
    /// Its frame time over `none`'s at the same step, paired by round (`None` for `none`).
    pub over_none: Option<Ratio>,
}

/// A sweep's record: results.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Sweep {
    pub axis: Axis,
    pub width: u32,
    pub height: u32,
    pub view: String,
    /// The adapter it ran on, and the machine's cores.
    pub adapter: String,
    pub cpus: usize,
    pub steps: Vec<Step>,
}

impl Sweep {
    /// Each step's ratio over `none` at the same value, paired by round.
    pub fn pair_with_none(&mut self) {
        let ratios: Vec<Option<Ratio>> = self
            .steps
            .iter()
            .map(|step| {
                let none = self
                    .steps
                    .iter()
                    .find(|o| o.method == Method::NONE.name() && o.value == step.value)?;
                (step.method != none.method)
                    .then(|| Ratio::paired(&step.round_ms, &none.round_ms))
                    .flatten()
            })
            .collect();
        for (step, ratio) in self.steps.iter_mut().zip(ratios) {
            step.over_none = ratio;
        }
    }

    /// The methods in it, `none` left out, in the registry's order.
    fn methods(&self) -> Vec<Method> {
        Method::all()
            .filter(|&m| m != Method::NONE && self.steps.iter().any(|s| s.method == m.name()))
            .collect()
    }

    /// The table the README shows: per method, its ratio over `none` at each step, with the
    /// 95% interval.
    pub fn table(&self) -> String {
        let values: Vec<u32> = self.axis.steps().to_vec();
        let mut out = format!("| method, by {} |", self.axis.label());
        for value in &values {
            out.push_str(&format!(" {} |", thousands(*value)));
        }
        out.push_str(&format!("\n|---|{}\n", "---|".repeat(values.len())));
        for method in self.methods() {
            out.push_str(&format!("| `{method}` |"));
            for &value in &values {
                let step = self
                    .steps
                    .iter()
                    .find(|s| s.method == method.name() && s.value == value);
                match step.and_then(|s| s.over_none) {
                    Some(r) => out.push_str(&format!(
                        " {:.2} ({:.2}-{:.2}) |",
                        r.median, r.ci95[0], r.ci95[1]
                    )),
                    None => out.push_str(" - |"),
                }
            }
            out.push('\n');
        }
        out
    }

    /// The chart: per method, its ratio over `none` at each step with the 95% interval, the
    /// steps on a logarithmic axis.
    pub fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let values = self.axis.steps();
        let (low, high) = (values[0] as f64, values[values.len() - 1] as f64);
        let ratios = || self.steps.iter().filter_map(|s| s.over_none);
        let top = ratios().map(|r| r.ci95[1]).fold(1.2, f64::max) * 1.05;
        let bottom = ratios().map(|r| r.ci95[0]).fold(0.95, f64::min).min(1.0) * 0.97;
        let title = format!(
            "Frame time over none's as the {} grow ({}, {}x{}, view ({}))",
            match self.axis {
                Axis::Vertices => "scene's vertices",
                Axis::Screens => "screens",
                Axis::Mirrors => "mirrors",
                Axis::CrowdedMirrors => "mirrors (16 screens, 1M vertices)",
            },
            self.adapter,
            self.width,
            self.height,
            self.view
        );
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 16))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(52)
            .build_cartesian_2d((low * 0.8..high * 1.25).log_scale(), bottom..top)?;
        chart
            .configure_mesh()
            .x_desc(self.axis.label())
            .y_desc("frame time / none's, same step (95% interval)")
            .x_label_formatter(&|x| thousands(x.round() as u32))
            .draw()?;
        chart.draw_series([PathElement::new(
            [(low * 0.8, 1.0), (high * 1.25, 1.0)],
            BLACK.mix(0.4),
        )])?;
        for method in self.methods() {
            let [r, g, b] = method.chart_colour();
            let colour = RGBColor(r, g, b);
            let points: Vec<(f64, Ratio)> = values
                .iter()
                .filter_map(|&v| {
                    let step = self
                        .steps
                        .iter()
                        .find(|s| s.method == method.name() && s.value == v)?;
                    Some((v as f64, step.over_none?))
                })
                .collect();
            chart
                .draw_series(LineSeries::new(
                    points.iter().map(|&(x, r)| (x, r.median)),
                    colour.stroke_width(2),
                ))?
                .label(method.name())
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 18, y)], colour.stroke_width(2))
                });
            for &(x, r) in &points {
                // The interval as a whisker; the median as a dot on it.
                chart.draw_series([PathElement::new(
                    [(x, r.ci95[0]), (x, r.ci95[1])],
                    colour.stroke_width(2),
                )])?;
                chart.draw_series([Circle::new((x, r.median), 4, colour.filled())])?;
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.3))
            .draw()?;
        root.present()
    }
}
