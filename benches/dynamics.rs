//! Evaluation time of the generated gangway dynamics.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use ::gangway::generated::{gangway, gangway_fixed_base};
use nalgebra::SVector;

fn moving_base(c: &mut Criterion) {
    let d = gangway::DerivedParameters::new(&gangway::Parameters::default());
    let inputs = gangway::Inputs { gravity_x: 0.3, gravity_y: -0.2, gravity_z: -9.8, m_pp: 80.0 };
    let q = SVector::<f64, 10>::from([0.3, 0.2, 2.1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let qd = SVector::<f64, 10>::from([0.1, -0.05, 0.2, 0.8, 0.3, -0.2, 0.5, 0.04, -0.03, 0.02]);
    let qdd = SVector::<f64, 10>::from([0.2, 0.1, -0.3, 0.1, 0.5, 0.2, -0.4, 0.1, 0.05, -0.02]);
    c.bench_function("gangway moving base inverse_dynamics", |b| {
        b.iter(|| gangway::inverse_dynamics(black_box(&d), black_box(&inputs), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    let d = gangway_fixed_base::DerivedParameters::new(&gangway_fixed_base::Parameters::default());
    let inputs = gangway_fixed_base::Inputs { gravity_x: 0.3, gravity_y: -0.2, gravity_z: -9.8, m_pp: 80.0 };
    let q = SVector::<f64, 4>::from([0.3, 0.2, 2.1, 1.0]);
    let qd = SVector::<f64, 4>::from([0.1, -0.05, 0.2, 0.8]);
    let qdd = SVector::<f64, 4>::from([0.2, 0.1, -0.3, 0.1]);
    c.bench_function("gangway fixed base inverse_dynamics", |b| {
        b.iter(|| gangway_fixed_base::inverse_dynamics(black_box(&d), black_box(&inputs), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
}

criterion_group!(benches, moving_base);
criterion_main!(benches);
