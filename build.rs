//! Regenerates `generated/` from the model files whenever a model or the generator changes.
//!
//! The files are written only when their contents change (so a build on a fresh checkout
//! touches nothing), and never when the crate is built from its published package (no
//! `codegen/` beside it), where the packaged `generated/` is compiled as it is.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let models = root.join("models");
    println!("cargo:rerun-if-changed=models");
    println!("cargo:rerun-if-changed=generated");
    println!("cargo:rerun-if-changed=build.rs");
    for entry in gangway_codegen::model_files(&models).unwrap_or_default() {
        println!("cargo:rerun-if-changed={}", entry.display());
    }
    if !root.join("codegen").is_dir() {
        return;
    }
    println!("cargo:rerun-if-changed=codegen/src");
    if let Err(error) = gangway_codegen::regenerate(root) {
        // One error naming the file, the place and the expression; nothing in generated/ changed.
        eprintln!("error: {error}");
        println!("cargo:warning={}", error.to_string().lines().next().unwrap_or_default());
        std::process::exit(1);
    }
}
