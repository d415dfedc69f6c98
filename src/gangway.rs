//! The gangway's joint forces on a moving top platform, from the generated dynamics.
//!
//! A typed wrapper over `generated::gangway`: the state of the slew, luff and telescope joints
//! and of the person, the motion of the top platform T, and gravity expressed in T go in; the
//! slewing and luffing torques, the luffing-cylinder and telescoping forces, the person's force
//! and the gangway's wrench on the platform come out.

use nalgebra::{SVector, Vector3};
use thiserror::Error;

use crate::generated::gangway as model;
use crate::moving_base::BaseMotion;

pub use model::Parameters;

/// Slew, luff, telescope and the person's position, each with its first two time derivatives.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GangwayState {
    /// Slew angle γ about z_T (rad), its rate (rad/s) and acceleration (rad/s²).
    pub gamma: [f64; 3],
    /// Luff angle α, positive raising the tip (rad), rate, acceleration.
    pub alpha: [f64; 3],
    /// Telescoping length l5 from the pitch axis to the tip (m), rate (m/s), acceleration (m/s²).
    pub l5: [f64; 3],
    /// Distance of the person from the pitch axis along the gangway (m), rate, acceleration.
    pub l_pp: [f64; 3],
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
    /// A state value is NaN or infinite.
    #[error("the gangway state holds a non-finite value")]
    NonFinite,
}

/// The gangway's generated dynamics with one parameter set.
pub struct GangwayDynamics {
    parameters: Parameters<f64>,
    derived: model::DerivedParameters<f64>,
}

impl GangwayDynamics {
    pub fn new(parameters: Parameters<f64>) -> GangwayDynamics {
        GangwayDynamics { derived: model::DerivedParameters::new(&parameters), parameters }
    }

    pub fn parameters(&self) -> &Parameters<f64> {
        &self.parameters
    }

    /// Luffing-cylinder length l4 (m) and its derivative with respect to the luff angle ∂l4/∂α (m/rad).
    pub fn cylinder_length(&self, alpha: f64) -> (f64, f64) {
        let p = &self.parameters;
        let angle = alpha + p.sigma;
        let length = (p.l_b1 * p.l_b1 + p.l_b2 * p.l_b2 - 2.0 * p.l_b1 * p.l_b2 * angle.cos()).sqrt();
        (length, p.l_b1 * p.l_b2 * angle.sin() / length)
    }

    /// Total mass of the gangway's bodies and the person (kg).
    pub fn total_mass(&self, m_pp: f64) -> f64 {
        let p = &self.parameters;
        p.m_slew + p.m_main + p.m_tele + m_pp + p.m_cyl_barrel + p.m_cyl_rod
    }

    /// The weight of the gangway and the person at their combined centre of gravity in the
    /// current configuration, as a wrench on the top platform (in T, about the T origin): the
    /// generated gravity terms of the base coordinates, which are exactly `−(W, r_cog × W)`.
    pub fn weight_load(&self, state: &GangwayState, gravity: &Vector3<f64>) -> crate::platform::Wrench {
        let joints = [state.gamma, state.alpha, state.l5, state.l_pp];
        let q = SVector::<f64, 10>::from_fn(|i, _| if i < 4 { joints[i][0] } else { 0.0 });
        let inputs = model::Inputs { gravity_x: gravity.x, gravity_y: gravity.y, gravity_z: gravity.z, m_pp: state.m_pp };
        let g = model::gravity(&self.derived, &inputs, &q);
        crate::platform::Wrench {
            force: -Vector3::new(g[model::BASE_X], g[model::BASE_Y], g[model::BASE_Z]),
            moment: -Vector3::new(g[model::BASE_ROTATION_X], g[model::BASE_ROTATION_Y], g[model::BASE_ROTATION_Z]),
        }
    }

    /// Joint forces and platform load for `state` on a base moving as `base`, with gravity
    /// `gravity` expressed in T (m/s²; (0, 0, −g) on a level platform).
    pub fn forces(&self, state: &GangwayState, base: &BaseMotion, gravity: &Vector3<f64>) -> Result<GangwayForces, GangwayError> {
        let (base_rates, base_accelerations) = base.coordinate_rates();
        let joints = [state.gamma, state.alpha, state.l5, state.l_pp];
        let q = SVector::<f64, 10>::from_fn(|i, _| if i < 4 { joints[i][0] } else { 0.0 });
        let qd = SVector::<f64, 10>::from_fn(|i, _| if i < 4 { joints[i][1] } else { base_rates[i - 4] });
        let qdd = SVector::<f64, 10>::from_fn(|i, _| if i < 4 { joints[i][2] } else { base_accelerations[i - 4] });
        let inputs = model::Inputs { gravity_x: gravity.x, gravity_y: gravity.y, gravity_z: gravity.z, m_pp: state.m_pp };
        let generalized = model::inverse_dynamics(&self.derived, &inputs, &q, &qd, &qdd);
        if !generalized.iter().all(|x| x.is_finite()) {
            return Err(GangwayError::NonFinite);
        }
        let (length, lever) = self.cylinder_length(state.alpha[0]);
        // A lever below a millionth of the cylinder length is a dead point in practice.
        if lever.abs() <= 1e-6 * length {
            return Err(GangwayError::CylinderDeadPoint { alpha: state.alpha[0], lever });
        }
        Ok(GangwayForces {
            slewing_torque: generalized[model::GAMMA],
            luffing_torque: generalized[model::ALPHA],
            cylinder_force: generalized[model::ALPHA] / lever,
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
