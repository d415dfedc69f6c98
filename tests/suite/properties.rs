//! Property tests of the solver's invariants on random states within docs/model.md's ranges
//! (strategies in tests/common/documented_ranges.rs), for both platform kinds:
//!
//! - finite or refused: a state is solved to forces that are all finite, or refused because a
//!   leg is beyond its stroke, and then for the first leg that forward kinematics finds beyond it;
//! - Newton–Euler: the virtual-work leg forces on a moving deck agree to round-off with the
//!   Newton–Euler solutions of tests/common/newton_euler.rs and hexapod_newton_euler.rs;
//! - power balance on a moving deck: the actuators' power plus the deck's power (from the base
//!   joints' reactions of the Newton–Euler solution) is the rate of the world-frame energy of
//!   every body.
//!
//! proptest shrinks a failing state to a small counterexample and prints it; its seed is kept in
//! tests/suite/properties.proptest-regressions and replayed first on the next run (commit that file
//! when it holds a real failure). `cargo test --test suite properties::`.


use crate::newton_euler;

use crate::hexapod_newton_euler;

use crate::forward_kinematics;

use crate::independent;

use crate::load_models;

use crate::machine_trajectory;

use crate::platform_energy;

use crate::documented_ranges;

use std::sync::atomic::{AtomicUsize, Ordering};

use gangway::machine::PlatformKind;
use gangway::{Forces, LoadModel, Machine, Parameters, PlatformCommand, SolveError, State};
use machine_trajectory::MachineTrajectory;
use nalgebra::{Matrix3, Vector3};
use num_dual::{Dual, Dual64};
use platform_energy::Joints;
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, TestCaseError};

/// `cases` random states a property (or `PROPTEST_CASES` when set, for a longer run), a
/// failure's seed kept beside this file; `PROPTEST_RNG_SEED` fixes the random seed.
fn config(cases: u32) -> Config {
    let defaults = Config::default();
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() { defaults.cases } else { cases },
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("proptest-regressions"))),
        ..defaults
    }
}

fn hexapod() -> Parameters {
    Parameters { platform_kind: PlatformKind::Hexapod, ..Parameters::default() }
}

/// The legs' joints of the machine's platform kind (B_i in S, T_i in T).
fn joints(p: &Parameters) -> Vec<Joints> {
    match p.platform_kind {
        PlatformKind::ThreeUpuUp => platform_energy::three_legs(p),
        PlatformKind::Hexapod => {
            let layout = hexapod_newton_euler::Hexapod::from(p);
            platform_energy::six_legs(p, (0..6).map(|i| hexapod_newton_euler::joint_angles(&layout, i)))
        }
    }
}

/// T's six coordinates (tx, ty, h, a, b, c) relative to the deck for `state`, each as [value,
/// rate, acceleration], from docs/model.md's definitions (levelling on hyper-dual time), or
/// `None` when the hexapod holds T in the world.
fn coordinates(state: &State) -> Option<[[f64; 3]; 6]> {
    let rest = [0.0; 3];
    match state.platform {
        PlatformCommand::Level { h } => {
            let [h, a, b] = load_models::levelled(&state.deck, h.to_array());
            Some([rest, rest, h, a, b, rest])
        }
        PlatformCommand::Commanded { h, a, b } => Some([rest, rest, h.to_array(), a.to_array(), b.to_array(), rest]),
        PlatformCommand::CommandedPose { tx, ty, h, a, b, c } => Some([tx, ty, h, a, b, c].map(|x| x.to_array())),
        PlatformCommand::Hold => None,
    }
}

/// Each leg's length joint to joint (m) by forward kinematics in W.
fn leg_lengths(p: &Parameters, state: &State) -> Vec<f64> {
    let (deck_origin, deck_rotation) = forward_kinematics::deck_pose(&state.deck.pose);
    let (top_origin, top_rotation) = match coordinates(state) {
        Some(x) => forward_kinematics::hexapod_top_pose(&state.deck.pose, &x.map(|c| c[0])),
        None => (Vector3::new(0.0, 0.0, p.h0), Matrix3::identity()),
    };
    joints(p).iter().map(|(base, top)| ((top_origin + top_rotation * top) - (deck_origin + deck_rotation * base)).norm()).collect()
}

/// How many states of a property were solved and how many refused.
#[derive(Default)]
struct Outcomes {
    solved: AtomicUsize,
    refused: AtomicUsize,
}

impl Outcomes {
    /// Both outcomes came often enough for the property to test each: a quarter of the `cases`
    /// solved, a sixteenth refused.
    fn assert_both_tested(self, cases: usize) {
        let (solved, refused) = (self.solved.into_inner(), self.refused.into_inner());
        assert!(4 * solved >= cases && 16 * refused >= cases, "{solved} solved and {refused} refused of {cases} states: the property tests little");
    }
}

/// The property "finite or refused by a leg's stroke" for one state.
fn finite_or_beyond_a_stroke(machine: &Machine, state: &State, load: LoadModel, outcomes: &Outcomes) -> Result<(), TestCaseError> {
    let p = machine.parameters();
    let lengths = leg_lengths(p, state);
    let within = |l: &f64| (p.leg_min..=p.leg_max).contains(l);
    // A leg within round-off of a stroke's end may fall either side of it.
    let decided = lengths.iter().all(|l| (l - p.leg_min).abs() > 1e-12 && (l - p.leg_max).abs() > 1e-12);
    match machine.solve(state, load) {
        Ok(forces) => {
            prop_assert_eq!(forces.first_non_finite(), None, "solved to a number that is not finite");
            prop_assert!(!decided || lengths.iter().all(within), "solved with a leg beyond its stroke: {lengths:?}");
            for (got, expected) in forces.leg_lengths.iter().zip(&lengths) {
                prop_assert!((got - expected).abs() <= 1e-12, "leg lengths {:?} vs forward kinematics {lengths:?}", forces.leg_lengths);
            }
            outcomes.solved.fetch_add(1, Ordering::Relaxed);
        }
        Err(SolveError::LegOutOfStroke { leg, length, .. }) => {
            outcomes.refused.fetch_add(1, Ordering::Relaxed);
            let first = lengths.iter().position(|l| !within(l));
            prop_assert!(!decided || first == Some(leg - 1), "refused for leg {leg}, forward kinematics gives {lengths:?}");
            prop_assert!((length - lengths[leg - 1]).abs() <= 1e-12, "leg {leg} is {length} m, forward kinematics {}", lengths[leg - 1]);
        }
        Err(e) => prop_assert!(false, "refused for a reason that is not the machine's: {e}"),
    }
    Ok(())
}

#[test]
fn random_states_within_the_documented_ranges_solve_to_finite_forces_or_name_the_leg_beyond_its_stroke_on_the_3upu_up() {
    // Any state in docs/model.md's ranges on the 3UPU/UP with its defaults, levelled or
    // commanded at heights across its strokes, under every load model: every output finite, or
    // refused because a leg is beyond its stroke (the first one forward kinematics finds there),
    // never anything else; and a state is refused exactly when a leg is beyond its stroke.
    let machine = Machine::new(Parameters::default());
    let (config, outcomes) = (config(256), Outcomes::default());
    let cases = config.cases as usize;
    proptest!(config, |((deck, platform) in documented_ranges::three_legs_on_deck(documented_ranges::ACROSS_THE_3UPU_UP_STROKES),
                              gangway in documented_ranges::gangway(machine.parameters()),
                              load in documented_ranges::load_model())| {
        finite_or_beyond_a_stroke(&machine, &State { t: 0.0, deck, platform, gangway }, load, &outcomes)?;
    });
    outcomes.assert_both_tested(cases);
}

#[test]
fn random_states_within_the_documented_ranges_solve_to_finite_forces_or_name_the_leg_beyond_its_stroke_on_the_hexapod() {
    // The same on the hexapod with its defaults, levelled, commanded in six coordinates, or
    // holding T still in the world on a deck that heaves, rolls and yaws.
    let machine = Machine::new(hexapod());
    let (config, outcomes) = (config(256), Outcomes::default());
    let cases = config.cases as usize;
    proptest!(config, |((deck, platform) in documented_ranges::hexapod_on_deck(documented_ranges::ACROSS_THE_HEXAPOD_STROKES, 0.05, 0.2),
                              gangway in documented_ranges::gangway(machine.parameters()),
                              load in documented_ranges::load_model())| {
        finite_or_beyond_a_stroke(&machine, &State { t: 0.0, deck, platform, gangway }, load, &outcomes)?;
    });
    outcomes.assert_both_tested(cases);
}

/// The solve of `state`; a state with a leg beyond its stroke is not one the property speaks of.
fn solve_in_stroke(machine: &Machine, state: &State, load: LoadModel) -> Result<Forces, TestCaseError> {
    match machine.solve(state, load) {
        Ok(forces) => Ok(forces),
        Err(SolveError::LegOutOfStroke { .. }) => Err(TestCaseError::reject("a leg beyond its stroke")),
        Err(e) => Err(TestCaseError::fail(format!("{e}"))),
    }
}

/// `|got_i − expected_i| ≤ tolerance·max_j |expected_j|` for every i.
fn agree(what: &str, got: &[f64], expected: &[f64], tolerance: f64) -> Result<(), TestCaseError> {
    let scale = expected.iter().map(|x| x.abs()).fold(0.0, f64::max);
    for (i, (a, b)) in got.iter().zip(expected).enumerate() {
        prop_assert!((a - b).abs() <= tolerance * scale, "{what}[{i}]: {a} vs {b}, {got:?} vs {expected:?}");
    }
    Ok(())
}

#[test]
fn virtual_work_leg_forces_match_newton_euler_on_random_moving_decks_on_the_3upu_up() {
    // A deck moving in six degrees of freedom, the platform levelled or commanded and moving,
    // the gangway moving under a person, every load model, the platform's masses varied:
    // the solver's leg forces and the legs' rates are the Newton–Euler solution's (given the
    // load the solve reports) to round-off; the static and equivalent-cog loads are their
    // definitions (tests/common/load_models.rs).
    proptest!(config(256), |(p in documented_ranges::parameters(PlatformKind::ThreeUpuUp),
                              (deck, platform) in documented_ranges::three_legs_on_deck(documented_ranges::NEAR_REST),
                              gangway in documented_ranges::gangway(&Parameters::default()),
                              load in documented_ranges::load_model())| {
        let machine = Machine::new(p);
        let state = State { t: 0.0, deck, platform, gangway };
        let forces = solve_in_stroke(&machine, &state, load)?;
        let x = coordinates(&state).expect("the 3UPU/UP does not hold");
        let [h, a, b] = [x[2], x[3], x[4]];
        let reference = newton_euler::solve(
            &newton_euler::Geometry::from(&p),
            &newton_euler::Deck::from(&deck),
            [h[0], a[0], b[0]],
            [h[1], a[1], b[1]],
            [h[2], a[2], b[2]],
            forces.load.force.into(),
            forces.load.moment.into(),
        );
        agree("F", &forces.legs, &reference.legs, 1e-12)?;
        agree("l̇", &forces.leg_rates, &reference.leg_rates, 1e-12)?;
        let definition = match load {
            LoadModel::Full => None,
            LoadModel::EquivalentCog => Some(load_models::equivalent_cog_load(&p, &deck, [h, a, b], &gangway)),
            LoadModel::Static => Some(load_models::static_load(&p, &deck, [h, a, b], gangway.m_pp)),
        };
        if let Some(expected) = definition {
            agree("load force", forces.load.force.as_slice(), expected.force.as_slice(), 1e-12)?;
            agree("load moment", forces.load.moment.as_slice(), expected.moment.as_slice(), 1e-12)?;
        }
    });
}

#[test]
fn virtual_work_leg_forces_match_newton_euler_on_random_moving_decks_on_the_hexapod() {
    // The same on the hexapod (longer strokes, its joint angles varied), levelled, commanded in
    // six coordinates, or holding T still in the world (the reference then has T fixed in W,
    // not the solver's coordinates): leg forces and rates to round-off.
    proptest!(config(256), |(p in documented_ranges::parameters(PlatformKind::Hexapod),
                              (deck, platform) in documented_ranges::hexapod_on_deck(documented_ranges::NEAR_REST, 0.15, 0.2),
                              gangway in documented_ranges::gangway(&Parameters::default()),
                              load in documented_ranges::load_model())| {
        let machine = Machine::new(p);
        let state = State { t: 0.0, deck, platform, gangway };
        let forces = solve_in_stroke(&machine, &state, load)?;
        let top = match coordinates(&state) {
            Some(x) => hexapod_newton_euler::Top::InDeck { x: x.map(|c| c[0]), x_d: x.map(|c| c[1]), x_dd: x.map(|c| c[2]) },
            None => hexapod_newton_euler::Top::HeldInWorld { h0: p.h0 },
        };
        let reference = hexapod_newton_euler::solve(
            &hexapod_newton_euler::Hexapod::from(&p),
            &hexapod_newton_euler::Deck::from(&deck),
            &top,
            forces.load.force.into(),
            forces.load.moment.into(),
        );
        agree("F_leg", &forces.legs, &reference.legs, 1e-11)?;
        agree("l̇_leg", &forces.leg_rates, &reference.leg_rates, 1e-12)?;
    });
}

/// d(T + V)/dt (W) of every body in W at time `t` (s) along `trajectory`: the top platform and
/// the legs (tests/common/platform_energy.rs), the gangway and the person
/// (tests/common/gangway_energy.rs) carried on T; exact, by a dual number in time.
fn energy_rate(p: &Parameters, trajectory: &MachineTrajectory, t: f64) -> f64 {
    let time = Dual64::new(t, 1.0);
    // Positions on time τ = t + ε₁ + ε₂ with ε₁ (outer) giving velocities and ε₂ (inner) their rates.
    let moving = Dual::new(time, Dual64::from(1.0));
    let platform = platform_energy::energy(p, &joints(p), &trajectory.deck_pose(moving), &trajectory.top_pose(moving));
    let (zero, one) = (Dual64::from(0.0), Dual64::from(1.0));
    let q: [Dual64; 11] = std::array::from_fn(|k| if k < 4 { trajectory.joints[k].at(time) } else if k == 10 { time } else { zero });
    let qd: [Dual64; 11] = std::array::from_fn(|k| if k < 4 { trajectory.joints[k].rate_at(time) } else if k == 10 { one } else { zero });
    let gangway = independent::kinetic_energy(&p.gangway, trajectory, trajectory.m_pp, &q, &qd)
        + independent::potential_energy(&p.gangway, trajectory, trajectory.m_pp, [0.0, 0.0, -p.g], &q);
    (platform + gangway).eps
}

/// The power balance at time `t` along `trajectory`: Σ F_i·l̇_i + T1·γ̇ + T2·α̇ + F5·l̇5 + F_pp·l̇_pp
/// + P_deck = d(T + V)/dt within `tolerance` of the largest term.
fn power_balance(p: &Parameters, trajectory: &MachineTrajectory, t: f64, reference_legs: impl Fn(&Forces) -> (Vec<f64>, f64), tolerance: f64) -> Result<(), TestCaseError> {
    let machine = Machine::new(*p);
    let state = trajectory.state(t);
    let forces = solve_in_stroke(&machine, &state, LoadModel::Full)?;
    let (leg_rates, deck_power) = reference_legs(&forces);
    let g = &state.gangway;
    let mut terms: Vec<f64> = forces.legs.iter().zip(&leg_rates).map(|(f, v)| f * v).collect();
    terms.extend([forces.T1 * g.gamma.rate, forces.T2 * g.alpha.rate, forces.F5 * g.l5.rate, forces.F_pp * g.l_pp.rate, deck_power]);
    let power: f64 = terms.iter().sum();
    let energy_rate = energy_rate(p, trajectory, t);
    let scale = terms.iter().map(|x| x.abs()).fold(energy_rate.abs(), f64::max);
    prop_assert!(
        (power - energy_rate).abs() <= tolerance * scale,
        "t = {t}: power {power} W vs dE/dt {energy_rate} W, difference {:e} of {scale} W (terms: legs, T1, T2, F5, F_pp, deck {terms:?})",
        power - energy_rate
    );
    Ok(())
}

#[test]
fn power_balance_of_the_whole_3upu_up_mechanism_holds_on_a_moving_deck() {
    // On a deck moving in six degrees of freedom the deck works on the machine through its base
    // joints and the centre chain: Σ F_i·l̇_i + T1·γ̇ + T2·α̇ + F5·l̇5 + F_pp·l̇_pp + P_deck =
    // d(T + V)/dt, with T + V the world-frame energy of the top platform, the six leg parts, the
    // gangway's bodies and the person, differentiated exactly along a smooth random motion
    // (platform levelled or commanded); P_deck from the reactions of the Newton–Euler
    // solution (the deck's forces on the legs at B_i times B_i's velocity, and what the centre
    // chain passes on to T). The actuator forces are the solver's; nothing else is.
    proptest!(config(256), |(trajectory in documented_ranges::three_leg_trajectory(), t in documented_ranges::instant())| {
        let p = Parameters::default();
        let reference = |forces: &Forces| {
            let x = trajectory.coordinate_trajectories(t).expect("the 3UPU/UP does not hold");
            let [h, a, b] = [x[2], x[3], x[4]];
            let solution = newton_euler::solve(
                &newton_euler::Geometry::from(&p),
                &newton_euler::Deck::from(&trajectory.deck_motion(t)),
                [h[0], a[0], b[0]],
                [h[1], a[1], b[1]],
                [h[2], a[2], b[2]],
                forces.load.force.into(),
                forces.load.moment.into(),
            );
            (solution.leg_rates.to_vec(), solution.deck_power)
        };
        power_balance(&p, &trajectory, t, reference, 1e-11)?;
    });
}

#[test]
fn power_balance_of_the_whole_hexapod_mechanism_holds_on_a_moving_deck() {
    // The same on the hexapod (strokes 0.35–1.2 m): levelled, commanded in six coordinates, or
    // holding T still in the world while the deck moves under it; P_deck through the six base
    // joints.
    let p = Parameters { leg_min: 0.35, leg_max: 1.2, ..hexapod() };
    proptest!(config(256), |(trajectory in documented_ranges::hexapod_trajectory(p.h0, 0.15, 0.15), t in documented_ranges::instant())| {
        let reference = |forces: &Forces| {
            let top = match trajectory.coordinate_trajectories(t) {
                Some(x) => hexapod_newton_euler::Top::InDeck { x: x.map(|c| c[0]), x_d: x.map(|c| c[1]), x_dd: x.map(|c| c[2]) },
                None => hexapod_newton_euler::Top::HeldInWorld { h0: p.h0 },
            };
            let solution = hexapod_newton_euler::solve(
                &hexapod_newton_euler::Hexapod::from(&p),
                &hexapod_newton_euler::Deck::from(&trajectory.deck_motion(t)),
                &top,
                forces.load.force.into(),
                forces.load.moment.into(),
            );
            (solution.leg_rates.to_vec(), solution.deck_power)
        };
        power_balance(&p, &trajectory, t, reference, 1e-11)?;
    });
}
