//! Rust emission: a [`Plan`] written out as straight-line generic Rust through `quote!`,
//! checked by `syn` and formatted by `prettyplease`. The functions are generic over
//! `S: SimdRealField`: a plain scalar (f64, f32, a dual number) evaluates one state, a SIMD type
//! (nalgebra's `simba::simd::WideF64x4`) one state per lane. One function writes each item: the
//! coordinate indices, `Parameters`, `Inputs`, `DerivedParameters`, and each generated function.

use std::collections::BTreeMap;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use rustc_hash::FxHashMap as HashMap;

use crate::back::graph::{Graph, Op, OpId};
use crate::back::listing::{Listing, Statement};
use crate::back::plan::{FunctionPlan, Order, Plan, Shape};
use crate::ir::expression::SymbolKind;
use crate::mechanics::{DefaultValue, Equations};

/// The emitted code does not parse: a bug of the emitter, never of a model.
#[derive(Debug, thiserror::Error)]
#[error("the emitted code does not parse: {0}")]
pub struct EmitError(#[from] syn::Error);

/// The module's source text: `header`, then the formatted items.
pub fn module(plan: &Plan, header: &str) -> Result<String, EmitError> {
    let equations = plan.equations;
    let module_doc = &equations.description;
    let coordinates = coordinate_items(equations);
    let parameters = parameters_item(equations);
    let inputs = inputs_item(equations);
    let derived = derived_parameters_item(plan);
    let functions: Vec<TokenStream> = plan.functions.iter().map(|f| function_item(plan, f)).collect();
    let tokens = quote! {
        #![doc = #module_doc]
        #![allow(non_snake_case, clippy::all, clippy::pedantic, unused_parens)]

        #[allow(unused_imports)]
        use nalgebra::{SimdComplexField, SimdRealField};

        #coordinates
        #parameters
        #inputs
        #derived
        #(#functions)*
    };
    if std::env::var_os("GANGWAY_CODEGEN_DUMP").is_some() {
        eprintln!("{tokens}");
    }
    let file: syn::File = syn::parse2(tokens)?;
    Ok(format!("{header}\n{}", with_spaced_docs(&prettyplease::unparse(&file))))
}

/// `COORDINATE_COUNT`, `COORDINATES` and one index constant per coordinate.
fn coordinate_items(equations: &Equations) -> TokenStream {
    let count = Literal::usize_unsuffixed(equations.coordinates.len());
    let names: Vec<&str> = equations.coordinates.iter().map(|c| c.name.as_str()).collect();
    let indices = equations.coordinates.iter().enumerate().map(|(k, c)| {
        let ident = format_ident!("{}", c.name.to_uppercase());
        let extra = if c.instantaneous { " Its position is zero at the instant of evaluation." } else { "" };
        let doc = format!("Index of `{}` ({}, {}): {}.{extra}", c.name, c.actuation.name(), c.unit, c.description);
        let k = Literal::usize_unsuffixed(k);
        quote! { #[doc = #doc] pub const #ident: usize = #k; }
    });
    let count_doc = format!("Number of coordinates ({count}).");
    quote! {
        #[doc = #count_doc]
        pub const COORDINATE_COUNT: usize = #count;

        /// Names of the coordinates, in the order of every vector and matrix index.
        pub const COORDINATES: [&str; #count] = [#(#names),*];

        #(#indices)*
    }
}

/// `Parameters<S>` with its defaults and its map to another scalar type.
fn parameters_item(equations: &Equations) -> TokenStream {
    let mut fields = Vec::new();
    let mut defaults = Vec::new();
    let mut maps = Vec::new();
    for p in &equations.parameters {
        let ident = format_ident!("{}", p.name);
        let doc = format!("{} ({}).", p.description, p.unit);
        match &p.default {
            DefaultValue::Scalar(x) => {
                let v = float_literal(*x);
                fields.push(quote! { #[doc = #doc] pub #ident: S, });
                defaults.push(quote! { #ident: #v, });
                maps.push(quote! { #ident: f(self.#ident), });
            }
            DefaultValue::Vector(v) => {
                let [a, b, c] = v.map(float_literal);
                fields.push(quote! { #[doc = #doc] pub #ident: [S; 3], });
                defaults.push(quote! { #ident: [#a, #b, #c], });
                maps.push(quote! { #ident: self.#ident.map(&mut f), });
            }
        }
    }
    quote! {
        /// The model's parameters: every one is a runtime value, none is built into the equations.
        #[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct Parameters<S> {
            #(#fields)*
        }

        impl Default for Parameters<f64> {
            /// The values of the model file.
            fn default() -> Self {
                Parameters { #(#defaults)* }
            }
        }

        impl<S: Copy> Parameters<S> {
            /// The same parameters in another scalar type (for example a dual number).
            pub fn map<T>(&self, mut f: impl FnMut(S) -> T) -> Parameters<T> {
                Parameters { #(#maps)* }
            }
        }
    }
}

/// `Inputs<S>`: values given per evaluation and constant in time.
fn inputs_item(equations: &Equations) -> TokenStream {
    let fields = equations.inputs.iter().map(|i| {
        let ident = format_ident!("{}", i.name);
        let doc = format!("{} ({}).", i.description, i.unit);
        quote! { #[doc = #doc] pub #ident: S, }
    });
    let maps = equations.inputs.iter().map(|i| {
        let ident = format_ident!("{}", i.name);
        quote! { #ident: f(self.#ident), }
    });
    let (marker_field, marker_init) = if equations.inputs.is_empty() {
        (quote! { #[doc(hidden)] pub _scalar: core::marker::PhantomData<S>, }, quote! { _scalar: core::marker::PhantomData, })
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    quote! {
        /// Values given per evaluation and constant in time.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Inputs<S> {
            #(#fields)*
            #marker_field
        }

        impl<S: Copy> Inputs<S> {
            /// The same inputs in another scalar type.
            #[allow(unused_mut, unused_variables)]
            pub fn map<T>(&self, mut f: impl FnMut(S) -> T) -> Inputs<T> {
                Inputs { #(#maps)* #marker_init }
            }
        }
    }
}

/// `DerivedParameters<S>`: the parameter-only operations, computed once per parameter set.
fn derived_parameters_item(plan: &Plan) -> TokenStream {
    let derived = &plan.derived;
    let writer = Writer { graph: &plan.graph, listing: &derived.listing, hoisted: None, sin_cos_argument: false };
    let fields = derived.fields.iter().map(|(id, name)| {
        let ident = format_ident!("{}", name);
        let doc = format!("`{}`", plan.graph.render(*id, &HashMap::default()));
        quote! { #[doc = #doc] pub #ident: S, }
    });
    let statements = writer.statements();
    let inits = derived.fields.iter().map(|(id, name)| {
        let ident = format_ident!("{}", name);
        let value = writer.expression(*id, Precedence::Additive).0;
        quote! { #ident: #value, }
    });
    let maps = derived.fields.iter().map(|(_, name)| {
        let ident = format_ident!("{}", name);
        quote! { #ident: f(self.#ident), }
    });
    quote! {
        /// The parameters with their parameter-only sub-expressions computed once.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct DerivedParameters<S> {
            pub parameters: Parameters<S>,
            #(#fields)*
        }

        impl<S: SimdRealField + Copy> DerivedParameters<S> {
            /// Computes the parameter-only sub-expressions of every function of the model.
            pub fn new(parameters: &Parameters<S>) -> Self {
                let d = parameters;
                #(#statements)*
                DerivedParameters { parameters: *parameters, #(#inits)* }
            }
        }

        impl<S: Copy> DerivedParameters<S> {
            /// The same derived parameters in another scalar type: computed once in `f64` and
            /// broadcast to every lane of a SIMD type, they are the scalar ones to the bit.
            pub fn map<T>(&self, mut f: impl FnMut(S) -> T) -> DerivedParameters<T> {
                DerivedParameters { parameters: self.parameters.map(&mut f), #(#maps)* }
            }
        }
    }
}

/// One generated function: its state reads, constants, bound values and result. A function
/// that takes sines and cosines is emitted twice: `NAME_with_sin_cos`, which forms each pair by
/// the `sin_cos` it is given (a SIMD caller's lane-by-lane scalar one, say, so that every lane is
/// the scalar call to the bit), and `NAME`, which passes the scalar type's own `simd_sin_cos`.
fn function_item(plan: &Plan, function: &FunctionPlan) -> TokenStream {
    let count = Literal::usize_unsuffixed(plan.equations.coordinates.len());
    let takes_sin_cos = function.listing.statements.iter().any(|s| matches!(s, Statement::SinCos { .. }));
    let writer =
        Writer { graph: &plan.graph, listing: &function.listing, hoisted: Some(&plan.derived.by_operation), sin_cos_argument: takes_sin_cos };
    let (reads, read) = state_reads(plan, &function.listing);
    let statements = writer.statements();
    let (result_type, result) = result(&writer, function, plan.equations.coordinates.len());
    let argument = |name: &str, used: bool| if used { format_ident!("{}", name) } else { format_ident!("_{}", name) };
    let d = argument("d", function.reads_parameters);
    let inputs = argument("inputs", read.inputs);
    let q = argument("q", read.positions);
    let qd = argument("qd", read.velocities);
    let qdd = argument("qdd", read.accelerations);
    let mut arguments = vec![quote! { #d: &DerivedParameters<S> }, quote! { #inputs: &Inputs<S> }, quote! { #q: &nalgebra::SVector<S, #count> }];
    let mut passed = vec![quote! { #d }, quote! { #inputs }, quote! { #q }];
    if function.order >= Order::Velocities {
        arguments.push(quote! { #qd: &nalgebra::SVector<S, #count> });
        passed.push(quote! { #qd });
    }
    if function.order >= Order::Accelerations {
        arguments.push(quote! { #qdd: &nalgebra::SVector<S, #count> });
        passed.push(quote! { #qdd });
    }
    let name = format_ident!("{}", function.name);
    let doc = function.doc;
    if !takes_sin_cos {
        return quote! {
            #[doc = #doc]
            #[inline]
            pub fn #name<S: SimdRealField + Copy>(#(#arguments),*) -> #result_type {
                #(#reads)*
                #(#statements)*
                #result
            }
        };
    }
    let with = format_ident!("{}_with_sin_cos", function.name);
    let with_doc = format!(
        "[`{}`] with every sine and cosine formed by `sin_cos` (argument in rad; it returns the sine, then the cosine): \
         the same operations in the same order otherwise.",
        function.name
    );
    quote! {
        #[doc = #doc]
        #[inline]
        pub fn #name<S: SimdRealField + Copy>(#(#arguments),*) -> #result_type {
            #with(#(#passed,)* <S as SimdComplexField>::simd_sin_cos)
        }

        #[doc = #with_doc]
        #[inline]
        pub fn #with<S: SimdRealField + Copy>(#(#arguments,)* sin_cos: impl Fn(S) -> (S, S)) -> #result_type {
            #(#reads)*
            #(#statements)*
            #result
        }
    }
}

/// Which state arguments a function body reads.
#[derive(Default)]
struct StateRead {
    inputs: bool,
    positions: bool,
    velocities: bool,
    accelerations: bool,
}

/// `let gamma = q[0];` for every state symbol the listing reads.
fn state_reads(plan: &Plan, listing: &Listing) -> (Vec<TokenStream>, StateRead) {
    let mut read = StateRead::default();
    let mut statements = Vec::new();
    for (symbol, name) in &listing.reads {
        let name = format_ident!("{}", name);
        let index = |i: &usize| Literal::usize_unsuffixed(*i);
        let value = match &plan.graph.arena().symbol(*symbol).kind {
            SymbolKind::Input { name: field } => {
                read.inputs = true;
                let field = format_ident!("{}", field);
                quote! { inputs.#field }
            }
            SymbolKind::Position { coordinate } => {
                read.positions = true;
                let i = index(coordinate);
                quote! { q[#i] }
            }
            SymbolKind::Velocity { coordinate } => {
                read.velocities = true;
                let i = index(coordinate);
                quote! { qd[#i] }
            }
            SymbolKind::Acceleration { coordinate } => {
                read.accelerations = true;
                let i = index(coordinate);
                quote! { qdd[#i] }
            }
            SymbolKind::Parameter { .. } | SymbolKind::Intermediate { .. } => {
                unreachable!("parameters are given and intermediates are their values")
            }
        };
        statements.push(quote! { let #name = #value; });
    }
    (statements, read)
}

/// The function's return type and its result.
fn result(writer: &Writer, function: &FunctionPlan, n: usize) -> (TokenStream, TokenStream) {
    let listing = writer.listing;
    let count = Literal::usize_unsuffixed(n);
    match function.shape {
        Shape::Scalar => (quote! { S }, writer.expression(listing.results[0], Precedence::Additive).0),
        Shape::Vector => {
            let values = listing.results.iter().map(|&o| writer.expression(o, Precedence::Additive).0);
            (quote! { nalgebra::SVector<S, #count> }, quote! { nalgebra::SVector::<S, #count>::from([#(#values),*]) })
        }
        Shape::SymmetricMatrix => {
            // Each entry of the upper triangle is bound once (the plan names it); the lower
            // triangle reads the same locals.
            let mut entries: BTreeMap<(usize, usize), Ident> = BTreeMap::new();
            let upper = (0..n).flat_map(|j| (j..n).map(move |i| (j, i)));
            for (k, (j, i)) in upper.enumerate() {
                entries.insert((j, i), format_ident!("{}", listing.result_names[k]));
            }
            let columns = (0..n).map(|c| {
                let column = (0..n).map(|r| &entries[&(r.min(c), r.max(c))]);
                quote! { [#(#column),*] }
            });
            let matrix = quote! { nalgebra::SMatrix::<S, #count, #count>::from([#(#columns),*]) };
            (quote! { nalgebra::SMatrix<S, #count, #count> }, matrix)
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Precedence {
    Additive,
    Multiplicative,
    Unary,
    Atom,
}

/// Writes the operations of one listing as Rust expressions.
struct Writer<'w> {
    graph: &'w Graph<'w>,
    listing: &'w Listing,
    /// The derived parameters' fields (`None` inside their constructor, where parameters are
    /// read from `d` directly).
    hoisted: Option<&'w BTreeMap<OpId, String>>,
    /// Whether sines and cosines come from the function's `sin_cos` argument (else from the
    /// scalar type's `simd_sin_cos`).
    sin_cos_argument: bool,
}

impl Writer<'_> {
    /// The constants, then every bound value, as `let` statements.
    fn statements(&self) -> Vec<TokenStream> {
        let mut out = Vec::new();
        for (number, name) in &self.listing.constants {
            let name = format_ident!("{}", name);
            let value = float_literal(number.value());
            out.push(quote! { let #name: S = nalgebra::convert::<f64, S>(#value); });
        }
        for statement in &self.listing.statements {
            out.push(match statement {
                Statement::Value { name, op } => {
                    // The value's own operation, or the other local it is bound to already (a
                    // result bound under its label that is a state read, say).
                    let value = match self.listing.names.get(op) {
                        Some(other) if other != name => self.expression(*op, Precedence::Additive).0,
                        _ => self.unwrapped(*op).0,
                    };
                    let name = format_ident!("{}", name);
                    quote! { let #name = #value; }
                }
                Statement::SinCos { argument, sine, cosine } => {
                    let (s, c) = (format_ident!("{}", sine.1), format_ident!("{}", cosine.1));
                    let argument = self.expression(*argument, Precedence::Atom).0;
                    if self.sin_cos_argument {
                        quote! { let (#s, #c) = sin_cos(#argument); }
                    } else {
                        quote! { let (#s, #c) = #argument.simd_sin_cos(); }
                    }
                }
            });
        }
        out
    }

    /// The tokens computing `id`, parenthesised when they bind looser than `context`.
    fn expression(&self, id: OpId, context: Precedence) -> (TokenStream, Precedence) {
        if let Some(name) = self.listing.names.get(&id) {
            let name = format_ident!("{}", name);
            return (quote! { #name }, Precedence::Atom);
        }
        let (tokens, precedence) = self.unwrapped(id);
        if precedence < context {
            (quote! { (#tokens) }, Precedence::Atom)
        } else {
            (tokens, precedence)
        }
    }

    /// The tokens of `id`'s own operation over its children.
    fn unwrapped(&self, id: OpId) -> (TokenStream, Precedence) {
        if let Some(field) = self.hoisted.and_then(|h| h.get(&id)) {
            let field = format_ident!("{}", field);
            return (quote! { d.#field }, Precedence::Atom);
        }
        match self.graph.op(id) {
            Op::Number(n) => (self.constant(n.value()), Precedence::Atom),
            Op::Symbol(s) => (self.parameter(*s), Precedence::Atom),
            Op::Sum(terms) => {
                let mut out = TokenStream::new();
                for (k, (term, negative)) in terms.iter().enumerate() {
                    out.extend(match (k, negative) {
                        (0, false) => self.expression(*term, Precedence::Multiplicative).0,
                        (0, true) => {
                            let tokens = self.expression(*term, Precedence::Unary).0;
                            quote! { -#tokens }
                        }
                        (_, false) => {
                            let tokens = self.expression(*term, Precedence::Multiplicative).0;
                            quote! { + #tokens }
                        }
                        (_, true) => {
                            let tokens = self.expression(*term, Precedence::Multiplicative).0;
                            quote! { - #tokens }
                        }
                    });
                }
                (out, Precedence::Additive)
            }
            Op::Product(factors) => {
                let mut parts = factors.iter().map(|f| self.expression(*f, Precedence::Unary).0);
                let first = parts.next().expect("a product has factors");
                (parts.fold(first, |acc, part| quote! { #acc * #part }), Precedence::Multiplicative)
            }
            Op::Scale(n, a) => {
                let a = self.expression(*a, Precedence::Unary).0;
                let n = self.constant(n.value());
                (quote! { #n * #a }, Precedence::Multiplicative)
            }
            Op::Divide(a, b) => {
                let a = self.expression(*a, Precedence::Multiplicative).0;
                let b = self.expression(*b, Precedence::Unary).0;
                (quote! { #a / #b }, Precedence::Multiplicative)
            }
            Op::Power(a, e) => {
                let a = self.expression(*a, Precedence::Atom).0;
                match e {
                    2 => (quote! { #a * #a }, Precedence::Multiplicative),
                    3 => (quote! { #a * #a * #a }, Precedence::Multiplicative),
                    _ => (quote! { #a.simd_powi(#e) }, Precedence::Atom),
                }
            }
            Op::Call(function, a) => {
                let a = self.expression(*a, Precedence::Atom).0;
                // The SIMD form of the function: the scalar one for a scalar type, lane by lane
                // (vectorised where the type can) for a SIMD type.
                let method = Ident::new(&format!("simd_{}", function.name()), Span::call_site());
                (quote! { #a.#method() }, Precedence::Atom)
            }
            Op::Atan2(y, x) => {
                let y = self.expression(*y, Precedence::Atom).0;
                let x = self.expression(*x, Precedence::Additive).0;
                (quote! { #y.simd_atan2(#x) }, Precedence::Atom)
            }
        }
    }

    /// The local holding the constant `value`.
    fn constant(&self, value: f64) -> TokenStream {
        let name = &self.listing.constant_names[&value.to_bits()];
        let name = format_ident!("{}", name);
        quote! { #name }
    }

    /// A parameter: `d.parameters.x` in a function, `d.x` in the derived parameters' constructor.
    fn parameter(&self, symbol: crate::ir::expression::SymbolId) -> TokenStream {
        let SymbolKind::Parameter { name, component } = &self.graph.arena().symbol(symbol).kind else {
            unreachable!("state symbols are read into locals first")
        };
        let field = format_ident!("{}", name);
        let base = if self.hoisted.is_some() { quote! { d.parameters.#field } } else { quote! { d.#field } };
        match component.map(Literal::usize_unsuffixed) {
            Some(k) => quote! { #base[#k] },
            None => base,
        }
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
