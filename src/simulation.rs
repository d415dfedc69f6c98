//! Running a scenario: the ship moves, the platform levels (or not), the gangway tracks the
//! landing point (or not), the person walks; every actuator force and the tip's error at each
//! time step, and the compensation achieved by each scheme on the same ship motion.

use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use crate::gangway::GangwayState;
use crate::inverse_kinematics::{gangway_joints, tip_position, ReachError};
use crate::levelling::levelling_angles;
use crate::motion::{parts, rotation_xy, Jet, Timed};
use crate::scenario::{GangwayMode, LandingFrame, PlatformMode, Scenario};
use crate::solver::{Forces, Gangway, PlatformCommand, SolveError, State};

/// How the ship's motion is compensated (MODEL.md's schemes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Scheme {
    /// Platform locked, gangway frozen at its initial joints.
    None,
    /// The platform levels; the gangway is frozen.
    PlatformOnly,
    /// The platform is locked; the gangway tracks the landing point.
    GangwayOnly,
    /// The platform levels; the gangway compensates the landing point's displacement relative to
    /// the ship as if the deck were level (the paper's scheme).
    Paper,
    /// The platform levels; the gangway tracks the landing point in the real top-platform frame.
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

    fn levels(self) -> bool {
        matches!(self, Scheme::PlatformOnly | Scheme::Paper | Scheme::Full)
    }

    /// The scheme a scenario's own platform and gangway modes describe.
    pub fn of(scenario: &Scenario) -> Scheme {
        match (scenario.platform, scenario.gangway) {
            (PlatformMode::Locked, GangwayMode::Frozen) => Scheme::None,
            (PlatformMode::Level, GangwayMode::Frozen) => Scheme::PlatformOnly,
            (PlatformMode::Locked, GangwayMode::Track) => Scheme::GangwayOnly,
            (PlatformMode::Level, GangwayMode::Track) => Scheme::Full,
        }
    }
}

/// A scenario that cannot be run.
#[derive(Debug, Error, PartialEq)]
pub enum RunError {
    #[error("at t = {t} s: the landing point is out of reach: {reason}")]
    OutOfReach { t: f64, reason: String },
    #[error("at t = {t} s: {source}")]
    Unsolvable { t: f64, source: SolveError },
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
}

impl Limit {
    /// Every limit, in the order of [`Sample::limits`].
    pub const ALL: [Limit; 8] = [
        Limit::TelescopeShortest,
        Limit::TelescopeLongest,
        Limit::PersonAtTip,
        Limit::LegStroke,
        Limit::SlewLowest,
        Limit::SlewHighest,
        Limit::LuffLowest,
        Limit::LuffHighest,
    ];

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
        }
    }
}

/// One time step of a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub state: State,
    /// Every actuator force, when the run computes them (the compensation schemes other than
    /// the scenario's own need only the tip).
    pub forces: Option<Forces>,
    /// Tip position minus landing point, in W (m).
    pub tip_error: Vector3<f64>,
    /// The limits applied at this sample, in the order of [`Limit::ALL`].
    pub limits: [bool; 8],
}

/// The landing point in the world (m) with its derivatives on jets, at time `t` (s).
fn landing_point<S: Timed>(scenario: &Scenario, deck_position: &Vector3<S>, deck_rotation: &Matrix3<S>, t: f64) -> Vector3<S> {
    let position = Vector3::from_fn(|k, _| S::from(scenario.landing_position[k]));
    match scenario.landing_frame {
        LandingFrame::World => position,
        LandingFrame::Ship => {
            let relative = position
                + Vector3::from_fn(|k, _| {
                    let [value, rate, acceleration] = parts(scenario.landing_motion[k].at(t));
                    S::timed(value, rate, acceleration)
                });
            deck_position + deck_rotation * relative
        }
    }
}

/// Runs `scheme` over the scenario, calling `sample` at every time step in order; with
/// `with_forces` every state is also solved for its forces.
pub fn run(
    scenario: &Scenario,
    machine: &Gangway,
    scheme: Scheme,
    with_forces: bool,
    mut sample: impl FnMut(&Sample),
) -> Result<(), RunError> {
    run_schemes(scenario, machine, &[scheme], with_forces, |_, s| sample(s))
}

/// Runs several schemes over the scenario in one pass through time (the ship's and the landing
/// point's motion computed once per step), calling `sample` with each scheme's index in
/// `schemes` at every step. Without forces the kinematics runs on plain numbers: the samples'
/// tip errors and limits are the same, but their states carry no platform or joint rates
/// (zeros), which only the forces need.
pub fn run_schemes(
    scenario: &Scenario,
    machine: &Gangway,
    schemes: &[Scheme],
    with_forces: bool,
    sample: impl FnMut(usize, &Sample),
) -> Result<(), RunError> {
    if with_forces {
        pass::<Jet>(scenario, machine, schemes, true, sample)
    } else {
        pass::<f64>(scenario, machine, schemes, false, sample)
    }
}

/// [`run_schemes`] on jets (`S = Jet`) or plain numbers (`S = f64`).
fn pass<S: Timed>(
    scenario: &Scenario,
    machine: &Gangway,
    schemes: &[Scheme],
    with_forces: bool,
    mut sample: impl FnMut(usize, &Sample),
) -> Result<(), RunError> {
    let p = machine.parameters();
    let h_b = p.gangway.h_b;
    let mut frozen: Vec<Option<[f64; 3]>> = vec![None; schemes.len()];
    let mut previous_gamma: Vec<Option<f64>> = vec![None; schemes.len()];
    for step in 0..=scenario.steps {
        let t = step as f64 * scenario.time_step;
        let deck = scenario.deck(t);
        let (deck_position, deck_rotation) = (deck.position_as::<S>(), deck.rotation_as::<S>());
        let landing = landing_point(scenario, &deck_position, &deck_rotation, t);
        let h = S::from(p.h0);
        let top_origin = deck_position + deck_rotation * Vector3::new(S::from(0.0), S::from(0.0), h);
        let mut levelled = None;
        // Schemes with the same platform angles share the top platform's orientation.
        let mut orientations: Vec<([f64; 6], Matrix3<S>)> = Vec::with_capacity(2);
        let mut strokes: Vec<([f64; 2], bool)> = Vec::with_capacity(2);
        for (index, &scheme) in schemes.iter().enumerate() {
            let (frozen, previous_gamma) = (&mut frozen[index], &mut previous_gamma[index]);
            let mut limits = [false; 8];
            // The platform: levelled from the deck attitude, or locked parallel to the deck.
            let (mut a, mut b) = if scheme.levels() {
                match levelled {
                    Some(angles) => angles,
                    None => {
                        let angles = levelling_angles(&deck_rotation).ok_or(RunError::Unsolvable { t, source: SolveError::DeckInverted })?;
                        levelled = Some(angles);
                        angles
                    }
                }
            } else {
                (S::from(0.0), S::from(0.0))
            };
            // Keep the legs in their strokes by scaling the levelling back (bisection on the scale).
            // The scale is taken as constant over the sample, so a saturated sample's platform rates
            // and accelerations are those of the scaled levelling, without the scale's own rate:
            // an approximation, counted and reported as a saturation.
            let in_stroke = |a: S, b: S| {
                machine.geometry().poses(p, [p.h0, a.re(), b.re()]).lengths.iter().all(|l| (p.leg_min..=p.leg_max).contains(l))
            };
            // Schemes with the same platform angles share the check.
            let start = [a.re(), b.re()];
            let fits = match strokes.iter().find(|(key, _)| *key == start) {
                Some((_, fits)) => *fits,
                None => {
                    let fits = in_stroke(a, b);
                    strokes.push((start, fits));
                    fits
                }
            };
            if !fits {
                let (mut low, mut high) = (0.0, 1.0);
                for _ in 0..40 {
                    let middle = 0.5 * (low + high);
                    if in_stroke(a * middle, b * middle) {
                        low = middle;
                    } else {
                        high = middle;
                    }
                }
                (a, b) = (a * low, b * low);
                limits[3] = true;
            }
            let ([a0, a1, a2], [b0, b1, b2]) = (a.parts(), b.parts());
            let angles = [a0, a1, a2, b0, b1, b2];
            let top_rotation = match orientations.iter().find(|(key, _)| *key == angles) {
                Some((_, rotation)) => *rotation,
                None => {
                    // A platform parallel to the deck (a = b = 0, still) has the deck's orientation.
                    let rotation = if angles == [0.0; 6] { deck_rotation } else { deck_rotation * rotation_xy(a, b) };
                    orientations.push((angles, rotation));
                    rotation
                }
            };
            // The point the gangway aims at, in T (or, for the paper's scheme, in S as if T were S).
            let target = match scheme {
                Scheme::Paper => deck_rotation.transpose() * (landing - deck_position) - Vector3::new(S::from(0.0), S::from(0.0), h),
                _ => top_rotation.transpose() * (landing - top_origin),
            };
            let tracking = matches!(scheme, Scheme::GangwayOnly | Scheme::Paper | Scheme::Full);
            let reach = |e: ReachError| RunError::OutOfReach { t, reason: e.to_string() };
            let mut joints: [[f64; 3]; 3] = if tracking || frozen.is_none() {
                gangway_joints(h_b, &target).map_err(reach)?.map(S::parts)
            } else {
                frozen.expect("checked").map(|x| [x, 0.0, 0.0])
            };
            if step == 0 {
                if !(p.l5_min..=p.l5_max).contains(&joints[2][0]) {
                    return Err(RunError::OutOfReach {
                        t,
                        reason: format!("it needs l5 = {:.3} m, outside [{}, {}] m", joints[2][0], p.l5_min, p.l5_max),
                    });
                }
                *frozen = Some(joints.map(|j| j[0]));
                if !tracking {
                    joints = joints.map(|j| [j[0], 0.0, 0.0]);
                }
            }
            // The slew angle continues across ±π instead of jumping by a turn.
            if let Some(previous) = *previous_gamma {
                let turns = ((previous - joints[0][0]) / std::f64::consts::TAU).round();
                joints[0][0] += turns * std::f64::consts::TAU;
            }
            *previous_gamma = Some(joints[0][0]);
            // Optional slew and luff ranges.
            for (k, range, low, high) in [(0, (p.gamma_min, p.gamma_max), 4, 5), (1, (p.alpha_min, p.alpha_max), 6, 7)] {
                if let Some(min) = range.0.filter(|min| joints[k][0] < *min) {
                    joints[k] = [min, 0.0, 0.0];
                    limits[low] = true;
                }
                if let Some(max) = range.1.filter(|max| joints[k][0] > *max) {
                    joints[k] = [max, 0.0, 0.0];
                    limits[high] = true;
                }
            }
            if joints[2][0] < p.l5_min {
                joints[2] = [p.l5_min, 0.0, 0.0];
                limits[0] = true;
            } else if joints[2][0] > p.l5_max {
                joints[2] = [p.l5_max, 0.0, 0.0];
                limits[1] = true;
            }
            let mut l_pp = scenario.person.distance(t);
            if l_pp[0] > joints[2][0] {
                // Held at the tip, the person moves with it.
                l_pp = joints[2];
                limits[2] = true;
            }
            let state = State {
                t,
                deck,
                platform: PlatformCommand::Commanded { h: h.parts(), a: a.parts(), b: b.parts() },
                gangway: GangwayState { gamma: joints[0], alpha: joints[1], l5: joints[2], l_pp, m_pp: scenario.person.mass },
            };
            let forces = if with_forces {
                Some(machine.solve(&state, scenario.load).map_err(|source| RunError::Unsolvable { t, source })?)
            } else {
                None
            };
            let tip_in_t = tip_position(h_b, joints[0][0], joints[1][0], joints[2][0]);
            let tip = top_origin.map(|x| x.re()) + top_rotation.map(|x| x.re()) * tip_in_t;
            sample(index, &Sample { state, forces, tip_error: tip - landing.map(|x| x.re()), limits });
        }
    }
    Ok(())
}
