//! Where the hexapod's twelve joints are, how its legs change with the top platform's six
//! coordinates (the actuator Jacobian in closed form), and whether its pose at rest is one it can
//! stand in.
//!
//! docs/model.md: for k = 0, 1, 2 and j = 0, 1, leg i = 2k + j + 1 runs from
//! `B_i = hex_r_base·(cos θ_B, sin θ_B, 0)` in S to `T_i = hex_r_top·(cos θ_T, sin θ_T, 0)` in T with
//! `θ_B = 120°·k + (2j − 1)·hex_beta_base_deg/2` and `θ_T = 120°·k + (2j − 1)·(60° − hex_beta_top_deg/2)`.
//! The top platform's coordinates are `X = (tx, ty, h, a, b, c)`: its origin at (tx, ty, h) in S,
//! `R_ST = Rz(c)·Rx(a)·Ry(b)`.

use nalgebra::{Matrix3, Matrix6, Vector3};
use thiserror::Error;

use super::jacobian_condition::{condition_of_six, MAX_CONDITION};
use crate::math::sine_cosine;

/// The hexapod's joints: base joints on the deck, top joints on the top platform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HexapodJoints {
    /// Base joints `B_i` (universal joints), in S (m), leg 1 first.
    pub base_joints: [Vector3<f64>; 6],
    /// Top joints `T_i` (spherical joints), in T (m), leg 1 first.
    pub top_joints: [Vector3<f64>; 6],
}

/// A hexapod that cannot stand at rest.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum HexapodRestError {
    /// Two joints of one platform are at one place.
    #[error("the {platform} joints of legs {first} and {second} coincide ({distance:e} m apart)")]
    CoincidentJoints { platform: &'static str, first: usize, second: usize, distance: f64 },
    /// The actuator Jacobian at rest is singular.
    #[error("the pose at rest is singular: the condition number of J_q is {condition:e}, above 1e12")]
    SingularAtRest { condition: f64 },
    /// The legs at rest lie outside their stroke.
    #[error("the legs at rest are {length} m long, outside the stroke [{min}, {max}] m")]
    RestOutsideStroke { length: f64, min: f64, max: f64 },
}

/// Turns and lifts of the top platform (in S) for unit changes of each coordinate
/// (tx, ty, h, a, b, c) with the deck fixed: tx, ty and h lift T along x_S, y_S and z_S; a turns it
/// about Rz(c)·x_S, b about its own y_T (`rotation`'s second column), c about z_S.
pub fn virtual_motions(rotation: &Matrix3<f64>, c: f64) -> ([Vector3<f64>; 6], [Vector3<f64>; 6]) {
    let (sin_c, cos_c) = sine_cosine(c);
    let zero = Vector3::zeros();
    (
        [zero, zero, zero, Vector3::new(cos_c, sin_c, 0.0), rotation.column(1).into_owned(), Vector3::z()],
        [Vector3::x(), Vector3::y(), Vector3::z(), zero, zero, zero],
    )
}

impl HexapodJoints {
    /// The joints of docs/model.md's layout: radii (m) and the angles between the two joints of
    /// a base pair and of a top pair (degrees).
    pub fn new(r_base: f64, r_top: f64, beta_base_deg: f64, beta_top_deg: f64) -> HexapodJoints {
        let on_circle = |radius: f64, angle_deg: f64| {
            let (sin, cos) = angle_deg.to_radians().sin_cos();
            Vector3::new(radius * cos, radius * sin, 0.0)
        };
        let side = |i: usize| 2.0 * (i % 2) as f64 - 1.0;
        let sector = |i: usize| 120.0 * (i / 2) as f64;
        HexapodJoints {
            base_joints: std::array::from_fn(|i| on_circle(r_base, sector(i) + side(i) * beta_base_deg / 2.0)),
            top_joints: std::array::from_fn(|i| on_circle(r_top, sector(i) + side(i) * (60.0 - beta_top_deg / 2.0))),
        }
    }

    /// The actuator Jacobian `J_q = ∂l/∂X` in closed form: row i is leg i, columns tx, ty, h (m/m)
    /// and a, b, c (m/rad); `∂l_i/∂X_k = s_i·(lift_k + turn_k × R_ST·T_i)` for the unit axes `axes`
    /// (in S), the orientation `rotation` (`R_ST`) and the angle c (rad).
    ///
    /// Since `s·(λ + τ × r) = s·λ + (r × s)·τ` and the lifts are the axes of S, row i is
    /// `(s_i, (r_i × s_i)·τ_a, (r_i × s_i)·τ_b, (r_i × s_i)·z_S)` with `r_i = R_ST·T_i`.
    pub fn jacobian(&self, rotation: &Matrix3<f64>, c: f64, axes: &[Vector3<f64>; 6]) -> Matrix6<f64> {
        let (turns, _) = virtual_motions(rotation, c);
        let mut jacobian = Matrix6::zeros();
        for (i, s) in axes.iter().enumerate() {
            let moment = (rotation * self.top_joints[i]).cross(s);
            let row = [s.x, s.y, s.z, moment.dot(&turns[3]), moment.dot(&turns[4]), moment.z];
            for (k, entry) in row.into_iter().enumerate() {
                jacobian[(i, k)] = entry;
            }
        }
        jacobian
    }

    /// The leg vectors `L_i` (in S, m) with T level at (0, 0, h0) above the deck.
    fn rest_legs(&self, h0: f64) -> [Vector3<f64>; 6] {
        std::array::from_fn(|i| Vector3::new(0.0, 0.0, h0) + self.top_joints[i] - self.base_joints[i])
    }

    /// Whether the hexapod can stand at rest at height `h0` (m) with strokes [`leg_min`,
    /// `leg_max`] (m): no two joints of a platform at one place (closer than a millionth of the
    /// platform's radius, `r_base` or `r_top`, m), a regular actuator Jacobian (condition number at
    /// most 1e12) and every leg within its stroke.
    pub fn check_at_rest(&self, r_base: f64, r_top: f64, h0: f64, leg_min: f64, leg_max: f64) -> Result<(), HexapodRestError> {
        for (platform, joints, radius) in [("base", &self.base_joints, r_base), ("top", &self.top_joints, r_top)] {
            for first in 0..6 {
                for second in first + 1..6 {
                    let distance = (joints[first] - joints[second]).norm();
                    if distance <= 1e-6 * radius {
                        return Err(HexapodRestError::CoincidentJoints { platform, first: first + 1, second: second + 1, distance });
                    }
                }
            }
        }
        let legs = self.rest_legs(h0);
        let lengths = legs.map(|l| l.norm());
        let axes: [Vector3<f64>; 6] = std::array::from_fn(|i| legs[i] / lengths[i]);
        let condition = condition_of_six(&self.jacobian(&Matrix3::identity(), 0.0, &axes));
        if condition > MAX_CONDITION {
            return Err(HexapodRestError::SingularAtRest { condition });
        }
        if let Some(length) = lengths.into_iter().find(|l| !(leg_min..=leg_max).contains(l)) {
            return Err(HexapodRestError::RestOutsideStroke { length, min: leg_min, max: leg_max });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> HexapodJoints {
        HexapodJoints::new(0.50, 0.40, 20.0, 20.0)
    }

    fn angle_deg(v: &Vector3<f64>) -> f64 {
        v.y.atan2(v.x).to_degrees()
    }

    #[test]
    fn joints_pair_on_the_base_about_0_120_240_and_on_the_top_about_60_180_300() {
        let joints = defaults();
        let base = joints.base_joints.map(|b| angle_deg(&b));
        let top = joints.top_joints.map(|t| angle_deg(&t));
        for (got, expected) in base.iter().zip([-10.0, 10.0, 110.0, 130.0, -130.0, -110.0]) {
            assert!((got - expected).abs() < 1e-12, "base {base:?}");
        }
        for (got, expected) in top.iter().zip([-50.0, 50.0, 70.0, 170.0, -170.0, -70.0]) {
            assert!((got - expected).abs() < 1e-12, "top {top:?}");
        }
        // Mirror images across the x–z plane: legs (1, 2), (3, 6), (4, 5).
        let mirror = |v: &Vector3<f64>| Vector3::new(v.x, -v.y, v.z);
        for (i, j) in [(0, 1), (2, 5), (3, 4)] {
            assert!((mirror(&joints.base_joints[i]) - joints.base_joints[j]).norm() < 1e-15);
            assert!((mirror(&joints.top_joints[i]) - joints.top_joints[j]).norm() < 1e-15);
        }
    }

    #[test]
    fn the_default_hexapod_stands_at_rest_with_legs_of_about_0_725_m() {
        let joints = defaults();
        let length = joints.rest_legs(0.65)[0].norm();
        assert!((length - 0.725).abs() < 5e-3, "{length}");
        assert_eq!(joints.check_at_rest(0.5, 0.4, 0.65, 0.55, 0.80), Ok(()));
        assert!(matches!(joints.check_at_rest(0.5, 0.4, 0.65, 0.55, 0.70), Err(HexapodRestError::RestOutsideStroke { .. })));
    }

    #[test]
    fn the_jacobians_rows_are_each_legs_change_over_every_lift_and_turn() {
        // ∂l_i/∂X_k = s_i·(λ_k + τ_k × R_ST·T_i), formed in full.
        let joints = defaults();
        let (c, rotation) = (0.2, nalgebra::Rotation3::from_euler_angles(0.1, -0.05, 0.2).into_inner());
        let axes: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::new(0.1 * i as f64, -0.3, 1.0).normalize());
        let (turns, lifts) = virtual_motions(&rotation, c);
        let full = Matrix6::from_fn(|i, k| axes[i].dot(&(lifts[k] + turns[k].cross(&(rotation * joints.top_joints[i])))));
        assert!((joints.jacobian(&rotation, c, &axes) - full).norm() < 1e-15);
    }

    #[test]
    fn coincident_joints_and_a_singular_rest_are_refused() {
        let paired = HexapodJoints::new(0.5, 0.4, 0.0, 20.0);
        assert!(matches!(paired.check_at_rest(0.5, 0.4, 0.65, 0.55, 0.8), Err(HexapodRestError::CoincidentJoints { platform: "base", first: 1, second: 2, .. })));
        let paired = HexapodJoints::new(0.5, 0.4, 20.0, 120.0);
        assert!(matches!(paired.check_at_rest(0.5, 0.4, 0.65, 0.55, 0.8), Err(HexapodRestError::CoincidentJoints { platform: "top", first: 1, second: 2, .. })));
        // Top joints straight above their base joints' mirror layout: every leg vertical when the
        // two platforms have the same joint angles and radii, so nothing resists a turn about z.
        let vertical = HexapodJoints::new(0.5, 0.5, 60.0, 60.0);
        assert_eq!(vertical.base_joints.map(|b| angle_deg(&b).round()), vertical.top_joints.map(|t| angle_deg(&t).round()));
        assert!(matches!(vertical.check_at_rest(0.5, 0.5, 0.65, 0.55, 0.8), Err(HexapodRestError::SingularAtRest { .. })));
    }
}
