//! Symbols of one model (parameters, inputs, coordinates, speeds, accelerations)
//! and the translation of declared expressions into Symbolica atoms.

use crate::dag::Leaf;
use crate::tape::{Dir, Tape};
use linkage_spec::ir::{self, Expr, Func};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};
use symbolica::function;

pub struct Symbols {
    pub params: Vec<Atom>,
    pub inputs: Vec<Atom>,
    /// coordinates (nq)
    pub q: Vec<Atom>,
    /// speeds (nv)
    pub u: Vec<Atom>,
    /// accelerations `u'` (nv)
    pub a: Vec<Atom>,
    /// the kinematic equations `q' = N(q) u` (nq): the speed itself, or a
    /// quaternion's rate from the angular velocity
    pub qdot: Vec<Atom>,
    pub pi: Atom,
    pub time: Atom,
    /// muscle forces, inputs of the rigid-body equations
    pub muscle_force: Vec<Atom>,
    /// per segment: `[x, y, vx, vy]` of its centre of mass, then of each named point
    /// (set once the kinematics are built; loads and stops may use them)
    pub points: Vec<Vec<Vec<Atom>>>,
    /// per segment: its frame's origin in ground and its rotation (`r[i][j]`, ground
    /// component `i` of the frame's axis `j`), set with [`Symbols::points`]
    pub frames: Vec<(Vec<Atom>, Vec<Vec<Atom>>)>,
    /// per segment: its wrapping surfaces
    pub surfaces: Vec<Vec<ir::Surface>>,
    /// per segment: the segment its joint hangs it from (`None`: the ground)
    pub parents: Vec<Option<usize>>,
    /// the model's dimension (2 or 3)
    pub dim: usize,
}

impl Symbols {
    pub fn new(model: &ir::Model, tape: &mut Tape) -> Symbols {
        let n = model.coordinates.len();
        let nv = model.speeds.len();
        // created in this order (parameters, inputs, coordinates, speeds, ...), which
        // fixes Symbolica's term order and so the generated code
        let params: Vec<Atom> = (0..model.params.len())
            .map(|i| tape.leaf(&format!("p{i}"), Leaf::Param(i)))
            .collect();
        let inputs: Vec<Atom> = (0..model.inputs.len())
            .map(|i| tape.leaf(&format!("i{i}"), Leaf::Input(i)))
            .collect();
        let q: Vec<Atom> = (0..n)
            .map(|i| tape.leaf(&format!("c{i}"), Leaf::Coord(i)))
            .collect();
        let u: Vec<Atom> = (0..nv)
            .map(|i| tape.leaf(&format!("s{i}"), Leaf::Speed(i)))
            .collect();
        let mut qdot = vec![Atom::num(0); n];
        for j in &model.joints {
            let jq: Vec<Atom> = j.coords.iter().map(|&c| q[c].clone()).collect();
            let ju: Vec<Atom> = j.speeds.iter().map(|&s| u[s].clone()).collect();
            for (&c, r) in j
                .coords
                .iter()
                .zip(crate::joints::model(j).coordinate_rates(&jq, &ju))
            {
                qdot[c] = r;
            }
        }
        Symbols {
            params,
            inputs,
            q,
            u,
            qdot,
            a: (0..nv)
                .map(|i| tape.leaf(&format!("a{i}"), Leaf::Accel(i)))
                .collect(),
            pi: tape.leaf("pi", Leaf::Pi),
            time: tape.leaf("time", Leaf::Time),
            muscle_force: (0..model.muscles.len())
                .map(|i| tape.leaf(&format!("fm{i}"), Leaf::MuscleForce(i)))
                .collect(),
            points: Vec::new(),
            frames: Vec::new(),
            surfaces: model.segments.iter().map(|s| s.surfaces.clone()).collect(),
            parents: (0..model.segments.len())
                .map(|s| {
                    model
                        .joints
                        .iter()
                        .find(|j| j.child == s)
                        .and_then(|j| j.parent)
                })
                .collect(),
            dim: model.dim,
        }
    }

    /// The symbol of a leaf atom (a coordinate, speed, ...).
    pub(crate) fn sym(a: &Atom) -> Symbol {
        *a.get_all_symbols(false)
            .iter()
            .next()
            .expect("leaf atom is a symbol")
    }

    /// The full time derivative: q' = N(q) u, u' = a (the acceleration symbols).
    pub fn dt_full(&self) -> Dir {
        let mut seeds: HashMap<Symbol, Atom> = self
            .q
            .iter()
            .zip(&self.qdot)
            .map(|(q, qd)| (Self::sym(q), qd.clone()))
            .collect();
        for (u, a) in self.u.iter().zip(&self.a) {
            seeds.insert(Self::sym(u), a.clone());
        }
        Dir {
            key: "T".into(),
            seeds,
            along_motion: true,
        }
    }

    /// d/dt at the velocity level: q' = N(q) u, u' = 0 (what is left is the
    /// velocity-product part of an acceleration).
    pub fn dt(&self) -> Dir {
        let seeds: HashMap<Symbol, Atom> = self
            .q
            .iter()
            .zip(&self.qdot)
            .map(|(q, qd)| (Self::sym(q), qd.clone()))
            .collect();
        Dir {
            key: "t".into(),
            seeds,
            along_motion: true,
        }
    }

    /// partial derivative with respect to coordinate k
    pub fn d_q(&self, k: usize) -> Dir {
        Dir {
            key: format!("q{k}"),
            seeds: HashMap::from([(Self::sym(&self.q[k]), Atom::num(1))]),
            along_motion: false,
        }
    }

    /// partial derivative with respect to speed k
    pub fn d_u(&self, k: usize) -> Dir {
        Dir {
            key: format!("u{k}"),
            seeds: HashMap::from([(Self::sym(&self.u[k]), Atom::num(1))]),
            along_motion: false,
        }
    }

    /// Atom of a declared expression.
    pub fn expr(&self, e: &Expr, tape: &mut Tape) -> Atom {
        match e {
            Expr::Num(v) => number(*v),
            Expr::Pi => self.pi.clone(),
            Expr::Param(i) => self.params[*i].clone(),
            Expr::Input(i) => self.inputs[*i].clone(),
            Expr::Coord(i) => self.q[*i].clone(),
            Expr::Speed(i) => self.u[*i].clone(),
            Expr::Time => self.time.clone(),
            Expr::Neg(a) => -self.expr(a, tape),
            Expr::Add(a, b) => self.expr(a, tape) + self.expr(b, tape),
            Expr::Sub(a, b) => self.expr(a, tape) - self.expr(b, tape),
            Expr::Mul(a, b) => self.expr(a, tape) * self.expr(b, tape),
            Expr::Div(a, b) => self.expr(a, tape) / self.expr(b, tape),
            Expr::Point {
                segment,
                point,
                component,
            } => {
                let k = point.map_or(0, |p| p + 1);
                let pk = &self.points.get(*segment).unwrap_or_else(|| {
                    panic!("point kinematics used before the kinematics were built")
                })[k];
                let i = component
                    .index(self.dim)
                    .expect("checked against the dimension");
                pk[i].clone()
            }
            Expr::Wrap { points, wraps } => crate::wrapping::path_length(self, points, wraps, tape),
            Expr::Call(f, args) => {
                let a: Vec<Atom> = args.iter().map(|x| self.expr(x, tape)).collect();
                match f {
                    Func::Sin => function!(Symbol::SIN, a[0].clone()),
                    Func::Cos => function!(Symbol::COS, a[0].clone()),
                    Func::Tan => {
                        function!(Symbol::SIN, a[0].clone()) / function!(Symbol::COS, a[0].clone())
                    }
                    Func::Exp => function!(Symbol::EXP, a[0].clone()),
                    Func::Ln => function!(Symbol::LOG, a[0].clone()),
                    Func::Sqrt => a[0].clone().pow(number(0.5)),
                    Func::Pow => a[0].clone().pow(a[1].clone()),
                    Func::Abs => tape.abs(a[0].clone()),
                    Func::Atan2 => tape.atan2(a[0].clone(), a[1].clone()),
                    // switches whose tie takes the varying side (see Tape::extremum)
                    Func::Min => tape.extremum(a[0].clone(), a[1].clone(), true),
                    Func::Max => tape.extremum(a[0].clone(), a[1].clone(), false),
                    Func::Step => tape.step(a[0].clone()),
                    Func::Spline => {
                        let num = |e: &Expr| match e {
                            Expr::Num(v) => *v,
                            _ => unreachable!("a spline's knots are numbers"),
                        };
                        let (xs, ys) = linkage_spec::ir::spline_knots(args);
                        let xs: Vec<f64> = xs.iter().map(num).collect();
                        let ys: Vec<f64> = ys.iter().map(num).collect();
                        tape.spline(&xs, &ys, a[0].clone())
                    }
                }
            }
        }
    }

    pub fn vec2(&self, v: &ir::Vector, tape: &mut Tape) -> [Atom; 2] {
        [self.expr(&v[0], tape), self.expr(&v[1], tape)]
    }
}

/// An exact rational for a decimal literal (0.15 -> 3/20), so that the algebra
/// stays exact; other values (not short decimals) become their nearest fraction
/// with a power-of-two denominator, which is exact for an f64.
pub fn number(v: f64) -> Atom {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        return Atom::num(v as i64);
    }
    let s = format!("{v}");
    if let Some((int, frac)) = s.split_once('.') {
        if frac.len() <= 15 && !s.contains('e') {
            let den = 10i64.pow(frac.len() as u32);
            let sign = if int.starts_with('-') { -1 } else { 1 };
            let int_abs: i64 = int.trim_start_matches('-').parse().unwrap_or(0);
            let frac_v: i64 = frac.parse().unwrap_or(0);
            let num = sign * (int_abs * den + frac_v);
            if num.unsigned_abs() < (1u64 << 62) {
                return Atom::num(num) / Atom::num(den);
            }
        }
    }
    // exact binary fraction
    let (mant, exp) = {
        let bits = v.to_bits();
        let e = ((bits >> 52) & 0x7ff) as i64 - 1075;
        let m = (bits & ((1u64 << 52) - 1)) | (1u64 << 52);
        (m as i64 * if v < 0.0 { -1 } else { 1 }, e)
    };
    if exp >= 0 {
        Atom::num(mant) * Atom::num(2).pow(Atom::num(exp))
    } else {
        Atom::num(mant) / Atom::num(2).pow(Atom::num(-exp))
    }
}
