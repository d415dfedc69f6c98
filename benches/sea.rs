//! The shipped three-hour sea state (`models/scenarios/sea-state.toml`, here at 100 Hz): synthesising its
//! record (the vessel's motion at O, every step's value, rate and acceleration) against solving
//! it under the scenario's own scheme with statistics only (no time series file).

use criterion::{criterion_group, criterion_main, Criterion};
use gangway::scenario::{run_with_forces, Scenario, Scheme, ShipMotion, Statistics};
use gangway::sea::{Method, SeaRecord};
use gangway::Machine;

fn sea(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/scenarios/sea-state.toml");
    // The shipped file's 20 Hz at 100 Hz.
    let text = std::fs::read_to_string(path).expect("the sea-state scenario is shipped").replace("time_step = 0.05", "time_step = 0.01");
    let scenario = Scenario::from_toml(path, &text).expect("the sea-state scenario loads");
    assert_eq!(scenario.steps, 1_080_000);
    let ShipMotion::Sea(sea) = &scenario.ship else { panic!("a sea-state scenario") };
    let mut group = c.benchmark_group("sea state, 3 h at 100 Hz");
    group.sample_size(10);
    group.bench_function("record by inverse FFT", |b| b.iter(|| SeaRecord::synthesize_by(&sea.components, scenario.steps, Method::Fft)));
    // The record is synthesised once, on first use, and shared: the solve is measured without it.
    let _ = sea.record();
    let machine = Machine::new(scenario.parameters);
    let scheme = Scheme::of(&scenario);
    group.bench_function("solved under its own scheme, statistics only", |b| {
        b.iter(|| {
            let mut statistics = [Statistics::default(); 3];
            run_with_forces(&scenario, &machine, &[scheme], |_, sample| {
                let forces = sample.forces.as_ref().expect("forces are computed");
                for (s, f) in statistics.iter_mut().zip(forces.legs) {
                    s.add(sample.state.t, f);
                }
            })
            .expect("the sea state runs");
            statistics
        })
    });
    group.finish();
}

criterion_group!(benches, sea);
criterion_main!(benches);
