//! The hash-consed expression arena and its canonical simplification.
//!
//! Every expression lives in one flat [`Arena`]; a node's children always have smaller ids than
//! the node itself (checked by `debug_assert!`), and identical nodes are stored once, so equality
//! of ids is equality of canonical expressions.
//!
//! The canonical form is an expanded polynomial over *atoms* (symbols, function calls and
//! reciprocal powers of sums):
//! - a [`Node::Sum`] is a constant plus coefficient·term pairs, sorted by term id, with like terms
//!   collected and zero coefficients dropped;
//! - a [`Node::Product`] is atom^exponent pairs, sorted by atom id, with like powers collected;
//!   it carries no numeric coefficient (that lives in the enclosing sum);
//! - products of sums are distributed, positive powers of sums expanded, constants folded;
//! - `sin(x)^2` is rewritten as `1 - cos(x)^2`, so every polynomial identity in the sine and cosine
//!   of one argument (sin² + cos² = 1 among them) reduces to zero;
//! - `sqrt(u)^2` becomes `u`, odd functions pull a leading minus sign out of their argument and
//!   even ones drop it.
//!
//! Symbols marked *instantaneous* (the local base coordinates of a moving base, evaluated at zero)
//! are truncated to second order: a product of three of them vanishes, `sin δ → δ`,
//! `cos δ → 1 − δ²/2`. Lagrange's equations at δ = 0 need the kinetic energy to first order in
//! δ, and a velocity is the time derivative of a position, which turns the position's δ² terms
//! into δ·δ̇ terms of first order: positions are therefore kept to second order.

use std::collections::BTreeMap;

use rustc_hash::FxHashMap as HashMap;
use std::fmt;
use std::num::NonZeroU32;

/// Handle of a node in an [`Arena`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Id(NonZeroU32);

impl Id {
    fn from_index(index: usize) -> Id {
        let raw = u32::try_from(index + 1).expect("expression arena overflow");
        Id(NonZeroU32::new(raw).expect("index + 1 is never zero"))
    }

    /// Position of the node in the arena.
    pub fn index(self) -> usize {
        self.0.get() as usize - 1
    }
}

/// Index of a symbol in the arena's symbol table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SymbolId(pub u32);

/// A finite number, compared and hashed by its bits (with −0 stored as +0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Number(f64);

impl Number {
    /// Wraps a finite value; `None` for NaN or infinity.
    pub fn new(value: f64) -> Option<Number> {
        value.is_finite().then_some(Number(if value == 0.0 { 0.0 } else { value }))
    }

    pub fn value(self) -> f64 {
        self.0
    }
}

impl Eq for Number {}

impl std::hash::Hash for Number {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.0.to_bits().hash(state);
    }
}

/// The elementary functions of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Function {
    Sin,
    Cos,
    Tan,
    Sqrt,
    Asin,
    Acos,
}

impl Function {
    pub fn name(self) -> &'static str {
        match self {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Tan => "tan",
            Function::Sqrt => "sqrt",
            Function::Asin => "asin",
            Function::Acos => "acos",
        }
    }

    /// The function's value at `x`.
    pub fn evaluate(self, x: f64) -> f64 {
        match self {
            Function::Sin => x.sin(),
            Function::Cos => x.cos(),
            Function::Tan => x.tan(),
            Function::Sqrt => x.sqrt(),
            Function::Asin => x.asin(),
            Function::Acos => x.acos(),
        }
    }
}

/// One canonical expression node.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    Number(Number),
    Symbol(SymbolId),
    /// `constant + Σ coefficient·term`; terms are atoms or products, never numbers or sums.
    Sum { constant: Number, terms: Box<[(Id, Number)]> },
    /// `Π atom^exponent`; atoms are symbols, calls, `atan2`, or sums under a negative exponent.
    Product(Box<[(Id, i32)]>),
    Call(Function, Id),
    /// `atan2(y, x)`, the angle of the point (x, y).
    Atan2(Id, Id),
}

/// What a symbol stands for; the emitter turns each kind into an argument of the generated code.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum SymbolKind {
    /// A model parameter (a scalar, or one component of a vector parameter).
    Parameter { name: String, component: Option<usize> },
    /// A value given per evaluation and constant in time (a mass, gravity expressed in the base).
    Input { name: String },
    /// Position of coordinate `coordinate`.
    Position { coordinate: usize },
    /// First time derivative of coordinate `coordinate`.
    Velocity { coordinate: usize },
    /// Second time derivative of coordinate `coordinate`.
    Acceleration { coordinate: usize },
    /// A named sub-expression kept as one atom so that the expressions using it stay small (a
    /// model definition, its time derivatives, a body's acceleration); its value is
    /// [`Arena::definition`]. `rate` marks one that depends on rates or accelerations.
    Intermediate { rate: bool },
}

/// A named symbol.
#[derive(Clone, Debug)]
pub struct Symbol {
    pub name: String,
    pub kind: SymbolKind,
    /// Truncated to second order (a local base coordinate evaluated at zero).
    pub instantaneous: bool,
}

/// Errors of the algebra itself (division by zero, a function outside its domain...).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum AlgebraError {
    #[error("division by zero")]
    DivisionByZero,
    #[error("the constant result of `{0}` is not finite")]
    NonFinite(String),
    #[error("the instantaneous coordinate `{0}` appears inside `{1}`, which the second-order truncation does not support")]
    InstantaneousInFunction(String, &'static str),
    #[error("more than {MAX_SYMBOLS} symbols in one model")]
    TooManySymbols,
}

pub type Result<T> = std::result::Result<T, AlgebraError>;

/// Most symbols an arena holds (the width of the dependency bit sets).
pub const MAX_SYMBOLS: usize = 512;

/// The set of symbols an expression depends on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct SymbolSet([u64; MAX_SYMBOLS / 64]);

impl SymbolSet {
    pub fn insert(&mut self, symbol: SymbolId) {
        let i = symbol.0 as usize;
        self.0[i / 64] |= 1 << (i % 64);
    }

    pub fn contains(&self, symbol: SymbolId) -> bool {
        let i = symbol.0 as usize;
        self.0[i / 64] & (1 << (i % 64)) != 0
    }

    pub fn union(mut self, other: &SymbolSet) -> SymbolSet {
        for (a, b) in self.0.iter_mut().zip(other.0.iter()) {
            *a |= b;
        }
        self
    }

    pub fn intersects(&self, other: &SymbolSet) -> bool {
        self.0.iter().zip(other.0.iter()).any(|(a, b)| a & b != 0)
    }

    pub fn is_empty(&self) -> bool {
        self.0.iter().all(|word| *word == 0)
    }

    pub fn iter(&self) -> impl Iterator<Item = SymbolId> + '_ {
        (0..MAX_SYMBOLS).filter(|i| self.0[i / 64] & (1 << (i % 64)) != 0).map(|i| SymbolId(i as u32))
    }
}

/// The expression arena: nodes, their dependency sets, and the symbol table.
pub struct Arena {
    nodes: Vec<Node>,
    dependencies: Vec<SymbolSet>,
    index: HashMap<Node, Id>,
    symbols: Vec<Symbol>,
    instantaneous: SymbolSet,
    derivatives: HashMap<(Id, SymbolId), Id>,
    definitions: HashMap<SymbolId, Id>,
    /// The intermediate node standing for an expression, so that one value has one symbol.
    defined: HashMap<Id, Id>,
    /// The value of `sin θ` or `cos θ` for an intermediate angle θ defined by `atan2`: a ratio
    /// of its components, with no trigonometry.
    trigonometry: HashMap<(Function, SymbolId), Id>,
}

impl Default for Arena {
    fn default() -> Self {
        Arena::new()
    }
}

impl Arena {
    pub fn new() -> Arena {
        Arena {
            nodes: Vec::new(),
            dependencies: Vec::new(),
            index: HashMap::default(),
            symbols: Vec::new(),
            instantaneous: SymbolSet::default(),
            derivatives: HashMap::default(),
            definitions: HashMap::default(),
            defined: HashMap::default(),
            trigonometry: HashMap::default(),
        }
    }

    /// The numeric value of `expression` with every symbol replaced by `value(symbol)`
    /// (intermediate symbols included: expand them first to evaluate through them).
    pub fn evaluate(&self, expression: Id, value: &dyn Fn(SymbolId) -> f64) -> f64 {
        let mut memo: HashMap<Id, f64> = HashMap::default();
        self.evaluate_memo(expression, value, &mut memo)
    }

    fn evaluate_memo(&self, id: Id, value: &dyn Fn(SymbolId) -> f64, memo: &mut HashMap<Id, f64>) -> f64 {
        if let Some(&v) = memo.get(&id) {
            return v;
        }
        let result = match self.node(id) {
            Node::Number(n) => n.value(),
            Node::Symbol(s) => value(*s),
            Node::Sum { constant, terms } => {
                terms.iter().fold(constant.value(), |sum, (t, c)| sum + c.value() * self.evaluate_memo(*t, value, memo))
            }
            Node::Product(factors) => {
                factors.iter().fold(1.0, |product, (a, e)| product * self.evaluate_memo(*a, value, memo).powi(*e))
            }
            Node::Call(function, u) => function.evaluate(self.evaluate_memo(*u, value, memo)),
            Node::Atan2(y, x) => self.evaluate_memo(*y, value, memo).atan2(self.evaluate_memo(*x, value, memo)),
        };
        memo.insert(id, result);
        result
    }

    /// The value of `function(θ)` for an intermediate angle θ defined by `atan2`.
    pub fn trigonometry_of(&self, function: Function, angle: SymbolId) -> Option<Id> {
        self.trigonometry.get(&(function, angle)).copied()
    }

    /// A new intermediate symbol standing for `expression`, and its node.
    pub fn define(&mut self, name: &str, rate: bool, expression: Id) -> Result<(SymbolId, Id)> {
        let (symbol, node) = self.add_symbol(name, SymbolKind::Intermediate { rate }, false)?;
        self.definitions.insert(symbol, expression);
        self.defined.entry(expression).or_insert(node);
        Ok((symbol, node))
    }

    /// The node of an intermediate already standing for `expression`.
    pub fn intermediate_for(&self, expression: Id) -> Option<Id> {
        self.defined.get(&expression).copied()
    }

    /// The expression an intermediate symbol stands for.
    pub fn definition(&self, symbol: SymbolId) -> Option<Id> {
        self.definitions.get(&symbol).copied()
    }

    /// `expression` with every intermediate symbol replaced by its definition, recursively: the
    /// fully expanded canonical form.
    pub fn expand(&mut self, expression: Id) -> Result<Id> {
        let mut current = expression;
        loop {
            let replacements: BTreeMap<SymbolId, Id> = self
                .dependencies(current)
                .iter()
                .filter_map(|s| self.definition(s).map(|d| (s, d)))
                .collect();
            if replacements.is_empty() {
                return Ok(current);
            }
            current = self.substitute(current, &replacements)?;
        }
    }

    pub fn node(&self, id: Id) -> &Node {
        &self.nodes[id.index()]
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The symbols `id` depends on.
    pub fn dependencies(&self, id: Id) -> &SymbolSet {
        &self.dependencies[id.index()]
    }

    pub fn symbol(&self, symbol: SymbolId) -> &Symbol {
        &self.symbols[symbol.0 as usize]
    }

    pub fn symbols(&self) -> &[Symbol] {
        &self.symbols
    }

    /// Adds a symbol to the table and returns its node.
    pub fn add_symbol(&mut self, name: &str, kind: SymbolKind, instantaneous: bool) -> Result<(SymbolId, Id)> {
        if self.symbols.len() >= MAX_SYMBOLS {
            return Err(AlgebraError::TooManySymbols);
        }
        let symbol = SymbolId(self.symbols.len() as u32);
        self.symbols.push(Symbol { name: name.to_owned(), kind, instantaneous });
        if instantaneous {
            self.instantaneous.insert(symbol);
        }
        Ok((symbol, self.intern(Node::Symbol(symbol))))
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = Id::from_index(self.nodes.len());
        let mut dependencies = SymbolSet::default();
        let child = |c: Id, deps: &mut SymbolSet| {
            debug_assert!(c < id, "children come before parents");
            *deps = deps.union(&self.dependencies[c.index()]);
        };
        match &node {
            Node::Number(_) => {}
            Node::Symbol(s) => dependencies.insert(*s),
            Node::Sum { terms, .. } => terms.iter().for_each(|(t, _)| child(*t, &mut dependencies)),
            Node::Product(factors) => factors.iter().for_each(|(f, _)| child(*f, &mut dependencies)),
            Node::Call(_, a) => child(*a, &mut dependencies),
            Node::Atan2(y, x) => {
                child(*y, &mut dependencies);
                child(*x, &mut dependencies);
            }
        }
        self.nodes.push(node.clone());
        self.dependencies.push(dependencies);
        self.index.insert(node, id);
        id
    }

    /// The node of a finite constant.
    pub fn number(&mut self, value: f64) -> Result<Id> {
        let number = Number::new(value).ok_or_else(|| AlgebraError::NonFinite(value.to_string()))?;
        Ok(self.intern(Node::Number(number)))
    }

    pub fn zero(&mut self) -> Id {
        self.intern(Node::Number(Number(0.0)))
    }

    pub fn one(&mut self) -> Id {
        self.intern(Node::Number(Number(1.0)))
    }

    /// The constant value of `id`, if it is a number.
    pub fn as_number(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Number(n) => Some(n.value()),
            _ => None,
        }
    }

    /// `id` as `constant + Σ coefficient·monomial`.
    fn as_polynomial(&self, id: Id) -> (f64, Vec<(Id, f64)>) {
        match self.node(id) {
            Node::Number(n) => (n.value(), Vec::new()),
            Node::Sum { constant, terms } => {
                (constant.value(), terms.iter().map(|(t, c)| (*t, c.value())).collect())
            }
            _ => (0.0, vec![(id, 1.0)]),
        }
    }

    /// Builds a sum from a constant and monomial terms, collecting like terms.
    fn build_sum(&mut self, constant: f64, collected: BTreeMap<Id, f64>) -> Result<Id> {
        let terms: Vec<(Id, Number)> = collected
            .into_iter()
            .filter(|(_, c)| *c != 0.0)
            .map(|(t, c)| Number::new(c).map(|n| (t, n)).ok_or_else(|| AlgebraError::NonFinite(c.to_string())))
            .collect::<Result<_>>()?;
        let constant = Number::new(constant).ok_or_else(|| AlgebraError::NonFinite(constant.to_string()))?;
        if terms.is_empty() {
            return Ok(self.intern(Node::Number(constant)));
        }
        if constant.value() == 0.0 && terms.len() == 1 && terms[0].1.value() == 1.0 {
            return Ok(terms[0].0);
        }
        Ok(self.intern(Node::Sum { constant, terms: terms.into_boxed_slice() }))
    }

    /// Σ items, with like terms collected.
    pub fn add_all(&mut self, items: &[Id]) -> Result<Id> {
        let mut constant = 0.0;
        let mut collected: BTreeMap<Id, f64> = BTreeMap::new();
        for &item in items {
            let (c, terms) = self.as_polynomial(item);
            constant += c;
            for (t, k) in terms {
                *collected.entry(t).or_insert(0.0) += k;
            }
        }
        self.build_sum(constant, collected)
    }

    pub fn add(&mut self, a: Id, b: Id) -> Result<Id> {
        self.add_all(&[a, b])
    }

    pub fn neg(&mut self, a: Id) -> Result<Id> {
        self.scale(a, -1.0)
    }

    pub fn sub(&mut self, a: Id, b: Id) -> Result<Id> {
        let minus_b = self.neg(b)?;
        self.add(a, minus_b)
    }

    /// `factor · a` for a constant factor.
    pub fn scale(&mut self, a: Id, factor: f64) -> Result<Id> {
        let (c, terms) = self.as_polynomial(a);
        let collected = terms.into_iter().map(|(t, k)| (t, k * factor)).collect();
        self.build_sum(c * factor, collected)
    }

    /// `a · b`, distributed over sums.
    pub fn mul(&mut self, a: Id, b: Id) -> Result<Id> {
        if let Some(x) = self.as_number(a) {
            return self.scale(b, x);
        }
        if let Some(x) = self.as_number(b) {
            return self.scale(a, x);
        }
        let (ca, ta) = self.as_polynomial(a);
        let (cb, tb) = self.as_polynomial(b);
        let mut pieces = Vec::with_capacity((ta.len() + 1) * (tb.len() + 1));
        let number = self.number(ca * cb)?;
        pieces.push(number);
        for &(t, k) in &ta {
            pieces.push(self.scale(t, k * cb)?);
        }
        for &(t, k) in &tb {
            pieces.push(self.scale(t, k * ca)?);
        }
        for &(s, ks) in &ta {
            for &(t, kt) in &tb {
                let monomial = self.multiply_monomials(s, t)?;
                pieces.push(self.scale(monomial, ks * kt)?);
            }
        }
        self.add_all(&pieces)
    }

    pub fn mul_all(&mut self, items: &[Id]) -> Result<Id> {
        let mut product = self.one();
        for &item in items {
            product = self.mul(product, item)?;
        }
        Ok(product)
    }

    pub fn div(&mut self, a: Id, b: Id) -> Result<Id> {
        let reciprocal = self.powi(b, -1)?;
        self.mul(a, reciprocal)
    }

    /// The factors of a monomial (an atom or a product).
    fn factors(&self, monomial: Id) -> Vec<(Id, i32)> {
        match self.node(monomial) {
            Node::Product(factors) => factors.to_vec(),
            _ => vec![(monomial, 1)],
        }
    }

    fn multiply_monomials(&mut self, a: Id, b: Id) -> Result<Id> {
        let mut merged: BTreeMap<Id, i32> = self.factors(a).into_iter().collect();
        for (atom, e) in self.factors(b) {
            *merged.entry(atom).or_insert(0) += e;
        }
        self.build_product(merged)
    }

    /// Builds a monomial from collected atom powers, applying the canonical rewrites.
    fn build_product(&mut self, merged: BTreeMap<Id, i32>) -> Result<Id> {
        let mut plain: Vec<(Id, i32)> = Vec::new();
        let mut rewritten: Vec<Id> = Vec::new();
        let mut instantaneous_degree = 0;
        for (atom, e) in merged {
            if e == 0 {
                continue;
            }
            match self.node(atom).clone() {
                Node::Symbol(s) if self.instantaneous.contains(s) => {
                    instantaneous_degree += e;
                    if e < 0 {
                        return Err(AlgebraError::InstantaneousInFunction(self.symbol(s).name.clone(), "a reciprocal"));
                    }
                    plain.push((atom, e));
                }
                Node::Call(Function::Sin, x) if e >= 2 => {
                    // sin^e = sin^(e mod 2) · (1 − cos²)^(e div 2)
                    let cos = self.call(Function::Cos, x)?;
                    let cos2 = self.powi(cos, 2)?;
                    let one = self.one();
                    let sin2 = self.sub(one, cos2)?;
                    rewritten.push(self.powi(sin2, e / 2)?);
                    if e % 2 == 1 {
                        plain.push((atom, 1));
                    }
                }
                Node::Call(Function::Sqrt, u) if e.abs() >= 2 => {
                    // sqrt(u)^e = u^(e / 2) · sqrt(u)^(e % 2)
                    rewritten.push(self.powi(u, e / 2)?);
                    if e % 2 != 0 {
                        plain.push((atom, e % 2));
                    }
                }
                Node::Sum { .. } if e > 0 => rewritten.push(self.powi(atom, e)?),
                _ => plain.push((atom, e)),
            }
        }
        if instantaneous_degree >= 3 {
            return Ok(self.zero());
        }
        let monomial = match plain.len() {
            0 => self.one(),
            1 if plain[0].1 == 1 => plain[0].0,
            _ => self.intern(Node::Product(plain.into_boxed_slice())),
        };
        if rewritten.is_empty() {
            return Ok(monomial);
        }
        rewritten.push(monomial);
        self.mul_all(&rewritten)
    }

    /// `base^exponent` for an integer exponent; positive powers of sums are expanded.
    pub fn powi(&mut self, base: Id, exponent: i32) -> Result<Id> {
        if exponent == 0 {
            return Ok(self.one());
        }
        if exponent == 1 {
            return Ok(base);
        }
        if let Some(x) = self.as_number(base) {
            if x == 0.0 && exponent < 0 {
                return Err(AlgebraError::DivisionByZero);
            }
            return self.number(x.powi(exponent));
        }
        if exponent > 0 {
            // Binary exponentiation keeps the expansion of sums to log2(exponent) products.
            let half = self.powi(base, exponent / 2)?;
            let square = self.mul(half, half)?;
            return if exponent % 2 == 1 { self.mul(square, base) } else { Ok(square) };
        }
        match self.node(base).clone() {
            Node::Product(factors) => {
                let merged = factors.iter().map(|(a, e)| (*a, e * exponent)).collect();
                self.build_product(merged)
            }
            Node::Sum { constant, terms } if constant.value() == 0.0 && terms.len() == 1 => {
                let (term, coefficient) = terms[0];
                let scale = coefficient.value().powi(exponent);
                let power = self.powi(term, exponent)?;
                self.scale(power, scale)
            }
            Node::Sum { constant, terms } => {
                // Pull the common monomial and the leading coefficient out of the sum, so
                // 1/(2·x·a + 2·x·b) = 0.5·x⁻¹·(a + b)⁻¹.
                let mut common: Option<BTreeMap<Id, i32>> = None;
                if constant.value() == 0.0 {
                    for (term, _) in terms.iter() {
                        let factors: BTreeMap<Id, i32> = self.factors(*term).into_iter().filter(|(_, e)| *e > 0).collect();
                        common = Some(match common {
                            None => factors,
                            Some(c) => c
                                .into_iter()
                                .filter_map(|(a, e)| factors.get(&a).map(|f| (a, e.min(*f))))
                                .collect(),
                        });
                    }
                }
                let common = common.unwrap_or_default();
                let leading = terms[0].1.value();
                if common.is_empty() && leading == 1.0 {
                    return self.build_product(BTreeMap::from([(base, exponent)]));
                }
                // reduced = base / (leading · common), its first coefficient exactly 1.
                let divisor = self.build_product(common.iter().map(|(a, e)| (*a, -e)).collect())?;
                let mut pieces = vec![self.number(constant.value() / leading)?];
                for (k, (term, coefficient)) in terms.iter().enumerate() {
                    let divided = self.multiply_monomials(*term, divisor)?;
                    let c = if k == 0 { 1.0 } else { coefficient.value() / leading };
                    pieces.push(self.scale(divided, c)?);
                }
                let reduced = self.add_all(&pieces)?;
                let reduced_power = if self.is_sum(reduced) {
                    self.build_product(BTreeMap::from([(reduced, exponent)]))?
                } else {
                    self.powi(reduced, exponent)?
                };
                let content = self.build_product(common.into_iter().map(|(a, e)| (a, e * exponent)).collect())?;
                let content = self.mul(content, reduced_power)?;
                self.scale(content, leading.powi(exponent))
            }
            _ => self.build_product(BTreeMap::from([(base, exponent)])),
        }
    }

    fn is_sum(&self, id: Id) -> bool {
        matches!(self.node(id), Node::Sum { .. })
    }

    /// The sign of the leading coefficient, used to pull minus signs out of function arguments.
    fn is_negative(&self, id: Id) -> bool {
        match self.node(id) {
            Node::Number(n) => n.value() < 0.0,
            Node::Sum { terms, .. } => terms.first().is_some_and(|(_, c)| c.value() < 0.0),
            _ => false,
        }
    }

    /// `function(argument)` with constant folding and sign canonicalisation.
    pub fn call(&mut self, function: Function, argument: Id) -> Result<Id> {
        if let Some(x) = self.as_number(argument) {
            let value = function.evaluate(x);
            return self.number(value).map_err(|_| AlgebraError::NonFinite(format!("{}({x})", function.name())));
        }
        let odd = matches!(function, Function::Sin | Function::Tan | Function::Asin);
        if (odd || function == Function::Cos) && self.is_negative(argument) {
            let positive = self.neg(argument)?;
            let value = self.call(function, positive)?;
            return if odd { self.neg(value) } else { Ok(value) };
        }
        if let (Function::Sin | Function::Cos, Node::Symbol(angle)) = (function, self.node(argument).clone()) {
            // An intermediate angle defined by atan2 stays one atom (its derivatives are its
            // rates), and its sine and cosine are evaluated as ratios.
            if let Some(definition) = self.definition(angle).filter(|d| matches!(self.node(*d), Node::Atan2(..))) {
                let value = self.call(function, definition)?;
                self.trigonometry.insert((function, angle), value);
            }
        }
        if let (Function::Sin | Function::Cos, Node::Atan2(y, x)) = (function, self.node(argument).clone()) {
            // sin atan2(y, x) = y/√(x² + y²) and cos atan2(y, x) = x/√(x² + y²): the sine and
            // cosine of an angle given by its components need no trigonometry. (At x = y = 0,
            // where the angle itself is arbitrary, the ratios are not finite.)
            let (x2, y2) = (self.powi(x, 2)?, self.powi(y, 2)?);
            let radius2 = self.add(x2, y2)?;
            let radius = self.call(Function::Sqrt, radius2)?;
            let side = if function == Function::Sin { y } else { x };
            return self.div(side, radius);
        }
        if self.dependencies(argument).intersects(&self.instantaneous) {
            // Second order in δ: sin(k·δ) = tan(k·δ) = k·δ and cos(k·δ) = 1 − (k·δ)²/2 for a
            // linear argument.
            let linear = self.as_polynomial(argument).0 == 0.0
                && self.as_polynomial(argument).1.iter().all(|(t, _)| {
                    matches!(self.node(*t), Node::Symbol(s) if self.instantaneous.contains(*s))
                });
            return match function {
                Function::Sin | Function::Tan if linear => Ok(argument),
                Function::Cos if linear => {
                    let square = self.powi(argument, 2)?;
                    let half = self.scale(square, -0.5)?;
                    let one = self.one();
                    self.add(one, half)
                }
                _ => Err(self.instantaneous_error(argument, function.name())),
            };
        }
        Ok(self.intern(Node::Call(function, argument)))
    }

    fn instantaneous_error(&self, argument: Id, context: &'static str) -> AlgebraError {
        let symbol = self.dependencies(argument).iter().find(|s| self.instantaneous.contains(*s));
        let name = symbol.map(|s| self.symbol(s).name.clone()).unwrap_or_default();
        AlgebraError::InstantaneousInFunction(name, context)
    }

    /// `atan2(y, x)`.
    pub fn atan2(&mut self, y: Id, x: Id) -> Result<Id> {
        if let (Some(a), Some(b)) = (self.as_number(y), self.as_number(x)) {
            return self.number(a.atan2(b));
        }
        let both = self.dependencies(y).union(self.dependencies(x));
        if both.intersects(&self.instantaneous) {
            let id = if self.dependencies(y).intersects(&self.instantaneous) { y } else { x };
            return Err(self.instantaneous_error(id, "atan2"));
        }
        Ok(self.intern(Node::Atan2(y, x)))
    }

    /// ∂expression/∂symbol, memoised.
    pub fn derivative(&mut self, expression: Id, symbol: SymbolId) -> Result<Id> {
        if !self.dependencies(expression).contains(symbol) {
            return Ok(self.zero());
        }
        if let Some(&d) = self.derivatives.get(&(expression, symbol)) {
            return Ok(d);
        }
        let result = match self.node(expression).clone() {
            Node::Number(_) => self.zero(),
            Node::Symbol(s) => {
                if s == symbol {
                    self.one()
                } else {
                    self.zero()
                }
            }
            Node::Sum { terms, .. } => {
                let mut pieces = Vec::with_capacity(terms.len());
                for (t, c) in terms.iter() {
                    let dt = self.derivative(*t, symbol)?;
                    pieces.push(self.scale(dt, c.value())?);
                }
                self.add_all(&pieces)?
            }
            Node::Product(factors) => {
                let mut pieces = Vec::new();
                for (k, &(atom, e)) in factors.iter().enumerate() {
                    if !self.dependencies(atom).contains(symbol) {
                        continue;
                    }
                    let datom = self.derivative(atom, symbol)?;
                    let mut rest: BTreeMap<Id, i32> =
                        factors.iter().enumerate().filter(|(j, _)| *j != k).map(|(_, f)| *f).collect();
                    *rest.entry(atom).or_insert(0) += e - 1;
                    let rest = self.build_product(rest)?;
                    let piece = self.mul(rest, datom)?;
                    pieces.push(self.scale(piece, f64::from(e))?);
                }
                self.add_all(&pieces)?
            }
            Node::Call(function, u) => {
                let du = self.derivative(u, symbol)?;
                let outer = match function {
                    Function::Sin => self.call(Function::Cos, u)?,
                    Function::Cos => {
                        let sin = self.call(Function::Sin, u)?;
                        self.neg(sin)?
                    }
                    Function::Tan => {
                        let tan = self.call(Function::Tan, u)?;
                        let tan2 = self.powi(tan, 2)?;
                        let one = self.one();
                        self.add(one, tan2)?
                    }
                    Function::Sqrt => {
                        let reciprocal = self.powi(expression, -1)?;
                        self.scale(reciprocal, 0.5)?
                    }
                    Function::Asin | Function::Acos => {
                        let u2 = self.powi(u, 2)?;
                        let one = self.one();
                        let radicand = self.sub(one, u2)?;
                        let root = self.call(Function::Sqrt, radicand)?;
                        let reciprocal = self.powi(root, -1)?;
                        if function == Function::Asin {
                            reciprocal
                        } else {
                            self.neg(reciprocal)?
                        }
                    }
                };
                self.mul(outer, du)?
            }
            Node::Atan2(y, x) => {
                // d atan2(y, x) = (x·dy − y·dx) / (x² + y²)
                let dy = self.derivative(y, symbol)?;
                let dx = self.derivative(x, symbol)?;
                let x_dy = self.mul(x, dy)?;
                let y_dx = self.mul(y, dx)?;
                let numerator = self.sub(x_dy, y_dx)?;
                let x2 = self.powi(x, 2)?;
                let y2 = self.powi(y, 2)?;
                let radius2 = self.add(x2, y2)?;
                self.div(numerator, radius2)?
            }
        };
        self.derivatives.insert((expression, symbol), result);
        Ok(result)
    }

    /// Replaces symbols by expressions everywhere in `expression`.
    pub fn substitute(&mut self, expression: Id, replacements: &BTreeMap<SymbolId, Id>) -> Result<Id> {
        let mut memo = HashMap::default();
        let mut targets = SymbolSet::default();
        replacements.keys().for_each(|s| targets.insert(*s));
        self.substitute_memo(expression, replacements, &targets, &mut memo)
    }

    fn substitute_memo(
        &mut self,
        expression: Id,
        replacements: &BTreeMap<SymbolId, Id>,
        targets: &SymbolSet,
        memo: &mut HashMap<Id, Id>,
    ) -> Result<Id> {
        if !self.dependencies(expression).intersects(targets) {
            return Ok(expression);
        }
        if let Some(&done) = memo.get(&expression) {
            return Ok(done);
        }
        let result = match self.node(expression).clone() {
            Node::Number(_) => expression,
            Node::Symbol(s) => replacements.get(&s).copied().unwrap_or(expression),
            Node::Sum { constant, terms } => {
                let mut pieces = vec![self.number(constant.value())?];
                for (t, c) in terms.iter() {
                    let t = self.substitute_memo(*t, replacements, targets, memo)?;
                    pieces.push(self.scale(t, c.value())?);
                }
                self.add_all(&pieces)?
            }
            Node::Product(factors) => {
                let mut pieces = Vec::new();
                for (atom, e) in factors.iter() {
                    let atom = self.substitute_memo(*atom, replacements, targets, memo)?;
                    pieces.push(self.powi(atom, *e)?);
                }
                self.mul_all(&pieces)?
            }
            Node::Call(function, u) => {
                let u = self.substitute_memo(u, replacements, targets, memo)?;
                self.call(function, u)?
            }
            Node::Atan2(y, x) => {
                let y = self.substitute_memo(y, replacements, targets, memo)?;
                let x = self.substitute_memo(x, replacements, targets, memo)?;
                self.atan2(y, x)?
            }
        };
        memo.insert(expression, result);
        Ok(result)
    }

    /// A readable rendering of `id`, independent of incidental ids: terms and factors are
    /// ordered by their own text.
    pub fn display(&self, id: Id) -> String {
        let mut out = String::new();
        self.write(id, &mut out, Precedence::Sum);
        out
    }

    /// `Σ c·term + constant`, terms sorted by their text, parenthesised unless `context` is a sum.
    fn write_sum(&self, constant: Number, terms: &[(Id, Number)], out: &mut String, context: Precedence) {
        let mut parts: Vec<(bool, String)> = terms
            .iter()
            .map(|(t, c)| {
                let mut body = String::new();
                let magnitude = c.value().abs();
                if magnitude != 1.0 {
                    body.push_str(&format_number(magnitude));
                    body.push('*');
                }
                self.write(*t, &mut body, Precedence::Product);
                (c.value() < 0.0, body)
            })
            .collect();
        parts.sort_by(|a, b| a.1.cmp(&b.1).then(a.0.cmp(&b.0)));
        if constant.value() != 0.0 {
            parts.push((constant.value() < 0.0, format_number(constant.value().abs())));
        }
        let single_scaled = parts.len() == 1;
        let wrap = context != Precedence::Sum && !(single_scaled && !parts[0].0 && context == Precedence::Product);
        if wrap {
            out.push('(');
        }
        for (k, (negative, body)) in parts.iter().enumerate() {
            match (k, negative) {
                (0, true) => out.push('-'),
                (0, false) => {}
                (_, true) => out.push_str(" - "),
                (_, false) => out.push_str(" + "),
            }
            out.push_str(body);
        }
        if wrap {
            out.push(')');
        }
    }

    /// `Π atom^e`, factors sorted by their text, parenthesised inside a power.
    fn write_product(&self, factors: &[(Id, i32)], out: &mut String, context: Precedence) {
        let mut parts: Vec<String> = factors
            .iter()
            .map(|(a, e)| {
                let mut body = String::new();
                self.write(*a, &mut body, Precedence::Power);
                if *e != 1 {
                    body.push('^');
                    if *e < 0 {
                        body.push_str(&format!("({e})"));
                    } else {
                        body.push_str(&e.to_string());
                    }
                }
                body
            })
            .collect();
        parts.sort();
        let wrap = context == Precedence::Power;
        if wrap {
            out.push('(');
        }
        out.push_str(&parts.join("*"));
        if wrap {
            out.push(')');
        }
    }

    fn write(&self, id: Id, out: &mut String, context: Precedence) {
        match self.node(id) {
            Node::Number(n) => {
                let text = format_number(n.value());
                let wrap = n.value() < 0.0 && context != Precedence::Sum;
                if wrap {
                    out.push('(');
                }
                out.push_str(&text);
                if wrap {
                    out.push(')');
                }
            }
            Node::Symbol(s) => out.push_str(&self.symbol(*s).name),
            Node::Sum { constant, terms } => self.write_sum(*constant, terms, out, context),
            Node::Product(factors) => self.write_product(factors, out, context),
            Node::Call(function, u) => {
                out.push_str(function.name());
                out.push('(');
                self.write(*u, out, Precedence::Sum);
                out.push(')');
            }
            Node::Atan2(y, x) => {
                out.push_str("atan2(");
                self.write(*y, out, Precedence::Sum);
                out.push_str(", ");
                self.write(*x, out, Precedence::Sum);
                out.push(')');
            }
        }
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Precedence {
    Sum,
    Product,
    Power,
}

/// Numbers at fixed precision: integers without a fraction, the rest with up to 12 significant
/// digits, so snapshots need no filters.
pub fn format_number(value: f64) -> String {
    if value == value.trunc() && value.abs() < 1e15 {
        format!("{}", value as i64)
    } else {
        let text = format!("{value:.12e}");
        let parsed: f64 = text.parse().unwrap_or(value);
        format!("{parsed}")
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&format_number(self.0))
    }
}

impl Arena {
    /// The node of an existing symbol.
    pub fn symbol_node(&mut self, symbol: SymbolId) -> Id {
        self.intern(Node::Symbol(symbol))
    }
}
