//! Regenerates `generated/` from the model files whenever a model or the generator changes.
//!
//! The files are written only when their contents change (so a build on a fresh checkout
//! touches nothing), and never when the crate is built from its published package (no
//! `codegen/` beside it), where the packaged `generated/` is compiled as it is.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let models = root.join("models");
    let generated = root.join("generated");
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
    let modules = match gangway_codegen::generate_all(root, &models) {
        Ok(modules) => modules,
        Err(error) => {
            // One error, naming the file, place and expression; nothing in generated/ changes.
            eprintln!("error: {error}");
            println!("cargo:warning={}", error.to_string().lines().next().unwrap_or_default());
            std::process::exit(1);
        }
    };
    let files = gangway_codegen::generated_files(&modules);
    if let Err(error) = gangway_codegen::write_if_changed(&generated, &files) {
        eprintln!("error: {error}");
        std::process::exit(1);
    }
}
