//! The motion of a moving frame at one instant: its twist and acceleration, formed exactly from
//! the time jets of its orientation and origin.

use nalgebra::{Matrix3, Vector3};

use super::jet::{acceleration_of, rate_of, value_of, TimeJet};
use super::value::Value;
use super::rotation::{vee_of_product_transposed, vee_of_transposed_product};

/// The motion of a moving frame at one instant — the deck S (in the world W) or the top
/// platform T (the gangway's moving base) — with every vector expressed in that frame itself.
///
/// `V` is a plain number, or numbers on SIMD lanes for several states' frames at once.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameMotion<V: Value = f64> {
    /// Velocity of the frame's origin, in the frame (m/s).
    pub velocity: Vector3<V>,
    /// Angular velocity of the frame, in the frame (rad/s).
    pub angular_velocity: Vector3<V>,
    /// Acceleration of the frame's origin (absolute, not relative to a rotating frame), in the
    /// frame (m/s²).
    pub acceleration: Vector3<V>,
    /// Angular acceleration of the frame, in the frame (rad/s²).
    pub angular_acceleration: Vector3<V>,
}

impl FrameMotion {
    /// A frame at rest in the world.
    pub fn still() -> FrameMotion {
        FrameMotion::default()
    }
}

/// The angular velocity and acceleration (rad/s, rad/s², in the fixed frame) of a rotation jet
/// `R(t)` (moving → fixed): `vee(Ṙ·Rᵀ)` and `vee(R̈·Rᵀ + Ṙ·Ṙᵀ)`.
pub fn spin_in_fixed_frame<J: TimeJet>(rotation: &Matrix3<J>) -> (Vector3<J::Value>, Vector3<J::Value>) {
    let (r, r_dot, r_ddot) = (value_of(rotation), rate_of(rotation), acceleration_of(rotation));
    let omega = vee_of_product_transposed(&r_dot, &r);
    let alpha = vee_of_product_transposed(&r_ddot, &r) + vee_of_product_transposed(&r_dot, &r_dot);
    (omega, alpha)
}

/// A moving frame's motion from its orientation jet `rotation` (frame → world) and its origin's
/// position jet `origin` (in the world, m): velocity, angular velocity, acceleration and angular
/// acceleration, all expressed in the moving frame itself.
pub fn twist_in_own_frame<J: TimeJet>(origin: &Vector3<J>, rotation: &Matrix3<J>) -> FrameMotion<J::Value> {
    let r = value_of(rotation);
    let (r_dot, r_ddot) = (rate_of(rotation), acceleration_of(rotation));
    FrameMotion {
        velocity: r.transpose() * rate_of(origin),
        angular_velocity: vee_of_transposed_product(&r, &r_dot),
        acceleration: r.transpose() * acceleration_of(origin),
        // d/dt (Rᵀ·Ṙ) = Ṙᵀ·Ṙ + Rᵀ·R̈, whose vector is the angular acceleration in the frame.
        angular_acceleration: vee_of_transposed_product(&r_dot, &r_dot) + vee_of_transposed_product(&r, &r_ddot),
    }
}
