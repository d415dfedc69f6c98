//! docs/model.md's `static` and `equivalent-cog` loads of the gangway on the top platform, written
//! from their definitions with the forward kinematics of tests/common/forward_kinematics.rs and
//! the body centres of tests/common/gangway_energy.rs (neither shares code with `src/`). A test
//! crate that uses this module declares those two as `forward_kinematics` and `independent`.
#![allow(dead_code)]

use gangway::machine::Wrench;
use gangway::{DeckMotion, GangwayState, Parameters};
use nalgebra::Vector3;

use crate::{forward_kinematics, independent};

/// Gravity (0, 0, −g) of W expressed in T, and the T origin's acceleration expressed in T, for
/// the deck motion `deck` and the platform coordinates `x = [h, a, b]`, each `[value, rate,
/// acceleration]`.
pub fn gravity_and_acceleration_in_t(p: &Parameters, deck: &DeckMotion, x: [[f64; 3]; 3]) -> (Vector3<f64>, Vector3<f64>) {
    let (acceleration, rotation) = forward_kinematics::top_origin_acceleration(&deck.pose, &deck.rate, &deck.acceleration, x);
    (rotation.transpose() * Vector3::new(0.0, 0.0, -p.g), rotation.transpose() * acceleration)
}

/// The levelled platform `[h, a, b]` (each `[value, rate, acceleration]`) for the deck motion
/// `deck` and the height `h`: docs/model.md's levelling formula on hyper-dual time.
pub fn levelled(deck: &DeckMotion, h: [f64; 3]) -> [[f64; 3]; 3] {
    let pose: [_; 6] = std::array::from_fn(|k| forward_kinematics::moving(deck.pose[k], deck.rate[k], deck.acceleration[k]));
    let (a, b) = forward_kinematics::levelling(&forward_kinematics::deck_pose(&pose).1);
    [h, [a.re, a.eps1, a.eps1eps2], [b.re, b.eps1, b.eps1eps2]]
}

/// The total mass (kg) of the six gangway bodies and the person, summed from the parameters.
pub fn gangway_mass(p: &Parameters, m_pp: f64) -> f64 {
    let g = &p.gangway;
    g.m_slew + g.m_main + g.m_tele + g.m_cyl_barrel + g.m_cyl_rod + m_pp
}

/// `static`: the total mass as a point at the T origin, m·(g − a_T) in T, no moment.
pub fn static_load(p: &Parameters, deck: &DeckMotion, x: [[f64; 3]; 3], m_pp: f64) -> Wrench {
    let (gravity, acceleration) = gravity_and_acceleration_in_t(p, deck, x);
    Wrench { force: gangway_mass(p, m_pp) * (gravity - acceleration), moment: Vector3::zeros() }
}

/// `equivalent-cog`: the weight of every gangway body and the person along the true gravity in
/// T, at its centre of mass in T, as force and moment about the T origin.
pub fn equivalent_cog_load(p: &Parameters, deck: &DeckMotion, x: [[f64; 3]; 3], gangway: &GangwayState) -> Wrench {
    let (gravity, _) = gravity_and_acceleration_in_t(p, deck, x);
    let q: [f64; 11] = std::array::from_fn(|k| match k {
        0 => gangway.gamma.value,
        1 => gangway.alpha.value,
        2 => gangway.l5.value,
        3 => gangway.l_pp.value,
        _ => 0.0,
    });
    let bodies = independent::bodies(&p.gangway, &independent::BaseTrajectory::still(), &q);
    let g = &p.gangway;
    let masses = [g.m_slew, g.m_main, g.m_tele, gangway.m_pp, g.m_cyl_barrel, g.m_cyl_rod];
    let mut wrench = Wrench { force: Vector3::zeros(), moment: Vector3::zeros() };
    for (centre, m) in bodies.centres.iter().zip(masses) {
        wrench.force += m * gravity;
        wrench.moment += centre.cross(&(m * gravity));
    }
    wrench
}
