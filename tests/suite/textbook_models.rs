//! The generated textbook models against their closed-form equations of motion, written here
//! by hand from the textbook derivations (no code shared with the generator), at random states.

use crate::common;

use common::{assert_close, Random};
use gangway::generated::{bead_on_hoop, cart_pole, double_pendulum, pendulum};
use nalgebra::{SMatrix, SVector};

const TOLERANCE: f64 = 1e-12;
const SAMPLES: usize = 200;

#[test]
fn simple_pendulum_matches_m_l2_theta_dd_plus_m_g_l_sin_theta() {
    // m·l²·θ̈ + m·g·l·sin θ = Q; T = ½·m·l²·θ̇²; V = −m·g·l·cos θ.
    let mut random = Random::new(1);
    for _ in 0..SAMPLES {
        let p = pendulum::Parameters { g: random.uniform(1.0, 20.0), m: random.uniform(0.1, 10.0), l: random.uniform(0.1, 3.0) };
        let d = pendulum::DerivedParameters::new(&p);
        let inputs = pendulum::Inputs::default();
        let (q, qd, qdd) = (random.vector::<1>(-3.0, 3.0), random.vector::<1>(-3.0, 3.0), random.vector::<1>(-5.0, 5.0));
        let (m, g, l, theta) = (p.m, p.g, p.l, q[0]);
        let mass = SMatrix::<f64, 1, 1>::new(m * l * l);
        let gravity = SVector::<f64, 1>::new(m * g * l * theta.sin());
        assert_close("M", &pendulum::mass_matrix(&d, &inputs, &q), &mass, TOLERANCE);
        assert_close("g", &pendulum::gravity(&d, &inputs, &q), &gravity, TOLERANCE);
        assert_close("h", &pendulum::bias(&d, &inputs, &q, &qd), &gravity, TOLERANCE);
        assert_close("Q", &pendulum::inverse_dynamics(&d, &inputs, &q, &qd, &qdd), &(mass * qdd + gravity), TOLERANCE);
        let kinetic = 0.5 * m * l * l * qd[0] * qd[0];
        assert!((pendulum::kinetic_energy(&d, &inputs, &q, &qd) - kinetic).abs() <= TOLERANCE * kinetic.abs());
        let potential = -m * g * l * theta.cos();
        assert!((pendulum::potential_energy(&d, &inputs, &q) - potential).abs() <= TOLERANCE * potential.abs());
    }
}

#[test]
fn double_pendulum_matches_its_textbook_equations() {
    // Absolute angles from the downward vertical, point masses:
    // M = [[(m1+m2)·l1², m2·l1·l2·cos(θ1−θ2)], [·, m2·l2²]],
    // h1 = m2·l1·l2·sin(θ1−θ2)·θ̇2² + (m1+m2)·g·l1·sin θ1, h2 = −m2·l1·l2·sin(θ1−θ2)·θ̇1² + m2·g·l2·sin θ2.
    let mut random = Random::new(2);
    for _ in 0..SAMPLES {
        let p = double_pendulum::Parameters {
            g: random.uniform(1.0, 20.0),
            m1: random.uniform(0.1, 10.0),
            m2: random.uniform(0.1, 10.0),
            l1: random.uniform(0.1, 3.0),
            l2: random.uniform(0.1, 3.0),
        };
        let d = double_pendulum::DerivedParameters::new(&p);
        let inputs = double_pendulum::Inputs::default();
        let (q, qd, qdd) = (random.vector::<2>(-3.0, 3.0), random.vector::<2>(-3.0, 3.0), random.vector::<2>(-5.0, 5.0));
        let (m1, m2, l1, l2, g) = (p.m1, p.m2, p.l1, p.l2, p.g);
        let (t1, t2) = (q[0], q[1]);
        let coupling = m2 * l1 * l2 * (t1 - t2).cos();
        let mass = SMatrix::<f64, 2, 2>::new((m1 + m2) * l1 * l1, coupling, coupling, m2 * l2 * l2);
        let gravity = SVector::<f64, 2>::new((m1 + m2) * g * l1 * t1.sin(), m2 * g * l2 * t2.sin());
        let s = m2 * l1 * l2 * (t1 - t2).sin();
        let bias = gravity + SVector::<f64, 2>::new(s * qd[1] * qd[1], -s * qd[0] * qd[0]);
        assert_close("M", &double_pendulum::mass_matrix(&d, &inputs, &q), &mass, TOLERANCE);
        assert_close("g", &double_pendulum::gravity(&d, &inputs, &q), &gravity, TOLERANCE);
        assert_close("h", &double_pendulum::bias(&d, &inputs, &q, &qd), &bias, TOLERANCE);
        assert_close("Q", &double_pendulum::inverse_dynamics(&d, &inputs, &q, &qd, &qdd), &(mass * qdd + bias), TOLERANCE);
    }
}

#[test]
fn cart_pole_matches_its_textbook_equations() {
    // Cart x, pole angle θ from the upward vertical, tip mass m at length l:
    // (M+m)·ẍ + m·l·cos θ·θ̈ − m·l·sin θ·θ̇² = Q_x; m·l·cos θ·ẍ + m·l²·θ̈ − m·g·l·sin θ = Q_θ.
    let mut random = Random::new(3);
    for _ in 0..SAMPLES {
        let p = cart_pole::Parameters {
            g: random.uniform(1.0, 20.0),
            m_cart: random.uniform(0.1, 10.0),
            m_pole: random.uniform(0.1, 10.0),
            l: random.uniform(0.1, 3.0),
        };
        let d = cart_pole::DerivedParameters::new(&p);
        let inputs = cart_pole::Inputs::default();
        let (q, qd, qdd) = (random.vector::<2>(-3.0, 3.0), random.vector::<2>(-3.0, 3.0), random.vector::<2>(-5.0, 5.0));
        let (big, m, l, g, theta) = (p.m_cart, p.m_pole, p.l, p.g, q[1]);
        let coupling = m * l * theta.cos();
        let mass = SMatrix::<f64, 2, 2>::new(big + m, coupling, coupling, m * l * l);
        let gravity = SVector::<f64, 2>::new(0.0, -m * g * l * theta.sin());
        let bias = gravity + SVector::<f64, 2>::new(-m * l * theta.sin() * qd[1] * qd[1], 0.0);
        assert_close("M", &cart_pole::mass_matrix(&d, &inputs, &q), &mass, TOLERANCE);
        assert_close("h", &cart_pole::bias(&d, &inputs, &q, &qd), &bias, TOLERANCE);
        assert_close("Q", &cart_pole::inverse_dynamics(&d, &inputs, &q, &qd, &qdd), &(mass * qdd + bias), TOLERANCE);
        // The cart's gravity component is exactly zero.
        assert_eq!(cart_pole::gravity(&d, &inputs, &q)[0], 0.0);
    }
}

#[test]
fn bead_on_a_rotating_hoop_matches_its_textbook_equations() {
    // θ from the bottom of the hoop, φ the hoop's prescribed rotation about the vertical:
    // Q_θ = m·r²·θ̈ − m·r²·sin θ·cos θ·φ̇² + m·g·r·sin θ,
    // Q_φ = m·r²·sin²θ·φ̈ + 2·m·r²·sin θ·cos θ·θ̇·φ̇ (the torque that drives the hoop).
    let mut random = Random::new(4);
    for _ in 0..SAMPLES {
        let p = bead_on_hoop::Parameters { g: random.uniform(1.0, 20.0), m: random.uniform(0.01, 2.0), r: random.uniform(0.1, 3.0) };
        let d = bead_on_hoop::DerivedParameters::new(&p);
        let inputs = bead_on_hoop::Inputs::default();
        let (q, qd, qdd) = (random.vector::<2>(-3.0, 3.0), random.vector::<2>(-3.0, 3.0), random.vector::<2>(-5.0, 5.0));
        let (m, r, g) = (p.m, p.r, p.g);
        let (s, c) = q[0].sin_cos();
        let mass = SMatrix::<f64, 2, 2>::new(m * r * r, 0.0, 0.0, m * r * r * s * s);
        let bias = SVector::<f64, 2>::new(
            -m * r * r * s * c * qd[1] * qd[1] + m * g * r * s,
            2.0 * m * r * r * s * c * qd[0] * qd[1],
        );
        let mut generated_mass = bead_on_hoop::mass_matrix(&d, &inputs, &q);
        assert_eq!(generated_mass[(0, 1)], 0.0, "no inertial coupling between θ and φ");
        generated_mass[(0, 1)] = 0.0;
        assert_close("M", &generated_mass, &mass, TOLERANCE);
        assert_close("h", &bead_on_hoop::bias(&d, &inputs, &q, &qd), &bias, TOLERANCE);
        assert_close("Q", &bead_on_hoop::inverse_dynamics(&d, &inputs, &q, &qd, &qdd), &(mass * qdd + bias), TOLERANCE);
        let kinetic = 0.5 * m * r * r * (qd[0] * qd[0] + s * s * qd[1] * qd[1]);
        assert!((bead_on_hoop::kinetic_energy(&d, &inputs, &q, &qd) - kinetic).abs() <= TOLERANCE * kinetic.abs());
    }
}

#[test]
fn generated_functions_accept_f32() {
    // The same generated code in single precision (generic over the scalar).
    let p = pendulum::Parameters::default().map(|x| x as f32);
    let d = pendulum::DerivedParameters::new(&p);
    let q = SVector::<f32, 1>::new(0.5);
    let expected = p.m * p.g * p.l * 0.5f32.sin();
    let got = pendulum::gravity(&d, &pendulum::Inputs::default(), &q)[0];
    assert!((got - expected).abs() <= 1e-6 * expected.abs());
}
