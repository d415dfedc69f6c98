//! Each cell of a study in the time domain: the sea state's deck motion, the scheme's commands,
//! every force from the full dynamics, each criterion's largest |value| over the cell's
//! realisations, its utilisation, operable and binding.

use std::sync::Arc;

use rayon::prelude::*;

use super::criteria::{Criterion, Maxima};
use super::scatter::{peak_period, ScatterPeriods};
use super::study::Study;
use crate::duty::DutySettings;
use crate::machine::{levelling_angles, Machine, PlatformKind};
use crate::scenario::{run_with_forces, LandingFrame, Limit, Scenario, Scheme, SeaMotion, ShipMotion};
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
    /// Simulated: every criterion's largest |value| over the realisations and the checked ones'
    /// utilisations, in the study's `limits` order.
    Evaluated { maxima: Maxima, utilisations: Vec<f64> },
    /// The cell could not be simulated (a sea state outside the vessel's table, a landing point
    /// out of reach, a state that cannot be solved): counted as not operable, with the reason.
    NotEvaluated { reason: String },
}

impl Outcome {
    /// Whether every utilisation is at most 1.
    pub fn operable(&self) -> bool {
        matches!(self, Outcome::Evaluated { utilisations, .. } if utilisations.iter().all(|u| *u <= 1.0))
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
    Ok(Scenario {
        description: String::new(),
        duration: study.duration,
        time_step: study.time_step,
        steps: study.steps,
        load: study.load,
        platform: study.platform,
        gangway: study.gangway,
        ship: ShipMotion::Sea(Arc::new(motion)),
        landing_frame: LandingFrame::World,
        landing_position: study.landing,
        landing_motion: Default::default(),
        person: study.person,
        parameters: study.parameters,
        sweep: None,
        duty: DutySettings::default(),
    })
}

/// How far into its stroke `[low, high]` a length goes from mid-stroke: 1 at either end.
fn stroke_share(length: f64, low: f64, high: f64) -> f64 {
    (length - 0.5 * (low + high)).abs() / (0.5 * (high - low))
}

/// Simulates every realisation of `cell` and takes each criterion's largest |value|.
///
/// Where the levelling had to be reduced to keep the legs in their strokes, `leg_stroke` is
/// evaluated geometrically for the full levelling the deck asked for (the legs the platform
/// would need, beyond the stroke), so that it exceeds 1; where the telescope is held at an end
/// of its stroke, `telescope_stroke` is that of the length it would need (the held length plus
/// or minus the tip's error, exact while the slew and luff still track). The forces are those
/// of the commands the machine can follow.
pub fn evaluate(study: &Study, machine: &Machine, cell: &Cell) -> Outcome {
    let p = machine.parameters();
    let mut maxima = Maxima::default();
    for &seed in &study.seeds {
        let scenario = match realisation(study, cell, seed) {
            Ok(s) => s,
            Err(reason) => return Outcome::NotEvaluated { reason },
        };
        let scheme = Scheme::of(&scenario);
        let mut cell_maxima = Maxima::default();
        let run = run_with_forces(&scenario, machine, &[scheme], |_, sample| {
            let Some(f) = &sample.forces else { return };
            let mut stroke = f.leg_lengths.iter().map(|l| stroke_share(*l, p.leg_min, p.leg_max)).fold(0.0, f64::max);
            if sample.limits.contains(Limit::LegStroke) && machine.kind() == PlatformKind::ThreeUpuUp {
                if let Some((a, b)) = levelling_angles(&sample.state.deck.rotation_as::<f64>()) {
                    let needed = machine.geometry().poses(p, [p.h0, a, b]).lengths;
                    stroke = needed.iter().map(|l| stroke_share(*l, p.leg_min, p.leg_max)).fold(stroke, f64::max);
                }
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
    }
    let utilisations = study.limits.iter().map(|(criterion, limit)| maxima.get(*criterion) / limit).collect();
    Outcome::Evaluated { maxima, utilisations }
}

/// Every cell of `cells`, in parallel on the current thread pool; the results in the cells'
/// order, the same whatever the number of threads. `done` is called after each cell.
pub fn evaluate_all(study: &Study, cells: &[Cell], done: &(dyn Fn() + Sync)) -> Vec<Outcome> {
    let machine = Machine::new(study.parameters);
    cells
        .par_iter()
        .map(|cell| {
            let outcome = evaluate(study, &machine, cell);
            done();
            outcome
        })
        .collect()
}
