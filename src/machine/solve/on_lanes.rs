//! The solve of [`LANES`] states at once, one state per lane of a SIMD vector: the deck's
//! orientation, levelling (or holding), the platform's pose and motion, the gangway's dynamics,
//! the load and the leg forces run on lanes, through the same generic formulas as the scalar
//! solve, so each lane's forces are the scalar solve's to the bit; the sines and cosines, arc
//! tangents and arc sines too (one method for both, [`crate::math::sine_cosine`],
//! [`crate::math::arc_tangent`], [`crate::math::arc_sine`]). The checks before the gangway are
//! made for the whole group on lanes, and only a lane that fails them goes through the scalar
//! checks, which name its refusal. The other checks, the hexapod's 6×6 solve and the assembly
//! of each state's [`Forces`] run lane by lane.

use nalgebra::{Matrix3, SimdPartialOrd, SimdValue, Vector3};
use num_traits::Zero;

use super::lane_group::LaneGroup;
use super::{gravity_in_deck, Forces, Machine, PlatformCommand, PlatformForces, SolveError, State, HEXAPOD_COORDINATES, THREE_LEG_COORDINATES};
use crate::machine::gangway_dynamics::GangwayForces;
use crate::machine::holding::held_coordinates;
use crate::machine::levelling::{levelling_angles_of_vertical, vertical_in_deck};
use crate::machine::load_model::LoadModel;
use crate::machine::moving_base::{top_platform_motion, top_platform_motion_at};
use crate::machine::platform::{PlatformError, Wrench};
use crate::math::{finite_on_lanes, gathered, lane_values, lanes_of_mask, on_lane, rotation_zyx, twist_in_own_frame, value_of, FrameMotion, Jet, LaneJet, Lanes, TimeJet, LANES};

impl Machine {
    /// The results of `group`'s states on the 3UPU/UP, each [`Machine::solve`]'s to the bit; every
    /// state of the group has passed [`Machine::admitted_on_three_legs`]. A group of fewer states
    /// repeats one of them.
    pub(super) fn solve_three_legs_on_lanes(&self, group: &impl LaneGroup, load: LoadModel, result: &mut dyn FnMut(usize, Result<Forces, SolveError>)) {
        let p = &self.parameters;
        let (deck_position, deck_rotation) = deck_on_lanes(group);
        let commands: [PlatformCommand; LANES] = std::array::from_fn(|k| group.command(k));

        // The platform's coordinates (h, a, b) of each lane by its command: levelled or commanded.
        // A command of the hexapod's is refused below (and before the lanes, by the caller); its
        // lane computes at rest meanwhile.
        let vertical = vertical_in_deck(&deck_rotation);
        let (a_level, b_level) = levelling_angles_of_vertical(&vertical);
        let (a_level, b_level) = (a_level.jets(), b_level.jets());
        let of_lane: [[Jet; 3]; LANES] = std::array::from_fn(|k| match commands[k] {
            PlatformCommand::Level { h } => [h.jet(), a_level[k], b_level[k]],
            PlatformCommand::Commanded { h, a, b } => [h.jet(), a.jet(), b.jet()],
            PlatformCommand::CommandedPose { .. } | PlatformCommand::Hold => [Jet::from(p.h0), Jet::from(0.0), Jet::from(0.0)],
        });
        let x: [LaneJet; 3] = std::array::from_fn(|i| LaneJet::from_jets(of_lane.map(|lane| lane[i])));
        let pose = self.geometry.poses(p, x);
        let (upright, lengths, rates) = (lane_values(vertical.z.value), pose.lengths.map(|l| lane_values(l.value)), pose.lengths.map(|l| lane_values(l.rate())));

        // Each lane's refusal so far, in the scalar solve's order: a command of the other kind,
        // the deck tilted too far to level, a coordinate not finite, a leg outside its stroke.
        // `passed` is stricter than those checks (a commanded lane on a deck rolled past
        // levelling does not pass it, and is not refused): it only spares the lanes it passes.
        let passed = self.passed_before_gangway(&vertical, &x, &pose.lengths);
        let refused: [Option<SolveError>; LANES] = std::array::from_fn(|k| {
            self.not_on_three_legs(&commands[k]).or_else(|| match passed[k] {
                true => None,
                false => self.refusal_before_gangway(&group.state(k), upright[k], &of_lane[k], &THREE_LEG_COORDINATES, on_lane(&lengths, k)),
            })
        });

        // The deck's own motion and gravity in S; the top platform's in T.
        let deck = twist_in_own_frame(&deck_position, &deck_rotation);
        let gravity_in_deck = gravity_in_deck(p, &deck_rotation);
        let base = top_platform_motion(&deck, &pose.rotation, &x[0]);
        let gravity = value_of(&pose.rotation).transpose() * gravity_in_deck;
        let (gangway, loads, load_on_lanes) = self.gangway_on_lanes(group, load, &base, &gravity);
        let skipped = std::array::from_fn(|k| refused[k].is_some() || gangway[k].is_err());
        let legs = self.geometry.leg_forces_on_lanes(p, &deck, &gravity_in_deck, &pose, &load_on_lanes, skipped);

        for k in 0..LANES {
            result(k, self.lane_result(group, k, refused[k], gangway[k], legs[k], loads[k], |leg_forces| {
                PlatformForces::three_legs(leg_forces, on_lane(&lengths, k), on_lane(&rates, k), of_lane[k].map(|c| c.re))
            }));
        }
    }

    /// The results of `group`'s states on the hexapod, each [`Machine::solve`]'s to the bit; every
    /// state of the group has passed [`Machine::check_ranges`]. A group of fewer states repeats
    /// one of them.
    pub(super) fn solve_hexapod_on_lanes(&self, group: &impl LaneGroup, load: LoadModel, result: &mut dyn FnMut(usize, Result<Forces, SolveError>)) {
        let p = &self.parameters;
        let (deck_position, deck_rotation) = deck_on_lanes(group);
        let commands: [PlatformCommand; LANES] = std::array::from_fn(|k| group.command(k));

        // The coordinates of each lane by its command: levelled (tx = ty = c = 0), commanded, or
        // holding T still in the world; the levelling and the holding formed on lanes when a lane
        // asks for them.
        let vertical = vertical_in_deck(&deck_rotation);
        let any = |f: fn(&PlatformCommand) -> bool| commands.iter().any(f);
        let levelled = any(|c| matches!(c, PlatformCommand::Level { .. })).then(|| {
            let (a, b) = levelling_angles_of_vertical(&vertical);
            (a.jets(), b.jets())
        });
        let held = any(|c| matches!(c, PlatformCommand::Hold)).then(|| held_coordinates(&deck_position, &deck_rotation, p.h0).map(|x| x.jets()));
        let zero = Jet::from(0.0);
        let of_lane: [[Jet; 6]; LANES] = std::array::from_fn(|k| match (commands[k], &levelled, &held) {
            (PlatformCommand::Level { h }, Some((a, b)), _) => [zero, zero, h.jet(), a[k], b[k], zero],
            (PlatformCommand::Commanded { h, a, b }, _, _) => [zero, zero, h.jet(), a.jet(), b.jet(), zero],
            (PlatformCommand::CommandedPose { tx, ty, h, a, b, c }, _, _) => [tx.jet(), ty.jet(), h.jet(), a.jet(), b.jet(), c.jet()],
            (PlatformCommand::Hold, _, Some(held)) => on_lane(held, k),
            _ => unreachable!("levelled and held formed for every lane that asks"),
        });
        let x: [LaneJet; 6] = std::array::from_fn(|i| LaneJet::from_jets(of_lane.map(|lane| lane[i])));
        let pose = self.hexapod.poses(p, x);
        let (upright, lengths, rates) = (lane_values(vertical.z.value), pose.lengths.map(|l| lane_values(l.value)), pose.lengths.map(|l| lane_values(l.rate())));

        // Each lane's refusal so far, in the scalar solve's order (`passed` as above).
        let passed = self.passed_before_gangway(&vertical, &x, &pose.lengths);
        let refused: [Option<SolveError>; LANES] = std::array::from_fn(|k| match passed[k] {
            true => None,
            false => self.refusal_before_gangway(&group.state(k), upright[k], &of_lane[k], &HEXAPOD_COORDINATES, on_lane(&lengths, k)),
        });

        let deck = twist_in_own_frame(&deck_position, &deck_rotation);
        let gravity_in_deck = gravity_in_deck(p, &deck_rotation);
        let base = top_platform_motion_at(&deck, &pose.rotation, &Vector3::new(x[0], x[1], x[2]));
        let gravity = value_of(&pose.rotation).transpose() * gravity_in_deck;
        let (gangway, loads, load_on_lanes) = self.gangway_on_lanes(group, load, &base, &gravity);
        let skipped = std::array::from_fn(|k| refused[k].is_some() || gangway[k].is_err());
        let legs = self.hexapod.leg_forces_on_lanes(p, &deck, &gravity_in_deck, &x[5], &pose, &load_on_lanes, skipped);

        for k in 0..LANES {
            result(k, self.lane_result(group, k, refused[k], gangway[k], legs[k], loads[k], |leg_forces| {
                PlatformForces::six_legs(leg_forces, on_lane(&lengths, k), on_lane(&rates, k), of_lane[k].map(|c| c.re))
            }));
        }
    }

    /// The lanes that pass every check of [`Machine::refusal_before_gangway`], found in a few
    /// vector operations for the whole group: the world's vertical above the deck's plane
    /// (`vertical` in S), every coordinate's value, rate and acceleration finite (`x`), every leg
    /// within its stroke (`lengths`, m). A lane that does not pass them all is checked by
    /// `refusal_before_gangway`, which names its refusal (or finds none: a commanded platform on
    /// a deck rolled past levelling is not refused).
    fn passed_before_gangway<const C: usize, const N: usize>(&self, vertical: &Vector3<LaneJet>, x: &[LaneJet; C], lengths: &[LaneJet; N]) -> [bool; LANES] {
        let p = &self.parameters;
        let finite = finite_on_lanes(x.map(|c| [c.value, c.rate, c.acceleration]).as_flattened());
        let (min, max) = (Lanes::splat(p.leg_min), Lanes::splat(p.leg_max));
        let within = lengths.iter().fold(vertical.z.value.simd_gt(Lanes::zero()), |within, l| within & l.value.simd_ge(min) & l.value.simd_le(max));
        let within = lanes_of_mask(within);
        std::array::from_fn(|k| finite[k] && within[k])
    }

    /// A lane's refusal before its gangway, in the scalar solve's order: the deck tilted too far
    /// to level (`upright`, the z component in S of the world's vertical), a coordinate not
    /// finite (the lane's `coordinates`, named by `names`), a leg outside its stroke (the lane's
    /// leg `lengths`, m).
    fn refusal_before_gangway<const N: usize>(
        &self,
        state: &State,
        upright: f64,
        coordinates: &[Jet],
        names: &[[&'static str; 3]],
        lengths: [f64; N],
    ) -> Option<SolveError> {
        if matches!(state.platform, PlatformCommand::Level { .. }) && upright <= 0.0 {
            return Some(SolveError::DeckInverted);
        }
        Self::check_coordinates(state, coordinates, names).err().or_else(|| Self::check_strokes(&self.parameters, lengths.into_iter()).err())
    }

    /// Lane `k`'s result: its refusal before the gangway, else its gangway's error, else its leg
    /// forces' error, else its forces, the platform's part made by `platform` from the leg forces
    /// (a lane refused before its leg forces has none: they were skipped).
    #[allow(clippy::too_many_arguments)]
    fn lane_result<L>(
        &self,
        group: &impl LaneGroup,
        k: usize,
        refused: Option<SolveError>,
        gangway: Result<GangwayForces, SolveError>,
        legs: Result<L, PlatformError>,
        load: Wrench,
        platform: impl FnOnce(L) -> PlatformForces,
    ) -> Result<Forces, SolveError> {
        if let Some(e) = refused {
            return Err(e);
        }
        let (forces, legs) = (gangway?, legs?);
        self.forces((group.time(k), group.luff_rate(k)), || group.state(k).largest_input(), &forces, load, || platform(legs))
    }

    /// The gangway's forces of each lane (or the error that refuses it), its load on the top
    /// platform under `load` (in T, about T's origin) formed lane by lane by the scalar load
    /// models, and the same loads side by side on lanes,
    /// for the top platform's motion `base` and gravity (m/s²), both in T.
    #[allow(clippy::type_complexity)]
    fn gangway_on_lanes(
        &self,
        group: &impl LaneGroup,
        load: LoadModel,
        base: &FrameMotion<Lanes>,
        gravity: &Vector3<Lanes>,
    ) -> ([Result<GangwayForces, SolveError>; LANES], [Wrench; LANES], Wrench<Lanes>) {
        let joints = std::array::from_fn(|i| group.joint(i));
        let gangway = self.dynamics.forces_of_joints_on_lanes(&joints, group.person_mass(), base, gravity);
        let gangway = std::array::from_fn::<_, LANES, _>(|k| Self::gangway_forces(|| group.state(k).largest_input(), gangway[k]));
        let (gravity, acceleration) = (gravity.map(lane_values), base.acceleration.map(lane_values));
        let lane_of = |v: &Vector3<[f64; LANES]>, k: usize| v.map(|x| x[k]);
        let loads: [Wrench; LANES] = std::array::from_fn(|k| match &gangway[k] {
            Ok(forces) => self.load(|| group.gangway(k), load, forces, &lane_of(&gravity, k), &lane_of(&acceleration, k)),
            Err(_) => Wrench::default(),
        });
        let side_by_side = |part: fn(&Wrench) -> Vector3<f64>| Vector3::from_fn(|i, _| gathered(|k| part(&loads[k])[i]));
        let on_lanes = Wrench { force: side_by_side(|w| w.force), moment: side_by_side(|w| w.moment) };
        (gangway, loads, on_lanes)
    }
}

/// The deck's position (in W, m) and orientation `R_S` (S → W) on jets, lane k that of the
/// group's state k's deck, formed as [`DeckMotion`](crate::machine::DeckMotion) forms them.
fn deck_on_lanes(group: &impl LaneGroup) -> (Vector3<LaneJet>, Matrix3<LaneJet>) {
    let coordinate = |i: usize| group.deck_coordinate(i);
    (Vector3::new(coordinate(0), coordinate(1), coordinate(2)), rotation_zyx(coordinate(5), coordinate(4), coordinate(3)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::solve::lane_group::ColumnRows;
    use crate::machine::solve::state_columns::{Column, DeckColumns, GangwayColumns, PlatformColumns, StateColumns, TrajectoryColumns};
    use crate::machine::Parameters;

    /// One lane's numbers for [`Machine::passed_before_gangway`]: the z component of the world's
    /// vertical in S, the coordinates' (value, rate, acceleration) and the legs' lengths (m).
    #[derive(Clone, Copy)]
    struct Lane {
        upright: f64,
        coordinates: [[f64; 3]; 3],
        lengths: [f64; 3],
    }

    #[test]
    fn a_lane_passes_exactly_when_every_check_before_the_gangway_would() {
        let machine = Machine::new(Parameters::default());
        let p = machine.parameters.clone();
        let after = |x: f64| f64::from_bits(x.to_bits() + 1);
        let before = |x: f64| f64::from_bits(x.to_bits() - 1);
        let fine = Lane { upright: 0.99, coordinates: [[0.65, 0.1, -0.2], [0.02, 0.0, 0.0], [-0.01, 0.3, 1.0]], lengths: [0.6, 0.7, 0.75] };
        let mut cases = vec![fine];
        for length in [p.leg_min, p.leg_max, before(p.leg_min), after(p.leg_max), f64::NAN, f64::INFINITY, 0.0] {
            for leg in 0..3 {
                let mut lane = fine;
                lane.lengths[leg] = length;
                cases.push(lane);
            }
        }
        for upright in [0.0, -0.0, -1e-300, 5e-324, f64::NAN, f64::INFINITY] {
            cases.push(Lane { upright, ..fine });
        }
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 5e-324, f64::MAX] {
            for (coordinate, part) in [(0, 0), (1, 1), (2, 2), (0, 2)] {
                let mut lane = fine;
                lane.coordinates[coordinate][part] = bad;
                cases.push(lane);
            }
        }
        // Every case on every lane, the others fine.
        let expected = |lane: &Lane| {
            lane.upright > 0.0
                && lane.coordinates.as_flattened().iter().all(|x| x.is_finite())
                && lane.lengths.iter().all(|&l| p.leg_min <= l && l <= p.leg_max)
        };
        for case in &cases {
            for k in 0..LANES {
                let lanes: [Lane; LANES] = std::array::from_fn(|j| if j == k { *case } else { fine });
                let on_lanes = |part: &dyn Fn(&Lane) -> f64| gathered(|j| part(&lanes[j]));
                let vertical = Vector3::new(LaneJet::from(0.0), LaneJet::from(0.0), LaneJet::new(on_lanes(&|l| l.upright), Lanes::zero(), Lanes::zero()));
                let x: [LaneJet; 3] = std::array::from_fn(|i| {
                    LaneJet::new(on_lanes(&|l| l.coordinates[i][0]), on_lanes(&|l| l.coordinates[i][1]), on_lanes(&|l| l.coordinates[i][2]))
                });
                let lengths: [LaneJet; 3] = std::array::from_fn(|i| LaneJet::new(on_lanes(&|l| l.lengths[i]), Lanes::zero(), Lanes::zero()));
                let passed = machine.passed_before_gangway(&vertical, &x, &lengths);
                assert_eq!(passed, lanes.each_ref().map(expected), "case {:?} on lane {k}", (case.upright, case.coordinates, case.lengths));
            }
        }
    }

    /// One state's numbers on every lane, each a column of its own: `t`, the deck's 18, h with
    /// its rates (levelled), the gangway's 12, m_pp.
    fn columns_on_every_lane(values: &[Vec<f64>]) -> StateColumns<'_> {
        let each = |j: usize| Column::Each(&values[j]);
        let trajectory = |j: usize| TrajectoryColumns { value: each(j), rate: each(j + 1), acceleration: each(j + 2) };
        StateColumns {
            rows: LANES,
            t: each(0),
            deck: DeckColumns { pose: std::array::from_fn(|i| each(1 + i)), rate: std::array::from_fn(|i| each(7 + i)), acceleration: std::array::from_fn(|i| each(13 + i)) },
            platform: PlatformColumns::Level { h: trajectory(19) },
            gangway: GangwayColumns { gamma: trajectory(22), alpha: trajectory(25), l5: trajectory(28), l_pp: trajectory(31), m_pp: each(34) },
        }
    }

    #[test]
    fn a_group_passes_exactly_when_each_of_its_states_passes_the_checks_of_its_own_numbers() {
        let machine = Machine::new(Parameters::default());
        let p = machine.parameters;
        let after = |x: f64| x + f64::EPSILON * x.abs().max(f64::MIN_POSITIVE);
        let before = |x: f64| x - f64::EPSILON * x.abs().max(f64::MIN_POSITIVE);
        let fine: Vec<f64> = (0..35).map(|j| 0.01 * j as f64).collect();
        let mut fine = fine;
        (fine[28], fine[31], fine[34]) = (2.2, 1.0, 80.0);
        // (number, value) put on one lane: every number not finite, and the telescope, the
        // person's place and mass at and beyond each edge.
        let mut cases: Vec<(usize, f64)> = (0..35).flat_map(|j| [(j, f64::NAN), (j, f64::INFINITY), (j, f64::NEG_INFINITY)]).collect();
        cases.extend([(28, p.l5_min), (28, before(p.l5_min)), (28, p.l5_max), (28, after(p.l5_max))]);
        cases.extend([(31, 0.0), (31, -0.0), (31, -5e-324), (31, 2.2), (31, after(2.2))]);
        cases.extend([(34, 0.0), (34, -0.0), (34, -5e-324), (34, 1e300)]);
        let (mut passed, mut refused) = (0, 0);
        for &(number, value) in &cases {
            for lane in [0, LANES - 1] {
                let mut values: Vec<Vec<f64>> = fine.iter().map(|&x| vec![x; LANES]).collect();
                values[number][lane] = value;
                let columns = columns_on_every_lane(&values);
                let numbers: Vec<Column> = columns.columns_by_name().into_iter().map(|(_, c)| c).collect();
                let expected = (0..LANES).all(|k| machine.check_ranges(&columns.state(k)).is_ok());
                let group = ColumnRows { columns: &columns, first: 0 };
                assert_eq!(group.all_in_range(&numbers, &p), expected, "number {number} = {value:e} on lane {lane}");
                passed += usize::from(expected);
                refused += usize::from(!expected);
            }
        }
        assert!(passed >= 16 && refused >= 200, "{passed} groups passed and {refused} refused: the test tests little");
    }
}
