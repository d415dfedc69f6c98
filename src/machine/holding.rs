//! Full compensation on the hexapod (`hold`): the top platform T held still in the world at the
//! pose it has with the deck at rest, its six coordinates following the deck's motion.
//!
//! The deck's pose columns are S's pose in W, so W's origin is S's rest position and T is held at
//! (0, 0, h0) in W with W's axes (docs/model.md). Relative to the deck T's origin is then
//! `R_Sᵀ·((0, 0, h0) − p_S)` and its orientation `R_ST = R_Sᵀ`, which `Rz(c)·Rx(a)·Ry(b)` gives with
//! `a = asin(R_ST[2,1])`, `b = atan2(−R_ST[2,0], R_ST[2,2])`, `c = atan2(−R_ST[0,1], R_ST[1,1])`.
//! On time jets the coordinates carry their exact rates and accelerations.

use nalgebra::{Matrix3, Vector3};

use crate::math::Number;

/// The hexapod's coordinates `(tx, ty, h, a, b, c)` (m, rad) that hold T at (0, 0, `h0`) in W
/// (m) with W's axes, for the deck's origin `deck_position` (in W, m) and orientation
/// `deck_rotation` (S → W).
pub fn held_coordinates<S: Number>(deck_position: &Vector3<S>, deck_rotation: &Matrix3<S>, h0: f64) -> [S; 6] {
    let held = Vector3::new(S::from(0.0), S::from(0.0), S::from(h0));
    let origin = deck_rotation.transpose() * (held - deck_position);
    // R_ST = R_Sᵀ: its entries (i, j) are R_S's (j, i).
    let r = deck_rotation;
    let a = r[(1, 2)].asin();
    let b = (-r[(0, 2)]).atan2(r[(2, 2)]);
    let c = (-r[(1, 0)]).atan2(r[(1, 1)]);
    [origin.x, origin.y, origin.z, a, b, c]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::deck::DeckMotion;
    use crate::math::{rotation_zxy, value_of};

    #[test]
    fn held_coordinates_put_the_top_platform_at_its_rest_pose_in_the_world() {
        let deck = DeckMotion { pose: [0.3, -0.4, 0.7, 0.08, -0.05, 0.6], rate: [0.0; 6], acceleration: [0.0; 6] };
        let (position, rotation) = (deck.position_as::<f64>(), deck.rotation_as::<f64>());
        let [tx, ty, h, a, b, c] = held_coordinates(&position, &rotation, 0.65);
        let top_in_world = rotation * rotation_zxy(c, a, b);
        let origin_in_world = position + rotation * Vector3::new(tx, ty, h);
        assert!((top_in_world - Matrix3::identity()).norm() < 1e-15, "{top_in_world}");
        assert!((origin_in_world - Vector3::new(0.0, 0.0, 0.65)).norm() < 1e-15, "{origin_in_world}");
        // A deck at rest leaves T at (0, 0, h0) in S, level.
        let still = held_coordinates::<f64>(&Vector3::zeros(), &Matrix3::identity(), 0.65);
        assert_eq!(still, [0.0, 0.0, 0.65, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn held_coordinates_have_the_rates_that_keep_the_top_platform_still() {
        // Along the deck's motion, T's orientation in W and its origin stay constant: their
        // rates and accelerations formed on the jets vanish.
        let deck = DeckMotion {
            pose: [0.3, -0.4, 0.7, 0.08, -0.05, 0.6],
            rate: [0.5, 0.2, -0.8, 0.1, -0.07, 0.03],
            acceleration: [-0.3, 0.4, 1.1, -0.2, 0.15, 0.05],
        };
        let (position, rotation) = (deck.position(), deck.rotation());
        let [tx, ty, h, a, b, c] = held_coordinates(&position, &rotation, 0.65);
        let top_in_world = rotation * rotation_zxy(c, a, b);
        let origin_in_world = position + rotation * Vector3::new(tx, ty, h);
        for x in top_in_world.iter().chain(origin_in_world.iter()) {
            assert!(x.v1.abs() < 1e-15 && x.v2.abs() < 1e-14, "{x:?}");
        }
        assert!((value_of(&top_in_world) - Matrix3::identity()).norm() < 1e-15);
    }
}
