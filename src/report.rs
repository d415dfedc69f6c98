//! `gangway run`: a scenario's time series, its summary, and the compensation of every scheme,
//! written into an output directory only when the whole run succeeds.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::number_rows::NumberRows;
use crate::scenario::Scenario;
use crate::simulation::{run, run_schemes, Limit, RunError, Sample, Scheme};
use crate::solver::{Gangway, PlatformCommand};
use crate::state_table::{input_columns, OUTPUT_COLUMNS};

/// The forces summarised in `summary.json`, by output column.
const FORCES: [&str; 14] = ["T1", "T2", "F4", "F5", "F_pp", "F1", "F2", "F3", "load_fx", "load_fy", "load_fz", "load_mx", "load_my", "load_mz"];

/// Minimum, maximum, mean, RMS and time of the peak (largest magnitude) of one series.
#[derive(Clone, Copy, Debug, Default)]
pub struct Statistics {
    pub count: u64,
    pub min: f64,
    pub max: f64,
    sum: f64,
    sum_of_squares: f64,
    pub peak: f64,
    pub peak_time: f64,
}

impl Statistics {
    pub fn add(&mut self, t: f64, value: f64) {
        if self.count == 0 {
            (self.min, self.max) = (value, value);
        }
        self.count += 1;
        self.min = self.min.min(value);
        self.max = self.max.max(value);
        self.sum += value;
        self.sum_of_squares += value * value;
        if value.abs() > self.peak.abs() || self.count == 1 {
            (self.peak, self.peak_time) = (value, t);
        }
    }

    pub fn mean(&self) -> f64 {
        self.sum / self.count.max(1) as f64
    }

    pub fn rms(&self) -> f64 {
        (self.sum_of_squares / self.count.max(1) as f64).sqrt()
    }

    fn json(&self) -> Value {
        json!({ "min": self.min, "max": self.max, "mean": self.mean(), "rms": self.rms(), "peak": self.peak, "time_of_peak": self.peak_time })
    }
}

/// Every value of a sample in the order of the time series' columns.
fn fill_row(sample: &Sample, f: &crate::solver::Forces, values: &mut Vec<f64>) {
    values.clear();
    let s = &sample.state;
    let (h, a, b) = match s.platform {
        PlatformCommand::Commanded { h, a, b } => (h, a, b),
        PlatformCommand::Level { h } => (h, [f.platform_angles[0], 0.0, 0.0], [f.platform_angles[1], 0.0, 0.0]),
    };
    let g = &s.gangway;
    values.extend([s.t, g.m_pp]);
    for k in 0..6 {
        values.extend([s.deck.pose[k], s.deck.rate[k], s.deck.acceleration[k]]);
    }
    for triple in [h, a, b, g.gamma, g.alpha, g.l5, g.l_pp] {
        values.extend(triple);
    }
    values.extend([f.T1, f.T2, f.F4, f.F5, f.F_pp, f.legs[0], f.legs[1], f.legs[2], f.leg_lengths[0], f.leg_lengths[1], f.leg_lengths[2]]);
    values.extend([f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z]);
    values.extend([sample.tip_error.x, sample.tip_error.y, sample.tip_error.z]);
}

/// The time series' header, matching [`fill_row`].
pub fn header() -> Vec<String> {
    let mut names = input_columns();
    names.extend(OUTPUT_COLUMNS.iter().skip(1).map(|s| (*s).to_owned()));
    names.extend(["tip_error_x", "tip_error_y", "tip_error_z"].map(str::to_owned));
    names
}

/// Tip error statistics of one scheme: per axis and in norm.
#[derive(Clone, Copy, Debug, Default)]
struct TipError {
    axes: [Statistics; 3],
    norm: Statistics,
}

/// Spans of consecutive samples where a limit was applied.
#[derive(Clone, Debug, Default)]
struct Spans(Vec<(f64, f64, u64)>);

impl Spans {
    fn add(&mut self, t: f64, time_step: f64) {
        match self.0.last_mut() {
            Some((_, end, count)) if (t - *end - time_step).abs() < 0.5 * time_step => {
                *end = t;
                *count += 1;
            }
            _ => self.0.push((t, t, 1)),
        }
    }
}

/// The series a run plots: time, each force of [`FORCES`], and the tip error norm per scheme.
#[derive(Clone, Debug, Default)]
pub struct Series {
    pub time: Vec<f64>,
    pub forces: BTreeMap<&'static str, Vec<f64>>,
    pub tip_errors: BTreeMap<Scheme, Vec<f64>>,
}

/// Runs the scenario with `machine` and writes `timeseries.csv`, `summary.json` and the plots
/// into `directory`; returns the series for overlays.
fn write_run(scenario: &Scenario, machine: &Gangway, directory: &Path, progress: &Progress) -> Result<Series, String> {
    let main = Scheme::of(scenario);
    let file = std::fs::File::create(directory.join("timeseries.csv")).map_err(|e| e.to_string())?;
    let mut out = std::io::BufWriter::with_capacity(1 << 16, file);
    writeln!(out, "{}", header().join(",")).map_err(|e| e.to_string())?;
    let names = header();
    let index: BTreeMap<&str, usize> = names.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect();
    let mut forces: BTreeMap<&str, Statistics> = FORCES.iter().map(|f| (*f, Statistics::default())).collect();
    let mut saturations: BTreeMap<Limit, Spans> = BTreeMap::new();
    let mut tip_errors: BTreeMap<Scheme, TipError> = BTreeMap::new();
    let mut series = Series::default();
    let mut rows = NumberRows::new(names.len());
    let mut io_error = None;
    let record_tip = |errors: &mut TipError, sample: &Sample| {
        for k in 0..3 {
            errors.axes[k].add(sample.state.t, sample.tip_error[k]);
        }
        errors.norm.add(sample.state.t, sample.tip_error.norm());
    };
    let failure = |e: RunError| e.to_string();
    let mut main_errors = TipError::default();
    let mut main_tip = Vec::new();
    // The comparison schemes need only the tip: they run on a second thread beside the main run.
    let (main_result, others) = std::thread::scope(|scope| {
        let others = scope.spawn(|| -> Result<Vec<(Scheme, TipError, Vec<f64>, BTreeMap<Limit, Spans>)>, String> {
            let schemes: Vec<Scheme> = Scheme::ALL.into_iter().filter(|s| *s != main).collect();
            let mut results: Vec<(Scheme, TipError, Vec<f64>, BTreeMap<Limit, Spans>)> = schemes
                .iter()
                .map(|s| (*s, TipError::default(), Vec::with_capacity(scenario.steps as usize + 1), BTreeMap::new()))
                .collect();
            run_schemes(scenario, machine, &schemes, false, |index, sample| {
                let (_, errors, tip, limits) = &mut results[index];
                record_tip(errors, sample);
                record_limits(limits, sample, scenario.time_step);
                tip.push(sample.tip_error.norm());
                progress.tick();
            })
            .map_err(|e| format!("comparison schemes: {}", failure(e)))?;
            Ok(results)
        });
        let columns: Vec<usize> = forces.keys().map(|name| index[name]).collect();
        let mut values = Vec::with_capacity(64);
        let mut force_series: Vec<Vec<f64>> = vec![Vec::with_capacity(scenario.steps as usize + 1); columns.len()];
        let main_result = run(scenario, machine, main, true, |sample| {
            let Some(f) = &sample.forces else { return };
            fill_row(sample, f, &mut values);
            if let Err(e) = rows.write(&mut out, &values) {
                io_error.get_or_insert(e.to_string());
            }
            series.time.push(sample.state.t);
            for ((statistics, column), line) in forces.values_mut().zip(&columns).zip(force_series.iter_mut()) {
                statistics.add(sample.state.t, values[*column]);
                line.push(values[*column]);
            }
            record_limits(&mut saturations, sample, scenario.time_step);
            record_tip(&mut main_errors, sample);
            main_tip.push(sample.tip_error.norm());
            progress.tick();
        });
        series.forces = forces.keys().copied().zip(force_series).collect();
        (main_result, others.join())
    });
    main_result.map_err(failure)?;
    if let Some(e) = io_error {
        return Err(e);
    }
    out.flush().map_err(|e| e.to_string())?;
    tip_errors.insert(main, main_errors);
    series.tip_errors.insert(main, main_tip);
    let mut scheme_saturations: BTreeMap<Scheme, BTreeMap<Limit, Spans>> = BTreeMap::new();
    for (scheme, errors, tip, limits) in others.map_err(|_| "a comparison run panicked".to_owned())?? {
        tip_errors.insert(scheme, errors);
        series.tip_errors.insert(scheme, tip);
        scheme_saturations.insert(scheme, limits);
    }
    scheme_saturations.insert(main, saturations.clone());
    let none = tip_errors[&Scheme::None];
    // Without any error to compensate the ratio is undefined: null in the summary.
    let ratio = |scheme: &Statistics, reference: &Statistics| {
        if reference.rms() > 0.0 {
            json!(1.0 - scheme.rms() / reference.rms())
        } else {
            Value::Null
        }
    };
    let compensation: serde_json::Map<String, Value> = tip_errors
        .iter()
        .map(|(scheme, e)| {
            let axis = |k: usize| json!({ "rms": e.axes[k].rms(), "max": e.axes[k].min.abs().max(e.axes[k].max.abs()) });
            (
                scheme.name().to_owned(),
                json!({
                    "tip_error": { "x": axis(0), "y": axis(1), "z": axis(2), "norm": { "rms": e.norm.rms(), "max": e.norm.max } },
                    "ratio": ratio(&e.norm, &none.norm),
                    "ratio_x": ratio(&e.axes[0], &none.axes[0]),
                    "ratio_y": ratio(&e.axes[1], &none.axes[1]),
                    "ratio_z": ratio(&e.axes[2], &none.axes[2]),
                    "saturations": spans_json(&scheme_saturations[scheme]),
                }),
            )
        })
        .collect();
    let saturations = spans_json(&saturations);
    let summary = json!({
        "description": scenario.description,
        "scheme": main.name(),
        "load": scenario.load.name(),
        "duration": scenario.duration,
        "time_step": scenario.time_step,
        "samples": scenario.steps + 1,
        "person_mass": scenario.person.mass,
        "forces": forces.iter().map(|(name, s)| ((*name).to_owned(), s.json())).collect::<serde_json::Map<_, _>>(),
        "compensation": compensation,
        "saturations": saturations,
        "parameters": machine.parameters().to_map(),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(directory.join("summary.json"), text + "\n").map_err(|e| e.to_string())?;
    let pick = |names: &[&'static str]| -> Vec<(String, &[f64])> {
        names.iter().map(|n| ((*n).to_owned(), series.forces[n].as_slice())).collect()
    };
    plot(&directory.join("leg_forces.svg"), "Leg forces", "force (N)", &series.time, &pick(&["F1", "F2", "F3"]))?;
    plot(&directory.join("gangway_forces.svg"), "Gangway forces", "force (N)", &series.time, &pick(&["F4", "F5", "F_pp"]))?;
    plot(&directory.join("gangway_torques.svg"), "Gangway torques", "torque (N·m)", &series.time, &pick(&["T1", "T2"]))?;
    let tips: Vec<(String, &[f64])> = series.tip_errors.iter().map(|(s, v)| (s.name().to_owned(), v.as_slice())).collect();
    plot(&directory.join("tip_error.svg"), "Tip error per compensation scheme", "|tip − landing point| (m)", &series.time, &tips)?;
    Ok(series)
}

fn record_limits(spans: &mut BTreeMap<Limit, Spans>, sample: &Sample, time_step: f64) {
    for (k, limit) in Limit::ALL.iter().enumerate() {
        if sample.limits[k] {
            spans.entry(*limit).or_default().add(sample.state.t, time_step);
        }
    }
}

/// Every span of every limit: what was limited, from when to when, and in how many samples.
fn spans_json(spans: &BTreeMap<Limit, Spans>) -> Value {
    Value::Array(
        spans
            .iter()
            .flat_map(|(limit, spans)| {
                spans.0.iter().map(move |(start, end, samples)| json!({ "limit": limit.name(), "start": start, "end": end, "samples": samples }))
            })
            .collect(),
    )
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

/// One SVG line plot of `lines` against `time` (s).
pub fn plot(path: &Path, title: &str, y_label: &str, time: &[f64], lines: &[(String, &[f64])]) -> Result<(), String> {
    use plotters::prelude::*;
    let error = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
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

/// A progress bar on stderr, shown only once a run has taken a second and only on a terminal.
pub struct Progress {
    bar: indicatif::ProgressBar,
    started: std::time::Instant,
    shown: std::sync::atomic::AtomicBool,
    ticks: std::sync::atomic::AtomicU64,
}

impl Progress {
    /// A bar for `total` samples.
    pub fn new(total: u64) -> Progress {
        let bar = indicatif::ProgressBar::with_draw_target(Some(total), indicatif::ProgressDrawTarget::hidden());
        bar.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {percent:>3}% {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Progress { bar, started: std::time::Instant::now(), shown: false.into(), ticks: 0.into() }
    }

    fn tick(&self) {
        use std::sync::atomic::Ordering;
        let ticks = self.ticks.fetch_add(1, Ordering::Relaxed) + 1;
        if ticks % 4096 == 0 {
            if !self.shown.load(Ordering::Relaxed) && self.started.elapsed().as_secs_f64() > 1.0 {
                self.shown.store(true, Ordering::Relaxed);
                self.bar.set_draw_target(indicatif::ProgressDrawTarget::stderr());
            }
            self.bar.set_position(ticks);
        }
    }

    fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

/// Runs `scenario` (and each value of its sweep) into `out`: everything is written into a
/// temporary directory beside `out` and moved into `out` only when every run succeeded. Sweep
/// cases run in parallel when `parallel`; each case's files are the same either way.
pub fn run_scenario(scenario: &Scenario, out: &Path, parallel: bool) -> Result<(), String> {
    use rayon::prelude::*;
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run".to_owned());
    let cases: Vec<(Option<String>, Scenario)> = match &scenario.sweep {
        None => vec![(None, scenario.clone())],
        Some((parameter, values)) => values
            .iter()
            .map(|value| scenario.with_value(parameter, *value).map(|case| (Some(format!("{parameter}={value}")), case)))
            .collect::<Result<_, _>>()?,
    };
    let partial = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&partial);
    std::fs::create_dir_all(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let samples_per_case = 5 * (scenario.steps + 1);
    let progress = Progress::new(samples_per_case * cases.len() as u64);
    let one = |(label, case): &(Option<String>, Scenario)| -> Result<(String, Series), String> {
        let directory = match label {
            Some(label) => partial.join(label),
            None => partial.clone(),
        };
        std::fs::create_dir_all(&directory).map_err(|e| e.to_string())?;
        let series = write_run(case, &Gangway::new(case.parameters), &directory, &progress)
            .map_err(|e| match label {
                Some(label) => format!("sweep {label}: {e}"),
                None => e,
            })?;
        Ok((label.clone().unwrap_or_default(), series))
    };
    let results: Vec<Result<(String, Series), String>> =
        if parallel { cases.par_iter().map(one).collect() } else { cases.iter().map(one).collect() };
    progress.finish();
    let outcome = results.into_iter().collect::<Result<Vec<_>, String>>().and_then(|runs| {
        if scenario.sweep.is_some() {
            for force in ["F1", "F2", "F3", "T1", "T2", "F4", "F5", "F_pp"] {
                let time = &runs[0].1.time;
                let lines: Vec<(String, &[f64])> = runs.iter().map(|(label, s)| (label.clone(), s.forces[force].as_slice())).collect();
                plot(&partial.join(format!("sweep_{force}.svg")), &format!("{force} over the sweep"), "force (N) or torque (N·m)", time, &lines)?;
            }
        }
        Ok(())
    });
    if let Err(e) = outcome {
        let _ = std::fs::remove_dir_all(&partial);
        return Err(e);
    }
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for entry in std::fs::read_dir(&partial).map_err(|e| e.to_string())?.flatten() {
        let target = out.join(entry.file_name());
        if target.is_dir() {
            std::fs::remove_dir_all(&target).map_err(|e| e.to_string())?;
        }
        std::fs::rename(entry.path(), &target).map_err(|e| format!("{}: {e}", target.display()))?;
    }
    std::fs::remove_dir_all(&partial).map_err(|e| e.to_string())
}
