//! Gangway inverse kinematics: the slew, luff and telescoping length that put the tip on a
//! point, with exact first and second time derivatives (time jets).
//!
//! The tip is at `P_b + l5·e_arm` in T with `P_b = (0, 0, h_b)` and
//! `e_arm = (cos α·cos γ, cos α·sin γ, sin α)` (docs/model.md), so for a point `p` in T:
//! `γ = atan2(p_y, p_x)`, `α = atan2(p_z − h_b, ρ)` with `ρ = √(p_x² + p_y²)`, `l5 = |p − P_b|`.

use nalgebra::Vector3;
use num_dual::DualNum;
use thiserror::Error;

use crate::math::Timed;

/// A point the gangway cannot point at.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum ReachError {
    /// The point is on the slew axis, where the slew angle is undefined.
    #[error("the point ({x}, {y}, {z}) m in T is on the slew axis: the slew angle is undefined")]
    OnSlewAxis { x: f64, y: f64, z: f64 },
}

/// The tip of the gangway in T (m) for slew `gamma`, luff `alpha` (rad) and length `l5` (m).
pub fn tip_position<S: DualNum<Primitive = f64> + Copy>(h_b: f64, gamma: S, alpha: S, l5: S) -> Vector3<S> {
    let ((sg, cg), (sa, ca)) = (gamma.sin_cos(), alpha.sin_cos());
    Vector3::new(l5 * ca * cg, l5 * ca * sg, l5 * sa + h_b)
}

/// `[γ, α, l5]` that put the tip on `target` (in T, m; as time jets or plain numbers).
pub fn gangway_joints<S: Timed>(h_b: f64, target: &Vector3<S>) -> Result<[S; 3], ReachError> {
    let (x, y, z) = (target.x, target.y, target.z - h_b);
    let radial = (x * x + y * y).sqrt();
    if radial.re() <= 1e-9 * (1.0 + z.re().abs()) {
        return Err(ReachError::OnSlewAxis { x: x.re(), y: y.re(), z: target.z.re() });
    }
    Ok([y.atan2(x), z.atan2(radial), (x * x + y * y + z * z).sqrt()])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{jet, Trajectory};

    #[test]
    fn joints_to_tip_to_joints_is_the_identity() {
        let h_b = 0.423;
        for (gamma, alpha, l5) in [(0.3, 0.1, 2.2), (-2.8, -0.4, 1.7), (1.5, 0.6, 2.7), (3.0, 0.0, 1.6)] {
            let tip = tip_position(h_b, jet(gamma, 0.0, 0.0), jet(alpha, 0.0, 0.0), jet(l5, 0.0, 0.0));
            let [g, a, l] = gangway_joints(h_b, &tip).unwrap();
            assert!((g.re - gamma).abs() < 1e-14 && (a.re - alpha).abs() < 1e-14 && (l.re - l5).abs() < 1e-14);
        }
    }

    #[test]
    fn joint_derivatives_match_central_differences_along_a_moving_target() {
        // Target p(t) = p0 + v·t + ½·a·t²: the jets' rates and accelerations of γ, α, l5
        // against central differences of the inverse kinematics.
        let h_b = 0.423;
        let (p0, v, a) = (Vector3::new(1.6, 0.9, 0.7), Vector3::new(-0.3, 0.4, 0.2), Vector3::new(0.5, -0.2, 0.9));
        let at = |t: f64| {
            let p = p0 + v * t + a * (0.5 * t * t);
            gangway_joints(h_b, &p.map(|c| jet(c, 0.0, 0.0))).unwrap().map(|j| j.re)
        };
        let target = Vector3::from_fn(|k, _| jet(p0[k], v[k], a[k]));
        let joints = gangway_joints(h_b, &target).unwrap();
        let h = 1e-4;
        for k in 0..3 {
            let Trajectory { value, rate, acceleration } = Trajectory::from(joints[k]);
            let (plus, minus, centre) = (at(h)[k], at(-h)[k], at(0.0)[k]);
            assert!((value - centre).abs() < 1e-15);
            assert!((rate - (plus - minus) / (2.0 * h)).abs() < 1e-8, "rate of joint {k}");
            assert!((acceleration - (plus - 2.0 * centre + minus) / (h * h)).abs() < 1e-5, "acceleration of joint {k}");
        }
    }

    #[test]
    fn a_point_on_the_slew_axis_is_refused() {
        let target = Vector3::new(jet(0.0, 0.0, 0.0), jet(0.0, 0.0, 0.0), jet(2.0, 0.0, 0.0));
        assert!(matches!(gangway_joints(0.423, &target), Err(ReachError::OnSlewAxis { .. })));
    }
}
