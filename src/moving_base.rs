//! The motion of a moving base frame at one instant, and the rates of the generated model's six
//! local base coordinates that reproduce it.
//!
//! The generated moving-base dynamics place a body point `r` of the base at `δx + R(δ)·r` with
//! `R(δ) = Rz(δψ)·Rx(δφ)·Ry(δθ)`, evaluated at `δ = 0`. At that instant the coordinates' rates
//! are the base's twist in its own frame; their second derivatives are the base's acceleration
//! and angular acceleration plus the Euler-rate correction of the `z-x-y` sequence at zero angles.

use nalgebra::Vector3;

/// The motion of the base frame (the top platform T) at one instant, expressed in the base frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BaseMotion {
    /// Velocity of the base origin, in the base frame (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity of the base, in the base frame (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Acceleration of the base origin (absolute, not relative to a rotating frame), in the base
    /// frame (m/s²).
    pub acceleration: Vector3<f64>,
    /// Angular acceleration of the base, in the base frame (rad/s²).
    pub angular_acceleration: Vector3<f64>,
}

impl BaseMotion {
    /// A base at rest in the world.
    pub fn still() -> BaseMotion {
        BaseMotion::default()
    }

    /// First and second time derivatives of the local base coordinates
    /// `(δx, δy, δz, δφ, δθ, δψ)` at the instant, in the order of the generated model.
    pub fn coordinate_rates(&self) -> ([f64; 6], [f64; 6]) {
        let (v, w, a, dw) = (self.velocity, self.angular_velocity, self.acceleration, self.angular_acceleration);
        let rates = [v.x, v.y, v.z, w.x, w.y, w.z];
        // ω = (φ̇, θ̇, ψ̇) at zero angles; ω̇ = (φ̈ − ψ̇·θ̇, θ̈ + ψ̇·φ̇, ψ̈ + φ̇·θ̇).
        let accelerations = [a.x, a.y, a.z, dw.x + w.y * w.z, dw.y - w.x * w.z, dw.z - w.x * w.y];
        (rates, accelerations)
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
        // With the coordinates' rates and accelerations from coordinate_rates(), the rotation
        // R(δ(t)) has the requested angular velocity and angular acceleration at t = 0.
        let motion = BaseMotion {
            velocity: Vector3::new(0.3, -0.2, 0.1),
            angular_velocity: Vector3::new(0.7, -0.4, 0.9),
            acceleration: Vector3::new(1.0, 2.0, -0.5),
            angular_acceleration: Vector3::new(-0.3, 0.8, 0.25),
        };
        let (rates, accelerations) = motion.coordinate_rates();
        let rate = Vector3::new(rates[3], rates[4], rates[5]);
        let acceleration = Vector3::new(accelerations[3], accelerations[4], accelerations[5]);
        let omega = angular_velocity(&rate, &acceleration, 0.0);
        assert!((omega - motion.angular_velocity).norm() < 1e-8, "ω {omega}");
        let h = 1e-4;
        let omega_dot =
            (angular_velocity(&rate, &acceleration, h) - angular_velocity(&rate, &acceleration, -h)) / (2.0 * h);
        assert!((omega_dot - motion.angular_acceleration).norm() < 1e-6, "ω̇ {omega_dot}");
    }
}
