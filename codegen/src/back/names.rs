//! Names of the generated code's locals and fields: valid, unique, and read as what they hold.
//!
//! A value keeps the name the derivation gave it (`euler_moment_main_arm_x`); a short
//! expression is named by what it computes (`alpha_d_squared`, `sin_psi_c`); anything else is
//! named after the named value it is first needed for, with a counter local to that value
//! (`force_slewing_frame_x_t2`), so adding a body elsewhere renames nothing here.

use std::collections::BTreeSet;

use crate::back::graph::{Graph, Op, OpId};
use crate::ir::expression::{Function, SymbolKind};
use crate::ir::keywords::is_rust_keyword;

/// The longest name made from an expression's text; longer ones fall back to their context.
const LONGEST_DESCRIPTION: usize = 36;

/// Names of the generated functions' own arguments, types and crate, besides Rust's keywords.
const RESERVED: [&str; 9] = ["S", "nalgebra", "d", "inputs", "q", "qd", "qdd", "parameters", "f"];

/// Hands out names that are valid identifiers and unique in one scope.
#[derive(Default)]
pub struct Namer {
    taken: BTreeSet<String>,
}

impl Namer {
    /// A scope where the given names are taken already.
    pub fn new<'a>(taken: impl IntoIterator<Item = &'a str>) -> Namer {
        Namer { taken: taken.into_iter().map(str::to_owned).collect() }
    }

    /// `wanted` made a valid identifier, with `_2`, `_3`, … appended on a collision.
    pub fn fresh(&mut self, wanted: &str) -> String {
        let base = identifier(wanted);
        let mut name = base.clone();
        let mut k = 2;
        while self.taken.contains(&name) || RESERVED.contains(&name.as_str()) || is_rust_keyword(&name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.taken.insert(name.clone());
        name
    }
}

/// `text` as an identifier: other characters become `_`, runs of `_` are one, and a leading
/// digit gets a `v` in front.
pub fn identifier(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let c = if c.is_ascii_alphanumeric() { c } else { '_' };
        if c == '_' && out.ends_with('_') {
            continue;
        }
        out.push(c);
    }
    let trimmed = out.trim_matches('_');
    match trimmed.chars().next() {
        None => "value".to_owned(),
        Some(c) if c.is_ascii_digit() => format!("v{trimmed}"),
        Some(_) => trimmed.to_owned(),
    }
}

/// The name of a numeric constant: `zero`, `one`, `two`, `half`, … or its digits
/// (`constant_1_5`, `minus_constant_3_2`).
pub fn number_name(value: f64) -> String {
    let words = [(0.0, "zero"), (1.0, "one"), (2.0, "two"), (3.0, "three"), (4.0, "four"), (0.5, "half"), (0.25, "quarter")];
    let magnitude = value.abs();
    let word = match words.iter().find(|(v, _)| *v == magnitude) {
        Some((_, w)) => (*w).to_owned(),
        None => format!("constant_{}", crate::ir::expression::format_number(magnitude).replace(['.', '-', '+'], "_")),
    };
    if value < 0.0 {
        format!("minus_{word}")
    } else {
        word
    }
}

/// A name for `id` from what it computes, when that is short: atoms by their names, one level
/// or two levels of `plus`, `minus`, `times`, `over`, `squared`, a function's name before its
/// argument.
/// `named` gives the names of operations bound already (`None` when not bound).
pub fn describe(graph: &Graph, id: OpId, named: &dyn Fn(OpId) -> Option<String>) -> Option<String> {
    let text = describe_at(graph, id, named, 2)?;
    (text.len() <= LONGEST_DESCRIPTION).then_some(text)
}

fn describe_at(graph: &Graph, id: OpId, named: &dyn Fn(OpId) -> Option<String>, depth: usize) -> Option<String> {
    if let Some(name) = named(id) {
        return Some(name);
    }
    if let Some(name) = graph.derived_name(id) {
        return Some(name.to_owned());
    }
    let inner = |c: OpId| if depth > 1 { describe_at(graph, c, named, depth - 1) } else { atom(graph, c, named) };
    match graph.op(id) {
        Op::Number(n) => Some(number_name(n.value())),
        Op::Symbol(s) => Some(symbol_name(graph, *s)),
        Op::Sum(terms) if terms.len() <= 2 => {
            let mut out = String::new();
            for (k, (term, negative)) in terms.iter().enumerate() {
                let text = inner(*term)?;
                match (k, negative) {
                    (0, false) => {}
                    (0, true) => out.push_str("minus_"),
                    (_, false) => out.push_str("_plus_"),
                    (_, true) => out.push_str("_minus_"),
                }
                out.push_str(&text);
            }
            Some(out)
        }
        Op::Product(factors) if factors.len() <= 3 => {
            factors.iter().map(|f| inner(*f)).collect::<Option<Vec<_>>>().map(|parts| parts.join("_times_"))
        }
        Op::Scale(n, a) => Some(format!("{}_times_{}", number_name(n.value()), inner(*a)?)),
        Op::Divide(a, b) => match graph.op(*a) {
            Op::Number(n) if n.value() == 1.0 => Some(format!("inverse_{}", inner(*b)?)),
            _ => Some(format!("{}_over_{}", inner(*a)?, inner(*b)?)),
        },
        Op::Power(a, 2) => Some(format!("{}_squared", inner(*a)?)),
        Op::Power(a, 3) => Some(format!("{}_cubed", inner(*a)?)),
        Op::Power(a, e) => Some(format!("{}_to_the_{}", inner(*a)?, identifier(&e.to_string()))),
        Op::Call(Function::Sqrt, a) => Some(format!("root_of_{}", inner(*a)?)),
        Op::Call(function, a) => Some(format!("{}_{}", function.name(), inner(*a)?)),
        Op::Atan2(y, x) => Some(format!("atan2_{}_{}", inner(*y)?, inner(*x)?)),
        _ => None,
    }
}

/// The name of an atom (a symbol, a number or a bound operation); compound expressions have none.
fn atom(graph: &Graph, id: OpId, named: &dyn Fn(OpId) -> Option<String>) -> Option<String> {
    if let Some(name) = named(id) {
        return Some(name);
    }
    match graph.op(id) {
        Op::Number(n) => Some(number_name(n.value())),
        Op::Symbol(s) => Some(symbol_name(graph, *s)),
        _ => graph.derived_name(id).map(str::to_owned),
    }
}

/// A symbol's name as an identifier: `I_main[1]` → `I_main_1`.
fn symbol_name(graph: &Graph, symbol: crate::ir::expression::SymbolId) -> String {
    let symbol = graph.arena().symbol(symbol);
    match &symbol.kind {
        SymbolKind::Parameter { name, component: Some(k) } => format!("{name}_{k}"),
        _ => identifier(&symbol.name),
    }
}
