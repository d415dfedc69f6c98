//! The 3UPU/UP stabilising platform: leg geometry, the actuator Jacobian, and the leg forces by
//! the principle of virtual work.
//!
//! Frames (MODEL.md): the deck S carries the base joints `B_i`; the top platform T sits at
//! `(0, 0, h)` in S with `R_ST = Rx(a)·Ry(b)` and carries the top joints `T_i`. The platform
//! coordinates are `X = (h, a, b)`. Leg `i` runs from `B_i` to `T_i`: `L_i = (0, 0, h) + R_ST·T_i − B_i`.
//! Each leg has a lower and an upper slender part. The leg forces follow from
//! `δXᵀ·(J_qᵀ·F + Σ_k J_kᵀ·W_k) = 0` over the top platform, the six leg parts and the gangway's
//! load, with `W_k` each body's applied-plus-inertial wrench (absolute accelerations, so the
//! deck's motion is in them) and `J_k` its Jacobian with respect to X at a fixed deck.

use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual64, DualNum};
use thiserror::Error;

use crate::deck::DeckMotion;
use crate::motion::{acceleration_of, rate_of, rx, ry, value_of, vee, Jet};
use crate::parameters::Parameters;

/// Largest accepted condition number of the actuator Jacobian.
pub const MAX_CONDITION: f64 = 1e12;

/// The platform's joint positions.
#[derive(Clone, Copy, Debug)]
pub struct PlatformGeometry {
    /// Base joints `B_i` in S (m).
    pub base_joints: [Vector3<f64>; 3],
    /// Top joints `T_i` in T (m).
    pub top_joints: [Vector3<f64>; 3],
}

/// Leg vectors, lengths and axes at one platform pose.
#[derive(Clone, Copy, Debug)]
pub struct Legs {
    /// `L_i` from base joint to top joint, in S (m).
    pub vectors: [Vector3<f64>; 3],
    /// Joint-to-joint lengths `l_i` (m).
    pub lengths: [f64; 3],
    /// Unit axes `s_i = L_i / l_i`, in S.
    pub axes: [Vector3<f64>; 3],
    /// The actuator Jacobian `J_q = ∂l/∂X`: row i is leg i, columns h (m/m), a, b (m/rad).
    pub jacobian: Matrix3<f64>,
}

/// The gangway's wrench on the top platform: force, and moment about the T origin, in T.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force (N), in T.
    pub force: Vector3<f64>,
    /// Moment about the T origin (N·m), in T.
    pub moment: Vector3<f64>,
}

/// A platform pose whose leg forces are not defined.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum PlatformError {
    /// The actuator Jacobian is singular (its condition number exceeds [`MAX_CONDITION`]).
    #[error("the actuator Jacobian J_q is singular (condition number {condition:e} above 1e12)")]
    SingularJacobian { condition: f64 },
}

/// Where a pose puts every body of the platform, in S; generic so it can be evaluated on time
/// jets (absolute accelerations) and on dual numbers in X (virtual displacements).
struct Poses<S: nalgebra::Scalar> {
    rotation: Matrix3<S>,
    top_centre: Vector3<S>,
    top_origin: Vector3<S>,
    axes: [Vector3<S>; 3],
    lengths: [S; 3],
    lower_centres: [Vector3<S>; 3],
    upper_centres: [Vector3<S>; 3],
}

impl PlatformGeometry {
    pub fn new(p: &Parameters) -> PlatformGeometry {
        let circle = |radius: f64, k: usize| {
            let angle = p.leg_angles_deg[k].to_radians();
            Vector3::new(radius * angle.cos(), radius * angle.sin(), 0.0)
        };
        PlatformGeometry {
            base_joints: std::array::from_fn(|k| circle(p.r_base, k)),
            top_joints: std::array::from_fn(|k| circle(p.r_top, k)),
        }
    }

    fn poses<S: DualNum<Primitive = f64> + Copy>(&self, p: &Parameters, x: [S; 3]) -> Poses<S> {
        let [h, a, b] = x;
        let lift = |v: &Vector3<f64>| v.map(S::from);
        let rotation = rx(a) * ry(b);
        let top_origin = Vector3::new(S::from(0.0), S::from(0.0), h);
        let top_centre = top_origin + rotation * Vector3::new(S::from(0.0), S::from(0.0), S::from(p.top_cg_z));
        let vectors: [Vector3<S>; 3] = std::array::from_fn(|i| top_origin + rotation * lift(&self.top_joints[i]) - lift(&self.base_joints[i]));
        let lengths: [S; 3] = std::array::from_fn(|i| vectors[i].dot(&vectors[i]).sqrt());
        let axes: [Vector3<S>; 3] = std::array::from_fn(|i| vectors[i] / lengths[i]);
        Poses {
            rotation,
            top_centre,
            top_origin,
            axes,
            lengths,
            lower_centres: std::array::from_fn(|i| lift(&self.base_joints[i]) + axes[i] * S::from(p.d_leg_lower)),
            upper_centres: std::array::from_fn(|i| lift(&self.base_joints[i]) + vectors[i] - axes[i] * S::from(p.d_leg_upper)),
        }
    }

    /// Legs and the actuator Jacobian at `x = (h, a, b)` (m, rad).
    pub fn legs(&self, p: &Parameters, x: [f64; 3]) -> Legs {
        let at = self.poses(p, x);
        let mut jacobian = Matrix3::zeros();
        for k in 0..3 {
            let seeded: [Dual64; 3] = std::array::from_fn(|j| Dual64::new(x[j], if j == k { 1.0 } else { 0.0 }));
            let moved = self.poses(p, seeded);
            for i in 0..3 {
                jacobian[(i, k)] = moved.lengths[i].eps;
            }
        }
        Legs {
            vectors: std::array::from_fn(|i| at.axes[i] * at.lengths[i]),
            lengths: at.lengths,
            axes: at.axes,
            jacobian,
        }
    }

    /// Leg forces F_i (N, positive pushing the platforms apart) for platform coordinates `x`
    /// (h, a, b as time jets relative to the deck), the deck's motion, and the gangway's load
    /// on the top platform, by virtual work.
    pub fn leg_forces(&self, p: &Parameters, deck: &DeckMotion, x: [Jet; 3], load: &Wrench) -> Result<([f64; 3], Legs), PlatformError> {
        let x_value = x.map(|j| j.re);
        let legs = self.legs(p, x_value);
        let singular = legs.jacobian.singular_values();
        let condition = singular.max() / singular.min();
        if !(condition <= MAX_CONDITION) {
            return Err(PlatformError::SingularJacobian { condition });
        }

        // Absolute motion: every pose in W, from the deck's motion and the platform's.
        let deck_rotation = deck.rotation();
        let deck_position = deck.position();
        let r_s = value_of(&deck_rotation);
        let moving = self.poses(p, x);
        let absolute_acceleration = |c: &Vector3<Jet>| r_s.transpose() * acceleration_of(&(deck_position + deck_rotation * c));
        let gravity = r_s.transpose() * Vector3::new(0.0, 0.0, -p.g);

        // Applied-plus-inertial wrench of every body, in S: (force, moment about the centre, centre).
        let mut forces: Vec<(Vector3<f64>, Vector3<f64>)> = Vec::with_capacity(7);
        let top_rotation = deck_rotation * moving.rotation;
        let (r, r_dot, r_ddot) = (value_of(&top_rotation), rate_of(&top_rotation), acceleration_of(&top_rotation));
        let omega = vee(&(r_dot * r.transpose()));
        let alpha = vee(&(r_ddot * r.transpose() + r_dot * r_dot.transpose()));
        let inertia = r * Matrix3::from_diagonal(&Vector3::from(p.I_top)) * r.transpose();
        let top_moment = -(inertia * alpha + omega.cross(&(inertia * omega)));
        forces.push((p.m_top * (gravity - absolute_acceleration(&moving.top_centre)), r_s.transpose() * top_moment));
        for i in 0..3 {
            let axis_world = deck_rotation * moving.axes[i];
            let (s, s_ddot) = (value_of(&axis_world), acceleration_of(&axis_world));
            for (centre, mass, transverse) in [
                (&moving.lower_centres[i], p.m_leg_lower, p.I_leg_lower),
                (&moving.upper_centres[i], p.m_leg_upper, p.I_leg_upper),
            ] {
                // A slender part: dH/dt = I·(s × s̈) about its centre of mass.
                let moment = -transverse * s.cross(&s_ddot);
                forces.push((mass * (gravity - absolute_acceleration(centre)), r_s.transpose() * moment));
            }
        }
        let r_st = value_of(&moving.rotation);
        let load_force = r_st * load.force;
        let load_moment = r_st * load.moment;

        // Generalized forces of the bodies for each virtual displacement of X, deck fixed.
        let mut generalized = Vector3::zeros();
        for k in 0..3 {
            let seeded: [Dual64; 3] = std::array::from_fn(|j| Dual64::new(x_value[j], if j == k { 1.0 } else { 0.0 }));
            let virtual_pose = self.poses(p, seeded);
            let rotation_value = virtual_pose.rotation.map(|v| v.re);
            let top_turn = vee(&(virtual_pose.rotation.map(|v| v.eps) * rotation_value.transpose()));
            let displacement = |c: &Vector3<Dual64>| c.map(|v| v.eps);
            let mut work = forces[0].0.dot(&displacement(&virtual_pose.top_centre)) + forces[0].1.dot(&top_turn);
            for i in 0..3 {
                let s = virtual_pose.axes[i].map(|v| v.re);
                let turn = s.cross(&virtual_pose.axes[i].map(|v| v.eps));
                let (lower, upper) = (&forces[1 + 2 * i], &forces[2 + 2 * i]);
                work += lower.0.dot(&displacement(&virtual_pose.lower_centres[i])) + lower.1.dot(&turn);
                work += upper.0.dot(&displacement(&virtual_pose.upper_centres[i])) + upper.1.dot(&turn);
            }
            work += load_force.dot(&displacement(&virtual_pose.top_origin)) + load_moment.dot(&top_turn);
            generalized[k] = work;
        }
        // J_qᵀ·F = −Σ J_kᵀ·W_k.
        let transpose = legs.jacobian.transpose();
        let solution = transpose.lu().solve(&(-generalized)).ok_or(PlatformError::SingularJacobian { condition: f64::INFINITY })?;
        Ok(([solution[0], solution[1], solution[2]], legs))
    }
}
