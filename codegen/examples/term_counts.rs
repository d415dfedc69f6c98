use gangway_codegen::expression::Node;
fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let eqs = gangway_codegen::derive_model(&root.join("models/gangway.toml"), "models/gangway.toml").unwrap();
    let eq = &eqs[0];
    for (c, q) in eq.coordinates.iter().zip(&eq.generalized_forces) {
        let n = match eq.arena.node(*q) { Node::Sum { terms, .. } => terms.len(), _ => 1 };
        println!("{} {}", c.name, n);
    }
    println!("Q_base_x = {}", eq.arena.display(eq.generalized_forces[4]));
}
