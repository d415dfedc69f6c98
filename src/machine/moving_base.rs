//! The top platform T as the gangway's moving base: its motion from the deck's, and the rates of
//! the generated model's six local base coordinates that reproduce it.
//!
//! The generated moving-base dynamics place a body point `r` of the base at `δx + R(δ)·r` with
//! `R(δ) = Rz(δψ)·Rx(δφ)·Ry(δθ)`, evaluated at `δ = 0`. At that instant the coordinates' rates
//! are the base's twist in its own frame; their second derivatives are the base's acceleration
//! and angular acceleration plus the Euler-rate correction of the `z-x-y` sequence at zero angles.

use nalgebra::{Matrix3, Vector3};

use num_traits::Zero;

use crate::math::{acceleration_of, constant, rate_of, spin_in_fixed_frame, value_of, FrameMotion, TimeJet, Value};

/// First and second time derivatives of the generated model's local base coordinates
/// `(δx, δy, δz, δφ, δθ, δψ)` (m/s, rad/s; m/s², rad/s²) that reproduce the motion `base` of the
/// top platform T (expressed in T) at the instant, in the order of the generated model.
pub fn base_coordinate_rates<V: Value>(base: &FrameMotion<V>) -> ([V; 6], [V; 6]) {
    let (v, w, a, dw) = (base.velocity, base.angular_velocity, base.acceleration, base.angular_acceleration);
    let rates = [v.x, v.y, v.z, w.x, w.y, w.z];
    // ω = (φ̇, θ̇, ψ̇) at zero angles; ω̇ = (φ̈ − ψ̇·θ̇, θ̈ + ψ̇·φ̇, ψ̈ + φ̇·θ̇).
    let accelerations = [a.x, a.y, a.z, dw.x + w.y * w.z, dw.y - w.x * w.z, dw.z - w.x * w.y];
    (rates, accelerations)
}

/// The top platform T's motion in T, from the deck's in S (`deck`), the platform's orientation
/// `R_ST` and height `h` (m) above the deck origin along z_S, relative to the deck (time jets).
pub fn top_platform_motion<J: TimeJet>(deck: &FrameMotion<J::Value>, rotation: &Matrix3<J>, height: &J) -> FrameMotion<J::Value> {
    let r = value_of(rotation);
    let (relative_omega, relative_alpha) = spin_in_fixed_frame(rotation);
    let (w, dw) = (deck.angular_velocity, deck.angular_acceleration);
    let on_z = |x: J::Value| Vector3::new(J::Value::zero(), J::Value::zero(), x);
    let (origin, origin_rate, origin_acceleration) = (on_z(height.value()), on_z(height.rate()), on_z(height.acceleration()));
    let velocity = deck.velocity + w.cross(&origin) + origin_rate;
    let acceleration = deck.acceleration
        + dw.cross(&origin)
        + w.cross(&w.cross(&origin))
        + w.cross(&origin_rate) * constant::<J::Value>(2.0)
        + origin_acceleration;
    FrameMotion {
        velocity: r.transpose() * velocity,
        angular_velocity: r.transpose() * (w + relative_omega),
        acceleration: r.transpose() * acceleration,
        angular_acceleration: r.transpose() * (dw + relative_alpha + w.cross(&relative_omega)),
    }
}

/// The top platform T's motion in T, as [`top_platform_motion`], for an origin anywhere relative
/// to the deck: `origin` is T's origin in S (m, as time jets; the hexapod's (tx, ty, h)).
pub fn top_platform_motion_at<J: TimeJet>(deck: &FrameMotion<J::Value>, rotation: &Matrix3<J>, origin: &Vector3<J>) -> FrameMotion<J::Value> {
    let r = value_of(rotation);
    let (relative_omega, relative_alpha) = spin_in_fixed_frame(rotation);
    let (w, dw) = (deck.angular_velocity, deck.angular_acceleration);
    let (position, origin_rate, origin_acceleration) = (value_of(origin), rate_of(origin), acceleration_of(origin));
    let velocity = deck.velocity + w.cross(&position) + origin_rate;
    let acceleration = deck.acceleration
        + dw.cross(&position)
        + w.cross(&w.cross(&position))
        + w.cross(&origin_rate) * constant::<J::Value>(2.0)
        + origin_acceleration;
    FrameMotion {
        velocity: r.transpose() * velocity,
        angular_velocity: r.transpose() * (w + relative_omega),
        acceleration: r.transpose() * acceleration,
        angular_acceleration: r.transpose() * (dw + relative_alpha + w.cross(&relative_omega)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3};

    fn rotation(delta: &Vector3<f64>) -> Matrix3<f64> {
        // Rz(δψ)·Rx(δφ)·Ry(δθ) with δ = (δφ, δθ, δψ).
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), delta.z);
        let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), delta.x);
        let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), delta.y);
        (rz * rx * ry).into_inner()
    }

    /// Body-frame angular velocity along δ(t) = δ̇·t + ½·δ̈·t², by central differences of R.
    fn angular_velocity(rate: &Vector3<f64>, acceleration: &Vector3<f64>, t: f64) -> Vector3<f64> {
        let delta = |t: f64| rate * t + acceleration * (0.5 * t * t);
        let h = 1e-6;
        let r_dot = (rotation(&delta(t + h)) - rotation(&delta(t - h))) / (2.0 * h);
        let omega = rotation(&delta(t)).transpose() * r_dot;
        Vector3::new(omega[(2, 1)], omega[(0, 2)], omega[(1, 0)])
    }

    #[test]
    fn euler_rate_correction_matches_finite_differences_of_the_rotation() {
        // With the coordinates' rates and accelerations from base_coordinate_rates(), the rotation
        // R(δ(t)) has the requested angular velocity and angular acceleration at t = 0.
        let motion = FrameMotion {
            velocity: Vector3::new(0.3, -0.2, 0.1),
            angular_velocity: Vector3::new(0.7, -0.4, 0.9),
            acceleration: Vector3::new(1.0, 2.0, -0.5),
            angular_acceleration: Vector3::new(-0.3, 0.8, 0.25),
        };
        let (rates, accelerations) = base_coordinate_rates(&motion);
        let rate = Vector3::new(rates[3], rates[4], rates[5]);
        let acceleration = Vector3::new(accelerations[3], accelerations[4], accelerations[5]);
        let omega = angular_velocity(&rate, &acceleration, 0.0);
        assert!((omega - motion.angular_velocity).norm() < 1e-8, "ω {omega}");
        let h = 1e-4;
        let omega_dot =
            (angular_velocity(&rate, &acceleration, h) - angular_velocity(&rate, &acceleration, -h)) / (2.0 * h);
        assert!((omega_dot - motion.angular_acceleration).norm() < 1e-6, "ω̇ {omega_dot}");
    }

    #[test]
    fn an_origin_on_the_centre_line_moves_as_the_3upu_ups_top_platform() {
        use crate::math::{jet, rotation_xy};
        let deck = FrameMotion {
            velocity: Vector3::new(0.3, -0.2, 0.1),
            angular_velocity: Vector3::new(0.07, -0.04, 0.09),
            acceleration: Vector3::new(1.0, 2.0, -0.5),
            angular_acceleration: Vector3::new(-0.3, 0.8, 0.25),
        };
        let rotation = rotation_xy(jet(0.1, 0.2, -0.3), jet(-0.05, 0.1, 0.4));
        let height = jet(0.66, 0.1, -0.2);
        let zero = jet(0.0, 0.0, 0.0);
        let general = top_platform_motion_at(&deck, &rotation, &Vector3::new(zero, zero, height));
        let centre_line = top_platform_motion(&deck, &rotation, &height);
        assert!((general.velocity - centre_line.velocity).norm() < 1e-15);
        assert!((general.acceleration - centre_line.acceleration).norm() < 1e-15);
        assert_eq!(general.angular_acceleration, centre_line.angular_acceleration);
    }
}
