//! Motions written in scenario files as a constant plus sums of sinusoids, evaluated with exact
//! rates and accelerations.

use crate::math::{jet, Jet};

/// One sinusoid in SI units: `amplitude·sin(2π·t/period + phase)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sinusoid {
    /// Amplitude (m or rad).
    pub amplitude: f64,
    /// Period (s).
    pub period: f64,
    /// Phase (rad).
    pub phase: f64,
}

/// A constant plus a sum of sinusoids, evaluated with exact first and second time derivatives.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Motion {
    /// Constant term (m or rad).
    pub constant: f64,
    pub sinusoids: Vec<Sinusoid>,
}

impl Motion {
    /// Value, rate and acceleration at time `t` (s) as a time jet.
    pub fn at(&self, t: f64) -> Jet {
        let (mut value, mut rate, mut acceleration) = (self.constant, 0.0, 0.0);
        for s in &self.sinusoids {
            let w = 2.0 * std::f64::consts::PI / s.period;
            let (sin, cos) = (w * t + s.phase).sin_cos();
            value += s.amplitude * sin;
            rate += s.amplitude * w * cos;
            acceleration -= s.amplitude * w * w * sin;
        }
        jet(value, rate, acceleration)
    }
}

