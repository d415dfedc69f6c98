//! Each cell of a study in the time domain: the sea state's deck motion, the scheme's commands,
//! every force from the full dynamics, each criterion's largest |value| over the cell's
//! realisations, its utilisation, operable and binding.

use std::sync::Arc;

use super::criteria::{Criterion, Maxima};
use super::scatter::{peak_period, ScatterPeriods};
use super::study::Study;
use crate::duty::{duty, force_unit, ActuatorSeries};
use crate::machine::{held_coordinates, levelling_angles, Machine, PlatformKind};
use crate::scenario::{duty_actuators, run_with_forces, Limit, Scenario, Scheme, SeaMotion, ShipMotion};
use crate::sea::{Components, SeaState, Spectrum, SynthesisSettings};

/// One cell of the study: a mean heading and a bin of the scatter table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Mean wave direction (degrees, towards).
    pub heading_deg: f64,
    /// The bin's Hs (m), its period as the table gives it (s) and the Tp (s) the spectrum uses.
    pub hs: f64,
    pub period: f64,
    pub tp: f64,
    /// The bin's occurrence over the table's total.
    pub probability: f64,
}

/// What a cell gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Evaluated: every criterion's largest |value| over the realisations (in the time domain;
    /// its most probable maximum over their duration in the spectral screening), the checked
    /// ones' utilisations in the study's `limits` order, and the actuators' duty (time domain
    /// only).
    Evaluated { maxima: Maxima, utilisations: Vec<f64>, duty: Option<CellDuty> },
    /// The cell could not be simulated (a sea state outside the vessel's table, a landing point
    /// out of reach, a state that cannot be solved): counted as not operable, with the reason.
    NotEvaluated { reason: String },
}

impl Outcome {
    /// Whether every utilisation is at most 1.
    pub fn operable(&self) -> bool {
        matches!(self, Outcome::Evaluated { utilisations, .. } if utilisations.iter().all(|u| *u <= 1.0))
    }

    /// `criterion`'s utilisation, when the cell was evaluated and the study checks it.
    pub fn utilisation(&self, study: &Study, criterion: Criterion) -> Option<f64> {
        let Outcome::Evaluated { utilisations, .. } = self else { return None };
        study.limits.iter().position(|(c, _)| *c == criterion).map(|k| utilisations[k])
    }

    /// The criterion with the largest utilisation (the first of equals).
    pub fn binding(&self, study: &Study) -> Option<Criterion> {
        let Outcome::Evaluated { utilisations, .. } = self else { return None };
        let mut best: Option<(Criterion, f64)> = None;
        for ((criterion, _), u) in study.limits.iter().zip(utilisations) {
            if best.is_none_or(|(_, b)| *u > b) {
                best = Some((*criterion, *u));
            }
        }
        best.map(|(c, _)| c)
    }
}

/// The actuators' duty over a cell: per actuator (the legs, F4, F5, T1, in the order of
/// [`duty_actuators`]) and Wöhler slope, Σnᵢ·Sᵢᵐ per second of sea state (the rainflow cycles'
/// ranges to the slope, averaged over the realisations), and Miner damage per second where the
/// study gives an S–N curve.
#[derive(Clone, Debug, PartialEq)]
pub struct CellDuty {
    /// `[actuator][slope]`: Σnᵢ·Sᵢᵐ (unit^m) per second.
    pub range_sums: Vec<Vec<f64>>,
    /// Miner damage per second, per actuator (None without an S–N curve).
    pub damage_rates: Vec<Option<f64>>,
}

impl CellDuty {
    /// The damage-equivalent load of actuator `a` at slope index `k` over this sea state, for
    /// one reference cycle per second (the cell's own DEL).
    pub fn damage_equivalent_load(&self, a: usize, slopes: &[f64], k: usize) -> f64 {
        self.range_sums[a][k].powf(1.0 / slopes[k])
    }
}

/// The duty of one realisation, `time` (s) and the forces and speeds in [`duty_actuators`]'s
/// order, as per-second rates.
fn realisation_duty(study: &Study, kind: PlatformKind, time: &[f64], forces: &[Vec<f64>], speeds: &[Vec<f64>]) -> Result<CellDuty, String> {
    let names = duty_actuators(kind);
    let speed_names: Vec<&str> = kind.leg_rate_columns().iter().copied().chain(["l4_d", "l5_d", "gamma_d"]).collect();
    let actuators: Vec<ActuatorSeries> = names
        .iter()
        .zip(&speed_names)
        .zip(forces.iter().zip(speeds))
        .map(|((name, speed_name), (force, speed))| ActuatorSeries { name, unit: force_unit(name), force, speed: Some((speed_name, speed)) })
        .collect();
    let duty = duty(time, &actuators, &study.duty).map_err(|e| e.to_string())?;
    let seconds = duty.duration;
    let range_sums = duty
        .actuators
        .iter()
        .map(|a| a.damage_equivalent_loads.iter().map(|(m, del)| del.powf(*m) * duty.reference_cycles / seconds).collect())
        .collect();
    let damage_rates = duty.actuators.iter().map(|a| a.damage.map(|d| d / seconds)).collect();
    Ok(CellDuty { range_sums, damage_rates })
}

/// The study's cells with a positive occurrence, heading by heading, Hs by Hs, period by
/// period; and how many bins of zero occurrence were skipped per heading.
pub fn cells(study: &Study) -> (Vec<Cell>, usize) {
    let total = study.scatter.total();
    let mut cells = Vec::new();
    let mut zero = 0;
    for &heading_deg in &study.headings_deg {
        for (i, &hs) in study.scatter.hs.iter().enumerate() {
            for (j, &period) in study.scatter.periods.iter().enumerate() {
                let occurrence = study.scatter.occurrence[i][j];
                if occurrence == 0.0 {
                    zero += 1;
                    continue;
                }
                let tp = match study.scatter.kind {
                    ScatterPeriods::Peak => period,
                    ScatterPeriods::ZeroCrossing => peak_period(hs, period, study.gamma),
                };
                cells.push(Cell { heading_deg, hs, period, tp, probability: occurrence / total });
            }
        }
    }
    (cells, zero / study.headings_deg.len())
}

/// The scenario of one realisation of `cell` with `seed`.
fn realisation(study: &Study, cell: &Cell, seed: u64) -> Result<Scenario, String> {
    let spectrum = Spectrum::new(study.spectrum, cell.hs, cell.tp, study.gamma).map_err(|e| e.to_string())?;
    let sea = SeaState { spectrum, direction: cell.heading_deg.to_radians(), spreading: study.spreading };
    let settings = SynthesisSettings { seed, frequencies: study.frequencies, amplitudes: study.amplitudes, max_tail_energy: study.max_tail_energy };
    let components = Components::draw(&sea, &study.vessel, &settings, study.steps, study.time_step).map_err(|e| e.to_string())?;
    let motion = SeaMotion::new(study.vessel.clone(), study.vessel_file.display().to_string(), study.p_base, sea, settings, study.gamma.is_some(), components, study.steps);
    Ok(study.scenario(ShipMotion::Sea(Arc::new(motion))))
}

/// How far into its stroke `[low, high]` a length goes from mid-stroke: 1 at either end.
pub(super) fn stroke_share(length: f64, low: f64, high: f64) -> f64 {
    (length - 0.5 * (low + high)).abs() / (0.5 * (high - low))
}

/// Simulates every realisation of `cell` and takes each criterion's largest |value|.
///
/// Where the levelling (or the hexapod's hold) had to be reduced to keep the legs in their
/// strokes, `leg_stroke` is evaluated geometrically for the full levelling (or hold) the deck
/// asked for (the legs the platform would need, beyond the stroke), so that it exceeds 1; where the telescope is held at an end
/// of its stroke, `telescope_stroke` is that of the length it would need (the held length plus
/// or minus the tip's error, exact while the slew and luff still track). The forces are those
/// of the commands the machine can follow.
pub fn evaluate(study: &Study, machine: &Machine, cell: &Cell) -> Outcome {
    let p = machine.parameters();
    let mut maxima = Maxima::default();
    let kind = machine.kind();
    let mut duty_sum: Option<CellDuty> = None;
    for &seed in &study.seeds {
        let scenario = match realisation(study, cell, seed) {
            Ok(s) => s,
            Err(reason) => return Outcome::NotEvaluated { reason },
        };
        let scheme = Scheme::of(&scenario);
        let mut cell_maxima = Maxima::default();
        let actuators = duty_actuators(kind).len();
        let samples = study.steps as usize + 1;
        let mut time = Vec::with_capacity(samples);
        let mut forces = vec![Vec::with_capacity(samples); actuators];
        let mut speeds = vec![Vec::with_capacity(samples); actuators];
        let run = run_with_forces(&scenario, machine, &[scheme], |_, sample| {
            let Some(f) = &sample.forces else { return };
            time.push(sample.state.t);
            let g = &sample.state.gangway;
            let values = f.legs.iter().copied().chain([f.F4, f.F5, f.T1]);
            let rates = f.leg_rates.iter().copied().chain([f.cylinder_rate, g.l5.rate, g.gamma.rate]);
            for ((force, speed), (value, rate)) in forces.iter_mut().zip(speeds.iter_mut()).zip(values.zip(rates)) {
                force.push(value);
                speed.push(rate);
            }
            let mut stroke = f.leg_lengths.iter().map(|l| stroke_share(*l, p.leg_min, p.leg_max)).fold(0.0, f64::max);
            if sample.limits.contains(Limit::LegStroke) {
                if let Some((a, b)) = levelling_angles(&sample.state.deck.rotation_as::<f64>()) {
                    let needed = match machine.kind() {
                        PlatformKind::ThreeUpuUp => machine.geometry().poses(p, [p.h0, a, b]).lengths.to_vec(),
                        PlatformKind::Hexapod => machine.hexapod().poses(p, [0.0, 0.0, p.h0, a, b, 0.0]).lengths.to_vec(),
                    };
                    stroke = needed.iter().map(|l| stroke_share(*l, p.leg_min, p.leg_max)).fold(stroke, f64::max);
                }
            }
            // The hexapod's hold reduced into the strokes: the legs the full hold would need.
            if sample.limits.contains(Limit::HoldStroke) {
                let deck = &sample.state.deck;
                let held = held_coordinates(&deck.position_as::<f64>(), &deck.rotation_as::<f64>(), p.h0);
                let needed = machine.hexapod().poses(p, held).lengths;
                stroke = needed.iter().map(|l| stroke_share(*l, p.leg_min, p.leg_max)).fold(stroke, f64::max);
            }
            cell_maxima.add(Criterion::LegStroke, stroke);
            for (force, speed) in f.legs.iter().zip(f.leg_rates.iter()) {
                cell_maxima.add(Criterion::LegForce, *force);
                cell_maxima.add(Criterion::LegSpeed, *speed);
            }
            cell_maxima.add(Criterion::SlewTorque, f.T1);
            cell_maxima.add(Criterion::LuffForce, f.F4);
            cell_maxima.add(Criterion::TelescopeForce, f.F5);
            // With only l5 held at an end of its stroke (γ and α still tracking), the tip lies on
            // the line to the landing point: the telescope would need |tip error| more.
            let l5 = sample.state.gangway.l5.value;
            let needed = if sample.limits.contains(Limit::TelescopeLongest) {
                l5 + sample.tip_error.norm()
            } else if sample.limits.contains(Limit::TelescopeShortest) {
                l5 - sample.tip_error.norm()
            } else {
                l5
            };
            cell_maxima.add(Criterion::TelescopeStroke, stroke_share(needed, p.l5_min, p.l5_max));
            cell_maxima.add(Criterion::TipError, sample.tip_error.norm());
        });
        if let Err(e) = run {
            return Outcome::NotEvaluated { reason: format!("seed {seed}: {e}") };
        }
        maxima.merge(&cell_maxima);
        let seed_duty = match realisation_duty(study, kind, &time, &forces, &speeds) {
            Ok(d) => d,
            Err(reason) => return Outcome::NotEvaluated { reason: format!("seed {seed}: duty: {reason}") },
        };
        // The realisations' mean rates.
        let share = 1.0 / study.seeds.len() as f64;
        let sum = duty_sum.get_or_insert_with(|| CellDuty {
            range_sums: vec![vec![0.0; study.duty.slopes.len()]; actuators],
            damage_rates: seed_duty.damage_rates.iter().map(|d| d.map(|_| 0.0)).collect(),
        });
        for (total, value) in sum.range_sums.iter_mut().flatten().zip(seed_duty.range_sums.iter().flatten()) {
            *total += share * value;
        }
        for (total, value) in sum.damage_rates.iter_mut().zip(&seed_duty.damage_rates) {
            if let (Some(t), Some(v)) = (total.as_mut(), value) {
                *t += share * v;
            }
        }
    }
    let utilisations = study.limits.iter().map(|(criterion, limit)| maxima.get(*criterion) / limit).collect();
    let duty = duty_sum.expect("a study has at least one seed");
    Outcome::Evaluated { maxima, utilisations, duty: Some(duty) }
}
