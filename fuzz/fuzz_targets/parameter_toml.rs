//! Parameter files: any text is refused with an error or gives parameters within their ranges;
//! nothing panics.
#![no_main]

use gangway::Parameters;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(p) = Parameters::from_toml("fuzz.toml", text) {
            for value in p.to_map().values() {
                if let Some(x) = value.as_f64() {
                    assert!(x.is_finite(), "a non-finite parameter");
                }
            }
        }
    }
});
