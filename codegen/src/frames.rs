//! Vectors kept in the frames they are fixed in, as SymPy's `physics.vector` and
//! Autolev keep them: `v = sum_f R(theta_f) c_f` with `c_f` the components in frame
//! `f`.  A dot product of parts in the same frame needs no trigonometry at all, and
//! parts in two frames meet through the cosine and sine of the angle *between* the
//! frames.  Expanding everything into ground components first instead leaves
//! `cos^2 + sin^2` and `cos a cos b + sin a sin b` in the mass matrix, which no
//! generic simplifier folds back; this is where SymPy's smaller operation counts
//! come from, and what this module gives the Kane and Lagrange paths.
//!
//! The angle between two frames is not evaluated with a new `sin`/`cos` call: its
//! cosine and sine are named quantities `c_g c_f + s_g s_f` and `s_g c_f - c_g s_f`
//! of the frames' own (already computed) cosines and sines, 3 operations each.

use crate::kinematics::V2;
use crate::symbols::Symbols;
use crate::tape::Tape;
use std::collections::HashMap;
use symbolica::atom::Atom;

/// A frame orientation: absolute angle, its cosine, sine and angular velocity.
pub struct FrameTrig {
    pub angle: Atom,
    pub cos: Atom,
    pub sin: Atom,
    pub omega: Atom,
    pub name: String,
}

/// The distinct orientations of a model (index 0 is the ground) and the memoised
/// cosines and sines of the angles between them.
pub struct Frames {
    pub frames: Vec<FrameTrig>,
    between: HashMap<(usize, usize), (Atom, Atom)>,
}

/// A vector as parts fixed in frames: `(frame index, components in that frame)`,
/// one part per frame, in frame order.
#[derive(Clone, Default)]
pub struct FVec {
    pub parts: Vec<(usize, V2)>,
}

impl Frames {
    pub fn new() -> Frames {
        Frames {
            frames: vec![FrameTrig {
                angle: Atom::num(0),
                cos: Atom::num(1),
                sin: Atom::num(0),
                omega: Atom::num(0),
                name: "ground".into(),
            }],
            between: HashMap::new(),
        }
    }

    /// The frame of an orientation; segments that share an angle share a frame.
    pub fn frame(
        &mut self,
        name: &str,
        angle: &Atom,
        cos: &Atom,
        sin: &Atom,
        omega: &Atom,
    ) -> usize {
        if let Some(i) = self.frames.iter().position(|f| &f.angle == angle) {
            return i;
        }
        self.frames.push(FrameTrig {
            angle: angle.clone(),
            cos: cos.clone(),
            sin: sin.clone(),
            omega: omega.clone(),
            name: name.to_string(),
        });
        self.frames.len() - 1
    }

    /// cos and sin of `theta_g - theta_f`, for `f < g`.
    fn between(&mut self, f: usize, g: usize, tape: &mut Tape) -> (Atom, Atom) {
        debug_assert!(f < g);
        if let Some(cs) = self.between.get(&(f, g)) {
            return cs.clone();
        }
        let (a, b) = (&self.frames[f], &self.frames[g]);
        let c = b.cos.clone() * a.cos.clone() + b.sin.clone() * a.sin.clone();
        let s = b.sin.clone() * a.cos.clone() - b.cos.clone() * a.sin.clone();
        let name = format!("{}_{}", b.name, a.name);
        let cs = (
            tape.define(&format!("cos_{name}"), c),
            tape.define(&format!("sin_{name}"), s),
        );
        self.between.insert((f, g), cs.clone());
        cs
    }

    /// `a . b` with each pair of parts meeting through the angle between their frames:
    /// `x^T R(theta_g - theta_f) y = cos (x . y) - sin (x cross y)`.
    pub fn dot(&mut self, a: &FVec, b: &FVec, tape: &mut Tape) -> Atom {
        let mut acc = Atom::num(0);
        for (f, x) in &a.parts {
            for (g, y) in &b.parts {
                let d = dot2(x, y);
                let c = cross2(x, y);
                acc = acc
                    + match f.cmp(g) {
                        std::cmp::Ordering::Equal => d,
                        std::cmp::Ordering::Less => {
                            let (cs, sn) = self.between(*f, *g, tape);
                            cs * d - sn * c
                        }
                        // R(theta_g - theta_f) = R(theta_f - theta_g)^T
                        std::cmp::Ordering::Greater => {
                            let (cs, sn) = self.between(*g, *f, tape);
                            cs * d + sn * c
                        }
                    };
            }
        }
        acc
    }

    /// Time derivative (at velocity level: `q' = u`, `u' = 0`):
    /// `d/dt R_f c = R_f (c' + omega_f k x c)`.
    pub fn dt(&self, v: &FVec, sy: &Symbols, tape: &mut Tape) -> FVec {
        let dt = sy.dt();
        let mut out = FVec::default();
        for (f, c) in &v.parts {
            let w = &self.frames[*f].omega;
            let d = [
                tape.derive(&c[0], &dt) - w.clone() * c[1].clone(),
                tape.derive(&c[1], &dt) + w.clone() * c[0].clone(),
            ];
            out.add_part(*f, d);
        }
        out
    }
}

impl FVec {
    pub fn ground(c: V2) -> FVec {
        let mut v = FVec::default();
        v.add_part(0, c);
        v
    }

    /// Add components `c` fixed in frame `f`.
    pub fn add_part(&mut self, f: usize, c: V2) {
        if c[0].is_zero() && c[1].is_zero() {
            return;
        }
        match self.parts.binary_search_by_key(&f, |p| p.0) {
            Ok(i) => {
                let p = &mut self.parts[i].1;
                *p = [p[0].clone() + c[0].clone(), p[1].clone() + c[1].clone()];
            }
            Err(i) => self.parts.insert(i, (f, c)),
        }
    }

    /// Apply `op` to every component (a derivative, a naming).
    pub fn map(&self, mut op: impl FnMut(&Atom) -> Atom) -> FVec {
        let mut v = FVec::default();
        for (f, c) in &self.parts {
            v.add_part(*f, [op(&c[0]), op(&c[1])]);
        }
        v
    }

    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }
}

fn dot2(x: &V2, y: &V2) -> Atom {
    x[0].clone() * y[0].clone() + x[1].clone() * y[1].clone()
}

fn cross2(x: &V2, y: &V2) -> Atom {
    x[0].clone() * y[1].clone() - x[1].clone() * y[0].clone()
}
