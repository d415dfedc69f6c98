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


#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{acceleration, rate};

    #[test]
    fn sinusoid_derivatives_are_exact() {
        let m = Motion { constant: 0.0, sinusoids: vec![Sinusoid { amplitude: 0.5, period: 4.0, phase: 0.3 }] };
        let w = 2.0 * std::f64::consts::PI / 4.0;
        let j = m.at(1.7);
        assert!((j.re - 0.5 * (w * 1.7 + 0.3).sin()).abs() < 1e-15);
        assert!((rate(j) - 0.5 * w * (w * 1.7 + 0.3).cos()).abs() < 1e-15);
        assert!((acceleration(j) + 0.5 * w * w * (w * 1.7 + 0.3).sin()).abs() < 1e-15);
    }
}
