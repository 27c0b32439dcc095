//! Frame time against error, one point per method and setting, with the Pareto frontier, in
//! two panels: error over the reflected screen and over the whole floor. Drawn with plotters
//! on any backend: SVG natively, a `<canvas>` in the page.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Accuracy, Cell};

/// Which error a panel plots.
type ErrorOf = fn(&Accuracy) -> Option<f64>;

/// The points no other point beats on both time and error, in order of time.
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

/// The panels: FLIP where every cell has it (native), else 1 - SSIM (a browser).
fn panels(cells: &[Cell]) -> [(&'static str, ErrorOf); 2] {
    if cells.iter().all(|c| c.accuracy.flip_reflection.is_some()) {
        [
            ("mean FLIP over the reflected screen", |a| a.flip_reflection),
            ("mean FLIP over the whole floor", |a| a.flip_floor),
        ]
    } else {
        [
            ("1 - SSIM over the reflected screen", |a| {
                Some(1.0 - a.ssim_reflection)
            }),
            (
                "PSNR over the reflected screen, dB (higher is better)",
                |a| Some(a.psnr_reflection_db.min(60.0)),
            ),
        ]
    }
}

/// For each family of variants and each cell, its variants' points in order of frame time,
/// in the colour of the family's first variant.
fn family_curves(cells: &[Cell], error: impl Fn(&Cell) -> f64) -> Vec<(RGBColor, Vec<(f64, f64)>)> {
    let mut curves = Vec::new();
    let methods = super::methods();
    let families: Vec<&str> = methods
        .iter()
        .filter_map(|m| m.variant().map(|v| v.family))
        .fold(Vec::new(), |mut seen, f| {
            if !seen.contains(&f) {
                seen.push(f);
            }
            seen
        });
    for family in families {
        let members: Vec<_> = methods
            .iter()
            .filter(|m| m.variant().is_some_and(|v| v.family == family))
            .collect();
        let [r, g, b] = members[0].chart_colour();
        let same_cell = |a: &Cell, b: &Cell| {
            (a.width, a.height, a.vertex_budget, &a.view)
                == (b.width, b.height, b.vertex_budget, &b.view)
        };
        for first in cells.iter().filter(|c| c.method == members[0].name()) {
            let mut curve: Vec<(f64, f64)> = cells
                .iter()
                .filter(|c| same_cell(c, first) && members.iter().any(|m| m.name() == c.method))
                .map(|c| (c.frame_ms_median, error(c)))
                .filter(|p| p.1.is_finite())
                .collect();
            curve.sort_by(|a, b| a.0.total_cmp(&b.0));
            curves.push((RGBColor(r, g, b), curve));
        }
    }
    curves
}

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    cells: &[Cell],
    title: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let (heading, body) = root.split_vertically(40);
    heading.titled(title, ("sans-serif", 16))?;
    let max_time = cells.iter().map(|c| c.frame_ms_median).fold(1.0, f64::max) * 1.1;
    for (panel, (label, error_of)) in body.split_evenly((1, 2)).iter().zip(panels(cells)) {
        let error = |c: &Cell| error_of(&c.accuracy).unwrap_or(f64::NAN);
        let max_error = cells
            .iter()
            .map(error)
            .filter(|e| e.is_finite())
            .fold(0.05, f64::max)
            * 1.1;
        let mut chart = ChartBuilder::on(panel)
            .caption(label, ("sans-serif", 15))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((0.5f64..max_time).log_scale(), 0.0..max_error)?;
        chart
            .configure_mesh()
            .x_desc("median frame time, ms (log)")
            .y_desc("against ground truth")
            .draw()?;
        for method in super::methods() {
            let [r, g, b] = method.chart_colour();
            let colour = RGBColor(r, g, b);
            let points: Vec<(f64, f64)> = cells
                .iter()
                .filter(|c| c.method == method.name())
                .map(|c| (c.frame_ms_median, error(c)))
                .collect();
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?
                .label(method.name())
                .legend(move |(x, y)| Circle::new((x + 8, y), 4, colour.filled()));
        }
        // A family's variants (the texture method's sizes) joined within each cell: its
        // resolution curve, from the cheapest size to the dearest.
        for (colour, curve) in family_curves(cells, error) {
            chart.draw_series(LineSeries::new(curve, colour.mix(0.6).stroke_width(1)))?;
        }
        let all: Vec<(f64, f64)> = cells
            .iter()
            .map(|c| (c.frame_ms_median, error(c)))
            .filter(|p| p.1.is_finite())
            .collect();
        chart
            .draw_series(LineSeries::new(pareto(&all), BLACK.stroke_width(1)))?
            .label("Pareto frontier")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 16, y)], BLACK));
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()?;
    }
    root.present()
}
