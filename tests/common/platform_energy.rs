//! The energy in the world W of the stabilising platform's own bodies, written from
//! docs/model.md alone (it shares no code with `src/`): the top platform (mass `m_top`, centre at
//! (0, 0, `top_cg_z`) in T, diagonal inertia `I_top` in T) and each leg's two slender parts (the
//! lower centred `d_leg_lower` from B_i, the upper `d_leg_upper` from T_i, kinetic energy
//! ½·m·|v|² + ½·I·|ṡ|²), with gravity (0, 0, −g) in W. Either kind: the legs are given by their
//! joints. Velocities come from dual numbers in time, so the energy on a dual time τ + ε carries
//! its own exact time derivative in ε.
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual, DualNum};

/// A leg's two joints: B_i in S and T_i in T (m).
pub type Joints = (Vector3<f64>, Vector3<f64>);

/// The 3UPU/UP's joints at angles `leg_angles_deg` on the circles `r_base` (S) and `r_top` (T).
pub fn three_legs(p: &gangway::Parameters) -> Vec<Joints> {
    p.leg_angles_deg
        .iter()
        .map(|angle| {
            let (s, c) = angle.to_radians().sin_cos();
            (Vector3::new(p.r_base * c, p.r_base * s, 0.0), Vector3::new(p.r_top * c, p.r_top * s, 0.0))
        })
        .collect()
}

/// The hexapod's joints for its joint angles on the base and the top circle (rad, one pair a
/// leg, docs/model.md's layout).
pub fn six_legs(p: &gangway::Parameters, angles: impl Iterator<Item = (f64, f64)>) -> Vec<Joints> {
    let point = |angle: f64, r: f64| Vector3::new(r * angle.cos(), r * angle.sin(), 0.0);
    angles.map(|(base, top)| (point(base, p.hex_r_base), point(top, p.hex_r_top))).collect()
}

/// A pose in W moving in time: origin (m) and rotation (body → W) on dual time, whose ε parts
/// are the velocity and Ṙ.
pub type MovingPose<S> = (Vector3<Dual<S>>, Matrix3<Dual<S>>);

/// Kinetic plus potential energy (J) of the top platform and the legs for the deck's pose `deck`
/// and the top platform's `top`, both in W on dual time (value and rate).
pub fn energy<S: DualNum<Primitive = f64> + Copy>(p: &gangway::Parameters, legs: &[Joints], deck: &MovingPose<S>, top: &MovingPose<S>) -> S {
    let lift = |v: &Vector3<f64>| v.map(|x| Dual::from_re(S::from(x)));
    let velocity = |c: &Vector3<Dual<S>>| c.map(|x| x.eps);
    let value = |c: &Vector3<Dual<S>>| c.map(|x| x.re);
    // ½·m·|v|² + m·g·z of a centre of mass c.
    let translational = |m: f64, c: &Vector3<Dual<S>>| {
        let v = velocity(c);
        v.dot(&v) * (0.5 * m) + value(c).z * (m * p.g)
    };
    let (deck_origin, deck_rotation) = deck;
    let (top_origin, top_rotation) = top;
    // The top platform: ω in T from R_Tᵀ·Ṙ_T.
    let centre = top_origin + top_rotation * lift(&Vector3::new(0.0, 0.0, p.top_cg_z));
    let (r, r_dot) = (top_rotation.map(|x| x.re), top_rotation.map(|x| x.eps));
    let omega_hat = r.transpose() * r_dot;
    let omega = Vector3::new(omega_hat[(2, 1)], omega_hat[(0, 2)], omega_hat[(1, 0)]);
    let mut energy = translational(p.m_top, &centre);
    for k in 0..3 {
        energy += omega[k] * omega[k] * (0.5 * p.I_top[k]);
    }
    // The legs, B_i on the deck and T_i on the top platform.
    for (base, tip) in legs {
        let base = deck_origin + deck_rotation * lift(base);
        let tip = top_origin + top_rotation * lift(tip);
        let leg = tip - base;
        let axis = leg / leg.dot(&leg).sqrt();
        let axis_rate = velocity(&axis);
        let turning = axis_rate.dot(&axis_rate) * 0.5;
        energy += translational(p.m_leg_lower, &(base + axis * Dual::from_re(S::from(p.d_leg_lower)))) + turning * p.I_leg_lower;
        energy += translational(p.m_leg_upper, &(tip - axis * Dual::from_re(S::from(p.d_leg_upper)))) + turning * p.I_leg_upper;
    }
    energy
}
