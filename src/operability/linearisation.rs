//! The machine linearised about its mean working state: every quantity the criteria read (the
//! legs' lengths, forces and speeds, T1, F4, F5, the telescope's length and the tip's error) as
//! its value in calm water plus the gradients with respect to the vessel's six motions at O and
//! their rates and accelerations, taken through the whole per-step pipeline (the deck's rigid-body
//! transfer, the scheme's levelling or holding and tracking, the full dynamics).

use super::study::Study;
use crate::machine::Machine;
use crate::math::Trajectory;
use crate::scenario::{samples_on_decks, Sample, Scheme, ShipMotion};
use crate::sea::{deck_motion_and_rotation, VesselSample};

/// The step of the central differences, in each motion's own unit (m or rad, per second for a
/// rate, per second squared for an acceleration); halved once for Richardson's extrapolation.
const STEP: f64 = 1e-3;

/// The vessel's motion at O: surge, sway, heave (m), roll, pitch, yaw (rad).
pub const DEGREES_OF_FREEDOM: usize = 6;

/// The quantities linearised, in this order: each leg's length (m), force (N) and speed (m/s),
/// then T1 (N·m), F4 (N), F5 (N), l5 (m) and the tip's error along x, y, z of W (m).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    LegLength(usize),
    LegForce(usize),
    LegSpeed(usize),
    SlewTorque,
    LuffForce,
    TelescopeForce,
    TelescopeLength,
    TipError(usize),
}

/// The machine about its mean working state.
#[derive(Clone, Debug)]
pub struct Linearisation {
    /// The machine's legs (3 or 6).
    pub legs: usize,
    /// Each channel's value in calm water, in [`Linearisation::channels`]' order.
    pub mean: Vec<f64>,
    /// Each channel's gradient: `[degree of freedom][0 motion, 1 rate, 2 acceleration]`, in the
    /// channel's unit per m, m/s or m/s² of surge, sway and heave, and per rad, rad/s or rad/s²
    /// of roll, pitch and yaw.
    pub gradients: Vec<[[f64; 3]; DEGREES_OF_FREEDOM]>,
}

/// Every channel a sample gives, in [`Linearisation::channels`]' order.
fn channel_values(sample: &Sample) -> Vec<f64> {
    let f = sample.forces.as_ref().expect("samples on decks carry their forces");
    let mut values: Vec<f64> = f.leg_lengths.iter().chain(f.legs.iter()).chain(f.leg_rates.iter()).copied().collect();
    values.extend([f.T1, f.F4, f.F5, sample.state.gangway.l5.value]);
    values.extend(sample.tip_error.iter());
    values
}


impl Linearisation {
    /// Linearises `machine` under `study`'s scheme about calm water, with the person standing
    /// where their walk ends (where a cell's realisation has them for all but its first
    /// seconds). The gradients are central differences of the whole pipeline with steps of
    /// 10⁻³ and 5·10⁻⁴, combined by Richardson's extrapolation (error of the order of the step to
    /// the fourth power). Refused, with the reason, when calm water already holds the machine at
    /// a limit (a leg or the telescope at an end of its stroke, the person at the tip), or a step
    /// of the differences reaches one: a linearisation across a limit would mean nothing.
    pub fn new(study: &Study, machine: &Machine) -> Result<Linearisation, String> {
        if !study.sensing.is_perfect() {
            return Err("the screening linearises the compensation on the exact ship motion: a study with `[sensing]` (latency, sample-and-hold, noise) needs the time domain".to_owned());
        }
        let scenario = study.scenario(ShipMotion::Sinusoids(Default::default()));
        let scheme = Scheme::of(&scenario);
        let deck = |k: usize, order: usize, step: f64| {
            let mut motion = [Trajectory::at_rest(0.0); DEGREES_OF_FREEDOM];
            let mut numbers = motion[k].to_array();
            numbers[order] = step;
            motion[k] = Trajectory::from(numbers);
            deck_motion_and_rotation(&VesselSample { motion, elevation: 0.0 }, &study.p_base)
        };
        let calm = deck(0, 0, 0.0);
        let steps = [STEP, -STEP, 0.5 * STEP, -0.5 * STEP];
        let perturbed: Vec<_> = (0..DEGREES_OF_FREEDOM).flat_map(|k| (0..3).flat_map(move |order| steps.map(|h| (k, order, h)))).map(|(k, order, h)| deck(k, order, h)).collect();
        // The person where their walk ends, standing: at the end of the cell, or later if the
        // walk takes longer.
        let person = &study.person;
        let walk_end = person.start_time + (person.end - person.start).abs() / person.speed;
        let t = study.duration.max(walk_end);
        let (reference, others) = samples_on_decks(&scenario, machine, scheme, t, calm, &perturbed).map_err(|e| format!("the mean working state: {e}"))?;
        if let Some(limit) = reference.limits.iter().next() {
            return Err(format!("in calm water the machine is already at a limit ({}): the study cannot be linearised about it", limit.name()));
        }
        if let Some(limit) = others.iter().find_map(|s| s.limits.iter().next()) {
            return Err(format!("a motion of {STEP} (m or rad, per second for a rate, per second squared for an acceleration) from calm water reaches a limit ({}): the study cannot be linearised about it", limit.name()));
        }
        let mean = channel_values(&reference);
        let values: Vec<Vec<f64>> = others.iter().map(channel_values).collect();
        let gradients = (0..mean.len())
            .map(|q| {
                std::array::from_fn(|k| {
                    std::array::from_fn(|order| {
                        let at = |i: usize| values[(k * 3 + order) * steps.len() + i][q];
                        let wide = (at(0) - at(1)) / (2.0 * STEP);
                        let narrow = (at(2) - at(3)) / STEP;
                        (4.0 * narrow - wide) / 3.0
                    })
                })
            })
            .collect();
        Ok(Linearisation { legs: machine.kind().leg_count(), mean, gradients })
    }

    /// The channels, in the order of `mean` and `gradients`.
    pub fn channels(&self) -> Vec<Channel> {
        let legs = 0..self.legs;
        legs.clone()
            .map(Channel::LegLength)
            .chain(legs.clone().map(Channel::LegForce))
            .chain(legs.map(Channel::LegSpeed))
            .chain([Channel::SlewTorque, Channel::LuffForce, Channel::TelescopeForce, Channel::TelescopeLength])
            .chain((0..3).map(Channel::TipError))
            .collect()
    }

    /// The index of `channel` in `mean` and `gradients` (the order of [`Linearisation::channels`]).
    pub fn index(&self, channel: Channel) -> usize {
        let n = self.legs;
        match channel {
            Channel::LegLength(leg) => leg,
            Channel::LegForce(leg) => n + leg,
            Channel::LegSpeed(leg) => 2 * n + leg,
            Channel::SlewTorque => 3 * n,
            Channel::LuffForce => 3 * n + 1,
            Channel::TelescopeForce => 3 * n + 2,
            Channel::TelescopeLength => 3 * n + 3,
            Channel::TipError(axis) => 3 * n + 4 + axis,
        }
    }
}
