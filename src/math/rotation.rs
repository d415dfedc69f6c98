//! Rotation matrices written out for any scalar (plain numbers, time jets, jets on lanes), and
//! the vector of a skew-symmetric matrix.

use nalgebra::{Matrix3, Vector3};

use super::number::Number;
use super::value::Value;

/// Elementary rotation about x by `angle` (rad).
pub fn rx<S: Number>(angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(l, o, o, o, c, -s, o, s, c)
}

/// Elementary rotation about y by `angle` (rad).
pub fn ry<S: Number>(angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(c, o, s, o, l, o, -s, o, c)
}

/// Elementary rotation about z by `angle` (rad).
pub fn rz<S: Number>(angle: S) -> Matrix3<S> {
    let (s, c) = angle.sin_cos();
    let (o, l) = (S::from(0.0), S::from(1.0));
    Matrix3::new(c, -s, o, s, c, o, o, o, l)
}

/// The vector of a skew-symmetric matrix: `vee([w]×) = w`.
pub fn vee<V: Value>(m: &Matrix3<V>) -> Vector3<V> {
    Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)])
}

/// `vee(A·Bᵀ)`, forming only the three entries it reads.
pub fn vee_of_product_transposed<V: Value>(a: &Matrix3<V>, b: &Matrix3<V>) -> Vector3<V> {
    let entry = |i: usize, j: usize| a.row(i).dot(&b.row(j));
    Vector3::new(entry(2, 1), entry(0, 2), entry(1, 0))
}

/// `vee(Aᵀ·B)`, forming only the three entries it reads.
pub fn vee_of_transposed_product<V: Value>(a: &Matrix3<V>, b: &Matrix3<V>) -> Vector3<V> {
    let entry = |i: usize, j: usize| a.column(i).dot(&b.column(j));
    Vector3::new(entry(2, 1), entry(0, 2), entry(1, 0))
}

/// `Rz(yaw)·Ry(pitch)·Rx(roll)` written out (fewer products than three matrix multiplications).
pub fn rotation_zyx<S: Number>(yaw: S, pitch: S, roll: S) -> Matrix3<S> {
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

/// `Rz(c)·Rx(a)·Ry(b)` written out: the hexapod's top platform in the deck frame (docs/model.md),
/// which is `Rx(a)·Ry(b)` turned by c about z_S.
pub fn rotation_zxy<S: Number>(c: S, a: S, b: S) -> Matrix3<S> {
    let ((sc, cc), (sa, ca), (sb, cb)) = (c.sin_cos(), a.sin_cos(), b.sin_cos());
    let (sa_sb, sa_cb) = (sa * sb, sa * cb);
    Matrix3::new(
        cc * cb - sc * sa_sb,
        -sc * ca,
        cc * sb + sc * sa_cb,
        sc * cb + cc * sa_sb,
        cc * ca,
        sc * sb - cc * sa_cb,
        -ca * sb,
        sa,
        ca * cb,
    )
}

/// `Rx(a)·Ry(b)` written out.
pub fn rotation_xy<S: Number>(a: S, b: S) -> Matrix3<S> {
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
        assert!((rotation_zxy(yaw, a, b) - rz(yaw) * rx(a) * ry(b)).norm() < 1e-15);
    }

    #[test]
    fn vee_of_products_reads_the_full_products() {
        let a = rotation_zyx(0.7, -0.3, 0.2) * 1.3;
        let b = rotation_xy(0.15, -0.4) + Matrix3::from_fn(|i, j| (i * 3 + j) as f64 * 0.1);
        assert!((vee_of_product_transposed(&a, &b) - vee(&(a * b.transpose()))).norm() < 1e-15);
        assert!((vee_of_transposed_product(&a, &b) - vee(&(a.transpose() * b))).norm() < 1e-15);
    }
}
