//! Kane's structured generalized forces (the form `inverse_dynamics` is emitted from) against
//! Lagrange's equations derived from the energies: once every intermediate symbol is expanded,
//! the two must be the same canonical expression, coordinate by coordinate.

use std::path::Path;

#[test]
fn kane_form_expands_to_lagrange_form_for_every_shipped_model() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let files = gangway_codegen::model_files(&root.join("models")).expect("model files");
    assert!(files.len() >= 5, "the shipped models are found");
    for file in files {
        for mut equations in gangway_codegen::derive_model(&file, &file.display().to_string()).expect("derives") {
            let names: Vec<String> = equations.coordinates.iter().map(|c| c.name.clone()).collect();
            for (j, name) in names.iter().enumerate() {
                let lagrange = equations.generalized_forces[j];
                let kane = equations.arena.expand(equations.structured_generalized_forces[j]).expect("expands");
                let difference = equations.arena.sub(kane, lagrange).expect("subtracts");
                assert_eq!(
                    equations.arena.as_number(difference),
                    Some(0.0),
                    "{}: Q[{name}] differs between Kane's and Lagrange's forms: {}",
                    equations.module,
                    equations.arena.display(difference)
                );
            }
        }
    }
}
