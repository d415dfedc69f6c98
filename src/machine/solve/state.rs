//! One state of the machine: the deck's motion, the top platform's command, the gangway's
//! joints and the person, with its inputs by their names in a states file.

use crate::machine::deck::DeckMotion;
use crate::machine::gangway_dynamics::GangwayState;
use crate::math::{all_finite, Trajectory};

/// The platform's coordinates: commanded, levelled from the deck attitude, or (on the hexapod)
/// held still in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlatformCommand {
    /// Level the top platform; its height h above the deck (m, m/s, m/s²). On the hexapod
    /// tx = ty = c = 0.
    Level { h: Trajectory },
    /// Commanded height h (m, m/s, m/s²) and angles a and b (rad, rad/s, rad/s²). On the hexapod
    /// tx = ty = c = 0.
    Commanded { h: Trajectory, a: Trajectory, b: Trajectory },
    /// The hexapod's six coordinates commanded: T's origin at (tx, ty, h) in S (m, m/s, m/s²) and
    /// `R_ST = Rz(c)·Rx(a)·Ry(b)` (rad, rad/s, rad/s²). The 3UPU/UP cannot move so.
    CommandedPose { tx: Trajectory, ty: Trajectory, h: Trajectory, a: Trajectory, b: Trajectory, c: Trajectory },
    /// The hexapod holds T still in the world at (0, 0, h0) with the world's axes (its full
    /// compensation; the deck's pose is S's pose in W). The 3UPU/UP cannot move so.
    Hold,
}

/// The columns of the 3UPU/UP's coordinates h, a, b with their rates and accelerations.
pub(super) const THREE_LEG_COORDINATES: [[&str; 3]; 3] = [["h", "h_d", "h_dd"], ["a", "a_d", "a_dd"], ["b", "b_d", "b_dd"]];

/// The columns of the hexapod's coordinates tx, ty, h, a, b, c with their rates and
/// accelerations.
pub(super) const HEXAPOD_COORDINATES: [[&str; 3]; 6] = [
    ["tx", "tx_d", "tx_dd"],
    ["ty", "ty_d", "ty_dd"],
    ["h", "h_d", "h_dd"],
    ["a", "a_d", "a_dd"],
    ["b", "b_d", "b_dd"],
    ["c", "c_d", "c_dd"],
];

/// The columns of the gangway's coordinates γ, α, l5 and the person's l_pp with their rates and
/// accelerations.
pub(super) const GANGWAY_COORDINATES: [[&str; 3]; 4] = [["gamma", "gamma_d", "gamma_dd"], ["alpha", "alpha_d", "alpha_dd"], ["l5", "l5_d", "l5_dd"], ["l_pp", "l_pp_d", "l_pp_dd"]];

/// One state of the machine.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// Time (s); carried to the output.
    pub t: f64,
    /// The deck S in the world W.
    pub deck: DeckMotion,
    /// The top platform T relative to the deck.
    pub platform: PlatformCommand,
    /// The gangway's joints and the person on it.
    pub gangway: GangwayState,
}

/// The ship's (the deck's) coordinates by their CSV column names (docs/model.md's command-line
/// contract): the pose, the rates, the accelerations.
pub(super) const SHIP_COLUMNS: [[&str; 6]; 3] = [
    ["surge", "sway", "heave", "roll", "pitch", "yaw"],
    ["surge_d", "sway_d", "heave_d", "roll_d", "pitch_d", "yaw_d"],
    ["surge_dd", "sway_dd", "heave_dd", "roll_dd", "pitch_dd", "yaw_dd"],
];

impl State {
    /// Every number of the state with its CSV column's name: `t`, the ship's pose, rates and
    /// accelerations, the platform's command, the gangway's joints and the person.
    pub fn inputs(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        let d = &self.deck;
        let ship = (0..6).flat_map(move |k| {
            [(SHIP_COLUMNS[0][k], d.pose[k]), (SHIP_COLUMNS[1][k], d.rate[k]), (SHIP_COLUMNS[2][k], d.acceleration[k])]
        });
        let triple = |names: [&'static str; 3], j: Trajectory| names.into_iter().zip(j.to_array());
        // The platform's coordinates in the order h, a, b, then the hexapod's tx, ty, c.
        let [h_names, a_names, b_names] = THREE_LEG_COORDINATES;
        let [tx_names, ty_names, _, _, _, c_names] = HEXAPOD_COORDINATES;
        let platform: Vec<(&'static str, f64)> = match self.platform {
            PlatformCommand::Level { h } => triple(h_names, h).collect(),
            PlatformCommand::Commanded { h, a, b } => triple(h_names, h).chain(triple(a_names, a)).chain(triple(b_names, b)).collect(),
            PlatformCommand::CommandedPose { tx, ty, h, a, b, c } => triple(h_names, h)
                .chain(triple(a_names, a))
                .chain(triple(b_names, b))
                .chain(triple(tx_names, tx))
                .chain(triple(ty_names, ty))
                .chain(triple(c_names, c))
                .collect(),
            PlatformCommand::Hold => Vec::new(),
        };
        let g = &self.gangway;
        let gangway = GANGWAY_COORDINATES.into_iter().zip([g.gamma, g.alpha, g.l5, g.l_pp]).flat_map(move |(names, j)| triple(names, j));
        std::iter::once(("t", self.t)).chain(ship).chain(platform).chain(gangway).chain(std::iter::once(("m_pp", g.m_pp)))
    }

    /// Whether every input is finite: [`State::inputs`]' check without forming the list (the
    /// per-step path of a run; the list names the first that is not).
    pub fn all_finite(&self) -> bool {
        let d = &self.deck;
        let platform = match self.platform {
            PlatformCommand::Level { h } => h.is_finite(),
            PlatformCommand::Commanded { h, a, b } => all_finite([h, a, b].map(Trajectory::to_array).as_flattened()),
            PlatformCommand::CommandedPose { tx, ty, h, a, b, c } => [tx, ty, h, a, b, c].iter().all(|x| x.is_finite()),
            PlatformCommand::Hold => true,
        };
        let g = &self.gangway;
        let [gamma, alpha, l5, l_pp] = [g.gamma, g.alpha, g.l5, g.l_pp].map(Trajectory::to_array);
        let numbers = [
            [self.t, g.m_pp, 0.0, 0.0, 0.0, 0.0],
            d.pose,
            d.rate,
            d.acceleration,
            [gamma[0], gamma[1], gamma[2], alpha[0], alpha[1], alpha[2]],
            [l5[0], l5[1], l5[2], l_pp[0], l_pp[1], l_pp[2]],
        ];
        platform && all_finite(numbers.as_flattened())
    }

    /// The input of largest magnitude (time excluded) and its value.
    pub(super) fn largest_input(&self) -> (&'static str, f64) {
        self.inputs().skip(1).fold(("t", 0.0), |best, (name, x)| if x.abs() > best.1.abs() { (name, x) } else { best })
    }

    /// A still, level deck with the platform levelled at height `h` (m) and the gangway in
    /// `gangway`.
    pub fn still(h: f64, gangway: GangwayState) -> State {
        State { t: 0.0, deck: DeckMotion::still(), platform: PlatformCommand::Level { h: Trajectory::at_rest(h) }, gangway }
    }
}
