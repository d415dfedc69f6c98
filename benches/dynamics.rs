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

/// [`LANES`] states in one call (four, or eight on a build for AVX-512), beside the scalar call of
/// the same states in the same run. The solve's form is the project's `sine_cosine` on both
/// (every lane the scalar call to the bit); the C library's sine and cosine, lane by lane (also
/// bit-identical to the scalar call that uses them) and the lane type's own `simd_sin_cos`
/// (simba's vectorised one on four lanes, not bit-identical; each lane's C library call on
/// eight) are there for comparison. Criterion's throughput is the states, so its `elem/s` is
/// states per second.
///
/// [`LANES`]: ::gangway::math::LANES
fn on_lanes_bit_identical(c: &mut Criterion) {
    use criterion::Throughput;
    use nalgebra::SimdComplexField;
    use ::gangway::math::{sine_cosine, Lanes, LANES};
    use simba::simd::SimdValue;
    let scalar_d = gangway::DerivedParameters::new(&gangway::Parameters::default());
    let d = scalar_d.map(Lanes::splat);
    let factors: [f64; LANES] = std::array::from_fn(|k| [1.0, 1.01, 0.99, 1.02][k % 4] + 0.001 * (k / 4) as f64);
    let lanes = |x: f64| Lanes::from(factors.map(|f| f * x));
    let (q0, qd0, qdd0) = (
        [0.3, 0.2, 2.1, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.1, -0.05, 0.2, 0.8, 0.3, -0.2, 0.5, 0.04, -0.03, 0.02],
        [0.2, 0.1, -0.3, 0.1, 0.5, 0.2, -0.4, 0.1, 0.05, -0.02],
    );
    let inputs = gangway::Inputs { gravity_x: lanes(0.3), gravity_y: lanes(-0.2), gravity_z: lanes(-9.8), m_pp: lanes(80.0) };
    let (q, qd, qdd) = (SVector::from(q0.map(lanes)), SVector::from(qd0.map(lanes)), SVector::from(qdd0.map(lanes)));
    let by_lane = |x: Lanes| {
        let (mut s, mut c) = (x, x);
        for k in 0..LANES {
            let (sk, ck) = x.extract(k).simd_sin_cos();
            s.replace(k, sk);
            c.replace(k, ck);
        }
        (s, c)
    };
    let scalar: Vec<_> = (0..LANES)
        .map(|k| {
            let f = factors[k];
            (inputs.map(|x| x.extract(k)), SVector::<f64, 10>::from(q0.map(|x| f * x)), SVector::<f64, 10>::from(qd0.map(|x| f * x)), SVector::<f64, 10>::from(qdd0.map(|x| f * x)))
        })
        .collect();
    let mut group = c.benchmark_group("inverse_dynamics per state");
    group.throughput(Throughput::Elements(LANES as u64));
    group.bench_function(format!("scalar, {LANES} calls, sine_cosine"), |b| {
        b.iter(|| {
            for (inputs, q, qd, qdd) in black_box(&scalar) {
                black_box(gangway::inverse_dynamics_with_sin_cos(black_box(&scalar_d), inputs, q, qd, qdd, sine_cosine));
            }
        })
    });
    group.bench_function(format!("{LANES} lanes, sine_cosine (bit-identical)"), |b| {
        b.iter(|| gangway::inverse_dynamics_with_sin_cos(black_box(&d), black_box(&inputs), black_box(&q), black_box(&qd), black_box(&qdd), sine_cosine))
    });
    group.bench_function(format!("scalar, {LANES} calls, C library's sine and cosine"), |b| {
        b.iter(|| {
            for (inputs, q, qd, qdd) in black_box(&scalar) {
                black_box(gangway::inverse_dynamics(black_box(&scalar_d), inputs, q, qd, qdd));
            }
        })
    });
    group.bench_function(format!("{LANES} lanes, C library's sine and cosine by lane (bit-identical)"), |b| {
        b.iter(|| gangway::inverse_dynamics_with_sin_cos(black_box(&d), black_box(&inputs), black_box(&q), black_box(&qd), black_box(&qdd), by_lane))
    });
    group.bench_function(format!("{LANES} lanes, the lane type's own simd_sin_cos"), |b| {
        b.iter(|| gangway::inverse_dynamics(black_box(&d), black_box(&inputs), black_box(&q), black_box(&qd), black_box(&qdd)))
    });
    group.finish();
}

/// The library's typed wrapper, as the solve calls it: GangwayDynamics::forces on [`LANES`] states
/// against forces_on_lanes on the same ones (gathering the lanes, the dynamics, the checks).
///
/// [`LANES`]: ::gangway::machine::LANES
fn typed_wrapper(c: &mut Criterion) {
    use criterion::Throughput;
    use ::gangway::machine::{GangwayDynamics, GangwayParameters, GangwayState, LANES};
    use ::gangway::math::FrameMotion;
    use nalgebra::Vector3;
    let dynamics = GangwayDynamics::new(GangwayParameters::default());
    let states: Vec<GangwayState> = (0..LANES)
        .map(|k| {
            let f = 1.0 + 0.01 * k as f64;
            GangwayState { gamma: [0.3 * f, 0.1, 0.2].into(), alpha: [0.2 * f, -0.05, 0.1].into(), l5: [2.1, 0.2, -0.3].into(), l_pp: [1.0 * f, 0.8, 0.1].into(), m_pp: 80.0 }
        })
        .collect();
    let base = FrameMotion {
        velocity: Vector3::new(0.3, -0.2, 0.5),
        angular_velocity: Vector3::new(0.04, -0.03, 0.02),
        acceleration: Vector3::new(0.5, 0.2, -0.4),
        angular_acceleration: Vector3::new(0.1, 0.05, -0.02),
    };
    let gravity = Vector3::new(0.3, -0.2, -9.8);
    let mut group = c.benchmark_group("GangwayDynamics per state");
    group.throughput(Throughput::Elements(LANES as u64));
    group.bench_function(format!("forces, {LANES} calls"), |b| {
        b.iter(|| {
            for s in black_box(&states) {
                black_box(dynamics.forces(s, &base, &gravity).expect("finite"));
            }
        })
    });
    group.bench_function("forces_on_lanes, one call", |b| {
        b.iter(|| dynamics.forces_on_lanes(std::array::from_fn(|k| (&black_box(&states)[k], &base, &gravity))))
    });
    group.finish();
}

/// The sine and cosine of one angle: the project's `sine_cosine` on one number and on lanes,
/// against the C library's `sin_cos`, over angles the solve meets (|x| < 2 rad). Throughput is
/// angles, so `elem/s` is angles per second.
fn sine_and_cosine(c: &mut Criterion) {
    use criterion::Throughput;
    use ::gangway::math::{sine_cosine, Lanes, LANES};
    use simba::simd::SimdValue;
    let angles: Vec<f64> = (0..256).map(|k| (k as f64 * 0.7548776662466927).fract() * 4.0 - 2.0).collect();
    let lanes: Vec<Lanes> = angles.chunks_exact(LANES).map(|a| Lanes::from(std::array::from_fn::<f64, LANES, _>(|k| a[k]))).collect();
    let mut group = c.benchmark_group("sine and cosine per angle");
    group.throughput(Throughput::Elements(angles.len() as u64));
    group.bench_function("C library's sin_cos", |b| b.iter(|| black_box(&angles).iter().map(|x| x.sin_cos()).fold(0.0, |sum, (s, c)| sum + s * c)));
    group.bench_function("sine_cosine, one angle a call", |b| b.iter(|| black_box(&angles).iter().map(|&x| sine_cosine(x)).fold(0.0, |sum, (s, c)| sum + s * c)));
    group.bench_function(format!("sine_cosine, {LANES} lanes a call"), |b| {
        b.iter(|| black_box(&lanes).iter().map(|&x| sine_cosine(x)).fold(Lanes::splat(0.0), |sum, (s, c)| sum + s * c))
    });
    group.finish();
}

criterion_group!(benches, moving_base, four_lanes, on_lanes_bit_identical, typed_wrapper, sine_and_cosine);
criterion_main!(benches);
