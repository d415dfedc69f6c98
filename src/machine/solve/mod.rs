//! One state of the whole machine in, every actuator force out: levelling, the top platform's
//! absolute motion, the gangway's dynamics on it, its load, and the platform's leg forces.

use std::borrow::{Borrow, Cow};

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

mod lane_group;
mod on_lanes;
mod state;
mod state_columns;

use lane_group::{ColumnRows, LaneGroup};

pub use state::{PlatformCommand, State};
use state::{HEXAPOD_COORDINATES, THREE_LEG_COORDINATES};
pub use state_columns::{Column, ColumnLengthError, DeckColumns, GangwayColumns, PlatformColumns, StateColumns, TrajectoryColumns};

use super::gangway_dynamics::{GangwayDynamics, GangwayError, GangwayForces, GangwayState, LANES};
use super::hexapod::{HexapodGeometry, HexapodPose};
use super::holding::held_coordinates;
use super::levelling::levelling_angles;
use super::load_model::LoadModel;
use super::moving_base::{top_platform_motion, top_platform_motion_at};
use super::parameters::Parameters;
use super::per_leg::PerLeg;
use super::platform::{PlatformError, PlatformGeometry, PlatformPose, Wrench};
use super::platform_kind::PlatformKind;
use num_traits::Zero;

use crate::math::{all_finite, constant, rate, twist_in_own_frame, value_of, FrameMotion, Jet, TimeJet, Trajectory};

/// What a batch's results hold in a state's place until its group is solved (every place it
/// takes is then filled with the state's own result).
const STAND_IN: Result<Forces, SolveError> = Err(SolveError::DeckInverted);

/// The motions only the hexapod has, as [`SolveError::NotThisPlatform`] names them.
const COMMANDED_POSE: &str = "a commanded tx, ty or c";
const HOLD: &str = "holding the top platform still in the world (`hold`)";

/// Every actuator force of one state.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Forces {
    /// Time (s) of the state.
    pub t: f64,
    /// Slewing torque (N·m).
    pub T1: f64,
    /// Luffing torque (N·m).
    pub T2: f64,
    /// Luffing-cylinder force, positive pushing (N).
    pub F4: f64,
    /// Telescoping force (N).
    pub F5: f64,
    /// Force on the person along +e_arm (N).
    pub F_pp: f64,
    /// Leg forces, positive pushing the platforms apart (N): F1, F2, F3 on the 3UPU/UP, F_leg1 …
    /// F_leg6 on the hexapod.
    pub legs: PerLeg,
    /// Leg lengths, joint to joint (m): l1, l2, l3, or l_leg1 … l_leg6.
    pub leg_lengths: PerLeg,
    /// The legs' extension rates (m/s): their actuators' speeds.
    pub leg_rates: PerLeg,
    /// The luffing cylinder's extension rate l̇4 = (∂l4/∂α)·α̇ (m/s).
    pub cylinder_rate: f64,
    /// The selected load model's wrench of the gangway on the top platform, in T, about the T origin.
    pub load: Wrench,
    /// The platform angles a, b used (rad).
    pub platform_angles: [f64; 2],
    /// The top platform's coordinates used: tx, ty, h (m), a, b, c (rad); tx = ty = c = 0 on the
    /// 3UPU/UP.
    pub platform_pose: [f64; 6],
}

impl Forces {
    /// Whether every number is finite: [`Forces::first_non_finite`] is `None`. Inlined into the
    /// solve, where the numbers are still in registers: called on forces just stored, its wide
    /// loads waited for the narrow stores before them (on the AVX-512 build, 8 % of the batch).
    #[inline(always)]
    pub fn all_finite(&self) -> bool {
        let (force, moment) = (self.load.force, self.load.moment);
        let numbers = [
            [self.t, self.T1, self.T2, self.F4, self.F5, self.F_pp],
            [force.x, force.y, force.z, moment.x, moment.y, moment.z],
            [self.cylinder_rate, self.platform_angles[0], self.platform_angles[1], 0.0, 0.0, 0.0],
            *self.legs.padded(),
            *self.leg_lengths.padded(),
            *self.leg_rates.padded(),
        ];
        all_finite(numbers.as_flattened())
    }

    /// The output column of the first value that is NaN or infinite, in the order of `gangway
    /// solve`'s columns, then the actuators' speeds and the platform angles.
    pub fn first_non_finite(&self) -> Option<&'static str> {
        if self.all_finite() {
            return None;
        }
        let kind = self.kind();
        let head = [("t", self.t), ("T1", self.T1), ("T2", self.T2), ("F4", self.F4), ("F5", self.F5), ("F_pp", self.F_pp)];
        let (force, moment) = (self.load.force, self.load.moment);
        let load = [
            ("load_fx", force.x),
            ("load_fy", force.y),
            ("load_fz", force.z),
            ("load_mx", moment.x),
            ("load_my", moment.y),
            ("load_mz", moment.z),
        ];
        let tail = [("l4_d", self.cylinder_rate), ("a", self.platform_angles[0]), ("b", self.platform_angles[1])];
        head.into_iter()
            .chain(per_leg(kind.leg_force_columns(), &self.legs))
            .chain(per_leg(kind.leg_length_columns(), &self.leg_lengths))
            .chain(load)
            .chain(per_leg(kind.leg_rate_columns(), &self.leg_rates))
            .chain(tail)
            .find(|(_, x)| !x.is_finite())
            .map(|(name, _)| name)
    }

    /// The platform kind these forces are of, by their number of legs.
    pub fn kind(&self) -> PlatformKind {
        PlatformKind::with_legs(self.legs.len())
    }
}

/// Each leg's value with its column's name.
fn per_leg<'a>(names: &'static [&'static str], values: &'a [f64]) -> impl Iterator<Item = (&'static str, f64)> + 'a {
    names.iter().copied().zip(values.iter().copied())
}

/// A state that cannot be solved.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
pub enum SolveError {
    /// The length is printed in full (shortest round-trip digits), so a leg one ulp outside its
    /// stroke reads differently from the limit.
    #[error("leg {leg} is {length} m long, outside its stroke [{min}, {max}] m")]
    LegOutOfStroke { leg: usize, length: f64, min: f64, max: f64 },
    #[error("l5 = {l5} m is outside [{min}, {max}] m")]
    TelescopeOutOfRange { l5: f64, min: f64, max: f64 },
    #[error("l_pp = {l_pp} m is outside [0, l5 = {l5}] m: the person is off the gangway")]
    PersonOffGangway { l_pp: f64, l5: f64 },
    #[error("m_pp = {m_pp} kg is negative")]
    NegativePersonMass { m_pp: f64 },
    #[error("the deck is tilted by 90° or more: the platform cannot level")]
    DeckInverted,
    /// An input of the state is NaN or infinite (its CSV column's name).
    #[error("`{quantity}` of the state is not finite")]
    NonFinite { quantity: &'static str },
    /// The state's numbers are finite but too extreme for a finite result: `quantity` (an
    /// output column's name, or the gangway's generalized coordinate) came out NaN or infinite.
    /// `largest` names the state's input of largest magnitude, the likely cause.
    #[error("`{quantity}` is not finite: the state is too extreme to solve (its largest input is `{largest}` = {value:e})")]
    NonFiniteResult { quantity: &'static str, largest: &'static str, value: f64 },
    #[error(transparent)]
    Gangway(#[from] GangwayError),
    #[error(transparent)]
    Platform(#[from] PlatformError),
    /// A platform motion only the hexapod has (`hold`, or tx, ty, c commanded) asked of the other kind.
    #[error("{what} is a motion of the 6ups hexapod: the {kind} platform cannot move so")]
    NotThisPlatform { what: &'static str, kind: PlatformKind },
}

/// What a caller has formed already for one state, handed to [`Machine::solve_formed`] so that
/// the solve does not form it again.
#[derive(Clone, Copy)]
pub struct Formed<'a> {
    /// The deck's orientation `R_S` (S → W) on time jets: the numbers of `state.deck.rotation()`.
    pub deck_rotation: &'a Matrix3<Jet>,
    /// The 3UPU/UP's pose at the state's commanded (h, a, b), as
    /// `geometry().poses(parameters, [h, a, b])` gives it; used only under
    /// [`PlatformCommand::Commanded`] (the pose is formed here otherwise), ignored on the hexapod.
    pub platform_pose: Option<&'a PlatformPose>,
}

/// A state's platform solved up to the gangway: what the gangway's dynamics take, and what the
/// leg forces take after them.
struct Stance<'f> {
    platform: Platform<'f>,
    /// The deck's own motion, in S.
    deck: FrameMotion,
    /// Gravity in S (m/s²).
    gravity_in_deck: Vector3<f64>,
    /// The top platform's motion, in T: the gangway's moving base.
    base: FrameMotion,
    /// Gravity in T (m/s²).
    gravity: Vector3<f64>,
}

/// The platform's part of a state's forces.
struct PlatformForces {
    /// Leg forces (N).
    legs: PerLeg,
    /// Leg lengths (m).
    leg_lengths: PerLeg,
    /// Leg extension rates (m/s).
    leg_rates: PerLeg,
    /// The platform angles a, b (rad).
    platform_angles: [f64; 2],
    /// tx, ty, h (m), a, b, c (rad).
    platform_pose: [f64; 6],
}

impl PlatformForces {
    /// The 3UPU/UP's numbers: leg forces (N), lengths (m) and rates (m/s), and its coordinates
    /// `x` = (h (m), a, b (rad)).
    #[inline]
    fn three_legs(legs: [f64; 3], lengths: [f64; 3], rates: [f64; 3], x: [f64; 3]) -> PlatformForces {
        PlatformForces {
            legs: PerLeg::three(legs),
            leg_lengths: PerLeg::three(lengths),
            leg_rates: PerLeg::three(rates),
            platform_angles: [x[1], x[2]],
            platform_pose: [0.0, 0.0, x[0], x[1], x[2], 0.0],
        }
    }

    /// The hexapod's numbers: leg forces (N), lengths (m) and rates (m/s), and its coordinates
    /// `x` = (tx, ty, h (m), a, b, c (rad)).
    #[inline]
    fn six_legs(legs: [f64; 6], lengths: [f64; 6], rates: [f64; 6], x: [f64; 6]) -> PlatformForces {
        PlatformForces {
            legs: PerLeg::six(legs),
            leg_lengths: PerLeg::six(lengths),
            leg_rates: PerLeg::six(rates),
            platform_angles: [x[3], x[4]],
            platform_pose: x,
        }
    }
}

/// Gravity in the deck frame S (m/s²), for the deck's orientation `R_S` (S → W) on jets: one
/// state's, or several on lanes.
#[inline]
fn gravity_in_deck<J: TimeJet>(p: &Parameters, deck_rotation: &Matrix3<J>) -> Vector3<J::Value> {
    value_of(deck_rotation).transpose() * Vector3::new(J::Value::zero(), J::Value::zero(), constant(-p.g))
}

/// The platform's coordinates (time jets) and the pose they give, every leg within its stroke.
enum Platform<'f> {
    /// h (m), a, b (rad); the pose formed here or by the caller ([`Formed`]).
    ThreeLegs { x: [Jet; 3], pose: Cow<'f, PlatformPose> },
    /// tx, ty, h (m), a, b, c (rad).
    Hexapod { x: [Jet; 6], pose: HexapodPose },
}

/// The whole machine with one parameter set: the stabilising platform and the gangway on it.
///
/// ```
/// use gangway::{GangwayState, LoadModel, Machine, Parameters, State, Trajectory};
///
/// let machine = Machine::new(Parameters::default());
/// // The gangway straight ahead and level, 2.2 m out, an 80 kg person 1 m from the pitch axis.
/// let gangway = GangwayState { l5: Trajectory::at_rest(2.2), l_pp: Trajectory::at_rest(1.0), m_pp: 80.0, ..Default::default() };
/// let forces = machine.solve(&State::still(0.65, gangway), LoadModel::Full)?;
/// // The gangway's weight ahead of the platform loads leg 2 (forward) and lifts leg 1 (aft).
/// assert!(forces.legs[1] > 0.0 && forces.legs[0] < 0.0);
/// # Ok::<(), gangway::SolveError>(())
/// ```
pub struct Machine {
    parameters: Parameters,
    geometry: PlatformGeometry,
    hexapod: HexapodGeometry,
    dynamics: GangwayDynamics,
}

impl Machine {
    pub fn new(parameters: Parameters) -> Machine {
        Machine {
            geometry: PlatformGeometry::new(&parameters),
            hexapod: HexapodGeometry::new(&parameters),
            dynamics: GangwayDynamics::new(parameters.gangway),
            parameters,
        }
    }

    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The platform that stands on the deck (`platform_kind`).
    pub fn kind(&self) -> PlatformKind {
        self.parameters.platform_kind
    }

    /// The 3UPU/UP's geometry (its parameters are in every set; it is the platform solved when
    /// `platform_kind` is `3upu-up`).
    pub fn geometry(&self) -> &PlatformGeometry {
        &self.geometry
    }

    /// The hexapod's geometry (the platform solved when `platform_kind` is `6ups`).
    pub fn hexapod(&self) -> &HexapodGeometry {
        &self.hexapod
    }

    pub fn dynamics(&self) -> &GangwayDynamics {
        &self.dynamics
    }

    /// The platform coordinates (h, a, b) as time jets for `state`.
    pub fn platform_coordinates(&self, state: &State) -> Result<[Jet; 3], SolveError> {
        self.coordinates(state, &state.deck.rotation())
    }

    fn coordinates(&self, state: &State, deck_rotation: &Matrix3<Jet>) -> Result<[Jet; 3], SolveError> {
        match state.platform {
            PlatformCommand::Level { h } => {
                let (a, b) = levelling_angles(deck_rotation).ok_or(SolveError::DeckInverted)?;
                Ok([h.jet(), a, b])
            }
            PlatformCommand::Commanded { h, a, b } => Ok([h.jet(), a.jet(), b.jet()]),
            PlatformCommand::CommandedPose { .. } => Err(SolveError::NotThisPlatform { what: COMMANDED_POSE, kind: self.kind() }),
            PlatformCommand::Hold => Err(SolveError::NotThisPlatform { what: HOLD, kind: self.kind() }),
        }
    }

    /// The hexapod's coordinates (tx, ty, h, a, b, c) as time jets for `state`.
    pub fn hexapod_coordinates(&self, state: &State) -> Result<[Jet; 6], SolveError> {
        self.coordinates_of_six(state, &state.deck.rotation())
    }

    fn coordinates_of_six(&self, state: &State, deck_rotation: &Matrix3<Jet>) -> Result<[Jet; 6], SolveError> {
        let zero = Jet::from(0.0);
        match state.platform {
            PlatformCommand::Level { h } => {
                let (a, b) = levelling_angles(deck_rotation).ok_or(SolveError::DeckInverted)?;
                Ok([zero, zero, h.jet(), a, b, zero])
            }
            PlatformCommand::Commanded { h, a, b } => Ok([zero, zero, h.jet(), a.jet(), b.jet(), zero]),
            PlatformCommand::CommandedPose { tx, ty, h, a, b, c } => Ok([tx.jet(), ty.jet(), h.jet(), a.jet(), b.jet(), c.jet()]),
            PlatformCommand::Hold => Ok(held_coordinates(&state.deck.position(), deck_rotation, self.parameters.h0)),
        }
    }

    /// Solves one state with load model `load`, on the platform `platform_kind` names.
    pub fn solve(&self, state: &State, load: LoadModel) -> Result<Forces, SolveError> {
        self.solve_formed(state, load, Formed { deck_rotation: &state.deck.rotation(), platform_pose: None })
    }

    /// [`Machine::solve`] for a caller that has formed the deck's orientation (and perhaps the
    /// platform's pose) already, as a run's time loop has: the same forces, to the bit, when
    /// `formed` holds the numbers the solve would form itself.
    pub fn solve_formed(&self, state: &State, load: LoadModel, formed: Formed) -> Result<Forces, SolveError> {
        let stance = self.stance(state, formed.deck_rotation, formed.platform_pose)?;
        let gangway = self.dynamics.forces(&state.gangway, &stance.base, &stance.gravity);
        self.finish(state, load, &stance, gangway)
    }

    /// Solves every state of `states` with load model `load`: the result of state `k` (its
    /// forces, or the error that refuses it) is `Machine::solve(&states[k], load)`'s to the bit.
    ///
    /// The states are independent: a state that is refused (a leg out of its stroke, say) has its
    /// own error at its own index, and every other state is still solved. Each state's own
    /// numbers are checked first (finite, the telescope's range, the person, a command the
    /// platform can follow); the states that pass are solved [`LANES`] at a time, one per lane of
    /// a SIMD vector, through the scalar solve's own generic formulas: the deck, the levelling or
    /// holding, the pose, the motions, the gangway's dynamics, the bodies' wrenches and the leg
    /// forces (on the hexapod its 6×6 solve lane by lane); the sines and cosines are the scalar
    /// solve's own polynomial ([`crate::math::sine_cosine`]) on lanes. The checks, the arc
    /// tangents and arc sines, the load models and each state's assembly run lane by lane. A
    /// last group of fewer is padded with a copy of its first state, whose extra results are
    /// dropped.
    ///
    /// ```
    /// use gangway::{GangwayState, LoadModel, Machine, Parameters, SolveError, State, Trajectory};
    ///
    /// let machine = Machine::new(Parameters::default());
    /// let gangway = GangwayState { l5: Trajectory::at_rest(2.2), l_pp: Trajectory::at_rest(1.0), m_pp: 80.0, ..Default::default() };
    /// // Seven states (not a multiple of the lane count); the third with the platform at 0.9 m,
    /// // where its legs are beyond their strokes.
    /// let mut states: Vec<State> = (0..7).map(|k| State::still(0.6 + 0.02 * k as f64, gangway)).collect();
    /// states[2] = State::still(0.9, gangway);
    /// let results = machine.solve_batch(&states, LoadModel::Full);
    /// assert!(matches!(results[2], Err(SolveError::LegOutOfStroke { leg: 1, .. })));
    /// for (state, result) in states.iter().zip(&results) {
    ///     assert_eq!(*result, machine.solve(state, LoadModel::Full));
    /// }
    /// ```
    ///
    /// [`LANES`]: super::gangway_dynamics::LANES
    pub fn solve_batch(&self, states: &[State], load: LoadModel) -> Vec<Result<Forces, SolveError>> {
        let mut results = Vec::with_capacity(states.len());
        self.solve_batch_into(states, load, &mut results);
        results
    }

    /// [`Machine::solve_batch`] into `results`, which is cleared first: for a caller that solves
    /// batch after batch, so that one buffer holds each batch's results in turn instead of a new
    /// one being allocated (and, at a batch of 1024, its pages taken from the system) each time.
    /// `results[k]` is then `Machine::solve(&states[k], load)`'s result to the bit.
    pub fn solve_batch_into(&self, states: &[State], load: LoadModel, results: &mut Vec<Result<Forces, SolveError>>) {
        results.clear();
        results.reserve(states.len());
        let mut pending = Vec::with_capacity(LANES);
        for (k, state) in states.iter().enumerate() {
            self.offer(k, state, load, &mut pending, results);
        }
        self.solve_pending(&mut pending, load, results);
    }

    /// [`Machine::solve_batch`] over states given side by side (structure of arrays), as tables
    /// and arrays hold them: the result of state `k` is `Machine::solve(&columns.state(k),
    /// load)`'s to the bit, every state solved whatever the others' results. Refused, before
    /// anything is solved, when a column's length is not the batch's.
    ///
    /// Each group of [`LANES`] consecutive states is checked on lanes, and when all of them pass
    /// the checks of their own numbers, solved with each number's lanes loaded from its column
    /// as they lie there: no [`State`] is formed for a lane, unless it is refused later (a leg
    /// out of its stroke, say: its refusal is named from its state), and under the load models
    /// other than the full wrench only its gangway's numbers are. A group with a state that does
    /// not pass, the last states short of a group, and every state of a command the platform
    /// cannot follow (on the 3UPU/UP the hexapod's own) go state by state as
    /// [`Machine::solve_batch`]'s do.
    ///
    /// [`LANES`]: super::gangway_dynamics::LANES
    pub fn solve_batch_columns(&self, columns: &StateColumns, load: LoadModel) -> Result<Vec<Result<Forces, SolveError>>, ColumnLengthError> {
        let mut results = Vec::with_capacity(columns.rows);
        self.solve_batch_columns_into(columns, load, &mut results)?;
        Ok(results)
    }

    /// [`Machine::solve_batch_columns`] into `results`, which is cleared first (left empty when
    /// a column's length is refused).
    pub fn solve_batch_columns_into(&self, columns: &StateColumns, load: LoadModel, results: &mut Vec<Result<Forces, SolveError>>) -> Result<(), ColumnLengthError> {
        results.clear();
        columns.check_lengths()?;
        results.reserve(columns.rows);
        // Every number of the states, for the checks of each group on lanes.
        let numbers: Vec<Column> = columns.columns_by_name().into_iter().map(|(_, column)| column).collect();
        // A command the platform cannot follow refuses every state (each by its own first
        // refusal, state by state).
        let followed = match self.parameters.platform_kind {
            PlatformKind::ThreeUpuUp => matches!(columns.platform, PlatformColumns::Level { .. } | PlatformColumns::Commanded { .. }),
            PlatformKind::Hexapod => true,
        };
        let whole_groups = if followed { columns.rows - columns.rows % LANES } else { 0 };
        let mut pending = Vec::with_capacity(LANES);
        for first in (0..whole_groups).step_by(LANES) {
            let group = ColumnRows { columns, first };
            if group.all_in_range(&numbers, &self.parameters) {
                results.extend([STAND_IN; LANES]);
                let mut handed = [false; LANES];
                self.solve_group(&group, load, &mut |lane, result| {
                    handed[lane] = true;
                    results[first + lane] = result;
                });
                debug_assert!(handed.iter().all(|&h| h), "every lane's result handed over, none left as the stand-in");
            } else {
                for k in first..first + LANES {
                    self.offer(k, columns.state(k), load, &mut pending, results);
                }
            }
        }
        for k in whole_groups..columns.rows {
            self.offer(k, columns.state(k), load, &mut pending, results);
        }
        self.solve_pending(&mut pending, load, results);
        Ok(())
    }

    /// State `k` offered to the batch: its refusal by the checks of its own numbers put in its
    /// place in `results` (the next one), or else a stand-in ([`STAND_IN`]) and the state put
    /// with the others `pending` their group, which is solved once it has [`LANES`].
    fn offer<S: Borrow<State>>(&self, k: usize, state: S, load: LoadModel, pending: &mut Vec<(usize, S)>, results: &mut Vec<Result<Forces, SolveError>>) {
        debug_assert_eq!(results.len(), k, "states offered in order");
        match self.admitted(state.borrow()) {
            Ok(()) => {
                results.push(STAND_IN);
                pending.push((k, state));
                if pending.len() == LANES {
                    self.solve_pending(pending, load, results);
                }
            }
            Err(e) => results.push(Err(e)),
        }
    }

    /// The states `pending` (with their places in `results`) solved as one group, each lane's
    /// result in its place (a group of fewer repeats its first state, whose extra results are
    /// dropped); none left pending.
    fn solve_pending<S: Borrow<State>>(&self, pending: &mut Vec<(usize, S)>, load: LoadModel, results: &mut [Result<Forces, SolveError>]) {
        if pending.is_empty() {
            return;
        }
        let group: [&State; LANES] = std::array::from_fn(|j| pending[if j < pending.len() { j } else { 0 }].1.borrow());
        let mut handed = [false; LANES];
        self.solve_group(&group, load, &mut |lane, result| {
            handed[lane] = true;
            if let Some(&(k, _)) = pending.get(lane) {
                results[k] = result;
            }
        });
        debug_assert!(handed.iter().all(|&h| h), "every lane's result handed over, none left as the stand-in");
        pending.clear();
    }

    /// The checks of a state's own numbers before it is solved on lanes, on the machine's
    /// platform kind.
    fn admitted(&self, state: &State) -> Result<(), SolveError> {
        match self.parameters.platform_kind {
            PlatformKind::ThreeUpuUp => self.admitted_on_three_legs(state),
            PlatformKind::Hexapod => self.check_ranges(state),
        }
    }

    /// The results of a group of admitted states on lanes, on the machine's platform kind: on
    /// the 3UPU/UP wholly on lanes, on the hexapod up to each lane's 6×6 solve. Each lane's
    /// result is handed over by its lane.
    fn solve_group(&self, group: &impl LaneGroup, load: LoadModel, result: &mut dyn FnMut(usize, Result<Forces, SolveError>)) {
        match self.parameters.platform_kind {
            PlatformKind::ThreeUpuUp => self.solve_three_legs_on_lanes(group, load, result),
            PlatformKind::Hexapod => self.solve_hexapod_on_lanes(group, load, result),
        }
    }

    /// The checks of a state's own numbers before its platform is solved on the 3UPU/UP: its
    /// ranges, and a platform command the 3UPU/UP can follow.
    fn admitted_on_three_legs(&self, state: &State) -> Result<(), SolveError> {
        self.check_ranges(state)?;
        match self.not_on_three_legs(&state.platform) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// The refusal of a platform command only the hexapod can follow, on the 3UPU/UP.
    fn not_on_three_legs(&self, command: &PlatformCommand) -> Option<SolveError> {
        let what = match command {
            PlatformCommand::Level { .. } | PlatformCommand::Commanded { .. } => return None,
            PlatformCommand::CommandedPose { .. } => COMMANDED_POSE,
            PlatformCommand::Hold => HOLD,
        };
        Some(SolveError::NotThisPlatform { what, kind: self.kind() })
    }

    /// The state's platform solved up to the gangway: ranges and coordinates checked, the pose
    /// formed with every leg within its stroke, the deck's and the top platform's motion
    /// (`deck_rotation` and `platform_pose` as in [`Formed`]).
    fn stance<'f>(&self, state: &State, deck_rotation: &Matrix3<Jet>, platform_pose: Option<&'f PlatformPose>) -> Result<Stance<'f>, SolveError> {
        match self.parameters.platform_kind {
            PlatformKind::ThreeUpuUp => self.stance_on_three_legs(state, deck_rotation, platform_pose),
            PlatformKind::Hexapod => self.stance_on_hexapod(state, deck_rotation),
        }
    }

    /// The forces of a state from its stance and its gangway's forces (or their error): the
    /// load, the leg forces, every number checked finite.
    fn finish(
        &self,
        state: &State,
        load: LoadModel,
        stance: &Stance,
        gangway: Result<GangwayForces, GangwayError>,
    ) -> Result<Forces, SolveError> {
        let p = &self.parameters;
        let forces = Self::gangway_forces(|| state.largest_input(), gangway)?;
        let wrench = self.load(|| state.gangway, load, &forces, &stance.gravity, &stance.base.acceleration);
        match &stance.platform {
            Platform::ThreeLegs { x, pose } => {
                let (leg_forces, legs) = self.geometry.leg_forces(p, &stance.deck, &stance.gravity_in_deck, pose, &wrench)?;
                self.forces((state.t, state.gangway.alpha.rate), || state.largest_input(), &forces, wrench, || PlatformForces::three_legs(leg_forces, legs.lengths, pose.lengths.map(rate), x.map(|j| j.re)))
            }
            Platform::Hexapod { x, pose } => {
                let (leg_forces, legs) = self.hexapod.leg_forces(p, &stance.deck, &stance.gravity_in_deck, x, pose, &wrench)?;
                self.forces((state.t, state.gangway.alpha.rate), || state.largest_input(), &forces, wrench, || PlatformForces::six_legs(leg_forces, legs.lengths, pose.lengths.map(rate), x.map(|j| j.re)))
            }
        }
    }

    /// The gangway's forces of a state, or the error that refuses it (a result that is not finite
    /// named with the state's largest input, which `largest` names).
    fn gangway_forces(largest: impl FnOnce() -> (&'static str, f64), gangway: Result<GangwayForces, GangwayError>) -> Result<GangwayForces, SolveError> {
        gangway.map_err(|e| match e {
            GangwayError::NonFinite { quantity } => {
                let (largest, value) = largest();
                SolveError::NonFiniteResult { quantity, largest, value }
            }
            e => SolveError::Gangway(e),
        })
    }

    /// The gangway's wrench on the top platform under load model `load` (in T, about T's
    /// origin), from its `forces`, gravity in T (m/s²) and T's acceleration in T (m/s²), and
    /// the gangway's state `gangway` gives (asked for only by the load models other than the
    /// full wrench).
    fn load(&self, gangway: impl FnOnce() -> GangwayState, load: LoadModel, forces: &GangwayForces, gravity: &Vector3<f64>, base_acceleration: &Vector3<f64>) -> Wrench {
        match load {
            LoadModel::Full => Wrench { force: forces.load_force, moment: forces.load_moment },
            LoadModel::EquivalentCog => self.dynamics.weight_load(&gangway(), gravity),
            LoadModel::Static => {
                let mass = self.dynamics.total_mass(gangway().m_pp);
                Wrench { force: mass * (gravity - base_acceleration), moment: Vector3::zeros() }
            }
        }
    }

    /// Every force of a state from its gangway's forces, the load on the platform and the
    /// platform's numbers (made by `platform` here, from numbers stored a while ago, rather
    /// than handed in just written: on the batch the wide reads of numbers written narrow just
    /// before waited for them), each checked finite: the state's time (s) and luff rate (rad/s)
    /// `(t, luff_rate)`, and its largest input named by `largest` when a force is not finite.
    fn forces(
        &self,
        (t, luff_rate): (f64, f64),
        largest: impl FnOnce() -> (&'static str, f64),
        forces: &GangwayForces,
        load: Wrench,
        platform: impl FnOnce() -> PlatformForces,
    ) -> Result<Forces, SolveError> {
        let platform = platform();
        let result = Forces {
            t,
            T1: forces.slewing_torque,
            T2: forces.luffing_torque,
            F4: forces.cylinder_force,
            F5: forces.telescoping_force,
            F_pp: forces.person_force,
            legs: platform.legs,
            leg_lengths: platform.leg_lengths,
            leg_rates: platform.leg_rates,
            cylinder_rate: forces.cylinder_lever * luff_rate,
            load,
            platform_angles: platform.platform_angles,
            platform_pose: platform.platform_pose,
        };
        Self::finite(largest, result)
    }

    /// `result` when every number in it is finite, else the first that is not, with the state's
    /// largest input (which `largest` names).
    #[inline(always)]
    fn finite(largest: impl FnOnce() -> (&'static str, f64), result: Forces) -> Result<Forces, SolveError> {
        // The fast path inlined here, where the numbers are at hand (`first_non_finite` repeats
        // it, out of line, for its other callers).
        if result.all_finite() {
            return Ok(result);
        }
        match result.first_non_finite() {
            Some(quantity) => {
                let (largest, value) = largest();
                Err(SolveError::NonFiniteResult { quantity, largest, value })
            }
            None => Ok(result),
        }
    }

    /// The stance of one state on the hexapod.
    fn stance_on_hexapod(&self, state: &State, deck_rotation: &Matrix3<Jet>) -> Result<Stance<'static>, SolveError> {
        let p = &self.parameters;
        self.check_ranges(state)?;
        let (x, pose) = self.hexapod_pose_in_stroke(state, deck_rotation)?;

        // The deck's own motion and gravity in S; the top platform's in T.
        let deck = twist_in_own_frame(&state.deck.position(), deck_rotation);
        let gravity_in_deck = gravity_in_deck(p, deck_rotation);
        let base = top_platform_motion_at(&deck, &pose.rotation, &Vector3::new(x[0], x[1], x[2]));
        let gravity = value_of(&pose.rotation).transpose() * gravity_in_deck;
        Ok(Stance { platform: Platform::Hexapod { x, pose }, deck, gravity_in_deck, base, gravity })
    }

    /// The hexapod's coordinates as time jets and the pose they give, with every leg within its
    /// stroke.
    fn hexapod_pose_in_stroke(&self, state: &State, deck_rotation: &Matrix3<Jet>) -> Result<([Jet; 6], HexapodPose), SolveError> {
        let p = &self.parameters;
        let x = self.coordinates_of_six(state, deck_rotation)?;
        Self::check_coordinates(state, &x, &HEXAPOD_COORDINATES)?;
        let pose = self.hexapod.poses(p, x);
        Self::check_strokes(p, pose.lengths.iter().map(|l| l.re))?;
        Ok((x, pose))
    }

    /// Every coordinate's value, rate and acceleration is finite: a non-finite one is named by
    /// its column (`names`), as an input when the state has it, else as a result.
    fn check_coordinates(state: &State, x: &[Jet], names: &[[&'static str; 3]]) -> Result<(), SolveError> {
        for (coordinate, names) in x.iter().zip(names) {
            if let Some((name, _)) = names.iter().zip(Trajectory::from(*coordinate).to_array()).find(|(_, v)| !v.is_finite()) {
                let (largest, value) = state.largest_input();
                return Err(if state.inputs().any(|(n, _)| n == *name) {
                    SolveError::NonFinite { quantity: name }
                } else {
                    SolveError::NonFiniteResult { quantity: name, largest, value }
                });
            }
        }
        Ok(())
    }

    /// Every leg within [leg_min, leg_max] (both included); the first outside is named.
    fn check_strokes(p: &Parameters, lengths: impl Iterator<Item = f64>) -> Result<(), SolveError> {
        for (i, length) in lengths.enumerate() {
            if !(p.leg_min..=p.leg_max).contains(&length) {
                return Err(SolveError::LegOutOfStroke { leg: i + 1, length, min: p.leg_min, max: p.leg_max });
            }
        }
        Ok(())
    }

    /// The stance of one state on the 3UPU/UP (the pose borrowed when the caller formed one).
    fn stance_on_three_legs<'f>(&self, state: &State, deck_rotation: &Matrix3<Jet>, platform_pose: Option<&'f PlatformPose>) -> Result<Stance<'f>, SolveError> {
        let p = &self.parameters;
        self.check_ranges(state)?;
        let (x, pose) = match platform_pose {
            Some(pose) if matches!(state.platform, PlatformCommand::Commanded { .. }) => {
                let x = self.coordinates_in_stroke(state, deck_rotation, pose)?;
                debug_assert!(Self::formed_as_here(&self.geometry.poses(p, x), pose, &state.deck.rotation(), deck_rotation), "a formed pose or deck rotation that is not the state's");
                (x, Cow::Borrowed(pose))
            }
            _ => {
                let (x, pose) = self.pose_in_stroke(state, deck_rotation)?;
                (x, Cow::Owned(pose))
            }
        };

        // The deck's own motion and gravity in S; the top platform's in T.
        let deck = twist_in_own_frame(&state.deck.position(), deck_rotation);
        let gravity_in_deck = gravity_in_deck(p, deck_rotation);
        let base = top_platform_motion(&deck, &pose.rotation, &x[0]);
        let gravity = value_of(&pose.rotation).transpose() * gravity_in_deck;
        Ok(Stance { platform: Platform::ThreeLegs { x, pose }, deck, gravity_in_deck, base, gravity })
    }

    /// The state's numbers are finite, the telescope within its range and the person on the
    /// gangway with a mass that is not negative.
    fn check_ranges(&self, state: &State) -> Result<(), SolveError> {
        let p = &self.parameters;
        let g = &state.gangway;
        if !state.all_finite() {
            let quantity = state.inputs().find(|(_, x)| !x.is_finite()).map_or("t", |(q, _)| q);
            return Err(SolveError::NonFinite { quantity });
        }
        if !(p.l5_min..=p.l5_max).contains(&g.l5.value) {
            return Err(SolveError::TelescopeOutOfRange { l5: g.l5.value, min: p.l5_min, max: p.l5_max });
        }
        if !(0.0..=g.l5.value).contains(&g.l_pp.value) {
            return Err(SolveError::PersonOffGangway { l_pp: g.l_pp.value, l5: g.l5.value });
        }
        if g.m_pp < 0.0 {
            return Err(SolveError::NegativePersonMass { m_pp: g.m_pp });
        }
        Ok(())
    }

    /// Whether a caller's formed pose and deck rotation are the ones the solve would form (to
    /// round-off: a sea's transfer forms the rotation its own way): the check of debug builds.
    fn formed_as_here(pose: &PlatformPose, formed: &PlatformPose, rotation: &Matrix3<Jet>, formed_rotation: &Matrix3<Jet>) -> bool {
        let close = |a: &Jet, b: &Jet| [a.re - b.re, a.v1 - b.v1, a.v2 - b.v2].iter().all(|d| d.abs() <= 1e-9);
        pose.lengths.iter().zip(&formed.lengths).all(|(a, b)| close(a, b))
            && pose.rotation.iter().zip(formed.rotation.iter()).all(|(a, b)| close(a, b))
            && rotation.iter().zip(formed_rotation.iter()).all(|(a, b)| close(a, b))
    }

    /// The platform coordinates (h, a, b) as time jets, each finite, for a pose formed already
    /// with every leg within its stroke.
    fn coordinates_in_stroke(&self, state: &State, deck_rotation: &Matrix3<Jet>, pose: &PlatformPose) -> Result<[Jet; 3], SolveError> {
        let x = self.checked_coordinates(state, deck_rotation)?;
        Self::check_strokes(&self.parameters, pose.lengths.iter().map(|l| l.re))?;
        Ok(x)
    }

    /// The platform coordinates (h, a, b) as time jets, each finite.
    fn checked_coordinates(&self, state: &State, deck_rotation: &Matrix3<Jet>) -> Result<[Jet; 3], SolveError> {
        let x = self.coordinates(state, deck_rotation)?;
        Self::check_coordinates(state, &x, &THREE_LEG_COORDINATES)?;
        Ok(x)
    }

    /// The platform coordinates (h, a, b) as time jets and the pose they give, with every leg
    /// within its stroke.
    fn pose_in_stroke(&self, state: &State, deck_rotation: &Matrix3<Jet>) -> Result<([Jet; 3], PlatformPose), SolveError> {
        let x = self.checked_coordinates(state, deck_rotation)?;
        let pose = self.geometry.poses(&self.parameters, x);
        Self::check_strokes(&self.parameters, pose.lengths.iter().map(|l| l.re))?;
        Ok((x, pose))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_agrees_with_the_named_check_for_each_kind_of_input() {
        let good = State::still(0.65, GangwayState { l5: Trajectory::at_rest(2.2), l_pp: Trajectory::at_rest(1.0), m_pp: 80.0, ..Default::default() });
        assert!(good.all_finite() && good.inputs().all(|(_, x)| x.is_finite()));
        let mut cases = Vec::new();
        let mut s = good;
        s.deck.acceleration[4] = f64::NAN;
        cases.push(s);
        let mut s = good;
        s.gangway.l_pp.rate = f64::INFINITY;
        cases.push(s);
        let mut s = good;
        s.platform = PlatformCommand::CommandedPose {
            tx: Trajectory::at_rest(0.0),
            ty: Trajectory::new(0.0, f64::NAN, 0.0),
            h: Trajectory::at_rest(0.65),
            a: Trajectory::at_rest(0.0),
            b: Trajectory::at_rest(0.0),
            c: Trajectory::at_rest(0.0),
        };
        cases.push(s);
        let mut s = good;
        s.gangway.m_pp = f64::NEG_INFINITY;
        cases.push(s);
        for state in cases {
            assert!(!state.all_finite());
            assert!(state.inputs().any(|(_, x)| !x.is_finite()));
        }
    }
}
