//! Cost against error, compared on the same work: one panel per view and scene complexity;
//! in each, every method's frame time relative to `none` in the same cell (paired by round,
//! with its 95% interval) against its error over the reflected screen. A method's cells at
//! the panel's resolutions are small points with their intervals; its summary (the median of
//! those points, and a bar over their range) is the large marker a reader looks at first.
//! Drawn with plotters on any backend: SVG natively, a `<canvas>` in the page.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Accuracy, Cell};
use video_reflection::Method;

/// Which error the panels plot, and its axis label.
type ErrorOf = fn(&Accuracy) -> Option<f64>;

/// The points no other point beats on both cost and error, in order of cost.
pub fn pareto(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut frontier: Vec<(f64, f64)> = Vec::new();
    for p in sorted {
        if frontier.last().is_none_or(|last| p.1 < last.1) {
            frontier.push(p);
        }
    }
    frontier
}

/// FLIP where every cell has it (native), else 1 - SSIM (a browser).
fn error_of(cells: &[Cell]) -> (&'static str, ErrorOf) {
    if cells.iter().all(|c| c.accuracy.flip_reflection.is_some()) {
        ("mean FLIP over the reflected screen", |a| a.flip_reflection)
    } else {
        ("1 - SSIM over the reflected screen", |a| {
            Some(1.0 - a.ssim_reflection)
        })
    }
}

/// One method's cells in one panel: (ratio to none, its interval, error), and their summary.
struct MethodPoints {
    method: Method,
    points: Vec<(f64, [f64; 2], f64)>,
}

impl MethodPoints {
    /// The median cost and error of the points, and the range of their costs.
    fn summary(&self) -> Option<(f64, f64, [f64; 2])> {
        let mut costs: Vec<f64> = self.points.iter().map(|p| p.0).collect();
        let mut errors: Vec<f64> = self.points.iter().map(|p| p.2).collect();
        if costs.is_empty() {
            return None;
        }
        let range = [
            costs.iter().copied().fold(f64::INFINITY, f64::min),
            costs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        ];
        Some((super::median(&mut costs), super::median(&mut errors), range))
    }
}

fn colour(method: Method) -> RGBColor {
    let [r, g, b] = method.chart_colour();
    RGBColor(r, g, b)
}

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cells: &[Cell],
    title: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (heading, body) = root.split_vertically(40);
    heading.titled(title, ("sans-serif", 16))?;
    let (error_label, error_of) = error_of(cells);
    let error = |c: &Cell| error_of(&c.accuracy).unwrap_or(f64::NAN);
    let mut views: Vec<&str> = Vec::new();
    let mut budgets: Vec<u32> = Vec::new();
    for c in cells {
        if !views.contains(&c.view.as_str()) {
            views.push(&c.view);
        }
        if !budgets.contains(&c.vertex_budget) {
            budgets.push(c.vertex_budget);
        }
    }
    budgets.sort_unstable();
    let methods: Vec<Method> = super::methods()
        .into_iter()
        .filter(|&m| m != Method::NONE && cells.iter().any(|c| c.method == m.name()))
        .collect();
    // Every panel on the same axes, so that panels compare at a glance.
    let ratios = || cells.iter().filter_map(|c| c.frame_time_over_none);
    let max_cost = ratios().map(|r| r.ci95[1]).fold(1.2, f64::max) * 1.05;
    let min_cost = ratios().map(|r| r.ci95[0]).fold(0.9, f64::min) * 0.95;
    let max_error = cells
        .iter()
        .map(error)
        .filter(|e| e.is_finite())
        .fold(0.05, f64::max)
        * 1.1;

    let (panels_area, legend_area) = body.split_horizontally(body.dim_in_pixel().0 as i32 - 190);
    let panels = panels_area.split_evenly((views.len().max(1), budgets.len().max(1)));
    for (i, panel) in panels.iter().enumerate() {
        let (view, budget) = (views[i / budgets.len()], budgets[i % budgets.len()]);
        let in_panel = |c: &&Cell| c.view == view && c.vertex_budget == budget;
        let vertices = cells.iter().find(in_panel).map_or(0, |c| c.vertices);
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("view ({view}), {vertices} vertices"),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(34)
            .y_label_area_size(48)
            .build_cartesian_2d(min_cost..max_cost, 0.0..max_error)?;
        chart
            .configure_mesh()
            .x_desc("frame time / none's, same cell")
            .y_desc(error_label)
            .x_labels(8)
            .x_label_formatter(&|x| format!("{x:.1}"))
            .draw()?;
        let groups: Vec<MethodPoints> = methods
            .iter()
            .map(|&method| MethodPoints {
                method,
                points: cells
                    .iter()
                    .filter(in_panel)
                    .filter(|c| c.method == method.name())
                    .filter_map(|c| c.frame_time_over_none.map(|r| (r.median, r.ci95, error(c))))
                    .filter(|p| p.2.is_finite())
                    .collect(),
            })
            .collect();
        for group in &groups {
            let colour = colour(group.method);
            for &(cost, ci, err) in &group.points {
                chart.draw_series([PathElement::new(
                    [(ci[0], err), (ci[1], err)],
                    colour.mix(0.5),
                )])?;
                chart.draw_series([Circle::new((cost, err), 2, colour.mix(0.7).filled())])?;
            }
            if let Some((cost, err, range)) = group.summary() {
                chart.draw_series([PathElement::new(
                    [(range[0], err), (range[1], err)],
                    colour.stroke_width(3),
                )])?;
                chart.draw_series([Circle::new((cost, err), 6, colour.filled())])?;
            }
        }
        let summaries: Vec<(f64, f64)> = groups
            .iter()
            .filter_map(|g| g.summary().map(|(c, e, _)| (c, e)))
            .collect();
        chart.draw_series(LineSeries::new(pareto(&summaries), BLACK.stroke_width(1)))?;
    }

    // One legend for every panel.
    let mut y = 20;
    let text = ("sans-serif", 13).into_font();
    for &method in &methods {
        legend_area.draw(&Circle::new((14, y), 6, colour(method).filled()))?;
        legend_area.draw(&Text::new(method.name(), (26, y - 7), text.clone()))?;
        y += 20;
    }
    y += 10;
    for line in [
        "large marker: median over",
        "the panel's resolutions;",
        "thick bar: their range;",
        "small points: each cell,",
        "whiskers: its 95% interval;",
        "black line: Pareto frontier",
    ] {
        legend_area.draw(&Text::new(line, (8, y), ("sans-serif", 12).into_font()))?;
        y += 16;
    }
    root.present()
}
