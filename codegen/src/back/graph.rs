//! The evaluation graph: canonical polynomials turned into a shared graph of arithmetic
//! operations, ready to be emitted as straight-line code.
//!
//! Each polynomial is written in nested (Horner) form over its state-dependent atoms, so its
//! coefficients are polynomials in the parameters alone; those are hoisted into the
//! derived-parameter struct and computed once per parameter set. The graph is hash-consed, so
//! a sub-expression that occurs in several places (or several outputs) is one node: that is the
//! common-subexpression elimination.

use std::collections::BTreeMap;

use rustc_hash::{FxHashMap as HashMap, FxHashSet as HashSet};

use crate::ir::expression::{format_number, Arena, Function, Id, Node, Number, SymbolId, SymbolKind};

/// Handle of an operation in a [`Graph`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct OpId(pub usize);

/// One operation; children always come before parents.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Op {
    Number(Number),
    Symbol(SymbolId),
    /// `Σ ±term`, the flag set for a subtracted term.
    Sum(Vec<(OpId, bool)>),
    Product(Vec<OpId>),
    /// A number (never ±1) times an operation.
    Scale(Number, OpId),
    Divide(OpId, OpId),
    /// An integer power (never 0 or 1).
    Power(OpId, i32),
    Call(Function, OpId),
    Atan2(OpId, OpId),
}

/// Operation counts of a piece of code.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OperationCount {
    pub adds: u64,
    pub muls: u64,
    pub divs: u64,
    pub calls: u64,
}

impl OperationCount {
    pub fn total(&self) -> u64 {
        self.adds + self.muls + self.divs + self.calls
    }

    fn add(&mut self, other: &OperationCount) {
        self.adds += other.adds;
        self.muls += other.muls;
        self.divs += other.divs;
        self.calls += other.calls;
    }
}

/// A hash-consed graph of operations shared by all functions of one model.
pub struct Graph<'a> {
    arena: &'a Arena,
    ops: Vec<Op>,
    /// The op depends on parameters and numbers only.
    constant: Vec<bool>,
    index: HashMap<Op, OpId>,
    converted: HashMap<Id, OpId>,
    /// Values of intermediate symbols: a product among them stays one shared factor instead of
    /// being merged into the products that use it.
    opaque: HashSet<OpId>,
    /// The name the derivation gave an operation (the first intermediate symbol standing for it).
    names: HashMap<OpId, String>,
}

/// A monomial split into its numeric coefficient, state atoms and parameter atoms.
type Factors = Vec<(Id, i32)>;

impl<'a> Graph<'a> {
    pub fn new(arena: &'a Arena) -> Graph<'a> {
        Graph {
            arena,
            ops: Vec::new(),
            constant: Vec::new(),
            index: HashMap::default(),
            converted: HashMap::default(),
            opaque: HashSet::default(),
            names: HashMap::default(),
        }
    }

    pub fn arena(&self) -> &'a Arena {
        self.arena
    }

    pub fn op(&self, id: OpId) -> &Op {
        &self.ops[id.0]
    }

    pub fn len(&self) -> usize {
        self.ops.len()
    }

    pub fn is_empty(&self) -> bool {
        self.ops.is_empty()
    }

    /// The operation `op`, if the graph has it.
    pub fn find(&self, op: &Op) -> Option<OpId> {
        self.index.get(op).copied()
    }

    /// The name the derivation gave the value of `id` (an intermediate symbol's), if any.
    pub fn derived_name(&self, id: OpId) -> Option<&str> {
        self.names.get(&id).map(String::as_str)
    }

    /// Whether the op depends on parameters and numbers only.
    pub fn is_constant(&self, id: OpId) -> bool {
        self.constant[id.0]
    }

    pub fn children(&self, id: OpId) -> Vec<OpId> {
        match self.op(id) {
            Op::Number(_) | Op::Symbol(_) => Vec::new(),
            Op::Sum(terms) => terms.iter().map(|(t, _)| *t).collect(),
            Op::Product(factors) => factors.clone(),
            Op::Scale(_, a) | Op::Power(a, _) | Op::Call(_, a) => vec![*a],
            Op::Divide(a, b) | Op::Atan2(a, b) => vec![*a, *b],
        }
    }

    fn intern(&mut self, op: Op) -> OpId {
        if let Some(&id) = self.index.get(&op) {
            return id;
        }
        let id = OpId(self.ops.len());
        let constant = match &op {
            Op::Number(_) => true,
            Op::Symbol(s) => matches!(self.arena.symbol(*s).kind, SymbolKind::Parameter { .. }),
            _ => {
                let children = match &op {
                    Op::Sum(terms) => terms.iter().map(|(t, _)| *t).collect(),
                    Op::Product(factors) => factors.clone(),
                    Op::Scale(_, a) | Op::Power(a, _) | Op::Call(_, a) => vec![*a],
                    Op::Divide(a, b) | Op::Atan2(a, b) => vec![*a, *b],
                    _ => Vec::new(),
                };
                debug_assert!(children.iter().all(|c| *c < id), "children come before parents");
                children.iter().all(|c| self.constant[c.0])
            }
        };
        self.ops.push(op.clone());
        self.constant.push(constant);
        self.index.insert(op, id);
        id
    }

    fn number(&mut self, value: f64) -> OpId {
        self.intern(Op::Number(Number::new(value).expect("canonical numbers are finite")))
    }

    fn sum(&mut self, terms: Vec<(OpId, bool)>) -> OpId {
        let mut flat = Vec::with_capacity(terms.len());
        for (t, negative) in terms {
            match self.op(t).clone() {
                Op::Sum(inner) if !self.opaque.contains(&t) => {
                    flat.extend(inner.into_iter().map(|(u, n)| (u, n != negative)))
                }
                _ => flat.push((t, negative)),
            }
        }
        match flat.as_slice() {
            [] => self.number(0.0),
            [(t, false)] => *t,
            _ => self.intern(Op::Sum(flat)),
        }
    }

    fn product(&mut self, factors: Vec<OpId>) -> OpId {
        // A constant factor stays one operation (hoistable) inside a state-dependent product.
        let all_constant = factors.iter().all(|f| self.is_constant(*f));
        let mut flat = Vec::with_capacity(factors.len());
        let mut scale = 1.0;
        for f in factors {
            let mergeable = (all_constant || !self.is_constant(f)) && !self.opaque.contains(&f);
            match self.op(f).clone() {
                Op::Number(n) => scale *= n.value(),
                Op::Product(inner) if mergeable => flat.extend(inner),
                Op::Scale(n, inner) if mergeable => {
                    scale *= n.value();
                    match self.op(inner).clone() {
                        Op::Product(more) => flat.extend(more),
                        _ => flat.push(inner),
                    }
                }
                _ => flat.push(f),
            }
        }
        let body = match flat.len() {
            0 => return self.number(scale),
            1 => flat[0],
            _ => self.intern(Op::Product(flat)),
        };
        self.scaled(scale, body)
    }

    fn scaled(&mut self, factor: f64, body: OpId) -> OpId {
        if factor == 1.0 {
            body
        } else if factor == -1.0 {
            self.sum(vec![(body, true)])
        } else {
            let n = Number::new(factor).expect("canonical numbers are finite");
            self.intern(Op::Scale(n, body))
        }
    }

    /// The operation computing arena expression `id`.
    pub fn convert(&mut self, id: Id) -> OpId {
        if let Some(&done) = self.converted.get(&id) {
            return done;
        }
        let result = match self.arena.node(id).clone() {
            Node::Number(n) => self.intern(Op::Number(n)),
            Node::Symbol(s) => match self.arena.definition(s) {
                // An intermediate is the (shared) operation computing its definition.
                Some(definition) => {
                    let value = self.convert(definition);
                    self.opaque.insert(value);
                    let arena = self.arena;
                    self.name(value, &arena.symbol(s).name);
                    value
                }
                None => self.intern(Op::Symbol(s)),
            },
            Node::Call(function @ (Function::Sin | Function::Cos), u) if self.shifted_angle(u).is_some() => {
                // sin(x + c) = sin x·cos c + cos x·sin c, cos(x + c) = cos x·cos c − sin x·sin c:
                // sin c and cos c are computed once per parameter set, sin x and cos x are shared.
                let (x, c) = self.shifted_angle(u).expect("checked by the guard");
                let x = self.convert(x);
                let c = self.polynomial(c);
                let (sin_x, cos_x) = (self.intern(Op::Call(Function::Sin, x)), self.intern(Op::Call(Function::Cos, x)));
                let (sin_c, cos_c) = (self.intern(Op::Call(Function::Sin, c)), self.intern(Op::Call(Function::Cos, c)));
                let (a, b) = match function {
                    Function::Sin => ((sin_x, cos_c), (cos_x, sin_c)),
                    _ => ((cos_x, cos_c), (sin_x, sin_c)),
                };
                let first = self.product(vec![a.0, a.1]);
                let second = self.product(vec![b.0, b.1]);
                self.sum(vec![(first, false), (second, function == Function::Cos)])
            }
            Node::Call(function, u) => match self.arena.node(u) {
                Node::Symbol(angle) if self.arena.trigonometry_of(function, *angle).is_some() => {
                    let value = self.arena.trigonometry_of(function, *angle).expect("checked by the guard");
                    let value = self.convert(value);
                    self.opaque.insert(value);
                    let name = format!("{}_{}", function.name(), self.arena.symbol(*angle).name);
                    self.name(value, &name);
                    value
                }
                _ => {
                    let u = self.convert(u);
                    self.intern(Op::Call(function, u))
                }
            },
            Node::Atan2(y, x) => {
                let y = self.convert(y);
                let x = self.convert(x);
                self.intern(Op::Atan2(y, x))
            }
            Node::Sum { constant, terms } => {
                let mut monomials: Vec<(f64, Factors)> =
                    terms.iter().map(|(t, c)| (c.value(), self.factors(*t))).collect();
                if constant.value() != 0.0 {
                    monomials.push((constant.value(), Vec::new()));
                }
                self.polynomial(monomials)
            }
            Node::Product(_) => {
                let factors = self.factors(id);
                self.polynomial(vec![(1.0, factors)])
            }
        };
        self.converted.insert(id, result);
        result
    }

    /// Names `id` after a derivation's symbol, unless it has a name already. Numbers and symbols
    /// keep their own.
    fn name(&mut self, id: OpId, name: &str) {
        if !matches!(self.op(id), Op::Number(_) | Op::Symbol(_)) {
            self.names.entry(id).or_insert_with(|| name.to_owned());
        }
    }

    /// An angle `x + c` with `x` a single state atom and `c` a nonzero polynomial in the
    /// parameters: the state atom and the monomials of `c`.
    fn shifted_angle(&self, angle: Id) -> Option<(Id, Vec<(f64, Factors)>)> {
        let Node::Sum { constant, terms } = self.arena.node(angle) else { return None };
        let (state, parameters): (Vec<_>, Vec<_>) = terms.iter().partition(|(t, _)| self.is_state(*t));
        match state.as_slice() {
            [(x, coefficient)] if coefficient.value() == 1.0 && !matches!(self.arena.node(*x), Node::Product(_)) => {
                let mut c: Vec<(f64, Factors)> = parameters.iter().map(|(t, k)| (k.value(), self.factors(*t))).collect();
                if constant.value() != 0.0 {
                    c.push((constant.value(), Vec::new()));
                }
                (!c.is_empty()).then_some((*x, c))
            }
            _ => None,
        }
    }

    fn factors(&self, monomial: Id) -> Factors {
        match self.arena.node(monomial) {
            Node::Product(factors) => factors.to_vec(),
            _ => vec![(monomial, 1)],
        }
    }

    fn is_state(&self, atom: Id) -> bool {
        self.arena.dependencies(atom).iter().any(|s| !matches!(self.arena.symbol(s).kind, SymbolKind::Parameter { .. }))
    }

    /// A rate, acceleration or input symbol: the outer variables of the nested form.
    fn is_rate(&self, atom: Id) -> bool {
        matches!(
            self.arena.node(atom),
            Node::Symbol(s) if matches!(
                self.arena.symbol(*s).kind,
                SymbolKind::Velocity { .. }
                    | SymbolKind::Acceleration { .. }
                    | SymbolKind::Input { .. }
                    | SymbolKind::Intermediate { rate: true }
            )
        )
    }

    /// A polynomial `Σ c·Π atom^e`, nested in three levels: over rates, accelerations and inputs
    /// outside, then over configuration atoms (functions of the positions), with coefficients
    /// polynomial in the parameters alone, each one hoistable operation. Coefficients that recur
    /// (a mass-matrix entry multiplying an acceleration, say) are one shared operation.
    fn polynomial(&mut self, monomials: Vec<(f64, Factors)>) -> OpId {
        let mut by_rates: BTreeMap<Factors, Vec<(f64, Factors)>> = BTreeMap::new();
        for (c, factors) in monomials {
            let (rates, rest): (Factors, Factors) = factors.into_iter().partition(|(a, _)| self.is_rate(*a));
            by_rates.entry(rates).or_default().push((c, rest));
        }
        let groups: Vec<(Factors, OpId)> = by_rates
            .into_iter()
            .map(|(rates, coefficient)| {
                let coefficient = self.configuration_polynomial(coefficient);
                (rates, coefficient)
            })
            .collect();
        self.nest(groups)
    }

    /// A polynomial in configuration atoms, written as `k·P` with `P`'s first coefficient 1, so
    /// coefficients that differ by a constant factor (as Christoffel terms often do) share `P`.
    fn configuration_polynomial(&mut self, monomials: Vec<(f64, Factors)>) -> OpId {
        let leading = monomials[0].0;
        if leading != 1.0 && monomials.len() > 1 {
            let normalised = monomials.into_iter().map(|(c, f)| (c / leading, f)).collect();
            let body = self.configuration_polynomial_unscaled(normalised);
            return self.scaled(leading, body);
        }
        self.configuration_polynomial_unscaled(monomials)
    }

    fn configuration_polynomial_unscaled(&mut self, monomials: Vec<(f64, Factors)>) -> OpId {
        let mut groups: BTreeMap<Factors, Vec<(f64, Factors)>> = BTreeMap::new();
        for (c, factors) in monomials {
            let (state, parameters): (Factors, Factors) = factors.into_iter().partition(|(a, _)| self.is_state(*a));
            groups.entry(state).or_default().push((c, parameters));
        }
        let groups: Vec<(Factors, OpId)> = groups
            .into_iter()
            .map(|(state, coefficient)| {
                let coefficient = self.horner(coefficient);
                (state, coefficient)
            })
            .collect();
        self.nest(groups)
    }

    /// Nested form over shared state atoms: `Σ s_k·C_k = a·(Σ s_k/a·C_k) + rest`.
    fn nest(&mut self, groups: Vec<(Factors, OpId)>) -> OpId {
        if groups.len() == 1 {
            let (state, coefficient) = groups.into_iter().next().expect("one group");
            return self.monomial(&state, coefficient);
        }
        match most_shared(groups.iter().map(|(s, _)| s)) {
            Some(key) => {
                let (inner, outer): (Vec<_>, Vec<_>) = groups.into_iter().partition(|(s, _)| contains(s, key));
                let inner: Vec<(Factors, OpId)> = inner.into_iter().map(|(s, c)| (divide(&s, key), c)).collect();
                let inner = self.nest(inner);
                let factor = self.atom_power(key.0, key.1);
                let nested = self.product(vec![factor, inner]);
                if outer.is_empty() {
                    nested
                } else {
                    let rest = self.nest(outer);
                    self.sum(vec![(nested, false), (rest, false)])
                }
            }
            None => {
                let terms = groups.into_iter().map(|(s, c)| (self.monomial(&s, c), false)).collect();
                self.sum(terms)
            }
        }
    }

    /// Nested form of a polynomial in parameters alone, with a shared numeric factor pulled out.
    fn horner(&mut self, monomials: Vec<(f64, Factors)>) -> OpId {
        if let [(c, factors)] = monomials.as_slice() {
            let one = self.number(1.0);
            let body = self.monomial(factors, one);
            let coefficient = self.number(*c);
            return self.product(vec![coefficient, body]);
        }
        let magnitude = monomials[0].0.abs();
        if magnitude != 1.0 && monomials.iter().all(|(c, _)| c.abs() == magnitude) {
            let unit = monomials.into_iter().map(|(c, f)| (c / magnitude, f)).collect();
            let body = self.horner(unit);
            return self.scaled(magnitude, body);
        }
        match most_shared(monomials.iter().map(|(_, f)| f)) {
            Some(key) => {
                let (inner, outer): (Vec<_>, Vec<_>) = monomials.into_iter().partition(|(_, f)| contains(f, key));
                let inner = inner.into_iter().map(|(c, f)| (c, divide(&f, key))).collect();
                let inner = self.horner(inner);
                let factor = self.atom_power(key.0, key.1);
                let nested = self.product(vec![factor, inner]);
                if outer.is_empty() {
                    nested
                } else {
                    let rest = self.horner(outer);
                    self.sum(vec![(nested, false), (rest, false)])
                }
            }
            None => {
                let mut terms = Vec::new();
                for (c, f) in monomials {
                    let one = self.number(1.0);
                    let body = self.monomial(&f, one);
                    let negative = c < 0.0;
                    let magnitude = self.number(c.abs());
                    let term = self.product(vec![magnitude, body]);
                    terms.push((term, negative));
                }
                self.sum(terms)
            }
        }
    }

    /// `coefficient · Π atom^e`; a negative power multiplies by a shared reciprocal.
    fn monomial(&mut self, factors: &Factors, coefficient: OpId) -> OpId {
        let mut product = vec![coefficient];
        // A subtracted coefficient stays a subtraction at the top.
        let negative = matches!(self.op(coefficient), Op::Sum(t) if t.len() == 1 && t[0].1);
        if negative {
            let Op::Sum(t) = self.op(coefficient).clone() else { unreachable!("checked above") };
            product[0] = t[0].0;
        }
        for &(atom, e) in factors {
            product.push(self.atom_power(atom, e));
        }
        let value = self.product(product);
        if negative {
            self.sum(vec![(value, true)])
        } else {
            value
        }
    }

    /// `atom^exponent`; negative powers are powers of the one reciprocal `1/atom`.
    fn atom_power(&mut self, atom: Id, exponent: i32) -> OpId {
        let mut base = self.convert(atom);
        if exponent < 0 {
            let one = self.number(1.0);
            base = self.intern(Op::Divide(one, base));
        }
        match exponent.abs() {
            1 => base,
            e => self.intern(Op::Power(base, e)),
        }
    }

    /// Math text of an operation; operations in `names` are written by their name.
    pub fn render(&self, id: OpId, names: &HashMap<OpId, String>) -> String {
        if let Some(name) = names.get(&id) {
            return name.clone();
        }
        self.render_definition(id, names)
    }

    /// Math text of the operation `id` itself, its children written by their names where
    /// `names` has them.
    pub fn render_definition(&self, id: OpId, names: &HashMap<OpId, String>) -> String {
        let child = |c: OpId| self.render(c, names);
        let wrapped = |c: OpId| {
            let text = self.render(c, names);
            match self.op(c) {
                Op::Sum(_) | Op::Divide(..) if !names.contains_key(&c) => format!("({text})"),
                Op::Number(n) if n.value() < 0.0 => format!("({text})"),
                _ => text,
            }
        };
        match self.op(id) {
            Op::Number(n) => format_number(n.value()),
            Op::Symbol(s) => self.arena.symbol(*s).name.clone(),
            Op::Sum(terms) => {
                let mut out = String::new();
                for (k, (t, negative)) in terms.iter().enumerate() {
                    let text = match self.op(*t) {
                        Op::Sum(_) if !names.contains_key(t) => format!("({})", child(*t)),
                        _ => child(*t),
                    };
                    match (k, negative) {
                        (0, false) => {}
                        (0, true) => out.push('-'),
                        (_, false) => out.push_str(" + "),
                        (_, true) => out.push_str(" - "),
                    }
                    out.push_str(&text);
                }
                out
            }
            Op::Product(factors) => factors.iter().map(|f| wrapped(*f)).collect::<Vec<_>>().join("*"),
            Op::Scale(n, a) => format!("{}*{}", format_number(n.value()), wrapped(*a)),
            Op::Divide(a, b) => format!("{}/{}", wrapped(*a), wrapped(*b)),
            Op::Power(a, e) => format!("{}^{e}", wrapped(*a)),
            Op::Call(f, a) => format!("{}({})", f.name(), child(*a)),
            Op::Atan2(y, x) => format!("atan2({}, {})", child(*y), child(*x)),
        }
    }

    /// The operations of `outputs` per evaluation, each counted once (after elimination):
    /// constant operations are hoisted (computed per parameter set) and not counted.
    pub fn count(&self, outputs: &[OpId]) -> OperationCount {
        self.count_walk(outputs, Constants::Hoisted)
    }

    /// Every operation of `outputs`, constant ones included, each counted once.
    pub fn count_all(&self, outputs: &[OpId]) -> OperationCount {
        self.count_walk(outputs, Constants::Counted)
    }

    fn count_walk(&self, outputs: &[OpId], constants: Constants) -> OperationCount {
        let hoisted = constants == Constants::Hoisted;
        let mut seen = vec![false; self.ops.len()];
        let mut stack: Vec<OpId> = outputs.to_vec();
        let mut count = OperationCount::default();
        let mut sines = Vec::new();
        let mut cosines = Vec::new();
        while let Some(id) = stack.pop() {
            if seen[id.0] || (hoisted && self.is_constant(id)) {
                continue;
            }
            seen[id.0] = true;
            count.add(&self.own_cost(id));
            match self.op(id) {
                Op::Call(Function::Sin, a) => sines.push(*a),
                Op::Call(Function::Cos, a) => cosines.push(*a),
                _ => {}
            }
            stack.extend(self.children(id));
        }
        // sin and cos of one argument come from one `sin_cos` call.
        count.calls -= sines.iter().filter(|a| cosines.contains(a)).count() as u64;
        count
    }

    /// The cost of one operation, without its children.
    pub fn own_cost(&self, id: OpId) -> OperationCount {
        let mut count = OperationCount::default();
        match self.op(id) {
            Op::Number(_) | Op::Symbol(_) => {}
            Op::Sum(terms) => count.adds = terms.len() as u64 - 1 + u64::from(terms[0].1),
            Op::Product(factors) => count.muls = factors.len() as u64 - 1,
            Op::Scale(..) => count.muls = 1,
            Op::Divide(..) => count.divs = 1,
            Op::Power(_, 2) => count.muls = 1,
            Op::Power(_, 3) => count.muls = 2,
            Op::Power(..) | Op::Call(..) | Op::Atan2(..) => count.calls = 1,
        }
        count
    }
}

/// Whether a count stops at constant operations (hoisted into the derived parameters) or counts
/// them too.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Constants {
    Hoisted,
    Counted,
}

/// The atom power (atom, ±1) that occurs in the most monomials, if in two or more.
fn most_shared<'f>(monomials: impl Iterator<Item = &'f Factors>) -> Option<(Id, i32)> {
    let mut counts: BTreeMap<(Id, i32), usize> = BTreeMap::new();
    for factors in monomials {
        for &(atom, e) in factors {
            *counts.entry((atom, e.signum())).or_insert(0) += 1;
        }
    }
    let best = counts.iter().filter(|(_, n)| **n >= 2).max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)));
    best.map(|(key, _)| *key)
}

fn contains(factors: &Factors, key: (Id, i32)) -> bool {
    factors.iter().any(|&(a, e)| a == key.0 && e.signum() == key.1)
}

/// `factors / atom^key.1`.
fn divide(factors: &Factors, key: (Id, i32)) -> Factors {
    factors
        .iter()
        .filter_map(|&(a, e)| {
            if a == key.0 {
                let rest = e - key.1;
                (rest != 0).then_some((a, rest))
            } else {
                Some((a, e))
            }
        })
        .collect()
}

/// The size of an expression written out as a tree, every shared sub-expression counted at
/// each of its uses: the "naively expanded" form the statistics compare against.
pub fn expanded_count(arena: &Arena, outputs: &[Id]) -> OperationCount {
    let mut memo: HashMap<Id, OperationCount> = HashMap::default();
    let mut total = OperationCount::default();
    for &id in outputs {
        total.add(&tree_count(arena, id, &mut memo));
    }
    total
}

fn tree_count(arena: &Arena, id: Id, memo: &mut HashMap<Id, OperationCount>) -> OperationCount {
    if let Some(c) = memo.get(&id) {
        return *c;
    }
    let mut count = OperationCount::default();
    match arena.node(id) {
        Node::Number(_) | Node::Symbol(_) => {}
        Node::Sum { constant, terms } => {
            count.adds = terms.len() as u64 - 1 + u64::from(constant.value() != 0.0);
            for (t, c) in terms.iter() {
                if c.value().abs() != 1.0 {
                    count.muls += 1;
                }
                count.add(&tree_count(arena, *t, memo));
            }
        }
        Node::Product(factors) => {
            let mut positive = 0u64;
            for (a, e) in factors.iter() {
                let atom = tree_count(arena, *a, memo);
                for _ in 0..e.unsigned_abs() {
                    count.add(&atom);
                }
                positive += u64::from(e.unsigned_abs());
                if *e < 0 {
                    count.divs += 1;
                    positive -= u64::from(e.unsigned_abs());
                    count.muls += u64::from(e.unsigned_abs()) - 1;
                }
            }
            count.muls += positive.saturating_sub(1);
        }
        Node::Call(_, u) => {
            count.calls = 1;
            count.add(&tree_count(arena, *u, memo));
        }
        Node::Atan2(y, x) => {
            count.calls = 1;
            count.add(&tree_count(arena, *y, memo));
            count.add(&tree_count(arena, *x, memo));
        }
    }
    memo.insert(id, count);
    count
}
