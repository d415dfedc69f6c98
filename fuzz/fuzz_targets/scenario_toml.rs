//! Scenario files: any text is refused with an error naming its line or gives a checked
//! scenario; nothing panics.
#![no_main]

use gangway::scenario::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = Scenario::from_toml("fuzz.toml", text) {
            assert!(e.to_string().starts_with("fuzz.toml:"), "an error that does not name the file: {e}");
        }
    }
});
