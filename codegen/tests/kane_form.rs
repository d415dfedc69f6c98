//! Kane's structured generalized forces (the form `inverse_dynamics` is emitted from) against
//! Lagrange's equations derived from the energies. Once every intermediate symbol is expanded the
//! two are the same function: the same canonical expression where the simplifier can show it,
//! and otherwise (square roots of sums that it cannot match with their squares) the same values
//! to round-off at random states and parameters.

use std::path::Path;

use gangway_codegen::ir::expression::SymbolId;

/// A reproducible value in [0.5, 1.5) for symbol `s` at sample `k`: positive, so square roots
/// and masses stay physical.
fn sample(s: SymbolId, k: u64) -> f64 {
    let mut x = (u64::from(s.0) + 1).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ k.wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x ^= x >> 31;
    x = x.wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^= x >> 29;
    0.5 + (x >> 11) as f64 / (1u64 << 53) as f64
}

#[test]
fn kane_form_equals_lagrange_form_for_every_shipped_model() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let files = gangway_codegen::model_files(&root.join("models")).expect("model files");
    assert!(files.len() >= 5, "the shipped models are found");
    let mut exact = 0;
    for file in files {
        for mut equations in gangway_codegen::derive_model(&file, &file.display().to_string()).expect("derives") {
            // Intermediates take symbol slots: a shipped model keeps room for more bodies.
            let used = equations.arena.symbols().len();
            assert!(
                used <= gangway_codegen::ir::expression::MAX_SYMBOLS / 2,
                "{} uses {used} of {} symbols",
                equations.module,
                gangway_codegen::ir::expression::MAX_SYMBOLS
            );
            let names: Vec<String> = equations.coordinates.iter().map(|c| c.name.clone()).collect();
            for (j, name) in names.iter().enumerate() {
                let lagrange = equations.generalized_forces[j];
                let kane = equations.arena.expand(equations.structured_generalized_forces[j]).expect("expands");
                let difference = equations.arena.sub(kane, lagrange).expect("subtracts");
                if equations.arena.as_number(difference) == Some(0.0) {
                    exact += 1;
                    continue;
                }
                // The textbook models have no square roots of sums: they must agree exactly.
                assert!(
                    equations.module.starts_with("gangway"),
                    "{}: Q[{name}] differs between Kane's and Lagrange's forms: {}",
                    equations.module,
                    equations.arena.display(difference)
                );
                for k in 0..20 {
                    let at = |s: SymbolId| sample(s, k);
                    let (a, b) = (equations.arena.evaluate(kane, &at), equations.arena.evaluate(lagrange, &at));
                    assert!(
                        (a - b).abs() <= 1e-10 * (1.0 + b.abs()),
                        "{}: Q[{name}] differs between Kane's and Lagrange's forms at sample {k}: {a} against {b}",
                        equations.module
                    );
                }
            }
        }
    }
    assert!(exact >= 6, "the textbook models agree exactly ({exact} coordinates did)");
}
