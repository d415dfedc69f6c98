//! The back end: from derived equations to Rust. [`graph`] turns expressions into a shared graph
//! of operations (nested form, common-subexpression elimination, operation counts), [`emit`]
//! writes it out. It sees only [`crate::mechanics::Equations`], never the model file.

pub mod emit;
pub mod graph;
