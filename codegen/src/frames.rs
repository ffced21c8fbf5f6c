//! Vectors kept in the frames they are fixed in, as SymPy's `physics.vector` and
//! Autolev keep them: `v = sum_f R_f c_f` with `c_f` the components in frame `f` and
//! `R_f` the frame's rotation (its components to the ground's).  One representation
//! for planar and spatial models: a part's components are two or three, a frame's
//! rotation a 2 x 2 or 3 x 3 matrix, its angular velocity one component (about the
//! plane's normal) or three (in its own components).
//!
//! A dot product of parts in the same frame needs no trigonometry at all, and parts
//! in two frames meet through the rotation *between* the frames, `R_f^T R_g`.
//! Expanding everything into ground components first instead leaves
//! `cos^2 + sin^2` and `cos a cos b + sin a sin b` in the mass matrix, which no
//! generic simplifier folds back; this is where SymPy's smaller operation counts
//! come from.  A vector of ground components is the special case of one part in the
//! ground frame (index 0), so the same products serve both forms.
//!
//! The rotation between two frames is not evaluated with new `sin`/`cos` calls:
//! planar, its cosine and sine are named quantities `c_g c_f + s_g s_f` and
//! `s_g c_f - c_g s_f` of the frames' own cosines and sines, 3 operations each;
//! spatial, the nine entries of `R_f^T R_g`, named.

use crate::symbols::Symbols;
use crate::tape::Tape;
use std::collections::HashMap;
use symbolica::atom::Atom;

/// A frame's orientation.
pub struct Orientation {
    /// what identifies it (planar: the angle; spatial: the rotation's entries), so
    /// that segments of one orientation share a frame
    key: Vec<Atom>,
    /// the rotation, frame components to ground (planar `[[cos, -sin], [sin, cos]]`)
    pub r: Vec<Vec<Atom>>,
    /// the frame's angular velocity in its own components (planar: about the normal)
    pub omega: Vec<Atom>,
    /// spatial: the frame it hangs from along the tree and the rotation relative to it
    /// (its components to the parent's), from which the rotations between frames are
    /// composed
    parent: Option<(usize, Vec<Vec<Atom>>)>,
    pub name: String,
}

/// The distinct orientations of a model (index 0 is the ground) and the memoised
/// rotations between them.
pub struct Frames {
    pub frames: Vec<Orientation>,
    between: HashMap<(usize, usize), Vec<Vec<Atom>>>,
}

/// A vector as parts fixed in frames: `(frame index, components in that frame)`,
/// one part per frame, in frame order.
#[derive(Clone, Default)]
pub struct FVec {
    pub parts: Vec<(usize, Vec<Atom>)>,
}

impl Frames {
    /// The ground frame of a model of `dim` dimensions.
    pub fn new(dim: usize) -> Frames {
        let omega = if dim == 2 { 1 } else { 3 };
        let key = if dim == 2 {
            vec![Atom::num(0)]
        } else {
            flat(&identity(dim))
        };
        Frames {
            frames: vec![Orientation {
                key,
                r: identity(dim),
                omega: vec![Atom::num(0); omega],
                parent: None,
                name: "ground".into(),
            }],
            between: HashMap::new(),
        }
    }

    /// The frame of a planar orientation (absolute angle, its cosine and sine, angular
    /// velocity); segments that share an angle share a frame.
    pub fn planar(
        &mut self,
        name: &str,
        angle: &Atom,
        cos: &Atom,
        sin: &Atom,
        omega: &Atom,
    ) -> usize {
        let r = vec![
            vec![cos.clone(), -sin.clone()],
            vec![sin.clone(), cos.clone()],
        ];
        self.frame(name, vec![angle.clone()], r, vec![omega.clone()], None)
    }

    /// The frame of a spatial orientation: rotation to ground, body-fixed angular
    /// velocity, and the frame it hangs from with the rotation relative to it.
    pub fn spatial(
        &mut self,
        name: &str,
        r: &[[Atom; 3]; 3],
        omega: &[Atom; 3],
        parent: usize,
        rel: &[[Atom; 3]; 3],
    ) -> usize {
        let r: Vec<Vec<Atom>> = r.iter().map(|row| row.to_vec()).collect();
        let key = flat(&r);
        let rel = rel.iter().map(|row| row.to_vec()).collect();
        self.frame(name, key, r, omega.to_vec(), Some((parent, rel)))
    }

    fn frame(
        &mut self,
        name: &str,
        key: Vec<Atom>,
        r: Vec<Vec<Atom>>,
        omega: Vec<Atom>,
        parent: Option<(usize, Vec<Vec<Atom>>)>,
    ) -> usize {
        if let Some(i) = self.frames.iter().position(|f| f.key == key) {
            return i;
        }
        self.frames.push(Orientation {
            key,
            r,
            omega,
            parent,
            name: name.to_string(),
        });
        self.frames.len() - 1
    }

    /// Whether frame `a` is `f` or one it hangs from.
    fn hangs_from(&self, mut f: usize, a: usize) -> bool {
        loop {
            if f == a {
                return true;
            }
            match &self.frames[f].parent {
                Some((p, _)) => f = *p,
                None => return false,
            }
        }
    }

    /// `R_f^T R_g`, for `f < g`: planar, `[[cos, -sin], [sin, cos]]` of the angle
    /// `theta_g - theta_f`.
    fn between(&mut self, f: usize, g: usize, tape: &mut Tape) -> Vec<Vec<Atom>> {
        debug_assert!(f < g);
        if let Some(r) = self.between.get(&(f, g)) {
            return r.clone();
        }
        let (a, b) = (&self.frames[f], &self.frames[g]);
        let name = format!("{}_{}", b.name, a.name);
        let r = if a.r.len() == 2 {
            let (ca, sa, cb, sb) = (&a.r[0][0], &a.r[1][0], &b.r[0][0], &b.r[1][0]);
            let c = cb.clone() * ca.clone() + sb.clone() * sa.clone();
            let s = sb.clone() * ca.clone() - cb.clone() * sa.clone();
            let c = tape.define(&format!("cos_{name}"), c);
            let s = tape.define(&format!("sin_{name}"), s);
            vec![vec![c.clone(), -s.clone()], vec![s, c]]
        } else if f == 0 {
            b.r.clone()
        } else {
            // composed down the tree where `f` is above `g` (the joints' own rotations,
            // mostly zeros and ones), from the ground's otherwise
            let (left, right) = match b.parent.clone() {
                Some((p, rel)) if p == f => return self.remember(f, g, rel),
                Some((p, rel)) if self.hangs_from(p, f) => (self.between(f, p, tape), rel),
                _ => (transpose(&a.r), b.r.clone()),
            };
            (0..3)
                .map(|i| {
                    (0..3)
                        .map(|k| {
                            let e = (0..3).fold(Atom::num(0), |acc, l| {
                                acc + left[i][l].clone() * right[l][k].clone()
                            });
                            tape.define(&format!("R{}{}_{name}", i + 1, k + 1), e)
                        })
                        .collect()
                })
                .collect()
        };
        self.remember(f, g, r)
    }

    fn remember(&mut self, f: usize, g: usize, r: Vec<Vec<Atom>>) -> Vec<Vec<Atom>> {
        self.between.insert((f, g), r.clone());
        r
    }

    /// `a . b` with each pair of parts meeting through the rotation between their
    /// frames, `x^T R_f^T R_g y`: planar, `cos (x . y) - sin (x cross y)`.
    pub fn dot(&mut self, a: &FVec, b: &FVec, tape: &mut Tape) -> Atom {
        let mut acc = Atom::num(0);
        for (f, x) in &a.parts {
            for (g, y) in &b.parts {
                acc = acc
                    + match f.cmp(g) {
                        std::cmp::Ordering::Equal => dot(x, y),
                        std::cmp::Ordering::Less => {
                            let r = self.between(*f, *g, tape);
                            rotated_dot(x, &r, y)
                        }
                        // R_f^T R_g = (R_g^T R_f)^T
                        std::cmp::Ordering::Greater => {
                            let r = self.between(*g, *f, tape);
                            transposed_dot(x, &r, y)
                        }
                    };
            }
        }
        acc
    }

    /// Time derivative (at velocity level: `u' = 0`):
    /// `d/dt R_f c = R_f (c' + omega_f x c)`.
    pub fn dt(&self, v: &FVec, sy: &Symbols, tape: &mut Tape) -> FVec {
        let dt = sy.dt();
        let mut out = FVec::default();
        for (f, c) in &v.parts {
            let w = &self.frames[*f].omega;
            let d: Vec<Atom> = if c.len() == 2 {
                vec![
                    tape.derive(&c[0], &dt) - w[0].clone() * c[1].clone(),
                    tape.derive(&c[1], &dt) + w[0].clone() * c[0].clone(),
                ]
            } else {
                let wc = crate::spatial::cross(w, c);
                (0..3)
                    .map(|i| tape.derive(&c[i], &dt) + wc[i].clone())
                    .collect()
            };
            out.add_part(*f, d);
        }
        out
    }
}

impl FVec {
    /// Ground components.
    pub fn ground(c: impl Into<Vec<Atom>>) -> FVec {
        let mut v = FVec::default();
        v.add_part(0, c);
        v
    }

    /// Add components `c` fixed in frame `f`.
    pub fn add_part(&mut self, f: usize, c: impl Into<Vec<Atom>>) {
        let c: Vec<Atom> = c.into();
        if c.iter().all(|x| x.is_zero()) {
            return;
        }
        match self.parts.binary_search_by_key(&f, |p| p.0) {
            Ok(i) => {
                let p = &mut self.parts[i].1;
                *p = p
                    .iter()
                    .zip(&c)
                    .map(|(a, b)| a.clone() + b.clone())
                    .collect();
            }
            Err(i) => self.parts.insert(i, (f, c)),
        }
    }

    /// Apply `op` to every component (a derivative, a naming).
    pub fn map(&self, mut op: impl FnMut(&Atom) -> Atom) -> FVec {
        let mut v = FVec::default();
        for (f, c) in &self.parts {
            v.add_part(*f, c.iter().map(&mut op).collect::<Vec<Atom>>());
        }
        v
    }

    pub fn is_zero(&self) -> bool {
        self.parts.is_empty()
    }
}

fn identity(dim: usize) -> Vec<Vec<Atom>> {
    (0..dim)
        .map(|i| (0..dim).map(|k| Atom::num((i == k) as i64)).collect())
        .collect()
}

fn transpose(r: &[Vec<Atom>]) -> Vec<Vec<Atom>> {
    (0..r.len())
        .map(|i| r.iter().map(|row| row[i].clone()).collect())
        .collect()
}

fn flat(r: &[Vec<Atom>]) -> Vec<Atom> {
    r.iter().flatten().cloned().collect()
}

/// `x . y` of components in one frame.
pub fn dot(x: &[Atom], y: &[Atom]) -> Atom {
    x.iter()
        .zip(y)
        .fold(Atom::num(0), |acc, (a, b)| acc + a.clone() * b.clone())
}

fn cross2(x: &[Atom], y: &[Atom]) -> Atom {
    x[0].clone() * y[1].clone() - x[1].clone() * y[0].clone()
}

/// `x^T R y`: planar (`R` a rotation by an angle) as `cos (x . y) - sin (x cross y)`.
fn rotated_dot(x: &[Atom], r: &[Vec<Atom>], y: &[Atom]) -> Atom {
    if x.len() == 2 {
        r[0][0].clone() * dot(x, y) - r[1][0].clone() * cross2(x, y)
    } else {
        let ry: Vec<Atom> = r.iter().map(|row| dot(row, y)).collect();
        dot(x, &ry)
    }
}

/// `x^T R^T y`: planar as `cos (x . y) + sin (x cross y)`.
fn transposed_dot(x: &[Atom], r: &[Vec<Atom>], y: &[Atom]) -> Atom {
    if x.len() == 2 {
        r[0][0].clone() * dot(x, y) + r[1][0].clone() * cross2(x, y)
    } else {
        let rx: Vec<Atom> = r.iter().map(|row| dot(row, x)).collect();
        dot(&rx, y)
    }
}
