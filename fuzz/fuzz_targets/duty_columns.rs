//! The duty of series at the edges of f64: the input's bytes as a time column and a force
//! column of f64 (any bits: NaN, infinities, ±1.8e308, subnormals). A series is refused with
//! its column named, or its duty is computed with every number finite; nothing panics.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let numbers: Vec<f64> = data.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    if numbers.len() < 4 {
        return;
    }
    let half = numbers.len() / 2;
    // Times made increasing from the first half's magnitudes, so that most inputs reach the
    // analysis; the second half is the force as given.
    let mut t = 0.0f64;
    let time: Vec<f64> = numbers[..half].iter().map(|x| {
        t += x.abs().min(1e6).max(1e-3);
        t
    }).collect();
    let force = &numbers[half..2 * half];
    let names = ["t".to_owned(), "F1".to_owned()];
    match gangway::duty::duty_of_columns(&names, &[&time, force], &["F1".to_owned()], None) {
        Err(e) => assert!(!e.to_string().is_empty()),
        Ok((duty, _)) => {
            let json = serde_json::to_string(&duty.json()).expect("the duty as JSON");
            assert!(!json.contains("NaN") && !json.contains("inf"), "{json}");
            for actuator in &duty.actuators {
                assert!(actuator.largest_range.is_finite() && actuator.cycles.is_finite());
                assert!(actuator.histogram.edges.windows(2).all(|w| w[0] < w[1]));
            }
        }
    }
});
