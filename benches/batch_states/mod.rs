//! The states and machines the solve's benchmarks take: criterion's (`benches/solve.rs`) and the
//! fastest-of-many timing (`examples/solve_fastest.rs`), so that both time the same work.

use gangway::machine::PlatformKind;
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
