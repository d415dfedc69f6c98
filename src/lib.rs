//! Dynamics of motion-compensated offshore gangways.
//!
//! The closed-form Lagrangian dynamics of the gangway (and of the textbook models the tests
//! use) are generated from `models/*.toml` into `generated/` at build time ([`generated`]);
//! [`gangway`] wraps them in typed states and forces, and [`moving_base`] turns the motion of
//! the top platform into the rates of the generated model's base coordinates.
//!
//! ```
//! use gangway::gangway::{GangwayDynamics, GangwayState, Parameters};
//! use gangway::moving_base::BaseMotion;
//! use nalgebra::Vector3;
//!
//! let dynamics = GangwayDynamics::new(Parameters::default());
//! // Gangway level and straight ahead, 2.2 m out, an 80 kg person standing 1 m from the pitch axis.
//! let state = GangwayState { l5: [2.2, 0.0, 0.0], l_pp: [1.0, 0.0, 0.0], m_pp: 80.0, ..Default::default() };
//! let forces = dynamics.forces(&state, &BaseMotion::still(), &Vector3::new(0.0, 0.0, -9.81))?;
//! // The platform carries the whole weight of the gangway and the person.
//! let p = dynamics.parameters();
//! let total = p.m_slew + p.m_main + p.m_tele + 80.0 + p.m_cyl_barrel + p.m_cyl_rod;
//! assert!((forces.load_force.z + total * 9.81).abs() < 1e-9);
//! // Holding the arm level takes a positive luffing torque (it raises the tip).
//! assert!(forces.luffing_torque > 0.0);
//! # Ok::<(), gangway::gangway::GangwayError>(())
//! ```

#[path = "../generated/mod.rs"]
pub mod generated;

pub mod deck;
pub mod gangway;
pub mod inverse_kinematics;
pub mod levelling;
pub mod motion;
pub mod moving_base;
pub mod number_rows;
pub mod parameters;
pub mod platform;
pub mod report;
pub mod scenario;
pub mod simulation;
pub mod solver;
pub mod state_table;

pub use parameters::Parameters;
pub use solver::{Forces, Gangway, LoadModel, PlatformCommand, SolveError, State};
