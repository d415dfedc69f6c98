//! States side by side (structure of arrays): one slice for each number of a [`State`], the
//! k-th state's number its k-th value, or one value every state shares. The form tables and
//! arrays of states come in (a states file's columns, NumPy arrays), solved without first being
//! made into a slice of [`State`]s by the caller ([`Machine::solve_batch_columns`]).
//!
//! [`Machine::solve_batch_columns`]: super::Machine::solve_batch_columns

use std::ops::Range;

use thiserror::Error;

use super::state::{PlatformCommand, State, GANGWAY_COORDINATES, HEXAPOD_COORDINATES, SHIP_COLUMNS, THREE_LEG_COORDINATES};
use crate::machine::deck::DeckMotion;
use crate::machine::gangway_dynamics::GangwayState;
use crate::math::Trajectory;

/// One number over a batch of states, in that number's unit: each state's own, or one value all
/// of them share (a number the table does not vary, such as a missing column's default).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Column<'a> {
    /// State k's value is `values[k]`.
    Each(&'a [f64]),
    /// Every state's value.
    All(f64),
}

impl<'a> Column<'a> {
    /// State `k`'s value (`k` below the batch's length, which [`StateColumns::check_lengths`]
    /// checks).
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        match self {
            Column::Each(values) => values[k],
            Column::All(value) => *value,
        }
    }

    /// The states `rows` of the batch.
    fn states_in(&self, rows: Range<usize>) -> Column<'a> {
        match self {
            Column::Each(values) => Column::Each(&values[rows]),
            Column::All(value) => Column::All(*value),
        }
    }
}

/// A coordinate's value, rate and acceleration over a batch of states (m, m/s, m/s² for a
/// length; rad, rad/s, rad/s² for an angle).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryColumns<'a> {
    pub value: Column<'a>,
    pub rate: Column<'a>,
    pub acceleration: Column<'a>,
}

impl<'a> TrajectoryColumns<'a> {
    /// Every state's coordinate at `value`, still: no rate, no acceleration.
    pub const fn at_rest(value: f64) -> TrajectoryColumns<'a> {
        TrajectoryColumns { value: Column::All(value), rate: Column::All(0.0), acceleration: Column::All(0.0) }
    }

    /// State `k`'s trajectory.
    #[inline]
    pub fn at(&self, k: usize) -> Trajectory {
        Trajectory::new(self.value.at(k), self.rate.at(k), self.acceleration.at(k))
    }

    /// The states `rows` of the batch.
    fn states_in(&self, rows: Range<usize>) -> TrajectoryColumns<'a> {
        TrajectoryColumns { value: self.value.states_in(rows.clone()), rate: self.rate.states_in(rows.clone()), acceleration: self.acceleration.states_in(rows) }
    }

    /// The three columns named `names` (the coordinate's, its rate's and its acceleration's).
    fn named(&self, names: [&'static str; 3]) -> [(&'static str, Column<'a>); 3] {
        [(names[0], self.value), (names[1], self.rate), (names[2], self.acceleration)]
    }
}

/// The deck S in the world W over a batch of states ([`DeckMotion`]'s numbers): `[surge, sway,
/// heave]` (m) and `[roll, pitch, yaw]` (rad), their rates and accelerations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeckColumns<'a> {
    pub pose: [Column<'a>; 6],
    pub rate: [Column<'a>; 6],
    pub acceleration: [Column<'a>; 6],
}

impl DeckColumns<'_> {
    /// Every state's deck at rest, level, at the world origin.
    pub const fn still() -> DeckColumns<'static> {
        DeckColumns { pose: [Column::All(0.0); 6], rate: [Column::All(0.0); 6], acceleration: [Column::All(0.0); 6] }
    }
}

/// The top platform's command over a batch of states: one kind of command for the whole batch
/// (as a states file's header decides it), each coordinate a column ([`PlatformCommand`]'s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlatformColumns<'a> {
    /// Level the top platform at height h above the deck (m, m/s, m/s²); on the hexapod tx = ty
    /// = c = 0.
    Level { h: TrajectoryColumns<'a> },
    /// Height h (m, m/s, m/s²) and angles a and b (rad, rad/s, rad/s²) commanded; on the
    /// hexapod tx = ty = c = 0.
    Commanded { h: TrajectoryColumns<'a>, a: TrajectoryColumns<'a>, b: TrajectoryColumns<'a> },
    /// The hexapod's six coordinates commanded: T's origin at (tx, ty, h) in S (m, m/s, m/s²)
    /// and `R_ST = Rz(c)·Rx(a)·Ry(b)` (rad, rad/s, rad/s²), as [`PlatformCommand::CommandedPose`].
    CommandedPose {
        tx: TrajectoryColumns<'a>,
        ty: TrajectoryColumns<'a>,
        h: TrajectoryColumns<'a>,
        a: TrajectoryColumns<'a>,
        b: TrajectoryColumns<'a>,
        c: TrajectoryColumns<'a>,
    },
    /// The hexapod holds T still in the world at (0, 0, h0) with the world's axes.
    Hold,
}

/// The gangway's joints and the person over a batch of states ([`GangwayState`]'s numbers):
/// γ and α (rad), l5 and l_pp (m), with their rates and accelerations, and m_pp (kg).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GangwayColumns<'a> {
    pub gamma: TrajectoryColumns<'a>,
    pub alpha: TrajectoryColumns<'a>,
    pub l5: TrajectoryColumns<'a>,
    pub l_pp: TrajectoryColumns<'a>,
    pub m_pp: Column<'a>,
}

/// A batch of `rows` states side by side: state k is every column's k-th value
/// ([`StateColumns::state`]).
///
/// ```
/// use gangway::machine::{Column, DeckColumns, GangwayColumns, PlatformColumns, StateColumns, TrajectoryColumns};
/// use gangway::{LoadModel, Machine, Parameters};
///
/// // Three states that differ in the deck's roll and its rate, the platform levelled at 0.65 m.
/// let (roll, roll_rate) = ([0.0, 0.02, 0.04], [0.01, 0.0, -0.01]);
/// let mut deck = DeckColumns::still();
/// deck.pose[3] = Column::Each(&roll);
/// deck.rate[3] = Column::Each(&roll_rate);
/// let columns = StateColumns {
///     rows: 3,
///     t: Column::Each(&[0.0, 0.1, 0.2]),
///     deck,
///     platform: PlatformColumns::Level { h: TrajectoryColumns::at_rest(0.65) },
///     gangway: GangwayColumns {
///         gamma: TrajectoryColumns::at_rest(0.3),
///         alpha: TrajectoryColumns::at_rest(0.05),
///         l5: TrajectoryColumns::at_rest(2.2),
///         l_pp: TrajectoryColumns::at_rest(1.0),
///         m_pp: Column::All(80.0),
///     },
/// };
/// let machine = Machine::new(Parameters::default());
/// let results = machine.solve_batch_columns(&columns, LoadModel::Full)?;
/// for (k, result) in results.iter().enumerate() {
///     assert_eq!(*result, machine.solve(&columns.state(k), LoadModel::Full));
/// }
/// # Ok::<(), gangway::machine::ColumnLengthError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateColumns<'a> {
    /// The number of states: the length of every [`Column::Each`].
    pub rows: usize,
    /// Time (s).
    pub t: Column<'a>,
    pub deck: DeckColumns<'a>,
    pub platform: PlatformColumns<'a>,
    pub gangway: GangwayColumns<'a>,
}

/// A column whose length is not the batch's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[error("column `{column}` has {values} values for {rows} states")]
pub struct ColumnLengthError {
    /// The column's name in a states file.
    pub column: &'static str,
    pub values: usize,
    pub rows: usize,
}

impl<'a> StateColumns<'a> {
    /// State `k` (below [`StateColumns::rows`], in columns whose lengths are checked).
    #[inline]
    pub fn state(&self, k: usize) -> State {
        let d = &self.deck;
        let deck = DeckMotion {
            pose: d.pose.map(|c| c.at(k)),
            rate: d.rate.map(|c| c.at(k)),
            acceleration: d.acceleration.map(|c| c.at(k)),
        };
        State { t: self.t.at(k), deck, platform: self.command(k), gangway: self.gangway_state(k) }
    }

    /// State `k`'s platform command.
    #[inline]
    pub fn command(&self, k: usize) -> PlatformCommand {
        match &self.platform {
            PlatformColumns::Level { h } => PlatformCommand::Level { h: h.at(k) },
            PlatformColumns::Commanded { h, a, b } => PlatformCommand::Commanded { h: h.at(k), a: a.at(k), b: b.at(k) },
            PlatformColumns::CommandedPose { tx, ty, h, a, b, c } => {
                PlatformCommand::CommandedPose { tx: tx.at(k), ty: ty.at(k), h: h.at(k), a: a.at(k), b: b.at(k), c: c.at(k) }
            }
            PlatformColumns::Hold => PlatformCommand::Hold,
        }
    }

    /// State `k`'s gangway: its joints and the person.
    #[inline]
    pub fn gangway_state(&self, k: usize) -> GangwayState {
        let g = &self.gangway;
        GangwayState { gamma: g.gamma.at(k), alpha: g.alpha.at(k), l5: g.l5.at(k), l_pp: g.l_pp.at(k), m_pp: g.m_pp.at(k) }
    }

    /// Every column with its name in a states file, in the order of [`State::inputs`]: `t`, the
    /// ship's, the platform's, the gangway's, `m_pp`.
    pub fn columns_by_name(&self) -> Vec<(&'static str, Column<'a>)> {
        let d = &self.deck;
        let mut named = vec![("t", self.t)];
        named.extend((0..6).flat_map(|k| [(SHIP_COLUMNS[0][k], d.pose[k]), (SHIP_COLUMNS[1][k], d.rate[k]), (SHIP_COLUMNS[2][k], d.acceleration[k])]));
        let [h, a, b] = THREE_LEG_COORDINATES;
        let [tx, ty, _, _, _, c] = HEXAPOD_COORDINATES;
        let platform: Vec<_> = match &self.platform {
            PlatformColumns::Level { h: hc } => hc.named(h).to_vec(),
            PlatformColumns::Commanded { h: hc, a: ac, b: bc } => [hc.named(h), ac.named(a), bc.named(b)].concat(),
            PlatformColumns::CommandedPose { tx: txc, ty: tyc, h: hc, a: ac, b: bc, c: cc } => {
                [hc.named(h), ac.named(a), bc.named(b), txc.named(tx), tyc.named(ty), cc.named(c)].concat()
            }
            PlatformColumns::Hold => Vec::new(),
        };
        named.extend(platform);
        let g = &self.gangway;
        for (trajectory, names) in [g.gamma, g.alpha, g.l5, g.l_pp].iter().zip(GANGWAY_COORDINATES) {
            named.extend(trajectory.named(names));
        }
        named.push(("m_pp", g.m_pp));
        named
    }

    /// Every [`Column::Each`] has [`StateColumns::rows`] values; the first that has not is named.
    pub fn check_lengths(&self) -> Result<(), ColumnLengthError> {
        for (column, values) in self.columns_by_name() {
            if let Column::Each(values) = values {
                if values.len() != self.rows {
                    return Err(ColumnLengthError { column, values: values.len(), rows: self.rows });
                }
            }
        }
        Ok(())
    }

    /// The states `rows` of the batch (state `rows.start` first), as a batch of their own (in
    /// columns whose lengths are checked; panics beyond the batch's end).
    pub fn states_in(&self, rows: Range<usize>) -> StateColumns<'a> {
        assert!(rows.start <= rows.end && rows.end <= self.rows, "states {rows:?} of a batch of {}", self.rows);
        let d = &self.deck;
        let deck = DeckColumns {
            pose: d.pose.map(|c| c.states_in(rows.clone())),
            rate: d.rate.map(|c| c.states_in(rows.clone())),
            acceleration: d.acceleration.map(|c| c.states_in(rows.clone())),
        };
        let r = |t: &TrajectoryColumns<'a>| t.states_in(rows.clone());
        let platform = match &self.platform {
            PlatformColumns::Level { h } => PlatformColumns::Level { h: r(h) },
            PlatformColumns::Commanded { h, a, b } => PlatformColumns::Commanded { h: r(h), a: r(a), b: r(b) },
            PlatformColumns::CommandedPose { tx, ty, h, a, b, c } => {
                PlatformColumns::CommandedPose { tx: r(tx), ty: r(ty), h: r(h), a: r(a), b: r(b), c: r(c) }
            }
            PlatformColumns::Hold => PlatformColumns::Hold,
        };
        let g = &self.gangway;
        let gangway = GangwayColumns { gamma: r(&g.gamma), alpha: r(&g.alpha), l5: r(&g.l5), l_pp: r(&g.l_pp), m_pp: g.m_pp.states_in(rows.clone()) };
        StateColumns { rows: rows.len(), t: self.t.states_in(rows), deck, platform, gangway }
    }
}
