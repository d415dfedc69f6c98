//! `gangway run` on the shipped default scenario (60 s at 100 Hz, five schemes, plots): the cost
//! per simulated minute. The one-hour figure in the README is a measured run of the same file.

use criterion::{criterion_group, criterion_main, Criterion};
use gangway::scenario::Scenario;

fn scenario(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/models/scenarios/transfer.toml");
    let scenario = Scenario::load(std::path::Path::new(path)).expect("the default scenario loads");
    let out = std::env::temp_dir().join(format!("gangway-bench-scenario-{}", std::process::id()));
    let mut group = c.benchmark_group("scenario");
    group.sample_size(10);
    group.bench_function("default transfer, 60 s at 100 Hz, all schemes, plots", |b| {
        b.iter(|| gangway::scenario::run_scenario(&scenario, &out).expect("the default scenario runs"))
    });
    group.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, scenario);
criterion_main!(benches);
