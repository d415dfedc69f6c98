//! The six-legged Stewart platform (6-UPS hexapod): its virtual-work leg forces against a
//! Newton–Euler solution written separately from docs/model.md (tests/common/hexapod_newton_euler.rs)
//! on moving decks under every load model and in both the commanded and the held modes; statics
//! by a closed form; the power balance of the whole mechanism; mirror symmetry; and the motions
//! the 3UPU/UP cannot make, refused.

use crate::common;

use crate::hexapod_newton_euler as newton_euler;

use common::Random;
use gangway::machine::{PlatformKind, Wrench};
use gangway::math::{jet, Jet};
use gangway::{DeckMotion, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, SolveError, State, Trajectory};
use nalgebra::Vector3;

/// The hexapod on docs/model.md's defaults.
fn hexapod_parameters() -> Parameters {
    Parameters { platform_kind: PlatformKind::Hexapod, ..Parameters::default() }
}

/// A hexapod with longer strokes, for random poses and a deck that heaves.
fn long_stroke_parameters(random: &mut Random) -> Parameters {
    let mut p = hexapod_parameters();
    (p.leg_min, p.leg_max) = (0.35, 1.2);
    p.top_cg_z = random.uniform(-0.05, 0.1);
    p.I_top = [random.uniform(0.8, 1.5), random.uniform(0.8, 1.5), random.uniform(1.5, 3.0)];
    p.m_leg_lower *= random.uniform(0.7, 1.3);
    p.m_leg_upper *= random.uniform(0.7, 1.3);
    p.hex_beta_base_deg = random.uniform(12.0, 40.0);
    p.hex_beta_top_deg = random.uniform(12.0, 40.0);
    p
}

/// A deck moving in six degrees of freedom; `heave` bounds its displacement (m).
fn random_deck(random: &mut Random, heave: f64) -> DeckMotion {
    let pose = [
        random.uniform(-heave, heave),
        random.uniform(-heave, heave),
        random.uniform(-heave, heave),
        random.uniform(-0.12, 0.12),
        random.uniform(-0.1, 0.1),
        random.uniform(-0.2, 0.2),
    ];
    let rate = std::array::from_fn(|k| if k < 3 { random.uniform(-1.5, 1.5) } else { random.uniform(-0.2, 0.2) });
    let acceleration = std::array::from_fn(|k| if k < 3 { random.uniform(-2.0, 2.0) } else { random.uniform(-0.3, 0.3) });
    DeckMotion { pose, rate, acceleration }
}

fn random_gangway(random: &mut Random) -> GangwayState {
    let l5 = random.uniform(1.7, 2.7);
    GangwayState {
        gamma: [random.uniform(-3.0, 3.0), random.uniform(-0.3, 0.3), random.uniform(-0.5, 0.5)].into(),
        alpha: [random.uniform(-0.3, 0.3), random.uniform(-0.2, 0.2), random.uniform(-0.4, 0.4)].into(),
        l5: [l5, random.uniform(-0.2, 0.2), random.uniform(-0.3, 0.3)].into(),
        l_pp: [random.uniform(0.0, l5), random.uniform(-1.0, 1.0), random.uniform(-0.5, 0.5)].into(),
        m_pp: random.uniform(0.0, 110.0),
    }
}

/// Six commanded coordinates (tx, ty, h, a, b, c), each as [value, rate, acceleration].
fn random_pose(random: &mut Random) -> [[f64; 3]; 6] {
    let mut x = [[0.0; 3]; 6];
    for (k, coordinate) in x.iter_mut().enumerate() {
        let (value, rate, acceleration) = match k {
            0 | 1 => (0.05, 0.2, 1.0),
            2 => (0.0, 0.2, 1.0),
            _ => (0.1, 0.3, 1.0),
        };
        *coordinate = [random.uniform(-value, value), random.uniform(-rate, rate), random.uniform(-acceleration, acceleration)];
    }
    x[2][0] += random.uniform(0.62, 0.72);
    x
}

fn commanded(x: [[f64; 3]; 6]) -> PlatformCommand {
    let t = |k: usize| Trajectory::from(x[k]);
    PlatformCommand::CommandedPose { tx: t(0), ty: t(1), h: t(2), a: t(3), b: t(4), c: t(5) }
}

fn assert_forces_close(what: &str, got: &[f64], expected: &[f64; 6], tolerance: f64) {
    let scale = expected.iter().map(|f| f.abs()).fold(0.0, f64::max);
    for i in 0..6 {
        assert!(
            (got[i] - expected[i]).abs() <= tolerance * scale,
            "{what}: F_leg{}: virtual work {} vs Newton–Euler {} ({got:?} vs {expected:?})",
            i + 1,
            got[i],
            expected[i]
        );
    }
}

#[test]
fn virtual_work_leg_forces_match_newton_euler_on_a_moving_deck_for_a_random_load() {
    // Random deck motion in six degrees of freedom, a commanded moving pose of all six
    // coordinates and a random wrench on the top platform: the two formulations agree to
    // round-off.
    let mut random = Random::new(61);
    for _ in 0..200 {
        let p = long_stroke_parameters(&mut random);
        let machine = Machine::new(p);
        let deck = random_deck(&mut random, 2.0);
        let x = random_pose(&mut random);
        let load = Wrench {
            force: Vector3::new(random.uniform(-500.0, 500.0), random.uniform(-500.0, 500.0), random.uniform(-3000.0, 0.0)),
            moment: Vector3::new(random.uniform(-2000.0, 2000.0), random.uniform(-4000.0, 4000.0), random.uniform(-300.0, 300.0)),
        };
        let jets: [Jet; 6] = std::array::from_fn(|k| jet(x[k][0], x[k][1], x[k][2]));
        let deck_rotation = deck.rotation();
        let deck_motion = gangway::math::twist_in_own_frame(&deck.position(), &deck_rotation);
        let gravity = gangway::math::value_of(&deck_rotation).transpose() * Vector3::new(0.0, 0.0, -p.g);
        let pose = machine.hexapod().poses(&p, jets);
        let (virtual_work, _) = machine.hexapod().leg_forces(&p, &deck_motion, &gravity, &jets, &pose, &load).expect("a regular pose");
        let top = newton_euler::Top::InDeck { x: x.map(|c| c[0]), x_d: x.map(|c| c[1]), x_dd: x.map(|c| c[2]) };
        let expected = newton_euler::leg_forces(&newton_euler::Hexapod::from(&p), &newton_euler::Deck::from(&deck), &top, load.force.into(), load.moment.into());
        assert_forces_close("random load", &virtual_work, &expected, 1e-11);
    }
}

#[test]
fn the_full_solve_matches_newton_euler_under_every_load_model_with_the_platform_commanded_levelled_or_held() {
    // Through Machine::solve: the platform commanded in six coordinates, levelled, or held
    // still in the world, the gangway moving, every load model; Newton–Euler given the same
    // platform motion (the held one as T fixed in W, not through the solver's coordinates) and
    // the load the solve reports.
    let mut random = Random::new(62);
    let mut checked = 0;
    for case in 0..240 {
        let p = long_stroke_parameters(&mut random);
        let machine = Machine::new(p);
        let load = [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static][case % 3];
        let (deck, platform) = match case % 4 {
            0 | 1 => (random_deck(&mut random, 2.0), commanded(random_pose(&mut random))),
            2 => (random_deck(&mut random, 2.0), PlatformCommand::Level { h: [random.uniform(0.62, 0.72), random.uniform(-0.1, 0.1), random.uniform(-0.5, 0.5)].into() }),
            _ => (random_deck(&mut random, 0.15), PlatformCommand::Hold),
        };
        let state = State { t: 0.0, deck, platform, gangway: random_gangway(&mut random) };
        let forces = match machine.solve(&state, load) {
            Ok(forces) => forces,
            Err(SolveError::LegOutOfStroke { .. }) => continue,
            Err(e) => panic!("{e}"),
        };
        let top = if platform == PlatformCommand::Hold {
            newton_euler::Top::HeldInWorld { h0: p.h0 }
        } else {
            let x = machine.hexapod_coordinates(&state).unwrap();
            newton_euler::Top::InDeck { x: x.map(|j| j.re), x_d: x.map(gangway::math::rate), x_dd: x.map(gangway::math::acceleration) }
        };
        let expected = newton_euler::leg_forces(&newton_euler::Hexapod::from(&p), &newton_euler::Deck::from(&deck), &top, forces.load.force.into(), forces.load.moment.into());
        assert_eq!(forces.legs.len(), 6);
        assert_forces_close(&format!("case {case}, {}", load.name()), &forces.legs, &expected, 1e-11);
        checked += 1;
    }
    assert!(checked >= 200, "only {checked} of 240 sampled states were within the strokes");
}

fn still_gangway(m_pp: f64) -> GangwayState {
    GangwayState { gamma: [0.4, 0.0, 0.0].into(), alpha: [0.1, 0.0, 0.0].into(), l5: [2.2, 0.0, 0.0].into(), l_pp: [1.2, 0.0, 0.0].into(), m_pp }
}

#[test]
fn at_rest_the_six_massless_legs_share_a_point_load_on_the_axis_equally_by_a_closed_form() {
    // Level deck, nothing moving, legs without mass, T level and centred at h0, the gangway and
    // the person lumped at T's origin (the static load): by the platform's three-fold and mirror
    // symmetry each leg carries a sixth of the weight along its axis, F = W·l/(6·h0), l the legs'
    // common length.
    let mut p = hexapod_parameters();
    p.m_leg_lower = 0.0;
    p.m_leg_upper = 0.0;
    let machine = Machine::new(p);
    let state = State::still(p.h0, still_gangway(80.0));
    let forces = machine.solve(&state, LoadModel::Static).unwrap();
    let weight = (p.m_top + machine.dynamics().total_mass(80.0)) * p.g;
    let length = forces.leg_lengths[0];
    let expected = weight * length / (6.0 * p.h0);
    for (i, force) in forces.legs.iter().enumerate() {
        assert!((force - expected).abs() <= 1e-12 * expected, "F_leg{}: {force} N vs {expected} N", i + 1);
    }
    // Under every load model the legs' vertical components carry the whole weight.
    for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
        let forces = machine.solve(&state, load).unwrap();
        let legs = machine.hexapod().legs(&p, [0.0, 0.0, p.h0, 0.0, 0.0, 0.0]);
        let vertical: f64 = (0..6).map(|i| forces.legs[i] * legs.axes[i].z).sum();
        assert!((vertical - weight).abs() <= 1e-9 * weight, "{}: legs carry {vertical} N of {weight} N", load.name());
    }
}

/// Mirrored leg pairs across the x–z plane (0-based): legs (1, 2), (3, 6), (4, 5).
const MIRRORED: [(usize, usize); 3] = [(0, 1), (2, 5), (3, 4)];

#[test]
fn a_state_symmetric_about_the_x_z_plane_loads_mirrored_legs_equally() {
    // The deck surges, heaves and pitches (no sway, roll or yaw), the gangway points along x_T
    // and only luffs, telescopes and carries the walking person: the state is its own mirror
    // image across the x–z plane, so legs 1 and 2, 3 and 6, 4 and 5 carry equal forces, whether
    // the platform levels, holds, or is commanded to a symmetric pose (ty = a = c = 0).
    let p = Parameters { leg_min: 0.4, leg_max: 1.1, ..hexapod_parameters() };
    let machine = Machine::new(p);
    let mut random = Random::new(63);
    for case in 0..30 {
        let mut deck = DeckMotion::still();
        for k in [0, 2, 4] {
            deck.pose[k] = random.uniform(-0.1, 0.1);
            deck.rate[k] = random.uniform(-0.5, 0.5);
            deck.acceleration[k] = random.uniform(-1.0, 1.0);
        }
        let mut gangway = random_gangway(&mut random);
        gangway.gamma = Trajectory::at_rest(0.0);
        let symmetric_pose = |random: &mut Random| {
            let mut x = random_pose(random);
            x[1] = [0.0; 3];
            x[3] = [0.0; 3];
            x[5] = [0.0; 3];
            commanded(x)
        };
        let platform = match case % 3 {
            0 => PlatformCommand::Level { h: Trajectory::at_rest(p.h0) },
            1 => PlatformCommand::Hold,
            _ => symmetric_pose(&mut random),
        };
        let state = State { t: 0.0, deck, platform, gangway };
        for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
            let f = machine.solve(&state, load).unwrap().legs;
            let scale = f.iter().map(|x| x.abs()).fold(0.0, f64::max);
            for (i, j) in MIRRORED {
                assert!((f[i] - f[j]).abs() <= 1e-11 * scale, "case {case}, {}: F_leg{} = {} vs F_leg{} = {}", load.name(), i + 1, f[i], j + 1, f[j]);
            }
        }
    }
}

#[test]
fn holding_leaves_the_gangway_on_a_still_level_base_whatever_the_deck_does() {
    // T held still in the world with W's axes: the gangway's forces are those on a still,
    // level deck, and its load is the same; only the legs work.
    let p = Parameters { leg_min: 0.4, leg_max: 1.1, ..hexapod_parameters() };
    let machine = Machine::new(p);
    let mut random = Random::new(64);
    for _ in 0..50 {
        let gangway = random_gangway(&mut random);
        let held = State { t: 0.0, deck: random_deck(&mut random, 0.15), platform: PlatformCommand::Hold, gangway };
        let still = State::still(p.h0, gangway);
        let (a, b) = (machine.solve(&held, LoadModel::Full).unwrap(), machine.solve(&still, LoadModel::Full).unwrap());
        for (name, x, y) in [("T1", a.T1, b.T1), ("T2", a.T2, b.T2), ("F4", a.F4, b.F4), ("F5", a.F5, b.F5), ("F_pp", a.F_pp, b.F_pp)] {
            assert!((x - y).abs() <= 1e-10 * (1.0 + y.abs()), "{name}: held {x} vs still {y}");
        }
        assert!((a.load.force - b.load.force).norm() <= 1e-10 * b.load.force.norm());
        assert!((a.load.moment - b.load.moment).norm() <= 1e-10 * (1.0 + b.load.moment.norm()));
    }
}

/// A coordinate `centre + amplitude·sin(frequency·t + phase)` with its two derivatives.
fn sinusoid([centre, amplitude, frequency, phase]: [f64; 4], t: f64) -> Trajectory {
    let (s, c) = (frequency * t + phase).sin_cos();
    Trajectory::new(centre + amplitude * s, amplitude * frequency * c, -amplitude * frequency * frequency * s)
}

struct Motion {
    x: [[f64; 4]; 6],
    joints: [[f64; 4]; 4],
    m_pp: f64,
}

impl Motion {
    fn state(&self, t: f64) -> State {
        let x = self.x.map(|c| sinusoid(c, t));
        let j = self.joints.map(|c| sinusoid(c, t));
        State {
            t,
            deck: DeckMotion::still(),
            platform: PlatformCommand::CommandedPose { tx: x[0], ty: x[1], h: x[2], a: x[3], b: x[4], c: x[5] },
            gangway: GangwayState { gamma: j[0], alpha: j[1], l5: j[2], l_pp: j[3], m_pp: self.m_pp },
        }
    }
}

/// Total energy (J) of the machine at state `s` on a still deck at the world's origin: the top
/// platform and the twelve leg parts written here from docs/model.md, the gangway from its
/// generated energies on the moving top platform.
fn total_energy(machine: &Machine, s: &State) -> f64 {
    use gangway::generated::gangway as model;
    use gangway::machine::base_coordinate_rates;
    use gangway::math::{rate_of, rx, ry, rz, twist_in_own_frame, value_of};
    let p = machine.parameters();
    let PlatformCommand::CommandedPose { tx, ty, h, a, b, c } = s.platform else { unreachable!("a commanded pose") };
    let rotation = rz(c.jet()) * rx(a.jet()) * ry(b.jet());
    let origin = Vector3::new(tx.jet(), ty.jet(), h.jet());
    let lift = |v: Vector3<f64>| v.map(Jet::from);
    let translational = |m: f64, c: &Vector3<Jet>| 0.5 * m * rate_of(c).norm_squared() + m * p.g * c.z.re;
    let centre = origin + rotation * lift(Vector3::new(0.0, 0.0, p.top_cg_z));
    let omega_hat = value_of(&rotation).transpose() * rate_of(&rotation);
    let omega = Vector3::new(omega_hat[(2, 1)], omega_hat[(0, 2)], omega_hat[(1, 0)]);
    let mut energy = translational(p.m_top, &centre) + 0.5 * (0..3).map(|k| p.I_top[k] * omega[k] * omega[k]).sum::<f64>();
    let geo = newton_euler::Hexapod::from(p);
    for i in 0..6 {
        let (theta_b, theta_t) = newton_euler::joint_angles(&geo, i);
        let base = lift(Vector3::new(p.hex_r_base * theta_b.cos(), p.hex_r_base * theta_b.sin(), 0.0));
        let top = lift(Vector3::new(p.hex_r_top * theta_t.cos(), p.hex_r_top * theta_t.sin(), 0.0));
        let leg = origin + rotation * top - base;
        let length = num_dual::DualNum::sqrt(&leg.dot(&leg));
        let axis = leg / length;
        let axis_rate = rate_of(&axis).norm_squared();
        energy += translational(p.m_leg_lower, &(base + axis * Jet::from(p.d_leg_lower))) + 0.5 * p.I_leg_lower * axis_rate;
        energy += translational(p.m_leg_upper, &(base + leg - axis * Jet::from(p.d_leg_upper))) + 0.5 * p.I_leg_upper * axis_rate;
    }
    let twist = twist_in_own_frame(&origin, &rotation);
    let (rates, _) = base_coordinate_rates(&twist);
    let g = &s.gangway;
    let joints = [g.gamma, g.alpha, g.l5, g.l_pp];
    let q = nalgebra::SVector::<f64, 10>::from_fn(|k, _| if k < 4 { joints[k].value } else { 0.0 });
    let qd = nalgebra::SVector::<f64, 10>::from_fn(|k, _| if k < 4 { joints[k].rate } else { rates[k - 4] });
    let gravity = value_of(&rotation).transpose() * Vector3::new(0.0, 0.0, -p.g);
    let inputs = model::Inputs { gravity_x: gravity.x, gravity_y: gravity.y, gravity_z: gravity.z, m_pp: g.m_pp };
    let d = model::DerivedParameters::new(&p.gangway);
    energy += model::kinetic_energy(&d, &inputs, &q, &qd) + model::potential_energy(&d, &inputs, &q);
    // The generated potential is relative to T's origin; the origin itself is at height h.
    energy + machine.dynamics().total_mass(g.m_pp) * p.g * h.value
}

#[test]
fn power_balance_of_the_whole_hexapod_mechanism_holds_on_a_still_deck() {
    // Σ F_i·l̇_i + T1·γ̇ + T2·α̇ + F5·l̇5 + F_pp·l̇_pp = d(T + V)/dt along a smooth trajectory of
    // all six platform coordinates and the gangway; d/dt by a five-point central difference.
    let machine = Machine::new(Parameters { leg_min: 0.4, leg_max: 1.1, ..hexapod_parameters() });
    let motion = Motion {
        x: [
            [0.0, 0.03, 0.8, 0.2],
            [0.0, 0.025, 1.2, 1.1],
            [0.65, 0.03, 0.9, 0.0],
            [0.0, 0.06, 1.1, 0.3],
            [0.0, 0.05, 0.7, 1.0],
            [0.0, 0.07, 0.6, 2.0],
        ],
        joints: [[0.3, 0.5, 0.5, 0.0], [0.1, 0.15, 0.8, 0.2], [2.2, 0.3, 0.6, 0.0], [1.0, 0.6, 0.4, 0.5]],
        m_pp: 75.0,
    };
    for step in 0..40 {
        let t = 0.37 * step as f64;
        let state = motion.state(t);
        let f = machine.solve(&state, LoadModel::Full).expect("the trajectory stays in range");
        let g = &state.gangway;
        let mut terms: Vec<f64> = (0..6).map(|i| f.legs[i] * f.leg_rates[i]).collect();
        terms.extend([f.T1 * g.gamma.rate, f.T2 * g.alpha.rate, f.F5 * g.l5.rate, f.F_pp * g.l_pp.rate]);
        let power: f64 = terms.iter().sum();
        let dt = 1e-3;
        let e = |k: f64| total_energy(&machine, &motion.state(t + k * dt));
        let energy_rate = (e(-2.0) - 8.0 * e(-1.0) + 8.0 * e(1.0) - e(2.0)) / (12.0 * dt);
        let scale = terms.iter().map(|x| x.abs()).fold(1.0, f64::max);
        assert!((power - energy_rate).abs() <= 1e-10 * scale, "t = {t}: power {power} W vs dE/dt {energy_rate} W (terms {terms:?})");
        // The legs' rates are J_q·Ẋ.
        let x = state.platform;
        let PlatformCommand::CommandedPose { tx, ty, h, a, b, c } = x else { unreachable!() };
        let legs = machine.hexapod().legs(machine.parameters(), [tx.value, ty.value, h.value, a.value, b.value, c.value]);
        let rates = legs.jacobian * nalgebra::Vector6::new(tx.rate, ty.rate, h.rate, a.rate, b.rate, c.rate);
        for i in 0..6 {
            assert!((rates[i] - f.leg_rates[i]).abs() <= 1e-14, "l̇_{}", i + 1);
        }
    }
}

#[test]
fn a_pose_outside_the_stroke_names_the_leg_and_a_singular_pose_is_refused() {
    let p = hexapod_parameters();
    let machine = Machine::new(p);
    let pose = |tx: f64, ty: f64, h: f64| PlatformCommand::CommandedPose {
        tx: Trajectory::at_rest(tx),
        ty: Trajectory::at_rest(ty),
        h: Trajectory::at_rest(h),
        a: Trajectory::at_rest(0.0),
        b: Trajectory::at_rest(0.0),
        c: Trajectory::at_rest(0.0),
    };
    // Shifted towards −x: the legs whose base joints are at ±10° (legs 1, 2) lengthen most.
    let state = State { t: 0.0, deck: DeckMotion::still(), platform: pose(-0.25, 0.0, p.h0), gangway: still_gangway(0.0) };
    match machine.solve(&state, LoadModel::Full) {
        Err(SolveError::LegOutOfStroke { leg, length, max, .. }) => {
            assert_eq!((leg, max), (1, p.leg_max));
            assert!(length > max);
        }
        other => panic!("expected leg 1 outside its stroke, got {other:?}"),
    }
    // Along −y, leg 4's base joint (130°) is nearest and its top joint (170°) farthest.
    let state = State { t: 0.0, deck: DeckMotion::still(), platform: pose(0.0, 0.15, p.h0), gangway: still_gangway(0.0) };
    let message = machine.solve(&state, LoadModel::Full).unwrap_err().to_string();
    let lengths = machine.hexapod().legs(&p, [0.0, 0.15, p.h0, 0.0, 0.0, 0.0]).lengths;
    let first = lengths.iter().position(|l| !(p.leg_min..=p.leg_max).contains(l)).unwrap() + 1;
    assert!(message.starts_with(&format!("leg {first} is ")), "{message} ({lengths:?})");
    // A hexapod with every leg vertical cannot resist a turn about z: singular.
    let vertical = Parameters { hex_r_top: 0.5, hex_beta_base_deg: 60.0, hex_beta_top_deg: 60.0, ..p };
    let error = Machine::new(vertical).solve(&State::still(p.h0, still_gangway(0.0)), LoadModel::Full).unwrap_err();
    assert!(error.to_string().contains("the actuator Jacobian J_q is singular"), "{error}");
}

#[test]
fn hold_and_a_commanded_tx_ty_or_c_are_refused_for_the_3upu_up_naming_the_kind() {
    let machine = Machine::new(Parameters::default());
    let held = State { platform: PlatformCommand::Hold, ..State::still(0.65, still_gangway(0.0)) };
    let error = machine.solve(&held, LoadModel::Full).unwrap_err().to_string();
    assert_eq!(error, "holding the top platform still in the world (`hold`) is a motion of the 6ups hexapod: the 3upu-up platform cannot move so");
    let zero = Trajectory::at_rest(0.0);
    let shifted = State {
        platform: PlatformCommand::CommandedPose { tx: Trajectory::at_rest(0.01), ty: zero, h: Trajectory::at_rest(0.65), a: zero, b: zero, c: zero },
        ..State::still(0.65, still_gangway(0.0))
    };
    let error = machine.solve(&shifted, LoadModel::Full).unwrap_err().to_string();
    assert!(error.contains("a commanded tx, ty or c") && error.contains("the 3upu-up platform cannot move so"), "{error}");
    // The hexapod solves both, and reports six legs.
    let hexapod = Machine::new(hexapod_parameters());
    for state in [held, shifted] {
        let forces = hexapod.solve(&state, LoadModel::Full).unwrap();
        assert_eq!((forces.legs.len(), forces.leg_lengths.len(), forces.leg_rates.len()), (6, 6, 6));
    }
}
