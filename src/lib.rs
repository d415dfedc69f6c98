//! Dynamics of motion-compensated offshore gangways.
//!
//! The closed-form Lagrangian dynamics of the gangway (and of the textbook models the tests
//! use) are generated from `models/*.toml` into `generated/` at build time ([`generated`]). The
//! rest of the crate is eight folders, each depending only on those listed before it:
//!
//! - [`math`]: time jets (exact rates and accelerations), rotations, the motion of a frame;
//! - [`duty`]: what a history asks of an actuator: rainflow cycles, damage-equivalent loads,
//!   Miner damage, power and hydraulic flow (it depends only on [`line_cap`]);
//! - [`machine`]: the whole machine ([`Machine`]): parameters, deck, platform, the gangway's
//!   dynamics and inverse kinematics, one state solved into every actuator force;
//! - [`io`]: states read from CSV and solved into rows of forces;
//! - [`vessel`]: vessel files and their RAOs, interpolated in frequency and heading;
//! - [`sea`]: wave spectra, sea states drawn into components, the vessel's and the deck's motion;
//! - [`scenario`]: scenario files, their simulation under each compensation scheme, reports;
//! - [`operability`]: operability studies over a scatter table: workability and what binds.
//!
//! The types most uses need are re-exported here; see [`Machine`] for an example.

#[path = "../generated/mod.rs"]
pub mod generated;

pub mod csv_records;
pub mod duty;
pub mod io;
pub mod line_cap;
pub mod machine;
pub mod math;
pub mod operability;
pub mod scenario;
pub mod sea;
pub mod vessel;

pub use machine::{DeckMotion, Forces, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, SolveError, State};
pub use math::Trajectory;
