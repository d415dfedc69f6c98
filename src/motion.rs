//! Time carried as a hyper-dual number: a quantity with its first and second time derivatives.
//!
//! A scalar `x(t)` with rate `ẋ` and acceleration `ẍ` is the second-order dual number
//! `(x, ẋ, ẍ)` (num-dual's `Dual2`): its arithmetic is the chain rule to second order, so any
//! smooth function of such numbers carries its own exact first and second time derivatives, and
//! levelling, rotations and positions come with their rates and accelerations for free.

use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual2_64, DualNum};

/// A scalar with its first and second time derivatives.
pub type Jet = Dual2_64;

/// `value` moving at `rate` with `acceleration`.
pub fn jet(value: f64, rate: f64, acceleration: f64) -> Jet {
    Dual2_64::new(value, rate, acceleration)
}

/// A scalar the kinematics can run on: a time jet, or a plain number where only values are
/// needed (its rate and acceleration are then not formed, and read as zero).
pub trait Timed:
    DualNum<Primitive = f64> + Copy + nalgebra::Scalar + nalgebra::ClosedAddAssign + nalgebra::ClosedSubAssign + nalgebra::ClosedMulAssign
{
    /// `value` moving at `rate` with `acceleration` (a plain number keeps the value alone).
    fn timed(value: f64, rate: f64, acceleration: f64) -> Self;
    /// Value, first and second time derivative (zeros for a plain number's).
    fn parts(self) -> [f64; 3];
}

impl Timed for f64 {
    fn timed(value: f64, _rate: f64, _acceleration: f64) -> f64 {
        value
    }

    fn parts(self) -> [f64; 3] {
        [self, 0.0, 0.0]
    }
}

impl Timed for Jet {
    fn timed(value: f64, rate: f64, acceleration: f64) -> Jet {
        jet(value, rate, acceleration)
    }

    fn parts(self) -> [f64; 3] {
        parts(self)
    }
}

/// First time derivative.
pub fn rate(x: Jet) -> f64 {
    x.v1
}

/// Second time derivative.
pub fn acceleration(x: Jet) -> f64 {
    x.v2
}

/// Value, first and second time derivative.
pub fn parts(x: Jet) -> [f64; 3] {
    [x.re, x.v1, x.v2]
}

pub fn value_of<const R: usize, const C: usize>(m: &nalgebra::SMatrix<Jet, R, C>) -> nalgebra::SMatrix<f64, R, C> {
    m.map(|x| x.re)
}

pub fn rate_of<const R: usize, const C: usize>(m: &nalgebra::SMatrix<Jet, R, C>) -> nalgebra::SMatrix<f64, R, C> {
    m.map(|x| x.v1)
}

pub fn acceleration_of<const R: usize, const C: usize>(m: &nalgebra::SMatrix<Jet, R, C>) -> nalgebra::SMatrix<f64, R, C> {
    m.map(|x| x.v2)
}

/// Elementary rotation about x by `angle`.
pub fn rx<S: DualNum<Primitive = f64> + Copy>(angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(l, o, o, o, c, -s, o, s, c)
}

/// Elementary rotation about y by `angle`.
pub fn ry<S: DualNum<Primitive = f64> + Copy>(angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(c, o, s, o, l, o, -s, o, c)
}

/// Elementary rotation about z by `angle`.
pub fn rz<S: DualNum<Primitive = f64> + Copy>(angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(c, -s, o, s, c, o, o, o, l)
}

/// The vector of a skew-symmetric matrix: `vee([w]×) = w`.
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// `vee(A·Bᵀ)`, forming only the three entries it reads.
pub fn vee_of_product_transposed(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Vector3<f64> {
    let entry = |i: usize, j: usize| a.row(i).dot(&b.row(j));
    Vector3::new(entry(2, 1), entry(0, 2), entry(1, 0))
}

/// `vee(Aᵀ·B)`, forming only the three entries it reads.
pub fn vee_of_transposed_product(a: &Matrix3<f64>, b: &Matrix3<f64>) -> Vector3<f64> {
    let entry = |i: usize, j: usize| a.column(i).dot(&b.column(j));
    Vector3::new(entry(2, 1), entry(0, 2), entry(1, 0))
}

/// The angular velocity and acceleration (rad/s, rad/s², in the fixed frame) of a rotation jet
/// `R(t)` (moving → fixed): `vee(Ṙ·Rᵀ)` and `vee(R̈·Rᵀ + Ṙ·Ṙᵀ)`.
pub fn spin_in_fixed_frame(rotation: &Matrix3<Jet>) -> (Vector3<f64>, Vector3<f64>) {
    let (r, r_dot, r_ddot) = (value_of(rotation), rate_of(rotation), acceleration_of(rotation));
    let omega = vee_of_product_transposed(&r_dot, &r);
    let alpha = vee_of_product_transposed(&r_ddot, &r) + vee_of_product_transposed(&r_dot, &r_dot);
    (omega, alpha)
}

/// A moving frame's twist from its orientation jet `rotation` (frame → world) and its origin's
/// position jet `origin` (in the world): velocity, angular velocity, acceleration and angular
/// acceleration, all expressed in the moving frame itself.
pub fn twist_in_own_frame(origin: &Vector3<Jet>, rotation: &Matrix3<Jet>) -> crate::moving_base::BaseMotion {
    let r = value_of(rotation);
    let (r_dot, r_ddot) = (rate_of(rotation), acceleration_of(rotation));
    crate::moving_base::BaseMotion {
        velocity: r.transpose() * rate_of(origin),
        angular_velocity: vee_of_transposed_product(&r, &r_dot),
        acceleration: r.transpose() * acceleration_of(origin),
        // d/dt (Rᵀ·Ṙ) = Ṙᵀ·Ṙ + Rᵀ·R̈, whose vector is the angular acceleration in the frame.
        angular_acceleration: vee_of_transposed_product(&r_dot, &r_dot) + vee_of_transposed_product(&r, &r_ddot),
    }
}

/// `Rz(yaw)·Ry(pitch)·Rx(roll)` written out (fewer products than three matrix multiplications).
pub fn rotation_zyx<S: DualNum<Primitive = f64> + Copy>(yaw: S, pitch: S, roll: S) -> Matrix3<S> {
    let ((sz, cz), (sy, cy), (sx, cx)) = (yaw.sin_cos(), pitch.sin_cos(), roll.sin_cos());
    let (sy_sx, sy_cx) = (sy * sx, sy * cx);
    Matrix3::new(
        cz * cy,
        cz * sy_sx - sz * cx,
        cz * sy_cx + sz * sx,
        sz * cy,
        sz * sy_sx + cz * cx,
        sz * sy_cx - cz * sx,
        -sy,
        cy * sx,
        cy * cx,
    )
}

/// `Rx(a)·Ry(b)` written out.
pub fn rotation_xy<S: DualNum<Primitive = f64> + Copy>(a: S, b: S) -> Matrix3<S> {
    let ((sa, ca), (sb, cb)) = (a.sin_cos(), b.sin_cos());
    Matrix3::new(cb, S::from(0.0), sb, sa * sb, ca, -sa * cb, -ca * sb, sa, ca * cb)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn written_out_rotations_equal_the_products_of_elementary_rotations() {
        let (yaw, pitch, roll, a, b) = (0.7, -0.3, 0.2, 0.15, -0.4);
        let product = rz(yaw) * ry(pitch) * rx(roll);
        assert!((rotation_zyx(yaw, pitch, roll) - product).norm() < 1e-15);
        assert!((rotation_xy(a, b) - rx(a) * ry(b)).norm() < 1e-15);
    }

    #[test]
    fn vee_of_products_reads_the_full_products() {
        let a = rotation_zyx(0.7, -0.3, 0.2) * 1.3;
        let b = rotation_xy(0.15, -0.4) + Matrix3::from_fn(|i, j| (i * 3 + j) as f64 * 0.1);
        assert!((vee_of_product_transposed(&a, &b) - vee(&(a * b.transpose()))).norm() < 1e-15);
        assert!((vee_of_transposed_product(&a, &b) - vee(&(a.transpose() * b))).norm() < 1e-15);
    }
}
