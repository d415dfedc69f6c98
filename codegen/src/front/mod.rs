//! The front end: the model file's schema and validation ([`model`], which owns the reserved
//! names of the moving base's coordinates) and the parser of its expressions into the arena
//! ([`parse`], through `syn`).

pub mod model;
pub mod parse;
