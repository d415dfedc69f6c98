//! Expressions of a model file, parsed with `syn` into the arena.
//!
//! The accepted syntax is a subset of Rust expressions: number literals, names (parameters,
//! inputs, coordinates, definitions), components of vector parameters (`I_main[1]`), `+ - * /`,
//! unary minus, parentheses, and the methods `sin cos tan sqrt asin acos powi atan2`.
//! Rotations are products of elementary rotations `rx(angle)`, `ry(angle)`, `rz(angle)`.

use std::collections::HashMap;

use proc_macro2::Span;
use syn::spanned::Spanned as _;
use syn::{BinOp, Expr, Lit, UnOp};
use toml::Spanned;

use crate::error::{Blamed, Location, ModelError};
use crate::front::model::LoadedModel;
use crate::ir::expression::{AlgebraError, Arena, Function, Id, Node, SymbolKind};
use crate::ir::vector::{elementary_rotation, matrix_product, Rotation};

/// Names visible to a model's expressions.
pub struct Scope<'m> {
    model: &'m LoadedModel,
    scalars: HashMap<String, Id>,
    vectors: HashMap<String, [Id; 3]>,
    definitions: HashMap<String, Id>,
    resolving: Vec<String>,
    /// Definitions that depend on the state become intermediate symbols instead of being
    /// written out where they are used.
    keep_definitions: bool,
}

/// Where an expression comes from, for errors.
struct Source<'a> {
    text: &'a Spanned<String>,
    context: &'a str,
}

impl<'m> Scope<'m> {
    pub fn new(model: &'m LoadedModel) -> Scope<'m> {
        Scope {
            model,
            scalars: HashMap::new(),
            vectors: HashMap::new(),
            definitions: HashMap::new(),
            resolving: Vec::new(),
            keep_definitions: false,
        }
    }

    /// The same names, with every state-dependent definition kept as one intermediate symbol.
    pub fn keeping_definitions(&self) -> Scope<'m> {
        Scope {
            model: self.model,
            scalars: self.scalars.clone(),
            vectors: self.vectors.clone(),
            definitions: HashMap::new(),
            resolving: Vec::new(),
            keep_definitions: true,
        }
    }

    pub fn bind_scalar(&mut self, name: &str, id: Id) {
        self.scalars.insert(name.to_owned(), id);
    }

    pub fn bind_vector(&mut self, name: &str, ids: [Id; 3]) {
        self.vectors.insert(name.to_owned(), ids);
    }

    /// Parses `text` (found at `context` in the model) into the arena.
    pub fn expression(&mut self, arena: &mut Arena, text: &Spanned<String>, context: &str) -> Result<Id, ModelError> {
        let source = Source { text, context };
        let parsed = self.parse(&source)?;
        self.lower(arena, &source, &parsed)
    }

    /// Parses a product of elementary rotations into a rotation matrix.
    pub fn rotation(&mut self, arena: &mut Arena, text: &Spanned<String>, context: &str) -> Result<Rotation, ModelError> {
        let source = Source { text, context };
        let parsed = self.parse(&source)?;
        self.lower_rotation(arena, &source, &parsed)
    }

    fn parse(&self, source: &Source) -> Result<Expr, ModelError> {
        syn::parse_str::<Expr>(source.text.get_ref()).map_err(|e| {
            let mut error = self.error(source, e.span(), format!("syntax error: {e}"));
            if e.to_string().contains("end of input") {
                // Blame the end of the expression, where something is missing.
                let end = source.text.get_ref().chars().count();
                if let Some(blamed) = error.expression.as_mut() {
                    blamed.columns = end..end + 1;
                }
            }
            error
        })
    }

    fn error(&self, source: &Source, span: Span, message: impl Into<String>) -> ModelError {
        let text = source.text.get_ref();
        let (start, end) = (span.start(), span.end());
        // Columns of a single-line expression; a multi-line one is blamed from its start.
        let columns = if start.line == 1 && end.line == 1 {
            start.column..end.column.max(start.column + 1)
        } else {
            0..text.chars().count()
        };
        let byte_offset: usize = text.chars().take(columns.start).map(char::len_utf8).sum();
        // The span of a TOML string starts at its opening quote; the column inside it is exact
        // for a one-line string written without escapes, else the string's start is blamed.
        let span = source.text.span();
        let raw = self.model.source.get(span.clone()).unwrap_or_default();
        let verbatim = raw.len() == text.len() + 2 && raw.get(1..raw.len() - 1) == Some(text.as_str());
        let offset = if verbatim { span.start + 1 + byte_offset } else { span.start };
        ModelError {
            file: self.model.path.clone(),
            location: Some(Location::from_offset(&self.model.source, offset)),
            context: source.context.to_owned(),
            expression: Some(Blamed { text: text.clone(), columns }),
            message: message.into(),
        }
    }

    fn algebra(&self, source: &Source, span: Span, result: Result<Id, AlgebraError>) -> Result<Id, ModelError> {
        result.map_err(|e| self.error(source, span, e.to_string()))
    }

    fn lower(&mut self, arena: &mut Arena, source: &Source, expr: &Expr) -> Result<Id, ModelError> {
        let span = expr.span();
        match expr {
            Expr::Lit(lit) => {
                let value = match &lit.lit {
                    Lit::Float(f) => f.base10_parse::<f64>().map_err(|e| self.error(source, span, e.to_string()))?,
                    Lit::Int(i) => i.base10_parse::<f64>().map_err(|e| self.error(source, span, e.to_string()))?,
                    _ => return Err(self.error(source, span, "only number literals are allowed")),
                };
                if !value.is_finite() {
                    return Err(self.error(source, span, format!("non-finite literal `{}`", quote::quote!(#lit))));
                }
                self.algebra(source, span, arena.number(value))
            }
            Expr::Paren(inner) => self.lower(arena, source, &inner.expr),
            Expr::Group(inner) => self.lower(arena, source, &inner.expr),
            Expr::Path(path) => {
                let name = path
                    .path
                    .get_ident()
                    .ok_or_else(|| self.error(source, span, "expected a plain name"))?
                    .to_string();
                self.name(arena, source, span, &name)
            }
            Expr::Index(index) => {
                let Expr::Path(path) = &*index.expr else {
                    return Err(self.error(source, span, "only vector parameters can be indexed"));
                };
                let name = path.path.get_ident().map(|i| i.to_string()).unwrap_or_default();
                let Some(vector) = self.vectors.get(&name).copied() else {
                    return Err(self.error(source, index.expr.span(), format!("unknown vector parameter `{name}`")));
                };
                let component = match &*index.index {
                    Expr::Lit(syn::ExprLit { lit: Lit::Int(i), .. }) => i.base10_parse::<usize>().ok(),
                    _ => None,
                };
                match component {
                    Some(k) if k < 3 => Ok(vector[k]),
                    _ => Err(self.error(source, index.index.span(), "the index must be 0, 1 or 2")),
                }
            }
            Expr::Unary(unary) => match unary.op {
                UnOp::Neg(_) => {
                    let value = self.lower(arena, source, &unary.expr)?;
                    self.algebra(source, span, arena.neg(value))
                }
                _ => Err(self.error(source, span, "unsupported unary operator")),
            },
            Expr::Binary(binary) => {
                let left = self.lower(arena, source, &binary.left)?;
                let right = self.lower(arena, source, &binary.right)?;
                let result = match binary.op {
                    BinOp::Add(_) => arena.add(left, right),
                    BinOp::Sub(_) => arena.sub(left, right),
                    BinOp::Mul(_) => arena.mul(left, right),
                    BinOp::Div(_) => arena.div(left, right),
                    _ => return Err(self.error(source, span, "unsupported operator: use + - * /")),
                };
                self.algebra(source, span, result)
            }
            Expr::MethodCall(call) => {
                let receiver = self.lower(arena, source, &call.receiver)?;
                let method = call.method.to_string();
                let arguments: Vec<&Expr> = call.args.iter().collect();
                let function = match method.as_str() {
                    "sin" => Some(Function::Sin),
                    "cos" => Some(Function::Cos),
                    "tan" => Some(Function::Tan),
                    "sqrt" => Some(Function::Sqrt),
                    "asin" => Some(Function::Asin),
                    "acos" => Some(Function::Acos),
                    _ => None,
                };
                if let Some(function) = function {
                    if !arguments.is_empty() {
                        return Err(self.error(source, span, format!("`{method}` takes no argument")));
                    }
                    return self.algebra(source, span, arena.call(function, receiver));
                }
                match (method.as_str(), arguments.as_slice()) {
                    ("powi", [exponent]) => {
                        let n = integer_literal(exponent)
                            .ok_or_else(|| self.error(source, exponent.span(), "`powi` takes an integer literal"))?;
                        self.algebra(source, span, arena.powi(receiver, n))
                    }
                    ("atan2", [x]) => {
                        let x = self.lower(arena, source, x)?;
                        self.algebra(source, span, arena.atan2(receiver, x))
                    }
                    _ => Err(self.error(
                        source,
                        call.method.span(),
                        format!("unknown method `{method}`: use sin cos tan sqrt asin acos powi(n) atan2(x)"),
                    )),
                }
            }
            _ => Err(self.error(source, span, "unsupported expression")),
        }
    }

    fn name(&mut self, arena: &mut Arena, source: &Source, span: Span, name: &str) -> Result<Id, ModelError> {
        if let Some(&id) = self.scalars.get(name).or_else(|| self.definitions.get(name)) {
            return Ok(id);
        }
        if self.vectors.contains_key(name) {
            return Err(self.error(source, span, format!("`{name}` is a vector parameter: use `{name}[0]`, `{name}[1]` or `{name}[2]`")));
        }
        let model = self.model;
        let Some(definition) = model.file.definitions.get(name) else {
            return Err(self.error(source, span, format!("unknown symbol `{name}`")));
        };
        if self.resolving.iter().any(|n| n == name) {
            let cycle = self.resolving.join(" → ");
            return Err(self.error(source, span, format!("definition `{name}` depends on itself ({cycle} → {name})")));
        }
        self.resolving.push(name.to_owned());
        let context = format!("definition `{name}`");
        let result = self.expression(arena, definition, &context);
        self.resolving.pop();
        let mut id = result?;
        let state_dependent =
            arena.dependencies(id).iter().any(|s| !matches!(arena.symbol(s).kind, SymbolKind::Parameter { .. }));
        if self.keep_definitions && state_dependent && !matches!(arena.node(id), Node::Symbol(_)) {
            id = self.algebra(source, span, arena.define(name, false, id).map(|(_, node)| node))?;
        }
        self.definitions.insert(name.to_owned(), id);
        Ok(id)
    }

    fn lower_rotation(&mut self, arena: &mut Arena, source: &Source, expr: &Expr) -> Result<Rotation, ModelError> {
        let span = expr.span();
        match expr {
            Expr::Paren(inner) => self.lower_rotation(arena, source, &inner.expr),
            Expr::Binary(binary) if matches!(binary.op, BinOp::Mul(_)) => {
                let left = self.lower_rotation(arena, source, &binary.left)?;
                let right = self.lower_rotation(arena, source, &binary.right)?;
                matrix_product(arena, &left, &right).map_err(|e| self.error(source, span, e.to_string()))
            }
            Expr::Call(call) => {
                let axis = match &*call.func {
                    Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()).unwrap_or_default(),
                    _ => String::new(),
                };
                let [angle] = call.args.iter().collect::<Vec<_>>()[..] else {
                    return Err(self.error(source, span, "an elementary rotation takes one angle"));
                };
                let angle = self.lower(arena, source, angle)?;
                let axis = match axis.as_str() {
                    "rx" => 0,
                    "ry" => 1,
                    "rz" => 2,
                    _ => return Err(self.error(source, call.func.span(), format!("unknown rotation `{axis}`: use rx, ry or rz"))),
                };
                elementary_rotation(arena, axis, angle).map_err(|e| self.error(source, span, e.to_string()))
            }
            _ => Err(self.error(source, span, "a rotation is a product of rx(angle), ry(angle), rz(angle)")),
        }
    }
}

fn integer_literal(expr: &Expr) -> Option<i32> {
    match expr {
        Expr::Lit(syn::ExprLit { lit: Lit::Int(i), .. }) => i.base10_parse().ok(),
        Expr::Unary(syn::ExprUnary { op: UnOp::Neg(_), expr, .. }) => integer_literal(expr).map(|n| -n),
        _ => None,
    }
}
