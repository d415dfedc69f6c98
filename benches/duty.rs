//! Rainflow counting and the duty of a run's actuators.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use gangway::duty::{duty, ActuatorSeries, DutySettings, Rainflow};

/// A reproducible random walk of `n` samples (64-bit LCG): a turning point about every other sample.
fn series(n: usize) -> Vec<f64> {
    let mut state = 0x2545F4914F6CDD1Du64;
    let mut x = 0.0;
    (0..n)
        .map(|_| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            x += (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            x
        })
        .collect()
}

fn rainflow(c: &mut Criterion) {
    let samples = series(10_000_000);
    let mut group = c.benchmark_group("rainflow");
    group.sample_size(10);
    group.bench_function("10^7 samples, cycles summed", |b| {
        b.iter(|| {
            let mut counter = Rainflow::new();
            let mut total = 0.0;
            let mut add = |cycle: gangway::duty::Cycle| total += cycle.count * cycle.range;
            for &x in black_box(&samples) {
                counter.push(x, &mut add);
            }
            counter.finish(&mut add);
            total
        })
    });
    group.finish();

    // One hour at 100 Hz of six actuators with their speeds: what `gangway run` adds.
    let n = 360_001;
    let time: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
    let forces: Vec<Vec<f64>> = (0..6).map(|k| series(n + k).split_off(k)).collect();
    let speeds: Vec<Vec<f64>> = (0..6).map(|k| series(n + 10 + k).split_off(10 + k)).collect();
    let names = ["F1", "F2", "F3", "F4", "F5", "T1"];
    let actuators: Vec<ActuatorSeries> = (0..6)
        .map(|k| ActuatorSeries { name: names[k], unit: "N", force: &forces[k], speed: Some(("v", &speeds[k])) })
        .collect();
    let settings = DutySettings::default();
    let mut group = c.benchmark_group("duty");
    group.sample_size(10);
    group.bench_function("one hour at 100 Hz, six actuators", |b| b.iter(|| duty(black_box(&time), &actuators, &settings).expect("finite series")));
    group.finish();
}

criterion_group!(benches, rainflow);
criterion_main!(benches);
