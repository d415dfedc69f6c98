//! The emitted functions in math notation, under the same names as the Rust: what the equation
//! snapshots pin.

use rustc_hash::FxHashMap as HashMap;

use crate::back::graph::{Graph, Op, OpId};
use crate::back::listing::{Listing, Statement};
use crate::back::plan::Plan;

/// Every derived parameter, then every function: its bound values in order, then its outputs.
pub fn listings(plan: &Plan) -> String {
    let graph = &plan.graph;
    let mut out = format!("inverse_dynamics from: {:?}\n\n## DerivedParameters\n", plan.inverse_dynamics);
    let names = names_of(graph, &plan.derived.listing, &HashMap::default());
    write_statements(&mut out, graph, &plan.derived.listing, &names);
    for (id, field) in &plan.derived.fields {
        let value = graph.render(*id, &names);
        if value != *field {
            out.push_str(&format!("{field} = {value}\n"));
        }
    }
    let hoisted: HashMap<OpId, String> = plan.derived.fields.iter().map(|(id, name)| (*id, format!("d.{name}"))).collect();
    for function in &plan.functions {
        out.push_str(&format!("\n## {}\n", function.name));
        let names = names_of(graph, &function.listing, &hoisted);
        write_statements(&mut out, graph, &function.listing, &names);
        for (k, (label, result)) in function.labels.iter().zip(&function.listing.results).enumerate() {
            // A result bound to a local is written as that local.
            let value = match function.listing.result_names.get(k) {
                Some(name) => name.clone(),
                None => graph.render(*result, &names),
            };
            if value != *label {
                out.push_str(&format!("{label} = {value}\n"));
            }
        }
    }
    out
}

/// The names the listing gives operations (numbers stay numbers), with the hoisted ones.
fn names_of(graph: &Graph, listing: &Listing, hoisted: &HashMap<OpId, String>) -> HashMap<OpId, String> {
    let mut names = hoisted.clone();
    names.extend(listing.names.iter().filter(|(id, _)| !matches!(graph.op(**id), Op::Number(_))).map(|(id, n)| (*id, n.clone())));
    names
}

fn write_statements(out: &mut String, graph: &Graph, listing: &Listing, names: &HashMap<OpId, String>) {
    for statement in &listing.statements {
        match statement {
            Statement::Value { name, op } => {
                // The value's own definition, or the other name it has (a result bound under
                // its label that is a derived parameter, say).
                let value = match names.get(op) {
                    Some(other) if other != name => other.clone(),
                    _ => graph.render_definition(*op, names),
                };
                out.push_str(&format!("{name} = {value}\n"));
            }
            Statement::SinCos { argument, sine, cosine } => {
                out.push_str(&format!("({}, {}) = sin_cos({})\n", sine.1, cosine.1, graph.render(*argument, names)));
            }
        }
    }
}
