//! The platform's virtual-work leg forces against a Newton–Euler solution of the same mechanism
//! written separately from docs/model.md (tests/common/newton_euler.rs), and against statics.

use crate::common;

use crate::newton_euler;



use crate::load_models;

use load_models::{equivalent_cog_load, gangway_mass, gravity_and_acceleration_in_t, levelled, static_load};

use common::Random;
use gangway::machine::Wrench;
use gangway::math::jet;
use gangway::{DeckMotion, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, State};
use nalgebra::Vector3;

fn random_deck(random: &mut Random) -> DeckMotion {
    let pose = [
        random.uniform(-2.0, 2.0),
        random.uniform(-2.0, 2.0),
        random.uniform(-1.5, 1.5),
        random.uniform(-0.15, 0.15),
        random.uniform(-0.1, 0.1),
        random.uniform(-3.0, 3.0),
    ];
    let rate = std::array::from_fn(|k| if k < 3 { random.uniform(-1.5, 1.5) } else { random.uniform(-0.2, 0.2) });
    let acceleration = std::array::from_fn(|k| if k < 3 { random.uniform(-2.0, 2.0) } else { random.uniform(-0.3, 0.3) });
    DeckMotion { pose, rate, acceleration }
}

fn random_parameters(random: &mut Random) -> Parameters {
    let mut p = Parameters::default();
    p.top_cg_z = random.uniform(-0.05, 0.1);
    p.I_top = [random.uniform(0.8, 1.5), random.uniform(0.8, 1.5), random.uniform(1.5, 3.0)];
    p.m_leg_lower *= random.uniform(0.7, 1.3);
    p.m_leg_upper *= random.uniform(0.7, 1.3);
    p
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

#[test]
fn virtual_work_leg_forces_match_newton_euler_with_the_deck_moving() {
    // Random deck motion in six degrees of freedom, a commanded platform motion and a random
    // gangway load: the two formulations agree to round-off.
    let mut random = Random::new(31);
    for _ in 0..200 {
        let p = random_parameters(&mut random);
        let machine = Machine::new(p);
        let deck = random_deck(&mut random);
        let x = [random.uniform(0.6, 0.7), random.uniform(-0.12, 0.12), random.uniform(-0.12, 0.12)];
        let x_d = [random.uniform(-0.2, 0.2), random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3)];
        let x_dd = [random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0), random.uniform(-1.0, 1.0)];
        let load = Wrench {
            force: Vector3::new(random.uniform(-500.0, 500.0), random.uniform(-500.0, 500.0), random.uniform(-3000.0, 0.0)),
            moment: Vector3::new(random.uniform(-2000.0, 2000.0), random.uniform(-4000.0, 4000.0), random.uniform(-300.0, 300.0)),
        };
        let jets = std::array::from_fn(|k| jet(x[k], x_d[k], x_dd[k]));
        let deck_rotation = deck.rotation();
        let deck_motion = gangway::math::twist_in_own_frame(&deck.position(), &deck_rotation);
        let gravity = gangway::math::value_of(&deck_rotation).transpose() * Vector3::new(0.0, 0.0, -p.g);
        let pose = machine.geometry().poses(&p, jets);
        let (virtual_work, _) = machine.geometry().leg_forces(&p, &deck_motion, &gravity, &pose, &load).expect("regular pose");
        let reference = newton_euler::leg_forces(
            &newton_euler::Geometry::from(&p),
            &newton_euler::Deck::from(&deck),
            x,
            x_d,
            x_dd,
            load.force.into(),
            load.moment.into(),
        );
        let scale = reference.iter().map(|f| f.abs()).fold(0.0, f64::max);
        for i in 0..3 {
            assert!(
                (virtual_work[i] - reference[i]).abs() <= 1e-12 * scale,
                "F{}: virtual work {} vs Newton–Euler {}",
                i + 1,
                virtual_work[i],
                reference[i]
            );
        }
    }
}

#[test]
fn the_full_solve_matches_newton_euler_with_the_levelled_platform_on_a_moving_deck() {
    // Through Gangway::solve: levelling from the deck attitude, the full gangway load, then the
    // leg forces, checked with Newton–Euler given the same platform motion and load.
    let mut random = Random::new(32);
    for _ in 0..100 {
        let p = random_parameters(&mut random);
        let machine = Machine::new(p);
        let deck = random_deck(&mut random);
        let h = [random.uniform(0.62, 0.68), random.uniform(-0.1, 0.1), random.uniform(-0.5, 0.5)];
        let state = State { t: 0.0, deck, platform: PlatformCommand::Level { h: h.into() }, gangway: random_gangway(&mut random) };
        let forces = machine.solve(&state, LoadModel::Full).expect("solvable");
        let x = machine.platform_coordinates(&state).unwrap();
        let reference = newton_euler::leg_forces(
            &newton_euler::Geometry::from(&p),
            &newton_euler::Deck::from(&deck),
            x.map(|j| j.re),
            x.map(gangway::math::rate),
            x.map(gangway::math::acceleration),
            forces.load.force.into(),
            forces.load.moment.into(),
        );
        let scale = reference.iter().map(|f| f.abs()).fold(0.0, f64::max);
        for i in 0..3 {
            assert!((forces.legs[i] - reference[i]).abs() <= 1e-12 * scale, "F{}: {} vs {}", i + 1, forces.legs[i], reference[i]);
        }
    }
}

fn at_rest(h: f64, gangway: GangwayState) -> State {
    State { t: 0.0, deck: DeckMotion::still(), platform: PlatformCommand::Level { h: [h, 0.0, 0.0].into() }, gangway }
}

fn still_gangway(m_pp: f64) -> GangwayState {
    GangwayState { gamma: [0.4, 0.0, 0.0].into(), alpha: [0.1, 0.0, 0.0].into(), l5: [2.2, 0.0, 0.0].into(), l_pp: [1.2, 0.0, 0.0].into(), m_pp }
}

#[test]
fn at_rest_massless_legs_carry_the_weight_of_platform_gangway_and_person_vertically() {
    // Level deck, nothing moving, legs without mass: the joint forces are axial, so the legs'
    // vertical components carry the top platform, the gangway and the person.
    let mut p = Parameters::default();
    p.m_leg_lower = 0.0;
    p.m_leg_upper = 0.0;
    let machine = Machine::new(p);
    for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
        let forces = machine.solve(&at_rest(p.h0, still_gangway(80.0)), load).unwrap();
        let legs = machine.geometry().legs(&p, [p.h0, 0.0, 0.0]);
        let vertical: f64 = (0..3).map(|i| forces.legs[i] * legs.axes[i].z).sum();
        let weight = (p.m_top + machine.dynamics().total_mass(80.0)) * p.g;
        assert!((vertical - weight).abs() <= 1e-9 * weight, "{}: legs carry {vertical} N of {weight} N", load.name());
    }
}

#[test]
fn without_a_gangway_the_three_legs_carry_equal_loads() {
    // Symmetry: legs at 120° and the platform's centre of mass on the axis.
    let mut p = Parameters::default();
    let g = &mut p.gangway;
    (g.m_slew, g.m_main, g.m_tele, g.m_cyl_barrel, g.m_cyl_rod) = (0.0, 0.0, 0.0, 0.0, 0.0);
    g.I_slew = [0.0; 3];
    g.I_main = [0.0; 3];
    g.I_tele = [0.0; 3];
    g.I_cyl_barrel = 0.0;
    g.I_cyl_rod = 0.0;
    let machine = Machine::new(p);
    for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
        let f = machine.solve(&at_rest(p.h0, still_gangway(0.0)), load).unwrap().legs;
        assert!(f[0] > 0.0, "the legs push");
        assert!((f[0] - f[1]).abs() <= 1e-12 * f[0] && (f[1] - f[2]).abs() <= 1e-12 * f[0], "{}: {f:?}", load.name());
    }
}

#[test]
fn static_and_full_loads_agree_when_nothing_moves_and_the_gangway_weight_is_on_the_axis() {
    // Only the slewing base has mass: its centre of gravity is on z_T, so the point mass at the
    // T origin and the exact wrench are the same load.
    let mut p = Parameters::default();
    let g = &mut p.gangway;
    (g.m_main, g.m_tele, g.m_cyl_barrel, g.m_cyl_rod) = (0.0, 0.0, 0.0, 0.0);
    let machine = Machine::new(p);
    let state = at_rest(p.h0, still_gangway(0.0));
    let full = machine.solve(&state, LoadModel::Full).unwrap();
    let point = machine.solve(&state, LoadModel::Static).unwrap();
    let cog = machine.solve(&state, LoadModel::EquivalentCog).unwrap();
    for i in 0..3 {
        assert!((full.legs[i] - point.legs[i]).abs() <= 1e-12 * full.legs[i].abs(), "{:?} vs {:?}", full.legs, point.legs);
        assert!((full.legs[i] - cog.legs[i]).abs() <= 1e-12 * full.legs[i].abs());
    }
    assert!((full.load.force - point.load.force).norm() <= 1e-12 * full.load.force.norm());
    assert!(full.load.moment.norm() <= 1e-12 * full.load.force.norm());
}

#[test]
fn equivalent_cog_equals_full_when_nothing_moves() {
    // At rest the exact wrench is the weight at the combined centre of gravity.
    let p = Parameters::default();
    let machine = Machine::new(p);
    let state = at_rest(p.h0, still_gangway(80.0));
    let full = machine.solve(&state, LoadModel::Full).unwrap();
    let cog = machine.solve(&state, LoadModel::EquivalentCog).unwrap();
    assert!((full.load.force - cog.load.force).norm() <= 1e-12 * full.load.force.norm());
    assert!((full.load.moment - cog.load.moment).norm() <= 1e-12 * full.load.moment.norm());
}

/// The trajectory of the power-balance test: platform and gangway coordinates as
/// `centre + amplitude·sin(frequency·t + phase)`, each with its two derivatives.
fn sinusoid(centre: f64, amplitude: f64, frequency: f64, phase: f64, t: f64) -> [f64; 3] {
    let (s, c) = (frequency * t + phase).sin_cos();
    [centre + amplitude * s, amplitude * frequency * c, -amplitude * frequency * frequency * s]
}

struct Trajectory {
    x: [[f64; 4]; 3],
    joints: [[f64; 4]; 4],
    m_pp: f64,
}

impl Trajectory {
    fn state(&self, t: f64) -> State {
        let x: [[f64; 3]; 3] = std::array::from_fn(|k| sinusoid(self.x[k][0], self.x[k][1], self.x[k][2], self.x[k][3], t));
        let j: [[f64; 3]; 4] = std::array::from_fn(|k| {
            sinusoid(self.joints[k][0], self.joints[k][1], self.joints[k][2], self.joints[k][3], t)
        });
        State {
            t,
            deck: DeckMotion::still(),
            platform: PlatformCommand::Commanded { h: x[0].into(), a: x[1].into(), b: x[2].into() },
            gangway: GangwayState { gamma: j[0].into(), alpha: j[1].into(), l5: j[2].into(), l_pp: j[3].into(), m_pp: self.m_pp },
        }
    }
}

/// Total energy (J) of the machine at state `s` on a still deck: top platform and leg parts
/// written here from docs/model.md, the gangway from its generated energies on the moving platform.
fn total_energy(machine: &Machine, s: &State) -> f64 {
    use gangway::generated::gangway as model;
    use gangway::machine::base_coordinate_rates;
    use gangway::math::{rate_of, rx, ry, twist_in_own_frame, value_of, Jet};
    let p = machine.parameters();
    let PlatformCommand::Commanded { h, a, b } = s.platform else { unreachable!("commanded trajectory") };
    let (h, a, b) = (h.jet(), a.jet(), b.jet());
    let rotation = rx(a) * ry(b);
    let origin = Vector3::new(Jet::from(0.0), Jet::from(0.0), h);
    let lift = |v: Vector3<f64>| v.map(Jet::from);
    let translational = |m: f64, c: &Vector3<Jet>| 0.5 * m * rate_of(c).norm_squared() + m * p.g * c.z.re;
    // Top platform.
    let centre = origin + rotation * lift(Vector3::new(0.0, 0.0, p.top_cg_z));
    let omega_hat = value_of(&rotation).transpose() * rate_of(&rotation);
    let omega = Vector3::new(omega_hat[(2, 1)], omega_hat[(0, 2)], omega_hat[(1, 0)]);
    let mut energy = translational(p.m_top, &centre) + 0.5 * (0..3).map(|k| p.I_top[k] * omega[k] * omega[k]).sum::<f64>();
    // Legs: two slender parts each.
    let geometry = machine.geometry();
    for i in 0..3 {
        let base = lift(geometry.base_joints[i]);
        let leg = origin + rotation * lift(geometry.top_joints[i]) - base;
        let length = num_dual::DualNum::sqrt(&leg.dot(&leg));
        let axis = leg / length;
        let axis_rate = rate_of(&axis).norm_squared();
        energy += translational(p.m_leg_lower, &(base + axis * Jet::from(p.d_leg_lower))) + 0.5 * p.I_leg_lower * axis_rate;
        energy += translational(p.m_leg_upper, &(base + leg - axis * Jet::from(p.d_leg_upper))) + 0.5 * p.I_leg_upper * axis_rate;
    }
    // The gangway on the moving top platform.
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
    // The generated potential is relative to the T origin; the origin itself is at height h.
    energy + machine.dynamics().total_mass(g.m_pp) * p.g * h.re
}

#[test]
fn power_balance_of_the_whole_mechanism_holds_on_a_still_deck() {
    // Σ F_i·l̇_i + T1·γ̇ + T2·α̇ + F5·l̇5 + F_pp·l̇_pp = d(T + V)/dt along a smooth trajectory of
    // the platform and the gangway; d/dt by a five-point central difference (error ~ h⁴).
    let machine = Machine::new(Parameters::default());
    let trajectory = Trajectory {
        x: [[0.65, 0.03, 0.9, 0.0], [0.0, 0.06, 1.1, 0.3], [0.0, 0.05, 0.7, 1.0]],
        joints: [[0.3, 0.5, 0.5, 0.0], [0.1, 0.15, 0.8, 0.2], [2.2, 0.3, 0.6, 0.0], [1.0, 0.6, 0.4, 0.5]],
        m_pp: 75.0,
    };
    for step in 0..40 {
        let t = 0.37 * step as f64;
        let state = trajectory.state(t);
        let f = machine.solve(&state, LoadModel::Full).expect("the trajectory stays in range");
        let PlatformCommand::Commanded { h, a, b } = state.platform else { unreachable!() };
        let legs = machine.geometry().legs(machine.parameters(), [h.value, a.value, b.value]);
        let leg_rates = legs.jacobian * Vector3::new(h.rate, a.rate, b.rate);
        let g = &state.gangway;
        let terms = [
            f.legs[0] * leg_rates[0],
            f.legs[1] * leg_rates[1],
            f.legs[2] * leg_rates[2],
            f.T1 * g.gamma.rate,
            f.T2 * g.alpha.rate,
            f.F5 * g.l5.rate,
            f.F_pp * g.l_pp.rate,
        ];
        let power: f64 = terms.iter().sum();
        let dt = 1e-3;
        let e = |k: f64| total_energy(&machine, &trajectory.state(t + k * dt));
        let energy_rate = (e(-2.0) - 8.0 * e(-1.0) + 8.0 * e(1.0) - e(2.0)) / (12.0 * dt);
        let scale = terms.iter().map(|x| x.abs()).fold(1.0, f64::max);
        assert!((power - energy_rate).abs() <= 1e-10 * scale, "t = {t}: power {power} W vs dE/dt {energy_rate} W (terms {terms:?})");
    }
}

/// A commanded platform `[h, a, b]`, each `[value, rate, acceleration]`.
fn commanded(x: [[f64; 3]; 3]) -> PlatformCommand {
    PlatformCommand::Commanded { h: x[0].into(), a: x[1].into(), b: x[2].into() }
}

fn assert_wrench_close(what: &str, got: &Wrench, expected: &Wrench, tolerance: f64) {
    let scale = expected.force.norm().max(expected.moment.norm());
    assert!((got.force - expected.force).norm() <= tolerance * scale, "{what}: force {} vs {}", got.force, expected.force);
    assert!((got.moment - expected.moment).norm() <= tolerance * scale, "{what}: moment {} vs {}", got.moment, expected.moment);
}

#[test]
fn equivalent_cog_equals_the_full_load_at_rest_on_a_tilted_platform_on_a_rolled_yawed_deck() {
    // Nothing moves, but the deck is rolled, pitched and yawed and the platform commanded to a
    // tilt of its own: gravity in T is far from −z_T. At rest the exact wrench is the weight at the
    // combined centre of gravity along the true gravity direction, so the two loads and the leg
    // forces they give are the same.
    let p = Parameters::default();
    let machine = Machine::new(p);
    let deck = DeckMotion { pose: [0.4, -0.3, 0.2, 0.15, -0.05, 0.8], rate: [0.0; 6], acceleration: [0.0; 6] };
    for (a, b) in [(0.1, -0.07), (0.12, 0.09), (0.0, 0.0)] {
        let state = State { t: 0.0, deck, platform: commanded([[0.66, 0.0, 0.0], [a, 0.0, 0.0], [b, 0.0, 0.0]]), gangway: still_gangway(80.0) };
        let full = machine.solve(&state, LoadModel::Full).unwrap();
        let cog = machine.solve(&state, LoadModel::EquivalentCog).unwrap();
        assert_wrench_close(&format!("a = {a}, b = {b}"), &cog.load, &full.load, 1e-12);
        let scale = full.legs.iter().map(|f| f.abs()).fold(0.0, f64::max);
        for i in 0..3 {
            assert!((full.legs[i] - cog.legs[i]).abs() <= 1e-12 * scale, "F{}: {:?} vs {:?}", i + 1, full.legs, cog.legs);
        }
        // Gravity in T is not along −z_T: the check could tell the true direction from −z_T.
        let (gravity, _) = gravity_and_acceleration_in_t(&p, &deck, [[0.66, 0.0, 0.0], [a, 0.0, 0.0], [b, 0.0, 0.0]]);
        assert!(gravity.xy().norm() > 0.05 * p.g, "gravity in T {gravity}");
    }
}

#[test]
fn the_static_force_equals_the_full_force_on_a_purely_translating_deck_with_the_gangway_still() {
    // The deck surges, sways and heaves with accelerations but does not rotate, the platform is
    // level and still relative to it, the gangway is still: every body has the T origin's
    // acceleration, so the exact force is the total mass times (g − a), which is the static
    // load's force.
    let p = Parameters::default();
    let machine = Machine::new(p);
    let deck = DeckMotion { pose: [1.0, -0.5, 0.7, 0.0, 0.0, 0.0], rate: [0.4, -0.3, 0.8, 0.0, 0.0, 0.0], acceleration: [0.8, -0.6, 1.5, 0.0, 0.0, 0.0] };
    for m_pp in [0.0, 80.0] {
        let state = State { t: 0.0, deck, platform: PlatformCommand::Level { h: [p.h0, 0.0, 0.0].into() }, gangway: still_gangway(m_pp) };
        let full = machine.solve(&state, LoadModel::Full).unwrap();
        let point = machine.solve(&state, LoadModel::Static).unwrap();
        assert!((point.load.force - full.load.force).norm() <= 1e-12 * full.load.force.norm(), "{} vs {}", point.load.force, full.load.force);
        // And both are m·(g − a) with a the deck's own acceleration.
        let expected = gangway_mass(&p, m_pp) * (Vector3::new(0.0, 0.0, -p.g) - Vector3::new(0.8, -0.6, 1.5));
        assert!((full.load.force - expected).norm() <= 1e-12 * expected.norm(), "{} vs {expected}", full.load.force);
    }
}

#[test]
fn static_and_equivalent_cog_loads_match_their_definitions_on_a_moving_tilted_platform() {
    // Random deck motion in six degrees of freedom, the platform commanded (moving) or levelled,
    // the gangway moving: the static load is m·(g − a_T) in T with no moment, a_T the T origin's
    // acceleration; the equivalent-cog load is the weight along the true gravity in T at every
    // body's centre of mass. Both written here from docs/model.md's definitions and forward
    // kinematics, sharing nothing with the solver.
    let mut random = Random::new(33);
    let mut checked = 0;
    for case in 0..100 {
        let p = random_parameters(&mut random);
        let machine = Machine::new(p);
        let deck = random_deck(&mut random);
        let gangway = random_gangway(&mut random);
        let h = [random.uniform(0.62, 0.68), random.uniform(-0.1, 0.1), random.uniform(-0.5, 0.5)];
        let x = if case % 2 == 0 {
            [h, [random.uniform(-0.12, 0.12), random.uniform(-0.3, 0.3), random.uniform(-1.0, 1.0)], [random.uniform(-0.12, 0.12), random.uniform(-0.3, 0.3), random.uniform(-1.0, 1.0)]]
        } else {
            levelled(&deck, h)
        };
        let platform = if case % 2 == 0 { commanded(x) } else { PlatformCommand::Level { h: h.into() } };
        let state = State { t: 0.0, deck, platform, gangway };
        let (point, cog) = match (machine.solve(&state, LoadModel::Static), machine.solve(&state, LoadModel::EquivalentCog)) {
            (Ok(point), Ok(cog)) => (point, cog),
            // A sampled pose may put a leg outside its stroke: that is the solver's business.
            (Err(gangway::SolveError::LegOutOfStroke { .. }), _) => continue,
            (Err(e), _) | (_, Err(e)) => panic!("{e}"),
        };
        assert_wrench_close("static", &point.load, &static_load(&p, &deck, x, gangway.m_pp), 1e-12);
        assert_eq!(point.load.moment, Vector3::zeros(), "the static load has no moment");
        assert_wrench_close("equivalent-cog", &cog.load, &equivalent_cog_load(&p, &deck, x, &gangway), 1e-12);
        checked += 1;
    }
    assert!(checked >= 60, "only {checked} of 100 sampled states were within the strokes");
}
