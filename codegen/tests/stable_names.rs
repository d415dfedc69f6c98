//! The generated code's names and order are stable: adding a body to the gangway model changes
//! the lines of that body, the sums its loads enter and little else, because every bound value is
//! named after what the derivation called it (or what it computes, or the named value it serves)
//! and statements follow what each output needs, not the order operations were first created.

use gangway_codegen::front::model::LoadedModel;
use gangway_codegen::mechanics::{derive, Variant};

/// A hydraulic power unit on the slewing platform: a point mass behind the slewing axis.
const EXTRA_BODY: &str = r#"
[[bodies]]
name = "power_unit"
frame = "slewing"
mass = "m_slew"
position = ["-l_b1", "0.0", "z_slew"]
"#;

/// The `inverse_dynamics` section of the emitted listing (math notation, the Rust's names).
fn inverse_dynamics_listing(source: String) -> Vec<String> {
    let model = LoadedModel::from_source("models/gangway.toml", source).expect("the model loads");
    let equations = derive(&model, Variant::MovingBase).expect("the model derives");
    let module = gangway_codegen::generate(&equations).expect("the model generates");
    let text = module.equations;
    assert!(text.contains("inverse_dynamics from: Kane"), "the gangway's inverse dynamics is emitted in Kane's form");
    let start = text.find("## inverse_dynamics\n").expect("the listing has inverse_dynamics");
    let section = &text[start..];
    let end = section[1..].find("\n## ").map_or(section.len(), |k| k + 1);
    section[..end].lines().skip(1).map(str::to_owned).collect()
}

/// The longest common subsequence of two listings' lines: what an ordered diff keeps.
fn kept_in_order(a: &[String], b: &[String]) -> usize {
    let mut row = vec![0usize; b.len() + 1];
    for x in a {
        let mut diagonal = 0;
        for (k, y) in b.iter().enumerate() {
            let above = row[k + 1];
            row[k + 1] = if x == y { diagonal + 1 } else { above.max(row[k]) };
            diagonal = above;
        }
    }
    row[b.len()]
}

#[test]
fn adding_a_body_touches_its_own_lines_and_the_sums_it_enters() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let source = std::fs::read_to_string(root.join("models/gangway.toml")).expect("the gangway model");
    // The body goes in the middle of the model's bodies, before the luffing cylinder's.
    let at = source.find("[[bodies]]\nname = \"cylinder_barrel\"").expect("the cylinder's barrel is a body");
    let with_body = format!("{}{}\n{}", &source[..at], EXTRA_BODY.trim_start(), &source[at..]);
    let before = inverse_dynamics_listing(source.clone());
    let after = inverse_dynamics_listing(with_body);
    let kept = kept_in_order(&before, &after);
    let (removed, added) = (before.len() - kept, after.len() - kept);
    println!("inverse_dynamics: {} lines before, {} after; an ordered diff removes {removed} and adds {added}", before.len(), after.len());
    // The body's own lines name it.
    let own = after.iter().filter(|l| l.contains("power_unit")).count();
    assert!(own >= 3, "the new body's load is named after it ({own} lines)");
    // Every line that changes is the body's own or a sum its load enters: the slewing frame's
    // force and moment, and the slewing base's acceleration, which now shares a term with it.
    let entered = ["force_slewing_", "moment_slewing_", "acceleration_less_gravity_slewing_base_"];
    for line in before.iter().filter(|l| !after.contains(l)).chain(after.iter().filter(|l| !before.contains(l))) {
        let name = line.split(" = ").next().unwrap_or_default();
        assert!(
            name.contains("power_unit") || entered.iter().any(|e| name.starts_with(e)),
            "a line the body should not touch changed: {line}"
        );
    }
    // An ordered diff touches a small part of the listing (numbering temporaries in creation
    // order, as a plain counter would, changes nearly every line after the body's).
    assert!(removed * 100 <= 15 * before.len(), "{removed} of {} lines changed", before.len());
    assert!(added <= removed + own + 6, "{added} lines added for {own} of the body's own and {removed} changed");
}
