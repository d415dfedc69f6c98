//! `gangway run`: a scenario's time series, its summary, and the compensation of every scheme,
//! written into an output directory only when the whole run succeeds.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};

use crate::scenario::Scenario;
use crate::simulation::{run, Limit, RunError, Sample, Scheme};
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
pub fn row(sample: &Sample) -> Vec<f64> {
    let s = &sample.state;
    let f = &sample.forces;
    let (h, a, b) = match s.platform {
        PlatformCommand::Commanded { h, a, b } => (h, a, b),
        PlatformCommand::Level { h } => (h, [f.platform_angles[0], 0.0, 0.0], [f.platform_angles[1], 0.0, 0.0]),
    };
    let g = &s.gangway;
    let mut values = vec![s.t, g.m_pp];
    for k in 0..6 {
        values.extend([s.deck.pose[k], s.deck.rate[k], s.deck.acceleration[k]]);
    }
    for triple in [h, a, b, g.gamma, g.alpha, g.l5, g.l_pp] {
        values.extend(triple);
    }
    values.extend([f.T1, f.T2, f.F4, f.F5, f.F_pp, f.legs[0], f.legs[1], f.legs[2], f.leg_lengths[0], f.leg_lengths[1], f.leg_lengths[2]]);
    values.extend([f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z]);
    values.extend([sample.tip_error.x, sample.tip_error.y, sample.tip_error.z]);
    values
}

/// The time series' header, matching [`row`].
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

/// Runs the scenario with `machine` and writes `timeseries.csv` and `summary.json` into
/// `directory` (which must exist and be empty, or hold only an earlier run's files).
fn write_run(scenario: &Scenario, machine: &Gangway, directory: &Path) -> Result<(), String> {
    let main = Scheme::of(scenario);
    let file = std::fs::File::create(directory.join("timeseries.csv")).map_err(|e| e.to_string())?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(out, "{}", header().join(",")).map_err(|e| e.to_string())?;
    let names = header();
    let index: BTreeMap<&str, usize> = names.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect();
    let mut forces: BTreeMap<&str, Statistics> = FORCES.iter().map(|f| (*f, Statistics::default())).collect();
    let mut saturations: BTreeMap<Limit, Spans> = BTreeMap::new();
    let mut tip_errors: BTreeMap<Scheme, TipError> = BTreeMap::new();
    let mut buffer = ryu::Buffer::new();
    let mut io_error = None;
    let record_tip = |errors: &mut TipError, sample: &Sample| {
        for k in 0..3 {
            errors.axes[k].add(sample.state.t, sample.tip_error[k]);
        }
        errors.norm.add(sample.state.t, sample.tip_error.norm());
    };
    let failure = |e: RunError| e.to_string();
    let mut main_errors = TipError::default();
    run(scenario, machine, main, |sample| {
        let values = row(sample);
        let written = values.iter().enumerate().try_for_each(|(k, v)| {
            if k > 0 {
                out.write_all(b",")?;
            }
            out.write_all(buffer.format(v + 0.0).as_bytes())
        });
        if let Err(e) = written.and_then(|()| out.write_all(b"\n")) {
            io_error.get_or_insert(e.to_string());
        }
        for (name, statistics) in forces.iter_mut() {
            statistics.add(sample.state.t, values[index[name]]);
        }
        let limits = [Limit::TelescopeShortest, Limit::TelescopeLongest, Limit::PersonAtTip, Limit::LegStroke];
        for (k, limit) in limits.iter().enumerate() {
            if sample.limits[k] {
                saturations.entry(*limit).or_default().add(sample.state.t, scenario.time_step);
            }
        }
        record_tip(&mut main_errors, sample);
    })
    .map_err(failure)?;
    if let Some(e) = io_error {
        return Err(e);
    }
    out.flush().map_err(|e| e.to_string())?;
    tip_errors.insert(main, main_errors);
    for scheme in Scheme::ALL {
        if scheme != main {
            let mut errors = TipError::default();
            run(scenario, machine, scheme, |sample| record_tip(&mut errors, sample)).map_err(failure)?;
            tip_errors.insert(scheme, errors);
        }
    }
    let none = tip_errors[&Scheme::None];
    let ratio = |scheme: &Statistics, reference: &Statistics| {
        if reference.rms() > 0.0 {
            1.0 - scheme.rms() / reference.rms()
        } else {
            0.0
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
                }),
            )
        })
        .collect();
    let saturations: Vec<Value> = saturations
        .iter()
        .flat_map(|(limit, spans)| {
            spans.0.iter().map(move |(start, end, samples)| json!({ "limit": limit.name(), "start": start, "end": end, "samples": samples }))
        })
        .collect();
    let summary = json!({
        "description": scenario.description,
        "scheme": main.name(),
        "load": scenario.load.name(),
        "duration": scenario.duration,
        "time_step": scenario.time_step,
        "samples": scenario.steps + 1,
        "forces": forces.iter().map(|(name, s)| ((*name).to_owned(), s.json())).collect::<serde_json::Map<_, _>>(),
        "compensation": compensation,
        "saturations": saturations,
        "parameters": machine.parameters().to_map(),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?;
    std::fs::write(directory.join("summary.json"), text + "\n").map_err(|e| e.to_string())
}

/// Runs `scenario` (and each value of its sweep) into `out`: everything is written into a
/// temporary directory beside `out` and moved into `out` only when every run succeeded.
pub fn run_scenario(scenario: &Scenario, out: &Path) -> Result<(), String> {
    let parent = out.parent().filter(|p| !p.as_os_str().is_empty()).map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "run".to_owned());
    let partial = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&partial);
    std::fs::create_dir_all(&partial).map_err(|e| format!("{}: {e}", partial.display()))?;
    let result = (|| -> Result<(), String> {
        match &scenario.sweep {
            None => write_run(scenario, &Gangway::new(scenario.parameters), &partial),
            Some((parameter, values)) => {
                for value in values {
                    let mut case = scenario.clone();
                    if parameter == "m_pp" {
                        case.person.mass = *value;
                    } else {
                        let text = format!("{parameter} = {value}\n");
                        let overridden = crate::Parameters::from_toml("sweep", &text).map_err(|e| e.to_string())?;
                        let mut merged = serde_json::to_value(case.parameters).map_err(|e| e.to_string())?;
                        merged[parameter.as_str()] = serde_json::to_value(overridden).map_err(|e| e.to_string())?[parameter.as_str()].clone();
                        case.parameters = serde_json::from_value(merged).map_err(|e| e.to_string())?;
                    }
                    let directory = partial.join(format!("{parameter}={value}"));
                    std::fs::create_dir_all(&directory).map_err(|e| e.to_string())?;
                    write_run(&case, &Gangway::new(case.parameters), &directory)
                        .map_err(|e| format!("sweep {parameter} = {value}: {e}"))?;
                }
                Ok(())
            }
        }
    })();
    if let Err(e) = result {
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
