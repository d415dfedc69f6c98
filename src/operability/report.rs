//! `gangway operability`: a study's cells simulated and written into an output directory whole:
//! `operability.csv`, `summary.json`, a heat map per heading and a polar plot of workability.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rayon::prelude::*;
use serde_json::{json, Value};
use thiserror::Error;

use super::cell_cache::{cache_directory, CachedCell, CellCache};
use super::cells::{cells, evaluate, Cell, Outcome};
use super::criteria::Criterion;
use super::hashing::content_hash;
use super::scatter::ScatterPeriods;
use super::linearisation::Linearisation;
use super::spectral::SpectralModel;
use super::study::{Method, Study, StudyError};
use crate::io::{write_whole, NumberRows, StagingError};
use crate::machine::{readable_number, Machine};
use crate::scenario::{duty_actuators, line_colour, GangwayMode};

/// A study that could not be run or written; nothing is left in the output directory.
#[derive(Debug, Error)]
pub enum OperabilityError {
    #[error("writing {}: {message}", path.display())]
    Output { path: PathBuf, message: String },
    #[error(transparent)]
    Staging(#[from] StagingError),
    #[error("--threads: {0}")]
    Threads(String),
    /// The cache of finished cells (`--resume`) could not be written.
    #[error("the cache of finished cells: {0}")]
    Cache(String),
    /// The spectral screening could not linearise the machine.
    #[error("--method spectral: {0}")]
    Linearisation(String),
    /// The study file, its vessel, scatter table or machines.
    #[error(transparent)]
    Study(#[from] StudyError),
    /// Options that do not go together or cannot be used (`--threads 0`, `--resume` with the
    /// spectral screening).
    #[error("{0}")]
    Options(String),
}

/// How `gangway operability` runs a study file: its threads (all cores when `None`), whether
/// finished cells are kept and reused (`--resume`), and the method when it overrides the
/// study's (`--method`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StudyOptions {
    pub threads: Option<usize>,
    pub resume: bool,
    pub method: Option<Method>,
}

/// `gangway operability STUDY --out OUT`: the output directory checked, the study read and
/// checked, the options checked against it, then [`run_operability`]. Returns the study as run
/// (with the method it ran) and what it gave.
pub fn run_study_file(study_file: &Path, out: &Path, options: StudyOptions) -> Result<(Study, StudyRun), OperabilityError> {
    crate::io::check_output_directory(out, &[study_file.to_path_buf()])?;
    check_threads(options.threads)?;
    let mut study = Study::load(study_file)?;
    // Every input known now (the vessel, its table, the scatter table, the machines): none may
    // lie in `out`, checked before hours of cells rather than after.
    crate::io::check_output_directory(out, &study.input_files(study_file))?;
    if let Some(method) = options.method {
        study.method = method;
    }
    if options.resume && study.method == Method::Spectral {
        return Err(OperabilityError::Options(
            "--resume keeps the time domain's simulated cells: the spectral screening has none to keep (it takes seconds), so run it without --resume".to_owned(),
        ));
    }
    let run = run_operability(&study, study_file, out, options.threads, options.resume)?;
    Ok((study, run))
}

/// Where a cell's outcome came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CacheUse {
    /// Computed (no cache, or nothing kept for the cell).
    Computed,
    /// Taken from the cache.
    Taken,
    /// Computed again: the cache held a file for it that was not its valid outcome.
    Rejected,
}

/// The study's results: each cell and what it gave, and the bins skipped.
#[derive(Clone, Debug)]
pub struct StudyResult {
    pub cells: Vec<(Cell, Outcome)>,
    /// Bins of zero occurrence per heading (not simulated).
    pub skipped_zero: usize,
}

impl StudyResult {
    /// Workability of `heading_deg`: the occurrence of its operable cells over the table's.
    pub fn workability(&self, heading_deg: f64) -> f64 {
        self.cells.iter().filter(|(c, o)| c.heading_deg == heading_deg && o.operable()).fold(0.0, |sum, (c, _)| sum + c.probability)
    }
}

/// Every cell of `cells`, in parallel on the current thread pool; the results in the cells'
/// order, the same whatever the number of threads. With a `cache`, a cell finished by an
/// earlier run with the same inputs is taken from it, and each cell computed is kept in it.
/// `done` is called after each cell, with whether it came from the cache.
fn evaluate_all(study: &Study, cells: &[Cell], cache: Option<&CellCache>, done: &(dyn Fn(CacheUse) + Sync)) -> Result<Vec<Outcome>, OperabilityError> {
    let machine = Machine::new(study.parameters);
    if study.method == Method::Spectral {
        // One linearisation for every cell; each cell takes microseconds, so none is cached.
        let linearisation = Linearisation::new(study, &machine).map_err(OperabilityError::Linearisation)?;
        let model = SpectralModel::new(study, linearisation);
        return Ok(cells
            .par_iter()
            .map(|cell| {
                let outcome = model.evaluate(study, cell);
                done(CacheUse::Computed);
                outcome
            })
            .collect());
    }
    cells
        .par_iter()
        .map(|cell| {
            let mut from_cache = CacheUse::Computed;
            if let Some(cache) = cache {
                match cache.load(study, cell) {
                    CachedCell::Found(outcome) => {
                        done(CacheUse::Taken);
                        return Ok(outcome);
                    }
                    CachedCell::Absent => {}
                    CachedCell::Rejected { .. } => from_cache = CacheUse::Rejected,
                }
            }
            let outcome = evaluate(study, &machine, cell);
            if let Some(cache) = cache {
                let path = cache.path(cell);
                cache.store(cell, &outcome).map_err(|e| OperabilityError::Cache(format!("writing {}: {e}", path.display())))?;
            }
            done(from_cache);
            Ok(outcome)
        })
        .collect()
}

/// Refuses a thread count of 0 or above [`crate::io::MAX_THREADS`].
fn check_threads(threads: Option<usize>) -> Result<(), OperabilityError> {
    match threads {
        Some(0) => Err(OperabilityError::Options("--threads 0: give at least one thread".to_owned())),
        Some(n) if n > crate::io::MAX_THREADS => {
            Err(OperabilityError::Options(format!("--threads {n}: at most {} threads are taken (one per core is the fastest)", crate::io::MAX_THREADS)))
        }
        _ => Ok(()),
    }
}

/// Simulates every cell of `study` on `threads` threads (all cores when `None`), reusing and
/// filling `cache` when given.
pub fn run_study(study: &Study, threads: Option<usize>, cache: Option<&CellCache>, done: &(dyn Fn(CacheUse) + Sync)) -> Result<StudyResult, OperabilityError> {
    check_threads(threads)?;
    let (cells, skipped_zero) = cells(study);
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| OperabilityError::Threads(e.to_string()))?;
    let outcomes = pool.install(|| evaluate_all(study, &cells, cache, done))?;
    Ok(StudyResult { cells: cells.into_iter().zip(outcomes).collect(), skipped_zero })
}

fn heading_key(heading_deg: f64) -> String {
    readable_number(heading_deg)
}

fn output(path: &Path) -> impl Fn(String) -> OperabilityError + '_ {
    move |message| OperabilityError::Output { path: path.to_path_buf(), message }
}

/// `operability.csv`: one row per cell.
fn write_table(study: &Study, result: &StudyResult, path: &Path) -> Result<(), OperabilityError> {
    let mut text = String::from("heading_deg,hs,tp,probability,operable,binding");
    for (criterion, _) in &study.limits {
        text.push_str(&format!(",utilisation_{}", criterion.name()));
    }
    text.push('\n');
    let mut rows = NumberRows::new(4);
    for (cell, outcome) in &result.cells {
        let mut line = Vec::new();
        rows.write(&mut line, &[cell.heading_deg, cell.hs, cell.tp, cell.probability]).map_err(|e| output(path)(e.to_string()))?;
        let mut row = String::from_utf8(line).expect("numbers are ASCII").trim_end().to_owned();
        match outcome {
            Outcome::Evaluated { utilisations, .. } => {
                let binding = outcome.binding(study).map_or("", |c| c.name());
                row.push_str(&format!(",{},{binding}", outcome.operable()));
                for u in utilisations {
                    row.push(',');
                    row.push_str(&readable_number(*u));
                }
            }
            Outcome::NotEvaluated { .. } => {
                row.push_str(",false,not_evaluated");
                row.push_str(&",".repeat(study.limits.len()));
            }
        }
        text.push_str(&row);
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| output(path)(e.to_string()))
}

fn file_hash(path: &Path) -> Value {
    match std::fs::read(path) {
        Ok(bytes) => json!({ "file": path.display().to_string(), "fnv1a64": content_hash(&bytes) }),
        Err(e) => json!({ "file": path.display().to_string(), "error": e.to_string() }),
    }
}

/// The actuators' names and the study's slopes, for the duty's columns and keys.
fn duty_names(study: &Study) -> (&'static [&'static str], &[f64]) {
    (duty_actuators(study.parameters.platform_kind), &study.duty.slopes)
}

/// `duty_cells.csv`: each simulated cell's damage-equivalent load per actuator and slope (one
/// reference cycle per second of the sea state).
fn write_duty_cells(study: &Study, result: &StudyResult, path: &Path) -> Result<(), OperabilityError> {
    let (actuators, slopes) = duty_names(study);
    let mut text = String::from("heading_deg,hs,tp,probability");
    for name in actuators {
        for m in slopes {
            text.push_str(&format!(",del_{name}_m{}", readable_number(*m)));
        }
    }
    text.push('\n');
    for (cell, outcome) in &result.cells {
        let Outcome::Evaluated { duty: Some(duty), .. } = outcome else { continue };
        let mut values = vec![cell.heading_deg, cell.hs, cell.tp, cell.probability];
        for a in 0..actuators.len() {
            for k in 0..slopes.len() {
                values.push(duty.damage_equivalent_load(a, slopes, k));
            }
        }
        let row: Vec<String> = values.iter().map(|v| readable_number(*v)).collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| output(path)(e.to_string()))
}

/// A year of the heading's sea states: each cell's duty rates weighted by its probability (the
/// share of the year it occurs), over the cells `keep` selects. Per actuator and slope the DEL
/// for one reference cycle per second of the year, and Miner damage per year.
fn annual_duty(study: &Study, result: &StudyResult, heading: f64, keep: impl Fn(&Outcome) -> bool) -> Value {
    let (actuators, slopes) = duty_names(study);
    let year = study.hours_per_year * 3600.0;
    let mut sums = vec![vec![0.0; slopes.len()]; actuators.len()];
    let mut damage: Vec<Option<f64>> = vec![None; actuators.len()];
    let mut probability = 0.0;
    for (cell, outcome) in result.cells.iter().filter(|(c, o)| c.heading_deg == heading && keep(o)) {
        let Outcome::Evaluated { duty: Some(duty), .. } = outcome else { continue };
        probability += cell.probability;
        for (a, sum) in sums.iter_mut().enumerate() {
            for (k, s) in sum.iter_mut().enumerate() {
                *s += cell.probability * duty.range_sums[a][k];
            }
            if let Some(rate) = duty.damage_rates[a] {
                *damage[a].get_or_insert(0.0) += cell.probability * rate * year;
            }
        }
    }
    let per_actuator: serde_json::Map<String, Value> = actuators
        .iter()
        .enumerate()
        .map(|(a, name)| {
            let dels: serde_json::Map<String, Value> = slopes.iter().zip(&sums[a]).map(|(m, s)| (format!("m{}", readable_number(*m)), json!(s.powf(1.0 / m)))).collect();
            ((*name).to_owned(), json!({ "damage_equivalent_load": dels, "damage_per_year": damage[a] }))
        })
        .collect();
    json!({ "probability": probability, "actuators": per_actuator })
}

/// The duty section of `summary.json`: per heading, a year of all simulated sea states and a year
/// of the operable ones alone.
fn duty_summary(study: &Study, result: &StudyResult) -> Value {
    if study.method == Method::Spectral {
        return json!({ "not_computed": "the actuators' duty needs the time domain: run the study with --method time-domain" });
    }
    let headings: serde_json::Map<String, Value> = study
        .headings_deg
        .iter()
        .map(|&h| {
            let all = annual_duty(study, result, h, |o| matches!(o, Outcome::Evaluated { .. }));
            let operable = annual_duty(study, result, h, Outcome::operable);
            (heading_key(h), json!({ "all_sea_states": all, "operable_sea_states": operable }))
        })
        .collect();
    json!({
        "slopes": study.duty.slopes,
        "reference": "one cycle per second of the year",
        "hours_per_year": study.hours_per_year,
        "weighting": "each cell's per-second Σn·S^m (and Miner damage) weighted by its probability, the share of the year it occurs; cells not simulated are left out, and `probability` says how much of the year each sum covers",
        "annual": headings,
    })
}

/// `summary.json`: workability per heading and the best, what binds, the inputs and their hashes.
pub fn summary(study: &Study, study_file: &Path, result: &StudyResult) -> Value {
    let mut workability = serde_json::Map::new();
    let mut binding = serde_json::Map::new();
    let (mut best, mut best_heading) = (f64::NEG_INFINITY, 0.0);
    for &heading in &study.headings_deg {
        let w = result.workability(heading);
        workability.insert(heading_key(heading), json!(w));
        if w > best {
            (best, best_heading) = (w, heading);
        }
        let mut shares: BTreeMap<String, f64> = BTreeMap::new();
        let mut failing = 0.0;
        for (cell, outcome) in result.cells.iter().filter(|(c, o)| c.heading_deg == heading && !o.operable()) {
            let name = outcome.binding(study).map_or("not_evaluated", Criterion::name);
            *shares.entry(name.to_owned()).or_default() += cell.probability;
            failing += cell.probability;
        }
        let shares: serde_json::Map<String, Value> = shares.into_iter().map(|(k, v)| (k, json!(if failing > 0.0 { v / failing } else { 0.0 }))).collect();
        binding.insert(heading_key(heading), Value::Object(shares));
    }
    workability.insert("best".to_owned(), json!(best));
    let not_evaluated: Vec<Value> = result
        .cells
        .iter()
        .filter_map(|(c, o)| match o {
            Outcome::NotEvaluated { reason } => Some(json!({ "heading_deg": c.heading_deg, "hs": c.hs, "tp": c.tp, "probability": c.probability, "reason": reason })),
            _ => None,
        })
        .collect();
    let limits: serde_json::Map<String, Value> = study.limits.iter().map(|(c, l)| (c.name().to_owned(), json!({ "limit": l, "unit": c.unit() }))).collect();
    let platform = study.platform.name();
    let gangway = match study.gangway {
        GangwayMode::Track => "track",
        GangwayMode::Frozen => "frozen",
    };
    json!({
        "description": study.description,
        "method": study.method.name(),
        "duty": duty_summary(study, result),
        "workability": workability,
        "best_heading_deg": best_heading,
        "binding_share_of_non_operable": binding,
        "cells": {
            "simulated": result.cells.iter().filter(|(_, o)| matches!(o, Outcome::Evaluated { .. })).count(),
            "operable": result.cells.iter().filter(|(_, o)| o.operable()).count(),
            "not_evaluated": not_evaluated,
            "zero_occurrence_bins_skipped_per_heading": result.skipped_zero,
        },
        "inputs": {
            "study": file_hash(study_file),
            "vessel": file_hash(&study.vessel_file),
            "vessel_table": file_hash(&crate::vessel::rao_table_file(&study.vessel_file).unwrap_or_else(|| study.vessel_file.with_extension("csv"))),
            "scatter": file_hash(&study.scatter_file),
            "scatter_source": study.scatter.citation,
            "scatter_periods": match study.scatter.kind { ScatterPeriods::Peak => "tp", ScatterPeriods::ZeroCrossing => "tz, converted to tp by DNV-RP-C205's Tz/Tp(γ)" },
            "vessel_name": study.vessel.name,
            "p_base": [study.p_base.x, study.p_base.y, study.p_base.z],
            "landing": study.landing,
            "platform": platform,
            "gangway": gangway,
            "load": study.load.name(),
            "limits": limits,
            "headings_deg": study.headings_deg,
            "spectrum": study.spectrum.name(),
            "gamma": study.gamma,
            "spreading_exponent": study.spreading.exponent,
            "directions": study.spreading.directions,
            "duration": study.duration,
            "time_step": study.time_step,
            "seeds": study.seeds,
            "frequencies_per_direction": study.frequencies,
            "max_tail_energy": study.max_tail_energy,
            "sensing": study.sensing.json(study.time_step),
            "parameters": study.parameters.to_map(),
        },
    })
}

/// The colour of a utilisation: green at 0, yellow at 1, red from 2.
fn utilisation_colour(u: f64) -> plotters::style::RGBColor {
    // Blues up to the limit, oranges beyond it (a diverging scale that reads with every common
    // colour-vision deficiency), from light to dark; 2 and above at the darkest orange.
    let mix = |from: (f64, f64, f64), to: (f64, f64, f64), s: f64| {
        plotters::style::RGBColor((from.0 + (to.0 - from.0) * s) as u8, (from.1 + (to.1 - from.1) * s) as u8, (from.2 + (to.2 - from.2) * s) as u8)
    };
    if u <= 1.0 {
        mix((239.0, 243.0, 255.0), (33.0, 102.0, 172.0), u.max(0.0))
    } else {
        mix((253.0, 208.0, 162.0), (166.0, 54.0, 3.0), (u - 1.0).min(1.0))
    }
}

/// Black or white, whichever reads on `fill`.
fn text_colour(fill: plotters::style::RGBColor) -> plotters::style::RGBColor {
    let luminance = 0.299 * fill.0 as f64 + 0.587 * fill.1 as f64 + 0.114 * fill.2 as f64;
    if luminance > 140.0 {
        plotters::style::BLACK
    } else {
        plotters::style::WHITE
    }
}

/// One heat map: Hs against the table's period, each simulated cell coloured by its largest
/// utilisation and labelled with its binding criterion, thick lines between operable cells and
/// the rest.
fn write_heat_map(study: &Study, result: &StudyResult, heading: f64, path: &Path) -> Result<(), OperabilityError> {
    use plotters::prelude::*;
    let error = |e: &dyn std::fmt::Display| output(path)(e.to_string());
    let (hs, periods) = (&study.scatter.hs, &study.scatter.periods);
    // Bin edges halfway between centres, the outer ones half a gap beyond the end centres.
    let edges = |c: &[f64]| -> Vec<f64> {
        let n = c.len();
        if n == 1 {
            return vec![c[0] - 0.5, c[0] + 0.5];
        }
        let mut e = vec![c[0] - 0.5 * (c[1] - c[0])];
        e.extend(c.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        e.push(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2]));
        e
    };
    let (x_edges, y_edges) = (edges(periods), edges(hs));
    let whole = SVGBackend::new(path, (1080, 700)).into_drawing_area();
    whole.fill(&WHITE).map_err(|e| error(&e))?;
    let (root, key) = whole.split_horizontally(880);
    let period_name = if study.scatter.kind == ScatterPeriods::Peak { "Tp (s)" } else { "Tz (s)" };
    let method = if study.method == Method::Spectral { " (spectral screening)" } else { "" };
    let title = format!("Operability at heading {}° — {}, workability {:.1} %{method}", heading_key(heading), study.vessel.name, 100.0 * result.workability(heading));
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(55)
        .build_cartesian_2d(x_edges[0]..*x_edges.last().unwrap(), y_edges[0]..*y_edges.last().unwrap())
        .map_err(|e| error(&e))?;
    chart.configure_mesh().disable_mesh().x_desc(period_name).y_desc("Hs (m)").draw().map_err(|e| error(&e))?;
    // Operable or not, per bin (None for a bin not simulated).
    let mut state = vec![vec![None; periods.len()]; hs.len()];
    for (cell, outcome) in result.cells.iter().filter(|(c, _)| c.heading_deg == heading) {
        let i = hs.iter().position(|h| *h == cell.hs).expect("a cell's Hs is a bin's");
        let j = periods.iter().position(|p| *p == cell.period).expect("a cell's period is a bin's");
        state[i][j] = Some(outcome.operable());
        let (x0, x1, y0, y1) = (x_edges[j], x_edges[j + 1], y_edges[i], y_edges[i + 1]);
        let (colour, label) = match outcome {
            Outcome::Evaluated { utilisations, .. } => {
                let largest = utilisations.iter().copied().fold(0.0, f64::max);
                (utilisation_colour(largest), outcome.binding(study).map_or("", Criterion::label))
            }
            Outcome::NotEvaluated { .. } => (RGBColor(170, 170, 170), "NE"),
        };
        chart.draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], colour.filled()))).map_err(|e| error(&e))?;
        let style = ("sans-serif", 11).into_font().color(&text_colour(colour));
        chart.draw_series(std::iter::once(Text::new(label.to_owned(), (0.5 * (x0 + x1) - 0.3 * (x1 - x0), 0.5 * (y0 + y1)), style))).map_err(|e| error(&e))?;
    }
    // The operable boundary: every edge between an operable bin and one that is not.
    let operable = |i: isize, j: isize| -> bool {
        i >= 0 && j >= 0 && (i as usize) < hs.len() && (j as usize) < periods.len() && state[i as usize][j as usize] == Some(true)
    };
    let mut lines = Vec::new();
    for i in 0..hs.len() as isize {
        for j in 0..periods.len() as isize {
            if !operable(i, j) {
                continue;
            }
            let (x0, x1, y0, y1) = (x_edges[j as usize], x_edges[j as usize + 1], y_edges[i as usize], y_edges[i as usize + 1]);
            if !operable(i + 1, j) {
                lines.push([(x0, y1), (x1, y1)]);
            }
            if !operable(i - 1, j) {
                lines.push([(x0, y0), (x1, y0)]);
            }
            if !operable(i, j + 1) {
                lines.push([(x1, y0), (x1, y1)]);
            }
            if !operable(i, j - 1) {
                lines.push([(x0, y0), (x0, y1)]);
            }
        }
    }
    chart.draw_series(lines.into_iter().map(|l| PathElement::new(l.to_vec(), BLACK.stroke_width(3)))).map_err(|e| error(&e))?;
    // The key: the colour scale of the largest utilisation, the boundary, the labels.
    let text = |s: String, x: i32, y: i32| Text::new(s, (x, y), ("sans-serif", 13));
    key.draw(&text("largest utilisation".to_owned(), 10, 60)).map_err(|e| error(&e))?;
    let (top, bottom) = (90, 330);
    for k in 0..(bottom - top) {
        let u = 2.0 * (1.0 - k as f64 / (bottom - top) as f64);
        key.draw(&Rectangle::new([(14, top + k), (40, top + k + 1)], utilisation_colour(u).filled())).map_err(|e| error(&e))?;
    }
    for (u, label) in [(2.0, "2 and above"), (1.5, "1.5"), (1.0, "1: the limit"), (0.5, "0.5"), (0.0, "0")] {
        let y = top + ((1.0 - u / 2.0) * (bottom - top) as f64) as i32;
        key.draw(&PathElement::new(vec![(40, y), (46, y)], BLACK)).map_err(|e| error(&e))?;
        key.draw(&text(label.to_owned(), 50, y - 7)).map_err(|e| error(&e))?;
    }
    key.draw(&PathElement::new(vec![(14, 365), (40, 365)], BLACK.stroke_width(3))).map_err(|e| error(&e))?;
    key.draw(&text("operable boundary".to_owned(), 50, 358)).map_err(|e| error(&e))?;
    key.draw(&text("binding criterion:".to_owned(), 10, 400)).map_err(|e| error(&e))?;
    let labels = study.limits.iter().map(|(c, _)| (c.label(), c.name())).chain(std::iter::once(("NE", "not evaluated")));
    for (k, (label, name)) in labels.enumerate() {
        key.draw(&text(format!("{label}  {name}"), 14, 422 + 19 * k as i32)).map_err(|e| error(&e))?;
    }
    whole.present().map_err(|e| error(&e))
}

/// Workability (0 to 1, radius) against heading (angle from the bow towards port), a closed line
/// per entry of `series` (a machine's name and results), labelled when there are several.
fn write_polar(study: &Study, series: &[(&str, &StudyResult)], path: &Path) -> Result<(), OperabilityError> {
    use plotters::prelude::*;
    let error = |e: &dyn std::fmt::Display| output(path)(e.to_string());
    let root = SVGBackend::new(path, (640, 640)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| error(&e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("Workability against heading — {}", study.vessel.name), ("sans-serif", 20))
        .margin(20)
        .build_cartesian_2d(-1.2..1.2, -1.2..1.2)
        .map_err(|e| error(&e))?;
    for r in [0.25, 0.5, 0.75, 1.0] {
        let circle: Vec<(f64, f64)> = (0..=120).map(|k| (k as f64 / 120.0 * std::f64::consts::TAU).sin_cos()).map(|(s, c)| (r * c, r * s)).collect();
        chart.draw_series(std::iter::once(PathElement::new(circle, RGBColor(200, 200, 200)))).map_err(|e| error(&e))?;
        chart.draw_series(std::iter::once(Text::new(format!("{:.0} %", 100.0 * r), (0.02, r + 0.02), ("sans-serif", 11)))).map_err(|e| error(&e))?;
    }
    for h in &study.headings_deg {
        let (s, c) = h.to_radians().sin_cos();
        chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, 0.0), (1.1 * c, 1.1 * s)], RGBColor(220, 220, 220)))).map_err(|e| error(&e))?;
        chart.draw_series(std::iter::once(Text::new(format!("{}°", heading_key(*h)), (1.12 * c - 0.05, 1.12 * s), ("sans-serif", 12)))).map_err(|e| error(&e))?;
    }
    for (index, (name, result)) in series.iter().enumerate() {
        let colour = line_colour(index);
        let points: Vec<(f64, f64)> = study
            .headings_deg
            .iter()
            .map(|h| {
                let w = result.workability(*h);
                let (s, c) = h.to_radians().sin_cos();
                (w * c, w * s)
            })
            .collect();
        chart.draw_series(points.iter().map(|p| Circle::new(*p, 4, colour.filled()))).map_err(|e| error(&e))?;
        if points.len() > 1 {
            let mut closed = points.clone();
            closed.push(points[0]);
            chart.draw_series(std::iter::once(PathElement::new(closed, colour.stroke_width(2)))).map_err(|e| error(&e))?;
        }
        if series.len() > 1 {
            let y = 1.15 - 0.07 * index as f64;
            chart.draw_series(std::iter::once(PathElement::new(vec![(-1.18, y), (-1.08, y)], colour.stroke_width(3)))).map_err(|e| error(&e))?;
            chart.draw_series(std::iter::once(Text::new(name.to_string(), (-1.05, y + 0.02), ("sans-serif", 13)))).map_err(|e| error(&e))?;
        }
    }
    root.present().map_err(|e| error(&e))
}

/// Writes a study's results into `directory`.
pub fn write_results(study: &Study, study_file: &Path, result: &StudyResult, directory: &Path) -> Result<(), OperabilityError> {
    write_table(study, result, &directory.join("operability.csv"))?;
    if study.method == Method::TimeDomain {
        write_duty_cells(study, result, &directory.join("duty_cells.csv"))?;
    }
    let summary_path = directory.join("summary.json");
    let text = serde_json::to_string_pretty(&summary(study, study_file, result)).map_err(|e| output(&summary_path)(e.to_string()))? + "\n";
    std::fs::write(&summary_path, text).map_err(|e| output(&summary_path)(e.to_string()))?;
    for &heading in &study.headings_deg {
        write_heat_map(study, result, heading, &directory.join(format!("operability_{}.svg", heading_key(heading))))?;
    }
    write_polar(study, &[("", result)], &directory.join("workability.svg"))
}

/// What running a study gave: each machine's results (one, unnamed, for a study of one machine)
/// and how many cells were taken from the cache.
#[derive(Clone, Debug)]
pub struct StudyRun {
    pub machines: Vec<(Option<String>, StudyResult)>,
    /// Cells taken from the cache.
    pub reused: u64,
    /// Cells whose cached file was not their valid outcome ([`CachedCell::Rejected`]), computed
    /// again.
    pub rejected: u64,
}

/// `workability.csv` of a comparison: a row per heading, a column per machine, then `best`.
fn write_comparison_table(study: &Study, results: &[(&str, &StudyResult)], path: &Path) -> Result<(), OperabilityError> {
    let mut text = String::from("heading_deg");
    for (name, _) in results {
        text.push_str(&format!(",{name}"));
    }
    text.push('\n');
    for &heading in &study.headings_deg {
        let row: Vec<String> = std::iter::once(heading).chain(results.iter().map(|(_, r)| r.workability(heading))).map(readable_number).collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    let best: Vec<String> = results.iter().map(|(_, r)| readable_number(study.headings_deg.iter().map(|h| r.workability(*h)).fold(f64::NEG_INFINITY, f64::max))).collect();
    text.push_str(&format!("best,{}\n", best.join(",")));
    std::fs::write(path, text).map_err(|e| output(path)(e.to_string()))
}

/// `summary.json` of a comparison: each machine's parameter file, platform kind, workability per
/// heading and best, and where its own outputs are; then the inputs the machines share.
fn comparison_summary(study: &Study, study_file: &Path, results: &[(&str, &StudyResult)]) -> Value {
    let machines: serde_json::Map<String, Value> = study
        .machines
        .iter()
        .zip(results)
        .map(|(machine, (name, result))| {
            let variant = study.for_machine(machine);
            let own = summary(&variant, study_file, result);
            let entry = json!({
                "parameters": file_hash(&machine.file),
                "platform_kind": machine.parameters.platform_kind.to_string(),
                "platform": machine.platform.name(),
                "workability": own["workability"],
                "best_heading_deg": own["best_heading_deg"],
                "binding_share_of_non_operable": own["binding_share_of_non_operable"],
                "outputs": format!("{name}/"),
            });
            ((*name).to_owned(), entry)
        })
        .collect();
    let mut shared = summary(study, study_file, results[0].1);
    let inputs = shared["inputs"].as_object_mut().expect("the summary lists its inputs");
    // Each machine's own, not shared: under `machines`.
    inputs.remove("parameters");
    inputs.remove("platform");
    json!({
        "description": study.description,
        "method": study.method.name(),
        "machines": machines,
        "inputs": shared["inputs"],
    })
}

/// Runs `study` (read from `study_file`) and writes its results into `out`, whole or not at all:
/// for a study of one machine its outputs; for several (`[[machines]]`) each machine's in a
/// folder of its name, with `summary.json`, `workability.csv` and `workability.svg` comparing
/// them. With `resume`, finished cells are kept in `<out>.cells` beside it as they complete, and
/// a rerun takes those whose inputs are unchanged instead of simulating them again.
pub fn run_operability(study: &Study, study_file: &Path, out: &Path, threads: Option<usize>, resume: bool) -> Result<StudyRun, OperabilityError> {
    let variants = study.variants();
    let total: usize = variants.iter().map(|(_, v)| cells(v).0.len()).sum();
    // On a terminal (stderr), the cells done of all and the time left at the rate so far.
    let progress = indicatif::ProgressBar::new(total as u64);
    progress.set_style(
        indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} cells, about {eta} left")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let reused = std::sync::atomic::AtomicU64::new(0);
    let rejected = std::sync::atomic::AtomicU64::new(0);
    let mut machines = Vec::new();
    for (name, variant) in &variants {
        let cache = match resume {
            true => Some(CellCache::open(cache_directory(out), variant).map_err(|e| OperabilityError::Cache(format!("{}: {e}", cache_directory(out).display())))?),
            false => None,
        };
        let result = run_study(variant, threads, cache.as_ref(), &|from_cache| {
            match from_cache {
                CacheUse::Taken => reused.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
                CacheUse::Rejected => rejected.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
                CacheUse::Computed => 0,
            };
            progress.inc(1)
        })?;
        machines.push((name.clone(), result));
    }
    progress.finish_and_clear();
    write_operability(study, study_file, out, &machines)?;
    Ok(StudyRun { machines, reused: reused.into_inner(), rejected: rejected.into_inner() })
}

/// Writes the results of `study` (read from `study_file`) into `out`, whole or not at all:
/// `machines` holds each of [`Study::variants`]' results in their order, however they were
/// computed (here, or cell by cell elsewhere: a distributed study's cells gathered back).
pub fn write_operability(study: &Study, study_file: &Path, out: &Path, machines: &[(Option<String>, StudyResult)]) -> Result<(), OperabilityError> {
    let variants = study.variants();
    assert_eq!(machines.len(), variants.len(), "a result for each machine of the study");
    write_whole(out, &study.input_files(study_file), |staging: &Path| {
        if study.machines.is_empty() {
            return write_results(study, study_file, &machines[0].1, staging);
        }
        let mut named = Vec::new();
        for ((name, result), (_, variant)) in machines.iter().zip(&variants) {
            let name = name.as_deref().expect("a compared machine has a name");
            let folder = staging.join(name);
            std::fs::create_dir(&folder).map_err(|e| output(&folder)(e.to_string()))?;
            write_results(variant, study_file, result, &folder)?;
            named.push((name, result));
        }
        let summary_path = staging.join("summary.json");
        let text = serde_json::to_string_pretty(&comparison_summary(study, study_file, &named)).map_err(|e| output(&summary_path)(e.to_string()))? + "\n";
        std::fs::write(&summary_path, text).map_err(|e| output(&summary_path)(e.to_string()))?;
        write_comparison_table(study, &named, &staging.join("workability.csv"))?;
        write_polar(study, &named, &staging.join("workability.svg"))
    })
}
