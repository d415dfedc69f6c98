//! Plots of a run as SVG line charts: the forces and tip errors of one case, and each force over
//! the values of a sweep.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::simulation::Scheme;
use crate::machine::PlatformKind;

/// The series a run plots: time (s), each force of `summary.json` (N or N·m), and the norm of
/// the tip error per scheme (m).
#[derive(Clone, Debug, Default)]
pub struct Series {
    pub time: Vec<f64>,
    pub forces: BTreeMap<&'static str, Vec<f64>>,
    pub tip_errors: BTreeMap<Scheme, Vec<f64>>,
}

/// At most this many points per plotted line: longer series keep each bucket's extremes.
const PLOT_POINTS: usize = 4000;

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
    /// What the plotting library reported.
    pub message: String,
}

/// One SVG line plot of `lines` against `time` (s).
pub fn plot(path: &Path, title: &str, y_label: &str, time: &[f64], lines: &[(String, &[f64])]) -> Result<(), PlotError> {
    use plotters::prelude::*;
    let error = |e: &dyn std::fmt::Display| PlotError { path: path.to_path_buf(), message: e.to_string() };
    let (t0, t1) = (time.first().copied().unwrap_or(0.0), time.last().copied().unwrap_or(1.0).max(1e-9));
    let (mut low, mut high) = (f64::INFINITY, f64::NEG_INFINITY);
    for (_, values) in lines {
        for v in values.iter() {
            (low, high) = (low.min(*v), high.max(*v));
        }
    }
    if !(low.is_finite() && high.is_finite()) {
        (low, high) = (0.0, 1.0);
    }
    let margin = ((high - low) * 0.05).max(1e-9 * high.abs().max(1.0));
    let root = SVGBackend::new(path, (900, 420)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| error(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(70)
        .build_cartesian_2d(t0..t1, (low - margin)..(high + margin))
        .map_err(|e| error(&e))?;
    chart.configure_mesh().x_desc("time (s)").y_desc(y_label).draw().map_err(|e| error(&e))?;
    for (k, (name, values)) in lines.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(decimated(time, values), colour.stroke_width(1)))
            .map_err(|e| error(&e))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], colour));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw().map_err(|e| error(&e))?;
    root.present().map_err(|e| error(&e))
}

/// The plots of one run on the platform `kind`: leg forces (three or six legs), the gangway's
/// forces and torques, and the tip error of every scheme, into `directory`.
pub fn write_run_plots(directory: &Path, kind: PlatformKind, series: &Series) -> Result<(), PlotError> {
    let pick = |names: &[&'static str]| -> Vec<(String, &[f64])> {
        names.iter().map(|n| ((*n).to_owned(), series.forces[n].as_slice())).collect()
    };
    let title = match kind {
        PlatformKind::ThreeUpuUp => "Leg forces",
        PlatformKind::Hexapod => "Leg forces of the six legs",
    };
    plot(&directory.join("leg_forces.svg"), title, "force (N)", &series.time, &pick(kind.leg_force_columns()))?;
    plot(&directory.join("gangway_forces.svg"), "Gangway forces", "force (N)", &series.time, &pick(&["F4", "F5", "F_pp"]))?;
    plot(&directory.join("gangway_torques.svg"), "Gangway torques", "torque (N·m)", &series.time, &pick(&["T1", "T2"]))?;
    let tips: Vec<(String, &[f64])> = series.tip_errors.iter().map(|(s, v)| (s.name().to_owned(), v.as_slice())).collect();
    plot(&directory.join("tip_error.svg"), "Tip error per compensation scheme", "|tip − landing point| (m)", &series.time, &tips)
}

/// One plot per actuator force over every case of a sweep (`runs`: each case's label and
/// series) on the platform `kind`, into `directory`.
pub fn write_sweep_plots(directory: &Path, kind: PlatformKind, runs: &[(String, Series)]) -> Result<(), PlotError> {
    for force in kind.leg_force_columns().iter().chain(&["T1", "T2", "F4", "F5", "F_pp"]) {
        let time = &runs[0].1.time;
        let lines: Vec<(String, &[f64])> = runs.iter().map(|(label, s)| (label.clone(), s.forces[force].as_slice())).collect();
        plot(&directory.join(format!("sweep_{force}.svg")), &format!("{force} over the sweep"), "force (N) or torque (N·m)", time, &lines)?;
    }
    Ok(())
}
