//! `gangway-codegen`'s command line: the order of its arguments is free, a mistake is a usage
//! error (status 2) found before anything is generated, and `--version` answers.

use std::process::{Command, Output};

fn codegen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway-codegen")).args(args).output().expect("the generator runs")
}

#[test]
fn root_before_or_after_the_command_checks_the_same_tree() {
    // The project's own generated/ is fresh (tests/generated_is_fresh.rs): `check` passes
    // whichever side of it `--root` stands.
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    for args in [["--root", root, "check"], ["check", "--root", root]] {
        let output = codegen(&args);
        assert!(output.status.success(), "{args:?}: {}", String::from_utf8_lossy(&output.stderr));
    }
}

#[test]
fn an_unknown_command_or_option_is_a_usage_error_with_status_2() {
    for (args, named) in [(&["sail"][..], "unknown command `sail`"), (&["check", "--fast"], "unknown option `--fast`"), (&["--root"], "--root needs a directory")] {
        let output = codegen(args);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(named) && stderr.contains("Usage: gangway-codegen"), "{args:?}: {stderr}");
        assert!(output.stdout.is_empty(), "{args:?} printed on stdout");
    }
}

#[test]
fn version_and_help_succeed_and_help_shows_examples() {
    let version = codegen(&["--version"]);
    assert!(version.status.success());
    assert_eq!(String::from_utf8_lossy(&version.stdout).trim(), format!("gangway-codegen {}", env!("CARGO_PKG_VERSION")));
    let help = codegen(&["check", "--help"]);
    assert!(help.status.success());
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(text.contains("Examples:\n  cargo run -p gangway-codegen -- stats") && text.contains("Exit status"), "{text}");
}
