//! The back end: from derived equations to Rust, seeing only [`crate::mechanics::Equations`],
//! never the model file. [`graph`] turns expressions into a shared graph of operations (nested
//! form, common-subexpression elimination, operation counts); [`plan`] decides everything to
//! emit (the form of `inverse_dynamics`, the hoisted parameter-only work, each function's
//! [`listing`] under the [`names`] a reviewer reads); [`emit`] writes the Rust and [`text`] the
//! same listings in math notation for the snapshots.

pub mod emit;
pub mod graph;
pub mod listing;
pub mod names;
pub mod plan;
pub mod text;
