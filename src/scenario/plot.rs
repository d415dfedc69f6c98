//! Plots of a run as SVG charts: the forces and tip errors of one case, and each force over the
//! values of a sweep. Quantities of different size get panels of their own over a shared time
//! axis, every line a colour of a colour-blind-safe palette, the legend beside the data.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::simulation::Scheme;
use crate::duty::force_unit;
use crate::machine::PlatformKind;

/// The series a run plots: time (s), each force of `summary.json` (N or N·m), and the norm of
/// the tip error per scheme (m).
#[derive(Clone, Debug, Default)]
pub struct Series {
    pub time: Vec<f64>,
    pub forces: BTreeMap<&'static str, Vec<f64>>,
    pub tip_errors: BTreeMap<Scheme, Vec<f64>>,
}

/// Okabe and Ito's colour-blind-safe palette without its yellow, which does not read on white:
/// blue, vermillion, bluish green, reddish purple, orange, sky blue, black.
pub const PALETTE: [(u8, u8, u8); 7] = [(0, 114, 178), (213, 94, 0), (0, 158, 115), (204, 121, 167), (230, 159, 0), (86, 180, 233), (0, 0, 0)];

/// The colour of line `k` (the palette repeats after seven).
pub fn line_colour(k: usize) -> plotters::style::RGBColor {
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    plotters::style::RGBColor(r, g, b)
}

/// At most this many points per plotted line: longer series keep each bucket's extremes.
const PLOT_POINTS: usize = 4000;

/// The smallest value a logarithmic panel draws (m): round-off-sized tip errors sit on it.
const LOG_FLOOR: f64 = 1e-16;

/// The points of one line, reduced to the minimum and maximum of each bucket when long.
fn decimated(time: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    if values.len() <= PLOT_POINTS {
        return time.iter().copied().zip(values.iter().copied()).collect();
    }
    let bucket = values.len().div_ceil(PLOT_POINTS / 2);
    let mut points = Vec::with_capacity(PLOT_POINTS + 2);
    for (times, chunk) in time.chunks(bucket).zip(values.chunks(bucket)) {
        let (low, high) = chunk.iter().enumerate().fold((0, 0), |(lo, hi), (k, v)| {
            (if *v < chunk[lo] { k } else { lo }, if *v > chunk[hi] { k } else { hi })
        });
        for k in if low <= high { [low, high] } else { [high, low] } {
            points.push((times[k], chunk[k]));
        }
    }
    points
}

/// A plot that could not be drawn or written.
#[derive(Debug, Error)]
#[error("{}: {message}", path.display())]
pub struct PlotError {
    /// The SVG file.
    pub path: PathBuf,
    /// What the plotting library reported, or what in the data cannot be drawn.
    pub message: String,
}

/// One panel of a plot: its y-axis label, its lines (name and values at the plot's times), and
/// whether its axis is logarithmic (for magnitudes spanning decades; values below 10⁻¹⁶ are
/// drawn on that floor, and the label says so).
pub struct Panel<'a> {
    pub label: String,
    pub lines: Vec<(String, &'a [f64])>,
    pub logarithmic: bool,
}

impl<'a> Panel<'a> {
    /// A linear panel of the named series of `series`, labelled with their unit.
    fn of(series: &'a Series, names: &[&'static str]) -> Panel<'a> {
        let unit = force_unit(names[0]);
        let quantity = if unit == "N" { "force" } else { "torque" };
        Panel { label: format!("{quantity} ({unit})"), lines: names.iter().map(|n| ((*n).to_owned(), series.forces[n].as_slice())).collect(), logarithmic: false }
    }
}

/// Width of the strip right of each panel that holds its legend (px).
const LEGEND_WIDTH: u32 = 170;

/// An SVG of `panels` stacked over one time axis `time` (s), titled `title`; each panel's legend
/// beside it. Refused, naming the line, when a value is not finite: nothing is drawn empty.
pub fn plot(path: &Path, title: &str, time: &[f64], panels: &[Panel]) -> Result<(), PlotError> {
    use plotters::prelude::*;
    let error = |e: &dyn std::fmt::Display| PlotError { path: path.to_path_buf(), message: e.to_string() };
    for panel in panels {
        for (name, values) in &panel.lines {
            if let Some(k) = values.iter().position(|v| !v.is_finite()) {
                return Err(error(&format!("`{name}` is not finite at t = {} s: nothing to draw", time.get(k).copied().unwrap_or(f64::NAN))));
            }
        }
    }
    let (t0, t1) = (time.first().copied().unwrap_or(0.0), time.last().copied().unwrap_or(1.0).max(1e-9));
    let height = 60 + if panels.len() == 1 { 400 } else { 260 * panels.len() as u32 };
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| error(&e))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|e| error(&e))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    let mut colour_index = 0;
    for (panel, area) in panels.iter().zip(&areas) {
        let (plot_area, legend_area) = area.split_horizontally(1000 - LEGEND_WIDTH);
        let floor = |v: f64| if panel.logarithmic { v.abs().max(LOG_FLOOR) } else { v };
        let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, values) in &panel.lines {
            for v in values.iter().map(|v| floor(*v)) {
                (low, high) = (low.min(v), high.max(v));
            }
        }
        if !(low.is_finite() && high.is_finite()) {
            (low, high) = if panel.logarithmic { (LOG_FLOOR, 1.0) } else { (0.0, 1.0) };
        }
        let colours: Vec<RGBColor> = (0..panel.lines.len()).map(|k| line_colour(colour_index + k)).collect();
        colour_index += panel.lines.len();
        let mut builder = ChartBuilder::on(&plot_area);
        builder.margin(10).x_label_area_size(36).y_label_area_size(80);
        if panel.logarithmic {
            let mut chart = builder.build_cartesian_2d(t0..t1, (low / 2.0..high * 2.0).log_scale()).map_err(|e| error(&e))?;
            chart.configure_mesh().x_desc("time (s)").y_desc(panel.label.as_str()).y_label_formatter(&|v| format!("{v:.0e}")).draw().map_err(|e| error(&e))?;
            for ((_, values), colour) in panel.lines.iter().zip(&colours) {
                let points = decimated(time, values).into_iter().map(|(t, v)| (t, floor(v)));
                chart.draw_series(LineSeries::new(points, colour.stroke_width(2))).map_err(|e| error(&e))?;
            }
        } else {
            let margin = ((high - low) * 0.05).max(1e-9 * high.abs().max(1.0));
            let mut chart = builder.build_cartesian_2d(t0..t1, (low - margin)..(high + margin)).map_err(|e| error(&e))?;
            chart.configure_mesh().x_desc("time (s)").y_desc(panel.label.as_str()).draw().map_err(|e| error(&e))?;
            for ((_, values), colour) in panel.lines.iter().zip(&colours) {
                chart.draw_series(LineSeries::new(decimated(time, values), colour.stroke_width(2))).map_err(|e| error(&e))?;
            }
        }
        for (k, ((name, _), colour)) in panel.lines.iter().zip(&colours).enumerate() {
            let y = 20 + 22 * k as i32;
            legend_area.draw(&PathElement::new(vec![(6, y), (34, y)], colour.stroke_width(3))).map_err(|e| error(&e))?;
            legend_area.draw(&Text::new(name.clone(), (40, y - 7), ("sans-serif", 14))).map_err(|e| error(&e))?;
        }
        if panel.logarithmic {
            let y = 30 + 22 * panel.lines.len() as i32;
            for (k, line) in ["values below 1e-16", "drawn at 1e-16:", "round-off"].iter().enumerate() {
                legend_area.draw(&Text::new(*line, (6, y + 16 * k as i32), ("sans-serif", 12))).map_err(|e| error(&e))?;
            }
        }
    }
    root.present().map_err(|e| error(&e))
}

/// The plots of one run on the platform `kind`, titled with `context` (the scenario and its
/// scheme): the leg forces (three or six legs), the gangway's forces (F4, F5, F_pp a panel each:
/// F4 is some hundred times the others), its torques (T1 and T2 a panel each), and the tip error
/// of every scheme on a logarithmic axis (full compensation's is round-off), into `directory`.
pub fn write_run_plots(directory: &Path, kind: PlatformKind, context: &str, series: &Series) -> Result<(), PlotError> {
    let legs = match kind {
        PlatformKind::ThreeUpuUp => "Leg forces",
        PlatformKind::Hexapod => "Leg forces of the six legs",
    };
    plot(&directory.join("leg_forces.svg"), &format!("{legs} — {context}"), &series.time, &[Panel::of(series, kind.leg_force_columns())])?;
    let forces: Vec<Panel> = ["F4", "F5", "F_pp"].iter().map(|f| Panel::of(series, &[f])).collect();
    plot(&directory.join("gangway_forces.svg"), &format!("Gangway forces — {context}"), &series.time, &forces)?;
    let torques: Vec<Panel> = ["T1", "T2"].iter().map(|f| Panel::of(series, &[f])).collect();
    plot(&directory.join("gangway_torques.svg"), &format!("Gangway torques — {context}"), &series.time, &torques)?;
    let tips = Panel {
        label: "|tip − landing point| (m)".to_owned(),
        lines: series.tip_errors.iter().map(|(s, v)| (s.name().to_owned(), v.as_slice())).collect(),
        logarithmic: true,
    };
    plot(&directory.join("tip_error.svg"), &format!("Tip error per compensation scheme — {context}"), &series.time, &[tips])
}

/// One plot per actuator force over every case of a sweep (`runs`: each case's label and
/// series) on the platform `kind`, titled with `context`, into `directory`.
pub fn write_sweep_plots(directory: &Path, kind: PlatformKind, context: &str, runs: &[(String, Series)]) -> Result<(), PlotError> {
    for force in kind.leg_force_columns().iter().chain(&["T1", "T2", "F4", "F5", "F_pp"]) {
        let time = &runs[0].1.time;
        let unit = force_unit(force);
        let quantity = if unit == "N" { "force" } else { "torque" };
        let panel = Panel { label: format!("{force}: {quantity} ({unit})"), lines: runs.iter().map(|(label, s)| (label.clone(), s.forces[force].as_slice())).collect(), logarithmic: false };
        plot(&directory.join(format!("sweep_{force}.svg")), &format!("{force} over the sweep — {context}"), time, &[panel])?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_series_that_is_not_finite_is_refused_by_name_and_draws_nothing() {
        let dir = std::env::temp_dir().join(format!("gangway-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let time = [0.0, 1.0, 2.0];
        let (good, bad) = ([1.0, 2.0, 3.0], [1.0, f64::NAN, 3.0]);
        let path = dir.join("bad.svg");
        let panel = Panel { label: "force (N)".into(), lines: vec![("F1".into(), &good[..]), ("F2".into(), &bad[..])], logarithmic: false };
        let error = plot(&path, "t", &time, &[panel]).unwrap_err();
        assert!(error.message.contains("`F2` is not finite at t = 1 s"), "{error}");
        assert!(!path.exists());
        // A logarithmic panel draws zeros on its floor.
        let zeros = [0.0, 1e-15, 0.0];
        let path = dir.join("log.svg");
        plot(&path, "t", &time, &[Panel { label: "m".into(), lines: vec![("full".into(), &zeros[..])], logarithmic: true }]).unwrap();
        assert!(std::fs::read_to_string(&path).unwrap().contains("1e-16"));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_palette_has_no_colour_too_light_to_read_on_white() {
        for (r, g, b) in PALETTE {
            let luminance = 0.299 * r as f64 + 0.587 * g as f64 + 0.114 * b as f64;
            assert!(luminance < 185.0, "({r}, {g}, {b})");
        }
    }
}
