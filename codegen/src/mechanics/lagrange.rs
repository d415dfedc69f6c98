//! Lagrange's equations of a model's bodies, written out as expanded polynomials.
//!
//! For every body: the centre of mass `p` and orientation `R` in the (instantaneous) inertial
//! frame, the velocity `ṗ` by the total time derivative, the body-frame angular velocity from
//! `ω̂ = Rᵀ·Ṙ`, the kinetic energy `½·m·ṗ·ṗ + ½·ωᵀ·I·ω` (slender bodies: `½·I·|ṡ|²` with `s`
//! the axis direction) and the potential energy `−m·g·p`. Then for every coordinate `q_j`:
//! `Q_j = d/dt ∂T/∂q̇_j − ∂T/∂q_j + ∂V/∂q_j`, the mass matrix `M = ∂Q/∂q̈`, the bias
//! `h = Q(q̈ = 0)` and the gravity vector `g = Q(q̇ = 0, q̈ = 0)`.

use std::collections::BTreeMap;

use crate::error::ModelError;
use crate::front::model::{BodySpec, Inertia, LoadedModel};
use crate::front::parse::Scope;
use crate::ir::expression::{AlgebraError, Arena, Id, SymbolId};
use crate::ir::vector::{dot, identity, matrix_product, matrix_vector, Rotation, Vector};
use crate::mechanics::equations::Coordinate;
use crate::mechanics::kinematics::{
    angular_velocity_by, expressions, frame_declarations, frame_placements, is_moving, time_derivative, BasePlacement,
};

/// Lagrange's form of one model variant.
pub struct LagrangeForm {
    /// `Q_j` of every coordinate at the instant (local base coordinates zero).
    pub generalized_forces: Vec<Id>,
    /// The same before the local base coordinates are set to zero.
    pub unevaluated_generalized_forces: Vec<Id>,
    /// `T` at the instant (J).
    pub kinetic_energy: Id,
    /// `V` at the instant (J).
    pub potential_energy: Id,
}

/// The split of `Q = M·q̈ + h` with `g = h(q̇ = 0)`.
pub struct Split {
    pub mass_matrix: Vec<Vec<Id>>,
    pub bias: Vec<Id>,
    pub gravity: Vec<Id>,
}

/// The energies of every body and Lagrange's generalized forces from them.
pub fn derive(
    model: &LoadedModel,
    scope: &mut Scope,
    arena: &mut Arena,
    coordinates: &[Coordinate],
    gravity: &Vector,
    base: Option<&BasePlacement>,
) -> Result<LagrangeForm, ModelError> {
    let algebra = |e: AlgebraError| ModelError::schema(&model.path, None, e.to_string());
    let declarations = frame_declarations(model, scope, arena)?;
    let frames = frame_placements(model, &declarations, arena)?;
    let mut kinetic = Vec::new();
    let mut potential = Vec::new();
    for body in &model.file.bodies {
        let frame = body.frame.as_ref().map(|f| &frames[f.get_ref()]);
        let energies = BodyEnergies { model, body, frame, base, coordinates, gravity };
        energies.add(scope, arena, &mut kinetic, &mut potential)?;
    }
    let kinetic = arena.add_all(&kinetic).map_err(algebra)?;
    let potential = arena.add_all(&potential).map_err(algebra)?;

    let mut unevaluated_generalized_forces = Vec::new();
    for c in coordinates {
        let momentum = arena.derivative(kinetic, c.velocity).map_err(algebra)?;
        let momentum_rate = time_derivative(arena, coordinates, momentum).map_err(algebra)?;
        let dt_dq = arena.derivative(kinetic, c.position).map_err(algebra)?;
        let dv_dq = arena.derivative(potential, c.position).map_err(algebra)?;
        let inertial = arena.sub(momentum_rate, dt_dq).map_err(algebra)?;
        unevaluated_generalized_forces.push(arena.add(inertial, dv_dq).map_err(algebra)?);
    }

    // Evaluate at the instant: local base coordinates at zero, their rates free.
    let zero = arena.zero();
    let at_instant: BTreeMap<SymbolId, Id> = coordinates.iter().filter(|c| c.instantaneous).map(|c| (c.position, zero)).collect();
    let mut evaluate = |id: Id| arena.substitute(id, &at_instant).map_err(algebra);
    let generalized_forces = unevaluated_generalized_forces.iter().map(|&q| evaluate(q)).collect::<Result<_, _>>()?;
    let kinetic_energy = evaluate(kinetic)?;
    let potential_energy = evaluate(potential)?;
    Ok(LagrangeForm { generalized_forces, unevaluated_generalized_forces, kinetic_energy, potential_energy })
}

/// `M = ∂Q/∂q̈`, `h = Q(q̈ = 0)` and `g = Q(q̇ = 0, q̈ = 0)` of the forces `Q`.
pub fn split(arena: &mut Arena, coordinates: &[Coordinate], forces: &[Id]) -> Result<Split, AlgebraError> {
    let zero = arena.zero();
    let mut mass_matrix = Vec::new();
    for &q in forces {
        let row: Vec<Id> = coordinates.iter().map(|c| arena.derivative(q, c.acceleration)).collect::<Result<_, _>>()?;
        mass_matrix.push(row);
    }
    let no_acceleration: BTreeMap<SymbolId, Id> = coordinates.iter().map(|c| (c.acceleration, zero)).collect();
    let mut at_rest = no_acceleration.clone();
    at_rest.extend(coordinates.iter().map(|c| (c.velocity, zero)));
    let bias = forces.iter().map(|&q| arena.substitute(q, &no_acceleration)).collect::<Result<_, _>>()?;
    let gravity = forces.iter().map(|&q| arena.substitute(q, &at_rest)).collect::<Result<_, _>>()?;
    Ok(Split { mass_matrix, bias, gravity })
}

/// One body's kinetic and potential energy terms.
struct BodyEnergies<'a> {
    model: &'a LoadedModel,
    body: &'a BodySpec,
    /// The body's frame placed in the base frame, if it has one.
    frame: Option<&'a (Vector, Rotation)>,
    base: Option<&'a BasePlacement>,
    coordinates: &'a [Coordinate],
    gravity: &'a Vector,
}

impl BodyEnergies<'_> {
    fn add(&self, scope: &mut Scope, arena: &mut Arena, kinetic: &mut Vec<Id>, potential: &mut Vec<Id>) -> Result<(), ModelError> {
        let (model, body) = (self.model, self.body);
        let name = body.name.get_ref();
        let at = |what: &str| format!("body `{name}`, {what}");
        let fail = |e: AlgebraError| model.error_at(body.name.span(), format!("body `{name}`"), e.to_string());
        let mass_text = body.mass.as_ref().expect("validated: every body has a mass");
        let mass = scope.expression(arena, mass_text, &at("mass"))?;
        if is_moving(arena, self.coordinates, mass) {
            return Err(model.error_at(mass_text.span(), at("mass"), "a mass may not depend on a coordinate"));
        }
        if arena.as_number(mass).is_some_and(|m| m <= 0.0) {
            return Err(model.error_at(mass_text.span(), at("mass"), "the body has no mass: it must be positive"));
        }
        let local = expressions(scope, arena, &body.position, &at("position"))?;
        let position = self.placed_point(arena, &local).map_err(fail)?;
        let mut velocity = [arena.zero(); 3];
        for k in 0..3 {
            velocity[k] = time_derivative(arena, self.coordinates, position[k]).map_err(fail)?;
        }
        let speed_squared = dot(arena, &velocity, &velocity).map_err(fail)?;
        let half_mass = arena.scale(mass, 0.5).map_err(fail)?;
        kinetic.push(arena.mul(half_mass, speed_squared).map_err(fail)?);
        let height = dot(arena, self.gravity, &position).map_err(fail)?;
        let weight_work = arena.mul(mass, height).map_err(fail)?;
        potential.push(arena.neg(weight_work).map_err(fail)?);

        match body.inertia(model)? {
            Inertia::Point => {}
            Inertia::Full(diagonal) => {
                let inertia = expressions(scope, arena, diagonal, &at("inertia_diagonal"))?;
                let local = match &body.rotation {
                    Some(text) => scope.rotation(arena, text, &at("rotation"))?,
                    None => identity(arena),
                };
                let rotation = self.placed_rotation(arena, &local).map_err(fail)?;
                let coordinates = self.coordinates;
                let omega = angular_velocity_by(arena, &rotation, |arena, f| time_derivative(arena, coordinates, f)).map_err(fail)?;
                for k in 0..3 {
                    let omega2 = arena.powi(omega[k], 2).map_err(fail)?;
                    let half = arena.scale(inertia[k], 0.5).map_err(fail)?;
                    kinetic.push(arena.mul(half, omega2).map_err(fail)?);
                }
            }
            Inertia::Slender { transverse, axis } => {
                if body.rotation.is_some() {
                    return Err(model.error_at(
                        body.name.span(),
                        format!("body `{name}`"),
                        "a slender body is oriented by its `axis`, not by `rotation`",
                    ));
                }
                let inertia = scope.expression(arena, transverse, &at("slender_inertia"))?;
                let local = expressions(scope, arena, axis, &at("axis"))?;
                let direction = self.placed_direction(arena, &local).map_err(fail)?;
                let mut rate = [arena.zero(); 3];
                for k in 0..3 {
                    rate[k] = time_derivative(arena, self.coordinates, direction[k]).map_err(fail)?;
                }
                let rate2 = dot(arena, &rate, &rate).map_err(fail)?;
                let half = arena.scale(inertia, 0.5).map_err(fail)?;
                kinetic.push(arena.mul(half, rate2).map_err(fail)?);
            }
        }
        Ok(())
    }

    /// A point given in the body's frame, in the (instantaneous) inertial frame (m).
    fn placed_point(&self, arena: &mut Arena, local: &Vector) -> Result<Vector, AlgebraError> {
        let in_base = match self.frame {
            Some((origin, rotation)) => {
                let rotated = matrix_vector(arena, rotation, local)?;
                translated(arena, origin, &rotated)?
            }
            None => *local,
        };
        match self.base {
            Some((translation, rotation)) => {
                let rotated = matrix_vector(arena, rotation, &in_base)?;
                translated(arena, translation, &rotated)
            }
            None => Ok(in_base),
        }
    }

    /// A direction given in the body's frame, in the (instantaneous) inertial frame.
    fn placed_direction(&self, arena: &mut Arena, local: &Vector) -> Result<Vector, AlgebraError> {
        let in_base = match self.frame {
            Some((_, rotation)) => matrix_vector(arena, rotation, local)?,
            None => *local,
        };
        match self.base {
            Some((_, rotation)) => matrix_vector(arena, rotation, &in_base),
            None => Ok(in_base),
        }
    }

    /// A rotation body frame → body's frame, as inertial ← body.
    fn placed_rotation(&self, arena: &mut Arena, local: &Rotation) -> Result<Rotation, AlgebraError> {
        let in_base = match self.frame {
            Some((_, rotation)) => matrix_product(arena, rotation, local)?,
            None => *local,
        };
        match self.base {
            Some((_, rotation)) => matrix_product(arena, rotation, &in_base),
            None => Ok(in_base),
        }
    }
}

/// `origin + v`.
fn translated(arena: &mut Arena, origin: &Vector, v: &Vector) -> Result<Vector, AlgebraError> {
    let mut out = *v;
    for k in 0..3 {
        out[k] = arena.add(origin[k], v[k])?;
    }
    Ok(out)
}
