//! Kinematics both derivations share: time derivatives, angular velocities, the model's frames
//! and the moving base's placement.
//!
//! A moving base is placed by six local coordinates: a translation `(δx, δy, δz)` along its axes
//! and a rotation `Rz(δψ)·Rx(δφ)·Ry(δθ)` after it, so a point `r` of the base is at `δx + R(δ)·r`
//! in a frame fixed at the base's current pose. Their positions are zero at the instant of
//! evaluation (second-order truncation in the arena), their rates are the base's twist.

use std::collections::BTreeMap;

use crate::error::ModelError;
use crate::front::model::LoadedModel;
use crate::front::parse::Scope;
use crate::ir::expression::{AlgebraError, Arena, Id};
use crate::ir::vector::{elementary_rotation, identity, matrix_product, matrix_vector, Rotation, Vector};
use crate::mechanics::equations::Coordinate;

/// The local base placement of a moving base: translation (m) and rotation of the base in the
/// frame fixed at its pose of the instant, in the local base coordinates.
pub type BasePlacement = (Vector, Rotation);

/// `δx + Rz(δψ)·Rx(δφ)·Ry(δθ)` from the six local base positions (translation x, y, z, rotation
/// x, y, z).
pub fn base_placement(arena: &mut Arena, positions: &[Id; 6]) -> Result<BasePlacement, AlgebraError> {
    let rz = elementary_rotation(arena, 2, positions[5])?;
    let rx = elementary_rotation(arena, 0, positions[3])?;
    let ry = elementary_rotation(arena, 1, positions[4])?;
    let rzx = matrix_product(arena, &rz, &rx)?;
    let rotation = matrix_product(arena, &rzx, &ry)?;
    Ok(([positions[0], positions[1], positions[2]], rotation))
}

/// The total time derivative `Σ_j ∂f/∂q_j·q̇_j + ∂f/∂q̇_j·q̈_j`; parameters and inputs are
/// constant in time.
pub fn time_derivative(arena: &mut Arena, coordinates: &[Coordinate], f: Id) -> Result<Id, AlgebraError> {
    let mut terms = Vec::new();
    for c in coordinates {
        debug_assert!(!arena.dependencies(f).contains(c.acceleration), "no third derivatives in Lagrange's equations");
        for (of, rate) in [(c.position, c.velocity), (c.velocity, c.acceleration)] {
            let partial = arena.derivative(f, of)?;
            if arena.as_number(partial) != Some(0.0) {
                let rate = arena.symbol_node(rate);
                terms.push(arena.mul(partial, rate)?);
            }
        }
    }
    arena.add_all(&terms)
}

/// Body-frame angular velocity from `ω̂ = Rᵀ·Ṙ`: `(ω̂[2][1], ω̂[0][2], ω̂[1][0])`, with the time
/// derivative `derivative` (the plain one, or one that sees through intermediate symbols).
pub fn angular_velocity_by(
    arena: &mut Arena,
    rotation: &Rotation,
    mut derivative: impl FnMut(&mut Arena, Id) -> Result<Id, AlgebraError>,
) -> Result<Vector, AlgebraError> {
    let mut rate = [[arena.zero(); 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            rate[i][j] = derivative(arena, rotation[i][j])?;
        }
    }
    let entry = |arena: &mut Arena, i: usize, j: usize| -> Result<Id, AlgebraError> {
        let mut terms = Vec::with_capacity(3);
        for k in 0..3 {
            terms.push(arena.mul(rotation[k][i], rate[k][j])?);
        }
        arena.add_all(&terms)
    };
    Ok([entry(arena, 2, 1)?, entry(arena, 0, 2)?, entry(arena, 1, 0)?])
}

/// A declared frame as written: its parent (an index into the declarations, `None` for the base
/// frame), its origin in the parent (m) and its rotation parent ← frame.
pub struct FrameDeclaration {
    pub name: String,
    pub parent: Option<usize>,
    pub origin: Vector,
    pub rotation: Rotation,
}

/// Every declared frame of the model, in declaration order (parents before children).
pub fn frame_declarations(model: &LoadedModel, scope: &mut Scope, arena: &mut Arena) -> Result<Vec<FrameDeclaration>, ModelError> {
    let frames = &model.file.frames;
    let mut declarations = Vec::with_capacity(frames.len());
    for frame in frames {
        let name = frame.name.get_ref();
        let context = |what: &str| format!("frame `{name}`, {what}");
        let rotation = match &frame.rotation {
            Some(text) => scope.rotation(arena, text, &context("rotation"))?,
            None => identity(arena),
        };
        let origin = match &frame.origin {
            Some(origin) => expressions(scope, arena, origin, &context("origin"))?,
            None => [arena.zero(); 3],
        };
        // Validated: a parent is declared before its children.
        let parent = frame.parent.as_ref().map(|p| frames.iter().position(|f| f.name.get_ref() == p.get_ref()).expect("validated parent"));
        declarations.push(FrameDeclaration { name: name.clone(), parent, origin, rotation });
    }
    Ok(declarations)
}

/// Origin (m) and rotation of every declared frame in the base frame, by name.
pub fn frame_placements(
    model: &LoadedModel,
    declarations: &[FrameDeclaration],
    arena: &mut Arena,
) -> Result<BTreeMap<String, (Vector, Rotation)>, ModelError> {
    let mut placements: Vec<(Vector, Rotation)> = Vec::with_capacity(declarations.len());
    for (frame, declaration) in model.file.frames.iter().zip(declarations) {
        let name = frame.name.get_ref();
        let fail = |e: AlgebraError| model.error_at(frame.name.span(), format!("frame `{name}`"), e.to_string());
        let placement = match declaration.parent.map(|p| placements[p]) {
            Some((parent_origin, parent_rotation)) => {
                let mut placed = matrix_vector(arena, &parent_rotation, &declaration.origin).map_err(fail)?;
                for k in 0..3 {
                    placed[k] = arena.add(parent_origin[k], placed[k]).map_err(fail)?;
                }
                (placed, matrix_product(arena, &parent_rotation, &declaration.rotation).map_err(fail)?)
            }
            None => (declaration.origin, declaration.rotation),
        };
        placements.push(placement);
    }
    Ok(declarations.iter().map(|d| d.name.clone()).zip(placements).collect())
}

/// The three expressions of a vector field of the model (`context[k]` names each in errors).
pub fn expressions(
    scope: &mut Scope,
    arena: &mut Arena,
    texts: &[toml::Spanned<String>; 3],
    context: &str,
) -> Result<Vector, ModelError> {
    let mut out = [arena.zero(); 3];
    for k in 0..3 {
        out[k] = scope.expression(arena, &texts[k], &format!("{context}[{k}]"))?;
    }
    Ok(out)
}

/// Whether `id` depends on a coordinate's position.
pub fn is_moving(arena: &Arena, coordinates: &[Coordinate], id: Id) -> bool {
    let dependencies = arena.dependencies(id);
    coordinates.iter().any(|c| dependencies.contains(c.position))
}
