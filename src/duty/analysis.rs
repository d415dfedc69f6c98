//! An actuator's duty over a run: its rainflow cycles, range histogram, damage-equivalent loads
//! and Miner damage, its mechanical power and, for a hydraulic actuator, its flow.

use serde_json::{json, Map, Value};

use super::error::DutyError;
use super::fatigue::{damage_equivalent_load, miner_damage, RangeHistogram};
use super::power::{FlowStatistics, PowerStatistics};
use super::rainflow::{Cycle, Rainflow};
use super::settings::DutySettings;

/// One actuator's series over a run's times.
#[derive(Clone, Copy, Debug)]
pub struct ActuatorSeries<'a> {
    /// The force's name (`F4`) and unit (`N` or `N·m`).
    pub name: &'a str,
    pub unit: &'a str,
    pub force: &'a [f64],
    /// The actuator's speed and its name (`l4_d`, m/s or rad/s), for power and flow.
    pub speed: Option<(&'a str, &'a [f64])>,
}

/// The duty of one actuator.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorDuty {
    pub name: String,
    pub unit: String,
    pub speed: Option<String>,
    /// Cycles counted (half cycles ½) and the largest range.
    pub cycles: f64,
    pub largest_range: f64,
    pub histogram: RangeHistogram,
    /// `(m, DEL)` for each Wöhler slope.
    pub damage_equivalent_loads: Vec<(f64, f64)>,
    /// Miner's damage, where an S–N curve is given.
    pub damage: Option<f64>,
    pub power: Option<PowerStatistics>,
    pub flow: Option<FlowStatistics>,
}

/// The duty of every actuator of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Duty {
    /// Duration of the series (s) and the N_ref used.
    pub duration: f64,
    pub reference_cycles: f64,
    pub actuators: Vec<ActuatorDuty>,
}

/// The duty of `actuators` sampled at `time` (s): at least two samples at increasing times, every
/// series as long as `time` and finite, or the error says which is not.
pub fn duty(time: &[f64], actuators: &[ActuatorSeries], settings: &DutySettings) -> Result<Duty, DutyError> {
    check(time, actuators)?;
    let duration = time[time.len() - 1] - time[0];
    // One cycle per second of the series unless N_ref is given.
    let reference_cycles = settings.reference_cycles.unwrap_or(duration);
    let actuators = actuators.iter().map(|a| actuator_duty(time, a, settings, reference_cycles)).collect();
    Ok(Duty { duration, reference_cycles, actuators })
}

/// What [`duty`] needs of its series.
fn check(time: &[f64], actuators: &[ActuatorSeries]) -> Result<(), DutyError> {
    let bad = |column: &str, sample: usize, message: String| DutyError::Sample { column: column.to_owned(), sample, message };
    if time.len() < 2 {
        return Err(DutyError::TooFewSamples { file: "the series".to_owned(), samples: time.len() });
    }
    for (k, pair) in time.windows(2).enumerate() {
        if !(pair[0].is_finite() && pair[1] > pair[0] && pair[1].is_finite()) {
            return Err(bad("t", k + 1, format!("time {} s after {} s: times must be finite and increase", pair[1], pair[0])));
        }
    }
    let mut names = std::collections::BTreeSet::new();
    for a in actuators {
        if !names.insert(a.name) {
            return Err(bad(a.name, 0, "the actuator is named twice".to_owned()));
        }
        let series = std::iter::once((a.name, a.force)).chain(a.speed);
        for (column, values) in series {
            if values.len() != time.len() {
                return Err(bad(column, values.len(), format!("{} samples for {} times", values.len(), time.len())));
            }
            if let Some(k) = values.iter().position(|x| !x.is_finite()) {
                return Err(bad(column, k, format!("non-finite value {}", values[k])));
            }
            // Every range and sum of cycles is at most the span from the least to the largest
            // value: one that overflows f64 (values near ±1.8e308) has no range to count.
            let (least, largest) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(*x), hi.max(*x)));
            if !(largest - least).is_finite() {
                let (at, _) = values.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap_or((0, &0.0));
                let (least, largest) = (crate::machine::readable_number(least), crate::machine::readable_number(largest));
                return Err(bad(column, at, format!("its values span {least} to {largest}, a range beyond the largest number (about 1.8e308)")));
            }
        }
    }
    Ok(())
}

fn actuator_duty(time: &[f64], series: &ActuatorSeries, settings: &DutySettings, reference_cycles: f64) -> ActuatorDuty {
    let mut cycles: Vec<Cycle> = Vec::new();
    let mut counter = Rainflow::new();
    let mut add = |c| cycles.push(c);
    for &f in series.force {
        counter.push(f, &mut add);
    }
    counter.finish(&mut add);
    let histogram = match settings.bin_edges.get(series.name) {
        Some(edges) => RangeHistogram::with_edges(&cycles, edges.clone()),
        None => RangeHistogram::equal_bins(&cycles, settings.bins),
    };
    let damage_equivalent_loads =
        settings.slopes.iter().map(|&m| (m, damage_equivalent_load(&cycles, m, reference_cycles))).collect();
    let damage = settings.sn_curves.get(series.name).map(|curve| miner_damage(&cycles, *curve));
    let power = series.speed.map(|(_, speed)| PowerStatistics::of(time, series.force, speed));
    let flow = match (series.speed, settings.hydraulics.get(series.name)) {
        (Some((_, speed)), Some(actuator)) => Some(FlowStatistics::of(*actuator, time, speed, settings.supply_pressure)),
        _ => None,
    };
    ActuatorDuty {
        name: series.name.to_owned(),
        unit: series.unit.to_owned(),
        speed: series.speed.map(|(name, _)| name.to_owned()),
        cycles: cycles.iter().map(|c| c.count).sum(),
        largest_range: cycles.iter().map(|c| c.range).fold(0.0, f64::max),
        histogram,
        damage_equivalent_loads,
        damage,
        power,
        flow,
    }
}

/// A slope as a JSON key: `3`, `4`, `3.5`.
fn slope_key(m: f64) -> String {
    if m.fract() == 0.0 && m.abs() < 1e15 {
        format!("{}", m as i64)
    } else {
        format!("{m}")
    }
}

impl Duty {
    /// The `duty` object of `summary.json` (and `duty.json`).
    pub fn json(&self) -> Value {
        let actuators: Map<String, Value> = self.actuators.iter().map(|a| (a.name.clone(), a.json())).collect();
        json!({
            "duration": self.duration,
            "reference_cycles": self.reference_cycles,
            "actuators": actuators,
        })
    }
}

impl Duty {
    /// The first number of the duty that is NaN or infinite, named `actuator.quantity` (a
    /// power or energy can overflow though its force and speed are finite), or `None`.
    pub fn first_non_finite(&self) -> Option<String> {
        for a in &self.actuators {
            let mut numbers: Vec<(&str, f64)> = vec![("cycles", a.cycles), ("largest_range", a.largest_range), ("histogram.outside", a.histogram.outside)];
            numbers.extend(a.histogram.edges.iter().map(|e| ("histogram.edges", *e)));
            numbers.extend(a.histogram.cycles.iter().map(|c| ("histogram.cycles", *c)));
            numbers.extend(a.damage_equivalent_loads.iter().map(|(_, d)| ("damage_equivalent_load", *d)));
            numbers.extend(a.damage.map(|d| ("damage", d)));
            if let Some(p) = &a.power {
                numbers.extend([
                    ("power.peak", p.peak),
                    ("power.mean_positive", p.mean_positive),
                    ("power.mean_negative", p.mean_negative),
                    ("power.rms", p.rms),
                    ("power.energy", p.energy),
                    ("power.positive_energy", p.positive_energy),
                    ("power.negative_energy", p.negative_energy),
                ]);
            }
            if let Some(q) = &a.flow {
                numbers.extend([("hydraulic.peak_flow", q.peak), ("hydraulic.mean_flow", q.mean), ("hydraulic.volume", q.volume)]);
                numbers.extend(q.peak_supply_power.map(|x| ("hydraulic.peak_supply_power", x)));
                numbers.extend(q.mean_supply_power.map(|x| ("hydraulic.mean_supply_power", x)));
            }
            if let Some((name, _)) = numbers.iter().find(|(_, x)| !x.is_finite()) {
                return Some(format!("{}.{name}", a.name));
            }
        }
        None
    }
}

impl ActuatorDuty {
    fn json(&self) -> Value {
        let del: Map<String, Value> = self.damage_equivalent_loads.iter().map(|(m, d)| (slope_key(*m), json!(d))).collect();
        let mut out = json!({
            "unit": self.unit,
            "cycles": self.cycles,
            "largest_range": self.largest_range,
            "histogram": { "edges": self.histogram.edges, "cycles": self.histogram.cycles, "outside": self.histogram.outside },
            "damage_equivalent_load": del,
        });
        let object = out.as_object_mut().expect("built as an object");
        if let Some(d) = self.damage {
            object.insert("damage".to_owned(), json!(d));
        }
        if let (Some(speed), Some(p)) = (&self.speed, &self.power) {
            object.insert("speed".to_owned(), json!(speed));
            object.insert(
                "power".to_owned(),
                json!({
                    "peak": p.peak, "time_of_peak": p.peak_time,
                    "mean_positive": p.mean_positive, "mean_negative": p.mean_negative, "rms": p.rms,
                    "energy": p.energy, "positive_energy": p.positive_energy, "negative_energy": p.negative_energy,
                }),
            );
        }
        if let Some(q) = &self.flow {
            object.insert(
                "hydraulic".to_owned(),
                json!({
                    "peak_flow": q.peak, "time_of_peak_flow": q.peak_time, "mean_flow": q.mean, "volume": q.volume,
                    "peak_supply_power": q.peak_supply_power, "mean_supply_power": q.mean_supply_power,
                }),
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series<'a>(force: &'a [f64]) -> [ActuatorSeries<'a>; 1] {
        [ActuatorSeries { name: "F1", unit: "N", force, speed: None }]
    }

    #[test]
    fn the_librarys_duty_takes_two_increasing_finite_times_and_names_the_first_that_is_not() {
        let settings = DutySettings::default();
        assert!(duty(&[0.0, 1.0], &series(&[0.0, 1.0]), &settings).is_ok(), "two samples are a series");
        assert!(matches!(duty(&[0.0], &series(&[0.0]), &settings), Err(DutyError::TooFewSamples { samples: 1, .. })));
        for (time, sample) in [([0.0, 1.0, 1.0], 2), ([0.0, 2.0, 1.0], 2), ([f64::NAN, 1.0, 2.0], 1), ([0.0, 1.0, f64::INFINITY], 2)] {
            match duty(&time, &series(&[0.0, 1.0, 0.0]), &settings) {
                Err(DutyError::Sample { column, sample: named, .. }) => assert_eq!((column.as_str(), named), ("t", sample), "{time:?}"),
                other => panic!("{time:?}: {other:?}"),
            }
        }
    }
}
