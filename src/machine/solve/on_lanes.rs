//! The 3UPU/UP's solve of [`LANES`] states at once, one state per lane of a SIMD vector: the
//! deck's orientation, levelling, the platform's pose and motion, the gangway's dynamics, the
//! load and the leg forces all run on lanes, through the same generic formulas as the scalar
//! solve, so each lane's forces are the scalar solve's to the bit. Only the checks, the
//! transcendental functions (each lane by `f64`'s own call) and the assembly of each state's
//! [`Forces`] run lane by lane.

use nalgebra::{Matrix3, SimdValue, Vector3};
use num_traits::Zero;

use super::{Forces, Machine, PlatformCommand, PlatformForces, SolveError, State, THREE_LEG_COORDINATES};
use crate::machine::levelling::{levelling_angles_of_vertical, vertical_in_deck};
use crate::machine::load_model::LoadModel;
use crate::machine::moving_base::top_platform_motion;
use crate::machine::platform::Wrench;
use crate::math::{constant, jet, rotation_zyx, twist_in_own_frame, value_of, Jet, LaneJet, Lanes, TimeJet, LANES};

impl Machine {
    /// The results of `group`'s states on the 3UPU/UP, each [`Machine::solve`]'s to the bit; every
    /// state of the group has passed [`Machine::admitted_on_three_legs`]. A group of fewer states
    /// repeats one of them.
    pub(super) fn solve_three_legs_on_lanes(&self, group: [&State; LANES], load: LoadModel) -> [Result<Forces, SolveError>; LANES] {
        let p = &self.parameters;
        // The deck: its pose on jets, lane k that of group[k].
        let deck_coordinate = |i: usize| LaneJet::from_jets(group.map(|s| jet(s.deck.pose[i], s.deck.rate[i], s.deck.acceleration[i])));
        let deck_rotation: Matrix3<LaneJet> = rotation_zyx(deck_coordinate(5), deck_coordinate(4), deck_coordinate(3));
        let deck_position = Vector3::new(deck_coordinate(0), deck_coordinate(1), deck_coordinate(2));

        // The platform's coordinates: levelled, or commanded lane by lane.
        let vertical = vertical_in_deck(&deck_rotation);
        let (a_level, b_level) = levelling_angles_of_vertical(&vertical);
        let heights = LaneJet::from_jets(group.map(|s| match s.platform {
            PlatformCommand::Level { h } | PlatformCommand::Commanded { h, .. } => h.jet(),
            PlatformCommand::CommandedPose { .. } | PlatformCommand::Hold => unreachable!("refused before the lanes"),
        }));
        let x = if group.iter().all(|s| matches!(s.platform, PlatformCommand::Level { .. })) {
            [heights, a_level, b_level]
        } else {
            let angle = |k: usize, levelled: &LaneJet, commanded: fn(&PlatformCommand) -> Jet| match &group[k].platform {
                PlatformCommand::Level { .. } => levelled.lane(k),
                command => commanded(command),
            };
            let a = std::array::from_fn(|k| angle(k, &a_level, |c| if let PlatformCommand::Commanded { a, .. } = c { a.jet() } else { Jet::from(0.0) }));
            let b = std::array::from_fn(|k| angle(k, &b_level, |c| if let PlatformCommand::Commanded { b, .. } = c { b.jet() } else { Jet::from(0.0) }));
            [heights, LaneJet::from_jets(a), LaneJet::from_jets(b)]
        };
        let pose = self.geometry.poses(p, x);

        // Each lane's refusal so far, in the scalar solve's order: the deck tilted too far to
        // level, a coordinate not finite, a leg outside its stroke.
        let refused: [Option<SolveError>; LANES] = std::array::from_fn(|k| {
            let state = group[k];
            if matches!(state.platform, PlatformCommand::Level { .. }) && vertical.z.value.extract(k) <= 0.0 {
                return Some(SolveError::DeckInverted);
            }
            let coordinates = x.map(|c| c.lane(k));
            Self::check_coordinates(state, &coordinates, &THREE_LEG_COORDINATES).err().or_else(|| {
                Self::check_strokes(p, pose.lengths.iter().map(|l| l.value.extract(k))).err()
            })
        });

        // The deck's own motion and gravity in S; the top platform's in T.
        let deck = twist_in_own_frame(&deck_position, &deck_rotation);
        let gravity_in_deck = value_of(&deck_rotation).transpose() * Vector3::new(Lanes::zero(), Lanes::zero(), constant(-p.g));
        let base = top_platform_motion(&deck, &pose.rotation, &x[0]);
        let gravity = value_of(&pose.rotation).transpose() * gravity_in_deck;

        let gangway = self.dynamics.forces_on_moving_lanes(group.map(|s| &s.gangway), &base, &gravity);
        let gangway = std::array::from_fn::<_, LANES, _>(|k| Self::gangway_forces(group[k], gangway[k]));
        let lane_of = |v: &Vector3<Lanes>, k: usize| v.map(|x| x.extract(k));
        let loads: [Wrench; LANES] = std::array::from_fn(|k| match &gangway[k] {
            Ok(forces) => self.load(group[k], load, forces, &lane_of(&gravity, k), &lane_of(&base.acceleration, k)),
            Err(_) => Wrench::default(),
        });
        let side_by_side = |part: fn(&Wrench) -> Vector3<f64>| Vector3::from_fn(|i, _| Lanes::from(loads.map(|w| part(&w)[i])));
        let load_on_lanes = Wrench { force: side_by_side(|w| w.force), moment: side_by_side(|w| w.moment) };
        let legs = self.geometry.leg_forces_on_lanes(p, &deck, &gravity_in_deck, &pose, &load_on_lanes);

        std::array::from_fn(|k| {
            if let Some(e) = refused[k] {
                return Err(e);
            }
            let forces = gangway[k]?;
            let leg_forces = legs[k]?;
            let lengths = pose.lengths.map(|l| l.value.extract(k));
            let rates = pose.lengths.map(|l| l.rate().extract(k));
            let platform = PlatformForces::three_legs(leg_forces, lengths, rates, x.map(|c| c.value.extract(k)));
            self.forces(group[k], &forces, loads[k], platform)
        })
    }
}
