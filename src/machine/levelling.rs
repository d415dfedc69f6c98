//! Levelling: the platform angles that keep z_T vertical whatever the deck's attitude.
//!
//! With `v = R_Sᵀ·(0, 0, 1)` the world's vertical in the deck frame, `b = asin(v_x)` and
//! `a = atan2(−v_y, v_z)` make `R_S·Rx(a)·Ry(b)·(0, 0, 1)` vertical (docs/model.md). Evaluated on time
//! jets, the angles carry their exact first and second derivatives.

use nalgebra::{Matrix3, Vector3};

use crate::math::{Number, Timed};

/// The levelling angles `(a, b)` (rad, with their time derivatives on jets) for deck orientation
/// `rotation` (S → W); `None` when the deck is tilted by a right angle or more.
pub fn levelling_angles<S: Timed>(rotation: &Matrix3<S>) -> Option<(S, S)> {
    let v = vertical_in_deck(rotation);
    if v.z.re() <= 0.0 {
        return None;
    }
    Some(levelling_angles_of_vertical(&v))
}

/// The world's vertical `v = R_Sᵀ·(0, 0, 1)` in the deck frame S, for deck orientation
/// `rotation` (S → W); the deck is tilted by a right angle or more where `v_z ≤ 0`.
pub fn vertical_in_deck<S: Number>(rotation: &Matrix3<S>) -> Vector3<S> {
    let up = Vector3::new(S::from(0.0), S::from(0.0), S::from(1.0));
    rotation.transpose() * up
}

/// The levelling angles `(a, b)` (rad) that make z_T the vertical `v` (in S, `v_z > 0`):
/// `a = atan2(−v_y, v_z)`, `b = asin(v_x)`.
pub fn levelling_angles_of_vertical<S: Number>(v: &Vector3<S>) -> (S, S) {
    ((-v.y).atan2(v.z), v.x.asin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::deck::DeckMotion;
    use crate::math::{rx, ry, Trajectory};

    #[test]
    fn levelled_platform_normal_is_vertical() {
        let deck = DeckMotion { pose: [0.0, 0.0, 0.0, 0.2, -0.15, 0.7], rate: [0.0; 6], acceleration: [0.0; 6] };
        let rotation = deck.rotation();
        let (a, b) = levelling_angles(&rotation).unwrap();
        let normal = rotation.map(|x| x.re) * rx(a.re) * ry(b.re) * Vector3::z();
        assert!((normal - Vector3::z()).norm() < 1e-15, "{normal}");
    }

    #[test]
    fn levelling_derivatives_match_central_differences_of_the_levelling_map() {
        // Deck angles along roll(t) = roll + roll_d·t + ½·roll_dd·t², likewise pitch and yaw; the
        // jets' derivatives of a and b against central differences of the levelling map.
        let pose = [0.0, 0.0, 0.0, 0.12, -0.08, 0.4];
        let rate = [0.0, 0.0, 0.0, 0.3, -0.25, 0.1];
        let acceleration = [0.0, 0.0, 0.0, -0.6, 0.4, 0.2];
        let at = |t: f64| {
            let mut p = pose;
            for k in 3..6 {
                p[k] += rate[k] * t + 0.5 * acceleration[k] * t * t;
            }
            let deck = DeckMotion { pose: p, rate: [0.0; 6], acceleration: [0.0; 6] };
            let (a, b) = levelling_angles(&deck.rotation()).unwrap();
            [a.re, b.re]
        };
        let deck = DeckMotion { pose, rate, acceleration };
        let (a, b) = levelling_angles(&deck.rotation()).unwrap();
        let h = 1e-4;
        for (k, jet) in [a, b].into_iter().enumerate() {
            let Trajectory { value, rate: first, acceleration: second } = Trajectory::from(jet);
            let (plus, minus, centre) = (at(h)[k], at(-h)[k], at(0.0)[k]);
            assert!((value - centre).abs() < 1e-15);
            assert!((first - (plus - minus) / (2.0 * h)).abs() < 1e-8, "first derivative {first}");
            assert!((second - (plus - 2.0 * centre + minus) / (h * h)).abs() < 1e-5, "second derivative {second}");
        }
    }
}
