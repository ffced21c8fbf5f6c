//! Straight-line code (and readable equations) from the expression graph.
//!
//! Given output roots, the emitter walks the reachable part of the `Dag`, makes a
//! named local of every node used more than once (and of every transcendental call,
//! which is worth computing once and reading by name), and prints each local in
//! dependency order.  Node ids are topological (children are interned before their
//! parents), so id order is a valid evaluation order.

use crate::dag::{Dag, Fun, Leaf, Node, NodeId};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Syntax {
    Rust,
    Text,
    Latex,
}

/// One statement of the emitted body.
pub struct Stmt {
    pub name: String,
    pub expr: String,
    /// indices (into [`Emitted::locals`]) of the locals this statement reads
    pub uses: Vec<usize>,
}

pub struct Emitted {
    /// `let NAME = EXPR;` statements in evaluation order (leaves excluded)
    pub locals: Vec<Stmt>,
    /// expression text of each root, in the order given
    pub roots: Vec<String>,
    /// indices of the locals each root reads
    pub root_uses: Vec<Vec<usize>>,
    /// leaves read by the code
    pub leaves: Vec<Leaf>,
    /// arithmetic operations (+ - * / and calls) in locals and roots
    pub ops: usize,
}

/// Emit code for `roots`.  `leaf_name` names each leaf in the chosen syntax.
pub fn emit(
    dag: &Dag,
    roots: &[NodeId],
    syntax: Syntax,
    leaf_name: &dyn Fn(&Leaf) -> String,
) -> Emitted {
    emit_with(dag, roots, syntax, leaf_name, true)
}

/// One expression written out in full, without locals (for small models' equations).
pub fn inline(
    dag: &Dag,
    root: NodeId,
    syntax: Syntax,
    leaf_name: &dyn Fn(&Leaf) -> String,
) -> String {
    emit_with(dag, &[root], syntax, leaf_name, false)
        .roots
        .remove(0)
}

fn emit_with(
    dag: &Dag,
    roots: &[NodeId],
    syntax: Syntax,
    leaf_name: &dyn Fn(&Leaf) -> String,
    share: bool,
) -> Emitted {
    // --- reachability and use counts -------------------------------------------
    let mut uses: HashMap<NodeId, usize> = HashMap::new();
    let mut seen: HashSet<NodeId> = HashSet::new();
    let mut stack: Vec<NodeId> = roots.to_vec();
    for &r in roots {
        *uses.entry(r).or_default() += 1;
    }
    while let Some(id) = stack.pop() {
        if !seen.insert(id) {
            continue;
        }
        for c in children(dag.node(id)) {
            *uses.entry(c).or_default() += 1;
            stack.push(c);
        }
    }
    let mut order: Vec<NodeId> = seen.iter().copied().collect();
    order.sort_unstable();

    // --- choose locals ----------------------------------------------------------
    let root_set: HashSet<NodeId> = roots.iter().copied().collect();
    let mut is_local: HashSet<NodeId> = HashSet::new();
    for &id in &order {
        let node = dag.node(id);
        let compound = !matches!(node, Node::Num(_) | Node::Leaf(_));
        if !compound {
            continue;
        }
        let n_uses = uses.get(&id).copied().unwrap_or(0);
        let call = matches!(node, Node::Call(..));
        if share && (n_uses >= 2 || (call && !root_set.contains(&id))) {
            is_local.insert(id);
        }
    }

    // --- names ----------------------------------------------------------------
    let mut taken: HashSet<String> = HashSet::new();
    let mut names: HashMap<NodeId, String> = HashMap::new();
    let mut leaves = Vec::new();
    for &id in &order {
        if let Node::Leaf(l) = dag.node(id) {
            let n = leaf_name(l);
            taken.insert(n.clone());
            names.insert(id, n);
            leaves.push(l.clone());
        }
    }
    let mut counter = 0usize;
    for &id in &order {
        if !is_local.contains(&id) {
            continue;
        }
        let base = match dag.names.get(&id) {
            Some(n) => n.clone(),
            None => {
                counter += 1;
                format!("t{counter}")
            }
        };
        let mut name = base.clone();
        let mut k = 2;
        while taken.contains(&name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        taken.insert(name.clone());
        names.insert(id, name);
    }

    // --- print ----------------------------------------------------------------
    // a run-time wrap's jet is computed to the highest order any of its parts here
    // needs (the runtime answers the other parts from its cache)
    let mut jet_orders: HashMap<Vec<NodeId>, u8> = HashMap::new();
    for &id in &order {
        if let Node::Call(Fun::WrapJet { part }, args) = dag.node(id) {
            let o = jet_orders.entry(args.clone()).or_default();
            *o = (*o).max(crate::dag::jet_order(*part));
        }
    }
    let mut p = Printer {
        dag,
        syntax,
        names: &names,
        is_local: &is_local,
        jet_orders: &jet_orders,
        ops: 0,
    };
    let local_index: HashMap<NodeId, usize> = order
        .iter()
        .filter(|id| is_local.contains(id))
        .enumerate()
        .map(|(i, &id)| (id, i))
        .collect();
    let mut locals = Vec::new();
    for &id in &order {
        if is_local.contains(&id) {
            let expr = p.expr(id, Prec::Top, true);
            let display = match syntax {
                Syntax::Latex => latex_name(&names[&id]),
                _ => names[&id].clone(),
            };
            locals.push(Stmt {
                name: display,
                expr,
                uses: local_refs(dag, id, &local_index),
            });
        }
    }
    let roots_txt = roots
        .iter()
        .map(|&r| p.expr(r, Prec::Top, !is_local.contains(&r)))
        .collect();
    let root_uses = roots
        .iter()
        .map(|&r| match local_index.get(&r) {
            Some(&i) => vec![i],
            None => local_refs(dag, r, &local_index),
        })
        .collect();
    Emitted {
        locals,
        roots: roots_txt,
        root_uses,
        leaves,
        ops: p.ops,
    }
}

/// The locals the printed expression of `id` reads: its children, through the
/// compound nodes that are written inline, down to locals.
fn local_refs(dag: &Dag, id: NodeId, local_index: &HashMap<NodeId, usize>) -> Vec<usize> {
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    let mut stack = children(dag.node(id));
    while let Some(c) = stack.pop() {
        if !seen.insert(c) {
            continue;
        }
        if let Some(&i) = local_index.get(&c) {
            out.push(i);
        } else {
            stack.extend(children(dag.node(c)));
        }
    }
    out.sort_unstable();
    out
}

pub fn children(node: &Node) -> Vec<NodeId> {
    match node {
        Node::Num(_) | Node::Leaf(_) => vec![],
        Node::Add(v) | Node::Mul(v) | Node::Call(_, v) => v.clone(),
        Node::Powi(b, _) => vec![*b],
        Node::Powf(b, e) => vec![*b, *e],
    }
}

#[derive(Clone, Copy, PartialEq, PartialOrd)]
enum Prec {
    Top,
    Sum,
    Product,
    Unary,
    Atom,
}

struct Printer<'a> {
    dag: &'a Dag,
    syntax: Syntax,
    names: &'a HashMap<NodeId, String>,
    is_local: &'a HashSet<NodeId>,
    jet_orders: &'a HashMap<Vec<NodeId>, u8>,
    ops: usize,
}

impl Printer<'_> {
    fn wrap(&self, s: String, inner: Prec, outer: Prec) -> String {
        if inner < outer {
            match self.syntax {
                Syntax::Latex => format!("\\left({s}\\right)"),
                _ => format!("({s})"),
            }
        } else {
            s
        }
    }

    fn number(&self, v: f64) -> String {
        match self.syntax {
            Syntax::Rust => {
                let s = format!("{v:?}");
                if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
                    s
                } else {
                    format!("{s}.0")
                }
            }
            _ => {
                if v.fract() == 0.0 && v.abs() < 1e15 {
                    format!("{}", v as i64)
                } else {
                    format!("{v}")
                }
            }
        }
    }

    /// The receiver of a method call (`x.cos()`): a number literal needs its type in
    /// Rust (`0.4_f64.cos()`), else inference cannot pick `f64`.
    fn receiver(&mut self, id: NodeId) -> String {
        match (self.syntax, self.dag.node(id).clone()) {
            (Syntax::Rust, Node::Num(b)) if self.named(id).is_none() => {
                let v = f64::from_bits(b);
                if v < 0.0 {
                    format!("(-{}_f64)", self.number(-v))
                } else {
                    format!("{}_f64", self.number(v))
                }
            }
            _ => self.expr(id, Prec::Atom, false),
        }
    }

    fn named(&self, id: NodeId) -> Option<String> {
        if matches!(self.dag.node(id), Node::Leaf(_)) || self.is_local.contains(&id) {
            let n = self.names[&id].clone();
            Some(match self.syntax {
                Syntax::Latex => latex_name(&n),
                _ => n,
            })
        } else {
            None
        }
    }

    /// Print node `id`; `define` = print its definition even if it is a local.
    fn expr(&mut self, id: NodeId, outer: Prec, define: bool) -> String {
        if !define {
            if let Some(n) = self.named(id) {
                return n;
            }
        }
        let (s, prec) = match self.dag.node(id).clone() {
            Node::Num(b) => {
                let v = f64::from_bits(b);
                if v < 0.0 {
                    (format!("-{}", self.number(-v)), Prec::Unary)
                } else {
                    (self.number(v), Prec::Atom)
                }
            }
            Node::Leaf(_) => (self.named(id).unwrap(), Prec::Atom),
            Node::Add(terms) => {
                let mut parts = Vec::with_capacity(terms.len());
                for (i, t) in terms.iter().enumerate() {
                    let (neg, mut body) = self.signed_term(*t);
                    // a negated term that itself starts with a minus: `-(-x)`, not `--x`
                    if neg && body.starts_with('-') {
                        body = format!("({body})");
                    }
                    if i == 0 {
                        parts.push(if neg { format!("-{body}") } else { body });
                    } else {
                        self.ops += 1;
                        parts.push(format!("{}{body}", if neg { " - " } else { " + " }));
                    }
                }
                if self.syntax == Syntax::Rust && parts.len() > LONG_SUM {
                    // parenthesized where a sum would be (not where it is assigned)
                    (long_sum(&parts), Prec::Sum)
                } else {
                    (parts.concat(), Prec::Sum)
                }
            }
            Node::Mul(_) => {
                let (neg, body) = self.signed_body(id);
                let coefficient_first = body.starts_with(|c: char| c.is_ascii_digit());
                if neg && coefficient_first {
                    // the sign goes on the coefficient: `-2.0 * x` (a literal), no negation
                    (format!("-{body}"), Prec::Product)
                } else if neg {
                    self.ops += 1;
                    (
                        format!("-{}", self.wrap(body, Prec::Product, Prec::Unary)),
                        Prec::Unary,
                    )
                } else {
                    (body, Prec::Product)
                }
            }
            Node::Powi(b, e) => self.power(b, e),
            Node::Powf(b, e) => {
                self.ops += 1;
                let base = self.receiver(b);
                match self.dag.as_num(e) {
                    Some(v) if v == 0.5 => match self.syntax {
                        Syntax::Rust => (format!("{base}.sqrt()"), Prec::Atom),
                        Syntax::Text => (
                            format!("sqrt({})", self.expr(b, Prec::Top, false)),
                            Prec::Atom,
                        ),
                        Syntax::Latex => (
                            format!("\\sqrt{{{}}}", self.expr(b, Prec::Top, false)),
                            Prec::Atom,
                        ),
                    },
                    _ => {
                        let ex = self.expr(e, Prec::Top, false);
                        match self.syntax {
                            Syntax::Rust => (format!("{base}.powf({ex})"), Prec::Atom),
                            Syntax::Text => (format!("{base}^({ex})"), Prec::Atom),
                            Syntax::Latex => (format!("{{{base}}}^{{{ex}}}"), Prec::Atom),
                        }
                    }
                }
            }
            Node::Call(f, args) => {
                self.ops += 1;
                match (self.syntax, f) {
                    (syntax, Fun::Spline { id, order }) => {
                        let a = self.expr(args[0], Prec::Top, false);
                        let s = match syntax {
                            // the model's table of splines (`SPLINES`, in its header)
                            Syntax::Rust => format!("SPLINES[{id}].at({a}, {order})"),
                            Syntax::Text => {
                                format!("spline{}{}({a})", id + 1, "'".repeat(order as usize))
                            }
                            Syntax::Latex => {
                                let d = "'".repeat(order as usize);
                                format!("S_{{{}}}{d}\\left({a}\\right)", id + 1)
                            }
                        };
                        (s, Prec::Atom)
                    }
                    (
                        syntax,
                        f @ (Fun::WrapJet { .. } | Fun::PathJet { .. } | Fun::PathTangent { .. }),
                    ) => {
                        // a run-time wrap's call: (Rust, text, LaTeX) forms of its arguments
                        let a = args
                            .iter()
                            .map(|&x| self.expr(x, Prec::Top, false))
                            .collect::<Vec<String>>()
                            .join(", ");
                        let (rust, text, latex) = match f {
                            Fun::WrapJet { part } => {
                                let order = self.jet_orders.get(&args).copied().unwrap_or(2);
                                (
                                    format!("ellipsoid_jet(&[{a}], {order})[{part}]"),
                                    format!("ellipsoid_wrap{part}({a})"),
                                    format!("\\mathcal{{W}}_{{{part}}}\\left({a}\\right)"),
                                )
                            }
                            Fun::PathJet { path, part } => (
                                format!("path_jet(&WRAP_PATHS[{path}], &[{a}])[{part}]"),
                                format!("wrap_path{path}_{part}({a})"),
                                format!("\\mathcal{{P}}_{{{path},{part}}}\\left({a}\\right)"),
                            ),
                            Fun::PathTangent { path } => (
                                format!("path_tangent(&WRAP_PATHS[{path}], &[{a}])[1]"),
                                format!("wrap_path{path}_tangent({a})"),
                                format!("\\mathcal{{P}}'_{{{path}}}\\left({a}\\right)"),
                            ),
                            _ => unreachable!("a run-time wrap's function"),
                        };
                        let s = match syntax {
                            Syntax::Rust => rust,
                            Syntax::Text => text,
                            Syntax::Latex => latex,
                        };
                        (s, Prec::Atom)
                    }
                    (syntax, Fun::Select) => {
                        let c = self.expr(args[0], Prec::Top, false);
                        let a = self.expr(args[1], Prec::Top, false);
                        let b = self.expr(args[2], Prec::Top, false);
                        // an `if` binds loosest: parenthesised wherever it is an operand
                        if syntax == Syntax::Rust {
                            let s = format!("if {c} > 0.0 {{ {a} }} else {{ {b} }}");
                            return self.wrap(s, Prec::Top, outer);
                        }
                        let s = match syntax {
                            Syntax::Rust => unreachable!(),
                            Syntax::Text => format!("select({c} > 0, {a}, {b})"),
                            Syntax::Latex => format!(
                                "\\begin{{cases}} {a} & {c} > 0 \\\\ {b} & \\text{{otherwise}} \\end{{cases}}"
                            ),
                        };
                        (s, Prec::Atom)
                    }
                    (Syntax::Rust, Fun::Atan2) => {
                        let y = self.receiver(args[0]);
                        let x = self.expr(args[1], Prec::Top, false);
                        (format!("{y}.atan2({x})"), Prec::Atom)
                    }
                    (Syntax::Rust, _) => {
                        let a = self.receiver(args[0]);
                        (format!("{a}.{}()", f.rust_method()), Prec::Atom)
                    }
                    (Syntax::Text, _) => {
                        let a: Vec<String> = args
                            .iter()
                            .map(|&x| self.expr(x, Prec::Top, false))
                            .collect();
                        (format!("{}({})", text_fun(f), a.join(", ")), Prec::Atom)
                    }
                    (Syntax::Latex, _) => {
                        let a: Vec<String> = args
                            .iter()
                            .map(|&x| self.expr(x, Prec::Top, false))
                            .collect();
                        (
                            format!("{}\\left({}\\right)", f.latex(), a.join(", ")),
                            Prec::Atom,
                        )
                    }
                }
            }
        };
        self.wrap(s, prec, outer)
    }

    fn power(&mut self, b: NodeId, e: i32) -> (String, Prec) {
        let base = if self.syntax == Syntax::Rust {
            self.receiver(b)
        } else {
            self.expr(b, Prec::Atom, false)
        };
        let n = e.unsigned_abs();
        let pos = match self.syntax {
            Syntax::Rust => {
                if n == 1 {
                    base.clone()
                } else if n == 2 && self.named(b).is_some() {
                    self.ops += 1;
                    format!("{base} * {base}")
                } else {
                    self.ops += (n as usize).saturating_sub(1).max(1);
                    format!("{base}.powi({n})")
                }
            }
            Syntax::Text => {
                self.ops += (n as usize).saturating_sub(1);
                if n == 1 {
                    base.clone()
                } else {
                    format!("{base}^{n}")
                }
            }
            Syntax::Latex => {
                if n == 1 {
                    base.clone()
                } else {
                    format!("{{{base}}}^{{{n}}}")
                }
            }
        };
        if e < 0 {
            self.ops += 1;
            let one = self.number(1.0);
            match self.syntax {
                Syntax::Latex => (format!("\\frac{{1}}{{{pos}}}"), Prec::Atom),
                _ => {
                    // the denominator needs parentheses unless it is one term
                    let den = match (self.syntax, n) {
                        (_, 1) => base,
                        (Syntax::Rust, 2) if self.named(b).is_some() => format!("({pos})"),
                        (Syntax::Rust, _) => pos,
                        _ => format!("({pos})"),
                    };
                    (format!("{one} / {den}"), Prec::Product)
                }
            }
        } else {
            let prec = if pos.contains(" * ") {
                Prec::Product
            } else {
                Prec::Atom
            };
            (pos, prec)
        }
    }

    /// A term of a sum: (is negative, text of its absolute value).
    fn signed_term(&mut self, id: NodeId) -> (bool, String) {
        if self.is_local.contains(&id) {
            return (false, self.expr(id, Prec::Product, false));
        }
        self.signed_body(id)
    }

    /// Sign and absolute-value text of a node's own definition.
    fn signed_body(&mut self, id: NodeId) -> (bool, String) {
        {
            match self.dag.node(id).clone() {
                Node::Num(b) => {
                    let v = f64::from_bits(b);
                    return (v < 0.0, self.number(v.abs()));
                }
                Node::Mul(factors) => {
                    let mut coef = 1.0;
                    let mut num = Vec::new();
                    let mut den = Vec::new();
                    for f in factors {
                        match self.dag.node(f) {
                            Node::Num(b) => coef *= f64::from_bits(*b),
                            Node::Powi(b, e) if *e < 0 && !self.is_local.contains(&f) => {
                                den.push((*b, -*e))
                            }
                            _ => num.push(f),
                        }
                    }
                    let neg = coef < 0.0;
                    let c = coef.abs();
                    let mut parts: Vec<String> = Vec::new();
                    if c != 1.0 || num.is_empty() {
                        parts.push(self.number(c));
                    }
                    for f in &num {
                        parts.push(self.expr(*f, Prec::Product, false));
                    }
                    self.ops += parts.len().saturating_sub(1);
                    let sep = match self.syntax {
                        Syntax::Latex => " ",
                        _ => " * ",
                    };
                    let mut s = parts.join(sep);
                    if !den.is_empty() {
                        let mut dparts = Vec::new();
                        for (b, e) in den {
                            if e == 1 {
                                dparts.push(self.expr(b, Prec::Unary, false));
                            } else {
                                let (p, _) = self.power(b, e);
                                dparts.push(p);
                            }
                        }
                        self.ops += dparts.len();
                        match self.syntax {
                            Syntax::Latex => s = format!("\\frac{{{s}}}{{{}}}", dparts.join(" ")),
                            _ => {
                                for d in dparts {
                                    let d = if d.contains(' ') { format!("({d})") } else { d };
                                    let _ = write!(s, " / {d}");
                                }
                            }
                        }
                    }
                    return (neg, s);
                }
                _ => {}
            }
        }
        (false, self.expr(id, Prec::Product, false))
    }
}

/// Terms of a sum written in one expression at most; a longer sum is a block of
/// statements that add `LONG_SUM` terms each.  rustc recurses into a chain of binary
/// operators: a load of 10,000 terms written as one expression overflowed its stack.
const LONG_SUM: usize = 64;

/// `parts` (the first term, then each later one with its ` + ` or ` - `) as a block
/// that adds them in the same order, `LONG_SUM` to a statement, a statement a line:
/// the same value to the bit as the one expression.
fn long_sum(parts: &[String]) -> String {
    let mut out = String::from("{\n        let mut __sum = ");
    for (k, chunk) in parts.chunks(LONG_SUM).enumerate() {
        if k > 0 {
            out.push_str(";\n        __sum = __sum");
        }
        out.push_str(&chunk.concat());
    }
    out.push_str(";\n        __sum\n    }");
    out
}

fn text_fun(f: Fun) -> &'static str {
    match f {
        Fun::Sign => "sign",
        _ => f.rust_method(),
    }
}

const GREEK: &[&str] = &[
    "alpha", "beta", "gamma", "delta", "epsilon", "theta", "kappa", "lambda", "mu", "nu", "xi",
    "pi", "rho", "sigma", "tau", "phi", "chi", "psi", "omega", "Gamma", "Delta", "Theta", "Phi",
    "Psi", "Omega",
];

/// `phi1_dot` -> `\dot{\phi}_{1}`, `m2` -> `m_{2}`, `x_forearm` -> `x_{forearm}`.
pub fn latex_name(name: &str) -> String {
    let (base, dot) = match name.strip_suffix("_dot") {
        Some(b) => (b, true),
        None => (name, false),
    };
    let split = base.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    let (head, digits) = base.split_at(split);
    let (head, sub) = match (digits.is_empty(), head.split_once('_')) {
        (true, Some((h, s))) => (h, s.replace('_', ",")),
        _ => (head, digits.to_string()),
    };
    let head = if GREEK.contains(&head) {
        format!("\\{head}")
    } else if head.len() > 1 {
        format!("\\mathrm{{{head}}}")
    } else {
        head.to_string()
    };
    let head = if dot {
        format!("\\dot{{{head}}}")
    } else {
        head
    };
    if sub.is_empty() {
        head
    } else {
        format!("{head}_{{{}}}", sub.replace('_', "\\_"))
    }
}
