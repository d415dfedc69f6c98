//! How close a platform pose is to a singularity: the condition number of its actuator Jacobian
//! J_q, the largest one accepted, and the inverse formed only for a pose that passes.

use nalgebra::{Matrix3, Matrix6};

/// Largest accepted condition number (2-norm) of the actuator Jacobian (docs/model.md), for
/// either platform kind.
pub const MAX_CONDITION: f64 = 1e12;

/// The inverse of the 3UPU/UP's `jacobian`, or its condition number when that exceeds
/// [`MAX_CONDITION`] (infinite when it has no inverse). The Frobenius-norm estimate
/// `‖J‖·‖J⁻¹‖` bounds the condition number from above within a factor of 3 and is cheap; the
/// singular values are computed only when the estimate comes near the limit.
pub fn checked_inverse(jacobian: &Matrix3<f64>) -> Result<Matrix3<f64>, f64> {
    let inverse = jacobian.try_inverse();
    let estimate = inverse.map_or(f64::INFINITY, |inverse| jacobian.norm() * inverse.norm());
    accepted(inverse, estimate, || {
        let singular = jacobian.singular_values();
        singular.max() / singular.min()
    })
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
/// singular).
pub fn condition_of_six(jacobian: &Matrix6<f64>) -> f64 {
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
    }
}
