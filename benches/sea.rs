//! The shipped three-hour sea state (`models/scenarios/sea-state.toml`, here at 100 Hz):
//! synthesising its record (the vessel's motion at O, every step's value, rate and acceleration)
//! against the whole run under the scenario's own scheme with statistics only (`gangway run
//! --summary-only`: the file read, the sea drawn and synthesised, every step solved, the duty and
//! the summary written).

use criterion::{criterion_group, criterion_main, Criterion};
use gangway::scenario::{run_scenario_with, RunOptions, Scenario, ShipMotion};
use gangway::sea::{Method, SeaRecord};

fn sea(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/scenarios/sea-state.toml");
    // The shipped file's 20 Hz at 100 Hz.
    let text = std::fs::read_to_string(path).expect("the sea-state scenario is shipped").replace("time_step = 0.05", "time_step = 0.01");
    let scenario = Scenario::from_toml(path, &text).expect("the sea-state scenario loads");
    assert_eq!(scenario.steps, 1_080_000);
    let ShipMotion::Sea(sea) = &scenario.ship else { panic!("a sea-state scenario") };
    let out = std::env::temp_dir().join(format!("gangway-bench-sea-{}", std::process::id()));
    let mut group = c.benchmark_group("sea state, 3 h at 100 Hz");
    group.sample_size(10);
    group.bench_function("record by inverse FFT", |b| b.iter(|| SeaRecord::synthesize_by(&sea.components, scenario.steps, Method::Fft)));
    group.bench_function("run --summary-only, synthesis included", |b| {
        b.iter(|| {
            // Read afresh each time, so that its record is synthesised within the run.
            let scenario = Scenario::from_toml(path, &text).expect("the sea-state scenario loads");
            run_scenario_with(&scenario, &out, RunOptions { summary_only: true }).expect("the sea state runs")
        })
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, sea);
criterion_main!(benches);
