//! The machine: the stabilising platform on the ship's deck (the 3UPU/UP, or the six-legged
//! Stewart platform, by [`PlatformKind`]) and the RRP gangway on its top platform (docs/model.md's
//! frames, names and signs).
//!
//! [`Machine::solve`] takes one [`State`] (the deck's motion, the platform's command, the
//! gangway's joints and the person) to every actuator force ([`Forces`]);
//! [`Machine::solve_batch`] takes a slice of them, and [`Machine::solve_batch_columns`] the same
//! states side by side ([`StateColumns`]), eight or four at a time on SIMD lanes. Inside: the
//! [`Parameters`] with docs/model.md's names, the deck's six degrees of freedom ([`DeckMotion`]), the
//! platform's geometry, levelling and virtual-work leg forces ([`PlatformGeometry`], and the
//! hexapod's [`HexapodGeometry`] with its full compensation [`held_coordinates`]), the
//! gangway's generated dynamics ([`GangwayDynamics`]) on the top platform as its moving base,
//! and the gangway's inverse kinematics ([`gangway_joints`]).
//!
//! ```
//! use gangway::machine::{GangwayDynamics, GangwayParameters, GangwayState};
//! use gangway::math::{FrameMotion, Trajectory};
//! use nalgebra::Vector3;
//!
//! let dynamics = GangwayDynamics::new(GangwayParameters::default());
//! // Gangway level and straight ahead, 2.2 m out, an 80 kg person standing 1 m from the pitch axis.
//! let state = GangwayState { l5: Trajectory::at_rest(2.2), l_pp: Trajectory::at_rest(1.0), m_pp: 80.0, ..Default::default() };
//! let forces = dynamics.forces(&state, &FrameMotion::still(), &Vector3::new(0.0, 0.0, -9.81))?;
//! // The platform carries the whole weight of the gangway and the person.
//! let p = dynamics.parameters();
//! let total = p.m_slew + p.m_main + p.m_tele + 80.0 + p.m_cyl_barrel + p.m_cyl_rod;
//! assert!((forces.load_force.z + total * 9.81).abs() < 1e-9);
//! // Holding the arm level takes a positive luffing torque (it raises the tip).
//! assert!(forces.luffing_torque > 0.0);
//! # Ok::<(), gangway::machine::GangwayError>(())
//! ```

mod deck;
mod gangway_dynamics;
mod hexapod;
mod hexapod_joints;
mod holding;
mod inverse_kinematics;
mod jacobian_condition;
mod levelling;
mod load_model;
mod moving_base;
mod parameters;
mod per_leg;
mod platform;
mod platform_kind;
mod solve;

pub use deck::DeckMotion;
pub use gangway_dynamics::{GangwayDynamics, GangwayError, GangwayForces, GangwayState, Lane, LANES};
pub use inverse_kinematics::{gangway_joints, tip_position, ReachError};
pub use hexapod::{HexapodGeometry, HexapodLegs, HexapodPose};
pub use hexapod_joints::{HexapodJoints, HexapodRestError};
pub use holding::held_coordinates;
pub use levelling::levelling_angles;
pub use load_model::{LoadModel, UnknownLoadModel};
pub use moving_base::{base_coordinate_rates, top_platform_motion, top_platform_motion_at};
pub use parameters::{plausible_range, read_text_file, readable_number, GangwayParameters, ParameterError, ParameterValueError, Parameters, MIN_LEG_SEPARATION_DEG};
pub use per_leg::PerLeg;
pub use platform_kind::{PlatformKind, UnknownPlatformKind};
pub use platform::{LegMotion, Legs, Moving, PlatformError, PlatformGeometry, PlatformPose, Poses, Wrench, MAX_CONDITION};
pub use solve::{
    Column, ColumnLengthError, DeckColumns, Forces, Formed, GangwayColumns, Machine, PlatformColumns, PlatformCommand, SolveError, State, StateColumns,
    TrajectoryColumns,
};
