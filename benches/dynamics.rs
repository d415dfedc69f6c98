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

/// Four states in one call, one per lane of nalgebra's `WideF64x4` (the time is for four states).
fn four_lanes(c: &mut Criterion) {
    use simba::simd::{SimdValue, WideF64x4};
    let d = gangway::DerivedParameters::new(&gangway::Parameters::default().map(WideF64x4::splat));
    let lanes = |x: f64| WideF64x4::from([x, 1.01 * x, 0.99 * x, 1.02 * x]);
    let inputs = gangway::Inputs { gravity_x: lanes(0.3), gravity_y: lanes(-0.2), gravity_z: lanes(-9.8), m_pp: lanes(80.0) };
    let q = SVector::<WideF64x4, 10>::from([0.3, 0.2, 2.1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0].map(lanes));
    let qd = SVector::<WideF64x4, 10>::from([0.1, -0.05, 0.2, 0.8, 0.3, -0.2, 0.5, 0.04, -0.03, 0.02].map(lanes));
    let qdd = SVector::<WideF64x4, 10>::from([0.2, 0.1, -0.3, 0.1, 0.5, 0.2, -0.4, 0.1, 0.05, -0.02].map(lanes));
    c.bench_function("gangway moving base inverse_dynamics, four states on WideF64x4 lanes", |b| {
        b.iter(|| gangway::inverse_dynamics(black_box(&d), black_box(&inputs), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
}

criterion_group!(benches, moving_base, four_lanes);
criterion_main!(benches);
