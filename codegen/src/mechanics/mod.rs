//! Mechanics: from a model's bodies to its equations of motion.
//!
//! Two sibling derivations share the symbols ([`symbols`]) and the kinematics ([`kinematics`]):
//! [`lagrange`] writes Lagrange's equations out as expanded polynomials (the mass matrix, bias,
//! gravity and energies come from these), [`kane`] the same generalized forces in Kane's form
//! over the model's frames (the structured form `inverse_dynamics` can be emitted from). [`derive`]
//! runs both and returns [`Equations`], all the back end sees.

pub mod equations;
pub mod kane;
pub mod kinematics;
pub mod lagrange;
pub mod symbols;

pub use equations::{Actuation, Coordinate, DefaultValue, Equations, Input, Parameter, Variant};

use crate::error::ModelError;
use crate::front::model::LoadedModel;
use crate::front::parse::Scope;
use crate::ir::expression::{AlgebraError, Arena};
use kinematics::{base_placement, expressions, is_moving};

/// Derives the equations of `model` for `variant`: Lagrange's and Kane's forms of the same
/// generalized forces, and the split of Lagrange's into mass matrix, bias and gravity.
pub fn derive(model: &LoadedModel, variant: Variant) -> Result<Equations, ModelError> {
    let file = &model.file;
    let mut arena = Arena::new();
    let mut scope = Scope::new(model);
    let algebra = |e: AlgebraError| ModelError::schema(&model.path, None, e.to_string());
    let symbols = symbols::declare(model, variant, &mut scope, &mut arena)?;
    let coordinates = &symbols.coordinates;

    let gravity = expressions(&mut scope, &mut arena, &file.gravity, "gravity")?;
    if (0..3).any(|k| is_moving(&arena, coordinates, gravity[k])) {
        return Err(model.error_at(file.gravity[0].span(), "gravity".to_owned(), "gravity may not depend on a coordinate"));
    }
    let base = match &symbols.base_positions {
        Some(positions) => Some(base_placement(&mut arena, positions).map_err(algebra)?),
        None => None,
    };
    let lagrange = lagrange::derive(model, &mut scope, &mut arena, coordinates, &gravity, base.as_ref())?;
    let structured_generalized_forces = kane::generalized_forces(model, &scope, &mut arena, coordinates, &gravity, base.as_ref())?;
    let split = lagrange::split(&mut arena, coordinates, &lagrange.generalized_forces).map_err(algebra)?;

    let (module, description) = naming(model, variant);
    Ok(Equations {
        module,
        description,
        source: model.path.clone(),
        variant,
        arena,
        coordinates: symbols.coordinates,
        parameters: symbols.parameters,
        inputs: symbols.inputs,
        generalized_forces: lagrange.generalized_forces,
        mass_matrix: split.mass_matrix,
        bias: split.bias,
        gravity: split.gravity,
        kinetic_energy: lagrange.kinetic_energy,
        potential_energy: lagrange.potential_energy,
        unevaluated_generalized_forces: lagrange.unevaluated_generalized_forces,
        structured_generalized_forces,
    })
}

/// The generated module's name and documentation for `variant`.
fn naming(model: &LoadedModel, variant: Variant) -> (String, String) {
    let file = &model.file;
    let description = file.description.trim();
    match (variant, file.moving_base) {
        (Variant::FixedBase, true) => (
            format!("{}_fixed_base", file.name),
            format!("{description}\n\nFixed-base variant: the base frame is taken as inertial (no base coordinates)."),
        ),
        (Variant::MovingBase, _) => (
            file.name.clone(),
            format!(
                "{description}\n\nMoving-base variant: six local base coordinates follow the gangway's own; their \
                 positions are zero at the instant of evaluation, their rates are the base's twist in the \
                 base frame, and their generalized forces are the wrench that the base applies to the \
                 mechanism (force, then moment about the base origin, in the base frame)."
            ),
        ),
        (Variant::FixedBase, false) => (file.name.clone(), description.to_owned()),
    }
}
