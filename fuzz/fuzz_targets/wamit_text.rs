//! WAMIT `.4` motion files: any text is refused with an error naming the file, or imports into
//! a vessel whose every RAO is finite; nothing panics (headings at the edges of the circle,
//! −180° and 180° twice, moduli and phases that disagree with Re and Im).
#![no_main]

use gangway::vessel::{import_wamit, WamitImport, WaterDepth};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    for symmetric in [false, true] {
        let settings = WamitImport { name: "fuzz".to_owned(), ulen: 7.0, port_starboard_symmetric: symmetric, reference_point: [0.0; 3], water_depth: WaterDepth::Infinite };
        match import_wamit("fuzz.4", text, &settings) {
            Err(e) => assert!(e.to_string().starts_with("fuzz.4"), "an error that does not name the file: {e}"),
            Ok((vessel, _)) => {
                for omega in vessel.table.frequencies() {
                    for heading in vessel.table.headings() {
                        let rao = vessel.table.at(*omega, *heading).expect("a node of the table");
                        assert!(rao.iter().all(|h| h.re.is_finite() && h.im.is_finite()));
                    }
                }
            }
        }
    }
});
