//! Time carried as a hyper-dual number: a quantity with its first and second time derivatives.
//!
//! A scalar `x(t)` with rate `ẋ` and acceleration `ẍ` is the second-order dual number
//! `(x, ẋ, ẍ)` (num-dual's `Dual2`): its arithmetic is the chain rule to second order, so any
//! smooth function of such numbers carries its own exact first and second time derivatives, and
//! levelling, rotations and positions come with their rates and accelerations for free.
//! [`Trajectory`] is the same three numbers as plain data, for states going in and out.

use num_dual::Dual2_64;

use super::number::{Differentiated, Number};
use super::value::Value;

/// A scalar with its first and second time derivatives, as a number one can compute with.
pub type Jet = Dual2_64;

/// `value` moving at `rate` with `acceleration`.
pub fn jet(value: f64, rate: f64, acceleration: f64) -> Jet {
    Dual2_64::new(value, rate, acceleration)
}

/// One scalar coordinate at one instant of its motion: its value, first and second time
/// derivative, in the coordinate's unit (m, m/s, m/s² for a length; rad, rad/s, rad/s² for an
/// angle).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Trajectory {
    /// Value (m or rad).
    pub value: f64,
    /// First time derivative (m/s or rad/s).
    pub rate: f64,
    /// Second time derivative (m/s² or rad/s²).
    pub acceleration: f64,
}

impl Trajectory {
    pub const fn new(value: f64, rate: f64, acceleration: f64) -> Trajectory {
        Trajectory { value, rate, acceleration }
    }

    /// `value` held still: no rate, no acceleration.
    pub const fn at_rest(value: f64) -> Trajectory {
        Trajectory { value, rate: 0.0, acceleration: 0.0 }
    }

    /// As a time jet to compute with.
    pub fn jet(self) -> Jet {
        jet(self.value, self.rate, self.acceleration)
    }

    /// `[value, rate, acceleration]`.
    pub const fn to_array(self) -> [f64; 3] {
        [self.value, self.rate, self.acceleration]
    }

    /// Whether all three numbers are finite.
    pub fn is_finite(self) -> bool {
        self.value.is_finite() && self.rate.is_finite() && self.acceleration.is_finite()
    }
}

impl From<[f64; 3]> for Trajectory {
    /// `[value, rate, acceleration]`.
    fn from([value, rate, acceleration]: [f64; 3]) -> Trajectory {
        Trajectory { value, rate, acceleration }
    }
}

impl From<Trajectory> for [f64; 3] {
    fn from(t: Trajectory) -> [f64; 3] {
        t.to_array()
    }
}

impl From<Jet> for Trajectory {
    fn from(x: Jet) -> Trajectory {
        Trajectory { value: x.re, rate: x.v1, acceleration: x.v2 }
    }
}

/// A scalar the kinematics can run on: a time jet, or a plain number where only values are
/// needed (its rate and acceleration are then not formed, and read as zero).
pub trait Timed: Differentiated {
    /// `value` moving at `rate` with `acceleration` (a plain number keeps the value alone).
    fn timed(value: f64, rate: f64, acceleration: f64) -> Self;
    /// Value, first and second time derivative (zeros for a plain number's).
    fn trajectory(self) -> Trajectory;
    /// A time jet as this scalar (a plain number keeps its value).
    fn from_jet(x: Jet) -> Self;
}

impl Timed for f64 {
    fn timed(value: f64, _rate: f64, _acceleration: f64) -> f64 {
        value
    }

    fn trajectory(self) -> Trajectory {
        Trajectory::at_rest(self)
    }

    fn from_jet(x: Jet) -> f64 {
        x.re
    }
}

impl Timed for Jet {
    fn timed(value: f64, rate: f64, acceleration: f64) -> Jet {
        jet(value, rate, acceleration)
    }

    fn trajectory(self) -> Trajectory {
        Trajectory::from(self)
    }

    fn from_jet(x: Jet) -> Jet {
        x
    }
}

/// First time derivative.
pub fn rate(x: Jet) -> f64 {
    x.v1
}

/// Second time derivative.
pub fn acceleration(x: Jet) -> f64 {
    x.v2
}

/// The values of a matrix or vector of jets (plain numbers, or numbers on lanes).
pub fn value_of<J: TimeJet, const R: usize, const C: usize>(m: &nalgebra::SMatrix<J, R, C>) -> nalgebra::SMatrix<J::Value, R, C> {
    m.map(J::value)
}

/// The first time derivatives of a matrix or vector of jets.
pub fn rate_of<J: TimeJet, const R: usize, const C: usize>(m: &nalgebra::SMatrix<J, R, C>) -> nalgebra::SMatrix<J::Value, R, C> {
    m.map(J::rate)
}

/// The second time derivatives of a matrix or vector of jets.
pub fn acceleration_of<J: TimeJet, const R: usize, const C: usize>(m: &nalgebra::SMatrix<J, R, C>) -> nalgebra::SMatrix<J::Value, R, C> {
    m.map(J::acceleration)
}

/// A number with its first and second time derivatives, each a [`Value`]: one state's jet, or
/// the jets of several states on SIMD lanes.
pub trait TimeJet: Number {
    /// The type of the value and of each derivative.
    type Value: Value;
    /// The value.
    fn value(self) -> Self::Value;
    /// The first time derivative.
    fn rate(self) -> Self::Value;
    /// The second time derivative.
    fn acceleration(self) -> Self::Value;
}

impl TimeJet for Jet {
    type Value = f64;

    fn value(self) -> f64 {
        self.re
    }

    fn rate(self) -> f64 {
        self.v1
    }

    fn acceleration(self) -> f64 {
        self.v2
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trajectory_and_its_jet_hold_the_same_three_numbers() {
        let t = Trajectory::from([0.3, -1.5, 2.25]);
        assert_eq!(Trajectory::from(t.jet()), t);
        assert_eq!(<[f64; 3]>::from(t), [0.3, -1.5, 2.25]);
        assert_eq!(0.7.trajectory(), Trajectory::at_rest(0.7));
    }
}
