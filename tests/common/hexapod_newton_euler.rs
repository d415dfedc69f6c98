#![allow(dead_code)]
//! Independent Newton–Euler solution for the six leg forces of the 6-UPS hexapod, derived from
//! `docs/model.md` only (cross-check for the virtual-work solver; it shares no code with it).
//!
//! Conventions: SI units; every vector is expressed in the world frame W (z up, gravity
//! (0, 0, −g)). Time is carried as a hyper-dual number: a scalar x(t) with derivatives ẋ, ẍ is
//! `HyperDual64::new(x, ẋ, ẋ, ẍ)`, so any function of it has its first time derivative in
//! `eps1` and its second in `eps1eps2`; every acceleration is absolute (inertial).
//!
//! Unknowns z (24): F_1..F_6 (actuator thrust, N), then f_1..f_6 (force of the top platform on
//! leg i at its top joint T_i, N, in W). Equations: per leg, the whole leg's moment balance about
//! its base joint B_i across the axis (2) and the upper part's force balance along the axis (1);
//! then the top platform's force (3) and moment (3) balances with the six end forces.
//!
//! From the end forces follows the power the deck delivers to the machine through its six base
//! joints (the deck's power, W): at each B_i the force of the deck on leg i, Σ m·(a − g) − f_i
//! over the leg's two parts, times B_i's absolute velocity.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use num_dual::{DualNum, HyperDual64};

type H = HyperDual64;
type V = [H; 3];
type M = [[H; 3]; 3];

/// What the Newton–Euler balances give besides the leg forces.
#[derive(Debug, Clone)]
pub struct Solution {
    /// Leg forces F1..F6 (N, positive = thrust pushing the platforms apart).
    pub legs: [f64; 6],
    /// The legs' extension rates l̇_1..l̇_6 (m/s), from the hyper-dual leg lengths.
    pub leg_rates: [f64; 6],
    /// The power the deck delivers to the machine through the six base joints (W), from the
    /// reactions (see the module documentation).
    pub deck_power: f64,
}

/// The hexapod's parameters (SI; angles in degrees where the name says so). Names follow
/// docs/model.md.
#[derive(Debug, Clone)]
pub struct Hexapod {
    pub g: f64,
    pub hex_r_base: f64,
    pub hex_r_top: f64,
    pub hex_beta_base_deg: f64,
    pub hex_beta_top_deg: f64,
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

impl From<&gangway::Parameters> for Hexapod {
    /// The parameters of docs/model.md's table that the hexapod's balances use.
    fn from(p: &gangway::Parameters) -> Hexapod {
        Hexapod {
            g: p.g,
            hex_r_base: p.hex_r_base,
            hex_r_top: p.hex_r_top,
            hex_beta_base_deg: p.hex_beta_base_deg,
            hex_beta_top_deg: p.hex_beta_top_deg,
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

/// Deck pose in W and its time derivatives: [surge, sway, heave, roll, pitch, yaw] with
/// R_S = Rz(yaw)·Ry(pitch)·Rx(roll); the rates are time derivatives of these six numbers.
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

/// Where the top platform T is.
#[derive(Debug, Clone)]
pub enum Top {
    /// Relative to the deck: X = (tx, ty, h, a, b, c), origin (tx, ty, h) in S,
    /// R_ST = Rz(c)·Rx(a)·Ry(b), with first and second time derivatives.
    InDeck { x: [f64; 6], x_d: [f64; 6], x_dd: [f64; 6] },
    /// Still in the world at (0, 0, h0) with W's axes.
    HeldInWorld { h0: f64 },
}

fn traj(x: f64, x_d: f64, x_dd: f64) -> H {
    H::new(x, x_d, x_d, x_dd)
}

fn cst(x: f64) -> H {
    H::from_re(x)
}

fn rot_x(a: H) -> M {
    let (s, c, o, z) = (a.sin(), a.cos(), cst(1.0), cst(0.0));
    [[o, z, z], [z, c, -s], [z, s, c]]
}

fn rot_y(b: H) -> M {
    let (s, c, o, z) = (b.sin(), b.cos(), cst(1.0), cst(0.0));
    [[c, z, s], [z, o, z], [-s, z, c]]
}

fn rot_z(y: H) -> M {
    let (s, c, o, z) = (y.sin(), y.cos(), cst(1.0), cst(0.0));
    [[c, -s, z], [s, c, z], [z, z, o]]
}

fn identity() -> M {
    let (o, z) = (cst(1.0), cst(0.0));
    [[o, z, z], [z, o, z], [z, z, o]]
}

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

/// Value (k = 0), first (1) or second (2) time derivative of a hyper-dual vector.
fn part_v(v: &V, k: usize) -> Vector3<f64> {
    let part = |x: &H| match k {
        0 => x.re,
        1 => x.eps1,
        _ => x.eps1eps2,
    };
    Vector3::new(part(&v[0]), part(&v[1]), part(&v[2]))
}

fn part_m(m: &M, k: usize) -> Matrix3<f64> {
    Matrix3::from_fn(|i, j| part_v(&m[i], k)[j])
}

fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(0.5 * (m[(2, 1)] - m[(1, 2)]), 0.5 * (m[(0, 2)] - m[(2, 0)]), 0.5 * (m[(1, 0)] - m[(0, 1)]))
}

/// Absolute angular velocity and acceleration (in W) of a rotation R(t) from a body frame to W.
fn angular_rates(r: &M) -> (Vector3<f64>, Vector3<f64>) {
    let (r0, r1, r2) = (part_m(r, 0), part_m(r, 1), part_m(r, 2));
    (vee(&(r1 * r0.transpose())), vee(&(r2 * r0.transpose() + r1 * r1.transpose())))
}

/// Two unit vectors perpendicular to the unit vector `s` and to each other.
fn perpendicular_pair(s: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if s.x.abs() <= s.y.abs() && s.x.abs() <= s.z.abs() {
        Vector3::x()
    } else if s.y.abs() <= s.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let e1 = s.cross(&helper).normalize();
    (e1, s.cross(&e1))
}

/// The joint angles of leg i (0-based) on the base and the top circle (rad), docs/model.md's
/// layout: pair k = i / 2, member j = i % 2.
pub fn joint_angles(geo: &Hexapod, i: usize) -> (f64, f64) {
    let (k, j) = ((i / 2) as f64, (i % 2) as f64);
    let base = 120.0 * k + (2.0 * j - 1.0) * geo.hex_beta_base_deg / 2.0;
    let top = 120.0 * k + (2.0 * j - 1.0) * (60.0 - geo.hex_beta_top_deg / 2.0);
    (base.to_radians(), top.to_radians())
}

/// Leg forces F1..F6 (N, positive = thrust pushing the platforms apart) for the deck's motion,
/// the top platform's pose `top`, and the gangway's load on the top platform: force and moment
/// about the T origin, both expressed in T.
pub fn leg_forces(geo: &Hexapod, deck: &Deck, top: &Top, load_force_t: [f64; 3], load_moment_t: [f64; 3]) -> [f64; 6] {
    solve(geo, deck, top, load_force_t, load_moment_t).legs
}

/// The Newton–Euler balances of [`leg_forces`] solved, with the legs' rates and the deck's power.
pub fn solve(geo: &Hexapod, deck: &Deck, top: &Top, load_force_t: [f64; 3], load_moment_t: [f64; 3]) -> Solution {
    let q: Vec<H> = (0..6).map(|k| traj(deck.pose[k], deck.rate[k], deck.acceleration[k])).collect();
    let p_s: V = [q[0], q[1], q[2]];
    let r_s = mat_mul(&mat_mul(&rot_z(q[5]), &rot_y(q[4])), &rot_x(q[3]));
    let (p_t, r_t) = match top {
        Top::InDeck { x, x_d, x_dd } => {
            let c: Vec<H> = (0..6).map(|k| traj(x[k], x_d[k], x_dd[k])).collect();
            let r_st = mat_mul(&mat_mul(&rot_z(c[5]), &rot_x(c[3])), &rot_y(c[4]));
            (v_add(&p_s, &mat_vec(&r_s, &[c[0], c[1], c[2]])), mat_mul(&r_s, &r_st))
        }
        Top::HeldInWorld { h0 } => ([cst(0.0), cst(0.0), cst(*h0)], identity()),
    };
    let p_t0 = part_v(&p_t, 0);
    let gravity = Vector3::new(0.0, 0.0, -geo.g);
    let mut lhs = SMatrix::<f64, 24, 24>::zeros();
    let mut rhs = SVector::<f64, 24>::zeros();
    let (m_l, m_u) = (geo.m_leg_lower, geo.m_leg_upper);
    // Per leg: its rate (m/s), B_i's absolute velocity (m/s, in W) and Σ m·(a − g) over its two
    // parts (N, in W), for the deck's power once the end forces are known.
    let mut leg_rates = [0.0; 6];
    let mut base_velocities = [Vector3::zeros(); 6];
    let mut leg_inertial_forces = [Vector3::zeros(); 6];

    for i in 0..6 {
        let (theta_b, theta_t) = joint_angles(geo, i);
        let col_f = 6 + 3 * i;
        let b_s = [cst(geo.hex_r_base * theta_b.cos()), cst(geo.hex_r_base * theta_b.sin()), cst(0.0)];
        let t_t = [cst(geo.hex_r_top * theta_t.cos()), cst(geo.hex_r_top * theta_t.sin()), cst(0.0)];
        let b_w = v_add(&p_s, &mat_vec(&r_s, &b_s));
        let t_w = v_add(&p_t, &mat_vec(&r_t, &t_t));
        let l_vec = v_sub(&t_w, &b_w);
        let len = v_dot(&l_vec, &l_vec).sqrt();
        let s = v_scale(&l_vec, cst(1.0) / len);
        let com_lower = v_add(&b_w, &v_scale(&s, cst(geo.d_leg_lower)));
        let com_upper = v_sub(&t_w, &v_scale(&s, cst(geo.d_leg_upper)));
        let (s0, s_dd) = (part_v(&s, 0), part_v(&s, 2));
        let (b0, l0) = (part_v(&b_w, 0), part_v(&l_vec, 0));
        let acc_lower = part_v(&com_lower, 2) - gravity;
        let acc_upper = part_v(&com_upper, 2) - gravity;
        leg_rates[i] = len.eps1;
        base_velocities[i] = part_v(&b_w, 1);
        leg_inertial_forces[i] = acc_lower * m_l + acc_upper * m_u;
        // Whole leg about B_i: L × f_i = Σ (c − B) × m (a − g) + Σ I s × s̈.
        let moment_b = (part_v(&com_lower, 0) - b0).cross(&acc_lower) * m_l
            + (part_v(&com_upper, 0) - b0).cross(&acc_upper) * m_u
            + s0.cross(&s_dd) * (geo.i_leg_lower + geo.i_leg_upper);
        let (e1, e2) = perpendicular_pair(&s0);
        for (row, e) in [(3 * i, e1), (3 * i + 1, e2)] {
            let coefficient = e.cross(&l0); // e · (L × f) = (e × L) · f
            for k in 0..3 {
                lhs[(row, col_f + k)] = coefficient[k];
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
        // The top platform receives −f_i at T_i: force rows 18..21, moment rows 21..24.
        let arm = (part_v(&t_w, 0) - p_t0).cross_matrix();
        for j in 0..3 {
            for k in 0..3 {
                lhs[(18 + j, col_f + k)] = if j == k { -1.0 } else { 0.0 };
                lhs[(21 + j, col_f + k)] = -arm[(j, k)];
            }
        }
    }

    // The top platform about its origin (in W).
    let r_t0 = part_m(&r_t, 0);
    let cg_w = v_add(&p_t, &mat_vec(&r_t, &[cst(0.0), cst(0.0), cst(geo.top_cg_z)]));
    let acc_cg = part_v(&cg_w, 2) - gravity;
    let rel_cg = part_v(&cg_w, 0) - p_t0;
    let (omega, alpha) = angular_rates(&r_t);
    let inertia = r_t0 * Matrix3::from_diagonal(&Vector3::from(geo.i_top)) * r_t0.transpose();
    let f_load = r_t0 * Vector3::from(load_force_t);
    let m_load = r_t0 * Vector3::from(load_moment_t);
    // −Σ f + F_load + m g = m a_cg
    let force_rhs = acc_cg * geo.m_top - f_load;
    // Σ r_i × (−f_i) + M_load + (c − p) × m g = (c − p) × m a_cg + I α + ω × I ω
    let moment_rhs = rel_cg.cross(&acc_cg) * geo.m_top + inertia * alpha + omega.cross(&(inertia * omega)) - m_load;
    for j in 0..3 {
        rhs[18 + j] = force_rhs[j];
        rhs[21 + j] = moment_rhs[j];
    }
    let z = lhs.lu().solve(&rhs).expect("the Newton–Euler system is singular (a singular pose)");
    // The deck's power: the deck's force on each leg at B_i, Σ m·(a − g) − f_i, times B_i's velocity.
    let deck_power = (0..6)
        .map(|i| (leg_inertial_forces[i] - Vector3::new(z[6 + 3 * i], z[7 + 3 * i], z[8 + 3 * i])).dot(&base_velocities[i]))
        .sum();
    Solution { legs: [z[0], z[1], z[2], z[3], z[4], z[5]], leg_rates, deck_power }
}
