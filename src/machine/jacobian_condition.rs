//! How close a platform pose is to a singularity: the condition number of its actuator Jacobian
//! J_q, the largest one accepted, and the inverse formed only for a pose that passes.

use nalgebra::{Matrix3, Matrix6, SMatrix, SVector, SimdValue};

use crate::math::{lane_values, Lanes, Value, LANES};

/// Largest accepted condition number (2-norm) of the actuator Jacobian (docs/model.md), for
/// either platform kind.
pub const MAX_CONDITION: f64 = 1e12;

/// The inverse of the 3UPU/UP's `jacobian`, or its condition number when that exceeds
/// [`MAX_CONDITION`] (infinite when it has no inverse). The Frobenius-norm estimate
/// `‖J‖·‖J⁻¹‖` bounds the condition number from above within a factor of 3 and is cheap; the
/// singular values are computed only when the estimate comes near the limit.
pub fn checked_inverse(jacobian: &Matrix3<f64>) -> Result<Matrix3<f64>, f64> {
    let (inverse, determinant) = inverse_of_three(jacobian);
    let inverse = (determinant != 0.0).then_some(inverse);
    let estimate = inverse.map_or(f64::INFINITY, |inverse| jacobian.norm() * inverse.norm());
    accepted(inverse, estimate, || {
        if !all_entries_finite(jacobian) {
            return f64::INFINITY;
        }
        let singular = jacobian.singular_values();
        singular.max() / singular.min()
    })
}

/// Whether every entry of `m` is finite: a Jacobian that is not has no condition number, and
/// nalgebra's SVD would not converge on it (the check is made only where an SVD is about to be).
fn all_entries_finite<const N: usize>(m: &nalgebra::SMatrix<f64, N, N>) -> bool {
    m.iter().all(|x| x.is_finite())
}

/// [`checked_inverse`] of the Jacobians on the lanes of `jacobian`: the inverses (of every lane,
/// accepted or not), and each lane's decision, which is the scalar call's for that lane's
/// numbers (the exact condition number is computed only for a lane whose estimate is near the
/// limit). A lane marked in `skipped` is refused as singular without a look at its numbers.
pub fn checked_inverse_on_lanes(jacobian: &Matrix3<Lanes>, skipped: [bool; LANES]) -> (Matrix3<Lanes>, [Result<(), f64>; LANES]) {
    let (inverse, determinant) = inverse_of_three(jacobian);
    let (estimate, determinant) = (lane_values(jacobian.norm() * inverse.norm()), lane_values(determinant));
    let decisions = std::array::from_fn(|k| {
        let estimate = estimate[k];
        if skipped[k] {
            Err(f64::INFINITY)
        } else if determinant[k] != 0.0 && estimate.is_finite() && estimate <= MAX_CONDITION {
            Ok(())
        } else {
            checked_inverse(&jacobian.map(|x| x.extract(k))).map(|_| ())
        }
    });
    (inverse, decisions)
}

/// The inverse of a 3×3 matrix by its cofactors, and its determinant (the inverse is not finite
/// where the determinant is zero): nalgebra's closed form for 3×3, term for term, written for
/// plain numbers and numbers on lanes alike.
pub fn inverse_of_three<V: Value>(m: &Matrix3<V>) -> (Matrix3<V>, V) {
    let [[m11, m21, m31], [m12, m22, m32], [m13, m23, m33]] = m.data.0;
    let minor_m12_m23 = m22 * m33 - m32 * m23;
    let minor_m11_m23 = m21 * m33 - m31 * m23;
    let minor_m11_m22 = m21 * m32 - m31 * m22;
    let determinant = m11 * minor_m12_m23 - m12 * minor_m11_m23 + m13 * minor_m11_m22;
    let inverse = Matrix3::new(
        minor_m12_m23 / determinant,
        (m13 * m32 - m33 * m12) / determinant,
        (m12 * m23 - m22 * m13) / determinant,
        -minor_m11_m23 / determinant,
        (m11 * m33 - m31 * m13) / determinant,
        (m13 * m21 - m23 * m11) / determinant,
        minor_m11_m22 / determinant,
        (m12 * m31 - m32 * m11) / determinant,
        (m11 * m22 - m21 * m12) / determinant,
    );
    (inverse, determinant)
}

/// The leg forces F of `J_qᵀ·F = −generalized`, by the `inverse` of `jacobian` that the condition
/// check formed, with one step of iterative refinement (the residual's correction) for the
/// accuracy of a factorisation; plain numbers or lanes, 3 or 6 legs.
#[inline]
pub fn refined_solution<V: Value, const N: usize>(
    jacobian: &SMatrix<V, N, N>,
    inverse: &SMatrix<V, N, N>,
    generalized: &SVector<V, N>,
) -> SVector<V, N> {
    let (transpose, inverse_transpose) = (jacobian.transpose(), inverse.transpose());
    let right = -generalized;
    let mut solution = inverse_transpose * right;
    solution += inverse_transpose * (right - transpose * solution);
    solution
}

/// [`checked_inverse`] for the hexapod's 6×6 Jacobian (the Frobenius estimate bounds the
/// condition number within a factor of 6 there).
pub fn checked_inverse_of_six(jacobian: &Matrix6<f64>) -> Result<Matrix6<f64>, f64> {
    let inverse = jacobian.try_inverse();
    let estimate = inverse.map_or(f64::INFINITY, |inverse| jacobian.norm() * inverse.norm());
    accepted(inverse, estimate, || condition_of_six(jacobian))
}

/// The decision of both sizes: `inverse` when the cheap `estimate` of the condition number is
/// within [`MAX_CONDITION`], else when the exact `condition` is; otherwise the condition number
/// (infinite without an inverse).
fn accepted<M>(inverse: Option<M>, estimate: f64, condition: impl FnOnce() -> f64) -> Result<M, f64> {
    match inverse {
        Some(inverse) if estimate.is_finite() && estimate <= MAX_CONDITION => Ok(inverse),
        Some(inverse) => {
            let condition = condition();
            if condition <= MAX_CONDITION {
                Ok(inverse)
            } else {
                Err(condition)
            }
        }
        None => Err(f64::INFINITY),
    }
}

/// The condition number (2-norm) of a 6×6 Jacobian, from its singular values (infinite when
/// singular, or when an entry is not finite: nalgebra's SVD would then not converge).
pub fn condition_of_six(jacobian: &Matrix6<f64>) -> f64 {
    if !all_entries_finite(jacobian) {
        return f64::INFINITY;
    }
    let singular = jacobian.singular_values();
    let condition = singular.max() / singular.min();
    if condition.is_nan() { f64::INFINITY } else { condition }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_well_conditioned_matrix_is_inverted_and_a_rank_deficient_one_refused() {
        let jacobian = Matrix6::from_fn(|i, j| if i == j { 2.0 } else { 0.1 * (i as f64 - j as f64) });
        let inverse = checked_inverse_of_six(&jacobian).unwrap();
        assert!((jacobian * inverse - Matrix6::identity()).norm() < 1e-14);
        let mut singular = jacobian;
        let row = singular.row(0).into_owned();
        singular.set_row(5, &row);
        assert!(checked_inverse_of_six(&singular).unwrap_err() > MAX_CONDITION);
        assert!(condition_of_six(&singular) > MAX_CONDITION);
        assert!((condition_of_six(&Matrix6::identity()) - 1.0).abs() < 1e-15);
        // A Jacobian with an entry that is not finite is refused at once (nalgebra's SVD would
        // loop on it for ever), on both sizes.
        let mut not_finite = jacobian;
        not_finite[(2, 3)] = f64::NAN;
        assert_eq!(checked_inverse_of_six(&not_finite).unwrap_err(), f64::INFINITY);
        assert_eq!(condition_of_six(&not_finite), f64::INFINITY);
        let mut three = Matrix3::identity();
        three[(1, 1)] = f64::INFINITY;
        assert_eq!(checked_inverse(&three).unwrap_err(), f64::INFINITY);
    }
}
