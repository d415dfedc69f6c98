//! The long-wave checks of docs/vessels.md: what a freely floating hull's RAOs tend to as ω → 0,
//! in this project's conventions (heave 1∠0°; pitch i·k·cos β; roll −i·k·sin β, k the wave
//! number), at a table's lowest frequency.

use rustfft::num_complex::Complex64;

use super::file::{Vessel, WaterDepth};

/// Gravity for the wave number (m/s²).
const GRAVITY: f64 = 9.81;

/// One check: a degree of freedom at a heading, the table's value at its lowest frequency and
/// the long-wave limit it should approach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LongWaveCheck {
    /// `heave`, `pitch` or `roll`.
    pub dof: &'static str,
    /// Heading (degrees, towards).
    pub heading_deg: f64,
    /// The frequency checked (rad/s): the table's lowest.
    pub omega: f64,
    /// The table's RAO there (m/m or rad/m).
    pub value: Complex64,
    /// The long-wave limit (m/m or rad/m).
    pub limit: Complex64,
}

impl LongWaveCheck {
    /// |value| / |limit|: 1 in the limit.
    pub fn amplitude_ratio(&self) -> f64 {
        self.value.norm() / self.limit.norm()
    }

    /// arg(value) − arg(limit) (degrees, in (−180, 180]): 0 in the limit.
    pub fn phase_error_deg(&self) -> f64 {
        (self.value / self.limit).arg().to_degrees()
    }
}

/// The wave number (rad/m) of frequency `omega` (rad/s): ω²/g in deep water, else the root of
/// ω² = g·k·tanh(k·d) by Newton's method.
pub fn wave_number(omega: f64, depth: WaterDepth) -> f64 {
    let deep = omega * omega / GRAVITY;
    let WaterDepth::Finite(d) = depth else { return deep };
    // Start above the root (shallow-water k = ω/√(g·d) is larger than it), where Newton's
    // iteration on the concave residual descends monotonically.
    let mut k = deep.max(omega / (GRAVITY * d).sqrt());
    for _ in 0..60 {
        let t = (k * d).tanh();
        let residual = GRAVITY * k * t - omega * omega;
        let slope = GRAVITY * (t + k * d * (1.0 - t * t));
        let step = residual / slope;
        k -= step;
        if step.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// The checks at the table's lowest frequency: heave at 0°, 90° and 180°, pitch in following
/// (0°) and head (180°) seas, roll in beam seas (90°).
pub fn long_wave_checks(vessel: &Vessel) -> Vec<LongWaveCheck> {
    let omega = vessel.table.frequency_range().0;
    let k = wave_number(omega, vessel.water_depth);
    let i = Complex64::new(0.0, 1.0);
    let cases: [(&'static str, usize, f64, Complex64); 6] = [
        ("heave", 2, 0.0, Complex64::new(1.0, 0.0)),
        ("heave", 2, 90.0, Complex64::new(1.0, 0.0)),
        ("heave", 2, 180.0, Complex64::new(1.0, 0.0)),
        ("pitch", 4, 0.0, i * k),
        ("pitch", 4, 180.0, -i * k),
        ("roll", 3, 90.0, -i * k),
    ];
    cases
        .into_iter()
        .map(|(dof, index, heading_deg, limit)| {
            let value = vessel.table.at(omega, heading_deg.to_radians()).expect("the lowest frequency is in the table")[index];
            LongWaveCheck { dof, heading_deg, omega, value, limit }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wave_number_solves_the_dispersion_relation() {
        assert_eq!(wave_number(0.5, WaterDepth::Infinite), 0.25 / GRAVITY);
        for (omega, depth) in [(0.3, 20.0), (1.0, 5.0), (2.0, 100.0), (0.05, 30.0)] {
            let k = wave_number(omega, WaterDepth::Finite(depth));
            assert!((GRAVITY * k * (k * depth).tanh() / (omega * omega) - 1.0).abs() < 1e-13, "ω = {omega}, d = {depth}");
        }
    }
}
