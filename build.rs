//! Regenerates `generated/` from the model files whenever a model or the generator changes.
//!
//! The files are written only when their contents change, so a build on a fresh checkout touches
//! nothing. With `CI` set (or `GANGWAY_GENERATED=check`) nothing is written: a stale `generated/`
//! fails the build with the one-line fix instead. Built from its published package (no
//! `codegen/` beside it), the crate compiles the packaged `generated/` as it is.

use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let models = root.join("models");
    println!("cargo:rerun-if-changed=models");
    println!("cargo:rerun-if-changed=generated");
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-env-changed=CI");
    println!("cargo:rerun-if-env-changed=GANGWAY_GENERATED");
    for entry in gangway_codegen::model_files(&models).unwrap_or_default() {
        println!("cargo:rerun-if-changed={}", entry.display());
    }
    if !root.join("codegen").is_dir() {
        return;
    }
    println!("cargo:rerun-if-changed=codegen/src");
    let check_only = std::env::var_os("CI").is_some_and(|v| !v.is_empty() && v != "false")
        || std::env::var("GANGWAY_GENERATED").is_ok_and(|v| v == "check");
    let result = if check_only {
        gangway_codegen::generate_all(root, &models).and_then(|modules| {
            Ok(gangway_codegen::check_fresh(&root.join("generated"), &gangway_codegen::generated_files(&modules))?)
        })
    } else {
        gangway_codegen::regenerate(root).map(|_| ())
    };
    if let Err(error) = result {
        let error = error.to_string();
        // One error naming the file, the place and the expression; nothing in generated/ changed.
        eprintln!("error: {error}");
        println!("cargo:warning={}", error.lines().next().unwrap_or_default());
        std::process::exit(1);
    }
}
