//! The straight-line program of one generated function: which operations are bound to locals,
//! in which order, under which names.
//!
//! An operation is bound when it is used twice or more (in other operations or as several
//! outputs), when the derivation named it (an intermediate symbol's value: a frame's angular
//! velocity, a body's Euler moment), when it is the base of a square or cube, and when it is a
//! sine or cosine (paired through one `sin_cos`). Statements follow a depth-first walk from the
//! outputs in their order, so the order depends on what each output needs, not on the order
//! operations were first created, and a body added to a model adds its own lines where they are
//! needed.

use std::collections::{BTreeMap, BTreeSet};

use rustc_hash::FxHashMap as HashMap;

use crate::back::graph::{Graph, Op, OpId};
use crate::back::names::{describe, number_name, Namer};
use crate::ir::expression::{Function, Number, SymbolId, SymbolKind};

/// One bound value.
#[derive(Clone, Debug)]
pub enum Statement {
    /// `let name = op;`
    Value { name: String, op: OpId },
    /// `let (sin_name, cos_name) = argument.sin_cos();`
    SinCos { argument: OpId, sine: (OpId, String), cosine: (OpId, String) },
}

/// A function body: its reads, constants, bound values and results.
pub struct Listing {
    /// State symbols read into locals (coordinates' positions, rates, accelerations, inputs),
    /// in symbol order, with their local names.
    pub reads: Vec<(SymbolId, String)>,
    /// Numeric constants formed once in the scalar type, in first-use order, with their names.
    pub constants: Vec<(Number, String)>,
    pub statements: Vec<Statement>,
    /// The result operations, in output order.
    pub results: Vec<OpId>,
    /// The local each result is bound to, in output order, when [`Listing::bind_results`] bound
    /// them (empty otherwise).
    pub result_names: Vec<String>,
    /// The local name of every bound operation (reads and statements) and of every constant.
    pub names: HashMap<OpId, String>,
    /// Numeric constants by the bits of their value (scale factors hold a number, not an
    /// operation).
    pub constant_names: BTreeMap<u64, String>,
}

/// What the listing of a function may treat as given: operations hoisted into the derived
/// parameters (read as fields), and parameter symbols (read from the parameters).
pub trait Given {
    fn is_given(&self, graph: &Graph, id: OpId) -> bool;
}

/// In a generated function: the derived parameters' fields and the parameters are given.
pub struct Hoisted<'h>(pub &'h BTreeMap<OpId, String>);

impl Given for Hoisted<'_> {
    fn is_given(&self, graph: &Graph, id: OpId) -> bool {
        self.0.contains_key(&id) || is_parameter(graph, id)
    }
}

/// In the derived parameters' constructor: only the parameters are given.
pub struct ParametersOnly;

impl Given for ParametersOnly {
    fn is_given(&self, graph: &Graph, id: OpId) -> bool {
        is_parameter(graph, id)
    }
}

fn is_parameter(graph: &Graph, id: OpId) -> bool {
    matches!(graph.op(id), Op::Symbol(s) if matches!(graph.arena().symbol(*s).kind, SymbolKind::Parameter { .. }))
}

impl Listing {
    /// The listing of `outputs`, each with the label its temporaries are named after when nothing
    /// nearer names them; `namer` holds the names taken in the function's scope.
    pub fn new(graph: &Graph, outputs: &[(String, OpId)], given: &dyn Given, namer: &mut Namer) -> Listing {
        let mut labels: HashMap<OpId, String> = HashMap::default();
        for (label, output) in outputs {
            labels.entry(*output).or_insert_with(|| label.clone());
        }
        let mut builder =
            Builder { graph, given, namer, labels, uses: HashMap::default(), forced: BTreeSet::new(), listing: Listing::empty() };
        builder.count_uses(outputs);
        builder.read_state(outputs);
        let mut visited = BTreeSet::new();
        let mut counters: HashMap<String, usize> = HashMap::default();
        for (label, output) in outputs {
            builder.visit(*output, label, &mut visited, &mut counters);
            builder.listing.results.push(*output);
        }
        builder.listing
    }

    /// Binds every result to a local, after every other statement, those not bound yet under
    /// their label (`mass_gamma_alpha`): a matrix reads each entry of its upper triangle twice.
    /// The new locals name the results only; other statements keep their own spelling of the
    /// same value (a parameter, say).
    pub fn bind_results(&mut self, labels: &[String], namer: &mut Namer) {
        for (&result, label) in self.results.iter().zip(labels) {
            let name = match self.names.get(&result) {
                Some(name) => name.clone(),
                None => {
                    let name = namer.fresh(label);
                    self.statements.push(Statement::Value { name: name.clone(), op: result });
                    name
                }
            };
            self.result_names.push(name);
        }
    }

    fn empty() -> Listing {
        Listing {
            reads: Vec::new(),
            constants: Vec::new(),
            statements: Vec::new(),
            results: Vec::new(),
            result_names: Vec::new(),
            names: HashMap::default(),
            constant_names: BTreeMap::new(),
        }
    }
}

struct Builder<'b, 'g> {
    graph: &'b Graph<'g>,
    given: &'b dyn Given,
    namer: &'b mut Namer,
    /// The first output label of each output operation.
    labels: HashMap<OpId, String>,
    /// How many operations (and output slots) use each operation.
    uses: HashMap<OpId, usize>,
    /// Bound whatever their use count: bases of squares and cubes, sines and cosines, named values.
    forced: BTreeSet<OpId>,
    listing: Listing,
}

impl Builder<'_, '_> {
    /// A leaf needs no statement: a number, a symbol, a given value.
    fn is_leaf(&self, id: OpId) -> bool {
        matches!(self.graph.op(id), Op::Number(_) | Op::Symbol(_)) || self.given.is_given(self.graph, id)
    }

    fn count_uses(&mut self, outputs: &[(String, OpId)]) {
        let mut seen = BTreeSet::new();
        let mut stack: Vec<OpId> = Vec::new();
        for (_, output) in outputs {
            *self.uses.entry(*output).or_insert(0) += 1;
            stack.push(*output);
        }
        while let Some(id) = stack.pop() {
            if !seen.insert(id) || self.is_leaf(id) {
                continue;
            }
            for child in self.graph.children(id) {
                *self.uses.entry(child).or_insert(0) += 1;
                stack.push(child);
            }
            match self.graph.op(id) {
                Op::Power(base, 2 | 3) => {
                    self.forced.insert(*base);
                }
                Op::Call(Function::Sin | Function::Cos, _) => {
                    self.forced.insert(id);
                }
                _ => {}
            }
            if self.graph.derived_name(id).is_some() {
                self.forced.insert(id);
            }
        }
    }

    /// Binds every state symbol the outputs read to a local of its own name.
    fn read_state(&mut self, outputs: &[(String, OpId)]) {
        let mut symbols = BTreeMap::new();
        let mut seen = BTreeSet::new();
        let mut stack: Vec<OpId> = outputs.iter().map(|(_, o)| *o).collect();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) || self.given.is_given(self.graph, id) {
                continue;
            }
            if let Op::Symbol(s) = self.graph.op(id) {
                symbols.insert(*s, id);
            }
            stack.extend(self.graph.children(id));
        }
        for (symbol, id) in symbols {
            let name = self.namer.fresh(&self.graph.arena().symbol(symbol).name);
            self.listing.names.insert(id, name.clone());
            self.listing.reads.push((symbol, name));
        }
    }

    fn is_bound(&self, id: OpId) -> bool {
        !self.is_leaf(id) && (self.uses.get(&id).copied().unwrap_or(0) >= 2 || self.forced.contains(&id))
    }

    /// Post-order walk: children first, then the statement of `id` if it is bound. `context` is
    /// the nearest named value on the way from the output.
    fn visit(&mut self, id: OpId, context: &str, visited: &mut BTreeSet<OpId>, counters: &mut HashMap<String, usize>) {
        if !visited.insert(id) {
            return;
        }
        if let Op::Number(n) = self.graph.op(id) {
            let n = *n;
            self.constant(n);
            let name = self.listing.constant_names[&n.value().to_bits()].clone();
            self.listing.names.insert(id, name);
            return;
        }
        if self.is_leaf(id) {
            return;
        }
        if let Op::Scale(n, _) = self.graph.op(id) {
            let n = *n;
            self.constant(n);
        }
        let own = self.graph.derived_name(id).map(str::to_owned);
        let inner_context = own.clone().unwrap_or_else(|| context.to_owned());
        for child in self.graph.children(id) {
            self.visit(child, &inner_context, visited, counters);
        }
        if !self.is_bound(id) || self.listing.names.contains_key(&id) {
            return;
        }
        match self.graph.op(id).clone() {
            Op::Call(function @ (Function::Sin | Function::Cos), argument) => self.bind_trigonometry(id, function, argument, context, counters),
            _ => {
                // The derivation's name, else the output's label, else what it computes, else its
                // place in the nearest named value.
                let wanted = own
                    .or_else(|| self.labels.get(&id).cloned())
                    .or_else(|| self.described(id))
                    .unwrap_or_else(|| numbered(context, counters));
                let name = self.namer.fresh(&wanted);
                self.listing.names.insert(id, name.clone());
                self.listing.statements.push(Statement::Value { name, op: id });
            }
        }
    }

    /// A sine or cosine, with its partner of the same argument when the function needs both.
    fn bind_trigonometry(&mut self, id: OpId, function: Function, argument: OpId, context: &str, counters: &mut HashMap<String, usize>) {
        let stem = self.described(argument).unwrap_or_else(|| numbered(&format!("{context}_angle"), counters));
        let partner_function = if function == Function::Sin { Function::Cos } else { Function::Sin };
        let partner = self.graph.find(&Op::Call(partner_function, argument)).filter(|p| self.uses.contains_key(p));
        match partner {
            Some(partner) => {
                let (sine, cosine) = if function == Function::Sin { (id, partner) } else { (partner, id) };
                let sine_name = self.namer.fresh(&format!("sin_{stem}"));
                let cosine_name = self.namer.fresh(&format!("cos_{stem}"));
                self.listing.names.insert(sine, sine_name.clone());
                self.listing.names.insert(cosine, cosine_name.clone());
                self.listing.statements.push(Statement::SinCos { argument, sine: (sine, sine_name), cosine: (cosine, cosine_name) });
            }
            None => {
                let name = self.namer.fresh(&format!("{}_{stem}", function.name()));
                self.listing.names.insert(id, name.clone());
                self.listing.statements.push(Statement::Value { name, op: id });
            }
        }
    }

    fn described(&self, id: OpId) -> Option<String> {
        let names = &self.listing.names;
        describe(self.graph, id, &|op| names.get(&op).cloned())
    }

    fn constant(&mut self, n: Number) {
        if !self.listing.constant_names.contains_key(&n.value().to_bits()) {
            let name = self.namer.fresh(&number_name(n.value()));
            self.listing.constant_names.insert(n.value().to_bits(), name.clone());
            self.listing.constants.push((n, name));
        }
    }
}

/// `{context}_term{k}`, `k` counting within the context: the k-th unnamed value the named value
/// `context` needs.
pub fn numbered(context: &str, counters: &mut HashMap<String, usize>) -> String {
    numbered_as(context, "term", counters)
}

/// `{context}_{what}{k}`, `k` counting within the context and `what`.
pub fn numbered_as(context: &str, what: &str, counters: &mut HashMap<String, usize>) -> String {
    let counter = counters.entry(format!("{context}\u{0}{what}")).or_insert(0);
    *counter += 1;
    format!("{context}_{what}{counter}")
}
