//! What a derivation produces: the equations of one model variant with their symbols, the only
//! thing the back end sees (it never reads the model file's schema).

use crate::ir::expression::{Arena, Id, SymbolId};

/// Which equations to derive from a model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The base frame is the inertial frame (or the model has no moving base).
    FixedBase,
    /// The base frame moves: six local base coordinates are added.
    MovingBase,
}

/// Whether a coordinate is driven by an actuator or prescribed by the operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Actuation {
    Actuated,
    Prescribed,
}

impl Actuation {
    /// The word the model file uses.
    pub fn name(self) -> &'static str {
        match self {
            Actuation::Actuated => "actuated",
            Actuation::Prescribed => "prescribed",
        }
    }
}

/// One Lagrangian coordinate and its symbols.
#[derive(Clone, Debug)]
pub struct Coordinate {
    pub name: String,
    pub actuation: Actuation,
    pub unit: String,
    pub description: String,
    pub position: SymbolId,
    pub velocity: SymbolId,
    pub acceleration: SymbolId,
    /// A local base coordinate: its position is zero where the equations are evaluated.
    pub instantaneous: bool,
}

/// A parameter's default value, in the parameter's unit.
#[derive(Clone, Debug, PartialEq)]
pub enum DefaultValue {
    Scalar(f64),
    Vector([f64; 3]),
}

#[derive(Clone, Debug)]
pub struct Parameter {
    pub name: String,
    pub default: DefaultValue,
    pub unit: String,
    pub description: String,
    /// One symbol for a scalar, three for a vector.
    pub symbols: Vec<SymbolId>,
}

#[derive(Clone, Debug)]
pub struct Input {
    pub name: String,
    pub unit: String,
    pub description: String,
    pub symbol: SymbolId,
}

/// The derived equations of one model variant.
pub struct Equations {
    /// Module name of the generated code.
    pub module: String,
    pub description: String,
    /// The model file the equations come from, as given to the generator.
    pub source: String,
    pub variant: Variant,
    pub arena: Arena,
    pub coordinates: Vec<Coordinate>,
    pub parameters: Vec<Parameter>,
    pub inputs: Vec<Input>,
    /// `Q_j` for every coordinate, expanded (Lagrange's form).
    pub generalized_forces: Vec<Id>,
    /// `M[j][k] = ∂Q_j/∂q̈_k` (symmetric).
    pub mass_matrix: Vec<Vec<Id>>,
    pub bias: Vec<Id>,
    pub gravity: Vec<Id>,
    pub kinetic_energy: Id,
    pub potential_energy: Id,
    /// The same quantities before the local base coordinates are set to zero, kept for the
    /// expanded-size statistics.
    pub unevaluated_generalized_forces: Vec<Id>,
    /// `Q_j` in Kane's form over intermediate symbols (`mechanics::kane`): the same forces, the
    /// structure of each body's motion kept.
    pub structured_generalized_forces: Vec<Id>,
}
