//! Hash-consed expression graph: the emitter's view of the derived equations.
//!
//! Every Symbolica expression that leaves the derivation is converted into nodes of
//! one `Dag`.  Identical subexpressions (same canonical form) get the same node, so
//! common subexpressions are shared by construction, across all outputs of a model;
//! the emitter then only decides which shared nodes become named locals.

use biomotion_runtime::wrapping::{
    ellipsoid_jet, path_jet, path_tangent, PathSurface, WrapPath, ELLIPSOID_ARGS, WRAPS_PART,
};
use std::collections::HashMap;

/// The order of derivative a jet must be computed to for its part `part`.
pub fn jet_order(part: u8) -> u8 {
    match part as usize {
        0 => 0,
        1..=6 => 1,
        p if p < WRAPS_PART => 2,
        _ => 0,
    }
}

pub type NodeId = u32;

/// A leaf: something the generated function receives, or a named quantity.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Leaf {
    Param(usize),
    Input(usize),
    Coord(usize),
    Speed(usize),
    /// generalized acceleration (inputs of the inverse-dynamics Jacobian)
    Accel(usize),
    Pi,
    /// time (muscle lengths and excitations only)
    Time,
    /// force of muscle i (computed at run time from the muscle's state)
    MuscleForce(usize),
    /// muscle-tendon length of muscle i (the muscle equations' input)
    MuscleLength(usize),
    /// muscle state j, `x[NX + j]` (contractile-element length, activation)
    MuscleState(usize),
    /// neural excitation of muscle i
    Excitation(usize),
    /// the quantity muscle i's equations define implicitly (De Groote's normalized
    /// fiber velocity), found at run time
    MuscleRoot(usize),
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// f64 stored as bits so that nodes hash
    Num(u64),
    Leaf(Leaf),
    Add(Vec<NodeId>),
    Mul(Vec<NodeId>),
    /// integer power
    Powi(NodeId, i32),
    /// real power
    Powf(NodeId, NodeId),
    Call(Fun, Vec<NodeId>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Fun {
    Sin,
    Cos,
    Tan,
    Exp,
    Ln,
    Sqrt,
    Abs,
    Atan2,
    Sign,
    /// `select(c, a, b)`: `a` where `c > 0`, else `b` (a switch of a piecewise
    /// definition; both branches are computed, only the chosen one is used)
    Select,
    /// derivative `order` of spline `id` of the model's table (`Dag::splines`)
    Spline {
        id: u32,
        order: u8,
    },
    /// part `part` of the jet of a wrap computed at run time (the length over an
    /// ellipsoid and its derivatives; `biomotion_runtime::wrapping`), of the arguments
    /// radii, side, first end, second end
    WrapJet {
        part: u8,
    },
    /// part `part` of the jet of path `path` over several surfaces (`Dag::paths`), in
    /// its coordinates
    PathJet {
        path: u16,
        part: u8,
    },
    /// path `path`'s length and derivative along its inputs' variations (part 1)
    PathTangent {
        path: u16,
    },
}

/// A path over several surfaces as the generated code describes it (`WRAP_PATHS`).
#[derive(Clone, Debug, PartialEq)]
pub struct PathInfo {
    pub name: String,
    pub points: usize,
    pub surfaces: Vec<PathSurface>,
    pub coordinates: usize,
}

impl PathInfo {
    pub fn runtime(&self) -> WrapPath<'_> {
        WrapPath {
            points: self.points,
            surfaces: &self.surfaces,
            coordinates: self.coordinates,
        }
    }
}

impl Fun {
    pub fn rust_method(self) -> &'static str {
        match self {
            Fun::Sin => "sin",
            Fun::Cos => "cos",
            Fun::Tan => "tan",
            Fun::Exp => "exp",
            Fun::Ln => "ln",
            Fun::Sqrt => "sqrt",
            Fun::Abs => "abs",
            Fun::Atan2 => "atan2",
            Fun::Sign => "signum",
            Fun::Select => "select",
            Fun::Spline { .. } => "at",
            Fun::WrapJet { .. } | Fun::PathJet { .. } | Fun::PathTangent { .. } => "wrap",
        }
    }
    pub fn latex(self) -> &'static str {
        match self {
            Fun::Sin => "\\sin",
            Fun::Cos => "\\cos",
            Fun::Tan => "\\tan",
            Fun::Exp => "\\exp",
            Fun::Ln => "\\ln",
            Fun::Sqrt => "\\sqrt",
            Fun::Abs => "\\operatorname{abs}",
            Fun::Atan2 => "\\operatorname{atan2}",
            Fun::Sign => "\\operatorname{sgn}",
            Fun::Select => "\\operatorname{select}",
            Fun::Spline { .. } => "S",
            Fun::WrapJet { .. } | Fun::PathJet { .. } | Fun::PathTangent { .. } => "\\mathcal{W}",
        }
    }
}

#[derive(Default)]
pub struct Dag {
    pub nodes: Vec<Node>,
    index: HashMap<Node, NodeId>,
    /// readable names proposed for nodes that are named quantities of the derivation
    pub names: HashMap<NodeId, String>,
    /// the splines' knots `(x, y)`, indexed by `Fun::Spline::id`
    pub splines: Vec<(Vec<f64>, Vec<f64>)>,
    /// the paths over several surfaces, indexed by `Fun::PathJet::path`
    pub paths: Vec<PathInfo>,
}

impl Dag {
    pub fn intern(&mut self, node: Node) -> NodeId {
        // an operation on numbers only is its number (a path piece between two points
        // fixed in the ground is a constant; Rust cannot type `(0.1 + 0.2).sqrt()`)
        if let Some(v) = self.fold(&node) {
            return self.num(v);
        }
        // a zero term or a unit factor drops out; a zero factor is zero (what the
        // folding above leaves of `(1 - 1) x`)
        let node = match node {
            Node::Add(t) if t.iter().any(|&i| self.as_num(i) == Some(0.0)) => {
                let t: Vec<NodeId> = t
                    .into_iter()
                    .filter(|&i| self.as_num(i) != Some(0.0))
                    .collect();
                match t.len() {
                    0 => return self.num(0.0),
                    1 => return t[0],
                    _ => Node::Add(t),
                }
            }
            Node::Mul(f) if f.iter().any(|&i| self.as_num(i) == Some(0.0)) => return self.num(0.0),
            Node::Mul(f) if f.iter().any(|&i| self.as_num(i) == Some(1.0)) => {
                let f: Vec<NodeId> = f
                    .into_iter()
                    .filter(|&i| self.as_num(i) != Some(1.0))
                    .collect();
                match f.len() {
                    0 => return self.num(1.0),
                    1 => return f[0],
                    _ => Node::Mul(f),
                }
            }
            n => n,
        };
        if let Some(&id) = self.index.get(&node) {
            return id;
        }
        let id = self.nodes.len() as NodeId;
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    /// The value of `node` where its operands are all numbers, evaluated as the
    /// generated code would (sums and products left to right).
    fn fold(&self, node: &Node) -> Option<f64> {
        let nums =
            |ids: &[NodeId]| -> Option<Vec<f64>> { ids.iter().map(|&i| self.as_num(i)).collect() };
        match node {
            Node::Num(_) | Node::Leaf(_) => None,
            Node::Add(t) => nums(t)?.into_iter().reduce(|a, b| a + b),
            Node::Mul(f) => nums(f)?.into_iter().reduce(|a, b| a * b),
            Node::Powi(b, e) => self.as_num(*b).map(|v| v.powi(*e)),
            Node::Powf(b, e) => Some(self.as_num(*b)?.powf(self.as_num(*e)?)),
            Node::Call(f, args) => {
                let a = nums(args)?;
                Some(match f {
                    Fun::Sin => a[0].sin(),
                    Fun::Cos => a[0].cos(),
                    Fun::Tan => a[0].tan(),
                    Fun::Exp => a[0].exp(),
                    Fun::Ln => a[0].ln(),
                    Fun::Sqrt => a[0].sqrt(),
                    Fun::Abs => a[0].abs(),
                    Fun::Atan2 => a[0].atan2(a[1]),
                    Fun::Sign => a[0].signum(),
                    Fun::Select => {
                        if a[0] > 0.0 {
                            a[1]
                        } else {
                            a[2]
                        }
                    }
                    Fun::Spline { .. }
                    | Fun::WrapJet { .. }
                    | Fun::PathJet { .. }
                    | Fun::PathTangent { .. } => return None,
                })
            }
        }
    }

    pub fn num(&mut self, v: f64) -> NodeId {
        // normalise -0.0 so that equal values share a node
        let v = if v == 0.0 { 0.0 } else { v };
        self.intern(Node::Num(v.to_bits()))
    }

    pub fn leaf(&mut self, l: Leaf) -> NodeId {
        self.intern(Node::Leaf(l))
    }

    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id as usize]
    }

    pub fn as_num(&self, id: NodeId) -> Option<f64> {
        match self.node(id) {
            Node::Num(b) => Some(f64::from_bits(*b)),
            _ => None,
        }
    }

    pub fn name(&mut self, id: NodeId, name: &str) {
        self.names.entry(id).or_insert_with(|| name.to_string());
    }

    /// The value of node `id` with the leaves' values from `leaf` (nodes are numbered
    /// after their operands, so one pass up to `id` evaluates everything it reads).
    pub fn eval(&self, id: NodeId, leaf: &dyn Fn(&Leaf) -> f64) -> f64 {
        let mut v = vec![0.0; id as usize + 1];
        for k in 0..=id as usize {
            let x = |n: &NodeId| v[*n as usize];
            v[k] = match &self.nodes[k] {
                Node::Num(b) => f64::from_bits(*b),
                Node::Leaf(l) => leaf(l),
                Node::Add(xs) => xs.iter().map(x).sum(),
                Node::Mul(xs) => xs.iter().map(x).product(),
                Node::Powi(b, e) => x(b).powi(*e),
                Node::Powf(b, e) => x(b).powf(x(e)),
                Node::Call(f, a) => match f {
                    Fun::Sin => x(&a[0]).sin(),
                    Fun::Cos => x(&a[0]).cos(),
                    Fun::Tan => x(&a[0]).tan(),
                    Fun::Exp => x(&a[0]).exp(),
                    Fun::Ln => x(&a[0]).ln(),
                    Fun::Sqrt => x(&a[0]).sqrt(),
                    Fun::Abs => x(&a[0]).abs(),
                    Fun::Atan2 => x(&a[0]).atan2(x(&a[1])),
                    Fun::Sign => x(&a[0]).signum(),
                    Fun::Select => {
                        if x(&a[0]) > 0.0 {
                            x(&a[1])
                        } else {
                            x(&a[2])
                        }
                    }
                    Fun::Spline { id, order } => {
                        let (xs, ys) = &self.splines[*id as usize];
                        linkage_spec::spline::value(xs, ys, x(&a[0]), *order)
                    }
                    Fun::WrapJet { part } => {
                        let args: [f64; ELLIPSOID_ARGS] = std::array::from_fn(|i| x(&a[i]));
                        ellipsoid_jet(&args, jet_order(*part))[*part as usize]
                    }
                    Fun::PathJet { path, part } => {
                        let args: Vec<f64> = a.iter().map(x).collect();
                        path_jet(&self.paths[*path as usize].runtime(), &args)[*part as usize]
                    }
                    Fun::PathTangent { path } => {
                        let args: Vec<f64> = a.iter().map(x).collect();
                        path_tangent(&self.paths[*path as usize].runtime(), &args)[1]
                    }
                },
            };
        }
        v[id as usize]
    }
}
