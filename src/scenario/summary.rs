//! The summary of a run (`summary.json`): statistics of every force, the tip error and the
//! compensation ratio of every scheme, the saturations, the parameters used.

use std::collections::BTreeMap;

use serde_json::{json, Value};

use super::schema::Scenario;
use super::simulation::{Limit, Sample, Scheme};
use crate::duty::Duty;
use crate::machine::Parameters;

/// The forces summarised in `summary.json`, by output column.
pub(super) const FORCES: [&str; 14] = ["T1", "T2", "F4", "F5", "F_pp", "F1", "F2", "F3", "load_fx", "load_fy", "load_fz", "load_mx", "load_my", "load_mz"];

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
    /// Adds `value` at time `t` (s).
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

    /// The statistics as `summary.json` holds them.
    fn json(&self) -> Value {
        json!({ "min": self.min, "max": self.max, "mean": self.mean(), "rms": self.rms(), "peak": self.peak, "time_of_peak": self.peak_time })
    }
}

/// Tip error statistics of one scheme: per axis and in norm (m).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct TipError {
    axes: [Statistics; 3],
    norm: Statistics,
}

impl TipError {
    fn add(&mut self, sample: &Sample) {
        for k in 0..3 {
            self.axes[k].add(sample.state.t, sample.tip_error[k]);
        }
        self.norm.add(sample.state.t, sample.tip_error.norm());
    }
}

/// Spans of consecutive samples where a limit was applied: start and end time (s), samples.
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

/// The spans of every limit one scheme applied.
#[derive(Clone, Debug, Default)]
pub(super) struct Saturations(BTreeMap<Limit, Spans>);

impl Saturations {
    fn add(&mut self, sample: &Sample, time_step: f64) {
        for limit in sample.limits.iter() {
            self.0.entry(limit).or_default().add(sample.state.t, time_step);
        }
    }

    /// Every span of every limit: what was limited, from when to when, and in how many samples.
    fn json(&self) -> Value {
        Value::Array(
            self.0
                .iter()
                .flat_map(|(limit, spans)| {
                    spans.0.iter().map(move |(start, end, samples)| json!({ "limit": limit.name(), "start": start, "end": end, "samples": samples }))
                })
                .collect(),
        )
    }
}

/// What one scheme's run leaves for the summary and the plots: its tip error statistics, its
/// saturations, and the norm of its tip error at every sample (m).
#[derive(Clone, Debug, Default)]
pub(super) struct SchemeRecord {
    pub tip_error: TipError,
    pub saturations: Saturations,
    pub tip_norms: Vec<f64>,
}

impl SchemeRecord {
    /// Room for `samples` samples.
    pub fn with_capacity(samples: usize) -> SchemeRecord {
        SchemeRecord { tip_norms: Vec::with_capacity(samples), ..SchemeRecord::default() }
    }

    /// Records one sample of a run with time step `time_step` (s).
    pub fn add(&mut self, sample: &Sample, time_step: f64) {
        self.saturations.add(sample, time_step);
        self.tip_error.add(sample);
        self.tip_norms.push(sample.tip_error.norm());
    }
}

/// `1 − rms(scheme) / rms(reference)`; without any error to compensate the ratio is undefined:
/// null in the summary.
fn compensation_ratio(scheme: &Statistics, reference: &Statistics) -> Value {
    if reference.rms() > 0.0 {
        json!(1.0 - scheme.rms() / reference.rms())
    } else {
        Value::Null
    }
}

/// The compensation achieved by every scheme against no compensation ([`Scheme::None`]).
fn compensation_json(schemes: &BTreeMap<Scheme, SchemeRecord>) -> Value {
    let none = schemes[&Scheme::None].tip_error;
    let compensation: serde_json::Map<String, Value> = schemes
        .iter()
        .map(|(scheme, record)| {
            let e = &record.tip_error;
            let axis = |k: usize| json!({ "rms": e.axes[k].rms(), "max": e.axes[k].min.abs().max(e.axes[k].max.abs()) });
            (
                scheme.name().to_owned(),
                json!({
                    "tip_error": { "x": axis(0), "y": axis(1), "z": axis(2), "norm": { "rms": e.norm.rms(), "max": e.norm.max } },
                    "ratio": compensation_ratio(&e.norm, &none.norm),
                    "ratio_x": compensation_ratio(&e.axes[0], &none.axes[0]),
                    "ratio_y": compensation_ratio(&e.axes[1], &none.axes[1]),
                    "ratio_z": compensation_ratio(&e.axes[2], &none.axes[2]),
                    "saturations": record.saturations.json(),
                }),
            )
        })
        .collect();
    Value::Object(compensation)
}

/// `summary.json` of a run of `scenario` with `parameters`: the statistics of every force of its
/// own scheme `main`, every scheme's record, and the actuators' duty under `main`.
pub(super) fn summary_json(
    scenario: &Scenario,
    parameters: &Parameters,
    main: Scheme,
    forces: &BTreeMap<&'static str, Statistics>,
    schemes: &BTreeMap<Scheme, SchemeRecord>,
    duty: &Duty,
) -> Value {
    json!({
        "description": scenario.description,
        "scheme": main.name(),
        "load": scenario.load.name(),
        "duration": scenario.duration,
        "time_step": scenario.time_step,
        "samples": scenario.steps + 1,
        "person_mass": scenario.person.mass,
        "forces": forces.iter().map(|(name, s)| ((*name).to_owned(), s.json())).collect::<serde_json::Map<_, _>>(),
        "compensation": compensation_json(schemes),
        "saturations": schemes[&main].saturations.json(),
        "duty": duty.json(),
        "parameters": parameters.to_map(),
    })
}
