//! The generated code's names and order are stable: adding a body to the gangway model changes
//! the lines of that body, the sums its loads enter and little else, because every bound value is
//! named after what the derivation called it (or what it computes, or the named value it serves)
//! and statements follow what each output needs, not the order operations were first created.

use std::collections::BTreeMap;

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
    let start = text.find("## inverse_dynamics\n").expect("the listing has inverse_dynamics");
    let section = &text[start..];
    let end = section[1..].find("\n## ").map_or(section.len(), |k| k + 1);
    section[..end].lines().skip(1).map(str::to_owned).collect()
}

/// Lines of `a` not matched by a line of `b` (as multisets).
fn unmatched(a: &[String], b: &[String]) -> usize {
    let mut counts: BTreeMap<&str, i64> = BTreeMap::new();
    for line in b {
        *counts.entry(line).or_insert(0) += 1;
    }
    a.iter()
        .filter(|line| match counts.get_mut(line.as_str()) {
            Some(n) if *n > 0 => {
                *n -= 1;
                false
            }
            _ => true,
        })
        .count()
}

#[test]
fn adding_a_body_touches_its_own_lines_and_the_sums_it_enters() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let source = std::fs::read_to_string(root.join("models/gangway.toml")).expect("the gangway model");
    let before = inverse_dynamics_listing(source.clone());
    let after = inverse_dynamics_listing(format!("{source}{EXTRA_BODY}"));
    let removed = unmatched(&before, &after);
    let added = unmatched(&after, &before);
    println!("inverse_dynamics: {} lines before, {} after; {removed} changed or removed, {added} changed or added", before.len(), after.len());
    // The body's own lines name it.
    let own = after.iter().filter(|l| l.contains("power_unit")).count();
    assert!(own >= 3, "the new body's load is named after it ({own} lines)");
    // Its load enters the slewing frame's force and moment and, through them, the base's wrench
    // and the generalized forces: a few dozen lines, not the listing.
    assert!(removed * 10 <= before.len(), "{removed} of {} lines changed", before.len());
    assert!(added <= removed + own + 12, "{added} lines added for {own} of the body's own and {removed} changed");
}
