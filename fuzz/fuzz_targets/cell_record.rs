//! A resumed study's cached cells and a distributed study's records from its workers: any JSON
//! is refused or is an outcome with the study's shape, each utilisation its maximum over its
//! limit, every number finite and not negative; nothing panics.
#![no_main]

use std::sync::OnceLock;

use gangway::operability::{checked_outcome, Outcome, Study};
use libfuzzer_sys::fuzz_target;

fn study() -> &'static Study {
    static STUDY: OnceLock<Study> = OnceLock::new();
    STUDY.get_or_init(|| Study::load(std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../models/studies/north-atlantic.toml"))).expect("the shipped study"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(value) = serde_json::from_slice::<serde_json::Value>(data) else { return };
    if let Ok(Outcome::Evaluated { maxima, utilisations, duty }) = checked_outcome(study(), &value) {
        assert_eq!(utilisations.len(), study().limits.len());
        assert!(maxima.0.iter().all(|m| m.is_finite() && *m >= 0.0));
        for ((criterion, limit), u) in study().limits.iter().zip(&utilisations) {
            assert_eq!(u.to_bits(), (maxima.get(*criterion) / limit).to_bits());
        }
        if let Some(duty) = duty {
            assert!(duty.range_sums.iter().flatten().all(|v| v.is_finite() && *v >= 0.0));
        }
    }
});
