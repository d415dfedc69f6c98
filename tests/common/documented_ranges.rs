//! proptest strategies over the ranges docs/model.md and the README's guarantees give a state:
//! a deck at sea (S's position within ±2 m, its attitude within ±0.2 rad, rates up to 1.5 m/s and
//! 0.3 rad/s, accelerations up to 3 m/s² and 0.5 rad/s²), a top platform near its pose at rest
//! (levelled, commanded or held), the gangway's joints within their ranges (γ a full turn,
//! α within ±0.4 rad, l5 within [`l5_min`, `l5_max`], l_pp within [0, l5]) and a person of up to
//! 200 kg; and smooth motions of the whole machine whose values, rates and accelerations stay
//! within the same ranges. Values in SI units, angles in rad.
#![allow(dead_code)]

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use gangway::machine::PlatformKind;
use gangway::{DeckMotion, GangwayState, LoadModel, Parameters, PlatformCommand, Trajectory};
use proptest::array::uniform3;
use proptest::prelude::*;

use crate::machine_trajectory::{MachineTrajectory, Sinusoid, TopMotion};

/// A deck S at sea: its position within ±`translation` (m) and its attitude within
/// ±`attitude` (rad), rates up to 1.5 m/s and 0.3 rad/s, accelerations up to 3 m/s² and 0.5 rad/s².
pub fn deck(translation: f64, attitude: f64) -> impl Strategy<Value = DeckMotion> {
    (
        uniform3(-translation..=translation),
        uniform3(-attitude..=attitude),
        uniform3(-1.5..=1.5),
        uniform3(-0.3..=0.3),
        uniform3(-3.0..=3.0),
        uniform3(-0.5..=0.5),
    )
        .prop_map(|(position, angles, velocity, angle_rates, acceleration, angle_accelerations)| {
            let join = |a: [f64; 3], b: [f64; 3]| [a[0], a[1], a[2], b[0], b[1], b[2]];
            DeckMotion {
                pose: join(position, angles),
                rate: join(velocity, angle_rates),
                acceleration: join(acceleration, angle_accelerations),
            }
        })
}

/// A coordinate's value within `value`, its rate within ±`rate` and its acceleration within
/// ±`acceleration` (its unit, per s and per s²).
pub fn coordinate(value: RangeInclusive<f64>, rate: f64, acceleration: f64) -> impl Strategy<Value = Trajectory> {
    (value, -rate..=rate, -acceleration..=acceleration).prop_map(|(x, v, a)| Trajectory::new(x, v, a))
}

/// The gangway's joints within their ranges and the person on it with a mass of up to 200 kg.
pub fn gangway(p: &Parameters) -> impl Strategy<Value = GangwayState> {
    (
        coordinate(-PI..=PI, 0.3, 0.6),
        coordinate(-0.4..=0.4, 0.2, 0.4),
        coordinate(p.l5_min..=p.l5_max, 0.2, 0.3),
        (0.0..=1.0, -1.5..=1.5, -1.0..=1.0),
        0.0..=200.0,
    )
        .prop_map(|(gamma, alpha, l5, (place, walk, walk_acceleration), m_pp)| GangwayState {
            gamma,
            alpha,
            l5,
            // The person somewhere on the gangway, from the pitch axis (0) to the tip (l5),
            // walking at up to 1.5 m/s.
            l_pp: Trajectory::new(place * l5.value, walk, walk_acceleration),
            m_pp,
        })
}

pub fn load_model() -> impl Strategy<Value = LoadModel> {
    prop_oneof![Just(LoadModel::Full), Just(LoadModel::EquivalentCog), Just(LoadModel::Static)]
}

/// The platform's height h within `heights` (m), moving up to 0.1 m/s and 0.5 m/s².
fn height(heights: RangeInclusive<f64>) -> impl Strategy<Value = Trajectory> {
    coordinate(heights, 0.1, 0.5)
}

/// Heights near `h0` (m): the legs well within their strokes.
pub const NEAR_REST: RangeInclusive<f64> = 0.62..=0.68;

/// Heights across the 3UPU/UP's default strokes [0.55, 0.8] m and a little beyond (m), so that
/// both ends are reached: its legs are about as long as h.
pub const ACROSS_THE_3UPU_UP_STROKES: RangeInclusive<f64> = 0.5..=0.8;

/// Heights across the hexapod's default strokes and a little beyond (m): its legs, 0.725 m long
/// at h0 = 0.65 m, are 0.55 m long at h ≈ 0.45 m and 0.8 m at h ≈ 0.73 m.
pub const ACROSS_THE_HEXAPOD_STROKES: RangeInclusive<f64> = 0.42..=0.76;

/// A platform angle a, b or c near zero (rad), moving up to 0.3 rad/s and 1 rad/s².
fn angle() -> impl Strategy<Value = Trajectory> {
    coordinate(-0.1..=0.1, 0.3, 1.0)
}

/// A deck at sea and the 3UPU/UP on it, levelled or commanded, at heights within `heights` (m).
pub fn three_legs_on_deck(heights: RangeInclusive<f64>) -> impl Strategy<Value = (DeckMotion, PlatformCommand)> {
    let level = height(heights.clone()).prop_map(|h| PlatformCommand::Level { h });
    let commanded = (height(heights), angle(), angle()).prop_map(|(h, a, b)| PlatformCommand::Commanded { h, a, b });
    (deck(2.0, 0.2), prop_oneof![level, commanded])
}

/// A deck at sea and the hexapod on it: levelled or commanded in its six coordinates at heights
/// within `heights` (m), or holding T still in the world (then the deck's position within
/// ±`held_translation` (m) and its attitude within ±`held_attitude` (rad), what the strokes can
/// follow).
pub fn hexapod_on_deck(heights: RangeInclusive<f64>, held_translation: f64, held_attitude: f64) -> impl Strategy<Value = (DeckMotion, PlatformCommand)> {
    let level = (deck(2.0, 0.2), height(heights.clone())).prop_map(|(deck, h)| (deck, PlatformCommand::Level { h }));
    let shift = || coordinate(-0.05..=0.05, 0.2, 1.0);
    let commanded = (deck(2.0, 0.2), shift(), shift(), height(heights), angle(), angle(), angle())
        .prop_map(|(deck, tx, ty, h, a, b, c)| (deck, PlatformCommand::CommandedPose { tx, ty, h, a, b, c }));
    let held = deck(held_translation, held_attitude).prop_map(|deck| (deck, PlatformCommand::Hold));
    prop_oneof![level, commanded, held]
}

/// docs/model.md's defaults with the top platform's centre of mass and inertia and the leg parts'
/// masses varied; on the hexapod also its pairs' joint angles and longer strokes (0.35–1.2 m),
/// so that random poses and a held platform on a moving deck stay within them.
pub fn parameters(kind: PlatformKind) -> impl Strategy<Value = Parameters> {
    (-0.05..=0.1, 0.8..=1.5, 0.8..=1.5, 1.5..=3.0, 0.7..=1.3, 0.7..=1.3, 12.0..=40.0, 12.0..=40.0).prop_map(
        move |(top_cg_z, i_x, i_y, i_z, lower, upper, beta_base, beta_top)| {
            let mut p = Parameters { platform_kind: kind, ..Parameters::default() };
            p.top_cg_z = top_cg_z;
            p.I_top = [i_x, i_y, i_z];
            p.m_leg_lower *= lower;
            p.m_leg_upper *= upper;
            if kind == PlatformKind::Hexapod {
                (p.leg_min, p.leg_max) = (0.35, 1.2);
                (p.hex_beta_base_deg, p.hex_beta_top_deg) = (beta_base, beta_top);
            }
            p
        },
    )
}

/// `centre + amplitude·sin(frequency·t + phase)` with the centre drawn from `centre`, the amplitude up
/// to `amplitude`, a frequency of 0.3–1.2 rad/s (periods of 5–21 s, a ship's) and any phase.
pub fn sinusoid(centre: impl Strategy<Value = f64>, amplitude: f64) -> impl Strategy<Value = Sinusoid> {
    (centre, 0.0..=amplitude, 0.3..=1.2, 0.0..=2.0 * PI).prop_map(|(centre, amplitude, frequency, phase)| Sinusoid {
        centre,
        amplitude,
        frequency,
        phase,
    })
}

/// A deck moving smoothly about W's origin: positions up to `translation` (m) and angles up to
/// `attitude` (rad) from it; with the frequencies of [`sinusoid`], rates up to 1.2·amplitude per s.
fn deck_motion(translation: f64, attitude: f64) -> impl Strategy<Value = [Sinusoid; 6]> {
    (uniform3(sinusoid(Just(0.0), translation)), uniform3(sinusoid(Just(0.0), attitude)))
        .prop_map(|(position, angles)| [position[0], position[1], position[2], angles[0], angles[1], angles[2]])
}

/// The gangway's four joints moving within their ranges: the slew about any heading, the luff
/// within ±0.35 rad, l5 within [1.6, 2.8] m and the person walking within [0, 1.5] m of the pitch
/// axis (on the gangway whatever l5 is).
fn joint_motion() -> impl Strategy<Value = [Sinusoid; 4]> {
    (sinusoid(-3.0..=3.0, 0.5), sinusoid(-0.2..=0.2, 0.15), sinusoid(1.9..=2.5, 0.3), sinusoid(0.3..=1.2, 0.3))
        .prop_map(|(gamma, alpha, l5, l_pp)| [gamma, alpha, l5, l_pp])
}

/// The 3UPU/UP on a deck at sea along a smooth motion, levelled or commanded.
pub fn three_leg_trajectory() -> impl Strategy<Value = MachineTrajectory> {
    let h = || sinusoid(0.62..=0.68, 0.03);
    let a = || sinusoid(-0.05..=0.05, 0.06);
    let level = h().prop_map(|h| TopMotion::Level { h });
    let commanded = (h(), a(), a()).prop_map(|(h, a, b)| TopMotion::Commanded { h, a, b });
    (deck_motion(1.2, 0.2), prop_oneof![level, commanded], joint_motion(), 0.0..=200.0)
        .prop_map(|(deck, top, joints, m_pp)| MachineTrajectory { deck, top, joints, m_pp })
}

/// The hexapod on a deck at sea along a smooth motion: levelled, commanded in its six
/// coordinates, or holding T still in the world at `h0` (m), on a deck that moves up to
/// `held_translation` (m) and `held_attitude` (rad).
pub fn hexapod_trajectory(h0: f64, held_translation: f64, held_attitude: f64) -> impl Strategy<Value = MachineTrajectory> {
    let h = || sinusoid(0.62..=0.72, 0.03);
    let a = || sinusoid(-0.05..=0.05, 0.06);
    let shift = || sinusoid(-0.03..=0.03, 0.03);
    let level = (deck_motion(1.2, 0.2), h()).prop_map(|(deck, h)| (deck, TopMotion::Level { h }));
    let commanded = (deck_motion(1.2, 0.2), shift(), shift(), h(), a(), a(), a())
        .prop_map(|(deck, tx, ty, h, a, b, c)| (deck, TopMotion::CommandedPose { x: [tx, ty, h, a, b, c] }));
    let held = deck_motion(held_translation, held_attitude).prop_map(move |deck| (deck, TopMotion::Hold { h0 }));
    (prop_oneof![level, commanded, held], joint_motion(), 0.0..=200.0)
        .prop_map(|((deck, top), joints, m_pp)| MachineTrajectory { deck, top, joints, m_pp })
}

/// An instant along a trajectory (s).
pub fn instant() -> impl Strategy<Value = f64> {
    0.0..=60.0
}
