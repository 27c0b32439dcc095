//! Frame time against error, one point per method and setting, with the Pareto frontier:
//! two panels, error over the reflected screen and over the whole floor. Drawn with plotters.

use std::path::Path;

use plotters::prelude::*;

use super::run::Cell;

const METHODS: [(&str, RGBColor); 4] = [
    ("none", RGBColor(120, 120, 120)),
    ("stencil", RGBColor(31, 119, 180)),
    ("geometric", RGBColor(214, 39, 40)),
    ("geometric-affine", RGBColor(255, 127, 14)),
];

/// Which error a panel plots.
type ErrorOf = fn(&Cell) -> f64;

/// The points no other point beats on both time and error, in order of time.
fn pareto(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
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

pub fn draw(path: &Path, cells: &[Cell], adapter: &str) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (title, body) = root.split_vertically(40);
    title.titled(
        &format!("Frame time against error, software rendering ({adapter}); one point per method, resolution, complexity, view"),
        ("sans-serif", 16),
    )?;
    let panels = body.split_evenly((1, 2));
    let metrics: [(&str, ErrorOf); 2] = [
        ("mean FLIP over the reflected screen", |c| {
            c.accuracy.flip_reflection
        }),
        ("mean FLIP over the whole floor", |c| c.accuracy.flip_floor),
    ];
    let max_time = cells.iter().map(|c| c.frame_ms_median).fold(1.0, f64::max) * 1.1;
    for (panel, (label, metric)) in panels.iter().zip(metrics) {
        let max_error = cells.iter().map(metric).fold(0.05, f64::max) * 1.1;
        let mut chart = ChartBuilder::on(panel)
            .caption(label, ("sans-serif", 15))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d((0.5f64..max_time).log_scale(), 0.0..max_error)?;
        chart
            .configure_mesh()
            .x_desc("median frame time, ms (log)")
            .y_desc("error against ground truth")
            .draw()?;
        for (method, colour) in METHODS {
            let points: Vec<(f64, f64)> = cells
                .iter()
                .filter(|c| c.method == method)
                .map(|c| (c.frame_ms_median, metric(c)))
                .collect();
            chart
                .draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?
                .label(method)
                .legend(move |(x, y)| Circle::new((x + 8, y), 4, colour.filled()));
        }
        let all: Vec<(f64, f64)> = cells
            .iter()
            .map(|c| (c.frame_ms_median, metric(c)))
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
    root.present()?;
    Ok(())
}
