use gangway_codegen::expression::{Node, SymbolKind};
use std::collections::BTreeSet;
fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let eqs = gangway_codegen::derive_model(&root.join("models/gangway.toml"), "models/gangway.toml").unwrap();
    let eq = &eqs[0];
    let a = &eq.arena;
    for (c, q) in eq.coordinates.iter().zip(&eq.generalized_forces) {
        let terms: Vec<_> = match a.node(*q) { Node::Sum { terms, .. } => terms.iter().map(|t| t.0).collect(), _ => vec![*q] };
        let mut rate_monomials = BTreeSet::new();
        let mut config_monomials = BTreeSet::new();
        for t in &terms {
            let factors = match a.node(*t) { Node::Product(f) => f.to_vec(), _ => vec![(*t, 1)] };
            let rates: Vec<_> = factors.iter().filter(|(x, _)| matches!(a.node(*x), Node::Symbol(s) if !matches!(a.symbol(*s).kind, SymbolKind::Parameter{..} | SymbolKind::Position{..}))).cloned().collect();
            let config: Vec<_> = factors.iter().filter(|(x, _)| !a.dependencies(*x).iter().all(|s| matches!(a.symbol(s).kind, SymbolKind::Parameter{..})) && !rates.contains(&(*x, 1)) && !rates.iter().any(|r| r.0 == *x)).cloned().collect();
            rate_monomials.insert(rates);
            config_monomials.insert(config);
        }
        println!("{:16} terms {:4} rate-monomials {:3} config-monomials {:3}", c.name, terms.len(), rate_monomials.len(), config_monomials.len());
    }
}
