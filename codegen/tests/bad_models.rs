//! Bad models fail generation with an error that names the file, the place (line and
//! column), the body and the expression with the offending span; nothing in `generated/` changes.

use std::path::{Path, PathBuf};
use std::process::Command;

const GOOD: &str = r#"
name = "pendulum"
description = "A point mass on a rod."
gravity = ["0.0", "0.0", "-g"]

[[coordinates]]
name = "theta"
kind = "actuated"
unit = "rad"
description = "angle from the downward vertical"

[[parameters]]
name = "g"
value = 9.81
unit = "m/s²"
description = "gravity"

[[parameters]]
name = "m"
value = 1.0
unit = "kg"
description = "mass"

[[parameters]]
name = "l"
value = 1.0
unit = "m"
description = "length"

[[bodies]]
name = "bob"
mass = "m"
position = ["l * theta.sin()", "0.0", "-l * theta.cos()"]
"#;

/// A project tree in a fresh temporary directory: `models/` with the good model and `bad`,
/// `generated/` holding what the good model alone generates.
fn project(case: &str, bad: &str) -> PathBuf {
    let root = std::env::temp_dir().join(format!("gangway-bad-model-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("models")).unwrap();
    std::fs::write(root.join("models/good.toml"), GOOD).unwrap();
    gangway_codegen::regenerate(&root).expect("the good model generates");
    std::fs::write(root.join("models/bad.toml"), bad).unwrap();
    root
}

fn snapshot_of(directory: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(directory)
        .unwrap()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap()))
        .collect();
    files.sort();
    files
}

/// Runs generation on the tree with the bad model; returns the error text after checking that
/// generated/ did not change, both through the library and through the command line.
fn failure(case: &str, bad: &str) -> String {
    let root = project(case, bad);
    let before = snapshot_of(&root.join("generated"));
    let error = match gangway_codegen::regenerate(&root) {
        Ok(_) => panic!("the bad model `{case}` generated"),
        Err(e) => e.to_string(),
    };
    let output = Command::new(env!("CARGO_BIN_EXE_gangway-codegen"))
        .args(["generate", "--root"])
        .arg(&root)
        .output()
        .expect("the generator runs");
    assert!(!output.status.success(), "the command line accepted the bad model `{case}`");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("models/bad.toml"), "stderr names the file: {stderr}");
    assert_eq!(before, snapshot_of(&root.join("generated")), "generated/ changed");
    std::fs::remove_dir_all(&root).unwrap();
    error
}

fn with(replace: &str, by: &str) -> String {
    assert!(GOOD.contains(replace));
    GOOD.replacen(replace, by, 1).replace("name = \"pendulum\"", "name = \"bad\"")
}

#[test]
fn an_unknown_symbol_is_named_with_its_body_and_span() {
    let error = failure("unknown-symbol", &with("-l * theta.cos()", "-l_rod * theta.cos()"));
    assert!(error.starts_with("models/bad.toml:33:41:"), "{error}");
    assert!(error.contains("body `bob`, position[2]"), "{error}");
    assert!(error.contains("unknown symbol `l_rod`"), "{error}");
    assert!(error.contains("-l_rod * theta.cos()\n     ^^^^^"), "the span points at the symbol: {error}");
}

#[test]
fn a_syntax_error_is_named_with_its_body_and_expression() {
    let error = failure("syntax", &with("mass = \"m\"", "mass = \"m *\""));
    assert!(error.starts_with("models/bad.toml:32:"), "{error}");
    assert!(error.contains("body `bob`, mass"), "{error}");
    assert!(error.contains("syntax error"), "{error}");
    assert!(error.contains("m *\n       ^"), "the span points past the end: {error}");
}

#[test]
fn a_duplicate_coordinate_is_refused() {
    let duplicate = "[[coordinates]]\nname = \"theta\"\nkind = \"prescribed\"\nunit = \"rad\"\ndescription = \"again\"\n\n[[parameters]]";
    let error = failure("duplicate-coordinate", &with("[[parameters]]", duplicate));
    assert!(error.contains("coordinate `theta`: duplicate name: `theta` is already declared as a coordinate"), "{error}");
    assert!(error.starts_with("models/bad.toml:13:8:"), "{error}");
}

#[test]
fn a_duplicate_parameter_is_refused() {
    let duplicate = "[[parameters]]\nname = \"m\"\nvalue = 2.0\nunit = \"kg\"\ndescription = \"again\"\n\n[[bodies]]";
    let error = failure("duplicate-parameter", &with("[[bodies]]", duplicate));
    assert!(error.contains("parameter `m`: duplicate name: `m` is already declared as a parameter"), "{error}");
}

#[test]
fn a_body_with_no_mass_is_refused() {
    let error = failure("no-mass", &with("mass = \"m\"\n", ""));
    assert!(error.contains("body `bob`: the body has no mass"), "{error}");
    let zero = failure("zero-mass", &with("mass = \"m\"", "mass = \"0.0 * m\""));
    assert!(zero.contains("body `bob`, mass: the body has no mass"), "{zero}");
}

#[test]
fn a_non_finite_literal_is_refused() {
    let error = failure("non-finite", &with("l * theta.sin()", "1e999 * theta.sin()"));
    assert!(error.contains("body `bob`, position[0]"), "{error}");
    assert!(error.contains("non-finite literal `1e999`"), "{error}");
    assert!(error.contains("1e999 * theta.sin()\n    ^^^^^"), "{error}");
}

#[test]
fn an_unknown_key_is_refused_with_its_line() {
    let error = failure("unknown-key", &with("mass = \"m\"", "mass = \"m\"\ncolour = \"red\""));
    assert!(error.starts_with("models/bad.toml:33:1:"), "{error}");
    assert!(error.contains("unknown field `colour`"), "{error}");
}

#[test]
fn names_that_would_collide_in_the_generated_code_are_refused() {
    // An input named like a coordinate's rate, Rust keywords, two coordinates whose index
    // constants would both be `THETA`.
    let rate = "[[inputs]]\nname = \"theta_d\"\nunit = \"rad/s\"\ndescription = \"clash\"\n\n[[bodies]]";
    let error = failure("rate-clash", &with("[[bodies]]", rate));
    assert!(error.contains("input `theta_d`: duplicate name: `theta_d` is already declared as a rate of a coordinate"), "{error}");
    let keyword = failure("keyword", &with("name = \"l\"", "name = \"type\"").replace("l * theta", "type * theta"));
    assert!(keyword.contains("parameter `type`: `type` is reserved: a Rust keyword"), "{keyword}");
    let keyword = failure("yield", &with("name = \"l\"", "name = \"yield\"").replace("l * theta", "yield * theta"));
    assert!(keyword.contains("parameter `yield`: `yield` is reserved: a Rust keyword"), "{keyword}");
    let second = "[[coordinates]]\nname = \"Theta\"\nkind = \"prescribed\"\nunit = \"rad\"\ndescription = \"clash\"\n\n[[parameters]]";
    let upper = failure("upper-case", &GOOD.replacen("[[parameters]]", second, 1));
    assert!(upper.contains("coordinate `Theta`: its index constant `THETA` is also coordinate `theta`'s"), "{upper}");
}

#[test]
fn names_like_the_generated_locals_are_free_to_use() {
    // The generated code names its locals after the derivation and makes each unique, so a
    // parameter `t3` or `k2`, or an input `mass_theta_theta` (a matrix entry's label, read into
    // a local of its own), is the model's to take.
    let input = "[[inputs]]\nname = \"mass_theta_theta\"\nunit = \"kg\"\ndescription = \"the bob's mass\"\n\n[[bodies]]";
    let text = GOOD
        .replace("name = \"l\"", "name = \"t3\"")
        .replace("l * theta", "t3 * theta")
        .replace("name = \"m\"", "name = \"k2\"")
        .replace("[[bodies]]", input)
        .replace("mass = \"m\"", "mass = \"mass_theta_theta + k2\"");
    let model = gangway_codegen::front::model::LoadedModel::from_source("models/free.toml", text).expect("the model loads");
    let equations = gangway_codegen::mechanics::derive(&model, gangway_codegen::mechanics::Variant::FixedBase).expect("it derives");
    let module = gangway_codegen::generate(&equations).expect("it generates");
    assert!(module.code.contains("let mass_theta_theta_2 = "), "the matrix entry's local steps aside:\n{}", module.code);
}

#[test]
fn an_unknown_frame_is_refused_with_its_body() {
    let error = failure("unknown-frame", &with("name = \"bob\"", "name = \"bob\"\nframe = \"arm\""));
    assert!(error.starts_with("models/bad.toml:32:9:"), "{error}");
    assert!(error.contains("body `bob`: unknown frame `arm`"), "{error}");
}

#[test]
fn a_frame_whose_parent_comes_later_is_refused() {
    let frames = "[[frames]]\nname = \"lower\"\nparent = \"upper\"\nrotation = \"rz(theta)\"\n\n\
                  [[frames]]\nname = \"upper\"\nrotation = \"rx(theta)\"\n\n[[bodies]]";
    let error = failure("late-parent", &with("[[bodies]]", frames));
    assert!(error.starts_with("models/bad.toml:32:10:"), "{error}");
    assert!(error.contains("frame `lower`: unknown parent frame `upper`"), "{error}");
}

#[test]
fn a_frame_rotation_with_an_unknown_symbol_is_named() {
    let frames = "[[frames]]\nname = \"swing\"\nrotation = \"rz(phi)\"\n\n[[bodies]]";
    let error = failure("frame-symbol", &with("[[bodies]]", frames));
    assert!(error.contains("frame `swing`, rotation"), "{error}");
    assert!(error.contains("unknown symbol `phi`"), "{error}");
}

#[test]
fn a_wrong_typed_parameter_value_says_what_was_expected() {
    // A parameter's value is a number or three: a string is refused with both said, not with
    // serde's "did not match any variant of untagged enum".
    let error = failure("wrong-typed-value", &with("value = 9.81", "value = \"fast\""));
    assert!(error.contains("expected a number or an array of three numbers, found string `\"fast\"`"), "{error}");
    assert!(!error.contains("untagged"), "{error}");
    let error = failure("two-numbers", &with("value = 9.81", "value = [1.0, 2.0]"));
    assert!(error.contains("found an array of 2 numbers"), "{error}");
}

#[test]
fn the_generator_gives_help() {
    // `--help` prints the commands and succeeds (it used to be taken for an unknown command).
    for flag in ["--help", "-h"] {
        let output = Command::new(env!("CARGO_BIN_EXE_gangway-codegen")).arg(flag).output().expect("the generator runs");
        assert!(output.status.success(), "{flag}: {}", String::from_utf8_lossy(&output.stderr));
        let text = String::from_utf8_lossy(&output.stdout);
        assert!(text.contains("Usage: gangway-codegen") && text.contains("check"), "{text}");
    }
}
