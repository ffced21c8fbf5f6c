//! The derivation tape: named intermediate quantities and differentiation through
//! them by the chain rule (forward mode).
//!
//! Expanding multibody kinematics into single expressions grows exponentially with
//! the number of links; Autolev and SD/FAST instead name each body's positions,
//! velocities and partial velocities as they are built outward along the tree.  The
//! tape does the same with Symbolica: a quantity is a fresh symbol standing for an
//! expression in earlier symbols.  Symbolica differentiates each small expression
//! (treating quantity symbols as independent), and the tape adds the chain-rule terms
//! `d e/d s * D(s)` for every quantity `s` that appears, memoising `D(s)` per
//! direction so each derivative of each quantity is derived once.

use crate::dag::Leaf;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, AtomView, FunctionBuilder, Symbol};
use symbolica::{function, symbol};

/// How a quantity differentiates when its expression is not left to Symbolica.
#[derive(Clone)]
pub enum Rule {
    /// cos(angle), with `sin` the symbol of sin(angle)
    Cos { angle: Atom, sin: Atom },
    /// sin(angle), with `cos` the symbol of cos(angle)
    Sin { angle: Atom, cos: Atom },
    /// |arg|; derivative sign(arg) * D(arg)
    Abs { arg: Atom, sign: Atom },
    /// piecewise constant (sign): derivative zero
    Constant,
    /// atan2(y, x)
    Atan2 { y: Atom, x: Atom },
    /// the derivative of order `order` of spline `id` (of [`Tape::splines`]) at `arg`;
    /// its derivative is the next order's times `D(arg)` (zero past the cubic's third)
    Spline { id: usize, order: u8, arg: Atom },
    /// `select(cond, a, b)`: `a` where `cond > 0`, else `b`; its derivative is the
    /// same switch of the branches' derivatives (the switch itself is a jump)
    Select { cond: Atom, a: Atom, b: Atom },
    /// part `part` of a run-time wrap's jet of `args` (radii, side, first end, second
    /// end: `biomotion_runtime::wrapping`); its derivative is the jet's next parts
    /// times the ends' derivatives
    Jet { part: u8, args: Vec<Atom> },
    /// part `part` of the run-time jet of path `path` (of [`Tape::paths`]) over several
    /// surfaces, a jet in the path's coordinates, of `args` (the path's sizes and
    /// inputs, with their derivatives as far as the part's order needs); its
    /// derivative is the jet's next parts times the coordinates' derivatives
    PathJet {
        path: usize,
        part: u8,
        args: Vec<Atom>,
    },
    /// the derivative of path `path`'s length along a variation of its inputs that
    /// is not the coordinates' (`args`: sizes, inputs, the inputs' variations); not
    /// differentiated further
    PathTangent { path: usize, args: Vec<Atom> },
    /// a quantity the motion keeps constant (a quaternion's squared length, which
    /// `q' = q (x) [0, omega] / 2` keeps for any `q`): zero derivative along time,
    /// the definition's derivative in every other direction
    Invariant,
}

#[derive(Clone)]
pub struct Quantity {
    /// readable name, used for locals in the generated code and in equations
    pub name: String,
    pub symbol: Symbol,
    pub expr: Atom,
    pub rule: Option<Rule>,
}

/// A direction of differentiation: the derivative of each leaf symbol (absent = 0).
pub struct Dir {
    pub key: String,
    pub seeds: HashMap<Symbol, Atom>,
    /// a time derivative along the motion (where [`Rule::Invariant`] quantities stay)
    pub along_motion: bool,
}

/// A path over several surfaces computed at run time: its description, the
/// coordinates its jet is in, and its arguments: sizes and inputs (`values`), the
/// inputs' derivatives in the coordinates (input by input) and their second
/// derivatives (upper triangle, input by input).
pub struct PathJet {
    /// the description the generated code holds (`WRAP_PATHS`)
    pub info: crate::dag::PathInfo,
    pub coords: Vec<Atom>,
    pub sizes: usize,
    pub values: Vec<Atom>,
    pub grads: Vec<Atom>,
    pub hessians: Vec<Atom>,
}

impl PathJet {
    /// The arguments a part of order `order` reads.
    fn args(&self, order: u8) -> Vec<Atom> {
        let mut a = self.values.clone();
        if order >= 1 {
            a.extend(self.grads.iter().cloned());
        }
        if order >= 2 {
            a.extend(self.hessians.iter().cloned());
        }
        a
    }
}

pub struct Tape {
    pub quantities: Vec<Quantity>,
    pub by_symbol: HashMap<Symbol, usize>,
    pub leaves: HashMap<Symbol, Leaf>,
    memo: HashMap<(usize, String), Atom>,
    /// the splines' knots `(x, y)` the quantities of [`Rule::Spline`] read, each once
    pub splines: Vec<(Vec<f64>, Vec<f64>)>,
    /// spline quantities by (spline, order, argument), so each is evaluated once
    spline_memo: HashMap<(usize, u8, String), Atom>,
    /// jet parts by (part, arguments), with the name of their wrap
    jet_memo: HashMap<(u8, String), Atom>,
    jet_names: HashMap<String, String>,
    /// the paths over several surfaces the quantities of [`Rule::PathJet`] read
    pub paths: Vec<PathJet>,
    path_memo: HashMap<(usize, u8), Atom>,
    counter: usize,
    prefix: String,
}

impl Tape {
    pub fn new(prefix: &str) -> Tape {
        Tape {
            quantities: Vec::new(),
            by_symbol: HashMap::new(),
            leaves: HashMap::new(),
            memo: HashMap::new(),
            splines: Vec::new(),
            spline_memo: HashMap::new(),
            jet_memo: HashMap::new(),
            jet_names: HashMap::new(),
            paths: Vec::new(),
            path_memo: HashMap::new(),
            counter: 0,
            prefix: prefix.to_string(),
        }
    }

    /// A leaf symbol (parameter, coordinate, ...).
    pub fn leaf(&mut self, tag: &str, leaf: Leaf) -> Atom {
        let name = format!("{}{}", self.prefix, tag);
        let s = symbol!(&name);
        self.leaves.insert(s, leaf);
        Atom::var(s)
    }

    fn fresh(&mut self) -> Symbol {
        self.counter += 1;
        let name = format!("{}q{}", self.prefix, self.counter);
        symbol!(&name)
    }

    /// Name `expr` as a quantity, unless it is so small that naming it would only
    /// hide it from simplification (numbers, symbols, short products).
    pub fn define(&mut self, name: &str, expr: Atom) -> Atom {
        if is_small(expr.as_view()) {
            // a switch defined under a name takes it (`F_SEE_vastus`, not `select`)
            if let AtomView::Var(v) = expr.as_view() {
                if let Some(&qi) = self.by_symbol.get(&v.get_symbol()) {
                    if self.quantities[qi].name == "select" {
                        self.quantities[qi].name = name.to_string();
                    }
                }
            }
            return expr;
        }
        self.push(name, expr, None)
    }

    /// `expr` as a symbol of its own even when it is small, unnamed in the generated
    /// code (it is `expr` there): a direction may seed its derivative directly, which
    /// stops the chain rule at it (the reactions' virtual displacements of points).
    pub fn alias(&mut self, expr: Atom) -> Atom {
        self.push("", expr, None)
    }

    /// Name `expr` as a quantity the motion keeps constant ([`Rule::Invariant`]).
    pub fn invariant(&mut self, name: &str, expr: Atom) -> Atom {
        self.push(name, expr, Some(Rule::Invariant))
    }

    fn push(&mut self, name: &str, expr: Atom, rule: Option<Rule>) -> Atom {
        let s = self.fresh();
        self.by_symbol.insert(s, self.quantities.len());
        self.quantities.push(Quantity {
            name: name.to_string(),
            symbol: s,
            expr,
            rule,
        });
        Atom::var(s)
    }

    /// cos and sin of an angle, as named quantities with their own derivative rules.
    pub fn trig(&mut self, name: &str, angle: &Atom) -> (Atom, Atom) {
        if angle.is_zero() {
            return (Atom::num(1), Atom::num(0));
        }
        let c_sym = self.fresh();
        let s_sym = self.fresh();
        let (c, s) = (Atom::var(c_sym), Atom::var(s_sym));
        let c_expr = function!(Symbol::COS, angle.clone());
        let s_expr = function!(Symbol::SIN, angle.clone());
        self.by_symbol.insert(c_sym, self.quantities.len());
        self.quantities.push(Quantity {
            name: format!("cos_{name}"),
            symbol: c_sym,
            expr: c_expr,
            rule: Some(Rule::Cos {
                angle: angle.clone(),
                sin: s.clone(),
            }),
        });
        self.by_symbol.insert(s_sym, self.quantities.len());
        self.quantities.push(Quantity {
            name: format!("sin_{name}"),
            symbol: s_sym,
            expr: s_expr,
            rule: Some(Rule::Sin {
                angle: angle.clone(),
                cos: c.clone(),
            }),
        });
        (c, s)
    }

    /// sign(arg) as a quantity of zero derivative (a switch).
    pub fn sign(&mut self, arg: Atom) -> Atom {
        self.push(
            "sign",
            function!(symbol!("bm_sign"), arg),
            Some(Rule::Constant),
        )
    }

    /// |arg| as a quantity differentiated through sign(arg).
    pub fn abs(&mut self, arg: Atom) -> Atom {
        let sign = self.sign(arg.clone());
        self.push(
            "abs",
            function!(symbol!("bm_abs"), arg.clone()),
            Some(Rule::Abs { arg, sign }),
        )
    }

    /// The spline through the knots `(x, y)` at `arg` (OpenSim's SimmSpline), a
    /// quantity the generated code evaluates from the spline's table.
    pub fn spline(&mut self, x: &[f64], y: &[f64], arg: Atom) -> Atom {
        let id = match self.splines.iter().position(|(a, b)| a == x && b == y) {
            Some(i) => i,
            None => {
                self.splines.push((x.to_vec(), y.to_vec()));
                self.splines.len() - 1
            }
        };
        self.spline_at(id, 0, arg)
    }

    /// Derivative `order` of spline `id` at `arg`, named once per argument.
    fn spline_at(&mut self, id: usize, order: u8, arg: Atom) -> Atom {
        if order > 3 {
            return Atom::num(0);
        }
        let key = (id, order, arg.to_string());
        if let Some(a) = self.spline_memo.get(&key) {
            return a.clone();
        }
        let e = function!(
            symbol!("bm_spline"),
            Atom::num(id as i64),
            Atom::num(i64::from(order)),
            arg.clone()
        );
        let name = format!("spline{}{}", id + 1, "_d".repeat(order as usize));
        let a = self.push(&name, e, Some(Rule::Spline { id, order, arg }));
        self.spline_memo.insert(key, a.clone());
        a
    }

    /// `a` where `cond > 0`, else `b`, as a quantity (a piecewise definition's switch).
    /// A numeric condition chooses now; equal branches need no switch.
    pub fn select(&mut self, cond: Atom, a: Atom, b: Atom) -> Atom {
        if let Some(c) = number(&cond) {
            return if c > 0.0 { a } else { b };
        }
        if a == b {
            return a;
        }
        let e = function!(symbol!("bm_select"), cond.clone(), a.clone(), b.clone());
        self.push("select", e, Some(Rule::Select { cond, a, b }))
    }

    /// `min(a, b)` (`min`) or `max(a, b)` as a switch.  Where the two are equal the
    /// value is either's, but the derivative is the branch's in force: a tie takes
    /// the side of the argument that is not a number, so a coordinate clamped to its
    /// range (`max(min(q, hi), lo)`, OpenSim's MovingPathPoint) moves with `q` at
    /// either end of the range, as it does inside.
    pub fn extremum(&mut self, a: Atom, b: Atom, min: bool) -> Atom {
        // `varying` wins the tie: it is the branch taken where the condition is not > 0
        let (fixed, varying) = if matches!(b.as_view(), AtomView::Num(_)) {
            (b, a)
        } else {
            (a, b)
        };
        // min: the fixed one where varying - fixed > 0; max: where fixed - varying > 0
        let cond = if min {
            varying.clone() - fixed.clone()
        } else {
            fixed.clone() - varying.clone()
        };
        self.select(cond, fixed, varying)
    }

    /// The unit step, 1 where `x >= 0` (either zero) and 0 where `x < 0`, as a
    /// switch (derivative zero): a conditional path point is on its path at both
    /// ends of its range, as OpenSim's `ConditionalPathPoint::isActive` has it.
    pub fn step(&mut self, x: Atom) -> Atom {
        self.select(-x, Atom::num(0), Atom::num(1))
    }

    /// The length of a piece wrapped at run time (part 0 of its jet, see [`Rule::Jet`])
    /// and its flags (`+-1`): the piece wraps, both ends are outside.  `name` names
    /// the quantities (`L_name`, `dL_name_d1`, ...).
    pub fn wrap_jet(&mut self, name: &str, args: Vec<Atom>) -> (Atom, Atom, Atom) {
        use biomotion_runtime::wrapping::{OUTSIDE_PART, WRAPS_PART};
        self.jet_names
            .entry(jet_key(&args))
            .or_insert_with(|| name.to_string());
        (
            self.jet_part(0, &args),
            self.jet_part(WRAPS_PART as u8, &args),
            self.jet_part(OUTSIDE_PART as u8, &args),
        )
    }

    fn jet_part(&mut self, part: u8, args: &[Atom]) -> Atom {
        use biomotion_runtime::wrapping::{OUTSIDE_PART, WRAPS_PART};
        let key = jet_key(args);
        if let Some(a) = self.jet_memo.get(&(part, key.clone())) {
            return a.clone();
        }
        let wrap = self.jet_names.get(&key).cloned().unwrap_or_default();
        let name = match part as usize {
            0 => format!("L_{wrap}"),
            p if p <= 6 => format!("dL_{wrap}_d{}", p - 1),
            WRAPS_PART => format!("{wrap}_wraps"),
            OUTSIDE_PART => format!("{wrap}_outside"),
            p => format!("d2L_{wrap}_{p}"),
        };
        let mut e =
            FunctionBuilder::new(symbol!("bm_wrapjet")).add_arg(&Atom::num(i64::from(part)));
        for x in args {
            e = e.add_arg(x);
        }
        let e = e.finish();
        let a = self.push(
            &name,
            e,
            Some(Rule::Jet {
                part,
                args: args.to_vec(),
            }),
        );
        self.jet_memo.insert((part, key), a.clone());
        a
    }

    /// The length of a path over several surfaces computed at run time (part 0 of its
    /// jet, see [`Rule::PathJet`]).
    pub fn path_jet(&mut self, path: PathJet) -> Atom {
        self.paths.push(path);
        self.path_part(self.paths.len() - 1, 0)
    }

    fn path_part(&mut self, path: usize, part: u8) -> Atom {
        use biomotion_runtime::wrapping::{PATH_PASSES_PART, PATH_WRAPS_PART};
        if let Some(a) = self.path_memo.get(&(path, part)) {
            return a.clone();
        }
        let wrap = self.paths[path].info.name.clone();
        let name = match part as usize {
            0 => format!("L_{wrap}"),
            p if p <= 6 => format!("dL_{wrap}_d{}", p - 1),
            PATH_WRAPS_PART => format!("{wrap}_wraps"),
            PATH_PASSES_PART => format!("{wrap}_passes"),
            p => format!("d2L_{wrap}_{p}"),
        };
        let args = self.paths[path].args(crate::dag::jet_order(part));
        let mut e = FunctionBuilder::new(symbol!("bm_pathjet"))
            .add_arg(&Atom::num(path as i64))
            .add_arg(&Atom::num(i64::from(part)));
        for x in &args {
            e = e.add_arg(x);
        }
        let e = e.finish();
        let a = self.push(&name, e, Some(Rule::PathJet { path, part, args }));
        self.path_memo.insert((path, part), a.clone());
        a
    }

    /// `D(part)` of a path's jet: in a direction that moves the path only through the
    /// coordinates, `sum_a part_a' D(c_a)`; in another (a virtual motion of a body, a
    /// parameter), the run time's derivative along the inputs' variations.
    fn derive_path(&mut self, path: usize, part: u8, dir: &Dir) -> Atom {
        use biomotion_runtime::wrapping::{hessian_part, PATH_WRAPS_PART};
        let p = part as usize;
        if p >= PATH_WRAPS_PART {
            return Atom::num(0);
        }
        let through_coordinates = dir.seeds.keys().all(|s| {
            !self.by_symbol.contains_key(s) && !matches!(self.leaves.get(s), Some(Leaf::Param(_)))
        });
        if !through_coordinates {
            assert!(
                p == 0,
                "a path over several surfaces is differentiated along a body's motion once only"
            );
            let nsizes = self.paths[path].sizes;
            for size in self.paths[path].values[..nsizes].to_vec() {
                assert!(
                    self.derive(&size, dir).is_zero(),
                    "a path over several surfaces has no derivative with respect to its surfaces' sizes"
                );
            }
            let inputs: Vec<Atom> = self.paths[path].values[nsizes..].to_vec();
            let mut args = self.paths[path].values.clone();
            for x in &inputs {
                args.push(self.derive(x, dir));
            }
            let name = format!("dL_{}_d{}", self.paths[path].info.name, dir.key);
            let e =
                FunctionBuilder::new(symbol!("bm_pathtangent")).add_arg(&Atom::num(path as i64));
            let e = args.iter().fold(e, |e, x| e.add_arg(x)).finish();
            return self.push(&name, e, Some(Rule::PathTangent { path, args }));
        }
        assert!(
            crate::dag::jet_order(part) < 2,
            "a path over several surfaces has derivatives to the second order only (a third was asked for)"
        );
        let coords = self.paths[path].coords.clone();
        let mut out = Atom::num(0);
        for (a, c) in coords.iter().enumerate() {
            let dc = self.derive(c, dir);
            if dc.is_zero() {
                continue;
            }
            let next = if p == 0 {
                1 + a
            } else {
                hessian_part(p - 1, a)
            };
            out = out + self.path_part(path, next as u8) * dc;
        }
        out
    }

    /// atan2(y, x) as a quantity with its derivative rule.
    pub fn atan2(&mut self, y: Atom, x: Atom) -> Atom {
        let e = function!(symbol!("bm_atan2"), y.clone(), x.clone());
        self.push("atan2", e, Some(Rule::Atan2 { y, x }))
    }

    fn order_key(&self, s: Symbol) -> (usize, String) {
        match self.by_symbol.get(&s) {
            Some(&qi) => (1 + qi, String::new()),
            None => (0, s.get_name().to_string()),
        }
    }

    /// Total derivative of `e` in direction `dir`, through all quantities.
    pub fn derive(&mut self, e: &Atom, dir: &Dir) -> Atom {
        let mut out = Atom::num(0);
        // a fixed order keeps the generated code identical from build to build
        let mut syms: Vec<Symbol> = e.get_all_symbols(false).into_iter().collect();
        syms.sort_by_key(|s| self.order_key(*s));
        for s in syms {
            let ds = if let Some(d) = dir.seeds.get(&s) {
                d.clone()
            } else if let Some(&qi) = self.by_symbol.get(&s) {
                self.derive_quantity(qi, dir)
            } else {
                continue;
            };
            if ds.is_zero() {
                continue;
            }
            let partial = e.derivative(s);
            if partial.is_zero() {
                continue;
            }
            out = out + partial * ds;
        }
        out
    }

    /// `D(quantity)` in direction `dir`, memoised and itself named.
    pub fn derive_quantity(&mut self, qi: usize, dir: &Dir) -> Atom {
        let key = (qi, dir.key.clone());
        if let Some(a) = self.memo.get(&key) {
            return a.clone();
        }
        let q = self.quantities[qi].clone();
        let raw = match &q.rule {
            Some(Rule::Cos { angle, sin }) => -(sin.clone() * self.derive(angle, dir)),
            Some(Rule::Sin { angle, cos }) => cos.clone() * self.derive(angle, dir),
            Some(Rule::Abs { arg, sign }) => sign.clone() * self.derive(arg, dir),
            Some(Rule::Constant) => Atom::num(0),
            Some(Rule::Spline { id, order, arg }) => {
                let da = self.derive(arg, dir);
                if da.is_zero() {
                    Atom::num(0)
                } else {
                    self.spline_at(*id, order + 1, arg.clone()) * da
                }
            }
            Some(Rule::Select { cond, a, b }) => {
                let (cond, a, b) = (cond.clone(), a.clone(), b.clone());
                let da = self.derive(&a, dir);
                let db = self.derive(&b, dir);
                self.select(cond, da, db)
            }
            Some(Rule::Jet { part, args }) => {
                let (part, args) = (*part, args.clone());
                self.derive_jet(part, &args, dir)
            }
            Some(Rule::PathJet { path, part, .. }) => {
                let (path, part) = (*path, *part);
                self.derive_path(path, part, dir)
            }
            Some(Rule::PathTangent { .. }) => {
                panic!("a path's derivative along a body's motion is not differentiated again")
            }
            Some(Rule::Invariant) if dir.along_motion => Atom::num(0),
            Some(Rule::Invariant) => self.derive(&q.expr, dir),
            Some(Rule::Atan2 { y, x }) => {
                let dy = self.derive(y, dir);
                let dx = self.derive(x, dir);
                (x.clone() * dy - y.clone() * dx) / (x.clone() * x.clone() + y.clone() * y.clone())
            }
            None => self.derive(&q.expr, dir),
        };
        let name = format!("{}_d{}", q.name, dir.key);
        let d = self.define(&name, raw);
        self.memo.insert(key, d.clone());
        d
    }

    /// `D(part)` of a jet: `sum_k part_k' D(end_k)` over the ends' six coordinates.
    fn derive_jet(&mut self, part: u8, args: &[Atom], dir: &Dir) -> Atom {
        use biomotion_runtime::wrapping::{
            hessian_part, ELLIPSOID_ARGS, ELLIPSOID_ENDS_AT as ENDS, WRAPS_PART,
        };
        assert_eq!(args.len(), ELLIPSOID_ARGS);
        let p = part as usize;
        if p >= WRAPS_PART {
            return Atom::num(0);
        }
        for a in &args[..ENDS] {
            assert!(
                self.derive(a, dir).is_zero(),
                "an ellipsoid wrap's derivative with respect to its radii is not available"
            );
        }
        assert!(
            p <= 6,
            "an ellipsoid wrap's length has derivatives to the second order only (a third was asked for)"
        );
        let mut out = Atom::num(0);
        for k in 0..6 {
            let dk = self.derive(&args[ENDS + k], dir);
            if dk.is_zero() {
                continue;
            }
            let next = if p == 0 {
                1 + k
            } else {
                hessian_part(p - 1, k)
            };
            out = out + self.jet_part(next as u8, args) * dk;
        }
        out
    }

    /// Substitute every quantity by its definition (for small models: the equations
    /// as a person would write them, and the symbolic comparison with a hand
    /// derivation).  Rules are replaced by the functions they stand for.
    pub fn inline(&self, e: &Atom) -> Atom {
        let mut cur = e.clone();
        // quantities only refer to earlier ones: substituting from the newest down
        // removes every quantity symbol in one pass
        for q in self.quantities.iter().rev() {
            let s = Atom::var(q.symbol);
            if !cur.get_all_symbols(false).contains(&q.symbol) {
                continue;
            }
            let def = match &q.rule {
                Some(Rule::Abs { arg, .. }) => function!(symbol!("abs"), arg.clone()),
                Some(Rule::Constant) => q.expr.clone(),
                Some(Rule::Atan2 { y, x }) => function!(symbol!("atan2"), y.clone(), x.clone()),
                _ => q.expr.clone(),
            };
            cur = cur.replace(s.to_pattern()).with(def.to_pattern());
        }
        cur
    }
}

/// A jet's arguments as one key (the memo of its parts, its wrap's name).
fn jet_key(args: &[Atom]) -> String {
    args.iter().map(|a| a.to_string() + ";").collect()
}

/// The value of a numeric atom (an integer or a ratio of integers, as Symbolica
/// prints it), `None` for anything else.
fn number(a: &Atom) -> Option<f64> {
    if !matches!(a.as_view(), AtomView::Num(_)) {
        return None;
    }
    let text = a.to_string();
    let parse = |t: &str| t.trim().parse::<f64>().ok();
    match text.split_once('/') {
        Some((p, q)) => Some(parse(p)? / parse(q)?),
        None => parse(&text),
    }
}

/// Small enough to inline: a number, a symbol, or a product of at most three such
/// factors (e.g. `-l1*s1`).
fn is_small(v: AtomView) -> bool {
    match v {
        AtomView::Num(_) | AtomView::Var(_) => true,
        AtomView::Mul(m) => {
            m.get_nargs() <= 3
                && m.iter()
                    .all(|f| matches!(f, AtomView::Num(_) | AtomView::Var(_)))
        }
        _ => false,
    }
}
