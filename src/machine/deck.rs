//! The ship's deck S in the world W: six degrees of freedom with their rates and accelerations.

use nalgebra::{Matrix3, Vector3};

use crate::math::{rotation_zyx, Jet, Timed};

/// The pose of the deck frame S in the world and its time derivatives. Angles are the docs/model.md
/// sequence `R_S = Rz(yaw)·Ry(pitch)·Rx(roll)`; rates are time derivatives of these numbers, not
/// body angular velocities.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeckMotion {
    /// `[surge, sway, heave]` (m) and `[roll, pitch, yaw]` (rad) of S in W.
    pub pose: [f64; 6],
    /// Their first time derivatives (m/s, rad/s).
    pub rate: [f64; 6],
    /// Their second time derivatives (m/s², rad/s²).
    pub acceleration: [f64; 6],
}

impl DeckMotion {
    /// A deck at rest, level, at the world origin.
    pub fn still() -> DeckMotion {
        DeckMotion::default()
    }

    fn coordinate<S: Timed>(&self, k: usize) -> S {
        S::timed(self.pose[k], self.rate[k], self.acceleration[k])
    }

    /// Position of the deck origin in W, as time jets (m).
    pub fn position(&self) -> Vector3<Jet> {
        self.position_as()
    }

    /// Orientation `R_S` of the deck (S → W), as time jets.
    pub fn rotation(&self) -> Matrix3<Jet> {
        self.rotation_as()
    }

    /// Position of the deck origin in W (m), as jets or plain numbers.
    pub fn position_as<S: Timed>(&self) -> Vector3<S> {
        Vector3::new(self.coordinate(0), self.coordinate(1), self.coordinate(2))
    }

    /// Orientation `R_S` of the deck (S → W), as jets or plain numbers.
    pub fn rotation_as<S: Timed>(&self) -> Matrix3<S> {
        rotation_zyx(self.coordinate(5), self.coordinate(4), self.coordinate(3))
    }
}
