//! From the vessel's motion at its reference point O to the deck frame S at the gangway's base
//! position: the exact rigid-body transfer, with rates and accelerations carried by time jets.

use nalgebra::{Matrix3, Vector3};

use super::record::VesselSample;
use crate::machine::DeckMotion;
use crate::math::{acceleration, rate, rotation_zyx, Jet};

/// The deck's motion for the vessel's motion `sample` at O and the base position `p_base` (m,
/// in V): angles those of V, position the displacement of S's origin from its mean,
/// ξ₁..₃ + R_V·p_base − p_base, exact.
pub fn deck_motion(sample: &VesselSample, p_base: &Vector3<f64>) -> DeckMotion {
    deck_motion_and_rotation(sample, p_base).0
}

/// [`deck_motion`] and the deck's orientation R_S = R_V on time jets, which it forms on the way.
pub fn deck_motion_and_rotation(sample: &VesselSample, p_base: &Vector3<f64>) -> (DeckMotion, Matrix3<Jet>) {
    let jets: [Jet; 6] = sample.motion.map(|m| m.jet());
    let rotation = rotation_zyx(jets[5], jets[4], jets[3]);
    let base = p_base.map(Jet::from);
    // (R_V − I)·p_base: exactly zero while the vessel does not turn.
    let displacement = Vector3::new(jets[0], jets[1], jets[2]) + (rotation * base - base);
    let pose: [Jet; 6] = [displacement.x, displacement.y, displacement.z, jets[3], jets[4], jets[5]];
    (DeckMotion { pose: pose.map(|j| j.re), rate: pose.map(rate), acceleration: pose.map(acceleration) }, rotation)
}
