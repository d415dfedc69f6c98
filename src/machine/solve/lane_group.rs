//! The states of one group of SIMD lanes, wherever they are kept: [`LANES`] states of a slice
//! (each lane's numbers gathered from its state), or [`LANES`] consecutive states of columns
//! (each number's lanes loaded as they lie, side by side). The batched solve reads its states
//! through [`LaneGroup`] only, so both forms run the same formulas on the same numbers.

use std::borrow::Cow;

use nalgebra::{SimdPartialOrd, SimdValue};

use super::state_columns::{Column, StateColumns};
use super::state::{PlatformCommand, State};
use crate::machine::gangway_dynamics::GangwayState;
use crate::machine::parameters::Parameters;
use crate::math::{finite_on_lanes, gathered, lanes_of_mask, LaneJet, Lanes, LANES};

/// The numbers of [`LANES`] states, lane k state k's.
pub(super) trait LaneGroup {
    /// Deck coordinate `i` of every lane (surge, sway, heave in m, roll, pitch, yaw in rad, of S
    /// in W, for i = 0 to 5), with its rate and acceleration.
    fn deck_coordinate(&self, i: usize) -> LaneJet;
    /// The gangway's joint `i` of every lane (γ, α in rad, l5, l_pp in m, for i = 0 to 3): its
    /// value, rate and acceleration.
    fn joint(&self, i: usize) -> [Lanes; 3];
    /// The person's mass of every lane (kg).
    fn person_mass(&self) -> Lanes;
    /// Lane `k`'s platform command.
    fn command(&self, k: usize) -> PlatformCommand;
    /// Lane `k`'s time (s).
    fn time(&self, k: usize) -> f64;
    /// Lane `k`'s luff rate α̇ (rad/s).
    fn luff_rate(&self, k: usize) -> f64;
    /// Lane `k`'s gangway: joints and person.
    fn gangway(&self, k: usize) -> GangwayState;
    /// Lane `k`'s whole state, for the checks that name a refusal.
    fn state(&self, k: usize) -> Cow<'_, State>;
}

impl LaneGroup for [&State; LANES] {
    #[inline(always)]
    fn deck_coordinate(&self, i: usize) -> LaneJet {
        let deck = |k: usize| &self[k].deck;
        LaneJet::new(gathered(|k| deck(k).pose[i]), gathered(|k| deck(k).rate[i]), gathered(|k| deck(k).acceleration[i]))
    }

    #[inline(always)]
    fn joint(&self, i: usize) -> [Lanes; 3] {
        let joints = self.map(|s| s.gangway.joints()[i]);
        [gathered(|k| joints[k].value), gathered(|k| joints[k].rate), gathered(|k| joints[k].acceleration)]
    }

    fn person_mass(&self) -> Lanes {
        gathered(|k| self[k].gangway.m_pp)
    }

    fn command(&self, k: usize) -> PlatformCommand {
        self[k].platform
    }

    fn time(&self, k: usize) -> f64 {
        self[k].t
    }

    fn luff_rate(&self, k: usize) -> f64 {
        self[k].gangway.alpha.rate
    }

    fn gangway(&self, k: usize) -> GangwayState {
        self[k].gangway
    }

    fn state(&self, k: usize) -> Cow<'_, State> {
        Cow::Borrowed(self[k])
    }
}

/// [`LANES`] consecutive states of columns: states `first` to `first + LANES − 1`.
pub(super) struct ColumnRows<'c, 'a> {
    pub columns: &'c StateColumns<'a>,
    pub first: usize,
}

impl ColumnRows<'_, '_> {
    /// `column`'s lanes: its values of the group's states as they lie (one load), or its one
    /// value on every lane.
    #[inline(always)]
    fn lanes(&self, column: &Column) -> Lanes {
        match column {
            Column::Each(values) => {
                let lanes: [f64; LANES] = values[self.first..self.first + LANES].try_into().expect("a group's states");
                Lanes::from(lanes)
            }
            Column::All(value) => Lanes::splat(*value),
        }
    }

    /// Whether every state of the group passes the checks of its own numbers, as
    /// `Machine::check_ranges` makes them one by one (every number finite, the telescope within
    /// [l5_min, l5_max], the person on the gangway with a mass that is not negative), in a few
    /// vector operations: when not, each state is checked on its own, which names its refusal.
    /// `numbers` are every column of the states ([`StateColumns::columns_by_name`]'s).
    pub fn all_in_range(&self, numbers: &[Column], p: &Parameters) -> bool {
        assert!(numbers.len() <= MOST_NUMBERS, "a state's numbers");
        let zero = Lanes::splat(0.0);
        let mut lanes = [zero; MOST_NUMBERS];
        for (lane, column) in lanes.iter_mut().zip(numbers) {
            *lane = self.lanes(column);
        }
        let finite = finite_on_lanes(&lanes[..numbers.len()]);
        let g = &self.columns.gangway;
        let (l5, l_pp, m_pp) = (self.lanes(&g.l5.value), self.lanes(&g.l_pp.value), self.lanes(&g.m_pp));
        let within = l5.simd_ge(Lanes::splat(p.l5_min)) & l5.simd_le(Lanes::splat(p.l5_max)) & l_pp.simd_ge(zero) & l_pp.simd_le(l5) & m_pp.simd_ge(zero);
        let within = lanes_of_mask(within);
        (0..LANES).all(|k| finite[k] && within[k])
    }
}

/// The most numbers a state has: `t`, the deck's 18, the hexapod's 18 commanded, the gangway's
/// 12 and m_pp.
const MOST_NUMBERS: usize = 50;

impl LaneGroup for ColumnRows<'_, '_> {
    #[inline(always)]
    fn deck_coordinate(&self, i: usize) -> LaneJet {
        let d = &self.columns.deck;
        LaneJet::new(self.lanes(&d.pose[i]), self.lanes(&d.rate[i]), self.lanes(&d.acceleration[i]))
    }

    #[inline(always)]
    fn joint(&self, i: usize) -> [Lanes; 3] {
        let g = &self.columns.gangway;
        let joint = [&g.gamma, &g.alpha, &g.l5, &g.l_pp][i];
        [self.lanes(&joint.value), self.lanes(&joint.rate), self.lanes(&joint.acceleration)]
    }

    fn person_mass(&self) -> Lanes {
        self.lanes(&self.columns.gangway.m_pp)
    }

    fn command(&self, k: usize) -> PlatformCommand {
        self.columns.command(self.first + k)
    }

    fn time(&self, k: usize) -> f64 {
        self.columns.t.at(self.first + k)
    }

    fn luff_rate(&self, k: usize) -> f64 {
        self.columns.gangway.alpha.rate.at(self.first + k)
    }

    fn gangway(&self, k: usize) -> GangwayState {
        self.columns.gangway_state(self.first + k)
    }

    fn state(&self, k: usize) -> Cow<'_, State> {
        Cow::Owned(self.columns.state(self.first + k))
    }
}
