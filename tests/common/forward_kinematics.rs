//! The machine's forward kinematics written from docs/model.md's definitions alone (it shares no code
//! with `src/`): the deck pose in W, the T origin `(0, 0, h)` in S and `R_ST = Rx(a)·Ry(b)`, the
//! pitch axis `P_b = (0, 0, h_b)` in T and the tip `P_b + l5·e_arm`. Any scalar: plain numbers,
//! or hyper-dual numbers in time for the T origin's velocity and acceleration.
#![allow(dead_code)]

use nalgebra::{Matrix3, Vector3};
use num_dual::{DualNum, HyperDual64};

fn rx<S: DualNum<Primitive = f64> + Copy>(angle: S) -> Matrix3<S> {
    let (s, c) = (angle.sin(), angle.cos());
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(l, o, o, o, c, -s, o, s, c)
}

fn ry<S: DualNum<Primitive = f64> + Copy>(angle: S) -> Matrix3<S> {
    let (s, c) = (angle.sin(), angle.cos());
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(c, o, s, o, l, o, -s, o, c)
}

fn rz<S: DualNum<Primitive = f64> + Copy>(angle: S) -> Matrix3<S> {
    let (s, c) = (angle.sin(), angle.cos());
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(c, -s, o, s, c, o, o, o, l)
}

/// The deck S in W: position (surge, sway, heave) and `R_S = Rz(yaw)·Ry(pitch)·Rx(roll)`, from
/// `pose = [surge, sway, heave, roll, pitch, yaw]`.
pub fn deck_pose<S: DualNum<Primitive = f64> + Copy>(pose: &[S; 6]) -> (Vector3<S>, Matrix3<S>) {
    (Vector3::new(pose[0], pose[1], pose[2]), rz(pose[5]) * ry(pose[4]) * rx(pose[3]))
}

/// The levelling angles of docs/model.md: `v = R_Sᵀ·(0, 0, 1)`, `b = asin(v_x)`, `a = atan2(−v_y, v_z)`.
pub fn levelling<S: DualNum<Primitive = f64> + Copy>(deck_rotation: &Matrix3<S>) -> (S, S) {
    let v = deck_rotation.transpose() * Vector3::new(S::from(0.0), S::from(0.0), S::from(1.0));
    ((-v.y).atan2(v.z), v.x.asin())
}

/// The top platform T in W: its origin `p_S + R_S·(0, 0, h)` and orientation `R_S·Rx(a)·Ry(b)`.
pub fn top_pose<S: DualNum<Primitive = f64> + Copy>(deck: &[S; 6], h: S, a: S, b: S) -> (Vector3<S>, Matrix3<S>) {
    let (position, rotation) = deck_pose(deck);
    let zero = S::from(0.0);
    (position + rotation * Vector3::new(zero, zero, h), rotation * rx(a) * ry(b))
}

/// The gangway's tip in T: `(0, 0, h_b) + l5·(cos α·cos γ, cos α·sin γ, sin α)`.
pub fn tip_in_top(h_b: f64, gamma: f64, alpha: f64, l5: f64) -> Vector3<f64> {
    Vector3::new(0.0, 0.0, h_b) + l5 * Vector3::new(alpha.cos() * gamma.cos(), alpha.cos() * gamma.sin(), alpha.sin())
}

/// The gangway's tip in W for the deck `pose`, the platform `(h, a, b)` and the joints γ, α, l5.
pub fn tip_in_world(pose: &[f64; 6], [h, a, b]: [f64; 3], h_b: f64, [gamma, alpha, l5]: [f64; 3]) -> Vector3<f64> {
    let (origin, rotation) = top_pose(pose, h, a, b);
    origin + rotation * tip_in_top(h_b, gamma, alpha, l5)
}

/// A coordinate along `value + rate·τ + ½·acceleration·τ²` at τ = 0 as a hyper-dual number in τ
/// (ε1 and ε2 both along τ): its first part is the rate, its ε1ε2 part the acceleration.
pub fn moving(value: f64, rate: f64, acceleration: f64) -> HyperDual64 {
    HyperDual64::new(value, rate, rate, acceleration)
}

/// The T origin's acceleration in W (m/s²) and the orientation `R_T` (T → W) for the deck motion
/// `(pose, rate, acceleration)` and the platform's `[h, a, b]` each as `[value, rate, acceleration]`.
pub fn top_origin_acceleration(
    pose: &[f64; 6],
    rate: &[f64; 6],
    acceleration: &[f64; 6],
    platform: [[f64; 3]; 3],
) -> (Vector3<f64>, Matrix3<f64>) {
    let deck: [HyperDual64; 6] = std::array::from_fn(|k| moving(pose[k], rate[k], acceleration[k]));
    let [h, a, b] = platform.map(|[x, v, w]| moving(x, v, w));
    let (origin, rotation) = top_pose(&deck, h, a, b);
    (origin.map(|x| x.eps1eps2), rotation.map(|x| x.re))
}

/// The hexapod's top platform T in W: its origin `p_S + R_S·(tx, ty, h)` and orientation
/// `R_S·Rz(c)·Rx(a)·Ry(b)`, for `x = [tx, ty, h, a, b, c]`.
pub fn hexapod_top_pose<S: DualNum<Primitive = f64> + Copy>(deck: &[S; 6], x: &[S; 6]) -> (Vector3<S>, Matrix3<S>) {
    let (position, rotation) = deck_pose(deck);
    (position + rotation * Vector3::new(x[0], x[1], x[2]), rotation * rz(x[5]) * rx(x[3]) * ry(x[4]))
}

/// The gangway's tip in W on the hexapod, for the deck `pose`, the platform's `x` and the joints.
pub fn hexapod_tip_in_world(pose: &[f64; 6], x: &[f64; 6], h_b: f64, [gamma, alpha, l5]: [f64; 3]) -> Vector3<f64> {
    let (origin, rotation) = hexapod_top_pose(pose, x);
    origin + rotation * tip_in_top(h_b, gamma, alpha, l5)
}
