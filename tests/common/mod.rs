//! Shared helpers of the integration tests: a small deterministic random source and
//! relative-error comparisons.
#![allow(dead_code)]

/// SplitMix64: deterministic, seedable, no dependency.
pub struct Random(u64);

impl Random {
    pub fn new(seed: u64) -> Random {
        Random(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [low, high).
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        low + (high - low) * unit
    }

    pub fn vector<const N: usize>(&mut self, low: f64, high: f64) -> nalgebra::SVector<f64, N> {
        nalgebra::SVector::<f64, N>::from_fn(|_, _| self.uniform(low, high))
    }
}

/// `|a − b| / |b|` over all components (norm-wise relative error).
pub fn relative_error<const R: usize, const C: usize>(
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
) -> f64 {
    (a - b).norm() / b.norm().max(f64::MIN_POSITIVE)
}

pub fn assert_close<const R: usize, const C: usize>(
    what: &str,
    a: &nalgebra::SMatrix<f64, R, C>,
    b: &nalgebra::SMatrix<f64, R, C>,
    tolerance: f64,
) {
    let error = relative_error(a, b);
    assert!(error < tolerance, "{what}: relative error {error:e} ≥ {tolerance:e}\n  got      {a}\n  expected {b}");
}

/// Every component within `tolerance` relative to itself, with a floor of `tolerance·floor`
/// for components near zero: `|a_i − b_i| ≤ tolerance·(|b_i| + floor)`.
pub fn assert_each_close<const N: usize>(
    what: &str,
    a: &nalgebra::SVector<f64, N>,
    b: &nalgebra::SVector<f64, N>,
    tolerance: f64,
    floor: f64,
) {
    for i in 0..N {
        let error = (a[i] - b[i]).abs();
        assert!(
            error <= tolerance * (b[i].abs() + floor),
            "{what}[{i}]: {} vs {} (difference {error:e})\n  got      {a}\n  expected {b}",
            a[i],
            b[i]
        );
    }
}

/// A fresh scratch directory for one test case, `gangway-<suite>-<pid>-<case>` under the system's
/// temporary directory.
pub fn scratch(suite: &str, case: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-{suite}-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch directory");
    dir
}

/// The path as text, for a command's arguments.
pub fn path(p: &std::path::Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}


/// A short scenario: one second of heave, roll and sway, the gangway tracking.
pub const SHORT_SCENARIO: &str = r#"
description = "guarantees"
duration = 1.0
time_step = 0.01
platform = "level"
gangway = "track"

[ship]
heave = [{ amplitude = 0.6, period = 9.0 }]
sway = [{ amplitude = 0.2, period = 11.0, phase_deg = 70.0 }]
roll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 30.0 }]

[landing]
frame = "world"
position = [2.3, 0.3, 1.0]

[person]
mass = 80.0
start_time = 0.2
start = 0.2
end = 1.0
speed = 0.5
"#;
