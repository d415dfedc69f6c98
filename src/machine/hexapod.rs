//! The six-legged Stewart platform (6-UPS hexapod): its poses, the motion of its legs' parts,
//! and the six leg forces by the principle of virtual work.
//!
//! Frames (docs/model.md): the deck S carries the base joints `B_i` (universal joints); the top
//! platform T has its origin at (tx, ty, h) in S with `R_ST = Rz(c)·Rx(a)·Ry(b)` and carries the top
//! joints `T_i` (spherical joints). The coordinates are `X = (tx, ty, h, a, b, c)` and leg `i` is
//! `L_i = (tx, ty, h) + R_ST·T_i − B_i`. No centre chain: the six legs alone carry T. The bodies
//! are those of the 3UPU/UP (the top platform and two slender parts per leg), so their
//! applied-plus-inertial wrenches are the same ([`super::platform`]); the leg forces follow from
//! `δXᵀ·(J_qᵀ·F + Σ_k J_kᵀ·W_k) = 0` over all six coordinates, with the 6×6 `J_q = ∂l/∂X`.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::hexapod_joints::{virtual_motions, HexapodJoints};
use super::jacobian_condition::{checked_inverse_of_six, refined_solution};
use super::parameters::Parameters;
use super::platform::{body_wrenches, resultant, LegMotion, Moving, PlatformError, Poses, Wrench};
use nalgebra::SimdValue;

use crate::math::{rotation_zxy, value_of, FrameMotion, Jet, LaneJet, Lanes, TimeJet, Trajectory, LANES};

/// The hexapod's pose on time jets: where its bodies are relative to the deck, with their rates
/// and accelerations.
pub type HexapodPose = Poses<Jet, 6>;

/// Leg vectors, lengths and axes of the hexapod at one pose.
#[derive(Clone, Copy, Debug)]
pub struct HexapodLegs {
    /// `L_i` from base joint to top joint, in S (m).
    pub vectors: [Vector3<f64>; 6],
    /// Joint-to-joint lengths `l_i` (m).
    pub lengths: [f64; 6],
    /// Unit axes `s_i = L_i / l_i`, in S.
    pub axes: [Vector3<f64>; 6],
    /// The actuator Jacobian `J_q = ∂l/∂X`: row i is leg i, columns tx, ty, h (m/m), a, b, c (m/rad).
    pub jacobian: Matrix6<f64>,
}

/// The hexapod with one parameter set: its joints.
#[derive(Clone, Copy, Debug)]
pub struct HexapodGeometry {
    /// Where its twelve joints are.
    pub joints: HexapodJoints,
}

impl HexapodGeometry {
    pub fn new(p: &Parameters) -> HexapodGeometry {
        HexapodGeometry { joints: p.hexapod_joints() }
    }

    /// Every body's place at coordinates `x = (tx, ty, h, a, b, c)` (m, rad): plain numbers, dual
    /// numbers, or time jets for their rates and accelerations.
    pub fn poses<S: crate::math::Number>(&self, p: &Parameters, x: [S; 6]) -> Poses<S, 6> {
        let [tx, ty, h, a, b, c] = x;
        let rotation = rotation_zxy(c, a, b);
        // `R·v` for a top joint v, as scalar multiples of R's columns (cheaper on dual numbers);
        // the top joints lie in T's plane (v.z = 0).
        let rotate = |v: &Vector3<f64>| -> Vector3<S> { Vector3::from_fn(|r, _| rotation[(r, 0)] * v.x + rotation[(r, 1)] * v.y) };
        let origin = Vector3::new(tx, ty, h);
        let top_centre = origin + rotation.column(2).map(|c| c * p.top_cg_z);
        let vectors: [Vector3<S>; 6] =
            std::array::from_fn(|i| origin + rotate(&self.joints.top_joints[i]) - self.joints.base_joints[i].map(S::from));
        let lengths: [S; 6] = std::array::from_fn(|i| vectors[i].dot(&vectors[i]).sqrt());
        let axes: [Vector3<S>; 6] = std::array::from_fn(|i| {
            let inverse = lengths[i].recip();
            vectors[i].map(|c| c * inverse)
        });
        Poses { rotation, top_centre, axes, lengths }
    }

    /// Legs and the actuator Jacobian (closed form) at `x = (tx, ty, h, a, b, c)` (m, rad).
    pub fn legs(&self, p: &Parameters, x: [f64; 6]) -> HexapodLegs {
        let at = self.poses(p, x);
        let jacobian = self.joints.jacobian(&at.rotation, x[5], &at.axes);
        HexapodLegs { vectors: std::array::from_fn(|i| at.axes[i] * at.lengths[i]), lengths: at.lengths, axes: at.axes, jacobian }
    }

    /// Every leg's axis, length and part centres with their time derivatives relative to the
    /// deck, for coordinates `x` as time jets. The lower part's centre is `B_i + d_leg_lower·s_i`,
    /// the upper part's `B_i + (l_i − d_leg_upper)·s_i` (m, in S).
    pub fn leg_motion(&self, p: &Parameters, x: [Jet; 6]) -> [LegMotion; 6] {
        let moving = self.poses(p, x);
        std::array::from_fn(|i| {
            let base = self.joints.base_joints[i].map(Jet::from);
            let axis = moving.axes[i];
            LegMotion {
                axis: Moving::of(&axis),
                length: Trajectory::from(moving.lengths[i]),
                lower_centre: Moving::of(&(base + axis.map(|c| c * p.d_leg_lower))),
                upper_centre: Moving::of(&(base + axis.map(|c| c * (moving.lengths[i] - p.d_leg_upper)))),
            }
        })
    }

    /// Leg forces F_1 … F_6 (N, positive pushing the platforms apart) by virtual work, for the
    /// coordinates `x` and the pose `moving` they give (from [`HexapodGeometry::poses`] on time
    /// jets, relative to the deck), the deck's own motion `deck` (its twist and acceleration in
    /// S), gravity in S (m/s²), and the gangway's load on the top platform (in T, about T's origin).
    pub fn leg_forces(
        &self,
        p: &Parameters,
        deck: &FrameMotion,
        gravity: &Vector3<f64>,
        x: &[Jet; 6],
        moving: &HexapodPose,
        load: &Wrench,
    ) -> Result<([f64; 6], HexapodLegs), PlatformError> {
        let wrenches = body_wrenches(p, &self.joints.base_joints, deck, gravity, moving);
        let r = value_of(&moving.rotation);
        let lengths = moving.lengths.map(|l| l.re);
        let axes: [Vector3<f64>; 6] = std::array::from_fn(|i| value_of(&moving.axes[i]));
        let (force, moment) = resultant(p, &r, &self.joints.top_joints, &lengths, &axes, &wrenches, load);
        let (forces, jacobian) = self.leg_forces_of_resultant(&r, x[5].re, &axes, &force, &moment)?;
        Ok((forces, HexapodLegs { vectors: std::array::from_fn(|i| axes[i] * lengths[i]), lengths, axes, jacobian }))
    }

    /// [`HexapodGeometry::leg_forces`] of the states on the lanes of `moving`, `deck`, `gravity`
    /// and `load` (coordinate c of each lane in `c`, rad), each lane to the bit as the scalar call
    /// gives it: the bodies' wrenches and their resultant on lanes, the 6×6 solve lane by lane. A
    /// lane marked in `skipped` (a state refused already, whose numbers may not be finite) is not
    /// solved: its result is a singular Jacobian, to be ignored.
    #[allow(clippy::too_many_arguments)]
    pub fn leg_forces_on_lanes(
        &self,
        p: &Parameters,
        deck: &FrameMotion<Lanes>,
        gravity: &Vector3<Lanes>,
        c: &LaneJet,
        moving: &Poses<LaneJet, 6>,
        load: &Wrench<Lanes>,
        skipped: [bool; LANES],
    ) -> [Result<[f64; 6], PlatformError>; LANES] {
        let wrenches = body_wrenches(p, &self.joints.base_joints, deck, gravity, moving);
        let r = value_of(&moving.rotation);
        let lengths = moving.lengths.map(TimeJet::value);
        let axes: [Vector3<Lanes>; 6] = std::array::from_fn(|i| value_of(&moving.axes[i]));
        let (force, moment) = resultant(p, &r, &self.joints.top_joints, &lengths, &axes, &wrenches, load);
        let lane = |v: &Vector3<Lanes>, k: usize| v.map(|x| x.extract(k));
        std::array::from_fn(|k| {
            if skipped[k] {
                return Err(PlatformError::SingularJacobian { condition: f64::INFINITY });
            }
            let axes = axes.map(|axis| lane(&axis, k));
            let forces = self.leg_forces_of_resultant(&r.map(|x| x.extract(k)), c.value.extract(k), &axes, &lane(&force, k), &lane(&moment, k));
            forces.map(|(forces, _)| forces)
        })
    }

    /// The leg forces (N) and the actuator Jacobian from the resultant `force` (N) and `moment`
    /// (N·m, about T's origin) of the bodies and the load, in S, at orientation `r` (`R_ST`), angle
    /// `c` (rad) and unit leg axes (in S): `J_qᵀ·F = −Σ_k J_kᵀ·W_k`, whose right side is the
    /// resultant's work over each coordinate's lift and turn of T.
    #[inline]
    fn leg_forces_of_resultant(
        &self,
        r: &Matrix3<f64>,
        c: f64,
        axes: &[Vector3<f64>; 6],
        force: &Vector3<f64>,
        moment: &Vector3<f64>,
    ) -> Result<([f64; 6], Matrix6<f64>), PlatformError> {
        let (turns, _) = virtual_motions(r, c);
        // The lifts are S's axes, so the first three are the force's components.
        let generalized = Vector6::new(force.x, force.y, force.z, moment.dot(&turns[3]), moment.dot(&turns[4]), moment.dot(&turns[5]));
        let jacobian = self.joints.jacobian(r, c, axes);
        let inverse = checked_inverse_of_six(&jacobian).map_err(|condition| PlatformError::SingularJacobian { condition })?;
        Ok((refined_solution(&jacobian, &inverse, &generalized).into(), jacobian))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::platform_kind::PlatformKind;
    use num_dual::Dual64;

    fn hexapod() -> (Parameters, HexapodGeometry) {
        let p = Parameters { platform_kind: PlatformKind::Hexapod, ..Parameters::default() };
        (p, HexapodGeometry::new(&p))
    }

    #[test]
    fn closed_form_jacobian_matches_dual_number_differentiation_of_the_leg_lengths() {
        let (p, geometry) = hexapod();
        let poses = [
            [0.0, 0.0, 0.65, 0.0, 0.0, 0.0],
            [0.04, -0.03, 0.7, 0.1, -0.08, 0.12],
            [-0.05, 0.06, 0.6, -0.12, 0.15, -0.2],
        ];
        for x in poses {
            let legs = geometry.legs(&p, x);
            for k in 0..6 {
                let seeded: [Dual64; 6] = std::array::from_fn(|j| Dual64::new(x[j], if j == k { 1.0 } else { 0.0 }));
                let lengths = geometry.poses(&p, seeded).lengths;
                for i in 0..6 {
                    assert!((legs.jacobian[(i, k)] - lengths[i].eps).abs() < 1e-14, "J[{i}][{k}] at {x:?}");
                }
            }
        }
    }

    #[test]
    fn leg_rates_are_the_jacobian_times_the_coordinates_rates_and_axes_stay_unit() {
        // l̇ = J_q·Ẋ, and a unit axis moves perpendicular to itself (s·ṡ = 0).
        let (p, geometry) = hexapod();
        let (x, x_d) = ([0.03, -0.02, 0.66, 0.07, -0.05, 0.1], [0.1, -0.2, 0.3, 0.2, -0.1, 0.15]);
        let jets = std::array::from_fn(|k| crate::math::jet(x[k], x_d[k], 0.0));
        let rates = geometry.legs(&p, x).jacobian * Vector6::from(x_d);
        for (i, leg) in geometry.leg_motion(&p, jets).iter().enumerate() {
            assert!((leg.length.rate - rates[i]).abs() < 1e-14, "leg {}", i + 1);
            assert!((leg.axis.value.norm() - 1.0).abs() < 1e-15 && leg.axis.value.dot(&leg.axis.rate).abs() < 1e-15);
            let along = leg.upper_centre.value - leg.lower_centre.value;
            assert!((along.normalize() - leg.axis.value).norm() < 1e-14);
        }
    }

    #[test]
    fn a_level_centred_hexapod_has_six_legs_of_equal_length() {
        let (p, geometry) = hexapod();
        let legs = geometry.legs(&p, [0.0, 0.0, p.h0, 0.0, 0.0, 0.0]);
        assert!(legs.lengths.iter().all(|l| (l - legs.lengths[0]).abs() < 1e-15), "{:?}", legs.lengths);
    }
}
