//! Model files and their expressions: any text is refused with an error naming the file or
//! loads; any expression is refused or parses into the arena; nothing panics.
#![no_main]

use gangway_codegen::front::model::LoadedModel;
use gangway_codegen::Scratch;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Err(e) = LoadedModel::from_source("models/fuzz.toml", text.to_owned()) {
        assert!(e.to_string().starts_with("models/fuzz.toml"), "an error that does not name the file: {e}");
    }
    // The first line as an expression in x and y.
    let expression = text.lines().next().unwrap_or_default();
    if expression.len() <= 200 {
        if let Ok(scratch) = Scratch::parse(expression, &["x", "y"], &[]) {
            let _ = scratch.text();
        }
    }
});
