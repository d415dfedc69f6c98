//! Scatter tables: any text is refused with its line and a message, or reads into a table of
//! bins whose Hs and periods are those of a sea and whose occurrences sum to a positive finite
//! total; nothing panics (values at the edges of f64, a byte order mark, huge tables).
#![no_main]

use gangway::operability::{Scatter, ScatterPeriods};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    for kind in [ScatterPeriods::Peak, ScatterPeriods::ZeroCrossing] {
        match Scatter::from_text(text, kind) {
            Err((_, message)) => assert!(!message.is_empty()),
            Ok(scatter) => {
                assert!(scatter.hs.iter().all(|h| (gangway::sea::MIN_HS..=gangway::sea::MAX_HS).contains(h)));
                assert!(scatter.periods.iter().all(|p| *p > 0.0 && *p <= gangway::operability::MAX_PERIOD));
                assert!(scatter.total().is_finite() && scatter.total() > 0.0);
                assert!(scatter.hs.len() * scatter.periods.len() <= gangway::operability::MAX_BINS);
            }
        }
    }
});
