//! An independent evaluation of the gangway's energies, written from docs/model.md alone (it shares
//! no code or model file with the generator): the six bodies on a top platform whose pose in the
//! world is `p0(τ) + R0(τ)·(δx + Rz(δψ)·Rx(δφ)·Ry(δθ)·r)`, a prescribed motion in time τ followed
//! by six local coordinates, with velocities and angular velocities obtained by differentiating
//! positions and rotation matrices with dual numbers. Coordinates are
//! `[γ, α, l5, l_pp, δx, δy, δz, δφ, δθ, δψ, τ]`.
#![allow(dead_code)]

use ::gangway::generated::gangway::Parameters;
use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual, DualNum};

fn c<S: DualNum<Primitive = f64> + Copy>(x: f64) -> S {
    S::from(x)
}

fn rx<S: DualNum<Primitive = f64> + Copy>(a: S) -> Matrix3<S> {
    let (s, co) = (a.sin(), a.cos());
    let (o, l) = (c::<S>(0.0), c::<S>(1.0));
    Matrix3::new(l, o, o, o, co, -s, o, s, co)
}

fn ry<S: DualNum<Primitive = f64> + Copy>(a: S) -> Matrix3<S> {
    let (s, co) = (a.sin(), a.cos());
    let (o, l) = (c::<S>(0.0), c::<S>(1.0));
    Matrix3::new(co, o, s, o, l, o, -s, o, co)
}

fn rz<S: DualNum<Primitive = f64> + Copy>(a: S) -> Matrix3<S> {
    let (s, co) = (a.sin(), a.cos());
    let (o, l) = (c::<S>(0.0), c::<S>(1.0));
    Matrix3::new(co, -s, o, s, co, o, o, o, l)
}

/// A prescribed motion of the top platform in the world: a deck whose surge, sway, heave (m) and
/// roll, pitch, yaw (rad, R_S = Rz(yaw)·Ry(pitch)·Rx(roll)) are each
/// `amplitude·sin(frequency·τ + phase)`, and on it the platform at `(0, 0, h)` with
/// `R_ST = Rx(a)·Ry(b)`, where h, a, b are `centre + amplitude·sin(frequency·τ + phase)`, or a and
/// b level the platform (docs/model.md: b = asin(v_x), a = atan2(−v_y, v_z), v = R_Sᵀ·z). With the
/// platform terms zero, T is the deck itself.
#[derive(Clone, Copy, Debug, Default)]
pub struct BaseTrajectory {
    pub amplitude: [f64; 6],
    pub frequency: [f64; 6],
    pub phase: [f64; 6],
    /// `[h, a, b]`: centre, amplitude, frequency, phase.
    pub platform: [[f64; 4]; 3],
    pub levelled: bool,
}

impl BaseTrajectory {
    pub fn still() -> BaseTrajectory {
        BaseTrajectory::default()
    }

    /// Position p0 (m) and orientation R0 of the top platform in the world at time `tau`.
    pub fn pose<S: DualNum<Primitive = f64> + Copy>(&self, tau: S) -> (Vector3<S>, Matrix3<S>) {
        let value = |k: usize| (tau * self.frequency[k] + self.phase[k]).sin() * self.amplitude[k];
        let deck_position = Vector3::new(value(0), value(1), value(2));
        let deck_rotation = rz(value(5)) * ry(value(4)) * rx(value(3));
        let stage = |k: usize| {
            let [centre, amplitude, frequency, phase] = self.platform[k];
            (tau * frequency + phase).sin() * amplitude + centre
        };
        let (a, b) = if self.levelled {
            let v = deck_rotation.transpose() * Vector3::new(c(0.0), c(0.0), c(1.0));
            ((-v.y).atan2(v.z), v.x.asin())
        } else {
            (stage(1), stage(2))
        };
        let position = deck_position + deck_rotation * Vector3::new(c(0.0), c(0.0), stage(0));
        (position, deck_rotation * rx(a) * ry(b))
    }

    /// The deck's six coordinates with their first and second derivatives at time `tau`.
    pub fn deck(&self, tau: f64) -> [[f64; 3]; 6] {
        std::array::from_fn(|k| {
            let (a, w, (s, co)) = (self.amplitude[k], self.frequency[k], (self.frequency[k] * tau + self.phase[k]).sin_cos());
            [a * s, a * w * co, -a * w * w * s]
        })
    }

    /// h, a, b of the platform stage with their derivatives at time `tau` (a, b unused when levelled).
    pub fn stage(&self, tau: f64) -> [[f64; 3]; 3] {
        std::array::from_fn(|k| {
            let [centre, a, w, phase] = self.platform[k];
            let (s, co) = (w * tau + phase).sin_cos();
            [centre + a * s, a * w * co, -a * w * w * s]
        })
    }
}

/// A prescribed motion of the top platform T in the world: T's origin (m) and orientation
/// (T → W) at time `tau` (s), on any scalar, so that dual numbers in τ carry its derivatives.
/// [`BaseTrajectory`] is one; a test may bring its own (a hexapod's pose, a held platform).
pub trait TopPlatformMotion {
    fn pose<S: DualNum<Primitive = f64> + Copy>(&self, tau: S) -> (Vector3<S>, Matrix3<S>);
}

impl TopPlatformMotion for BaseTrajectory {
    fn pose<S: DualNum<Primitive = f64> + Copy>(&self, tau: S) -> (Vector3<S>, Matrix3<S>) {
        BaseTrajectory::pose(self, tau)
    }
}

/// Pose of every body in the world at coordinates `q` (see the module documentation).
pub struct Bodies<S: nalgebra::Scalar> {
    /// Centres of mass: slewing base, main arm, telescopic arm, person, barrel, rod (m).
    pub centres: [Vector3<S>; 6],
    /// Orientations of the slewing base, main arm, telescopic arm and person.
    pub rotations: [Matrix3<S>; 4],
    /// Axis of the luffing cylinder (unit).
    pub cylinder_axis: Vector3<S>,
}

pub fn bodies<S: DualNum<Primitive = f64> + Copy>(p: &Parameters<f64>, base: &impl TopPlatformMotion, q: &[S; 11]) -> Bodies<S> {
    let (gamma, alpha, l5, l_pp) = (q[0], q[1], q[2], q[3]);
    let (platform_position, platform_rotation) = base.pose(q[10]);
    let base_rotation = platform_rotation * rz(q[9]) * rx(q[7]) * ry(q[8]);
    let base_translation = platform_position + platform_rotation * Vector3::new(q[4], q[5], q[6]);
    let place = |r: Vector3<S>| base_translation + base_rotation * r;
    let e = Vector3::new(alpha.cos() * gamma.cos(), alpha.cos() * gamma.sin(), alpha.sin());
    let pitch_axis = Vector3::new(c(0.0), c(0.0), c(p.h_b));
    let horizontal = Vector3::new(gamma.cos(), gamma.sin(), c(0.0));
    let up = Vector3::new(c(0.0), c(0.0), c(1.0));
    let direction = |angle: S| horizontal * angle.cos() + up * angle.sin();
    let c0 = pitch_axis + direction(c(p.psi_c)) * c::<S>(p.l_b1);
    let c1 = pitch_axis + direction(alpha + p.psi_c + p.sigma) * c::<S>(p.l_b2);
    let span = c1 - c0;
    // The cylinder length as the norm of C1 − C0 (docs/model.md gives the law-of-cosines form).
    let length = (span.dot(&span)).sqrt();
    let axis = span / length;
    let arm_rotation = rz(gamma) * ry(-alpha);
    Bodies {
        centres: [
            place(Vector3::new(c(0.0), c(0.0), c(p.z_slew))),
            place(pitch_axis + e * c::<S>(p.l_m1)),
            place(pitch_axis + e * (l5 - p.l_m2)),
            place(pitch_axis + e * l_pp),
            place(c0 + axis * c::<S>(p.d_cyl_barrel)),
            place(c1 - axis * c::<S>(p.d_cyl_rod)),
        ],
        rotations: [base_rotation * rz(gamma), base_rotation * arm_rotation, base_rotation * arm_rotation, base_rotation * arm_rotation],
        cylinder_axis: base_rotation * axis,
    }
}

/// Kinetic energy (J) at positions `q` and rates `qd`, for the person's mass `m_pp` (kg).
pub fn kinetic_energy<S: DualNum<Primitive = f64> + Copy>(
    p: &Parameters<f64>,
    base: &impl TopPlatformMotion,
    m_pp: f64,
    q: &[S; 11],
    qd: &[S; 11],
) -> S {
    // Positions moving along the rates: the ε part of every pose is its time derivative.
    let moving: [Dual<S>; 11] = std::array::from_fn(|i| Dual::new(q[i], qd[i]));
    let b = bodies(p, base, &moving);
    let masses = [p.m_slew, p.m_main, p.m_tele, m_pp, p.m_cyl_barrel, p.m_cyl_rod];
    let inertias = [p.I_slew, p.I_main, p.I_tele, p.I_pp];
    let mut energy = c::<S>(0.0);
    for (centre, mass) in b.centres.iter().zip(masses) {
        let velocity = centre.map(|x| x.eps);
        energy += velocity.dot(&velocity) * (0.5 * mass);
    }
    for (rotation, inertia) in b.rotations.iter().zip(inertias) {
        let (r, r_dot) = (rotation.map(|x| x.re), rotation.map(|x| x.eps));
        let omega_hat = r.transpose() * r_dot;
        let omega = Vector3::new(omega_hat[(2, 1)], omega_hat[(0, 2)], omega_hat[(1, 0)]);
        for k in 0..3 {
            energy += omega[k] * omega[k] * (0.5 * inertia[k]);
        }
    }
    let axis_rate = b.cylinder_axis.map(|x| x.eps);
    energy += axis_rate.dot(&axis_rate) * (0.5 * (p.I_cyl_barrel + p.I_cyl_rod));
    energy
}

/// Potential energy (J) of gravity `gravity` (m/s², in the world frame).
pub fn potential_energy<S: DualNum<Primitive = f64> + Copy>(
    p: &Parameters<f64>,
    base: &impl TopPlatformMotion,
    m_pp: f64,
    gravity: [f64; 3],
    q: &[S; 11],
) -> S {
    let b = bodies(p, base, q);
    let masses = [p.m_slew, p.m_main, p.m_tele, m_pp, p.m_cyl_barrel, p.m_cyl_rod];
    let g = Vector3::new(c::<S>(gravity[0]), c(gravity[1]), c(gravity[2]));
    let mut energy = c::<S>(0.0);
    for (centre, mass) in b.centres.iter().zip(masses) {
        energy -= g.dot(centre) * mass;
    }
    energy
}
