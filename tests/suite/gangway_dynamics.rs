//! The generated gangway dynamics against formulations that share no code with the generator:
//! Lagrange's equations evaluated numerically by automatic differentiation (hyper-dual numbers)
//! of the generated energies and of an independent energy written from docs/model.md, the structure
//! of the mass matrix, and the power balance along a trajectory.

use crate::common;

use common::{assert_close, assert_each_close, Random};
use ::gangway::generated::{gangway, gangway_fixed_base};
use nalgebra::SVector;
use num_dual::{Dual64, HyperDual64};


use crate::independent;

/// Parameters around the defaults (±20 %), with a person of nonzero inertia.
fn random_parameters(random: &mut Random) -> gangway::Parameters<f64> {
    let mut p = gangway::Parameters::default().map(|x| x * random.uniform(0.8, 1.2));
    p.I_pp = [random.uniform(0.5, 2.0), random.uniform(5.0, 15.0), random.uniform(5.0, 15.0)];
    p.sigma = random.uniform(1.2, 1.9);
    p.psi_c = random.uniform(2.8, 3.5);
    p
}

fn random_inputs(random: &mut Random) -> gangway::Inputs<f64> {
    // Gravity of 9.81 m/s² in a platform tilted by up to about 0.3 rad.
    let (tilt_x, tilt_y) = (random.uniform(-0.3, 0.3), random.uniform(-0.3, 0.3));
    let g = 9.81;
    gangway::Inputs {
        gravity_x: g * tilt_y.sin(),
        gravity_y: -g * tilt_y.cos() * tilt_x.sin(),
        gravity_z: -g * tilt_y.cos() * tilt_x.cos(),
        m_pp: random.uniform(0.0, 120.0),
    }
}

/// A gangway state: γ, α, l5, l_pp and the base coordinates (positions zero at the instant).
fn random_state(random: &mut Random) -> (SVector<f64, 10>, SVector<f64, 10>, SVector<f64, 10>) {
    let l5 = random.uniform(1.6, 2.8);
    let mut q = SVector::<f64, 10>::zeros();
    q[0] = random.uniform(-3.1, 3.1);
    q[1] = random.uniform(-0.6, 0.6);
    q[2] = l5;
    q[3] = random.uniform(0.0, l5);
    (q, random.vector::<10>(-1.0, 1.0), random.vector::<10>(-2.0, 2.0))
}

fn fixed_base_parameters(p: &gangway::Parameters<f64>) -> gangway_fixed_base::Parameters<f64> {
    // Both variants come from one model file and share the parameter names.
    toml::from_str(&toml::to_string(p).expect("parameters serialise")).expect("same fields")
}

/// Lagrange's equations `d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q` by hyper-dual differentiation of energy
/// functions `kinetic(q, q̇)` and `potential(q)`.
fn lagrange<const N: usize>(
    kinetic: impl Fn(&[HyperDual64; N], &[HyperDual64; N]) -> HyperDual64,
    potential: impl Fn(&[HyperDual64; N]) -> HyperDual64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|j, _| {
        // d/dt ∂T/∂q̇_j: ε1 along q̇_j, ε2 along the motion (q̇, q̈).
        let position: [HyperDual64; N] = std::array::from_fn(|i| HyperDual64::new(q[i], 0.0, qd[i], 0.0));
        let rate: [HyperDual64; N] =
            std::array::from_fn(|i| HyperDual64::new(qd[i], if i == j { 1.0 } else { 0.0 }, qdd[i], 0.0));
        let momentum_rate = kinetic(&position, &rate).eps1eps2;
        // ∂T/∂q_j and ∂V/∂q_j: ε1 along q_j.
        let position: [HyperDual64; N] =
            std::array::from_fn(|i| HyperDual64::new(q[i], if i == j { 1.0 } else { 0.0 }, 0.0, 0.0));
        let rate: [HyperDual64; N] = std::array::from_fn(|i| HyperDual64::new(qd[i], 0.0, 0.0, 0.0));
        momentum_rate - kinetic(&position, &rate).eps1 + potential(&position).eps1
    })
}

/// `v` with a time coordinate τ appended: position `tau`, rate `tau_rate`, acceleration 0.
fn with_time(v: &SVector<f64, 10>, tau: f64) -> SVector<f64, 11> {
    SVector::<f64, 11>::from_fn(|i, _| if i < 10 { v[i] } else { tau })
}

#[test]
fn moving_base_inverse_dynamics_matches_lagrange_of_an_independent_energy() {
    // Every coordinate (four joints, six base coordinates) at random states with the base
    // moving: the generated Q against Lagrange's equations of the energy written from docs/model.md,
    // coordinate by coordinate.
    let mut random = Random::new(11);
    let still = independent::BaseTrajectory::still();
    for _ in 0..100 {
        let p = random_parameters(&mut random);
        let inputs = random_inputs(&mut random);
        let (q, qd, qdd) = random_state(&mut random);
        let d = gangway::DerivedParameters::new(&p);
        let generated = gangway::inverse_dynamics(&d, &inputs, &q, &qd, &qdd);
        let gravity = [inputs.gravity_x, inputs.gravity_y, inputs.gravity_z];
        let expected = lagrange(
            |q, qd| independent::kinetic_energy(&p, &still, inputs.m_pp, q, qd),
            |q| independent::potential_energy(&p, &still, inputs.m_pp, gravity, q),
            &with_time(&q, 0.0),
            &with_time(&qd, 0.0),
            &with_time(&qdd, 0.0),
        );
        assert_each_close("Q (moving base)", &generated, &expected.fixed_rows::<10>(0).into_owned(), 1e-10, 1e-3);
    }
}

/// Joint forces and the base wrench (the negative of the load on the platform) in the order of
/// the generated model's coordinates.
fn as_generalized_forces(joints: [f64; 4], load_force: &nalgebra::Vector3<f64>, load_moment: &nalgebra::Vector3<f64>) -> SVector<f64, 10> {
    SVector::<f64, 10>::from_fn(|k, _| match k {
        0..=3 => joints[k],
        4..=6 => -load_force[k - 4],
        _ => -load_moment[k - 7],
    })
}

/// The reference: Lagrange's equations in the world with the platform moving along `trajectory`
/// (time τ a coordinate with rate 1) and six virtual platform displacements at zero with zero
/// rates, whose generalized forces are the wrench the platform applies to the gangway.
fn world_frame_forces(
    p: &gangway::Parameters<f64>,
    trajectory: &independent::BaseTrajectory,
    m_pp: f64,
    tau: f64,
    (q, qd, qdd): (&SVector<f64, 10>, &SVector<f64, 10>, &SVector<f64, 10>),
) -> SVector<f64, 10> {
    let frozen = |v: &SVector<f64, 10>, time: f64| SVector::<f64, 11>::from_fn(|k, _| match k {
        0..=3 => v[k],
        10 => time,
        _ => 0.0,
    });
    let expected = lagrange(
        |q, qd| independent::kinetic_energy(p, trajectory, m_pp, q, qd),
        |q| independent::potential_energy(p, trajectory, m_pp, [0.0, 0.0, -9.81], q),
        &frozen(q, tau),
        &frozen(qd, 1.0),
        &frozen(qdd, 0.0),
    );
    expected.fixed_rows::<10>(0).into_owned()
}

#[test]
fn joint_forces_and_platform_load_on_a_rolling_heaving_platform_match_an_inertial_formulation() {
    // End to end through the runtime: the platform moves in the world along a prescribed
    // trajectory (all six degrees of freedom); its twist and acceleration in T, gravity in T and
    // GangwayDynamics::forces give the joint forces and the load. The reference is Lagrange's
    // equations in the world frame with the platform motion as an explicit function of time,
    // and the load the generalized forces of six virtual platform displacements.
    let mut random = Random::new(18);
    for _ in 0..50 {
        let p = random_parameters(&mut random);
        let trajectory = independent::BaseTrajectory {
            amplitude: [1.5, 0.8, 2.0, 0.15, 0.08, 0.1],
            frequency: std::array::from_fn(|_| random.uniform(0.3, 1.2)),
            phase: std::array::from_fn(|_| random.uniform(0.0, 6.3)),
            ..Default::default()
        };
        let tau = random.uniform(0.0, 30.0);
        let (q, qd, qdd) = random_state(&mut random);
        let m_pp = random.uniform(10.0, 120.0);
        let g = 9.81;

        // The platform's motion at τ, differentiated in time with hyper-dual numbers.
        let (position, rotation) = trajectory.pose(HyperDual64::new(tau, 1.0, 1.0, 0.0));
        let r0 = rotation.map(|x| x.re);
        let (r0_dot, r0_ddot) = (rotation.map(|x| x.eps1), rotation.map(|x| x.eps1eps2));
        let vee = |m: nalgebra::Matrix3<f64>| nalgebra::Vector3::new(m[(2, 1)], m[(0, 2)], m[(1, 0)]);
        let base = ::gangway::math::FrameMotion {
            velocity: r0.transpose() * position.map(|x| x.eps1),
            angular_velocity: vee(r0.transpose() * r0_dot),
            acceleration: r0.transpose() * position.map(|x| x.eps1eps2),
            angular_acceleration: vee(r0_dot.transpose() * r0_dot + r0.transpose() * r0_ddot),
        };
        let gravity_in_t = r0.transpose() * nalgebra::Vector3::new(0.0, 0.0, -g);

        let dynamics = ::gangway::machine::GangwayDynamics::new(p);
        let state = ::gangway::GangwayState {
            gamma: [q[0], qd[0], qdd[0]].into(),
            alpha: [q[1], qd[1], qdd[1]].into(),
            l5: [q[2], qd[2], qdd[2]].into(),
            l_pp: [q[3], qd[3], qdd[3]].into(),
            m_pp,
        };
        let forces = dynamics.forces(&state, &base, &gravity_in_t).expect("the state is regular");
        let got = as_generalized_forces(
            [forces.slewing_torque, forces.luffing_torque, forces.telescoping_force, forces.person_force],
            &forces.load_force,
            &forces.load_moment,
        );
        let expected = world_frame_forces(&p, &trajectory, m_pp, tau, (&q, &qd, &qdd));
        assert_each_close("joint forces and load", &got, &expected, 1e-9, 1e-3);
        // F4 is the luffing torque over the cylinder's lever ∂l4/∂α.
        let (_, lever) = dynamics.cylinder_length(q[1]);
        assert!((forces.cylinder_force * lever - forces.luffing_torque).abs() <= 1e-9 * forces.luffing_torque.abs().max(1.0));
    }
}

#[test]
fn moving_base_energies_match_the_independent_energies_at_the_instant() {
    let mut random = Random::new(12);
    for _ in 0..100 {
        let p = random_parameters(&mut random);
        let inputs = random_inputs(&mut random);
        let (q, qd, _) = random_state(&mut random);
        let d = gangway::DerivedParameters::new(&p);
        let as_dual = |v: &SVector<f64, 11>| -> [Dual64; 11] { std::array::from_fn(|i| Dual64::from(v[i])) };
        let still = independent::BaseTrajectory::still();
        let kinetic = independent::kinetic_energy(&p, &still, inputs.m_pp, &as_dual(&with_time(&q, 0.0)), &as_dual(&with_time(&qd, 0.0))).re;
        let gravity = [inputs.gravity_x, inputs.gravity_y, inputs.gravity_z];
        let potential = independent::potential_energy(&p, &still, inputs.m_pp, gravity, &as_dual(&with_time(&q, 0.0))).re;
        let t = gangway::kinetic_energy(&d, &inputs, &q, &qd);
        let v = gangway::potential_energy(&d, &inputs, &q);
        assert!((t - kinetic).abs() <= 1e-12 * kinetic.abs().max(1.0), "T {t} vs {kinetic}");
        assert!((v - potential).abs() <= 1e-12 * potential.abs().max(1.0), "V {v} vs {potential}");
    }
}

#[test]
fn fixed_base_inverse_dynamics_matches_lagrange_of_the_generated_energies() {
    // The generated energies differentiated numerically (hyper-dual numbers) against the
    // generated Q: relative error far below 1e-7 for every coordinate.
    let mut random = Random::new(13);
    for _ in 0..200 {
        let p = fixed_base_parameters(&random_parameters(&mut random));
        let i = random_inputs(&mut random);
        let inputs = gangway_fixed_base::Inputs { gravity_x: i.gravity_x, gravity_y: i.gravity_y, gravity_z: i.gravity_z, m_pp: i.m_pp };
        let (q10, qd10, qdd10) = random_state(&mut random);
        let (q, qd, qdd) = (q10.fixed_rows::<4>(0).into_owned(), qd10.fixed_rows::<4>(0).into_owned(), qdd10.fixed_rows::<4>(0).into_owned());
        let d = gangway_fixed_base::DerivedParameters::new(&p);
        let dual_d = gangway_fixed_base::DerivedParameters::new(&p.map(HyperDual64::from));
        let dual_inputs = inputs.map(HyperDual64::from);
        let generated = gangway_fixed_base::inverse_dynamics(&d, &inputs, &q, &qd, &qdd);
        let expected = lagrange(
            |q, qd| gangway_fixed_base::kinetic_energy(&dual_d, &dual_inputs, &SVector::from(*q), &SVector::from(*qd)),
            |q| gangway_fixed_base::potential_energy(&dual_d, &dual_inputs, &SVector::from(*q)),
            &q,
            &qd,
            &qdd,
        );
        assert_each_close("Q (fixed base)", &generated, &expected, 1e-10, 1e-3);
    }
}

#[test]
fn fixed_base_equals_the_moving_base_at_rest() {
    // With the base still, the moving-base joint forces are the fixed-base ones.
    let mut random = Random::new(14);
    for _ in 0..100 {
        let p = random_parameters(&mut random);
        let inputs = random_inputs(&mut random);
        let (q, mut qd, mut qdd) = random_state(&mut random);
        for k in 4..10 {
            qd[k] = 0.0;
            qdd[k] = 0.0;
        }
        let moving = gangway::inverse_dynamics(&gangway::DerivedParameters::new(&p), &inputs, &q, &qd, &qdd);
        let fp = fixed_base_parameters(&p);
        let fi = gangway_fixed_base::Inputs { gravity_x: inputs.gravity_x, gravity_y: inputs.gravity_y, gravity_z: inputs.gravity_z, m_pp: inputs.m_pp };
        let first = |v: &SVector<f64, 10>| v.fixed_rows::<4>(0).into_owned();
        let fixed = gangway_fixed_base::inverse_dynamics(&gangway_fixed_base::DerivedParameters::new(&fp), &fi, &first(&q), &first(&qd), &first(&qdd));
        assert_close("joint forces", &first(&moving), &fixed, 1e-12);
    }
}

#[test]
fn mass_matrix_columns_are_unit_accelerations_and_the_fixed_base_matrix_is_positive_definite() {
    // M = ∂Q/∂q̈: column k equals Q at q̈ = e_k minus the bias; T = ½·q̇ᵀ·M·q̇. The fixed-base M
    // is symmetric positive definite. On the moving base it is positive semidefinite with one
    // null direction: slewing by +1 while the base yaws by −1 moves no body at all.
    let mut random = Random::new(15);
    for _ in 0..100 {
        let p = random_parameters(&mut random);
        let inputs = random_inputs(&mut random);
        let (q, qd, _) = random_state(&mut random);
        let d = gangway::DerivedParameters::new(&p);
        let mass = gangway::mass_matrix(&d, &inputs, &q);
        assert_eq!(mass, mass.transpose());
        let bias = gangway::bias(&d, &inputs, &q, &qd);
        for k in 0..10 {
            let unit = SVector::<f64, 10>::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
            let column = gangway::inverse_dynamics(&d, &inputs, &q, &qd, &unit) - bias;
            assert_close("M column", &column, &mass.column(k).into_owned(), 1e-12);
        }
        let zero = SVector::<f64, 10>::zeros();
        assert_close("g = h(q̇ = 0)", &gangway::gravity(&d, &inputs, &q), &gangway::bias(&d, &inputs, &q, &zero), 1e-12);
        let kinetic = gangway::kinetic_energy(&d, &inputs, &q, &qd);
        let quadratic = 0.5 * (qd.transpose() * mass * qd)[0];
        assert!((kinetic - quadratic).abs() <= 1e-12 * kinetic.abs(), "T {kinetic} vs ½q̇ᵀMq̇ {quadratic}");

        let mut null = SVector::<f64, 10>::zeros();
        null[gangway::GAMMA] = 1.0;
        null[gangway::BASE_ROTATION_Z] = -1.0;
        assert!((mass * null).norm() <= 1e-12 * mass.norm(), "slew against base yaw is not a null direction");
        let smallest = mass.symmetric_eigenvalues().min();
        assert!(smallest >= -1e-12 * mass.norm(), "M has a negative eigenvalue {smallest}");

        let fp = fixed_base_parameters(&p);
        let fi = gangway_fixed_base::Inputs { gravity_x: inputs.gravity_x, gravity_y: inputs.gravity_y, gravity_z: inputs.gravity_z, m_pp: inputs.m_pp.max(1.0) };
        let q4 = q.fixed_rows::<4>(0).into_owned();
        let fixed = gangway_fixed_base::mass_matrix(&gangway_fixed_base::DerivedParameters::new(&fp), &fi, &q4);
        assert_eq!(fixed, fixed.transpose());
        assert!(fixed.cholesky().is_some(), "the fixed-base M is not positive definite at q = {q4}");
    }
}

#[test]
fn power_balance_holds_on_a_still_deck() {
    // Σ Q_j·q̇_j = d(T + V)/dt along a smooth trajectory of the four joints with the base still;
    // d/dt by dual numbers, so the agreement is to round-off.
    let mut random = Random::new(16);
    let p = random_parameters(&mut random);
    let inputs = random_inputs(&mut random);
    let d = gangway::DerivedParameters::new(&p);
    let dual_d = gangway::DerivedParameters::new(&p.map(Dual64::from));
    let dual_inputs = inputs.map(Dual64::from);
    let centre = [0.4, 0.1, 2.2, 1.0];
    let amplitude = [0.8, 0.3, 0.5, 0.9];
    let frequency = [0.7, 1.3, 0.9, 0.5];
    for step in 0..200 {
        let t = 0.05 * step as f64;
        let mut q = SVector::<f64, 10>::zeros();
        let mut qd = SVector::<f64, 10>::zeros();
        let mut qdd = SVector::<f64, 10>::zeros();
        for k in 0..4 {
            let (s, c) = (frequency[k] * t).sin_cos();
            q[k] = centre[k] + amplitude[k] * s;
            qd[k] = amplitude[k] * frequency[k] * c;
            qdd[k] = -amplitude[k] * frequency[k] * frequency[k] * s;
        }
        let power = gangway::inverse_dynamics(&d, &inputs, &q, &qd, &qdd).dot(&qd);
        let moving_q = SVector::<Dual64, 10>::from_fn(|i, _| Dual64::new(q[i], qd[i]));
        let moving_qd = SVector::<Dual64, 10>::from_fn(|i, _| Dual64::new(qd[i], qdd[i]));
        let energy_rate = gangway::kinetic_energy(&dual_d, &dual_inputs, &moving_q, &moving_qd).eps
            + gangway::potential_energy(&dual_d, &dual_inputs, &moving_q).eps;
        let scale = power.abs().max(1.0);
        assert!((power - energy_rate).abs() <= 1e-11 * scale, "t = {t}: power {power} vs dE/dt {energy_rate}");
    }
}

#[test]
fn the_base_wrench_of_a_still_gangway_is_its_weight() {
    // At rest the base carries the total weight: force −m_total·g (the base pushes up) and the
    // moment of the weight about the base origin, independently of the joints.
    let mut random = Random::new(17);
    for _ in 0..50 {
        let p = random_parameters(&mut random);
        let inputs = random_inputs(&mut random);
        let (q, _, _) = random_state(&mut random);
        let zero = SVector::<f64, 10>::zeros();
        let wrench = gangway::inverse_dynamics(&gangway::DerivedParameters::new(&p), &inputs, &q, &zero, &zero);
        let total = p.m_slew + p.m_main + p.m_tele + inputs.m_pp + p.m_cyl_barrel + p.m_cyl_rod;
        let g = nalgebra::Vector3::new(inputs.gravity_x, inputs.gravity_y, inputs.gravity_z);
        let force = nalgebra::Vector3::new(wrench[4], wrench[5], wrench[6]);
        assert_close("base force", &force, &(-total * g), 1e-12);
        // The moment: −Σ r_k × m_k·g, with the centres from the independent kinematics.
        let position: [Dual64; 11] = std::array::from_fn(|i| Dual64::from(with_time(&q, 0.0)[i]));
        let bodies = independent::bodies(&p, &independent::BaseTrajectory::still(), &position);
        let masses = [p.m_slew, p.m_main, p.m_tele, inputs.m_pp, p.m_cyl_barrel, p.m_cyl_rod];
        let mut moment = nalgebra::Vector3::zeros();
        for (centre, m) in bodies.centres.iter().zip(masses) {
            let r = centre.map(|x| x.re);
            moment -= r.cross(&(m * g));
        }
        let generated = nalgebra::Vector3::new(wrench[7], wrench[8], wrench[9]);
        assert_close("base moment", &generated, &moment, 1e-12);
    }
}


#[test]
fn gangway_forces_through_the_solver_match_an_inertial_formulation_on_a_moving_deck() {
    // End to end through Gangway::solve: the deck moves in six degrees of freedom, the platform
    // is levelled from the deck attitude (or commanded), the solver composes the top platform's
    // motion and gravity in T and evaluates the gangway. Reference: Lagrange's equations in the
    // world with the deck and platform motion as explicit functions of time.
    let mut random = Random::new(19);
    let mut checked = 0;
    for case in 0..60 {
        let p = random_parameters(&mut random);
        let levelled = case % 2 == 0;
        let trajectory = independent::BaseTrajectory {
            amplitude: [1.2, 0.7, 1.8, 0.12, 0.07, 0.4],
            frequency: std::array::from_fn(|_| random.uniform(0.3, 1.2)),
            phase: std::array::from_fn(|_| random.uniform(0.0, 6.3)),
            platform: [[0.65, 0.02, 0.8, 0.3], [0.0, 0.05, 0.6, 1.1], [0.0, 0.04, 0.9, 2.0]],
            levelled,
        };
        let tau = random.uniform(0.0, 30.0);
        let (q, qd, qdd) = random_state(&mut random);
        let m_pp = random.uniform(10.0, 120.0);
        let deck = trajectory.deck(tau);
        let stage = trajectory.stage(tau);
        let mut parameters = ::gangway::Parameters::default();
        parameters.gangway = p;
        let machine = ::gangway::Machine::new(parameters);
        let state = ::gangway::State {
            t: tau,
            deck: ::gangway::DeckMotion {
                pose: deck.map(|d| d[0]),
                rate: deck.map(|d| d[1]),
                acceleration: deck.map(|d| d[2]),
            },
            platform: if levelled {
                ::gangway::PlatformCommand::Level { h: stage[0].into() }
            } else {
                ::gangway::PlatformCommand::Commanded { h: stage[0].into(), a: stage[1].into(), b: stage[2].into() }
            },
            gangway: ::gangway::GangwayState {
                gamma: [q[0], qd[0], qdd[0]].into(),
                alpha: [q[1], qd[1], qdd[1]].into(),
                l5: [q[2], qd[2], qdd[2]].into(),
                l_pp: [q[3], qd[3], qdd[3]].into(),
                m_pp,
            },
        };
        let forces = match machine.solve(&state, ::gangway::LoadModel::Full) {
            Ok(f) => f,
            // A sampled pose may put a leg outside its stroke: that is the solver's business.
            Err(::gangway::SolveError::LegOutOfStroke { .. }) => continue,
            Err(e) => panic!("{e}"),
        };
        let got = as_generalized_forces([forces.T1, forces.T2, forces.F5, forces.F_pp], &forces.load.force, &forces.load.moment);
        let expected = world_frame_forces(&p, &trajectory, m_pp, tau, (&q, &qd, &qdd));
        assert_each_close("gangway forces and load", &got, &expected, 1e-9, 1e-3);
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} of 60 sampled states were within the strokes");
}

#[test]
fn mass_matrix_bias_and_gravity_match_an_independent_energy() {
    // Each generated function on its own against the energy written from docs/model.md
    // (tests/common/gangway_energy.rs), differentiated with hyper-dual numbers: M_ij = ∂²T/∂q̇_i∂q̇_j,
    // the bias h(q, q̇) = Lagrange's equations at q̈ = 0 (Coriolis, centrifugal and gravity
    // terms), gravity g(q) = ∂V/∂q; all ten coordinates, the base's six included.
    let mut random = Random::new(20);
    let still = independent::BaseTrajectory::still();
    let constant = |v: &SVector<f64, 10>| -> [HyperDual64; 11] { std::array::from_fn(|i| HyperDual64::from(with_time(v, 0.0)[i])) };
    for _ in 0..100 {
        let p = random_parameters(&mut random);
        let inputs = random_inputs(&mut random);
        let (q, qd, _) = random_state(&mut random);
        let d = gangway::DerivedParameters::new(&p);
        let gravity = [inputs.gravity_x, inputs.gravity_y, inputs.gravity_z];

        let expected_mass = nalgebra::SMatrix::<f64, 10, 10>::from_fn(|i, j| {
            let rate: [HyperDual64; 11] = std::array::from_fn(|k| {
                HyperDual64::new(0.0, if k == i { 1.0 } else { 0.0 }, if k == j { 1.0 } else { 0.0 }, 0.0)
            });
            independent::kinetic_energy(&p, &still, inputs.m_pp, &constant(&q), &rate).eps1eps2
        });
        assert_close("mass matrix", &gangway::mass_matrix(&d, &inputs, &q), &expected_mass, 1e-12);

        let zero = SVector::<f64, 11>::zeros();
        let expected_bias = lagrange(
            |q, qd| independent::kinetic_energy(&p, &still, inputs.m_pp, q, qd),
            |q| independent::potential_energy(&p, &still, inputs.m_pp, gravity, q),
            &with_time(&q, 0.0),
            &with_time(&qd, 0.0),
            &zero,
        );
        assert_each_close("bias", &gangway::bias(&d, &inputs, &q, &qd), &expected_bias.fixed_rows::<10>(0).into_owned(), 1e-10, 1e-3);

        let expected_gravity = SVector::<f64, 10>::from_fn(|j, _| {
            let position: [HyperDual64; 11] =
                std::array::from_fn(|i| HyperDual64::new(with_time(&q, 0.0)[i], if i == j { 1.0 } else { 0.0 }, 0.0, 0.0));
            independent::potential_energy(&p, &still, inputs.m_pp, gravity, &position).eps1
        });
        assert_each_close("gravity", &gangway::gravity(&d, &inputs, &q), &expected_gravity, 1e-12, 1e-3);
    }
}

/// Four states on the lanes of one SIMD value (nalgebra's `WideF64x4`) give each lane what the
/// scalar call gives its state: the generated code is the same straight-line arithmetic, lane by
/// lane, except that the vectorised `sin_cos` may round its last bit differently. Every output
/// agrees to a few ulp of the largest generalized force.
#[test]
fn four_states_on_simd_lanes_match_four_scalar_calls() {
    use simba::simd::{SimdValue, WideF64x4};
    let mut random = Random::new(41);
    let mut worst: f64 = 0.0;
    for _ in 0..50 {
        let p = random_parameters(&mut random);
        let states: Vec<_> = (0..4).map(|_| (random_inputs(&mut random), random_state(&mut random))).collect();
        let lanes = |f: &dyn Fn(usize) -> f64| WideF64x4::from([f(0), f(1), f(2), f(3)]);
        let q = SVector::<WideF64x4, 10>::from_fn(|i, _| lanes(&|k| states[k].1 .0[i]));
        let qd = SVector::<WideF64x4, 10>::from_fn(|i, _| lanes(&|k| states[k].1 .1[i]));
        let qdd = SVector::<WideF64x4, 10>::from_fn(|i, _| lanes(&|k| states[k].1 .2[i]));
        let inputs = gangway::Inputs {
            gravity_x: lanes(&|k| states[k].0.gravity_x),
            gravity_y: lanes(&|k| states[k].0.gravity_y),
            gravity_z: lanes(&|k| states[k].0.gravity_z),
            m_pp: lanes(&|k| states[k].0.m_pp),
        };
        let d = gangway::DerivedParameters::new(&p.map(WideF64x4::splat));
        let batched = gangway::inverse_dynamics(&d, &inputs, &q, &qd, &qdd);
        let scalar_d = gangway::DerivedParameters::new(&p);
        for (k, (inputs, (q, qd, qdd))) in states.iter().enumerate() {
            let scalar = gangway::inverse_dynamics(&scalar_d, inputs, q, qd, qdd);
            let scale = scalar.amax();
            for i in 0..10 {
                let difference = (batched[i].extract(k) - scalar[i]).abs() / scale;
                worst = worst.max(difference);
            }
        }
    }
    assert!(worst <= 8.0 * f64::EPSILON, "lanes differ from the scalar calls by {worst:e} of the largest force");
    println!("largest lane difference: {:.2} ulp of the largest force", worst / f64::EPSILON);
}
