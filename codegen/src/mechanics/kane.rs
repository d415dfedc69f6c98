//! Kane's form of the generalized forces: the structured route to `inverse_dynamics`.
//!
//! Lagrange's equations written out as expanded polynomials (see [`crate::mechanics::lagrange`]) lose the
//! vector structure of each body's motion: a body's acceleration appears multiplied out in every
//! equation. Kane's equations give the same forces as projections of each body's inertial and
//! gravity load on its partial velocities,
//!
//! ```text
//! Q_j = Σ_b  m_b·(∂p_b/∂q_j)·(p̈_b − g)                      (translation; ∂ṗ/∂q̇_j = ∂p/∂q_j)
//!          + (∂ω_b/∂q̇_j)·(I_b·ω̇_b + ω_b × I_b·ω_b)          (rotation, ω in the body frame)
//!          + I_b·(∂s_b/∂q_j)·s̈_b                             (a slender body's axis s)
//! ```
//!
//! evaluated the way Newton–Euler evaluates a chain of frames (the model's `frames`, each placed
//! in its parent by an origin and a rotation):
//! - forward: each frame's angular velocity and acceleration and its origin's acceleration, in
//!   its own components, from its parent's; a point at `r` in frame F, moving within it at `ṙ`
//!   and `r̈`, then accelerates by `a_F + ([ω̇]× + [ω]×²)·r + 2·[ω]×·ṙ + r̈`;
//! - per body: its load `m·(p̈ − g)` (and Euler moment `I·ω̇ + ω × I·ω`) in its frame's
//!   components, projected on its *own* partial velocity `∂r/∂q_j` within the frame;
//! - backward: each frame's loads summed into one force and one moment about its origin,
//!   handed to the parent (rotated, the moment transported), and projected once on the frame's
//!   joint: `(∂o/∂q_j)·F + (∂ω_rel/∂q̇_j)·N`; the base frame's force and moment project on the
//!   base coordinates.
//!
//! Every such vector component, every state-dependent model definition and each of its time
//! derivatives is one *intermediate* symbol ([`crate::ir::expression::SymbolKind::Intermediate`]):
//! computed once, then used as an atom. Full bodies that turn together share one Euler moment
//! with their inertias added, slender bodies on one axis one axis acceleration. Once the
//! intermediates are expanded the result is Lagrange's `Q` (tested for every shipped model: as the
//! same canonical expression, or where the simplifier cannot show that, by value).

use std::collections::BTreeMap;

use rustc_hash::FxHashMap as HashMap;

use crate::error::ModelError;
use crate::front::model::{Inertia, LoadedModel};
use crate::front::parse::Scope;
use crate::ir::expression::{AlgebraError, Arena, Id, Node, SymbolId};
use crate::ir::vector::{cross, identity, matrix_vector, skew, transpose, Rotation};
use crate::mechanics::equations::Coordinate;
use crate::mechanics::kinematics::{angular_velocity_by, expressions, frame_declarations, time_derivative, BasePlacement};

/// Time derivatives and partial derivatives that see through intermediate symbols.
struct Kinematics<'c> {
    coordinates: &'c [Coordinate],
    /// The intermediate standing for the time derivative of an intermediate.
    rates: HashMap<SymbolId, Id>,
    /// Local base coordinates set to zero: the instant of evaluation.
    at_instant: BTreeMap<SymbolId, Id>,
    /// `∂f/∂x` through intermediates, memoised.
    partials: HashMap<(Id, SymbolId), Id>,
}

impl Kinematics<'_> {
    /// The total time derivative, with `d/dt` of an intermediate its own rate intermediate.
    fn time_derivative(&mut self, arena: &mut Arena, f: Id) -> Result<Id, AlgebraError> {
        let mut terms = vec![time_derivative(arena, self.coordinates, f)?];
        let intermediates: Vec<SymbolId> =
            arena.dependencies(f).iter().filter(|s| arena.definition(*s).is_some()).collect();
        for s in intermediates {
            let partial = arena.derivative(f, s)?;
            let rate = self.rate_of(arena, s)?;
            terms.push(arena.mul(partial, rate)?);
        }
        arena.add_all(&terms)
    }

    fn rate_of(&mut self, arena: &mut Arena, s: SymbolId) -> Result<Id, AlgebraError> {
        if let Some(&rate) = self.rates.get(&s) {
            return Ok(rate);
        }
        let definition = arena.definition(s).expect("only intermediates have rates");
        let derivative = self.time_derivative(arena, definition)?;
        let name = rate_name(&arena.symbol(s).name);
        let rate = intermediate(arena, &name, derivative)?;
        self.rates.insert(s, rate);
        Ok(rate)
    }

    /// `∂f/∂x` through the intermediates `f` depends on (chain rule).
    fn partial(&mut self, arena: &mut Arena, f: Id, x: SymbolId) -> Result<Id, AlgebraError> {
        if let Some(&done) = self.partials.get(&(f, x)) {
            return Ok(done);
        }
        let mut terms = vec![arena.derivative(f, x)?];
        let intermediates: Vec<SymbolId> =
            arena.dependencies(f).iter().filter(|s| arena.definition(*s).is_some()).collect();
        for s in intermediates {
            let definition = arena.definition(s).expect("filtered");
            let inner = self.partial(arena, definition, x)?;
            if arena.as_number(inner) != Some(0.0) {
                let outer = arena.derivative(f, s)?;
                terms.push(arena.mul(outer, inner)?);
            }
        }
        let result = arena.add_all(&terms)?;
        self.partials.insert((f, x), result);
        Ok(result)
    }

    /// Body-frame angular velocity of `rotation`, seeing through intermediates.
    fn angular_velocity(&mut self, arena: &mut Arena, rotation: &Rotation) -> Result<[Id; 3], AlgebraError> {
        angular_velocity_by(arena, rotation, |arena, f| self.time_derivative(arena, f))
    }

    /// `f` with the local base coordinates at zero; `f` may not hold intermediates, whose
    /// definitions the substitution would not see (only the base frame's own motion is
    /// evaluated this way, and it is formed from the coordinates directly).
    fn at_instant(&self, arena: &mut Arena, f: Id) -> Result<Id, AlgebraError> {
        debug_assert!(
            arena.dependencies(f).iter().all(|s| arena.definition(s).is_none()),
            "the instant is taken before intermediates are formed"
        );
        arena.substitute(f, &self.at_instant)
    }
}

/// The names of a vector's components, in the frame its name says.
const AXES: [&str; 3] = ["x", "y", "z"];

/// The name of an intermediate's time derivative: the next quantity of a kinematic chain
/// (position → velocity → acceleration, angular velocity → angular acceleration), or the name
/// with `_d` appended.
fn rate_name(name: &str) -> String {
    for (quantity, rate) in [("position_", "velocity_"), ("velocity_", "acceleration_"), ("angular_velocity_", "angular_acceleration_")] {
        if let Some(rest) = name.strip_prefix(quantity) {
            return format!("{rate}{rest}");
        }
    }
    format!("{name}_d")
}

/// `expression` itself when it is a number, an atom or a function of the parameters alone (hoisted
/// into the derived parameters), else the intermediate standing for it (a new one the first time).
fn intermediate(arena: &mut Arena, name: &str, expression: Id) -> Result<Id, AlgebraError> {
    use crate::ir::expression::SymbolKind::*;
    let parameters_only = arena.dependencies(expression).iter().all(|s| matches!(arena.symbol(s).kind, Parameter { .. }));
    if parameters_only || matches!(arena.node(expression), Node::Symbol(_)) {
        return Ok(expression);
    }
    if let Some(node) = arena.intermediate_for(expression) {
        return Ok(node);
    }
    let rate = arena.dependencies(expression).iter().any(|s| {
        matches!(arena.symbol(s).kind, Velocity { .. } | Acceleration { .. } | Intermediate { rate: true })
    });
    Ok(arena.define(name, rate, expression)?.1)
}

/// Full bodies that share one frame and rotation: their Euler moment is one, with the inertias
/// added.
struct RotatingGroup {
    frame: usize,
    rotation: Rotation,
    inertia: [Id; 3],
    /// The first body's name and its span in the model file, for errors.
    name: String,
    span: std::ops::Range<usize>,
}

/// Slender bodies that share one frame and axis: one axis acceleration, the inertias added.
struct AxisGroup {
    frame: usize,
    axis: [Id; 3],
    inertia: Id,
    /// The first body's name and its span in the model file, for errors.
    name: String,
    span: std::ops::Range<usize>,
}

/// How a frame is placed in its parent.
struct Joint {
    parent: usize,
    /// Origin in the parent frame (m).
    origin: [Id; 3],
    /// Rotation parent ← frame.
    rotation: Rotation,
    /// Angular velocity relative to the parent (rad/s), in the frame's components.
    relative_spin: [Id; 3],
}

/// A frame's motion at the instant, in the frame's own components: a point at `r` in the frame
/// (moving within it at `ṙ`, `r̈`) accelerates by `load + K·r + C·ṙ + r̈` less gravity, with
/// `K = [ω̇]× + [ω]×²` and `C = 2·[ω]×`.
struct FrameMotion {
    /// Acceleration of the origin less gravity (m/s²).
    load: [Id; 3],
    /// Angular velocity (rad/s), each component an intermediate whose rate is the angular
    /// acceleration (rad/s²).
    spin: [Id; 3],
    rotation_acceleration: Rotation,
    coriolis: Rotation,
    /// `None` for the base frame.
    joint: Option<Joint>,
}

impl FrameMotion {
    /// The base frame: still, or moving with the local base coordinates.
    fn base(
        arena: &mut Arena,
        kinematics: &mut Kinematics,
        gravity: &[Id; 3],
        placement: Option<&BasePlacement>,
    ) -> Result<FrameMotion, AlgebraError> {
        let zero = arena.zero();
        let mut load = [zero; 3];
        let mut spin = [zero; 3];
        let mut spin_rate = [zero; 3];
        if let Some((translation, rotation)) = placement {
            let omega = kinematics.angular_velocity(arena, rotation)?;
            for k in 0..3 {
                let rate = kinematics.time_derivative(arena, translation[k])?;
                let second = kinematics.time_derivative(arena, rate)?;
                let acceleration = kinematics.at_instant(arena, second)?;
                let relative = arena.sub(acceleration, gravity[k])?;
                load[k] = intermediate(arena, &format!("origin_acceleration_base_{}", AXES[k]), relative)?;
                // The angular acceleration is the derivative of ω(δ, δ̇) before δ = 0: the
                // intermediate's rate is set here, not derived from its value at the instant.
                let now = kinematics.at_instant(arena, omega[k])?;
                let (symbol, node) = arena.define(&format!("angular_velocity_base_{}", AXES[k]), true, now)?;
                let derivative = kinematics.time_derivative(arena, omega[k])?;
                let derivative = kinematics.at_instant(arena, derivative)?;
                spin_rate[k] = intermediate(arena, &format!("angular_acceleration_base_{}", AXES[k]), derivative)?;
                kinematics.rates.insert(symbol, spin_rate[k]);
                spin[k] = node;
            }
        } else {
            for k in 0..3 {
                load[k] = arena.neg(gravity[k])?;
            }
        }
        FrameMotion::complete(arena, load, spin, spin_rate, None, "base")
    }

    /// Frame `index`'s child placed at `origin` with `rotation` (parent ← child).
    fn child(
        frames: &[FrameMotion],
        index: usize,
        arena: &mut Arena,
        kinematics: &mut Kinematics,
        origin: [Id; 3],
        rotation: Rotation,
        name: &str,
    ) -> Result<FrameMotion, AlgebraError> {
        let parent = &frames[index];
        let zero = arena.zero();
        let relative_spin = kinematics.angular_velocity(arena, &rotation)?;
        let transposed = transpose(&rotation);
        let carried = matrix_vector(arena, &transposed, &parent.spin)?;
        let origin_load = parent.point_load(arena, kinematics, &origin, true, &format!("origin_{name}"))?;
        let origin_load = matrix_vector(arena, &transposed, &origin_load)?;
        let mut load = [zero; 3];
        let mut spin = [zero; 3];
        let mut spin_rate = [zero; 3];
        for k in 0..3 {
            load[k] = intermediate(arena, &format!("origin_acceleration_{name}_{}", AXES[k]), origin_load[k])?;
            let omega = arena.add(carried[k], relative_spin[k])?;
            spin[k] = intermediate(arena, &format!("angular_velocity_{name}_{}", AXES[k]), omega)?;
            spin_rate[k] = kinematics.time_derivative(arena, spin[k])?;
        }
        let joint = Joint { parent: index, origin, rotation, relative_spin };
        FrameMotion::complete(arena, load, spin, spin_rate, Some(joint), name)
    }

    fn complete(
        arena: &mut Arena,
        load: [Id; 3],
        spin: [Id; 3],
        spin_rate: [Id; 3],
        joint: Option<Joint>,
        name: &str,
    ) -> Result<FrameMotion, AlgebraError> {
        let zero = arena.zero();
        let mut rotation_acceleration = [[zero; 3]; 3];
        let mut coriolis = [[zero; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let mut terms = vec![skew(arena, &spin_rate, i, j)?, arena.mul(spin[i], spin[j])?];
                if i == j {
                    let squares = (0..3).map(|m| arena.powi(spin[m], 2)).collect::<Result<Vec<_>, _>>()?;
                    let total = arena.add_all(&squares)?;
                    terms.push(arena.neg(total)?);
                }
                let entry = arena.add_all(&terms)?;
                rotation_acceleration[i][j] = intermediate(arena, &format!("rotational_acceleration_{name}_{}{}", AXES[i], AXES[j]), entry)?;
                let entry = skew(arena, &spin, i, j)?;
                let twice = arena.scale(entry, 2.0)?;
                coriolis[i][j] = intermediate(arena, &format!("coriolis_{name}_{}{}", AXES[i], AXES[j]), twice)?;
            }
        }
        Ok(FrameMotion { load, spin, rotation_acceleration, coriolis, joint })
    }

    /// The acceleration of a point (less gravity) or the second derivative of a direction given
    /// in this frame, in this frame.
    fn point_load(
        &self,
        arena: &mut Arena,
        kinematics: &mut Kinematics,
        local: &[Id; 3],
        point: bool,
        name: &str,
    ) -> Result<[Id; 3], AlgebraError> {
        let zero = arena.zero();
        let mut position = [zero; 3];
        let mut rate = [zero; 3];
        let mut acceleration = [zero; 3];
        for k in 0..3 {
            position[k] = intermediate(arena, &format!("position_{name}_{}", AXES[k]), local[k])?;
            let derivative = kinematics.time_derivative(arena, local[k])?;
            rate[k] = intermediate(arena, &format!("velocity_{name}_{}", AXES[k]), derivative)?;
            acceleration[k] = kinematics.time_derivative(arena, derivative)?;
        }
        let mut load = [zero; 3];
        for k in 0..3 {
            let mut terms = vec![acceleration[k]];
            if point {
                terms.push(self.load[k]);
            }
            for m in 0..3 {
                terms.push(arena.mul(self.rotation_acceleration[k][m], position[m])?);
                terms.push(arena.mul(self.coriolis[k][m], rate[m])?);
            }
            load[k] = arena.add_all(&terms)?;
        }
        Ok(load)
    }
}




/// The loads a frame carries, summed: force and moment about its origin, its components.
#[derive(Default)]
struct Wrench {
    force: [Vec<Id>; 3],
    moment: [Vec<Id>; 3],
}

impl Wrench {
    /// Adds a force acting at `point` (both in the frame's components).
    fn add_force(&mut self, arena: &mut Arena, force: &[Id; 3], point: &[Id; 3]) -> Result<(), AlgebraError> {
        let moment = cross(arena, point, force)?;
        for k in 0..3 {
            self.force[k].push(force[k]);
            self.moment[k].push(moment[k]);
        }
        Ok(())
    }

    fn add_moment(&mut self, moment: &[Id; 3]) {
        for k in 0..3 {
            self.moment[k].push(moment[k]);
        }
    }

    /// The summed force and moment, each component one intermediate.
    fn total(&self, arena: &mut Arena, name: &str) -> Result<([Id; 3], [Id; 3]), AlgebraError> {
        let zero = arena.zero();
        let (mut force, mut moment) = ([zero; 3], [zero; 3]);
        for k in 0..3 {
            let sum = arena.add_all(&self.force[k])?;
            force[k] = intermediate(arena, &format!("force_{name}_{}", AXES[k]), sum)?;
            let sum = arena.add_all(&self.moment[k])?;
            moment[k] = intermediate(arena, &format!("moment_{name}_{}", AXES[k]), sum)?;
        }
        Ok((force, moment))
    }
}

/// Kane's generalized forces `Q_j = d/dt ∂L/∂q̇_j − ∂L/∂q_j` of every coordinate (N for a
/// length, N·m for an angle), at the instant (local base coordinates zero), over intermediates.
pub fn generalized_forces(
    model: &LoadedModel,
    scope: &Scope,
    arena: &mut Arena,
    coordinates: &[Coordinate],
    gravity: &[Id; 3],
    base: Option<&BasePlacement>,
) -> Result<Vec<Id>, ModelError> {
    let file = &model.file;
    let algebra = |e: AlgebraError| ModelError::schema(&model.path, None, e.to_string());
    let mut scope = scope.keeping_definitions();
    let zero = arena.zero();
    let at_instant = coordinates.iter().filter(|c| c.instantaneous).map(|c| (c.position, zero)).collect();
    let mut kinematics = Kinematics { coordinates, rates: HashMap::default(), at_instant, partials: HashMap::default() };

    // Forward: every frame's motion from its parent's (frame 0 is the base frame, declared frame
    // k is frame k + 1).
    let mut frames = vec![FrameMotion::base(arena, &mut kinematics, gravity, base).map_err(algebra)?];
    let declarations = frame_declarations(model, &mut scope, arena)?;
    for (frame, declaration) in file.frames.iter().zip(declarations) {
        let name = frame.name.get_ref();
        let fail = |e: AlgebraError| model.error_at(frame.name.span(), format!("frame `{name}`"), e.to_string());
        let parent = declaration.parent.map_or(0, |p| p + 1);
        let motion = FrameMotion::child(&frames, parent, arena, &mut kinematics, declaration.origin, declaration.rotation, name)
            .map_err(fail)?;
        frames.push(motion);
    }
    let frame_index = |name: &str| file.frames.iter().position(|f| f.name.get_ref() == name).map_or(0, |k| k + 1);
    // Errors of a frame's backward pass blame the frame's declaration.
    let frame_error = |index: usize, e: AlgebraError| match index {
        0 => ModelError::schema(&model.path, None, format!("the base frame: {e}")),
        k => {
            let frame = &file.frames[k - 1];
            model.error_at(frame.name.span(), format!("frame `{}`", frame.name.get_ref()), e.to_string())
        }
    };

    // Per body: its load, projected on its own partial velocity within its frame.
    let mut forces: Vec<Vec<Id>> = vec![Vec::new(); coordinates.len()];
    let mut wrenches: Vec<Wrench> = frames.iter().map(|_| Wrench::default()).collect();
    let mut rotating: Vec<RotatingGroup> = Vec::new();
    let mut slender: Vec<AxisGroup> = Vec::new();
    for body in &file.bodies {
        let name = body.name.get_ref();
        let at = |what: &str| format!("body `{name}`, {what}");
        let fail = |e: AlgebraError| model.error_at(body.name.span(), format!("body `{name}`"), e.to_string());
        let frame = body.frame.as_ref().map_or(0, |f| frame_index(f.get_ref()));
        let mass_text = body.mass.as_ref().expect("validated: every body has a mass");
        let mass = scope.expression(arena, mass_text, &at("mass"))?;
        let local = expressions(&mut scope, arena, &body.position, &at("position"))?;
        // Translation: m·(p̈ − g).
        let acceleration = frames[frame].point_load(arena, &mut kinematics, &local, true, name).map_err(fail)?;
        let load = inertial_load(arena, &acceleration, mass, name).map_err(fail)?;
        project(arena, &mut kinematics, &mut forces, &local, Along::Position, &load).map_err(fail)?;
        let position = positions(arena, &local, name).map_err(fail)?;
        wrenches[frame].add_force(arena, &load, &position).map_err(fail)?;

        match body.inertia(model)? {
            Inertia::Point => {}
            Inertia::Full(diagonal) => {
                let inertia = expressions(&mut scope, arena, diagonal, &at("inertia_diagonal"))?;
                let rotation = match &body.rotation {
                    Some(text) => scope.rotation(arena, text, &at("rotation"))?,
                    None => identity(arena),
                };
                match rotating.iter_mut().find(|g| g.frame == frame && g.rotation == rotation) {
                    Some(group) => {
                        for k in 0..3 {
                            group.inertia[k] = arena.add(group.inertia[k], inertia[k]).map_err(fail)?;
                        }
                    }
                    None => rotating.push(RotatingGroup { frame, rotation, inertia, name: name.clone(), span: body.name.span() }),
                }
            }
            Inertia::Slender { transverse, axis } => {
                let inertia = scope.expression(arena, transverse, &at("slender_inertia"))?;
                let axis = expressions(&mut scope, arena, axis, &at("axis"))?;
                match slender.iter_mut().find(|g| g.frame == frame && g.axis == axis) {
                    Some(group) => group.inertia = arena.add(group.inertia, inertia).map_err(fail)?,
                    None => slender.push(AxisGroup { frame, axis, inertia, name: name.clone(), span: body.name.span() }),
                }
            }
        }
    }

    // ½·I·|ṡ|² of a slender body is a point of mass I at the tip of its axis s, seen from the
    // frame's origin: it loads the frame with a moment only.
    for group in &slender {
        let algebra = |e: AlgebraError| model.error_at(group.span.clone(), format!("body `{}`", group.name), e.to_string());
        let name = format!("axis_{}", group.name);
        let frame = group.frame;
        let acceleration = frames[frame].point_load(arena, &mut kinematics, &group.axis, false, &name).map_err(algebra)?;
        let load = inertial_load(arena, &acceleration, group.inertia, &name).map_err(algebra)?;
        project(arena, &mut kinematics, &mut forces, &group.axis, Along::Position, &load).map_err(algebra)?;
        let tip = positions(arena, &group.axis, &name).map_err(algebra)?;
        let moment = cross(arena, &tip, &load).map_err(algebra)?;
        wrenches[frame].add_moment(&moment);
    }

    // Rotation: the Euler moment I·ω̇ + ω × I·ω (body frame) of each rotating group, projected on
    // the group's angular velocity relative to its frame.
    for group in &rotating {
        let algebra = |e: AlgebraError| model.error_at(group.span.clone(), format!("body `{}`", group.name), e.to_string());
        let name = &group.name;
        let frame = &frames[group.frame];
        let relative = kinematics.angular_velocity(arena, &group.rotation).map_err(algebra)?;
        let carried = matrix_vector(arena, &transpose(&group.rotation), &frame.spin).map_err(algebra)?;
        let mut spin = [zero; 3];
        let mut spin_rate = [zero; 3];
        for k in 0..3 {
            let omega = arena.add(carried[k], relative[k]).map_err(algebra)?;
            spin[k] = intermediate(arena, &format!("angular_velocity_{name}_{}", AXES[k]), omega).map_err(algebra)?;
            spin_rate[k] = kinematics.time_derivative(arena, spin[k]).map_err(algebra)?;
        }
        let mut moment = [zero; 3];
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            // (ω × I·ω)_k = (I_j − I_i)·ω_i·ω_j with (k, i, j) cyclic.
            let difference = arena.sub(group.inertia[j], group.inertia[i]).map_err(algebra)?;
            let gyroscopic = arena.mul_all(&[difference, spin[i], spin[j]]).map_err(algebra)?;
            let angular = arena.mul(group.inertia[k], spin_rate[k]).map_err(algebra)?;
            let total = arena.add(angular, gyroscopic).map_err(algebra)?;
            moment[k] = intermediate(arena, &format!("euler_moment_{name}_{}", AXES[k]), total).map_err(algebra)?;
        }
        project(arena, &mut kinematics, &mut forces, &relative, Along::Rate, &moment).map_err(algebra)?;
        let in_frame = matrix_vector(arena, &group.rotation, &moment).map_err(algebra)?;
        wrenches[group.frame].add_moment(&in_frame);
    }

    // Backward: each frame's wrench projected on its joint and handed to its parent.
    for index in (0..frames.len()).rev() {
        let algebra = |e: AlgebraError| frame_error(index, e);
        let name = match index {
            0 => "base".to_owned(),
            k => file.frames[k - 1].name.get_ref().clone(),
        };
        let (force, moment) = wrenches[index].total(arena, &name).map_err(algebra)?;
        match &frames[index].joint {
            Some(joint) => {
                let mut in_parent = matrix_vector(arena, &joint.rotation, &force).map_err(algebra)?;
                for k in 0..3 {
                    in_parent[k] = intermediate(arena, &format!("force_in_parent_{name}_{}", AXES[k]), in_parent[k]).map_err(algebra)?;
                }
                let moment_in_parent = matrix_vector(arena, &joint.rotation, &moment).map_err(algebra)?;
                // The joint's share: (∂o/∂q_j)·F in the parent, (∂ω_rel/∂q̇_j)·N in the frame.
                project(arena, &mut kinematics, &mut forces, &joint.origin, Along::Position, &in_parent).map_err(algebra)?;
                project(arena, &mut kinematics, &mut forces, &joint.relative_spin, Along::Rate, &moment).map_err(algebra)?;
                let parent = joint.parent;
                wrenches[parent].add_force(arena, &in_parent, &joint.origin).map_err(algebra)?;
                wrenches[parent].add_moment(&moment_in_parent);
            }
            None => {
                // The base frame: its coordinates move it as a whole, the force along the
                // translation, the moment about the origin with the angular velocity.
                if let Some((translation, _)) = base {
                    project(arena, &mut kinematics, &mut forces, translation, Along::Position, &force).map_err(algebra)?;
                }
                let spin = frames[0].spin;
                project(arena, &mut kinematics, &mut forces, &spin, Along::Rate, &moment).map_err(algebra)?;
            }
        }
    }
    forces.iter().map(|terms| arena.add_all(terms).map_err(algebra)).collect()
}

/// `weight·acceleration`, each component one intermediate.
fn inertial_load(arena: &mut Arena, acceleration: &[Id; 3], weight: Id, name: &str) -> Result<[Id; 3], AlgebraError> {
    let mut load = [arena.zero(); 3];
    for k in 0..3 {
        let acceleration = intermediate(arena, &format!("acceleration_less_gravity_{name}_{}", AXES[k]), acceleration[k])?;
        let value = arena.mul(weight, acceleration)?;
        load[k] = intermediate(arena, &format!("inertial_load_{name}_{}", AXES[k]), value)?;
    }
    Ok(load)
}

/// The components of a position in its frame, each one intermediate.
fn positions(arena: &mut Arena, local: &[Id; 3], name: &str) -> Result<[Id; 3], AlgebraError> {
    let mut position = [arena.zero(); 3];
    for k in 0..3 {
        position[k] = intermediate(arena, &format!("position_{name}_{}", AXES[k]), local[k])?;
    }
    Ok(position)
}

/// What a projection differentiates by: each coordinate's position or its rate.
#[derive(Clone, Copy)]
enum Along {
    Position,
    Rate,
}

/// Adds `(∂v/∂x_j)·load` to every coordinate's force, `x_j` the coordinate's position or rate:
/// a point's own partial velocity (`∂r/∂q_j`), a joint's origin (`∂o/∂q_j`) or angular velocity
/// (`∂ω/∂q̇_j`), the base frame's translation and angular velocity.
fn project(
    arena: &mut Arena,
    kinematics: &mut Kinematics,
    forces: &mut [Vec<Id>],
    vector: &[Id; 3],
    along: Along,
    load: &[Id; 3],
) -> Result<(), AlgebraError> {
    for (j, c) in kinematics.coordinates.iter().enumerate() {
        let by = match along {
            Along::Position => c.position,
            Along::Rate => c.velocity,
        };
        for k in 0..3 {
            let partial = kinematics.partial(arena, vector[k], by)?;
            if arena.as_number(partial) != Some(0.0) {
                forces[j].push(arena.mul(partial, load[k])?);
            }
        }
    }
    Ok(())
}
