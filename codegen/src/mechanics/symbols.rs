//! The symbols of a derivation: one per scalar parameter (three per vector), one per input, and
//! a position, rate and acceleration per coordinate, the moving base's six included; each bound
//! to its name in the model's scope.

use crate::error::ModelError;
use crate::front::model::{CoordinateKind, LoadedModel, ParameterValue, BASE_COORDINATES};
use crate::front::parse::Scope;
use crate::ir::expression::{AlgebraError, Arena, Id, SymbolKind};
use crate::mechanics::equations::{Actuation, Coordinate, DefaultValue, Input, Parameter, Variant};

/// Every symbol of one model variant.
pub struct Symbols {
    pub parameters: Vec<Parameter>,
    pub inputs: Vec<Input>,
    /// The model's coordinates, then (for a moving base) the six local base coordinates.
    pub coordinates: Vec<Coordinate>,
    /// Positions of the local base coordinates: translation x, y, z (m), rotation x, y, z (rad).
    pub base_positions: Option<[Id; 6]>,
}

/// Adds the symbols of `model` for `variant` to `arena` and binds their names in `scope`.
pub fn declare(model: &LoadedModel, variant: Variant, scope: &mut Scope, arena: &mut Arena) -> Result<Symbols, ModelError> {
    let file = &model.file;
    let algebra = |e: AlgebraError| ModelError::schema(&model.path, None, e.to_string());
    let mut parameters = Vec::new();
    for p in &file.parameters {
        let name = p.name.get_ref();
        let (symbols, default) = match p.value.get_ref() {
            ParameterValue::Scalar(value) => {
                let kind = SymbolKind::Parameter { name: name.clone(), component: None };
                let (symbol, node) = arena.add_symbol(name, kind, false).map_err(algebra)?;
                scope.bind_scalar(name, node);
                (vec![symbol], DefaultValue::Scalar(*value))
            }
            ParameterValue::Vector(value) => {
                let mut symbols = Vec::new();
                let mut nodes = [arena.zero(); 3];
                for (k, node) in nodes.iter_mut().enumerate() {
                    let kind = SymbolKind::Parameter { name: name.clone(), component: Some(k) };
                    let (symbol, added) = arena.add_symbol(&format!("{name}[{k}]"), kind, false).map_err(algebra)?;
                    symbols.push(symbol);
                    *node = added;
                }
                scope.bind_vector(name, nodes);
                (symbols, DefaultValue::Vector(*value))
            }
        };
        parameters.push(Parameter { name: name.clone(), default, unit: p.unit.clone(), description: p.description.clone(), symbols });
    }
    let mut inputs = Vec::new();
    for i in &file.inputs {
        let name = i.name.get_ref();
        let (symbol, node) = arena.add_symbol(name, SymbolKind::Input { name: name.clone() }, false).map_err(algebra)?;
        scope.bind_scalar(name, node);
        inputs.push(Input { name: name.clone(), unit: i.unit.clone(), description: i.description.clone(), symbol });
    }
    let mut coordinates: Vec<Coordinate> = Vec::new();
    for c in &file.coordinates {
        let actuation = match c.kind {
            CoordinateKind::Actuated => Actuation::Actuated,
            CoordinateKind::Prescribed => Actuation::Prescribed,
        };
        let declared = Declared { name: c.name.get_ref(), actuation, unit: &c.unit, description: &c.description, instantaneous: false };
        let node = add_coordinate(arena, &mut coordinates, declared).map_err(algebra)?;
        scope.bind_scalar(c.name.get_ref(), node);
    }
    let base_positions = match variant {
        Variant::FixedBase => None,
        Variant::MovingBase => {
            let mut positions = [arena.zero(); 6];
            for (position, (name, unit, description)) in positions.iter_mut().zip(BASE_COORDINATES) {
                let declared = Declared { name, actuation: Actuation::Prescribed, unit, description, instantaneous: true };
                *position = add_coordinate(arena, &mut coordinates, declared).map_err(algebra)?;
            }
            Some(positions)
        }
    };
    Ok(Symbols { parameters, inputs, coordinates, base_positions })
}

/// A coordinate as declared, before its symbols exist.
struct Declared<'a> {
    name: &'a str,
    actuation: Actuation,
    unit: &'a str,
    description: &'a str,
    instantaneous: bool,
}

/// Adds the position, rate (`_d`) and acceleration (`_dd`) symbols of a coordinate; returns the
/// position's node.
fn add_coordinate(arena: &mut Arena, coordinates: &mut Vec<Coordinate>, declared: Declared) -> Result<Id, AlgebraError> {
    let coordinate = coordinates.len();
    let name = declared.name;
    let (position, node) = arena.add_symbol(name, SymbolKind::Position { coordinate }, declared.instantaneous)?;
    let (velocity, _) = arena.add_symbol(&format!("{name}_d"), SymbolKind::Velocity { coordinate }, false)?;
    let (acceleration, _) = arena.add_symbol(&format!("{name}_dd"), SymbolKind::Acceleration { coordinate }, false)?;
    coordinates.push(Coordinate {
        name: name.to_owned(),
        actuation: declared.actuation,
        unit: declared.unit.to_owned(),
        description: declared.description.to_owned(),
        position,
        velocity,
        acceleration,
        instantaneous: declared.instantaneous,
    });
    Ok(node)
}
