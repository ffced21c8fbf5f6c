//! Lowering of Symbolica atoms into the emitter's hash-consed graph.  Quantity
//! symbols are lowered once each (memoised) and keep their readable names.

use crate::dag::{Dag, Fun, Node, NodeId};
use crate::tape::{Rule, Tape};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomView, Symbol};
use symbolica::coefficient::CoefficientView;

pub struct Lowerer<'t> {
    pub tape: &'t Tape,
    pub dag: Dag,
    memo: HashMap<usize, NodeId>,
    /// take common factors out of sums ([`Lowerer::sum`])
    pub factor: bool,
    /// each tape path's entry in the table of descriptions (`dag.paths`): a path the
    /// tape holds twice (a muscle's, again on the reactions' kinematics) is one entry
    path_entry: Vec<u16>,
}

impl<'t> Lowerer<'t> {
    pub fn new(tape: &'t Tape) -> Self {
        let mut dag = Dag::default();
        dag.splines = tape.splines.clone();
        let mut path_entry = Vec::new();
        for p in &tape.paths {
            let k = match dag.paths.iter().position(|q| *q == p.info) {
                Some(k) => k,
                None => {
                    dag.paths.push(p.info.clone());
                    dag.paths.len() - 1
                }
            };
            path_entry.push(k as u16);
        }
        Lowerer {
            tape,
            dag,
            memo: HashMap::new(),
            factor: false,
            path_entry,
        }
    }

    /// A lowerer that factors sums (see [`Lowerer::sum`]).
    pub fn factoring(tape: &'t Tape) -> Self {
        Lowerer {
            factor: true,
            ..Lowerer::new(tape)
        }
    }

    /// A sum, with common factors taken out greedily when factoring (a multivariate
    /// Horner scheme): `a b + a c + d` becomes `a (b + c) + d`, saving one
    /// multiplication per extra term of each group.  Symbolica keeps sums expanded,
    /// and expanded sums repeat factors such as `g`, `l1 d2` or a sine across terms.
    fn sum(&mut self, terms: Vec<NodeId>) -> NodeId {
        if !self.factor || terms.len() < 2 {
            return self.dag.intern(Node::Add(terms));
        }
        let factors: Vec<Vec<NodeId>> = terms
            .iter()
            .map(|&t| match self.dag.node(t) {
                Node::Mul(f) => f.clone(),
                _ => vec![t],
            })
            .collect();
        // in how many terms each non-numeric factor occurs
        let mut count: HashMap<NodeId, usize> = HashMap::new();
        for f in &factors {
            let mut seen: Vec<NodeId> = f
                .iter()
                .copied()
                .filter(|&x| self.dag.as_num(x).is_none())
                .collect();
            seen.sort_unstable();
            seen.dedup();
            for x in seen {
                *count.entry(x).or_default() += 1;
            }
        }
        // the most frequent factor; ties to the lowest id, so builds are reproducible
        let best = count
            .iter()
            .filter(|(_, &c)| c >= 2)
            .max_by(|a, b| a.1.cmp(b.1).then(b.0.cmp(a.0)))
            .map(|(&x, _)| x);
        let Some(best) = best else {
            return self.dag.intern(Node::Add(terms));
        };
        let mut quotients = Vec::new();
        let mut rest = Vec::new();
        for (t, f) in terms.iter().zip(&factors) {
            match f.iter().position(|&x| x == best) {
                Some(i) => {
                    let mut q = f.clone();
                    q.remove(i);
                    quotients.push(match q.len() {
                        0 => self.dag.num(1.0),
                        1 => q[0],
                        _ => self.dag.intern(Node::Mul(q)),
                    });
                }
                None => rest.push(*t),
            }
        }
        let inner = self.sum(quotients);
        let mut pair = vec![best, inner];
        pair.sort_unstable();
        let grouped = self.dag.intern(Node::Mul(pair));
        if rest.is_empty() {
            return grouped;
        }
        rest.push(grouped);
        self.sum(rest)
    }

    pub fn lower(&mut self, a: &Atom) -> NodeId {
        self.view(a.as_view())
    }

    fn quantity(&mut self, qi: usize) -> NodeId {
        if let Some(&id) = self.memo.get(&qi) {
            return id;
        }
        let q = &self.tape.quantities[qi];
        let id = match &q.rule {
            Some(Rule::Cos { angle, .. }) => {
                let a = self.lower(angle);
                self.dag.intern(Node::Call(Fun::Cos, vec![a]))
            }
            Some(Rule::Sin { angle, .. }) => {
                let a = self.lower(angle);
                self.dag.intern(Node::Call(Fun::Sin, vec![a]))
            }
            Some(Rule::Abs { arg, .. }) => {
                let a = self.lower(arg);
                self.dag.intern(Node::Call(Fun::Abs, vec![a]))
            }
            Some(Rule::Constant) => {
                // the only constant-rule quantity is sign(arg)
                let arg = match q.expr.as_view() {
                    AtomView::Fun(f) => f
                        .iter()
                        .next()
                        .map(|x| x.to_owned())
                        .expect("sign has an argument"),
                    _ => unreachable!("sign quantity is a function"),
                };
                let a = self.lower(&arg);
                self.dag.intern(Node::Call(Fun::Sign, vec![a]))
            }
            Some(Rule::Atan2 { y, x }) => {
                let (y, x) = (self.lower(y), self.lower(x));
                self.dag.intern(Node::Call(Fun::Atan2, vec![y, x]))
            }
            Some(Rule::Select { cond, a, b }) => {
                let (c, a, b) = (self.lower(cond), self.lower(a), self.lower(b));
                self.dag.intern(Node::Call(Fun::Select, vec![c, a, b]))
            }
            Some(Rule::Spline { id, order, arg }) => {
                let a = self.lower(arg);
                let f = Fun::Spline {
                    id: *id as u32,
                    order: *order,
                };
                self.dag.intern(Node::Call(f, vec![a]))
            }
            Some(Rule::Jet { part, args }) => {
                let a: Vec<NodeId> = args.iter().map(|x| self.lower(x)).collect();
                self.dag.intern(Node::Call(Fun::WrapJet { part: *part }, a))
            }
            Some(Rule::PathJet { path, part, args }) => {
                let a: Vec<NodeId> = args.iter().map(|x| self.lower(x)).collect();
                let f = Fun::PathJet {
                    path: self.path_entry[*path],
                    part: *part,
                };
                self.dag.intern(Node::Call(f, a))
            }
            Some(Rule::PathTangent { path, args }) => {
                let a: Vec<NodeId> = args.iter().map(|x| self.lower(x)).collect();
                let f = Fun::PathTangent {
                    path: self.path_entry[*path],
                };
                self.dag.intern(Node::Call(f, a))
            }
            None | Some(Rule::Invariant) => {
                let e = q.expr.clone();
                self.lower(&e)
            }
        };
        let name = sanitize(&self.tape.quantities[qi].name);
        // an alias (`Tape::alias`) is its expression's node and keeps its name
        if !name.is_empty() {
            self.dag.name(id, &name);
        }
        self.memo.insert(qi, id);
        id
    }

    fn symbol(&mut self, s: Symbol) -> NodeId {
        if let Some(l) = self.tape.leaves.get(&s) {
            return self.dag.leaf(l.clone());
        }
        if let Some(&qi) = self.tape.by_symbol.get(&s) {
            return self.quantity(qi);
        }
        panic!(
            "symbol {} is neither a leaf nor a quantity of the model",
            s.get_name()
        );
    }

    fn view(&mut self, v: AtomView) -> NodeId {
        match v {
            AtomView::Num(n) => {
                let x = match n.get_coeff_view() {
                    CoefficientView::Natural(num, den, _, _) => num as f64 / den as f64,
                    // a rational too large for i64 (e.g. a spline coefficient times a
                    // power of two): its numerator over its denominator, each as f64
                    _ => {
                        let text = v.to_string();
                        let parse = |t: &str| t.trim().parse::<f64>().ok();
                        match text.split_once('/') {
                            Some((a, b)) => parse(a).zip(parse(b)).map(|(a, b)| a / b),
                            None => parse(&text),
                        }
                        .unwrap_or_else(|| panic!("number {v} has no f64 form"))
                    }
                };
                self.dag.num(x)
            }
            AtomView::Var(s) => self.symbol(s.get_symbol()),
            AtomView::Fun(f) => {
                let s = f.get_symbol();
                let fun = if s == Symbol::COS {
                    Fun::Cos
                } else if s == Symbol::SIN {
                    Fun::Sin
                } else if s == Symbol::EXP {
                    Fun::Exp
                } else if s == Symbol::LOG {
                    Fun::Ln
                } else {
                    // inlined rule quantities (the fully substituted form of small models)
                    match s.get_name().rsplit("::").next().unwrap_or("") {
                        "abs" | "bm_abs" => Fun::Abs,
                        "atan2" | "bm_atan2" => Fun::Atan2,
                        "bm_sign" => Fun::Sign,
                        "bm_select" => Fun::Select,
                        "bm_spline" => {
                            // (spline, order, argument): the first two are its table's keys
                            let a: Vec<AtomView> = f.iter().collect();
                            let int = |v: AtomView| match v {
                                AtomView::Num(n) => match n.get_coeff_view() {
                                    CoefficientView::Natural(k, 1, _, _) => k,
                                    _ => unreachable!("a spline's index is an integer"),
                                },
                                _ => unreachable!("a spline's index is a number"),
                            };
                            let f = Fun::Spline {
                                id: int(a[0]) as u32,
                                order: int(a[1]) as u8,
                            };
                            let arg = self.view(a[2]);
                            return self.dag.intern(Node::Call(f, vec![arg]));
                        }
                        "bm_wrapjet" => {
                            // (part, arguments...)
                            let a: Vec<AtomView> = f.iter().collect();
                            let part = match a[0] {
                                AtomView::Num(n) => match n.get_coeff_view() {
                                    CoefficientView::Natural(k, 1, _, _) => k as u8,
                                    _ => unreachable!("a jet's part is an integer"),
                                },
                                _ => unreachable!("a jet's part is a number"),
                            };
                            let args: Vec<NodeId> = a[1..].iter().map(|x| self.view(*x)).collect();
                            return self.dag.intern(Node::Call(Fun::WrapJet { part }, args));
                        }
                        "bm_pathjet" | "bm_pathtangent" => {
                            // (path, [part,] arguments...)
                            let a: Vec<AtomView> = f.iter().collect();
                            let int = |v: AtomView| match v {
                                AtomView::Num(n) => match n.get_coeff_view() {
                                    CoefficientView::Natural(k, 1, _, _) => k,
                                    _ => unreachable!("a path's index is an integer"),
                                },
                                _ => unreachable!("a path's index is a number"),
                            };
                            let path = self.path_entry[int(a[0]) as usize];
                            let (fun, from) = if s.get_name().ends_with("bm_pathjet") {
                                let part = int(a[1]) as u8;
                                (Fun::PathJet { path, part }, 2)
                            } else {
                                (Fun::PathTangent { path }, 1)
                            };
                            let args: Vec<NodeId> =
                                a[from..].iter().map(|x| self.view(*x)).collect();
                            return self.dag.intern(Node::Call(fun, args));
                        }
                        other => panic!("function {other} has no Rust form"),
                    }
                };
                let args: Vec<NodeId> = f.iter().map(|a| self.view(a)).collect();
                self.dag.intern(Node::Call(fun, args))
            }
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                // Symbolica writes exp(x) of a sum as 𝑒^x when it expands
                if let AtomView::Var(v) = b {
                    if v.get_symbol().get_name().ends_with('𝑒') {
                        let ex = self.view(e);
                        return self.dag.intern(Node::Call(Fun::Exp, vec![ex]));
                    }
                }
                let base = self.view(b);
                if let AtomView::Num(n) = e {
                    if let CoefficientView::Natural(num, 1, _, _) = n.get_coeff_view() {
                        if num.abs() <= i32::MAX as i64 {
                            return self.dag.intern(Node::Powi(base, num as i32));
                        }
                    }
                }
                let ex = self.view(e);
                self.dag.intern(Node::Powf(base, ex))
            }
            AtomView::Mul(m) => {
                let f: Vec<NodeId> = m.iter().map(|a| self.view(a)).collect();
                self.dag.intern(Node::Mul(f))
            }
            AtomView::Add(a) => {
                let t: Vec<NodeId> = a.iter().map(|x| self.view(x)).collect();
                self.sum(t)
            }
        }
    }
}

/// A Rust identifier from a quantity name (`x_forearm.com` -> `x_forearm_com`).
pub fn sanitize(name: &str) -> String {
    let mut s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s
}
