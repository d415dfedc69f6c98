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
use crate::front::model::{BodySpec, Inertia, LoadedModel};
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

/// What [`FrameMotion::point_load`] follows: a point, which moves with the frame's origin, or a
/// direction, which only turns with the frame.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Moving {
    Point,
    Direction,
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
        let origin_load = parent.point_load(arena, kinematics, &origin, Moving::Point, &format!("origin_{name}"))?;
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
        moving: Moving,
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
            if moving == Moving::Point {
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
    let zero = arena.zero();
    let at_instant = coordinates.iter().filter(|c| c.instantaneous).map(|c| (c.position, zero)).collect();
    let mut pass = Pass {
        model,
        scope: scope.keeping_definitions(),
        kinematics: Kinematics { coordinates, rates: HashMap::default(), at_instant, partials: HashMap::default() },
        base,
        frames: Vec::new(),
        wrenches: Vec::new(),
        forces: vec![Vec::new(); coordinates.len()],
        rotating: Vec::new(),
        slender: Vec::new(),
    };
    pass.forward(arena, gravity)?;
    for body in &model.file.bodies {
        pass.body(arena, body).map_err(|e| pass.blame(e, Blame::Body(body.name.get_ref(), body.name.span())))?;
    }
    for k in 0..pass.slender.len() {
        let (name, span) = (pass.slender[k].name.clone(), pass.slender[k].span.clone());
        pass.axis_load(arena, k).map_err(|e| pass.blame(e, Blame::Body(&name, span)))?;
    }
    for k in 0..pass.rotating.len() {
        let (name, span) = (pass.rotating[k].name.clone(), pass.rotating[k].span.clone());
        pass.euler_moment(arena, k).map_err(|e| pass.blame(e, Blame::Body(&name, span)))?;
    }
    for index in (0..pass.frames.len()).rev() {
        pass.backward(arena, index).map_err(|e| pass.blame(e, Blame::Frame(index)))?;
    }
    let totals = pass.forces.iter().map(|terms| arena.add_all(terms)).collect::<Result<_, _>>();
    totals.map_err(|e| pass.blame(e.into(), Blame::Model))
}

/// A step's failure: a model text that does not parse, or algebra that fails (an overflow, too
/// many symbols), which [`Pass::blame`] places in the model.
enum StepError {
    Model(ModelError),
    Algebra(AlgebraError),
}

impl From<ModelError> for StepError {
    fn from(e: ModelError) -> StepError {
        StepError::Model(e)
    }
}

impl From<AlgebraError> for StepError {
    fn from(e: AlgebraError) -> StepError {
        StepError::Algebra(e)
    }
}

/// What a failed step is blamed on.
enum Blame<'a> {
    Model,
    /// A frame by index (0 is the base frame).
    Frame(usize),
    /// A body by name and its span in the model file.
    Body(&'a str, std::ops::Range<usize>),
}

/// The state of Kane's passes over one model.
struct Pass<'m, 'c> {
    model: &'m LoadedModel,
    scope: Scope<'m>,
    kinematics: Kinematics<'c>,
    base: Option<&'c BasePlacement>,
    /// Frame 0 is the base frame, declared frame k is frame k + 1.
    frames: Vec<FrameMotion>,
    /// The loads each frame carries.
    wrenches: Vec<Wrench>,
    /// The terms of every coordinate's generalized force.
    forces: Vec<Vec<Id>>,
    rotating: Vec<RotatingGroup>,
    slender: Vec<AxisGroup>,
}

impl Pass<'_, '_> {
    /// The one place a step's error becomes a model error naming what failed.
    fn blame(&self, error: StepError, blame: Blame) -> ModelError {
        let model = self.model;
        let e = match error {
            StepError::Model(e) => return e,
            StepError::Algebra(e) => e,
        };
        match blame {
            Blame::Model => ModelError::schema(&model.path, None, e.to_string()),
            Blame::Frame(0) => ModelError::schema(&model.path, None, format!("the base frame: {e}")),
            Blame::Frame(k) => {
                let frame = &model.file.frames[k - 1];
                model.error_at(frame.name.span(), format!("frame `{}`", frame.name.get_ref()), e.to_string())
            }
            Blame::Body(name, span) => model.error_at(span, format!("body `{name}`"), e.to_string()),
        }
    }

    /// Forward: every frame's motion from its parent's.
    fn forward(&mut self, arena: &mut Arena, gravity: &[Id; 3]) -> Result<(), ModelError> {
        let base = FrameMotion::base(arena, &mut self.kinematics, gravity, self.base);
        let base = base.map_err(|e| self.blame(e.into(), Blame::Frame(0)))?;
        self.frames.push(base);
        let declarations = frame_declarations(self.model, &mut self.scope, arena)?;
        for (k, declaration) in declarations.into_iter().enumerate() {
            let parent = declaration.parent.map_or(0, |p| p + 1);
            let motion = FrameMotion::child(
                &self.frames,
                parent,
                arena,
                &mut self.kinematics,
                declaration.origin,
                declaration.rotation,
                &declaration.name,
            );
            let motion = motion.map_err(|e| self.blame(e.into(), Blame::Frame(k + 1)))?;
            self.frames.push(motion);
        }
        self.wrenches = self.frames.iter().map(|_| Wrench::default()).collect();
        Ok(())
    }

    /// A body's translational load `m·(p̈ − g)`, projected on its own partial velocity within its
    /// frame and added to the frame's wrench; its rotation or axis joins its group.
    fn body(&mut self, arena: &mut Arena, body: &BodySpec) -> Result<(), StepError> {
        let (model, file) = (self.model, &self.model.file);
        let name = body.name.get_ref();
        let at = |what: &str| format!("body `{name}`, {what}");
        let frame = body.frame.as_ref().map_or(0, |f| file.frames.iter().position(|d| d.name.get_ref() == f.get_ref()).map_or(0, |k| k + 1));
        let mass_text = body.mass.as_ref().expect("validated: every body has a mass");
        let mass = self.scope.expression(arena, mass_text, &at("mass"))?;
        let local = expressions(&mut self.scope, arena, &body.position, &at("position"))?;
        let acceleration = self.frames[frame].point_load(arena, &mut self.kinematics, &local, Moving::Point, name)?;
        let load = inertial_load(arena, &acceleration, mass, name)?;
        project(arena, &mut self.kinematics, &mut self.forces, &local, Along::Position, &load)?;
        let position = positions(arena, &local, name)?;
        self.wrenches[frame].add_force(arena, &load, &position)?;

        match body.inertia(model)? {
            Inertia::Point => {}
            Inertia::Full(diagonal) => {
                let inertia = expressions(&mut self.scope, arena, diagonal, &at("inertia_diagonal"))?;
                let rotation = match &body.rotation {
                    Some(text) => self.scope.rotation(arena, text, &at("rotation"))?,
                    None => identity(arena),
                };
                match self.rotating.iter_mut().find(|g| g.frame == frame && g.rotation == rotation) {
                    Some(group) => {
                        for k in 0..3 {
                            group.inertia[k] = arena.add(group.inertia[k], inertia[k])?;
                        }
                    }
                    None => self.rotating.push(RotatingGroup { frame, rotation, inertia, name: name.clone(), span: body.name.span() }),
                }
            }
            Inertia::Slender { transverse, axis } => {
                let inertia = self.scope.expression(arena, transverse, &at("slender_inertia"))?;
                let axis = expressions(&mut self.scope, arena, axis, &at("axis"))?;
                match self.slender.iter_mut().find(|g| g.frame == frame && g.axis == axis) {
                    Some(group) => group.inertia = arena.add(group.inertia, inertia)?,
                    None => self.slender.push(AxisGroup { frame, axis, inertia, name: name.clone(), span: body.name.span() }),
                }
            }
        }
        Ok(())
    }

    /// `½·I·|ṡ|²` of slender group `k` is a point of mass I at the tip of its axis s, seen from
    /// the frame's origin: it loads the frame with a moment only.
    fn axis_load(&mut self, arena: &mut Arena, k: usize) -> Result<(), StepError> {
        let group = &self.slender[k];
        let name = format!("axis_{}", group.name);
        let (frame, axis, inertia) = (group.frame, group.axis, group.inertia);
        let acceleration = self.frames[frame].point_load(arena, &mut self.kinematics, &axis, Moving::Direction, &name)?;
        let load = inertial_load(arena, &acceleration, inertia, &name)?;
        project(arena, &mut self.kinematics, &mut self.forces, &axis, Along::Position, &load)?;
        let tip = positions(arena, &axis, &name)?;
        let moment = cross(arena, &tip, &load)?;
        self.wrenches[frame].add_moment(&moment);
        Ok(())
    }

    /// The Euler moment `I·ω̇ + ω × I·ω` (body frame) of rotating group `k`, projected on the
    /// group's angular velocity relative to its frame.
    fn euler_moment(&mut self, arena: &mut Arena, k: usize) -> Result<(), StepError> {
        let group = &self.rotating[k];
        let (name, rotation, inertia, frame) = (group.name.clone(), group.rotation, group.inertia, group.frame);
        let zero = arena.zero();
        let relative = self.kinematics.angular_velocity(arena, &rotation)?;
        let carried = matrix_vector(arena, &transpose(&rotation), &self.frames[frame].spin)?;
        let mut spin = [zero; 3];
        let mut spin_rate = [zero; 3];
        for k in 0..3 {
            let omega = arena.add(carried[k], relative[k])?;
            spin[k] = intermediate(arena, &format!("angular_velocity_{name}_{}", AXES[k]), omega)?;
            spin_rate[k] = self.kinematics.time_derivative(arena, spin[k])?;
        }
        let mut moment = [zero; 3];
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            // (ω × I·ω)_k = (I_j − I_i)·ω_i·ω_j with (k, i, j) cyclic.
            let difference = arena.sub(inertia[j], inertia[i])?;
            let gyroscopic = arena.mul_all(&[difference, spin[i], spin[j]])?;
            let angular = arena.mul(inertia[k], spin_rate[k])?;
            let total = arena.add(angular, gyroscopic)?;
            moment[k] = intermediate(arena, &format!("euler_moment_{name}_{}", AXES[k]), total)?;
        }
        project(arena, &mut self.kinematics, &mut self.forces, &relative, Along::Rate, &moment)?;
        let in_frame = matrix_vector(arena, &rotation, &moment)?;
        self.wrenches[frame].add_moment(&in_frame);
        Ok(())
    }

    /// Backward: frame `index`'s wrench projected on its joint and handed to its parent; the
    /// base frame's on the base coordinates.
    fn backward(&mut self, arena: &mut Arena, index: usize) -> Result<(), StepError> {
        let name = match index {
            0 => "base".to_owned(),
            k => self.model.file.frames[k - 1].name.get_ref().clone(),
        };
        let (force, moment) = self.wrenches[index].total(arena, &name)?;
        let (kinematics, forces) = (&mut self.kinematics, &mut self.forces);
        match &self.frames[index].joint {
            Some(joint) => {
                let mut in_parent = matrix_vector(arena, &joint.rotation, &force)?;
                for k in 0..3 {
                    in_parent[k] = intermediate(arena, &format!("force_in_parent_{name}_{}", AXES[k]), in_parent[k])?;
                }
                let moment_in_parent = matrix_vector(arena, &joint.rotation, &moment)?;
                // The joint's share: (∂o/∂q_j)·F in the parent, (∂ω_rel/∂q̇_j)·N in the frame.
                project(arena, kinematics, forces, &joint.origin, Along::Position, &in_parent)?;
                project(arena, kinematics, forces, &joint.relative_spin, Along::Rate, &moment)?;
                let (parent, origin) = (joint.parent, joint.origin);
                self.wrenches[parent].add_force(arena, &in_parent, &origin)?;
                self.wrenches[parent].add_moment(&moment_in_parent);
            }
            None => {
                // The base frame: its coordinates move it as a whole, the force along the
                // translation, the moment about the origin with the angular velocity.
                if let Some((translation, _)) = self.base {
                    project(arena, kinematics, forces, translation, Along::Position, &force)?;
                }
                let spin = self.frames[0].spin;
                project(arena, kinematics, forces, &spin, Along::Rate, &moment)?;
            }
        }
        Ok(())
    }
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
