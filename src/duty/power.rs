//! Mechanical power `P = F·v` of an actuator and, for a hydraulic one, the flow it draws.
//!
//! Integrals over the run are trapezoidal in the samples' own times, so a series sampled
//! unevenly (a measured log) is integrated as well as an even one.

/// Statistics of an actuator's mechanical power `P = F·v` (W), positive when the actuator does
/// work on the mechanism.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PowerStatistics {
    /// The power of largest magnitude, with its sign (W), and its time (s).
    pub peak: f64,
    pub peak_time: f64,
    /// `(1/T)·∫max(P, 0) dt` (W): the mean rate at which the actuator does work.
    pub mean_positive: f64,
    /// `(1/T)·∫min(P, 0) dt` (W, ≤ 0): the mean rate at which the mechanism drives the actuator.
    pub mean_negative: f64,
    /// `√((1/T)·∫P² dt)` (W).
    pub rms: f64,
    /// `∫P dt` over the run (J), and its positive and negative parts.
    pub energy: f64,
    pub positive_energy: f64,
    pub negative_energy: f64,
}

/// `∫f dt` by trapezoids over `time` (s).
fn integral(time: &[f64], f: impl Fn(usize) -> f64) -> f64 {
    (1..time.len()).map(|k| 0.5 * (f(k - 1) + f(k)) * (time[k] - time[k - 1])).sum()
}

impl PowerStatistics {
    /// From an actuator's force or torque (N or N·m) and its speed (m/s or rad/s) at `time` (s),
    /// at least two samples, times increasing.
    pub fn of(time: &[f64], force: &[f64], speed: &[f64]) -> PowerStatistics {
        let power: Vec<f64> = force.iter().zip(speed).map(|(f, v)| f * v).collect();
        let duration = time[time.len() - 1] - time[0];
        let (mut peak, mut peak_time) = (0.0f64, time[0]);
        for (p, t) in power.iter().zip(time) {
            if p.abs() > peak.abs() {
                (peak, peak_time) = (*p, *t);
            }
        }
        let positive_energy = integral(time, |k| power[k].max(0.0));
        let negative_energy = integral(time, |k| power[k].min(0.0));
        // P² scaled by the peak so that the square of a large power cannot overflow.
        let scale = peak.abs().max(f64::MIN_POSITIVE);
        let mean_square_scaled = integral(time, |k| (power[k] / scale).powi(2)) / duration;
        PowerStatistics {
            peak,
            peak_time,
            mean_positive: positive_energy / duration,
            mean_negative: negative_energy / duration,
            rms: scale * mean_square_scaled.sqrt(),
            energy: positive_energy + negative_energy,
            positive_energy,
            negative_energy,
        }
    }
}

/// A hydraulic actuator: how much oil a unit of its speed draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HydraulicActuator {
    /// A cylinder: the piston's full area is fed when it extends, the rod side's annulus when it
    /// retracts (m²).
    Cylinder { piston_area: f64, rod_side_area: f64 },
    /// A motor of `displacement` (m³/rad) on a rotary joint.
    Motor { displacement: f64 },
}

impl HydraulicActuator {
    /// The flow drawn from the supply at actuator speed `speed` (m/s or rad/s): m³/s, ≥ 0.
    pub fn flow(self, speed: f64) -> f64 {
        match self {
            HydraulicActuator::Cylinder { piston_area, rod_side_area } => {
                if speed >= 0.0 {
                    piston_area * speed
                } else {
                    -rod_side_area * speed
                }
            }
            HydraulicActuator::Motor { displacement } => displacement * speed.abs(),
        }
    }
}

/// The flow an actuator draws over a run, and the supply power at a given supply pressure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlowStatistics {
    /// Largest flow (m³/s) and its time (s).
    pub peak: f64,
    pub peak_time: f64,
    /// `(1/T)·∫Q dt` (m³/s).
    pub mean: f64,
    /// `∫Q dt` (m³).
    pub volume: f64,
    /// Supply pressure times the peak and the mean flow (W), when a supply pressure is given.
    pub peak_supply_power: Option<f64>,
    pub mean_supply_power: Option<f64>,
}

impl FlowStatistics {
    /// The flow of `actuator` at speeds `speed` at `time` (s), with the supply pressure (Pa) if
    /// one is given.
    pub fn of(actuator: HydraulicActuator, time: &[f64], speed: &[f64], supply_pressure: Option<f64>) -> FlowStatistics {
        let flow: Vec<f64> = speed.iter().map(|v| actuator.flow(*v)).collect();
        let (mut peak, mut peak_time) = (0.0, time[0]);
        for (q, t) in flow.iter().zip(time) {
            if *q > peak {
                (peak, peak_time) = (*q, *t);
            }
        }
        let volume = integral(time, |k| flow[k]);
        let mean = volume / (time[time.len() - 1] - time[0]);
        FlowStatistics {
            peak,
            peak_time,
            mean,
            volume,
            peak_supply_power: supply_pressure.map(|p| p * peak),
            mean_supply_power: supply_pressure.map(|p| p * mean),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// F = F0·sin ωt against v = v0·sin ωt over whole periods: P = F0·v0·sin², mean F0·v0/2,
    /// RMS F0·v0·√(3/8), no negative power; against v = v0·cos ωt the power averages to zero.
    #[test]
    fn power_of_sinusoids_matches_its_closed_form() {
        let (f0, v0, w) = (2000.0, 0.3, 2.0 * std::f64::consts::PI / 4.0);
        let time: Vec<f64> = (0..=40_000).map(|k| k as f64 * 1e-3).collect();
        let force: Vec<f64> = time.iter().map(|t| f0 * (w * t).sin()).collect();
        let in_phase: Vec<f64> = time.iter().map(|t| v0 * (w * t).sin()).collect();
        let p = PowerStatistics::of(&time, &force, &in_phase);
        assert!((p.mean_positive - 0.5 * f0 * v0).abs() < 1e-6 * f0 * v0, "{p:?}");
        assert!((p.rms - f0 * v0 * (3.0f64 / 8.0).sqrt()).abs() < 1e-6 * f0 * v0, "{p:?}");
        assert_eq!(p.mean_negative, 0.0);
        assert!((p.peak - f0 * v0).abs() < 1e-6 * f0 * v0);
        assert!((p.energy - 0.5 * f0 * v0 * 40.0).abs() < 1e-4 * f0 * v0);
        let quadrature: Vec<f64> = time.iter().map(|t| v0 * (w * t).cos()).collect();
        let q = PowerStatistics::of(&time, &force, &quadrature);
        assert!(q.energy.abs() < 1e-6 * f0 * v0, "{q:?}");
        assert!((q.mean_positive + q.mean_negative).abs() < 1e-9 * f0 * v0);
        assert!((q.mean_positive - f0 * v0 / (2.0 * std::f64::consts::PI)).abs() < 1e-6 * f0 * v0, "{q:?}");
    }

    /// A cylinder extending at 0.2 m/s for 1 s then retracting at 0.1 m/s for 1 s draws
    /// A_piston·0.2 m³ and then A_rod·0.1 m³.
    #[test]
    fn a_cylinder_draws_its_piston_area_extending_and_its_annulus_retracting() {
        let cylinder = HydraulicActuator::Cylinder { piston_area: 0.01, rod_side_area: 0.006 };
        let time: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
        let speed: Vec<f64> = time.iter().map(|t| if *t <= 1.0 { 0.2 } else { -0.1 }).collect();
        let flow = FlowStatistics::of(cylinder, &time, &speed, Some(2e7));
        let by_hand = 0.01 * 0.2 + 0.006 * 0.1;
        assert!((flow.volume - by_hand).abs() < 1e-5, "{flow:?}");
        assert_eq!(flow.peak, 0.01 * 0.2);
        assert_eq!(flow.peak_supply_power, Some(2e7 * 0.002));
    }
}
