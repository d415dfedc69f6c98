//! Rust emission: the evaluation graph written out as straight-line generic Rust through
//! `quote!`, checked by `syn` and formatted by `prettyplease`.

use std::collections::{BTreeMap, BTreeSet};

use rustc_hash::FxHashMap as HashMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};

use crate::back::graph::{Graph, Op, OpId, OperationCount};
use crate::ir::expression::{Function, SymbolKind};
use crate::mechanics::{DefaultValue, Equations};

/// What a generated function returns.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shape {
    Scalar,
    Vector,
    SymmetricMatrix,
}

/// Which state arguments a generated function takes.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Order {
    Positions,
    Velocities,
    Accelerations,
}

struct GeneratedFunction {
    name: &'static str,
    doc: String,
    order: Order,
    shape: Shape,
    outputs: Vec<OpId>,
}

/// Operation counts of one generated function.
#[derive(Clone, Debug)]
pub struct FunctionStatistics {
    pub name: String,
    /// Per evaluation, after elimination and hoisting.
    pub emitted: OperationCount,
    /// The same outputs written out as expanded trees.
    pub expanded: OperationCount,
}

/// The emitted module and its statistics.
pub struct Emitted {
    pub code: String,
    pub statistics: Vec<FunctionStatistics>,
    /// Operations done once per parameter set (the derived parameters).
    pub per_parameter_set: OperationCount,
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    Additive,
    Multiplicative,
    Unary,
    Atom,
}

/// Names and bindings while one function body is written.
struct Body<'g> {
    graph: &'g Graph<'g>,
    /// Constant ops read from the derived-parameter struct (`None` inside `DerivedParameters::new`).
    derived: Option<&'g BTreeMap<OpId, Ident>>,
    bound: HashMap<OpId, TokenStream>,
    statements: Vec<TokenStream>,
}

pub fn emit(equations: &Equations, header: &str) -> Result<Emitted, String> {
    let arena = &equations.arena;
    let n = equations.coordinates.len();
    let mut graph = Graph::new(arena);
    let convert_all = |graph: &mut Graph, ids: &[crate::ir::expression::Id]| ids.iter().map(|&i| graph.convert(i)).collect::<Vec<_>>();
    let upper: Vec<crate::ir::expression::Id> =
        (0..n).flat_map(|j| (j..n).map(move |k| (j, k))).map(|(j, k)| equations.mass_matrix[j][k]).collect();
    // The expanded forms first: the structured one marks its intermediates' operations as shared
    // values that later conversions do not merge into larger products.
    let mass_matrix = convert_all(&mut graph, &upper);
    let bias = convert_all(&mut graph, &equations.bias);
    let gravity = convert_all(&mut graph, &equations.gravity);
    let kinetic_energy = convert_all(&mut graph, &[equations.kinetic_energy]);
    let potential_energy = convert_all(&mut graph, &[equations.potential_energy]);
    // `inverse_dynamics` from Kane's structured form or Lagrange's expanded one, whichever
    // evaluates in fewer operations (the structured form wins for chains of bodies, the
    // expanded one for the smallest models, where its cancellations matter more).
    let expanded_form = convert_all(&mut graph, &equations.generalized_forces);
    let structured = convert_all(&mut graph, &equations.structured_generalized_forces);
    let inverse_dynamics =
        if graph.count(&structured, true).total() <= graph.count(&expanded_form, true).total() { structured } else { expanded_form };
    let functions = vec![
        GeneratedFunction {
            name: "mass_matrix",
            doc: "The mass matrix `M(q) = ∂Q/∂q̈`, symmetric; entry units follow the coordinates (kg, kg·m, kg·m²).".into(),
            order: Order::Positions,
            shape: Shape::SymmetricMatrix,
            outputs: mass_matrix,
        },
        GeneratedFunction {
            name: "bias",
            doc: "The bias `h(q, q̇) = Q(q, q̇, q̈ = 0)`: velocity-dependent and gravity terms, so that `Q = M·q̈ + h`.".into(),
            order: Order::Velocities,
            shape: Shape::Vector,
            outputs: bias,
        },
        GeneratedFunction {
            name: "gravity",
            doc: "The gravity vector `∂V/∂q`: the generalized forces that hold the mechanism still.".into(),
            order: Order::Positions,
            shape: Shape::Vector,
            outputs: gravity,
        },
        GeneratedFunction {
            name: "inverse_dynamics",
            doc: "The generalized force `Q_j = d/dt ∂L/∂q̇_j − ∂L/∂q_j` of every coordinate (N for lengths, N·m for angles).".into(),
            order: Order::Accelerations,
            shape: Shape::Vector,
            outputs: inverse_dynamics,
        },
        GeneratedFunction {
            name: "kinetic_energy",
            doc: "The kinetic energy `T(q, q̇)` (J).".into(),
            order: Order::Velocities,
            shape: Shape::Scalar,
            outputs: kinetic_energy,
        },
        GeneratedFunction {
            name: "potential_energy",
            doc: "The potential energy `V(q)` of gravity (J), zero at the base origin.".into(),
            order: Order::Positions,
            shape: Shape::Scalar,
            outputs: potential_energy,
        },
    ];
    let expanded: Vec<OperationCount> = [
        upper.clone(),
        equations.bias.clone(),
        equations.gravity.clone(),
        equations.generalized_forces.clone(),
        vec![equations.kinetic_energy],
        vec![equations.potential_energy],
    ]
    .iter()
    .map(|ids| crate::back::graph::expanded_count(arena, ids))
    .collect();

    // Constant operations at the boundary to state-dependent ones become derived parameters.
    let mut boundary = BTreeSet::new();
    for f in &functions {
        let mut seen = BTreeSet::new();
        let mut stack = f.outputs.clone();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) {
                continue;
            }
            if graph.is_constant(id) {
                if !matches!(graph.op(id), Op::Number(_) | Op::Symbol(_)) {
                    boundary.insert(id);
                }
                continue;
            }
            stack.extend(graph.children(id));
        }
    }
    let derived: BTreeMap<OpId, Ident> =
        boundary.iter().enumerate().map(|(k, id)| (*id, format_ident!("k{}", k))).collect();
    let boundary_ops: Vec<OpId> = boundary.iter().copied().collect();
    let per_parameter_set = graph.count(&boundary_ops, false);

    let module_doc = &equations.description;
    let coordinate_count = Literal::usize_unsuffixed(n);
    let coordinate_names: Vec<&str> = equations.coordinates.iter().map(|c| c.name.as_str()).collect();
    let index_consts: Vec<TokenStream> = equations
        .coordinates
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let ident = format_ident!("{}", c.name.to_uppercase());
            let kind = c.actuation.name();
            let extra = if c.instantaneous { " Its position is zero at the instant of evaluation." } else { "" };
            let doc = format!("Index of `{}` ({kind}, {}): {}.{extra}", c.name, c.unit, c.description);
            let k = Literal::usize_unsuffixed(k);
            quote! { #[doc = #doc] pub const #ident: usize = #k; }
        })
        .collect();

    let parameter_fields: Vec<TokenStream> = equations
        .parameters
        .iter()
        .map(|p| {
            let ident = format_ident!("{}", p.name);
            let doc = format!("{} ({}).", p.description, p.unit);
            match p.default {
                DefaultValue::Scalar(_) => quote! { #[doc = #doc] pub #ident: S, },
                DefaultValue::Vector(_) => quote! { #[doc = #doc] pub #ident: [S; 3], },
            }
        })
        .collect();
    let parameter_defaults: Vec<TokenStream> = equations
        .parameters
        .iter()
        .map(|p| {
            let ident = format_ident!("{}", p.name);
            match &p.default {
                DefaultValue::Scalar(x) => {
                    let v = float_literal(*x);
                    quote! { #ident: #v, }
                }
                DefaultValue::Vector(v) => {
                    let [a, b, c] = v.map(float_literal);
                    quote! { #ident: [#a, #b, #c], }
                }
            }
        })
        .collect();
    let parameter_maps: Vec<TokenStream> = equations
        .parameters
        .iter()
        .map(|p| {
            let ident = format_ident!("{}", p.name);
            match p.default {
                DefaultValue::Scalar(_) => quote! { #ident: f(self.#ident), },
                DefaultValue::Vector(_) => quote! { #ident: self.#ident.map(&mut f), },
            }
        })
        .collect();
    let input_fields: Vec<TokenStream> = equations
        .inputs
        .iter()
        .map(|i| {
            let ident = format_ident!("{}", i.name);
            let doc = format!("{} ({}).", i.description, i.unit);
            quote! { #[doc = #doc] pub #ident: S, }
        })
        .collect();
    let (no_inputs_field, no_inputs_init) = if equations.inputs.is_empty() {
        (
            quote! { #[doc(hidden)] pub _scalar: core::marker::PhantomData<S>, },
            quote! { _scalar: core::marker::PhantomData, },
        )
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    let input_maps: Vec<TokenStream> = equations
        .inputs
        .iter()
        .map(|i| {
            let ident = format_ident!("{}", i.name);
            quote! { #ident: f(self.#ident), }
        })
        .collect();

    // The derived parameters: computed once per parameter set.
    let mut body = Body { graph: &graph, derived: None, bound: HashMap::default(), statements: Vec::new() };
    body.bind_shared(&boundary_ops);
    let derived_values: Vec<TokenStream> = boundary_ops.iter().map(|&id| body.expression(id, Precedence::Additive).0).collect();
    let derived_statements = std::mem::take(&mut body.statements);
    let derived_fields: Vec<TokenStream> = boundary_ops
        .iter()
        .map(|id| {
            let ident = &derived[id];
            let doc = format!("`{}`", render_math(&graph, equations, *id));
            quote! { #[doc = #doc] pub #ident: S, }
        })
        .collect();
    let derived_inits: Vec<TokenStream> = boundary_ops
        .iter()
        .zip(&derived_values)
        .map(|(id, value)| {
            let ident = &derived[id];
            quote! { #ident: #value, }
        })
        .collect();

    let mut statistics = Vec::new();
    let mut function_items = Vec::new();
    for (f, expanded) in functions.iter().zip(&expanded) {
        let emitted = graph.count(&f.outputs, true);
        statistics.push(FunctionStatistics { name: f.name.to_owned(), emitted, expanded: *expanded });
        function_items.push(emit_function(&graph, equations, &derived, f, n));
    }

    let coordinate_count_doc = format!("Number of coordinates ({coordinate_count}).");
    let tokens = quote! {
        #![doc = #module_doc]
        #![allow(non_snake_case, clippy::all, clippy::pedantic, unused_parens)]

        #[allow(unused_imports)]
        use nalgebra::{ComplexField, RealField};

        #[doc = #coordinate_count_doc]
        pub const COORDINATE_COUNT: usize = #coordinate_count;

        /// Names of the coordinates, in the order of every vector and matrix index.
        pub const COORDINATES: [&str; #coordinate_count] = [#(#coordinate_names),*];

        #(#index_consts)*

        /// The model's parameters: every one is a runtime value, none is built into the equations.
        #[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct Parameters<S> {
            #(#parameter_fields)*
        }

        impl Default for Parameters<f64> {
            /// The values of the model file.
            fn default() -> Self {
                Parameters { #(#parameter_defaults)* }
            }
        }

        impl<S: Copy> Parameters<S> {
            /// The same parameters in another scalar type (for example a dual number).
            pub fn map<T>(&self, mut f: impl FnMut(S) -> T) -> Parameters<T> {
                Parameters { #(#parameter_maps)* }
            }
        }

        /// Values given per evaluation and constant in time.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Inputs<S> {
            #(#input_fields)*
            #no_inputs_field
        }

        impl<S: Copy> Inputs<S> {
            /// The same inputs in another scalar type.
            #[allow(unused_mut, unused_variables)]
            pub fn map<T>(&self, mut f: impl FnMut(S) -> T) -> Inputs<T> {
                Inputs { #(#input_maps)* #no_inputs_init }
            }
        }

        /// The parameters with their parameter-only sub-expressions computed once.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct DerivedParameters<S> {
            pub parameters: Parameters<S>,
            #(#derived_fields)*
        }

        impl<S: RealField + Copy> DerivedParameters<S> {
            /// Computes the parameter-only sub-expressions of every function of the model.
            pub fn new(parameters: &Parameters<S>) -> Self {
                let d = parameters;
                #(#derived_statements)*
                DerivedParameters { parameters: *parameters, #(#derived_inits)* }
            }
        }

        #(#function_items)*
    };
    if std::env::var_os("GANGWAY_CODEGEN_DUMP").is_some() {
        eprintln!("{tokens}");
    }
    let file: syn::File = syn::parse2(tokens).map_err(|e| format!("the emitted code does not parse: {e}"))?;
    let code = format!("{header}\n{}", with_spaced_docs(&prettyplease::unparse(&file)));
    Ok(Emitted { code, statistics, per_parameter_set })
}

fn emit_function(
    graph: &Graph,
    equations: &Equations,
    derived: &BTreeMap<OpId, Ident>,
    f: &GeneratedFunction,
    n: usize,
) -> TokenStream {
    let count = Literal::usize_unsuffixed(n);
    let mut body = Body { graph, derived: Some(derived), bound: HashMap::default(), statements: Vec::new() };
    // Read the symbols the function uses into named locals.
    let mut used = BTreeSet::new();
    let mut seen = BTreeSet::new();
    let mut stack = f.outputs.clone();
    let mut reads_derived = false;
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        if graph.is_constant(id) {
            reads_derived |= !matches!(graph.op(id), Op::Number(_));
            continue;
        }
        if let Op::Symbol(s) = graph.op(id) {
            used.insert(*s);
        }
        stack.extend(graph.children(id));
    }
    let mut reads = [false; 4];
    for &s in &used {
        let symbol = equations.arena.symbol(s);
        let name = format_ident!("{}", symbol.name);
        let read = match &symbol.kind {
            SymbolKind::Input { name: field } => {
                reads[0] = true;
                let field = format_ident!("{}", field);
                quote! { inputs.#field }
            }
            SymbolKind::Position { coordinate } => {
                reads[1] = true;
                let i = Literal::usize_unsuffixed(*coordinate);
                quote! { q[#i] }
            }
            SymbolKind::Velocity { coordinate } => {
                reads[2] = true;
                let i = Literal::usize_unsuffixed(*coordinate);
                quote! { qd[#i] }
            }
            SymbolKind::Acceleration { coordinate } => {
                reads[3] = true;
                let i = Literal::usize_unsuffixed(*coordinate);
                quote! { qdd[#i] }
            }
            SymbolKind::Parameter { .. } => unreachable!("parameters are constant"),
            SymbolKind::Intermediate { .. } => unreachable!("intermediates are replaced by their definitions"),
        };
        body.statements.push(quote! { let #name = #read; });
        let op = graph_symbol(graph, s);
        body.bound.insert(op, quote! { #name });
    }
    let outputs = f.outputs.clone();
    body.bind_shared(&outputs);
    let argument = |name: &str, used: bool| if used { format_ident!("{}", name) } else { format_ident!("_{}", name) };
    let d = argument("d", reads_derived);
    let inputs = argument("inputs", reads[0]);
    let q = argument("q", reads[1]);
    let qd = argument("qd", reads[2]);
    let qdd = argument("qdd", reads[3]);
    let mut arguments = vec![quote! { #d: &DerivedParameters<S> }, quote! { #inputs: &Inputs<S> }, quote! { #q: &nalgebra::SVector<S, #count> }];
    if f.order >= Order::Velocities {
        arguments.push(quote! { #qd: &nalgebra::SVector<S, #count> });
    }
    if f.order >= Order::Accelerations {
        arguments.push(quote! { #qdd: &nalgebra::SVector<S, #count> });
    }
    let (result_type, result) = match f.shape {
        Shape::Scalar => {
            let value = body.expression(outputs[0], Precedence::Additive).0;
            (quote! { S }, value)
        }
        Shape::Vector => {
            let values: Vec<TokenStream> = outputs.iter().map(|&o| body.expression(o, Precedence::Additive).0).collect();
            (quote! { nalgebra::SVector<S, #count> }, quote! { nalgebra::SVector::<S, #count>::from([#(#values),*]) })
        }
        Shape::SymmetricMatrix => {
            let mut entries = HashMap::default();
            let mut k = 0;
            for j in 0..n {
                for i in j..n {
                    let value = body.expression(outputs[k], Precedence::Additive).0;
                    let name = format_ident!("m_{}_{}", j, i);
                    body.statements.push(quote! { let #name = #value; });
                    entries.insert((j, i), name);
                    k += 1;
                }
            }
            let columns: Vec<TokenStream> = (0..n)
                .map(|c| {
                    let column: Vec<&Ident> = (0..n).map(|r| &entries[&(r.min(c), r.max(c))]).collect();
                    quote! { [#(#column),*] }
                })
                .collect();
            (quote! { nalgebra::SMatrix<S, #count, #count> }, quote! { nalgebra::SMatrix::<S, #count, #count>::from([#(#columns),*]) })
        }
    };
    let name = format_ident!("{}", f.name);
    let doc = &f.doc;
    let statements = &body.statements;
    quote! {
        #[doc = #doc]
        #[inline]
        pub fn #name<S: RealField + Copy>(#(#arguments),*) -> #result_type {
            #(#statements)*
            #result
        }
    }
}

fn graph_symbol(graph: &Graph, symbol: crate::ir::expression::SymbolId) -> OpId {
    (0..graph.len()).map(OpId).find(|&id| graph.op(id) == &Op::Symbol(symbol)).expect("a used symbol has an op")
}

impl Body<'_> {
    fn is_leaf(&self, id: OpId) -> bool {
        matches!(self.graph.op(id), Op::Number(_) | Op::Symbol(_))
            || self.derived.is_some_and(|d| d.contains_key(&id))
    }

    /// Binds to a local every operation used more than once, every power base and every
    /// sine and cosine (paired through `sin_cos`), in dependency order.
    fn bind_shared(&mut self, outputs: &[OpId]) {
        let mut uses: BTreeMap<OpId, usize> = BTreeMap::new();
        let mut seen = BTreeSet::new();
        let mut stack = outputs.to_vec();
        let mut force = BTreeSet::new();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) || self.is_leaf(id) || self.bound.contains_key(&id) {
                continue;
            }
            for child in self.graph.children(id) {
                *uses.entry(child).or_insert(0) += 1;
                stack.push(child);
            }
            match self.graph.op(id) {
                Op::Power(base, 2 | 3) => {
                    force.insert(*base);
                }
                Op::Call(Function::Sin | Function::Cos, _) => {
                    force.insert(id);
                }
                _ => {}
            }
        }
        let mut partners: BTreeMap<OpId, OpId> = BTreeMap::new();
        let mut by_argument: BTreeMap<(OpId, bool), OpId> = BTreeMap::new();
        for &id in &seen {
            match self.graph.op(id) {
                Op::Call(Function::Sin, a) => {
                    by_argument.insert((*a, true), id);
                }
                Op::Call(Function::Cos, a) => {
                    by_argument.insert((*a, false), id);
                }
                _ => {}
            }
        }
        for (&(a, is_sin), &id) in &by_argument {
            if let Some(&other) = by_argument.get(&(a, !is_sin)) {
                partners.insert(id, other);
            }
        }
        let mut counter = self.bound.len();
        for &id in &seen {
            let shared = uses.get(&id).copied().unwrap_or(0) >= 2 || force.contains(&id);
            if !shared || self.is_leaf(id) || self.bound.contains_key(&id) {
                continue;
            }
            let argument_name = |this: &Self, a: OpId| match this.bound.get(&a) {
                Some(tokens) if matches!(this.graph.op(a), Op::Symbol(_)) => tokens.to_string(),
                _ => format!("t{counter}"),
            };
            match self.graph.op(id).clone() {
                Op::Call(function @ (Function::Sin | Function::Cos), a) if partners.contains_key(&id) => {
                    let partner = partners[&id];
                    let (sin_id, cos_id) = if function == Function::Sin { (id, partner) } else { (partner, id) };
                    let stem = argument_name(self, a);
                    let (s, c) = (format_ident!("sin_{}", stem), format_ident!("cos_{}", stem));
                    let argument = self.expression(a, Precedence::Atom).0;
                    self.statements.push(quote! { let (#s, #c) = #argument.sin_cos(); });
                    self.bound.insert(sin_id, quote! { #s });
                    self.bound.insert(cos_id, quote! { #c });
                }
                Op::Call(function @ (Function::Sin | Function::Cos), a) => {
                    let stem = argument_name(self, a);
                    let name = format_ident!("{}_{}", function.name(), stem);
                    let value = self.expression(id, Precedence::Additive).0;
                    self.statements.push(quote! { let #name = #value; });
                    self.bound.insert(id, quote! { #name });
                }
                _ => {
                    let name = format_ident!("t{}", counter);
                    let value = self.expression(id, Precedence::Additive).0;
                    self.statements.push(quote! { let #name = #value; });
                    self.bound.insert(id, quote! { #name });
                }
            }
            counter += 1;
        }
    }

    /// The tokens computing `id`, parenthesised when they bind looser than `context`.
    fn expression(&mut self, id: OpId, context: Precedence) -> (TokenStream, Precedence) {
        let (tokens, precedence) = self.unwrapped(id);
        if precedence < context {
            (quote! { (#tokens) }, Precedence::Atom)
        } else {
            (tokens, precedence)
        }
    }

    fn unwrapped(&mut self, id: OpId) -> (TokenStream, Precedence) {
        if let Some(tokens) = self.bound.get(&id) {
            return (tokens.clone(), Precedence::Atom);
        }
        if let Some(ident) = self.derived.and_then(|d| d.get(&id)) {
            return (quote! { d.#ident }, Precedence::Atom);
        }
        match self.graph.op(id).clone() {
            Op::Number(n) => (number(n.value()), Precedence::Atom),
            Op::Symbol(s) => {
                // Only parameters reach here: state symbols are bound to locals first.
                let symbol = self.graph_symbol_kind(s);
                (symbol, Precedence::Atom)
            }
            Op::Sum(terms) => {
                let mut out = TokenStream::new();
                for (k, (term, negative)) in terms.iter().enumerate() {
                    let (tokens, _) = self.expression(*term, Precedence::Multiplicative);
                    out.extend(match (k, negative) {
                        (0, false) => tokens,
                        (0, true) => {
                            let (tokens, _) = self.expression(*term, Precedence::Unary);
                            quote! { -#tokens }
                        }
                        (_, false) => quote! { + #tokens },
                        (_, true) => quote! { - #tokens },
                    });
                }
                (out, Precedence::Additive)
            }
            Op::Product(factors) => {
                let mut parts = factors.iter().map(|f| self.expression(*f, Precedence::Unary).0);
                let first = parts.next().expect("a product has factors");
                let product = parts.fold(first, |acc, part| quote! { #acc * #part });
                (product, Precedence::Multiplicative)
            }
            Op::Scale(n, a) => {
                let a = self.expression(a, Precedence::Unary).0;
                let n = number(n.value());
                (quote! { #n * #a }, Precedence::Multiplicative)
            }
            Op::Divide(a, b) => {
                let a = self.expression(a, Precedence::Multiplicative).0;
                let b = self.expression(b, Precedence::Unary).0;
                (quote! { #a / #b }, Precedence::Multiplicative)
            }
            Op::Power(a, e) => {
                let a = self.expression(a, Precedence::Atom).0;
                match e {
                    2 => (quote! { #a * #a }, Precedence::Multiplicative),
                    3 => (quote! { #a * #a * #a }, Precedence::Multiplicative),
                    _ => (quote! { #a.powi(#e) }, Precedence::Atom),
                }
            }
            Op::Call(function, a) => {
                let a = self.expression(a, Precedence::Atom).0;
                let method = Ident::new(function.name(), Span::call_site());
                (quote! { #a.#method() }, Precedence::Atom)
            }
            Op::Atan2(y, x) => {
                let y = self.expression(y, Precedence::Atom).0;
                let x = self.expression(x, Precedence::Additive).0;
                (quote! { #y.atan2(#x) }, Precedence::Atom)
            }
        }
    }

    fn graph_symbol_kind(&self, s: crate::ir::expression::SymbolId) -> TokenStream {
        let arena_symbol = self.graph_arena().symbol(s);
        match &arena_symbol.kind {
            SymbolKind::Parameter { name, component } => {
                let field = format_ident!("{}", name);
                let component = component.map(Literal::usize_unsuffixed);
                let base = if self.derived.is_some() { quote! { d.parameters.#field } } else { quote! { d.#field } };
                match component {
                    Some(k) => quote! { #base[#k] },
                    None => base,
                }
            }
            _ => {
                let name = format_ident!("{}", arena_symbol.name);
                quote! { #name }
            }
        }
    }

    fn graph_arena(&self) -> &crate::ir::expression::Arena {
        self.graph.arena()
    }
}

/// `nalgebra::convert::<f64, S>(value)`: an exact constant in the generic scalar.
fn number(value: f64) -> TokenStream {
    let literal = float_literal(value.abs());
    if value < 0.0 {
        quote! { nalgebra::convert::<f64, S>(-#literal) }
    } else {
        quote! { nalgebra::convert::<f64, S>(#literal) }
    }
}

fn float_literal(value: f64) -> TokenStream {
    let literal = Literal::f64_unsuffixed(value.abs());
    if value < 0.0 {
        quote! { -#literal }
    } else {
        quote! { #literal }
    }
}

/// A readable rendering of a graph operation (for documentation of derived parameters).
fn render_math(graph: &Graph, _equations: &Equations, id: OpId) -> String {
    graph.render(id, &HashMap::default())
}

/// `///text` → `/// text`: doc attributes written without their leading space.
fn with_spaced_docs(code: &str) -> String {
    let mut out = String::with_capacity(code.len() + 1024);
    for line in code.lines() {
        let trimmed = line.trim_start();
        let indent = &line[..line.len() - trimmed.len()];
        match trimmed.get(..3) {
            Some(prefix @ ("///" | "//!")) if trimmed.len() > 3 && !trimmed[3..].starts_with(' ') => {
                out.push_str(indent);
                out.push_str(prefix);
                out.push(' ');
                out.push_str(&trimmed[3..]);
            }
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    out
}
