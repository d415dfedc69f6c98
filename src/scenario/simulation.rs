//! Running a scenario: the ship moves, the platform levels (or not), the gangway tracks the
//! landing point (or not), the person walks; every actuator force and the tip's error at each
//! time step, and the compensation achieved by each scheme on the same ship motion.
//!
//! The compensation acts on the deck's motion as the motion reference unit reports it
//! ([`super::sensing`]): the platform's levelling or hold and the gangway's aim follow the
//! reported motion, the forces are solved on the true one with those commands, and the tip's
//! error is the true tip's.

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use super::schema::{GangwayMode, LandingFrame, PlatformMode, Scenario};
use super::sensing::{Report, Sensor};
use crate::machine::{
    gangway_joints, held_coordinates, levelling_angles, tip_position, DeckMotion, Forces, Formed, GangwayState, Machine, Parameters, PlatformCommand,
    PlatformKind, Poses, ReachError, SolveError, State,
};
use crate::math::{rotation_xy, rotation_zxy, Jet, Timed, Trajectory};

/// How the ship's motion is compensated (docs/model.md's schemes). The platform compensates by
/// levelling on the 3UPU/UP and by holding its top platform still in the world on the hexapod
/// ([`Scheme::platform_mode`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Scheme {
    /// Platform locked, gangway frozen at its initial joints.
    None,
    /// The platform compensates (levels; the hexapod holds); the gangway is frozen.
    PlatformOnly,
    /// The platform is locked; the gangway tracks the landing point.
    GangwayOnly,
    /// The platform levels; the gangway compensates the landing point's displacement relative to
    /// the ship as if the deck were level (the paper's scheme).
    Paper,
    /// The platform compensates (levels; the hexapod holds); the gangway tracks the landing point
    /// in the real top-platform frame.
    Full,
}

impl Scheme {
    pub const ALL: [Scheme; 5] = [Scheme::None, Scheme::PlatformOnly, Scheme::GangwayOnly, Scheme::Paper, Scheme::Full];

    pub fn name(self) -> &'static str {
        match self {
            Scheme::None => "none",
            Scheme::PlatformOnly => "platform-only",
            Scheme::GangwayOnly => "gangway-only",
            Scheme::Paper => "paper",
            Scheme::Full => "full",
        }
    }

    /// The platform's mode under this scheme on the platform `kind`: locked, levelled (the
    /// paper's scheme on either kind, and the 3UPU/UP's compensation), or held still in the world
    /// (the hexapod's compensation).
    pub fn platform_mode(self, kind: PlatformKind) -> PlatformMode {
        match (self, kind) {
            (Scheme::None | Scheme::GangwayOnly, _) => PlatformMode::Locked,
            (Scheme::Paper, _) | (Scheme::PlatformOnly | Scheme::Full, PlatformKind::ThreeUpuUp) => PlatformMode::Level,
            (Scheme::PlatformOnly | Scheme::Full, PlatformKind::Hexapod) => PlatformMode::Hold,
        }
    }

    /// The platform's mode under this scheme in `scenario`: the scenario's own for its own
    /// scheme ([`Scheme::of`]), else [`Scheme::platform_mode`] on the scenario's platform kind.
    fn platform_mode_in(self, scenario: &Scenario) -> PlatformMode {
        if self == Scheme::of(scenario) {
            scenario.platform
        } else {
            self.platform_mode(scenario.parameters.platform_kind)
        }
    }

    /// Whether the gangway tracks the landing point under this scheme (or stays frozen).
    fn tracks(self) -> bool {
        matches!(self, Scheme::GangwayOnly | Scheme::Paper | Scheme::Full)
    }

    /// The scheme a scenario's own platform and gangway modes describe.
    pub fn of(scenario: &Scenario) -> Scheme {
        match (scenario.platform, scenario.gangway) {
            (PlatformMode::Locked, GangwayMode::Frozen) => Scheme::None,
            (PlatformMode::Level | PlatformMode::Hold, GangwayMode::Frozen) => Scheme::PlatformOnly,
            (PlatformMode::Locked, GangwayMode::Track) => Scheme::GangwayOnly,
            (PlatformMode::Level | PlatformMode::Hold, GangwayMode::Track) => Scheme::Full,
        }
    }
}

/// A scenario that cannot be run.
#[derive(Debug, Error, PartialEq)]
pub enum RunError {
    #[error("at t = {t} s: the landing point is out of reach: {reason}")]
    OutOfReach { t: f64, reason: String },
    #[error("at t = {t} s, scheme `{scheme}`: {source}")]
    Unsolvable { t: f64, scheme: &'static str, source: SolveError },
    /// A value of a sample came out NaN or infinite: the time, the scheme and the quantity (a
    /// time-series column's name).
    #[error("at t = {t} s, scheme `{scheme}`: `{quantity}` is not finite: the scenario's motion is too extreme to run")]
    NonFinite { t: f64, scheme: &'static str, quantity: &'static str },
}

/// A command that had to be limited at one sample.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Limit {
    /// l5 held at l5_min.
    TelescopeShortest,
    /// l5 held at l5_max.
    TelescopeLongest,
    /// The person held at the tip (l_pp = l5).
    PersonAtTip,
    /// The levelling reduced to keep every leg in its stroke.
    LegStroke,
    /// γ held at gamma_min.
    SlewLowest,
    /// γ held at gamma_max.
    SlewHighest,
    /// α held at alpha_min.
    LuffLowest,
    /// α held at alpha_max.
    LuffHighest,
    /// The hexapod's hold reduced (towards its pose at rest) to keep every leg in its stroke.
    HoldStroke,
}

impl Limit {
    /// Every limit, in the order [`Limits::iter`] gives them.
    pub const ALL: [Limit; 9] = [
        Limit::TelescopeShortest,
        Limit::TelescopeLongest,
        Limit::PersonAtTip,
        Limit::LegStroke,
        Limit::SlewLowest,
        Limit::SlewHighest,
        Limit::LuffLowest,
        Limit::LuffHighest,
        Limit::HoldStroke,
    ];

    /// How the summary names the limit.
    pub fn name(self) -> &'static str {
        match self {
            Limit::TelescopeShortest => "l5 at l5_min",
            Limit::TelescopeLongest => "l5 at l5_max",
            Limit::PersonAtTip => "person held at the tip (l_pp = l5)",
            Limit::LegStroke => "levelling reduced to keep the legs in their strokes",
            Limit::SlewLowest => "gamma at gamma_min",
            Limit::SlewHighest => "gamma at gamma_max",
            Limit::LuffLowest => "alpha at alpha_min",
            Limit::LuffHighest => "alpha at alpha_max",
            Limit::HoldStroke => "hold reduced to keep the legs in their strokes",
        }
    }

    fn bit(self) -> u16 {
        1 << self as u16
    }
}

/// The set of limits applied at one sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Limits(u16);

impl Limits {
    /// No limit applied.
    pub const NONE: Limits = Limits(0);

    pub fn insert(&mut self, limit: Limit) {
        self.0 |= limit.bit();
    }

    pub fn contains(self, limit: Limit) -> bool {
        self.0 & limit.bit() != 0
    }

    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The limits in the set, in the order of [`Limit::ALL`].
    pub fn iter(self) -> impl Iterator<Item = Limit> {
        Limit::ALL.into_iter().filter(move |limit| self.contains(*limit))
    }
}

/// One time step of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub state: State,
    /// Every actuator force, when the run computes them ([`run_with_forces`]; the comparison
    /// schemes need only the tip).
    pub forces: Option<Forces>,
    /// Tip position minus landing point, in W (m).
    pub tip_error: Vector3<f64>,
    /// The limits applied at this sample.
    pub limits: Limits,
}

/// The landing point in the world (m) with its derivatives on jets, at time `t` (s).
fn landing_point<S: Timed>(scenario: &Scenario, deck_position: &Vector3<S>, deck_rotation: &Matrix3<S>, t: f64) -> Vector3<S> {
    let position = Vector3::from_fn(|k, _| S::from(scenario.landing_position[k]));
    match scenario.landing_frame {
        LandingFrame::World => position,
        LandingFrame::Ship => {
            let relative = position
                + Vector3::from_fn(|k, _| {
                    let Trajectory { value, rate, acceleration } = Trajectory::from(scenario.landing_motion[k].at(t));
                    S::timed(value, rate, acceleration)
                });
            deck_position + deck_rotation * relative
        }
    }
}

/// Runs several schemes over the scenario in one pass through time (the ship's and the landing
/// point's motion computed once per step) on time jets, solving every state for its forces;
/// calls `sample` with each scheme's index in `schemes` at every step, in time order.
pub fn run_with_forces(scenario: &Scenario, machine: &Machine, schemes: &[Scheme], sample: impl FnMut(usize, &Sample)) -> Result<(), RunError> {
    pass::<Jet>(scenario, machine, schemes, Output::ForcesAndTip, sample)
}

/// Runs several schemes like [`run_with_forces`], but only their kinematics, on plain numbers:
/// the samples' tip errors and limits are the same, their states carry no platform or joint
/// rates (zeros), which only the forces need, and they have no forces.
pub fn run_kinematics(scenario: &Scenario, machine: &Machine, schemes: &[Scheme], sample: impl FnMut(usize, &Sample)) -> Result<(), RunError> {
    pass::<f64>(scenario, machine, schemes, Output::TipOnly, sample)
}

/// What a pass computes at each sample.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Output {
    /// Every force and the tip (on time jets).
    ForcesAndTip,
    /// The tip only.
    TipOnly,
}

/// What one scheme carries from one time step to the next.
#[derive(Clone, Copy, Default)]
struct SchemeMemory {
    /// The joints γ, α, l5 (rad, rad, m) of the first step, which a frozen gangway keeps.
    frozen: Option<[f64; 3]>,
    /// The slew angle of the step before (rad), which γ continues from across ±π.
    previous_gamma: Option<f64>,
}

/// The deck and the landing point as the controller knows them at one time step, from the
/// motion reference unit's held report.
struct Sensed<S: Timed> {
    /// Deck origin in W (m).
    deck_position: Vector3<S>,
    /// Deck orientation `R_S` (S → W).
    deck_rotation: Matrix3<S>,
    /// Landing point in W (m): a point fixed in the world where it is; a point moving with the
    /// ship carried by the reported deck (its motion relative to the ship is known).
    landing: Vector3<S>,
    /// The top platform's origin in W (m) at h0 along the reported z_S.
    top_origin: Vector3<S>,
}

/// The ship and the landing point at one time step, shared by every scheme: the true motion,
/// and what the controller knows of it.
struct Step<S: Timed> {
    /// Step number (0 at t = 0).
    number: u64,
    /// Time (s).
    t: f64,
    deck: DeckMotion,
    /// Deck origin in W (m).
    deck_position: Vector3<S>,
    /// Deck orientation `R_S` (S → W).
    deck_rotation: Matrix3<S>,
    /// Landing point in W (m).
    landing: Vector3<S>,
    /// Platform height h0 above the deck (m).
    h: S,
    /// The top platform's origin in W (m): `h` along z_S, whatever the platform angles.
    top_origin: Vector3<S>,
    /// The deck as the motion reference unit reports it, when that is not the true motion.
    sensed: Option<Sensed<S>>,
}

impl<S: Timed> Step<S> {
    /// Step `number` of `scenario`, with the motion reference unit's held `report` (None: the
    /// controller knows the true motion).
    fn new(scenario: &Scenario, p: &Parameters, number: u64, report: Option<&Report>) -> Step<S> {
        let t = number as f64 * scenario.time_step;
        // A sea's transfer forms the deck's rotation on jets already: the same numbers.
        let (deck, rotation) = scenario.ship.deck_and_rotation(number, scenario.time_step);
        Step::on(scenario, p, number, t, deck, rotation, report)
    }

    /// Step `number` at time `t` (s) on the deck motion `deck`, with its orientation on jets
    /// when formed already, and the motion reference unit's held `report`.
    fn on(scenario: &Scenario, p: &Parameters, number: u64, t: f64, deck: DeckMotion, rotation: Option<Matrix3<Jet>>, report: Option<&Report>) -> Step<S> {
        let deck_position = deck.position_as::<S>();
        let deck_rotation = rotation.map_or_else(|| deck.rotation_as::<S>(), |r| r.map(S::from_jet));
        let landing = landing_point(scenario, &deck_position, &deck_rotation, t);
        let h = S::from(p.h0);
        let top_origin = deck_position + deck_rotation * Vector3::new(S::from(0.0), S::from(0.0), h);
        let sensed = report.map(|report| {
            let deck_position = report.deck.position_as::<S>();
            let deck_rotation = report.rotation.as_ref().map_or_else(|| report.deck.rotation_as::<S>(), |r| r.map(S::from_jet));
            let landing = match scenario.landing_frame {
                LandingFrame::World => landing,
                LandingFrame::Ship => landing_point(scenario, &deck_position, &deck_rotation, t),
            };
            let top_origin = deck_position + deck_rotation * Vector3::new(S::from(0.0), S::from(0.0), h);
            Sensed { deck_position, deck_rotation, landing, top_origin }
        });
        Step { number, t, deck, deck_position, deck_rotation, landing, h, top_origin, sensed }
    }

    /// The deck origin in W (m) as the controller knows it.
    fn sensed_position(&self) -> &Vector3<S> {
        self.sensed.as_ref().map_or(&self.deck_position, |s| &s.deck_position)
    }

    /// The deck orientation `R_S` (S → W) as the controller knows it.
    fn sensed_rotation(&self) -> &Matrix3<S> {
        self.sensed.as_ref().map_or(&self.deck_rotation, |s| &s.deck_rotation)
    }

    /// The landing point in W (m) as the controller knows it.
    fn sensed_landing(&self) -> &Vector3<S> {
        self.sensed.as_ref().map_or(&self.landing, |s| &s.landing)
    }

    /// The top platform's origin in W (m) as the controller knows it.
    fn sensed_top_origin(&self) -> &Vector3<S> {
        self.sensed.as_ref().map_or(&self.top_origin, |s| &s.top_origin)
    }
}

/// Values computed once per key within one time step (the keys compared exactly: schemes with
/// the same platform angles share them, others do not), held in place without allocating.
/// A step has two keys at most (the levelled angles and the locked ones); a fuller memo gives up
/// its last entry for the new one, which is then computed again when asked for.
struct Memo<K, V>([Option<(K, V)>; MEMO_ENTRIES]);

/// The entries a [`Memo`] holds.
const MEMO_ENTRIES: usize = 3;

impl<K: PartialEq, V> Memo<K, V> {
    fn new() -> Memo<K, V> {
        Memo(std::array::from_fn(|_| None))
    }

    fn get(&self, key: &K) -> Option<&V> {
        self.0.iter().flatten().find(|(k, _)| k == key).map(|(_, v)| v)
    }

    fn get_or_insert_with(&mut self, key: K, value: impl FnOnce() -> V) -> &V {
        let index = match self.0.iter().position(|entry| entry.as_ref().is_some_and(|(k, _)| *k == key)) {
            Some(index) => index,
            None => {
                let free = self.0.iter().position(Option::is_none).unwrap_or(MEMO_ENTRIES - 1);
                self.0[free] = Some((key, value()));
                free
            }
        };
        &self.0[index].as_ref().expect("an entry just found or stored").1
    }
}

/// A pair of platform angles (a, b) by their values, rates and accelerations (a then b).
fn motion_key<S: Timed>(a: S, b: S) -> [f64; 6] {
    let (a, b) = (a.trajectory(), b.trajectory());
    [a.value, a.rate, a.acceleration, b.value, b.rate, b.acceleration]
}

/// What the schemes of one time step share: the levelling angles, whether a pair of platform
/// angles keeps the legs in their strokes (with the 3UPU/UP's pose there), and the top
/// platform's orientation per platform motion, on the true deck and on the reported one.
struct Shared<S: Timed> {
    levelled: Option<(S, S)>,
    /// Keyed by the angles' motions ([`motion_key`]).
    strokes: Memo<[f64; 6], Stroke<S>>,
    /// Keyed by the angles' values, rates and accelerations (a then b): on the true deck.
    orientations: Memo<[f64; 6], Matrix3<S>>,
    /// The same on the reported deck (used only when it is not the true one).
    sensed_orientations: Memo<[f64; 6], Matrix3<S>>,
}

impl<S: Timed> Shared<S> {
    fn new() -> Shared<S> {
        Shared { levelled: None, strokes: Memo::new(), orientations: Memo::new(), sensed_orientations: Memo::new() }
    }

    /// The levelling angles (a, b) of the step's deck attitude as the controller knows it,
    /// computed once.
    fn levelling(&mut self, step: &Step<S>, scheme: Scheme) -> Result<(S, S), RunError> {
        if let Some(angles) = self.levelled {
            return Ok(angles);
        }
        let angles = levelling_angles(step.sensed_rotation()).ok_or(RunError::Unsolvable { t: step.t, scheme: scheme.name(), source: SolveError::DeckInverted })?;
        self.levelled = Some(angles);
        Ok(angles)
    }
}

/// Whether the platform at height h0 and angles (a, b) keeps every leg within its stroke (on
/// the hexapod with tx = ty = c = 0).
fn in_stroke<S: Timed>(machine: &Machine, a: S, b: S) -> bool {
    let p = machine.parameters();
    let within = |l: &f64| (p.leg_min..=p.leg_max).contains(l);
    match machine.kind() {
        PlatformKind::ThreeUpuUp => machine.geometry().poses(p, [p.h0, a.re(), b.re()]).lengths.iter().all(within),
        PlatformKind::Hexapod => machine.hexapod().poses(p, [0.0, 0.0, p.h0, a.re(), b.re(), 0.0]).lengths.iter().all(within),
    }
}

/// Whether the platform angles (a, b) at height h0 keep every leg within its stroke, and on the
/// 3UPU/UP the pose they give (formed once for the stroke check, the top platform's orientation
/// and the solve).
struct Stroke<S: Timed> {
    within: bool,
    pose: Option<Poses<S>>,
}

impl<S: Timed> Stroke<S> {
    fn of(machine: &Machine, step: &Step<S>, a: S, b: S) -> Stroke<S> {
        let p = machine.parameters();
        match machine.kind() {
            PlatformKind::ThreeUpuUp => {
                let pose = machine.geometry().poses(p, [step.h, a, b]);
                let within = pose.lengths.iter().all(|l| (p.leg_min..=p.leg_max).contains(&l.re()));
                Stroke { within, pose: Some(pose) }
            }
            PlatformKind::Hexapod => Stroke { within: in_stroke(machine, a, b), pose: None },
        }
    }
}

/// Whether the hexapod at coordinates `x` (tx, ty, h, a, b, c) keeps every leg within its stroke.
fn hexapod_in_stroke<S: Timed>(machine: &Machine, x: &[S; 6]) -> bool {
    let p = machine.parameters();
    machine.hexapod().poses(p, x.map(|c| c.re())).lengths.iter().all(|l| (p.leg_min..=p.leg_max).contains(l))
}

/// The hexapod's held coordinates brought back towards its pose at rest (0, 0, h0, 0, 0, 0) by
/// the largest factor (bisection) that keeps the legs in their strokes; as for the levelling,
/// the factor's own rate is left out (an approximation, reported as a saturation).
fn held_into_strokes<S: Timed>(machine: &Machine, x: [S; 6]) -> [S; 6] {
    let h0 = machine.parameters().h0;
    let scaled = |factor: f64| {
        let mut y = x.map(|c| c * factor);
        y[2] = (x[2] - h0) * factor + h0;
        y
    };
    let (mut low, mut high) = (0.0, 1.0);
    for _ in 0..40 {
        let middle = 0.5 * (low + high);
        if hexapod_in_stroke(machine, &scaled(middle)) {
            low = middle;
        } else {
            high = middle;
        }
    }
    scaled(low)
}

/// Where one scheme puts the top platform at one time step: truly, and as the controller
/// believes from the reported deck.
struct TopPlacement<S: Timed> {
    /// The platform's command for the solve.
    command: PlatformCommand,
    /// The key of the 3UPU/UP's pose under `command` in the step's [`Shared::strokes`], when
    /// formed there.
    pose: Option<[f64; 6]>,
    /// T's orientation in the world (T → W).
    rotation: Matrix3<S>,
    /// T's origin in W (m).
    origin: Vector3<S>,
    /// T's orientation in the world (T → W) on the reported deck.
    sensed_rotation: Matrix3<S>,
    /// T's origin in W (m) on the reported deck.
    sensed_origin: Vector3<S>,
}

/// The top platform under the platform mode `mode`: levelled or locked (scaled back into the
/// legs' strokes when needed), or, on the hexapod, held still in the world; the commands from
/// the reported deck, the placement on the true one and on the reported one.
fn top_placement<S: Timed>(
    mode: PlatformMode,
    scheme: Scheme,
    machine: &Machine,
    step: &Step<S>,
    shared: &mut Shared<S>,
    limits: &mut Limits,
) -> Result<TopPlacement<S>, RunError> {
    if mode == PlatformMode::Hold {
        let mut x = held_coordinates(step.sensed_position(), step.sensed_rotation(), machine.parameters().h0);
        if !hexapod_in_stroke(machine, &x) {
            limits.insert(Limit::HoldStroke);
            x = held_into_strokes(machine, x);
        }
        let [tx, ty, h, a, b, c] = x;
        let relative_rotation = rotation_zxy(c, a, b);
        let relative_origin = Vector3::new(tx, ty, h);
        let rotation = step.deck_rotation * relative_rotation;
        let origin = step.deck_position + step.deck_rotation * relative_origin;
        let (sensed_rotation, sensed_origin) = match &step.sensed {
            None => (rotation, origin),
            Some(sensed) => (sensed.deck_rotation * relative_rotation, sensed.deck_position + sensed.deck_rotation * relative_origin),
        };
        let [tx, ty, h, a, b, c] = x.map(S::trajectory);
        let command = PlatformCommand::CommandedPose { tx, ty, h, a, b, c };
        return Ok(TopPlacement { command, pose: None, rotation, origin, sensed_rotation, sensed_origin });
    }
    let (a, b, pose) = platform_angles(mode == PlatformMode::Level, scheme, machine, step, shared, limits)?;
    let rotation = top_rotation(&step.deck_rotation, &shared.strokes, &mut shared.orientations, a, b, pose);
    let sensed_rotation = match &step.sensed {
        None => rotation,
        Some(sensed) => top_rotation(&sensed.deck_rotation, &shared.strokes, &mut shared.sensed_orientations, a, b, pose),
    };
    let command = PlatformCommand::Commanded { h: step.h.trajectory(), a: a.trajectory(), b: b.trajectory() };
    Ok(TopPlacement { command, pose, rotation, origin: step.top_origin, sensed_rotation, sensed_origin: *step.sensed_top_origin() })
}

/// The platform angles (a, b) scaled back by the largest factor (bisection on the scale) that
/// keeps the legs in their strokes. The scale is taken as constant over the sample, so a
/// saturated sample's platform rates and accelerations are those of the scaled levelling,
/// without the scale's own rate: an approximation, counted and reported as a saturation.
fn scaled_into_strokes<S: Timed>(machine: &Machine, a: S, b: S) -> (S, S) {
    let (mut low, mut high) = (0.0, 1.0);
    for _ in 0..40 {
        let middle = 0.5 * (low + high);
        if in_stroke(machine, a * middle, b * middle) {
            low = middle;
        } else {
            high = middle;
        }
    }
    (a * low, b * low)
}

/// The platform angles (a, b) under `scheme`: levelled from the reported deck attitude (`levels`), or
/// locked parallel to the deck; scaled back into the legs' strokes when needed. With them the
/// key of the 3UPU/UP's pose in `shared` when it was formed for the stroke check (not for
/// scaled angles).
fn platform_angles<S: Timed>(
    levels: bool,
    scheme: Scheme,
    machine: &Machine,
    step: &Step<S>,
    shared: &mut Shared<S>,
    limits: &mut Limits,
) -> Result<(S, S, Option<[f64; 6]>), RunError> {
    let (a, b) = if levels { shared.levelling(step, scheme)? } else { (S::from(0.0), S::from(0.0)) };
    let key = motion_key(a, b);
    let stroke = shared.strokes.get_or_insert_with(key, || Stroke::of(machine, step, a, b));
    if stroke.within {
        return Ok((a, b, stroke.pose.is_some().then_some(key)));
    }
    limits.insert(Limit::LegStroke);
    let (a, b) = scaled_into_strokes(machine, a, b);
    Ok((a, b, None))
}

/// The top platform's orientation `R_S·R_ST` (T → W) for platform angles (a, b) on a deck of
/// orientation `deck_rotation` (S → W), with `R_ST` from the 3UPU/UP's pose at them when it is
/// formed (`pose`, its key in `strokes`); kept in `orientations` per angles' motion.
fn top_rotation<S: Timed>(
    deck_rotation: &Matrix3<S>,
    strokes: &Memo<[f64; 6], Stroke<S>>,
    orientations: &mut Memo<[f64; 6], Matrix3<S>>,
    a: S,
    b: S,
    pose: Option<[f64; 6]>,
) -> Matrix3<S> {
    let angles = motion_key(a, b);
    let pose = pose.and_then(|key| strokes.get(&key)).and_then(|stroke| stroke.pose.as_ref());
    *orientations.get_or_insert_with(angles, || {
        // A platform parallel to the deck (a = b = 0, still) has the deck's orientation.
        if angles == [0.0; 6] {
            *deck_rotation
        } else {
            deck_rotation * pose.map_or_else(|| rotation_xy(a, b), |pose| pose.rotation)
        }
    })
}

/// The point the gangway aims at, in T (m); for the paper's scheme in S as if T were S; both
/// from the deck and the landing point as the controller knows them.
fn aim_point<S: Timed>(scheme: Scheme, step: &Step<S>, top: &TopPlacement<S>) -> Vector3<S> {
    match scheme {
        Scheme::Paper => {
            step.sensed_rotation().transpose() * (step.sensed_landing() - step.sensed_position()) - Vector3::new(S::from(0.0), S::from(0.0), step.h)
        }
        _ => top.sensed_rotation.transpose() * (step.sensed_landing() - top.sensed_origin),
    }
}

/// The joints γ, α, l5 the scheme commands before any range is applied: the inverse kinematics
/// of `target` when tracking (and at the first step), else the frozen first step's. At the first
/// step the landing point must be within the telescope's reach; γ continues across ±π.
fn commanded_joints<S: Timed>(
    scheme: Scheme,
    p: &Parameters,
    step: &Step<S>,
    memory: &mut SchemeMemory,
    target: &Vector3<S>,
) -> Result<[Trajectory; 3], RunError> {
    let t = step.t;
    let reach = |e: ReachError| RunError::OutOfReach { t, reason: e.to_string() };
    let mut joints = match memory.frozen {
        Some(frozen) if !scheme.tracks() => frozen.map(Trajectory::at_rest),
        _ => gangway_joints(p.gangway.h_b, target).map_err(reach)?.map(S::trajectory),
    };
    if step.number == 0 {
        let l5 = joints[2].value;
        // A frozen gangway keeps its first joints, which must be reachable; a tracking one starts
        // as it goes on, its telescope held at the end of its stroke (a saturation).
        if !scheme.tracks() && !(p.l5_min..=p.l5_max).contains(&l5) {
            return Err(RunError::OutOfReach { t, reason: format!("it needs l5 = {l5:.3} m, outside [{}, {}] m", p.l5_min, p.l5_max) });
        }
        memory.frozen = Some(joints.map(|j| j.value));
        if !scheme.tracks() {
            joints = joints.map(|j| Trajectory::at_rest(j.value));
        }
    }
    // The slew angle continues across ±π instead of jumping by a turn.
    if let Some(previous) = memory.previous_gamma {
        let turns = ((previous - joints[0].value) / std::f64::consts::TAU).round();
        joints[0].value += turns * std::f64::consts::TAU;
    }
    memory.previous_gamma = Some(joints[0].value);
    Ok(joints)
}

/// Holds γ and α within their optional ranges and l5 within its stroke, held still at a limit.
fn hold_within_ranges(p: &Parameters, joints: &mut [Trajectory; 3], limits: &mut Limits) {
    let ranges = [
        (0, (p.gamma_min, p.gamma_max), Limit::SlewLowest, Limit::SlewHighest),
        (1, (p.alpha_min, p.alpha_max), Limit::LuffLowest, Limit::LuffHighest),
    ];
    for (k, (min, max), low, high) in ranges {
        if let Some(min) = min.filter(|min| joints[k].value < *min) {
            joints[k] = Trajectory::at_rest(min);
            limits.insert(low);
        }
        if let Some(max) = max.filter(|max| joints[k].value > *max) {
            joints[k] = Trajectory::at_rest(max);
            limits.insert(high);
        }
    }
    if joints[2].value < p.l5_min {
        joints[2] = Trajectory::at_rest(p.l5_min);
        limits.insert(Limit::TelescopeShortest);
    } else if joints[2].value > p.l5_max {
        joints[2] = Trajectory::at_rest(p.l5_max);
        limits.insert(Limit::TelescopeLongest);
    }
}

/// The person's distance from the pitch axis at time `t` (s), held at the tip (moving with it)
/// when their walk would take them beyond it.
fn person_on_gangway(scenario: &Scenario, t: f64, l5: Trajectory, limits: &mut Limits) -> Trajectory {
    let l_pp = scenario.person.distance(t);
    if l_pp.value > l5.value {
        limits.insert(Limit::PersonAtTip);
        return l5;
    }
    l_pp
}

/// One scheme at one time step: the platform, the gangway's aim and joints within their ranges,
/// the person, the state, its forces when asked for, and the tip's error.
fn scheme_sample<S: Timed>(
    scenario: &Scenario,
    machine: &Machine,
    scheme: Scheme,
    output: Output,
    step: &Step<S>,
    shared: &mut Shared<S>,
    memory: &mut SchemeMemory,
) -> Result<Sample, RunError> {
    let p = machine.parameters();
    let t = step.t;
    let mut limits = Limits::NONE;
    let top = top_placement(scheme.platform_mode_in(scenario), scheme, machine, step, shared, &mut limits)?;
    let target = aim_point(scheme, step, &top);
    let mut joints = commanded_joints(scheme, p, step, memory, &target)?;
    hold_within_ranges(p, &mut joints, &mut limits);
    let l_pp = person_on_gangway(scenario, t, joints[2], &mut limits);
    let state = State {
        t,
        deck: step.deck,
        platform: top.command,
        gangway: GangwayState { gamma: joints[0], alpha: joints[1], l5: joints[2], l_pp, m_pp: scenario.person.mass },
    };
    let forces = match output {
        Output::ForcesAndTip => {
            // The deck's orientation and the platform's pose as formed here, on time jets.
            let jet = |x: S| x.trajectory().jet();
            let pose = top.pose.and_then(|key| shared.strokes.get(&key)).and_then(|stroke| stroke.pose.as_ref()).map(|pose| pose.map(jet));
            let deck_rotation = step.deck_rotation.map(jet);
            let formed = Formed { deck_rotation: &deck_rotation, platform_pose: pose.as_ref() };
            Some(machine.solve_formed(&state, scenario.load, formed).map_err(|source| RunError::Unsolvable { t, scheme: scheme.name(), source })?)
        }
        Output::TipOnly => None,
    };
    let tip_in_t = tip_position(p.gangway.h_b, joints[0].value, joints[1].value, joints[2].value);
    let tip = top.origin.map(|x| x.re()) + top.rotation.map(|x| x.re()) * tip_in_t;
    let tip_error = tip - step.landing.map(|x| x.re());
    // Every number of the sample is finite (the forces are checked by the solve), or the run stops.
    let tip_columns = [("tip_error_x", tip_error.x), ("tip_error_y", tip_error.y), ("tip_error_z", tip_error.z)];
    let finite = state.all_finite() && tip_error.iter().all(|x| x.is_finite());
    if let Some((quantity, _)) = (!finite).then(|| state.inputs().chain(tip_columns).find(|(_, x)| !x.is_finite())).flatten() {
        return Err(RunError::NonFinite { t, scheme: scheme.name(), quantity });
    }
    Ok(Sample { state, forces, tip_error, limits })
}

/// One scheme's samples, with their forces, on several deck motions at the same time `t` (s),
/// instead of a run through time: `reference` as a run's first step, each of `others` as a next
/// step from it (so a frozen gangway keeps the reference's joints and the slew angle continues
/// from it). What a linearisation about a mean working state evaluates. Each deck comes with its
/// orientation on jets (`R_S`, S → W), as [`crate::sea::deck_motion_and_rotation`] gives it.
pub fn samples_on_decks(
    scenario: &Scenario,
    machine: &Machine,
    scheme: Scheme,
    t: f64,
    reference: (DeckMotion, Matrix3<Jet>),
    others: &[(DeckMotion, Matrix3<Jet>)],
) -> Result<(Sample, Vec<Sample>), RunError> {
    let p = machine.parameters();
    let mut memory = SchemeMemory::default();
    let sample_on = |number: u64, (deck, rotation): (DeckMotion, Matrix3<Jet>), memory: &mut SchemeMemory| {
        // The linearisation's decks are the controller's: an exact motion reference unit.
        let step = Step::<Jet>::on(scenario, p, number, t, deck, Some(rotation), None);
        scheme_sample(scenario, machine, scheme, Output::ForcesAndTip, &step, &mut Shared::new(), memory)
    };
    let first = sample_on(0, reference, &mut memory)?;
    let rest = others.iter().map(|deck| sample_on(1, *deck, &mut memory.clone())).collect::<Result<Vec<_>, _>>()?;
    Ok((first, rest))
}

/// [`run_with_forces`] on jets (`S = Jet`) or [`run_kinematics`] on plain numbers (`S = f64`).
fn pass<S: Timed>(
    scenario: &Scenario,
    machine: &Machine,
    schemes: &[Scheme],
    output: Output,
    mut sample: impl FnMut(usize, &Sample),
) -> Result<(), RunError> {
    let mut memories = vec![SchemeMemory::default(); schemes.len()];
    let mut sensor = Sensor::new(&scenario.sensing);
    for number in 0..=scenario.steps {
        let report = sensor.report(&scenario.ship, scenario.time_step, number);
        let step = Step::<S>::new(scenario, machine.parameters(), number, report);
        let mut shared = Shared::new();
        for (index, (&scheme, memory)) in schemes.iter().zip(memories.iter_mut()).enumerate() {
            let result = scheme_sample(scenario, machine, scheme, output, &step, &mut shared, memory)?;
            sample(index, &result);
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_limit_set_holds_each_limit_once_and_lists_them_in_the_order_of_all() {
        let mut limits = Limits::NONE;
        assert!(limits.is_empty());
        for limit in [Limit::LuffHighest, Limit::LegStroke, Limit::LuffHighest, Limit::TelescopeShortest] {
            limits.insert(limit);
        }
        assert!(limits.contains(Limit::LegStroke) && !limits.contains(Limit::PersonAtTip));
        assert_eq!(limits.iter().collect::<Vec<_>>(), [Limit::TelescopeShortest, Limit::LegStroke, Limit::LuffHighest]);
        let every = Limit::ALL.into_iter().fold(Limits::NONE, |mut set, limit| {
            set.insert(limit);
            set
        });
        assert_eq!(every.iter().collect::<Vec<_>>(), Limit::ALL);
    }
}
