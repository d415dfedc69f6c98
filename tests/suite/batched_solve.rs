//! The batched solve against the scalar one: `Machine::solve_batch` gives, state by state, what
//! `Machine::solve` gives, to the bit (forces) and exactly (errors), on both platform kinds,
//! levelled, commanded and held, under every load model, for batches of any length (not only
//! multiples of the lane count) in which some states are refused; and the generated dynamics on
//! SIMD lanes with the scalar sine and cosine are the scalar calls to the bit.
//!
//! Bit for bit is checked through `{:?}`, which prints every f64 in its shortest round-trip form
//! (two numbers print alike exactly when their bits are equal; none here is NaN), so that a
//! force of −0 against +0 or one ulp apart is a failure.

use crate::documented_ranges;

use ::gangway::generated::gangway;
use ::gangway::machine::{Column, ColumnLengthError, DeckColumns, GangwayColumns, PlatformColumns, PlatformKind, StateColumns, TrajectoryColumns, LANES};
use ::gangway::math::EightLanes;
use ::gangway::{DeckMotion, LoadModel, Machine, Parameters, PlatformCommand, SolveError, State, Trajectory};
use std::collections::BTreeSet;

use nalgebra::{SVector, SimdComplexField};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};
use simba::simd::WideF64x4;

/// What the batch gave against what the scalar solve gives, for every state and load model, and
/// what the batches held: (states solved, states refused, refused for a leg's stroke, batches
/// with both, batches whose length is not a multiple of the lane count, groups of states side
/// by side solved from their columns, those of them with a state refused).
fn agree_state_by_state(machine: &Machine, states: &[State], tally: &mut [usize; 7], kinds: &mut BTreeSet<String>) -> Result<(), TestCaseError> {
    // A buffer of results reused as `gangway solve` reuses it, holding a longer batch's at first.
    let mut reused = Vec::new();
    machine.solve_batch_into(&[states, states].concat(), LoadModel::Static, &mut reused);
    for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
        let batched = machine.solve_batch(states, load);
        prop_assert_eq!(batched.len(), states.len());
        machine.solve_batch_into(states, load, &mut reused);
        prop_assert_eq!(format!("{reused:?}"), format!("{batched:?}"), "solve_batch_into into a used buffer under {}", load.name());
        let (mut solved, mut refused) = (0, 0);
        for (k, (state, got)) in states.iter().zip(&batched).enumerate() {
            let expected = machine.solve(state, load);
            prop_assert_eq!(format!("{got:?}"), format!("{expected:?}"), "state {} of {} under {}", k, states.len(), load.name());
            match got {
                Ok(_) => solved += 1,
                Err(e) => {
                    refused += 1;
                    tally[2] += usize::from(matches!(e, SolveError::LegOutOfStroke { .. }));
                    let kind = format!("{e:?}");
                    kinds.insert(kind[..kind.find([' ', '(', '{']).unwrap_or(kind.len())].to_string());
                }
            }
        }
        agree_side_by_side(machine, states, load, &batched, tally)?;
        tally[0] += solved;
        tally[1] += refused;
        tally[3] += usize::from(solved > 0 && refused > 0);
        tally[4] += usize::from(states.len() % LANES != 0);
    }
    Ok(())
}

/// The kinds of platform command, as [`StateColumns`] holds one per batch.
fn command_kind(command: &PlatformCommand) -> usize {
    match command {
        PlatformCommand::Level { .. } => 0,
        PlatformCommand::Commanded { .. } => 1,
        PlatformCommand::CommandedPose { .. } => 2,
        PlatformCommand::Hold => 3,
    }
}

/// Every number of `state` in a fixed order: `t`, the deck's pose, rates and accelerations, the
/// platform's tx, ty, h, a, b, c with their rates (0 where the command has none), the gangway's
/// γ, α, l5, l_pp with theirs, m_pp.
fn numbers_of(state: &State) -> Vec<f64> {
    let d = &state.deck;
    let still = Trajectory::default();
    let platform = match state.platform {
        PlatformCommand::Level { h } => [still, still, h, still, still, still],
        PlatformCommand::Commanded { h, a, b } => [still, still, h, a, b, still],
        PlatformCommand::CommandedPose { tx, ty, h, a, b, c } => [tx, ty, h, a, b, c],
        PlatformCommand::Hold => [still; 6],
    };
    let g = &state.gangway;
    let trajectories = platform.into_iter().chain([g.gamma, g.alpha, g.l5, g.l_pp]).flat_map(Trajectory::to_array);
    [state.t].into_iter().chain(d.pose).chain(d.rate).chain(d.acceleration).chain(trajectories).chain([g.m_pp]).collect()
}

/// States of one kind of command side by side, from their numbers (`values[j]` the j-th number
/// of [`numbers_of`] for every state): a number the same in every state as one value
/// ([`Column::All`]), any other as a column of its own.
fn columns_of<'a>(values: &'a [Vec<f64>], kind: usize) -> StateColumns<'a> {
    let column = |j: usize| match values[j].windows(2).all(|w| w[0].to_bits() == w[1].to_bits()) {
        true if !values[j].is_empty() => Column::All(values[j][0]),
        _ => Column::Each(&values[j]),
    };
    let trajectory = |j: usize| TrajectoryColumns { value: column(j), rate: column(j + 1), acceleration: column(j + 2) };
    let deck = DeckColumns { pose: std::array::from_fn(|i| column(1 + i)), rate: std::array::from_fn(|i| column(7 + i)), acceleration: std::array::from_fn(|i| column(13 + i)) };
    let coordinate = |i: usize| trajectory(19 + 3 * i);
    let platform = match kind {
        0 => PlatformColumns::Level { h: coordinate(2) },
        1 => PlatformColumns::Commanded { h: coordinate(2), a: coordinate(3), b: coordinate(4) },
        2 => PlatformColumns::CommandedPose { tx: coordinate(0), ty: coordinate(1), h: coordinate(2), a: coordinate(3), b: coordinate(4), c: coordinate(5) },
        _ => PlatformColumns::Hold,
    };
    let gangway = GangwayColumns { gamma: trajectory(37), alpha: trajectory(40), l5: trajectory(43), l_pp: trajectory(46), m_pp: column(49) };
    StateColumns { rows: values[0].len(), t: column(0), deck, platform, gangway }
}

/// The states of each kind of command in `states`, side by side, solved by
/// `Machine::solve_batch_columns`: state by state what `Machine::solve_batch` gave (`batched`,
/// which is the scalar solve's), and the batch's states read back from the columns are the
/// states themselves.
fn agree_side_by_side(machine: &Machine, states: &[State], load: LoadModel, batched: &[Result<::gangway::Forces, SolveError>], tally: &mut [usize; 7]) -> Result<(), TestCaseError> {
    // Every state of each kind, and those of them the batch solved (whose groups are solved
    // whole from their columns).
    let subsets = (0..8).map(|subset| {
        let (kind, only_solved) = (subset / 2, subset % 2 == 1);
        let places: Vec<usize> = (0..states.len()).filter(|&k| command_kind(&states[k].platform) == kind && (!only_solved || batched[k].is_ok())).collect();
        (kind, places)
    });
    for (kind, places) in subsets {
        if places.is_empty() {
            continue;
        }
        let rows: Vec<Vec<f64>> = places.iter().map(|&k| numbers_of(&states[k])).collect();
        let values: Vec<Vec<f64>> = (0..rows[0].len()).map(|j| rows.iter().map(|row| row[j]).collect()).collect();
        let columns = columns_of(&values, kind);
        let solved = machine.solve_batch_columns(&columns, load).expect("columns of one length");
        prop_assert_eq!(solved.len(), places.len());
        for (j, &k) in places.iter().enumerate() {
            prop_assert_eq!(format!("{:?}", columns.state(j)), format!("{:?}", states[k]), "state {} read back from its columns", k);
            prop_assert_eq!(format!("{:?}", solved[j]), format!("{:?}", batched[k]), "state {} of {} side by side under {}", k, states.len(), load.name());
        }
        // A group of consecutive states none of which the checks of its own numbers refuse is
        // solved from its columns as they lie.
        let own_numbers = |r: &&Result<::gangway::Forces, SolveError>| {
            matches!(
                r,
                Err(SolveError::NonFinite { .. }
                    | SolveError::TelescopeOutOfRange { .. }
                    | SolveError::PersonOffGangway { .. }
                    | SolveError::NegativePersonMass { .. }
                    | SolveError::NotThisPlatform { .. })
            )
        };
        for group in solved.chunks_exact(LANES).filter(|group| !group.iter().any(|r| own_numbers(&r))) {
            tally[5] += 1;
            tally[6] += usize::from(group.iter().any(Result::is_err));
        }
        // The batch's second half on its own: its states' results.
        let half = places.len() / 2;
        let rest = machine.solve_batch_columns(&columns.states_in(half..places.len()), load).expect("columns of one length");
        prop_assert_eq!(format!("{rest:?}"), format!("{:?}", &solved[half..]), "the states after {} of the batch side by side", half);
    }
    Ok(())
}

/// States every solve refuses before the platform's legs or inside the gangway, one of each
/// kind: an input that is not finite, the person off the gangway, a negative mass, a rate so
/// large that the gangway's generalized forces overflow, the luffing cylinder at its dead point
/// (α = −σ), the telescope beyond its range, a deck rolled past 90° under levelling, a deck's roll
/// rate whose square overflows the levelled angles' accelerations (a coordinate not finite from
/// finite inputs), and holding on a deck so far out that T's position overflows (refused as not
/// the 3UPU/UP's motion on that kind, and as a coordinate not finite on the hexapod, whose
/// Jacobian is then not finite either). And one that is not refused for its deck: a commanded
/// platform on the deck rolled past 90°, which the batch's quick check before the gangway does
/// not pass, so its lane takes the scalar checks, which do not refuse it.
fn refused_states(machine: &Machine, good: &State) -> Vec<State> {
    let p = machine.parameters();
    let level = PlatformCommand::Level { h: Trajectory::at_rest(p.h0) };
    let mut states = Vec::new();
    let mut s = *good;
    s.gangway.l5.value = p.l5_max + 0.5;
    states.push(s);
    let mut s = *good;
    s.platform = level;
    s.deck.pose[3] = 2.0;
    states.push(s);
    let mut s = *good;
    s.platform = PlatformCommand::Commanded { h: Trajectory::at_rest(p.h0), a: Trajectory::at_rest(0.0), b: Trajectory::at_rest(0.0) };
    s.deck.pose[3] = 2.0;
    states.push(s);
    let mut s = *good;
    s.platform = level;
    s.deck.rate[3] = 1e200;
    states.push(s);
    let mut s = *good;
    s.platform = PlatformCommand::Hold;
    s.deck.pose[0] = 1.7e308;
    s.deck.pose[1] = 1.7e308;
    s.deck.pose[5] = std::f64::consts::FRAC_PI_4;
    states.push(s);
    let mut s = *good;
    s.deck.rate[2] = f64::NAN;
    states.push(s);
    let mut s = *good;
    s.gangway.l_pp.value = s.gangway.l5.value + 0.5;
    states.push(s);
    let mut s = *good;
    s.gangway.m_pp = -1.0;
    states.push(s);
    let mut s = *good;
    s.gangway.gamma.rate = 1e200;
    states.push(s);
    let mut s = *good;
    s.gangway.alpha = Trajectory::at_rest(-machine.parameters().gangway.sigma);
    states.push(s);
    states
}

/// Random batches of 1 to 47 states (`strategy`), with the refused states of
/// [`refused_states`] put in at random places, solved batched and one by one.
fn batches_agree(machine: &Machine, strategy: impl Strategy<Value = Vec<(State, Vec<usize>)>>, cases: u32) -> ([usize; 7], BTreeSet<String>) {
    let mut runner = TestRunner::new(Config { cases, failure_persistence: None, ..Config::default() });
    let tally = std::cell::RefCell::new([0; 7]);
    let kinds = std::cell::RefCell::new(BTreeSet::new());
    runner
        .run(&strategy, |batch| {
            let mut states: Vec<State> = batch.iter().map(|(s, _)| *s).collect();
            let refused = refused_states(machine, &states[0]);
            for (k, (_, places)) in batch.iter().enumerate().take(3) {
                // Up to three of the refused states at random places in this batch.
                let extra = refused[(k + places.last().copied().unwrap_or(0)) % refused.len()];
                let at = places.first().map_or(0, |&p| p % (states.len() + 1));
                states.insert(at, extra);
            }
            agree_state_by_state(machine, &states, &mut tally.borrow_mut(), &mut kinds.borrow_mut())
        })
        .expect("the batched solve is the scalar solve state by state");
    (tally.into_inner(), kinds.into_inner())
}

/// A state of `deck_and_platform` with a gangway in docs/model.md's ranges, and where to put
/// refused states in its batch.
fn state_in(deck_and_platform: impl Strategy<Value = (DeckMotion, PlatformCommand)>, p: &Parameters) -> impl Strategy<Value = (State, Vec<usize>)> {
    (deck_and_platform, documented_ranges::gangway(p), any::<f64>(), proptest::collection::vec(0usize..64, 0..3))
        .prop_map(|((deck, platform), gangway, t, places)| (State { t: t % 1e3, deck, platform, gangway }, places))
}

/// The tally's seven counts each came often enough for the test to test each case, and every
/// kind of refusal in `expected` came at least once.
fn assert_every_case_came((tally, kinds): ([usize; 7], BTreeSet<String>), expected: &[&str]) {
    let missing: Vec<&&str> = expected.iter().filter(|k| !kinds.contains(**k)).collect();
    assert!(missing.is_empty(), "refusals {missing:?} never came (came: {kinds:?}): the test tests little");
    let [solved, refused, out_of_stroke, mixed, ragged, from_columns, from_columns_refused] = tally;
    assert!(solved > 200 && refused > 100 && out_of_stroke > 20 && mixed > 20 && ragged > 20, "solved {solved}, refused {refused} ({out_of_stroke} out of stroke), {mixed} mixed and {ragged} ragged batches: the test tests little");
    let whole = from_columns - from_columns_refused;
    assert!(whole > 50 && from_columns_refused > 20, "{whole} groups solved whole from their columns, {from_columns_refused} with a state refused: the test tests little");
}

#[test]
fn the_batched_solve_is_the_scalar_solve_state_by_state_on_the_3upu_up() {
    // Levelled and commanded at heights across the strokes on a deck at sea, under every load
    // model: each state's forces to the bit, each refused state's error exactly (a leg out of
    // its stroke names the same leg and length), the other states of its batch still solved.
    let machine = Machine::new(Parameters::default());
    let states = state_in(documented_ranges::three_legs_on_deck(documented_ranges::ACROSS_THE_3UPU_UP_STROKES), machine.parameters());
    let tally = batches_agree(&machine, proptest::collection::vec(states, 1..48), 64);
    assert_every_case_came(tally, &[REFUSALS_OF_BOTH, &["NotThisPlatform"]].concat());
}

/// The refusals every platform kind's batches must meet.
const REFUSALS_OF_BOTH: &[&str] = &[
    "NonFinite",
    "PersonOffGangway",
    "NegativePersonMass",
    "NonFiniteResult",
    "Gangway",
    "TelescopeOutOfRange",
    "DeckInverted",
    "LegOutOfStroke",
];

#[test]
fn the_batched_solve_is_the_scalar_solve_state_by_state_on_the_hexapod() {
    // The same on the hexapod: levelled, commanded in six coordinates, and holding T still in
    // the world.
    let machine = Machine::new(Parameters { platform_kind: PlatformKind::Hexapod, ..Parameters::default() });
    let states = state_in(documented_ranges::hexapod_on_deck(documented_ranges::ACROSS_THE_HEXAPOD_STROKES, 0.05, 0.2), machine.parameters());
    let tally = batches_agree(&machine, proptest::collection::vec(states, 1..48), 64);
    assert_every_case_came(tally, REFUSALS_OF_BOTH);
}

#[test]
fn a_column_of_another_length_is_refused_by_its_name_before_anything_is_solved() {
    let machine = Machine::new(Parameters::default());
    let state = State::still(0.65, ::gangway::GangwayState { l5: Trajectory::at_rest(2.2), l_pp: Trajectory::at_rest(1.0), m_pp: 80.0, ..Default::default() });
    let values: Vec<Vec<f64>> = numbers_of(&state).into_iter().map(|x| vec![x; 3]).collect();
    let mut columns = columns_of(&values, 0);
    assert!(matches!(columns.deck.pose[3], Column::All(_)), "a number the states share is one value");
    let (roll, short) = ([0.0, 0.01, 0.02], [0.3, 0.3]);
    columns.deck.pose[3] = Column::Each(&roll);
    assert_eq!(machine.solve_batch_columns(&columns, LoadModel::Full).map(|r| r.len()), Ok(3));
    columns.gangway.alpha.rate = Column::Each(&short);
    let mut results = vec![machine.solve(&state, LoadModel::Full)];
    let refused = machine.solve_batch_columns_into(&columns, LoadModel::Full, &mut results);
    assert_eq!(refused, Err(ColumnLengthError { column: "alpha_d", values: 2, rows: 3 }));
    assert!(results.is_empty(), "no result left from before");
    assert_eq!(refused.unwrap_err().to_string(), "column `alpha_d` has 2 values for 3 states");
    // No state at all: nothing to solve, whatever the columns that hold one value.
    columns.gangway.alpha.rate = Column::All(0.0);
    let none = [0.0; 0];
    columns.deck.pose[3] = Column::Each(&none);
    assert_eq!(machine.solve_batch_columns(&columns.states_in(0..0), LoadModel::Full).map(|r| r.len()), Ok(0));
}

#[test]
fn an_empty_batch_solves_to_nothing() {
    // No state, no result (and no lane evaluated on padding alone).
    assert!(Machine::new(Parameters::default()).solve_batch(&[], LoadModel::Full).is_empty());
}

/// `inverse_dynamics_with_sin_cos` on `N` lanes of `L`, the sines and cosines lane by lane by
/// f64's own, against the scalar `inverse_dynamics` of each lane's state: every generalized force
/// equal in its bits, on random states far from the documented ranges too.
fn generated_dynamics_on_lanes_are_the_scalar_calls<L, const N: usize>()
where
    L: nalgebra::SimdRealField<Element = f64> + Copy + From<[f64; N]>,
{
    let p = gangway::Parameters::default();
    let scalar_d = gangway::DerivedParameters::new(&p);
    let d = scalar_d.map(L::splat);
    let mut runner = TestRunner::new(Config { cases: 256, failure_persistence: None, ..Config::default() });
    let number = || -10.0..10.0f64;
    let state = (proptest::array::uniform10(number()), proptest::array::uniform10(number()), proptest::array::uniform10(number()), proptest::array::uniform4(number()));
    let groups = proptest::collection::vec(state, N);
    runner
        .run(&groups, |lanes| {
            let of_lanes = |f: &dyn Fn(usize) -> f64| L::from(std::array::from_fn(f));
            let q = SVector::<L, 10>::from_fn(|i, _| of_lanes(&|k| lanes[k].0[i]));
            let qd = SVector::<L, 10>::from_fn(|i, _| of_lanes(&|k| lanes[k].1[i]));
            let qdd = SVector::<L, 10>::from_fn(|i, _| of_lanes(&|k| lanes[k].2[i]));
            let inputs = gangway::Inputs {
                gravity_x: of_lanes(&|k| lanes[k].3[0]),
                gravity_y: of_lanes(&|k| lanes[k].3[1]),
                gravity_z: of_lanes(&|k| lanes[k].3[2]),
                m_pp: of_lanes(&|k| lanes[k].3[3].abs() * 20.0),
            };
            let by_lane = |x: L| {
                let (mut s, mut c) = (x, x);
                for k in 0..N {
                    let (sk, ck) = x.extract(k).simd_sin_cos();
                    s.replace(k, sk);
                    c.replace(k, ck);
                }
                (s, c)
            };
            let batched = gangway::inverse_dynamics_with_sin_cos(&d, &inputs, &q, &qd, &qdd, by_lane);
            for (k, lane) in lanes.iter().enumerate() {
                let scalar = gangway::inverse_dynamics(&scalar_d, &inputs.map(|x| x.extract(k)), &lane.0.into(), &lane.1.into(), &lane.2.into());
                for i in 0..10 {
                    prop_assert_eq!(batched[i].extract(k).to_bits(), scalar[i].to_bits(), "lane {} of {} force {}", k, N, i);
                }
            }
            Ok(())
        })
        .expect("every lane is its scalar call to the bit");
}

#[test]
fn generated_dynamics_on_four_lanes_with_the_scalar_sine_are_the_scalar_calls_to_the_bit() {
    generated_dynamics_on_lanes_are_the_scalar_calls::<WideF64x4, 4>();
}

#[test]
fn generated_dynamics_on_eight_lanes_with_the_scalar_sine_are_the_scalar_calls_to_the_bit() {
    // The project's eight-lane type, which the batch runs on in a build for AVX-512; on this
    // build it is tested as two halves of four, on that one as one register.
    generated_dynamics_on_lanes_are_the_scalar_calls::<EightLanes, 8>();
}
