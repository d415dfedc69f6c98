//! A range histogram as an SVG bar chart, cycles on a logarithmic axis.

use std::path::Path;

use super::analysis::ActuatorDuty;
use super::error::DutyError;

/// Draws `actuator`'s range histogram into `path`.
pub fn histogram(path: &Path, actuator: &ActuatorDuty) -> Result<(), DutyError> {
    use plotters::prelude::*;
    let text = |e: &dyn std::fmt::Display| DutyError::Plot { path: path.to_path_buf(), message: e.to_string() };
    let h = &actuator.histogram;
    let (left, right) = (h.edges[0], h.edges[h.edges.len() - 1]);
    // Half a cycle is the least a bin can hold; the axis spans from a quarter below it.
    let most = h.cycles.iter().copied().fold(1.0, f64::max);
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| text(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{}: rainflow ranges ({} cycles)", actuator.name, actuator.cycles), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(left..right.max(left + 1e-12), (0.25..most * 2.0).log_scale())
        .map_err(|e| text(&e))?;
    chart
        .configure_mesh()
        .x_desc(format!("range ({})", actuator.unit))
        .y_desc("cycles (half cycles count ½)")
        .draw()
        .map_err(|e| text(&e))?;
    let bars = h.edges.windows(2).zip(&h.cycles).filter(|(_, n)| **n > 0.0).map(|(edge, n)| {
        Rectangle::new([(edge[0], 0.25), (edge[1], *n)], RGBColor(0, 114, 178).mix(0.8).filled())
    });
    chart.draw_series(bars).map_err(|e| text(&e))?;
    root.present().map_err(|e| text(&e))
}
