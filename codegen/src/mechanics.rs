//! Kinematics, energies and Lagrange's equations of a model's bodies.
//!
//! For every body: the centre of mass `p` and orientation `R` in the (instantaneous) inertial
//! frame, the velocity `ṗ` by the total time derivative, the body-frame angular velocity from
//! `ω̂ = Rᵀ·Ṙ`, the kinetic energy `½·m·ṗ·ṗ + ½·ωᵀ·I·ω` (slender bodies: `½·I·|ṡ|²` with `s`
//! the axis direction) and the potential energy `−m·g·p`. Then for every coordinate `q_j`:
//! `Q_j = d/dt ∂T/∂q̇_j − ∂T/∂q_j + ∂V/∂q_j`, the mass matrix `M = ∂Q/∂q̈`, the bias
//! `h = Q(q̈ = 0)` and the gravity vector `g = Q(q̇ = 0, q̈ = 0)`.
//!
//! A moving base adds six local coordinates of the base frame: a translation `(δx, δy, δz)`
//! along its axes and a rotation `Rz(δψ)·Rx(δφ)·Ry(δθ)` after it, so a point `r` of the base is at
//! `δx + R(δ)·r` in a frame fixed at the base's current pose. Their positions are zero at the
//! instant of evaluation (second-order truncation in the arena), their rates are the base's twist.

use std::collections::BTreeMap;

use crate::error::ModelError;
use crate::expression::{AlgebraError, Arena, Id, SymbolId, SymbolKind};
use crate::model::{CoordinateKind, Inertia, LoadedModel, ParameterValue};
use crate::parse::{elementary_rotation, matrix_product, matrix_vector, Rotation, Scope};

/// Which equations to derive from a model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The base frame is the inertial frame (or the model has no moving base).
    FixedBase,
    /// The base frame moves: six local base coordinates are added.
    MovingBase,
}

/// One Lagrangian coordinate and its symbols.
#[derive(Clone, Debug)]
pub struct Coordinate {
    pub name: String,
    pub kind: CoordinateKind,
    pub unit: String,
    pub description: String,
    pub position: SymbolId,
    pub velocity: SymbolId,
    pub acceleration: SymbolId,
    /// A local base coordinate: its position is zero where the equations are evaluated.
    pub instantaneous: bool,
}

#[derive(Clone, Debug)]
pub struct Parameter {
    pub name: String,
    pub value: ParameterValue,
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
    /// `Q_j` for every coordinate.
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
    /// `Q_j` in Kane's form over intermediate symbols ([`crate::kane`]): the same forces, the
    /// structure of each body's motion kept; `inverse_dynamics` is emitted from these.
    pub structured_generalized_forces: Vec<Id>,
}

/// The names, units and meaning of the six local base coordinates.
pub const BASE_COORDINATES: [(&str, &str, &str); 6] = [
    ("base_x", "m", "translation of the base along its own x axis at the current instant"),
    ("base_y", "m", "translation of the base along its own y axis at the current instant"),
    ("base_z", "m", "translation of the base along its own z axis at the current instant"),
    ("base_rotation_x", "rad", "rotation of the base about its own x axis at the current instant"),
    ("base_rotation_y", "rad", "rotation of the base about its own y axis at the current instant"),
    ("base_rotation_z", "rad", "rotation of the base about its own z axis at the current instant"),
];

/// Derives Lagrange's equations of `model` for `variant`.
pub fn derive(model: &LoadedModel, variant: Variant) -> Result<Equations, ModelError> {
    let file = &model.file;
    let mut arena = Arena::new();
    let mut scope = Scope::new(model);
    let algebra = |e: AlgebraError| ModelError::schema(&model.path, None, e.to_string());

    let mut parameters = Vec::new();
    for p in &file.parameters {
        let name = p.name.get_ref();
        let symbols = match p.value.get_ref() {
            ParameterValue::Scalar(_) => {
                let (symbol, node) = arena
                    .add_symbol(name, SymbolKind::Parameter { name: name.clone(), component: None }, false)
                    .map_err(algebra)?;
                scope.bind_scalar(name, node);
                vec![symbol]
            }
            ParameterValue::Vector(_) => {
                let mut symbols = Vec::new();
                let mut nodes = Vec::new();
                for k in 0..3 {
                    let kind = SymbolKind::Parameter { name: name.clone(), component: Some(k) };
                    let (symbol, node) = arena.add_symbol(&format!("{name}[{k}]"), kind, false).map_err(algebra)?;
                    symbols.push(symbol);
                    nodes.push(node);
                }
                scope.bind_vector(name, [nodes[0], nodes[1], nodes[2]]);
                symbols
            }
        };
        parameters.push(Parameter {
            name: name.clone(),
            value: p.value.get_ref().clone(),
            unit: p.unit.clone(),
            description: p.description.clone(),
            symbols,
        });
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
        let node = add_coordinate(&mut arena, &mut coordinates, c.name.get_ref(), c.kind, &c.unit, &c.description, false)
            .map_err(algebra)?;
        scope.bind_scalar(c.name.get_ref(), node);
    }
    let mut base_nodes = Vec::new();
    if variant == Variant::MovingBase {
        for (name, unit, description) in BASE_COORDINATES {
            let node = add_coordinate(&mut arena, &mut coordinates, name, CoordinateKind::Prescribed, unit, description, true)
                .map_err(algebra)?;
            base_nodes.push(node);
        }
    }

    let gravity = expressions(&mut scope, &mut arena, &file.gravity, "gravity")?;
    if (0..3).any(|k| is_moving(&arena, &coordinates, gravity[k])) {
        return Err(model.error_at(file.gravity[0].span(), "gravity".to_owned(), "gravity may not depend on a coordinate"));
    }
    // The base placement: identity for a fixed base, δx + R(δ)·r for a moving one.
    let base = if variant == Variant::MovingBase {
        let rz = elementary_rotation(&mut arena, 2, base_nodes[5]).map_err(algebra)?;
        let rx = elementary_rotation(&mut arena, 0, base_nodes[3]).map_err(algebra)?;
        let ry = elementary_rotation(&mut arena, 1, base_nodes[4]).map_err(algebra)?;
        let rzx = matrix_product(&mut arena, &rz, &rx).map_err(algebra)?;
        let rotation = matrix_product(&mut arena, &rzx, &ry).map_err(algebra)?;
        Some(([base_nodes[0], base_nodes[1], base_nodes[2]], rotation))
    } else {
        None
    };

    let frames = frame_placements(model, &mut scope, &mut arena)?;
    let mut kinetic = Vec::new();
    let mut potential = Vec::new();
    for body in &file.bodies {
        let frame = body.frame.as_ref().map(|f| &frames[f.get_ref()]);
        let name = body.name.get_ref();
        let at = |what: &str| format!("body `{name}`, {what}");
        let fail = |e: AlgebraError| model.error_at(body.name.span(), format!("body `{name}`"), e.to_string());
        let mass_text = body.mass.as_ref().expect("validated: every body has a mass");
        let mass = scope.expression(&mut arena, mass_text, &at("mass"))?;
        if is_moving(&arena, &coordinates, mass) {
            return Err(model.error_at(mass_text.span(), at("mass"), "a mass may not depend on a coordinate"));
        }
        if arena.as_number(mass).is_some_and(|m| m <= 0.0) {
            return Err(model.error_at(mass_text.span(), at("mass"), "the body has no mass: it must be positive"));
        }
        let local = expressions(&mut scope, &mut arena, &body.position, &at("position"))?;
        let local = match frame {
            Some((origin, rotation)) => {
                let mut placed = matrix_vector(&mut arena, rotation, &local).map_err(fail)?;
                for k in 0..3 {
                    placed[k] = arena.add(origin[k], placed[k]).map_err(fail)?;
                }
                placed
            }
            None => local,
        };
        let position = match &base {
            Some((translation, rotation)) => {
                let rotated = matrix_vector(&mut arena, rotation, &local).map_err(fail)?;
                let mut p = rotated;
                for k in 0..3 {
                    p[k] = arena.add(translation[k], rotated[k]).map_err(fail)?;
                }
                p
            }
            None => local,
        };
        let mut velocity = [arena.zero(); 3];
        for k in 0..3 {
            velocity[k] = time_derivative(&mut arena, &coordinates, position[k]).map_err(fail)?;
        }
        let speed_squared = dot(&mut arena, &velocity, &velocity).map_err(fail)?;
        let half_mass = arena.scale(mass, 0.5).map_err(fail)?;
        kinetic.push(arena.mul(half_mass, speed_squared).map_err(fail)?);
        let height = dot(&mut arena, &gravity, &position).map_err(fail)?;
        let weight_work = arena.mul(mass, height).map_err(fail)?;
        potential.push(arena.neg(weight_work).map_err(fail)?);

        match body.inertia(model)? {
            Inertia::Point => {}
            Inertia::Full(diagonal) => {
                let inertia = expressions(&mut scope, &mut arena, diagonal, &at("inertia_diagonal"))?;
                let mut local = match &body.rotation {
                    Some(text) => scope.rotation(&mut arena, text, &at("rotation"))?,
                    None => identity(&mut arena),
                };
                if let Some((_, rotation)) = frame {
                    local = matrix_product(&mut arena, rotation, &local).map_err(fail)?;
                }
                let rotation = match &base {
                    Some((_, base_rotation)) => matrix_product(&mut arena, base_rotation, &local).map_err(fail)?,
                    None => local,
                };
                let omega = angular_velocity(&mut arena, &coordinates, &rotation).map_err(fail)?;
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
                let inertia = scope.expression(&mut arena, transverse, &at("slender_inertia"))?;
                let mut local = expressions(&mut scope, &mut arena, axis, &at("axis"))?;
                if let Some((_, rotation)) = frame {
                    local = matrix_vector(&mut arena, rotation, &local).map_err(fail)?;
                }
                let direction = match &base {
                    Some((_, base_rotation)) => matrix_vector(&mut arena, base_rotation, &local).map_err(fail)?,
                    None => local,
                };
                let mut rate = [arena.zero(); 3];
                for k in 0..3 {
                    rate[k] = time_derivative(&mut arena, &coordinates, direction[k]).map_err(fail)?;
                }
                let rate2 = dot(&mut arena, &rate, &rate).map_err(fail)?;
                let half = arena.scale(inertia, 0.5).map_err(fail)?;
                kinetic.push(arena.mul(half, rate2).map_err(fail)?);
            }
        }
    }
    let kinetic = arena.add_all(&kinetic).map_err(algebra)?;
    let potential = arena.add_all(&potential).map_err(algebra)?;

    let mut generalized_forces = Vec::new();
    for c in &coordinates {
        let momentum = arena.derivative(kinetic, c.velocity).map_err(algebra)?;
        let momentum_rate = time_derivative(&mut arena, &coordinates, momentum).map_err(algebra)?;
        let dt_dq = arena.derivative(kinetic, c.position).map_err(algebra)?;
        let dv_dq = arena.derivative(potential, c.position).map_err(algebra)?;
        let inertial = arena.sub(momentum_rate, dt_dq).map_err(algebra)?;
        generalized_forces.push(arena.add(inertial, dv_dq).map_err(algebra)?);
    }

    // Evaluate at the instant: local base coordinates at zero, their rates free.
    let zero = arena.zero();
    let at_instant: BTreeMap<SymbolId, Id> =
        coordinates.iter().filter(|c| c.instantaneous).map(|c| (c.position, zero)).collect();
    let unevaluated_generalized_forces = generalized_forces.clone();
    let evaluate = |arena: &mut Arena, id: Id| arena.substitute(id, &at_instant).map_err(algebra);
    let generalized_forces: Vec<Id> =
        generalized_forces.iter().map(|&q| evaluate(&mut arena, q)).collect::<Result<_, _>>()?;
    let structured_generalized_forces =
        crate::kane::generalized_forces(model, &scope, &mut arena, &coordinates, &gravity, base.as_ref())?;
    let kinetic_energy = evaluate(&mut arena, kinetic)?;
    let potential_energy = evaluate(&mut arena, potential)?;

    let mut mass_matrix = Vec::new();
    for &q in &generalized_forces {
        let row: Vec<Id> = coordinates
            .iter()
            .map(|c| arena.derivative(q, c.acceleration).map_err(algebra))
            .collect::<Result<_, _>>()?;
        mass_matrix.push(row);
    }
    let no_acceleration: BTreeMap<SymbolId, Id> = coordinates.iter().map(|c| (c.acceleration, zero)).collect();
    let mut at_rest = no_acceleration.clone();
    at_rest.extend(coordinates.iter().map(|c| (c.velocity, zero)));
    let bias: Vec<Id> = generalized_forces
        .iter()
        .map(|&q| arena.substitute(q, &no_acceleration).map_err(algebra))
        .collect::<Result<_, _>>()?;
    let gravity_vector: Vec<Id> = generalized_forces
        .iter()
        .map(|&q| arena.substitute(q, &at_rest).map_err(algebra))
        .collect::<Result<_, _>>()?;

    let module = match (variant, file.moving_base) {
        (Variant::FixedBase, true) => format!("{}_fixed_base", file.name),
        _ => file.name.clone(),
    };
    let description = match (variant, file.moving_base) {
        (Variant::FixedBase, true) => format!("{}\n\nFixed-base variant: the base frame is taken as inertial (no base coordinates).", file.description.trim()),
        (Variant::MovingBase, _) => format!(
            "{}\n\nMoving-base variant: six local base coordinates follow the gangway's own; their \
             positions are zero at the instant of evaluation, their rates are the base's twist in the \
             base frame, and their generalized forces are the wrench that the base applies to the \
             mechanism (force, then moment about the base origin, in the base frame).",
            file.description.trim()
        ),
        _ => file.description.trim().to_owned(),
    };
    Ok(Equations {
        module,
        description,
        source: model.path.clone(),
        variant,
        arena,
        coordinates,
        parameters,
        inputs,
        generalized_forces,
        mass_matrix,
        bias,
        gravity: gravity_vector,
        kinetic_energy,
        potential_energy,
        unevaluated_generalized_forces,
        structured_generalized_forces,
    })
}

/// A declared frame as written: its parent (an index into the declarations, `None` for the base
/// frame), its origin in the parent (m) and its rotation parent ← frame.
pub(crate) struct FrameDeclaration {
    pub parent: Option<usize>,
    pub origin: [Id; 3],
    pub rotation: Rotation,
}

/// Every declared frame of the model, in declaration order (parents before children).
pub(crate) fn frame_declarations(
    model: &LoadedModel,
    scope: &mut Scope,
    arena: &mut Arena,
) -> Result<Vec<FrameDeclaration>, ModelError> {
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
        declarations.push(FrameDeclaration { parent, origin, rotation });
    }
    Ok(declarations)
}

/// Origin and rotation of every declared frame in the base frame.
fn frame_placements(
    model: &LoadedModel,
    scope: &mut Scope,
    arena: &mut Arena,
) -> Result<BTreeMap<String, ([Id; 3], Rotation)>, ModelError> {
    let declarations = frame_declarations(model, scope, arena)?;
    let mut placements: Vec<([Id; 3], Rotation)> = Vec::with_capacity(declarations.len());
    for (frame, declaration) in model.file.frames.iter().zip(&declarations) {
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
    Ok(model.file.frames.iter().map(|f| f.name.get_ref().clone()).zip(placements).collect())
}

fn add_coordinate(
    arena: &mut Arena,
    coordinates: &mut Vec<Coordinate>,
    name: &str,
    kind: CoordinateKind,
    unit: &str,
    description: &str,
    instantaneous: bool,
) -> Result<Id, AlgebraError> {
    let coordinate = coordinates.len();
    let (position, node) = arena.add_symbol(name, SymbolKind::Position { coordinate }, instantaneous)?;
    let (velocity, _) = arena.add_symbol(&format!("{name}_d"), SymbolKind::Velocity { coordinate }, false)?;
    let (acceleration, _) = arena.add_symbol(&format!("{name}_dd"), SymbolKind::Acceleration { coordinate }, false)?;
    coordinates.push(Coordinate {
        name: name.to_owned(),
        kind,
        unit: unit.to_owned(),
        description: description.to_owned(),
        position,
        velocity,
        acceleration,
        instantaneous,
    });
    Ok(node)
}

pub(crate) fn expressions(
    scope: &mut Scope,
    arena: &mut Arena,
    texts: &[toml::Spanned<String>; 3],
    context: &str,
) -> Result<[Id; 3], ModelError> {
    let mut out = [arena.zero(); 3];
    for k in 0..3 {
        out[k] = scope.expression(arena, &texts[k], &format!("{context}[{k}]"))?;
    }
    Ok(out)
}

fn is_moving(arena: &Arena, coordinates: &[Coordinate], id: Id) -> bool {
    let dependencies = arena.dependencies(id);
    coordinates.iter().any(|c| dependencies.contains(c.position))
}

pub(crate) fn identity(arena: &mut Arena) -> Rotation {
    let (zero, one) = (arena.zero(), arena.one());
    [[one, zero, zero], [zero, one, zero], [zero, zero, one]]
}

fn dot(arena: &mut Arena, a: &[Id; 3], b: &[Id; 3]) -> Result<Id, AlgebraError> {
    let mut terms = Vec::with_capacity(3);
    for k in 0..3 {
        terms.push(arena.mul(a[k], b[k])?);
    }
    arena.add_all(&terms)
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

/// Body-frame angular velocity from `ω̂ = Rᵀ·Ṙ`: `(ω̂[2][1], ω̂[0][2], ω̂[1][0])`.
fn angular_velocity(arena: &mut Arena, coordinates: &[Coordinate], rotation: &Rotation) -> Result<[Id; 3], AlgebraError> {
    angular_velocity_by(arena, rotation, |arena, f| time_derivative(arena, coordinates, f))
}

/// [`angular_velocity`] with the time derivative `derivative` (one that sees through
/// intermediate symbols, say).
pub(crate) fn angular_velocity_by(
    arena: &mut Arena,
    rotation: &Rotation,
    mut derivative: impl FnMut(&mut Arena, Id) -> Result<Id, AlgebraError>,
) -> Result<[Id; 3], AlgebraError> {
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
