#![allow(dead_code)]
//! Independent Newton–Euler solution for the leg forces of the 3UPU/UP stabilising platform,
//! derived from `docs/model.md` only (cross-check for the virtual-work solver).
//!
//! Conventions: SI units; every vector is expressed in the world frame W (z up, gravity
//! (0, 0, −g)). Time is carried as a hyper-dual number: a scalar x(t) with derivatives ẋ, ẍ is
//! `HyperDual64::new(x, ẋ, ẋ, ẍ)`, so any function of it has its first time derivative in
//! `eps1` and its second in `eps1eps2`. All accelerations are therefore absolute (inertial).
//!
//! Unknowns z (15): F_1..F_3 (actuator thrust, N), f_1..f_3 (force of the top platform on
//! leg i at T_i, N, in W), u_1, u_2 (UP-chain force on the top platform along x_S and y_S, N)
//! and μ (UP-chain moment on the top platform along n = x_S × y_T, N·m).
//!
//! From these reactions follows the power the deck delivers to the machine through its joints
//! (the deck's power, W): at each base joint B_i the force of the deck on leg i,
//! Σ m·(a − g) − f_i over the leg's two parts, times B_i's absolute velocity; through the
//! massless, passive centre chain the power it passes on to the top platform,
//! (u_1·x_S + u_2·y_S)·v_T + μ·n·ω_T with v_T and ω_T T's absolute velocity and angular velocity.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use num_dual::{DualNum, HyperDual64};

type H = HyperDual64;
type V = [H; 3];
type M = [[H; 3]; 3];

/// What the Newton–Euler balances give besides the leg forces.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Leg forces F1..F3 (N, positive = thrust pushing the platforms apart).
    pub legs: [f64; 3],
    /// The legs' extension rates l̇_1..l̇_3 (m/s), from the hyper-dual leg lengths.
    pub leg_rates: [f64; 3],
    /// The power the deck delivers to the machine through the three base joints and the
    /// centre chain (W), from the reactions (see the module documentation).
    pub deck_power: f64,
}

/// Platform parameters (SI). Names follow docs/model.md.
#[derive(Debug, Clone)]
pub struct Geometry {
    pub g: f64,
    pub r_base: f64,
    pub r_top: f64,
    pub leg_angles_deg: [f64; 3],
    pub m_top: f64,
    pub top_cg_z: f64,
    pub i_top: [f64; 3],
    pub m_leg_lower: f64,
    pub d_leg_lower: f64,
    pub i_leg_lower: f64,
    pub m_leg_upper: f64,
    pub d_leg_upper: f64,
    pub i_leg_upper: f64,
}

impl From<&gangway::Parameters> for Geometry {
    /// The parameters of docs/model.md's table that the platform's balances use.
    fn from(p: &gangway::Parameters) -> Geometry {
        Geometry {
            g: p.g,
            r_base: p.r_base,
            r_top: p.r_top,
            leg_angles_deg: p.leg_angles_deg,
            m_top: p.m_top,
            top_cg_z: p.top_cg_z,
            i_top: p.I_top,
            m_leg_lower: p.m_leg_lower,
            d_leg_lower: p.d_leg_lower,
            i_leg_lower: p.I_leg_lower,
            m_leg_upper: p.m_leg_upper,
            d_leg_upper: p.d_leg_upper,
            i_leg_upper: p.I_leg_upper,
        }
    }
}

/// Deck pose in the world W and its time derivatives: [surge, sway, heave, roll, pitch, yaw],
/// R_S = Rz(yaw)·Ry(pitch)·Rx(roll); the rates are plain time derivatives of these six numbers.
#[derive(Debug, Clone)]
pub struct Deck {
    pub pose: [f64; 6],
    pub rate: [f64; 6],
    pub acceleration: [f64; 6],
}

impl From<&gangway::DeckMotion> for Deck {
    fn from(deck: &gangway::DeckMotion) -> Deck {
        Deck { pose: deck.pose, rate: deck.rate, acceleration: deck.acceleration }
    }
}

/// A scalar trajectory x(t) at the current instant as a hyper-dual number (value, ẋ, ẋ, ẍ).
fn traj(x: f64, x_d: f64, x_dd: f64) -> H {
    H::new(x, x_d, x_d, x_dd)
}

/// A time-independent constant.
fn cst(x: f64) -> H {
    H::from_re(x)
}

/// Rotation about x by angle `a` (rad).
fn rot_x(a: H) -> M {
    let (s, c, o, z) = (a.sin(), a.cos(), cst(1.0), cst(0.0));
    [[o, z, z], [z, c, -s], [z, s, c]]
}

/// Rotation about y by angle `b` (rad).
fn rot_y(b: H) -> M {
    let (s, c, o, z) = (b.sin(), b.cos(), cst(1.0), cst(0.0));
    [[c, z, s], [z, o, z], [-s, z, c]]
}

/// Rotation about z by angle `y` (rad).
fn rot_z(y: H) -> M {
    let (s, c, o, z) = (y.sin(), y.cos(), cst(1.0), cst(0.0));
    [[c, -s, z], [s, c, z], [z, z, o]]
}

/// Matrix product of two hyper-dual 3×3 matrices.
fn mat_mul(a: &M, b: &M) -> M {
    let mut r = [[cst(0.0); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                r[i][j] = r[i][j] + a[i][k] * b[k][j];
            }
        }
    }
    r
}

/// Matrix–vector product (hyper-dual).
fn mat_vec(a: &M, v: &V) -> V {
    let mut r = [cst(0.0); 3];
    for i in 0..3 {
        for k in 0..3 {
            r[i] = r[i] + a[i][k] * v[k];
        }
    }
    r
}

fn v_add(a: &V, b: &V) -> V {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn v_sub(a: &V, b: &V) -> V {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn v_scale(a: &V, s: H) -> V {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn v_dot(a: &V, b: &V) -> H {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Component `k` of a hyper-dual scalar: 0 = value, 1 = first, 2 = second time derivative.
fn part(x: &H, k: usize) -> f64 {
    match k {
        0 => x.re,
        1 => x.eps1,
        _ => x.eps1eps2,
    }
}

/// Value (k = 0), velocity (k = 1) or acceleration (k = 2) of a hyper-dual vector.
fn part_v(v: &V, k: usize) -> Vector3<f64> {
    Vector3::new(part(&v[0], k), part(&v[1], k), part(&v[2], k))
}

/// R (k = 0), Ṙ (k = 1) or R̈ (k = 2) of a hyper-dual rotation matrix.
fn part_m(m: &M, k: usize) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| part(&m[i][j], k))
}

/// Axial vector of the skew-symmetric part of a 3×3 matrix.
fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Absolute angular velocity ω = vee(Ṙ·Rᵀ) (rad/s) and angular acceleration
/// α = vee(R̈·Rᵀ + Ṙ·Ṙᵀ) (rad/s²), both in W, of a rotation R(t) from a body frame to W.
fn angular_rates(r: &M) -> (Vector3<f64>, Vector3<f64>) {
    let (r0, r1, r2) = (part_m(r, 0), part_m(r, 1), part_m(r, 2));
    let omega = vee(&(r1 * r0.transpose()));
    let alpha = vee(&(r2 * r0.transpose() + r1 * r1.transpose()));
    (omega, alpha)
}

/// An orthonormal pair (e1, e2), both perpendicular to the unit vector `s`.
fn perpendicular_pair(s: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let (ax, ay, az) = (s.x.abs(), s.y.abs(), s.z.abs());
    let helper = if ax <= ay && ax <= az {
        Vector3::x()
    } else if ay <= az {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = s.cross(&helper).normalize();
    let e2 = s.cross(&e1);
    (e1, e2)
}

/// Leg forces F1..F3 (N, positive = thrust pushing the platforms apart) for platform coordinates
/// x = (h, a, b) with first and second time derivatives (relative to the deck), and the
/// gangway's load on the top platform: force and moment about the T origin, both expressed in T.
pub fn leg_forces(
    geometry: &Geometry,
    deck: &Deck,
    x: [f64; 3],
    x_d: [f64; 3],
    x_dd: [f64; 3],
    load_force_t: [f64; 3],
    load_moment_t: [f64; 3],
) -> [f64; 3] {
    solve(geometry, deck, x, x_d, x_dd, load_force_t, load_moment_t).legs
}

/// The Newton–Euler balances of [`leg_forces`] solved, with the legs' rates and the deck's power.
pub fn solve(
    geometry: &Geometry,
    deck: &Deck,
    x: [f64; 3],
    x_d: [f64; 3],
    x_dd: [f64; 3],
    load_force_t: [f64; 3],
    load_moment_t: [f64; 3],
) -> Solution {
    let geo = geometry;
    let q: Vec<H> = (0..6)
        .map(|k| traj(deck.pose[k], deck.rate[k], deck.acceleration[k]))
        .collect();
    // Deck S in W.
    let p_s: V = [q[0], q[1], q[2]];
    let r_s = mat_mul(&mat_mul(&rot_z(q[5]), &rot_y(q[4])), &rot_x(q[3]));
    // Top platform T in S, then in W.
    let h = traj(x[0], x_d[0], x_dd[0]);
    let a = traj(x[1], x_d[1], x_dd[1]);
    let b = traj(x[2], x_d[2], x_dd[2]);
    let r_t = mat_mul(&r_s, &mat_mul(&rot_x(a), &rot_y(b)));
    let p_t = v_add(&p_s, &mat_vec(&r_s, &[cst(0.0), cst(0.0), h]));
    let p_t0 = part_v(&p_t, 0);

    let gravity = Vector3::new(0.0, 0.0, -geo.g);
    let mut lhs = SMatrix::<f64, 15, 15>::zeros();
    let mut rhs = SVector::<f64, 15>::zeros();
    let (m_l, m_u) = (geo.m_leg_lower, geo.m_leg_upper);
    // Per leg: its rate (m/s), B_i's absolute velocity (m/s, in W) and Σ m·(a − g) over its two
    // parts (N, in W), for the deck's power once the end forces are known.
    let mut leg_rates = [0.0; 3];
    let mut base_velocities = [Vector3::zeros(); 3];
    let mut leg_inertial_forces = [Vector3::zeros(); 3];

    for i in 0..3 {
        let th = geo.leg_angles_deg[i].to_radians();
        let (ct, st) = (th.cos(), th.sin());
        // First column of f_i in the unknown vector.
        let col_f = 3 + 3 * i;
        // Joint points: B_i in S, T_i in T, both mapped to W.
        let b_s = [cst(geo.r_base * ct), cst(geo.r_base * st), cst(0.0)];
        let t_t = [cst(geo.r_top * ct), cst(geo.r_top * st), cst(0.0)];
        let b_w = v_add(&p_s, &mat_vec(&r_s, &b_s));
        let t_w = v_add(&p_t, &mat_vec(&r_t, &t_t));
        let l_vec = v_sub(&t_w, &b_w);
        let len = v_dot(&l_vec, &l_vec).sqrt();
        let s = v_scale(&l_vec, cst(1.0) / len); // absolute unit axis, B_i -> T_i
        let com_lower = v_add(&b_w, &v_scale(&s, cst(geo.d_leg_lower)));
        let com_upper = v_sub(&t_w, &v_scale(&s, cst(geo.d_leg_upper)));

        let (s0, s_dd) = (part_v(&s, 0), part_v(&s, 2));
        let (b0, l0) = (part_v(&b_w, 0), part_v(&l_vec, 0));
        // "Inertial minus gravity" accelerations of the two part centres of mass (m/s²).
        let acc_lower = part_v(&com_lower, 2) - gravity;
        let acc_upper = part_v(&com_upper, 2) - gravity;
        leg_rates[i] = len.eps1;
        base_velocities[i] = part_v(&b_w, 1);
        leg_inertial_forces[i] = acc_lower * m_l + acc_upper * m_u;
        let rel_lower = part_v(&com_lower, 0) - b0;
        let rel_upper = part_v(&com_upper, 0) - b0;
        // Whole leg about B_i: L × f_i = Σ (c − B) × m (a − g) + Σ I s × s̈  (N·m, in W).
        let moment_b = rel_lower.cross(&acc_lower) * m_l
            + rel_upper.cross(&acc_upper) * m_u
            + s0.cross(&s_dd) * (geo.i_leg_lower + geo.i_leg_upper);
        let (e1, e2) = perpendicular_pair(&s0);
        for (row, e) in [(3 * i, e1), (3 * i + 1, e2)] {
            // e · (L × f) = (e × L) · f
            let coeff = e.cross(&l0);
            for k in 0..3 {
                lhs[(row, col_f + k)] = coeff[k];
            }
            rhs[row] = e.dot(&moment_b);
        }
        // Upper part along s: F_i + s · f_i = m_u s · (a_u − g).
        let row = 3 * i + 2;
        lhs[(row, i)] = 1.0;
        for k in 0..3 {
            lhs[(row, col_f + k)] = s0[k];
        }
        rhs[row] = m_u * s0.dot(&acc_upper);
        // Top platform receives −f_i at T_i: force rows 9..12, moment (about T origin) rows 12..15.
        let r_i = part_v(&t_w, 0) - p_t0;
        let r_cross = r_i.cross_matrix();
        for j in 0..3 {
            for k in 0..3 {
                lhs[(9 + j, col_f + k)] = if j == k { -1.0 } else { 0.0 };
                lhs[(12 + j, col_f + k)] = -r_cross[(j, k)];
            }
        }
    }

    // Top platform Newton–Euler about the T origin (in W).
    let r_s0 = part_m(&r_s, 0);
    let r_t0 = part_m(&r_t, 0);
    let x_s: Vector3<f64> = r_s0.column(0).into_owned();
    let y_s: Vector3<f64> = r_s0.column(1).into_owned();
    let y_t: Vector3<f64> = r_t0.column(1).into_owned();
    let n = x_s.cross(&y_t); // UP-chain moment axis, ⟂ both universal-joint axes
    let cg_t = [cst(0.0), cst(0.0), cst(geo.top_cg_z)];
    let cg_w = v_add(&p_t, &mat_vec(&r_t, &cg_t));
    let acc_cg = part_v(&cg_w, 2) - gravity;
    let rel_cg = part_v(&cg_w, 0) - p_t0;
    let (omega, alpha) = angular_rates(&r_t);
    let i_w = r_t0 * Matrix3::from_diagonal(&Vector3::from(geo.i_top)) * r_t0.transpose();
    let f_load = r_t0 * Vector3::from(load_force_t);
    let m_load = r_t0 * Vector3::from(load_moment_t);
    // −Σf + u1 x_S + u2 y_S + F_load + m g = m a_cg
    let force_rhs = acc_cg * geo.m_top - f_load;
    // Σ r_i × (−f_i) + μ n + M_load + (c − p) × m g = (c − p) × m a_cg + I α + ω × I ω
    let moment_rhs =
        rel_cg.cross(&acc_cg) * geo.m_top + i_w * alpha + omega.cross(&(i_w * omega)) - m_load;
    for j in 0..3 {
        lhs[(9 + j, 12)] = x_s[j];
        lhs[(9 + j, 13)] = y_s[j];
        lhs[(12 + j, 14)] = n[j];
        rhs[9 + j] = force_rhs[j];
        rhs[12 + j] = moment_rhs[j];
    }

    let z = lhs
        .lu()
        .solve(&rhs)
        .expect("Newton–Euler system is singular (platform at a singular configuration)");

    // The deck's power: the deck's force on each leg at B_i, Σ m·(a − g) − f_i, times B_i's
    // velocity; and what the massless centre chain passes on to T.
    let mut deck_power = 0.0;
    for i in 0..3 {
        let f_i = Vector3::new(z[3 + 3 * i], z[4 + 3 * i], z[5 + 3 * i]);
        deck_power += (leg_inertial_forces[i] - f_i).dot(&base_velocities[i]);
    }
    let chain_force = x_s * z[12] + y_s * z[13];
    deck_power += chain_force.dot(&part_v(&p_t, 1)) + z[14] * n.dot(&omega);
    Solution { legs: [z[0], z[1], z[2]], leg_rates, deck_power }
}
