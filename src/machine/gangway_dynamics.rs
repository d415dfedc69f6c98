//! The RRP gangway's joint forces on a moving top platform, from the generated dynamics.
//!
//! Named `gangway_dynamics`, not `gangway`, because `gangway` is the crate: this module models
//! only the slewing, luffing and telescoping gangway, not the whole machine ([`super::Machine`]).
//! A typed wrapper over `generated::gangway`: the state of the slew, luff and telescope joints
//! and of the person, the motion of the top platform T, and gravity expressed in T go in; the
//! slewing and luffing torques, the luffing-cylinder and telescoping forces, the person's force
//! and the gangway's wrench on the platform come out.

use nalgebra::{SVector, Vector3};
use simba::simd::SimdValue;
use thiserror::Error;

use super::parameters::GangwayParameters;
use super::platform::Wrench;
use crate::generated::gangway as model;
use crate::math::{constant, gathered, lane_values, sine_cosine, FrameMotion, Lanes, Trajectory, Value};

use super::moving_base::base_coordinate_rates;

/// Slew, luff, telescope and the person's position, each with its first two time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GangwayState {
    /// Slew angle γ about z_T (rad), its rate (rad/s) and acceleration (rad/s²).
    pub gamma: Trajectory,
    /// Luff angle α, positive raising the tip (rad), rate (rad/s), acceleration (rad/s²).
    pub alpha: Trajectory,
    /// Telescoping length l5 from the pitch axis to the tip (m), rate (m/s), acceleration (m/s²).
    pub l5: Trajectory,
    /// Distance l_pp of the person from the pitch axis along the gangway (m), rate (m/s),
    /// acceleration (m/s²).
    pub l_pp: Trajectory,
    /// Mass of the person (kg).
    pub m_pp: f64,
}

/// Actuator forces of the gangway and its load on the top platform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GangwayForces {
    /// Slewing torque T1 about z_T (N·m).
    pub slewing_torque: f64,
    /// Luffing torque T2 about the pitch axis (N·m).
    pub luffing_torque: f64,
    /// Luffing-cylinder force F4, positive pushing (N).
    pub cylinder_force: f64,
    /// The luffing cylinder's lever ∂l4/∂α (m/rad) the force was formed with, so that its
    /// extension rate l̇4 = (∂l4/∂α)·α̇ needs no second evaluation.
    pub cylinder_lever: f64,
    /// Telescoping force F5 along e_arm (N).
    pub telescoping_force: f64,
    /// Force on the person along +e_arm, towards the tip (N).
    pub person_force: f64,
    /// Force of the gangway on the top platform, in T (N).
    pub load_force: Vector3<f64>,
    /// Moment of the gangway on the top platform about the T origin, in T (N·m).
    pub load_moment: Vector3<f64>,
}

/// A gangway state whose forces are not defined.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum GangwayError {
    /// The luffing cylinder is in line with its lever (∂l4/∂α = 0): it cannot hold the luffing
    /// torque, and its force is unbounded.
    #[error("the luffing cylinder is at its dead point at α = {alpha} rad (∂l4/∂α = {lever:e} m/rad)")]
    CylinderDeadPoint { alpha: f64, lever: f64 },
    /// A generalized force came out NaN or infinite (the state's numbers too large): the output
    /// column it becomes (`T1`, `F5`, `load_fz`, …).
    #[error("the gangway's `{quantity}` is not finite: the state is too extreme to solve")]
    NonFinite { quantity: &'static str },
}

impl GangwayState {
    /// The four joints in the generated model's order: γ, α, l5, l_pp.
    pub(crate) fn joints(&self) -> [Trajectory; 4] {
        [self.gamma, self.alpha, self.l5, self.l_pp]
    }

    /// The generated model's ten coordinates: the joints' values, and zero for the six local
    /// base coordinates (evaluated at the instant).
    fn coordinates(&self) -> SVector<f64, 10> {
        let joints = self.joints();
        SVector::<f64, 10>::from_fn(|i, _| if i < 4 { joints[i].value } else { 0.0 })
    }
}

/// The generated model's per-evaluation inputs: gravity in T (m/s²) and the person's mass.
fn inputs(state: &GangwayState, gravity: &Vector3<f64>) -> model::Inputs<f64> {
    model::Inputs { gravity_x: gravity.x, gravity_y: gravity.y, gravity_z: gravity.z, m_pp: state.m_pp }
}

/// The output column each generalized force becomes, in the generated model's coordinate order
/// (γ, α, l5, l_pp, then the base's three translations and three rotations).
const FORCE_COLUMNS: [&str; model::COORDINATE_COUNT] = ["T1", "T2", "F5", "F_pp", "load_fx", "load_fy", "load_fz", "load_mx", "load_my", "load_mz"];

/// States the generated dynamics evaluate in one call of [`GangwayDynamics::forces_on_lanes`]:
/// one per lane of [`Lanes`](crate::math::Lanes): four (simba's `WideF64x4`), or eight on a build
/// for AVX-512 (the project's `EightLanes`).
pub use crate::math::LANES;

/// One lane's gangway state, its top platform's motion (in T) and gravity in T (m/s²).
pub type Lane<'a> = (&'a GangwayState, &'a FrameMotion, &'a Vector3<f64>);

/// The gangway's generated dynamics with one parameter set.
pub struct GangwayDynamics {
    parameters: GangwayParameters,
    derived: model::DerivedParameters<f64>,
    /// The same derived parameters broadcast to every lane (computed in `f64`, then splat, so
    /// each lane holds the scalar numbers).
    derived_on_lanes: model::DerivedParameters<Lanes>,
}

impl GangwayDynamics {
    pub fn new(parameters: GangwayParameters) -> GangwayDynamics {
        let derived = model::DerivedParameters::new(&parameters);
        GangwayDynamics { derived_on_lanes: derived.map(Lanes::splat), derived, parameters }
    }

    pub fn parameters(&self) -> &GangwayParameters {
        &self.parameters
    }

    /// Luffing-cylinder length l4 (m) and its derivative with respect to the luff angle ∂l4/∂α (m/rad).
    pub fn cylinder_length(&self, alpha: f64) -> (f64, f64) {
        self.cylinder_length_of(alpha)
    }

    /// [`GangwayDynamics::cylinder_length`] of one luff angle α (rad) or of one per lane: the same
    /// operations in the same order, so a lane's is the scalar one's to the bit.
    fn cylinder_length_of<V: Value>(&self, alpha: V) -> (V, V) {
        let p = &self.parameters;
        let (sine, cosine) = sine_cosine(alpha + constant(p.sigma));
        let length = (constant::<V>(p.l_b1 * p.l_b1 + p.l_b2 * p.l_b2) - constant::<V>(2.0 * p.l_b1 * p.l_b2) * cosine).simd_sqrt();
        (length, constant::<V>(p.l_b1 * p.l_b2) * sine / length)
    }

    /// Total mass of the gangway's bodies and the person (kg).
    pub fn total_mass(&self, m_pp: f64) -> f64 {
        let p = &self.parameters;
        p.m_slew + p.m_main + p.m_tele + m_pp + p.m_cyl_barrel + p.m_cyl_rod
    }

    /// The weight of the gangway and the person at their combined centre of gravity in the
    /// current configuration, as a wrench on the top platform (in T, about the T origin): the
    /// generated gravity terms of the base coordinates, which are exactly `−(W, r_cog × W)`.
    pub fn weight_load(&self, state: &GangwayState, gravity: &Vector3<f64>) -> Wrench {
        let g = model::gravity(&self.derived, &inputs(state, gravity), &state.coordinates());
        Wrench {
            force: -Vector3::new(g[model::BASE_X], g[model::BASE_Y], g[model::BASE_Z]),
            moment: -Vector3::new(g[model::BASE_ROTATION_X], g[model::BASE_ROTATION_Y], g[model::BASE_ROTATION_Z]),
        }
    }

    /// Joint forces and platform load for `state` on a base moving as `base`, with gravity
    /// `gravity` expressed in T (m/s²; (0, 0, −g) on a level platform).
    pub fn forces(&self, state: &GangwayState, base: &FrameMotion, gravity: &Vector3<f64>) -> Result<GangwayForces, GangwayError> {
        let joints = state.joints();
        let (q, qd, qdd) = generalized_state(|i, order| joints[i].to_array()[order], base);
        let generalized = model::inverse_dynamics_with_sin_cos(&self.derived, &inputs(state, gravity), &q, &qd, &qdd, sine_cosine);
        self.forces_of(state.alpha.value, &generalized, self.cylinder_length(state.alpha.value))
    }

    /// [`GangwayDynamics::forces`] of [`LANES`] states in one evaluation of the generated
    /// dynamics, one state per lane: each lane's result (forces or error) is the scalar call's to
    /// the bit. Every operation runs on the lanes, the sines and cosines included (by the scalar
    /// call's own polynomial, [`sine_cosine`]).
    pub fn forces_on_lanes(&self, lanes: [Lane; LANES]) -> [Result<GangwayForces, GangwayError>; LANES] {
        // The motion and gravity of each lane side by side, as SIMD vectors.
        let side_by_side = |vector: &dyn Fn(&Lane) -> Vector3<f64>| -> Vector3<Lanes> {
            Vector3::from_fn(|i, _| gathered(|k| vector(&lanes[k])[i]))
        };
        let base = FrameMotion {
            velocity: side_by_side(&|lane| lane.1.velocity),
            angular_velocity: side_by_side(&|lane| lane.1.angular_velocity),
            acceleration: side_by_side(&|lane| lane.1.acceleration),
            angular_acceleration: side_by_side(&|lane| lane.1.angular_acceleration),
        };
        let gravity = side_by_side(&|lane| *lane.2);
        self.forces_on_moving_lanes(lanes.map(|lane| lane.0), &base, &gravity)
    }

    /// [`GangwayDynamics::forces_on_lanes`] with the top platform's motion `base` (in T) and
    /// gravity in T (m/s²) already on lanes, lane k that of `states[k]`.
    pub fn forces_on_moving_lanes(
        &self,
        states: [&GangwayState; LANES],
        base: &FrameMotion<Lanes>,
        gravity: &Vector3<Lanes>,
    ) -> [Result<GangwayForces, GangwayError>; LANES] {
        let joints = states.map(GangwayState::joints);
        let on_lanes = std::array::from_fn(|i| [0, 1, 2].map(|order| gathered(|k| joints[k][i].to_array()[order])));
        self.forces_of_joints_on_lanes(&on_lanes, gathered(|k| states[k].m_pp), base, gravity)
    }

    /// [`GangwayDynamics::forces_on_moving_lanes`] of the states whose joints are already on
    /// lanes: `joints[i]` the value, rate and acceleration of γ, α (rad, rad/s, rad/s²), l5 or
    /// l_pp (m, m/s, m/s²) for i = 0 to 3, and `m_pp` the person's mass (kg).
    pub(crate) fn forces_of_joints_on_lanes(
        &self,
        joints: &[[Lanes; 3]; 4],
        m_pp: Lanes,
        base: &FrameMotion<Lanes>,
        gravity: &Vector3<Lanes>,
    ) -> [Result<GangwayForces, GangwayError>; LANES] {
        let (q, qd, qdd) = generalized_state(|i, order| joints[i][order], base);
        let on_lanes = model::Inputs { gravity_x: gravity.x, gravity_y: gravity.y, gravity_z: gravity.z, m_pp };
        let generalized = model::inverse_dynamics_with_sin_cos(&self.derived_on_lanes, &on_lanes, &q, &qd, &qdd, sine_cosine);
        // The cylinder's length and lever of every lane at once (its sine and cosine, square root
        // and quotient), not lane by lane.
        let (length, lever) = self.cylinder_length_of(joints[1][0]);
        // Each lane's numbers out of the vectors, every vector stored once as an array.
        let (generalized, length, lever, alpha) = (generalized.data.0[0].map(lane_values), lane_values(length), lane_values(lever), lane_values(joints[1][0]));
        std::array::from_fn(|lane| self.forces_of(alpha[lane], &SVector::from_fn(|i, _| generalized[i][lane]), (length[lane], lever[lane])))
    }

    /// The forces from the generated model's generalized forces of a state at luff angle `alpha`
    /// (rad) and its luffing cylinder's length and lever ([`GangwayDynamics::cylinder_length`]):
    /// the output column of the first that is not finite, or the luffing cylinder's dead point,
    /// refused.
    fn forces_of(&self, alpha: f64, generalized: &SVector<f64, 10>, (length, lever): (f64, f64)) -> Result<GangwayForces, GangwayError> {
        if let Some(k) = generalized.iter().position(|x| !x.is_finite()) {
            return Err(GangwayError::NonFinite { quantity: FORCE_COLUMNS[k] });
        }
        // A lever below a millionth of the cylinder length is a dead point in practice.
        if lever.abs() <= 1e-6 * length {
            return Err(GangwayError::CylinderDeadPoint { alpha, lever });
        }
        Ok(GangwayForces {
            slewing_torque: generalized[model::GAMMA],
            luffing_torque: generalized[model::ALPHA],
            cylinder_force: generalized[model::ALPHA] / lever,
            cylinder_lever: lever,
            telescoping_force: generalized[model::L5],
            person_force: generalized[model::L_PP],
            // The base coordinates' forces are what the platform applies to the gangway.
            load_force: -Vector3::new(generalized[model::BASE_X], generalized[model::BASE_Y], generalized[model::BASE_Z]),
            load_moment: -Vector3::new(
                generalized[model::BASE_ROTATION_X],
                generalized[model::BASE_ROTATION_Y],
                generalized[model::BASE_ROTATION_Z],
            ),
        })
    }
}

/// The generated model's coordinates, their rates and accelerations, for joints whose value,
/// rate or acceleration (`order` 0, 1 or 2) `joint(i, order)` gives, one state's or several on
/// lanes, on a base moving as `base` (T's motion in T): the joints', then the six local base
/// coordinates' (zero, with the base's rates).
fn generalized_state<V: Value>(joint: impl Fn(usize, usize) -> V, base: &FrameMotion<V>) -> (SVector<V, 10>, SVector<V, 10>, SVector<V, 10>) {
    let (base_rates, base_accelerations) = base_coordinate_rates(base);
    let q = SVector::<V, 10>::from_fn(|i, _| if i < 4 { joint(i, 0) } else { V::zero() });
    let qd = SVector::<V, 10>::from_fn(|i, _| if i < 4 { joint(i, 1) } else { base_rates[i - 4] });
    let qdd = SVector::<V, 10>::from_fn(|i, _| if i < 4 { joint(i, 2) } else { base_accelerations[i - 4] });
    (q, qd, qdd)
}
