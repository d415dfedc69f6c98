//! The states and machines the solve's benchmarks take: criterion's (`benches/solve.rs`) and the
//! fastest-of-many timing (`examples/solve_fastest.rs`), so that both time the same work.

use gangway::machine::{Column, DeckColumns, GangwayColumns, PlatformColumns, PlatformKind, StateColumns, TrajectoryColumns};
use gangway::{DeckMotion, GangwayState, Machine, Parameters, PlatformCommand, State};

/// One state of the default machine: the deck moving in all six coordinates, the platform
/// levelled at h = 0.65 m, the gangway slewing, luffing and telescoping with a person of 80 kg.
pub fn state() -> State {
    State {
        t: 0.0,
        deck: DeckMotion {
            pose: [0.3, -0.2, 0.8, 0.06, -0.03, 0.2],
            rate: [0.2, 0.1, 0.5, 0.05, 0.04, 0.01],
            acceleration: [0.1, -0.2, 0.9, -0.1, 0.05, 0.0],
        },
        platform: PlatformCommand::Level { h: [0.65, 0.0, 0.0].into() },
        gangway: GangwayState {
            gamma: [0.3, 0.05, -0.02].into(),
            alpha: [0.1, -0.03, 0.04].into(),
            l5: [2.2, 0.1, -0.05].into(),
            l_pp: [1.1, 0.8, 0.0].into(),
            m_pp: 80.0,
        },
    }
}

/// 1024 different states 0.05 s apart: [`state`] with the deck's pose (m, rad), the slew (rad)
/// and the person's place on the gangway (m) following a sea state's slow sinusoids, every leg
/// of the default machine within its stroke.
pub fn sea_states() -> Vec<State> {
    (0..1024)
        .map(|k| {
            let t = k as f64 * 0.05;
            let mut s = state();
            s.t = t;
            s.deck.pose = [0.3 * t.sin(), 0.1 * t.cos(), 0.8 * (0.5 * t).sin(), 0.05 * (0.7 * t).sin(), 0.03 * (0.9 * t).cos(), 0.2];
            s.gangway.gamma.value = 0.3 + 0.1 * t.sin();
            s.gangway.l_pp.value = 1.0 + 0.5 * (0.3 * t).sin();
            s
        })
        .collect()
}

/// The hexapod of `models/scenarios/transfer-hexapod.toml`.
pub fn hexapod() -> Machine {
    Machine::new(Parameters { platform_kind: PlatformKind::Hexapod, h0: 1.2, leg_min: 0.40, leg_max: 2.05, ..Parameters::default() })
}

/// `states` with the hexapod holding T still, on half the sea's motion (within its strokes).
pub fn held(states: &[State]) -> Vec<State> {
    states.iter().map(|s| State { platform: PlatformCommand::Hold, deck: DeckMotion { pose: s.deck.pose.map(|x| 0.5 * x), ..s.deck }, ..*s }).collect()
}

/// States side by side, one column for each of their numbers, as a table of states holds them
/// ([`side_by_side`]): `t`, the deck's pose, rates and accelerations, the platform's height h
/// with its rate and acceleration when levelled (none for a held platform), the gangway's γ, α,
/// l5, l_pp (each with both derivatives) and m_pp.
pub struct SideBySide {
    values: Vec<Vec<f64>>,
    levelled: bool,
}

/// `states` side by side: every one of them levelled, or every one held.
pub fn side_by_side(states: &[State]) -> SideBySide {
    let levelled = matches!(states[0].platform, PlatformCommand::Level { .. });
    let numbers = |s: &State| {
        let d = &s.deck;
        let mut row = vec![s.t];
        row.extend(d.pose.iter().chain(&d.rate).chain(&d.acceleration));
        match s.platform {
            PlatformCommand::Level { h } if levelled => row.extend(h.to_array()),
            PlatformCommand::Hold if !levelled => {}
            _ => panic!("states levelled or held, all alike"),
        }
        let g = &s.gangway;
        row.extend([g.gamma, g.alpha, g.l5, g.l_pp].iter().flat_map(|j| j.to_array()));
        row.push(g.m_pp);
        row
    };
    let rows: Vec<Vec<f64>> = states.iter().map(numbers).collect();
    SideBySide { values: (0..rows[0].len()).map(|j| rows.iter().map(|row| row[j]).collect()).collect(), levelled }
}

impl SideBySide {
    /// The batch of the states.
    pub fn columns(&self) -> StateColumns<'_> {
        let each = |j: usize| Column::Each(&self.values[j]);
        let trajectory = |j: usize| TrajectoryColumns { value: each(j), rate: each(j + 1), acceleration: each(j + 2) };
        let deck = DeckColumns { pose: std::array::from_fn(|k| each(1 + k)), rate: std::array::from_fn(|k| each(7 + k)), acceleration: std::array::from_fn(|k| each(13 + k)) };
        let (platform, first) = match self.levelled {
            true => (PlatformColumns::Level { h: trajectory(19) }, 22),
            false => (PlatformColumns::Hold, 19),
        };
        let gangway = GangwayColumns { gamma: trajectory(first), alpha: trajectory(first + 3), l5: trajectory(first + 6), l_pp: trajectory(first + 9), m_pp: each(first + 12) };
        StateColumns { rows: self.values[0].len(), t: each(0), deck, platform, gangway }
    }
}
