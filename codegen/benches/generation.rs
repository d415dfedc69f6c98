//! Time to generate every shipped model: what the build script spends when a model changes.

use criterion::{criterion_group, criterion_main, Criterion};

fn generation(c: &mut Criterion) {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let models = root.join("models");
    let mut group = c.benchmark_group("generation");
    group.sample_size(10);
    group.bench_function("all shipped models", |b| {
        b.iter(|| gangway_codegen::generate_all(&root, &models).expect("the shipped models generate"))
    });
    group.finish();
}

criterion_group!(benches, generation);
criterion_main!(benches);
