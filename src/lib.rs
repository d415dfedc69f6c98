//! Dynamics of motion-compensated offshore gangways.
//!
//! The closed-form Lagrangian dynamics of the gangway (and of the textbook models the tests
//! use) are generated from `models/*.toml` into `generated/` at build time; see
//! [`generated`].

#[path = "../generated/mod.rs"]
pub mod generated;
