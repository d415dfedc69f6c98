//! The summary of a run (`summary.json`): statistics of every force, the tip error and the
//! compensation ratio of every scheme, the saturations, the parameters used.

use std::collections::BTreeMap;

use serde_json::{json, Value};

use super::schema::Scenario;
use super::simulation::{Limit, Sample, Scheme};
use crate::duty::Duty;
use crate::machine::{Parameters, PlatformKind};

/// The forces summarised in `summary.json` for the 3UPU/UP, by output column.
pub(super) const FORCES: [&str; 14] = ["T1", "T2", "F4", "F5", "F_pp", "F1", "F2", "F3", "load_fx", "load_fy", "load_fz", "load_mx", "load_my", "load_mz"];

/// The forces summarised in `summary.json` for the hexapod: its six legs in place of three.
const HEXAPOD_FORCES: [&str; 17] = [
    "T1", "T2", "F4", "F5", "F_pp", "F_leg1", "F_leg2", "F_leg3", "F_leg4", "F_leg5", "F_leg6", "load_fx", "load_fy", "load_fz", "load_mx",
    "load_my", "load_mz",
];

/// The forces summarised in `summary.json` on the platform `kind`, by output column.
pub(super) fn forces_of(kind: PlatformKind) -> &'static [&'static str] {
    match kind {
        PlatformKind::ThreeUpuUp => &FORCES,
        PlatformKind::Hexapod => &HEXAPOD_FORCES,
    }
}

/// The lanes of [`Statistics::of_series`]: four f64, one 256-bit register.
const LANES: usize = 4;

/// 2⁻⁶⁴: the values' scale in their sum.
const SUM_SCALE: f64 = 1.0 / 18_446_744_073_709_551_616.0;

/// Minimum, maximum, mean, RMS and time of the peak (largest magnitude) of one series.
///
/// The mean and the mean square accumulate without overflow for any finite series: the sum of
/// the values times 2⁻⁶⁴ (an exact scaling, under which even 3.6 million values of f64's largest
/// magnitude sum to below 1e296), the squares scaled by the largest magnitude so far
/// (`Σx² = scale²·Σ(x/scale)²`, as LAPACK's `dnrm2` does). Neither divides per value: the
/// scale's reciprocal is kept, and changes only with the scale.
#[derive(Clone, Copy, Debug, Default)]
pub struct Statistics {
    pub count: u64,
    pub min: f64,
    pub max: f64,
    /// Σx·2⁻⁶⁴.
    scaled_sum: f64,
    /// The largest magnitude so far, its reciprocal (0 before the first non-zero value), and
    /// `Σ(x/scale)²`.
    scale: f64,
    inverse_scale: f64,
    scaled_squares: f64,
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
        self.scaled_sum += value * SUM_SCALE;
        let magnitude = value.abs();
        if magnitude > self.scale {
            self.scaled_squares = 1.0 + self.scaled_squares * (self.scale / magnitude).powi(2);
            (self.scale, self.inverse_scale) = (magnitude, 1.0 / magnitude);
        } else {
            let ratio = magnitude * self.inverse_scale;
            self.scaled_squares += ratio * ratio;
        }
        if value.abs() > self.peak.abs() || self.count == 1 {
            (self.peak, self.peak_time) = (value, t);
        }
    }

    /// The statistics of a whole series `values` at times `time` (s), in passes the compiler
    /// vectorises (four running minima, maxima, sums and magnitudes, one per lane, then joined):
    /// the minimum, maximum and peak are exactly those of [`Statistics::add`] one value after
    /// another, the mean and the RMS (squares scaled once by the series' largest magnitude) are
    /// within round-off of theirs.
    pub fn of_series(time: &[f64], values: &[f64]) -> Statistics {
        assert_eq!(time.len(), values.len(), "a time for every value");
        let Some(&first) = values.first() else { return Statistics::default() };
        let (mut min, mut max, mut sum, mut scale) = ([first; LANES], [first; LANES], [0.0; LANES], [0.0; LANES]);
        let chunks = values.chunks_exact(LANES);
        let tail = chunks.remainder();
        for chunk in chunks {
            for k in 0..LANES {
                let x = chunk[k];
                min[k] = if x < min[k] { x } else { min[k] };
                max[k] = if x > max[k] { x } else { max[k] };
                sum[k] += x * SUM_SCALE;
                scale[k] = if x.abs() > scale[k] { x.abs() } else { scale[k] };
            }
        }
        for (k, &x) in tail.iter().enumerate() {
            min[k] = min[k].min(x);
            max[k] = max[k].max(x);
            sum[k] += x * SUM_SCALE;
            scale[k] = scale[k].max(x.abs());
        }
        let min = min.into_iter().fold(first, f64::min);
        let max = max.into_iter().fold(first, f64::max);
        let scaled_sum = (sum[0] + sum[1]) + (sum[2] + sum[3]);
        let scale = scale.into_iter().fold(0.0, f64::max);
        let inverse_scale = if scale > 0.0 { 1.0 / scale } else { 0.0 };
        let mut squares = [0.0; LANES];
        let chunks = values.chunks_exact(LANES);
        let tail = chunks.remainder();
        for chunk in chunks {
            for k in 0..LANES {
                let ratio = chunk[k] * inverse_scale;
                squares[k] += ratio * ratio;
            }
        }
        for (k, x) in tail.iter().enumerate() {
            squares[k] += (x * inverse_scale) * (x * inverse_scale);
        }
        // The first value of the largest magnitude, as the one-by-one peak keeps it.
        let peak_index = values.iter().position(|x| x.abs() == scale).unwrap_or(0);
        Statistics {
            count: values.len() as u64,
            min,
            max,
            scaled_sum,
            scale,
            inverse_scale,
            scaled_squares: (squares[0] + squares[1]) + (squares[2] + squares[3]),
            peak: values[peak_index],
            peak_time: time[peak_index],
        }
    }

    pub fn mean(&self) -> f64 {
        self.scaled_sum / self.count.max(1) as f64 / SUM_SCALE
    }

    pub fn rms(&self) -> f64 {
        self.scale * (self.scaled_squares / self.count.max(1) as f64).sqrt()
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

/// The uncompensated tip error below which a compensation ratio means nothing (m): a
/// billionth of the machine's size (`r_base + h0 + h_b + l5_max`, its reach from the deck).
/// Below it the error is round-off (a landing point fixed to the ship is met to about 1e-16 m),
/// and a ratio would be a quotient of round-off.
pub fn ratio_tolerance(parameters: &Parameters) -> f64 {
    1e-9 * (parameters.r_base + parameters.h0 + parameters.gangway.h_b + parameters.l5_max)
}

/// `1 − rms(scheme) / rms(reference)`, or null with the reason when the reference's error is
/// below `tolerance` (m) and there is nothing to compensate.
fn compensation_ratio(scheme: &Statistics, reference: &Statistics, tolerance: f64) -> (Value, Option<String>) {
    if reference.rms() > tolerance {
        (json!(1.0 - scheme.rms() / reference.rms()), None)
    } else {
        let reason = format!(
            "the uncompensated tip error (rms {:e} m) is below the tolerance {tolerance:e} m (1e-9 of the machine's size): nothing to compensate",
            reference.rms()
        );
        (Value::Null, Some(reason))
    }
}

/// The compensation achieved by every scheme against no compensation ([`Scheme::None`]); a
/// ratio that is null has a `…_reason` beside it.
fn compensation_json(schemes: &BTreeMap<Scheme, SchemeRecord>, tolerance: f64) -> Value {
    // Without the comparison schemes (a summary-only run) there is no reference to compare with.
    let none = schemes.get(&Scheme::None).map(|record| record.tip_error);
    let compensation: serde_json::Map<String, Value> = schemes
        .iter()
        .map(|(scheme, record)| {
            let e = &record.tip_error;
            let axis = |k: usize| json!({ "rms": e.axes[k].rms(), "max": e.axes[k].min.abs().max(e.axes[k].max.abs()) });
            let mut entry = json!({
                "tip_error": { "x": axis(0), "y": axis(1), "z": axis(2), "norm": { "rms": e.norm.rms(), "max": e.norm.max } },
                "ratio_tolerance": tolerance,
                "saturations": record.saturations.json(),
            });
            let object = entry.as_object_mut().expect("built as an object");
            if let Some(none) = &none {
                let ratios = [("ratio", &e.norm, &none.norm), ("ratio_x", &e.axes[0], &none.axes[0]), ("ratio_y", &e.axes[1], &none.axes[1]), ("ratio_z", &e.axes[2], &none.axes[2])];
                for (name, statistics, reference) in ratios {
                    let (ratio, reason) = compensation_ratio(statistics, reference, tolerance);
                    object.insert(name.to_owned(), ratio);
                    if let Some(reason) = reason {
                        object.insert(format!("{name}_reason"), json!(reason));
                    }
                }
            }
            (scheme.name().to_owned(), entry)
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
    deck: &[Statistics; 6],
) -> Value {
    let mut summary = json!({
        "description": scenario.description,
        "scheme": main.name(),
        "load": scenario.load.name(),
        "duration": scenario.duration,
        "time_step": scenario.time_step,
        "samples": scenario.steps + 1,
        "person_mass": scenario.person.mass,
        "forces": forces.iter().map(|(name, s)| ((*name).to_owned(), s.json())).collect::<serde_json::Map<_, _>>(),
        "compensation": compensation_json(schemes, ratio_tolerance(parameters)),
        "saturations": schemes[&main].saturations.json(),
        "duty": duty.json(),
        "parameters": parameters.to_map(),
    });
    if !scenario.sensing.is_perfect() {
        summary.as_object_mut().expect("built as an object").insert("sensing".to_owned(), scenario.sensing.json(scenario.time_step));
    }
    if let Some(sea) = scenario.ship.sea() {
        let object = summary.as_object_mut().expect("built as an object");
        object.insert("sea".to_owned(), sea.summary());
        object.insert("deck_motion".to_owned(), deck_motion_json(deck));
    }
    summary
}

/// Each deck coordinate's significant value, 4·σ (crest to trough, as Hs is of the elevation),
/// and its largest magnitude, in m or rad.
fn deck_motion_json(deck: &[Statistics; 6]) -> Value {
    const NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
    let entries = NAMES.iter().zip(deck).map(|(name, s)| {
        let deviation = (s.rms() * s.rms() - s.mean() * s.mean()).max(0.0).sqrt();
        ((*name).to_owned(), json!({ "significant": 4.0 * deviation, "max": s.min.abs().max(s.max.abs()), "mean": s.mean() }))
    });
    Value::Object(entries.collect())
}
