//! The derived equations of every shipped model, pinned as readable math (one snapshot per
//! model variant). A change to a model or to the generator shows up here as a diff of the
//! equations; accept it with `cargo insta review`.

#[test]
fn derived_equations_of_every_shipped_model() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let modules = gangway_codegen::generate_all(root, &root.join("models")).expect("the shipped models generate");
    assert!(modules.len() >= 6, "every shipped model is generated");
    for module in modules {
        insta::assert_snapshot!(module.module.clone(), module.equations);
    }
}
