//! The articulated-body algorithm for spatial trees, written on the tape (so the
//! generated code is the recursion unrolled for the declared tree, with the zeros of
//! each joint's axes and offsets folded away and shared terms named, in the manner
//! of RobCoGen), and the recursive Newton-Euler inverse dynamics the same way.
//!
//! Spatial vectors are Plücker coordinates in each body's own frame at its origin,
//! angular part first: motions `[omega; v]`, forces `[n; f]`.  A joint's transform
//! from the parent's coordinates to the child's is `X = [E 0; -E r~ E]`, `E` the
//! rotation (parent components to child) and `r` the child origin from the parent
//! origin in parent components (the joint models' placement with both joint frames,
//! [`Link`]).  A joint's motion subspace `S` and bias `c_J = S' u` come from
//! differentiating its relative velocity `v_J = [omega_J; E r']` with respect to its
//! speeds and along the motion, so every joint kind is covered without a case for it.
//!
//! Featherstone, Rigid Body Dynamics Algorithms (2008), tables 5.1 and 7.1.

use crate::spatial::{cross, transpose};
use crate::symbols::Symbols;
use crate::tape::Tape;
use symbolica::atom::Atom;

type V3 = [Atom; 3];
type M3 = [[Atom; 3]; 3];
pub type V6 = [Atom; 6];
type M6 = [[Atom; 6]; 6];

/// One body on its joint, as the spatial derivation places it.
pub struct Link {
    /// parent segment (`None` = ground)
    pub parent: Option<usize>,
    /// the body's rotation relative to the parent (body components to parent)
    pub rel: M3,
    /// the body origin from the parent origin, parent components
    pub r: V3,
    /// the body's angular velocity relative to the parent, body components
    pub omega_rel: V3,
    /// the joint's speeds (indices into the model's speeds)
    pub speeds: Vec<usize>,
    /// mass, centre of mass (body frame) and central inertia `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`
    pub mass: Atom,
    pub com: V3,
    pub inertia: Vec<Atom>,
}

fn zero6() -> V6 {
    std::array::from_fn(|_| Atom::num(0))
}

fn name6(tape: &mut Tape, name: &str, v: V6) -> V6 {
    let parts = ["wx", "wy", "wz", "vx", "vy", "vz"];
    let mut i = 0;
    v.map(|e| {
        let d = tape.define(&format!("{name}_{}", parts[i]), e);
        i += 1;
        d
    })
}

pub(crate) fn dot6(a: &[Atom], b: &[Atom]) -> Atom {
    let mut s = Atom::num(0);
    for (x, y) in a.iter().zip(b) {
        if !x.is_zero() && !y.is_zero() {
            s = s + x.clone() * y.clone();
        }
    }
    s
}

/// The joint transform `X` (parent coordinates to child) of a link.
fn transform(l: &Link) -> M6 {
    // E = rel^T; the lower-left block -E r~
    let e = transpose(&l.rel);
    let rx: M3 = [
        [Atom::num(0), -l.r[2].clone(), l.r[1].clone()],
        [l.r[2].clone(), Atom::num(0), -l.r[0].clone()],
        [-l.r[1].clone(), l.r[0].clone(), Atom::num(0)],
    ];
    let mut x: M6 = std::array::from_fn(|_| zero6());
    for i in 0..3 {
        for k in 0..3 {
            x[i][k] = e[i][k].clone();
            x[i + 3][k + 3] = e[i][k].clone();
            let mut s = Atom::num(0);
            for j in 0..3 {
                if !e[i][j].is_zero() && !rx[j][k].is_zero() {
                    s = s - e[i][j].clone() * rx[j][k].clone();
                }
            }
            x[i + 3][k] = s;
        }
    }
    x
}

fn mul6(m: &M6, v: &[Atom]) -> V6 {
    std::array::from_fn(|i| dot6(&m[i], v))
}

fn mul6_t(m: &M6, v: &[Atom]) -> V6 {
    std::array::from_fn(|i| {
        let col: Vec<Atom> = (0..6).map(|k| m[k][i].clone()).collect();
        dot6(&col, v)
    })
}

/// `v x_m w` (motion cross motion).
pub(crate) fn cross_m(v: &[Atom], w: &[Atom]) -> V6 {
    let a = cross(&v[..3], &w[..3]);
    let b = cross(&v[..3], &w[3..]);
    let c = cross(&v[3..], &w[..3]);
    [
        a[0].clone(),
        a[1].clone(),
        a[2].clone(),
        b[0].clone() + c[0].clone(),
        b[1].clone() + c[1].clone(),
        b[2].clone() + c[2].clone(),
    ]
}

/// `v x* f` (motion cross force).
pub(crate) fn cross_f(v: &[Atom], f: &[Atom]) -> V6 {
    let a = cross(&v[..3], &f[..3]);
    let b = cross(&v[3..], &f[3..]);
    let c = cross(&v[..3], &f[3..]);
    [
        a[0].clone() + b[0].clone(),
        a[1].clone() + b[1].clone(),
        a[2].clone() + b[2].clone(),
        c[0].clone(),
        c[1].clone(),
        c[2].clone(),
    ]
}

/// The body's spatial inertia at its origin, body coordinates:
/// `[I_c + m c~ c~^T, m c~; m c~^T, m 1]`.
fn spatial_inertia(l: &Link) -> M6 {
    let (m, c, i) = (&l.mass, &l.com, &l.inertia);
    let ic: M3 = [
        [i[0].clone(), i[3].clone(), i[4].clone()],
        [i[3].clone(), i[1].clone(), i[5].clone()],
        [i[4].clone(), i[5].clone(), i[2].clone()],
    ];
    let cx: M3 = [
        [Atom::num(0), -c[2].clone(), c[1].clone()],
        [c[2].clone(), Atom::num(0), -c[0].clone()],
        [-c[1].clone(), c[0].clone(), Atom::num(0)],
    ];
    let mut out: M6 = std::array::from_fn(|_| zero6());
    for a in 0..3 {
        for b in 0..3 {
            // (c~ c~^T)_ab = sum_k c~_ak c~_bk
            let mut s = ic[a][b].clone();
            for k in 0..3 {
                if !cx[a][k].is_zero() && !cx[b][k].is_zero() {
                    s = s + m.clone() * cx[a][k].clone() * cx[b][k].clone();
                }
            }
            out[a][b] = s;
            out[a][b + 3] = m.clone() * cx[a][b].clone();
            out[b + 3][a] = m.clone() * cx[a][b].clone();
        }
        out[a + 3][a + 3] = m.clone();
    }
    out
}

fn name_m6(tape: &mut Tape, name: &str, m: M6) -> M6 {
    // symmetric: name the upper triangle once
    let mut out: M6 = std::array::from_fn(|_| zero6());
    for i in 0..6 {
        for k in i..6 {
            let d = tape.define(&format!("{name}_{}{}", i + 1, k + 1), m[i][k].clone());
            out[i][k] = d.clone();
            out[k][i] = d;
        }
    }
    out
}

/// Per body: its transform, motion subspace (one column per speed), velocity, bias
/// acceleration `c`, spatial inertia and bias force, built outward.
pub struct Outward {
    x: M6,
    s: Vec<V6>,
    v: V6,
    c: V6,
    inertia: M6,
    bias: V6,
}

impl Outward {
    /// The joint's motion subspace in the body's coordinates, a column per speed.
    pub fn subspace(&self) -> &[V6] {
        &self.s
    }
}

pub fn outward(
    links: &[Link],
    order: &[usize],
    names: &[String],
    sy: &Symbols,
    tape: &mut Tape,
) -> Vec<Outward> {
    let dt = sy.dt();
    let mut out: Vec<Option<Outward>> = (0..links.len()).map(|_| None).collect();
    for &b in order {
        let l = &links[b];
        let name = &names[b];
        let x = transform(l);
        let x: M6 = std::array::from_fn(|i| {
            std::array::from_fn(|k| {
                tape.define(&format!("X{}{}_{name}", i + 1, k + 1), x[i][k].clone())
            })
        });
        // the joint's relative velocity [omega_J; E r'] and its partials
        let rdot: V3 = std::array::from_fn(|i| tape.derive(&l.r[i], &dt));
        let e_rdot: V3 = std::array::from_fn(|i| {
            (0..3).fold(Atom::num(0), |s, k| {
                s + l.rel[k][i].clone() * rdot[k].clone()
            })
        });
        let vj: V6 = [
            l.omega_rel[0].clone(),
            l.omega_rel[1].clone(),
            l.omega_rel[2].clone(),
            e_rdot[0].clone(),
            e_rdot[1].clone(),
            e_rdot[2].clone(),
        ];
        let vj = name6(tape, &format!("vJ_{name}"), vj);
        let s: Vec<V6> = l
            .speeds
            .iter()
            .map(|&k| std::array::from_fn(|i| tape.derive(&vj[i], &sy.d_u(k))))
            .collect();
        // c_J = S' u: the velocity-level time derivative of v_J (u' = 0)
        let cj: V6 = std::array::from_fn(|i| tape.derive(&vj[i], &dt));
        let v = match l.parent {
            Some(p) => {
                let xv = mul6(&x, &out[p].as_ref().expect("parents first").v);
                std::array::from_fn(|i| xv[i].clone() + vj[i].clone())
            }
            None => vj.clone(),
        };
        let v = name6(tape, &format!("v_{name}"), v);
        let vxvj = cross_m(&v, &vj);
        let c = name6(
            tape,
            &format!("c_{name}"),
            std::array::from_fn(|i| cj[i].clone() + vxvj[i].clone()),
        );
        let inertia = name_m6(tape, &format!("I_{name}"), spatial_inertia(l));
        let iv = mul6(&inertia, &v);
        let bias = name6(tape, &format!("pb_{name}"), cross_f(&v, &iv));
        out[b] = Some(Outward {
            x,
            s,
            v,
            c,
            inertia,
            bias,
        });
    }
    out.into_iter()
        .map(|o| o.expect("every body placed"))
        .collect()
}

/// The ground's acceleration that stands for gravity: `[0; -g]`.
fn base_acceleration(g: &V3) -> V6 {
    [
        Atom::num(0),
        Atom::num(0),
        Atom::num(0),
        -g[0].clone(),
        -g[1].clone(),
        -g[2].clone(),
    ]
}

/// `D^-1 B` for the small symmetric positive-definite `D` (one entry per speed of a
/// joint) by `L D L^T` on the tape; `b` holds the right-hand sides as columns.
fn solve_small(tape: &mut Tape, name: &str, d: &[Vec<Atom>], b: &[Vec<Atom>]) -> Vec<Vec<Atom>> {
    let k = d.len();
    if k == 1 {
        let inv = tape.define(&format!("Dinv_{name}"), Atom::num(1) / d[0][0].clone());
        return b
            .iter()
            .map(|col| vec![col[0].clone() * inv.clone()])
            .collect();
    }
    // L D L^T of d
    let mut l = vec![vec![Atom::num(0); k]; k];
    let mut diag = vec![Atom::num(0); k];
    for j in 0..k {
        let mut s = d[j][j].clone();
        for p in 0..j {
            s = s - l[j][p].clone() * l[j][p].clone() * diag[p].clone();
        }
        diag[j] = tape.define(&format!("Dd{}_{name}", j + 1), s);
        let inv = tape.define(
            &format!("Ddinv{}_{name}", j + 1),
            Atom::num(1) / diag[j].clone(),
        );
        l[j][j] = Atom::num(1);
        for i in j + 1..k {
            let mut s = d[i][j].clone();
            for p in 0..j {
                s = s - l[i][p].clone() * l[j][p].clone() * diag[p].clone();
            }
            l[i][j] = tape.define(&format!("DL{}{}_{name}", i + 1, j + 1), s * inv.clone());
        }
    }
    b.iter()
        .enumerate()
        .map(|(c, col)| {
            // forward, diagonal, backward
            let mut y = col.clone();
            for i in 0..k {
                for p in 0..i {
                    y[i] = y[i].clone() - l[i][p].clone() * y[p].clone();
                }
            }
            for i in 0..k {
                y[i] = tape.define(
                    &format!("Dy{}_{c}_{name}", i + 1),
                    y[i].clone() / diag[i].clone(),
                );
            }
            for i in (0..k).rev() {
                for p in i + 1..k {
                    y[i] = y[i].clone() - l[p][i].clone() * y[p].clone();
                }
                y[i] = tape.define(&format!("Dx{}_{c}_{name}", i + 1), y[i].clone());
            }
            y
        })
        .collect()
}

/// The articulated-body algorithm: the speeds' rates `u'` from the generalized forces
/// `tau` (the loads' virtual work, per speed) and gravity `g` (ground components).
pub fn accelerations(
    links: &[Link],
    ob: &[Outward],
    order: &[usize],
    names: &[String],
    tau: &[Atom],
    g: &V3,
    tape: &mut Tape,
) -> Vec<Atom> {
    let n = links.len();
    // articulated inertias and bias forces, handed inward
    let mut ia: Vec<M6> = ob.iter().map(|o| o.inertia.clone()).collect();
    let mut pa: Vec<V6> = ob.iter().map(|o| o.bias.clone()).collect();
    // what the outward pass needs of each joint: D^-1 U^T and D^-1 u
    struct Joint {
        dinv_ut: Vec<V6>,
        dinv_u: Vec<Atom>,
    }
    let mut joint: Vec<Option<Joint>> = (0..n).map(|_| None).collect();
    for &b in order.iter().rev() {
        let name = &names[b];
        let o = &ob[b];
        let iab = name_m6(tape, &format!("IA_{name}"), ia[b].clone());
        let pab = name6(tape, &format!("pA_{name}"), pa[b].clone());
        let k = o.s.len();
        // U = I_A S, D = S^T U, u = tau - S^T p_A
        let u_mat: Vec<V6> =
            o.s.iter()
                .enumerate()
                .map(|(j, s)| name6(tape, &format!("U{}_{name}", j + 1), mul6(&iab, s)))
                .collect();
        let d: Vec<Vec<Atom>> = (0..k)
            .map(|i| (0..k).map(|j| dot6(&o.s[i], &u_mat[j])).collect())
            .collect();
        let d: Vec<Vec<Atom>> = d
            .into_iter()
            .enumerate()
            .map(|(i, row)| {
                row.into_iter()
                    .enumerate()
                    .map(|(j, e)| tape.define(&format!("D{}{}_{name}", i + 1, j + 1), e))
                    .collect()
            })
            .collect();
        let uu: Vec<Atom> = links[b]
            .speeds
            .iter()
            .enumerate()
            .map(|(j, &sp)| {
                let e = tau[sp].clone() - dot6(&o.s[j], &pab);
                tape.define(&format!("u{}_{name}", j + 1), e)
            })
            .collect();
        // D^-1 U^T (k x 6, as six columns of k) and D^-1 u
        let cols: Vec<Vec<Atom>> = (0..6)
            .map(|i| u_mat.iter().map(|u| u[i].clone()).collect())
            .chain(std::iter::once(uu.clone()))
            .collect();
        let sol = solve_small(tape, name, &d, &cols);
        let dinv_ut: Vec<V6> = (0..k)
            .map(|j| std::array::from_fn(|i| sol[i][j].clone()))
            .collect();
        let dinv_u: Vec<Atom> = sol[6].clone();
        if let Some(p) = links[b].parent {
            // I_a = I_A - U D^-1 U^T,  p_a = p_A + I_a c + U D^-1 u
            let mut i_small: M6 = std::array::from_fn(|_| zero6());
            for r in 0..6 {
                for c in r..6 {
                    let mut s = iab[r][c].clone();
                    for j in 0..k {
                        if !u_mat[j][r].is_zero() && !dinv_ut[j][c].is_zero() {
                            s = s - u_mat[j][r].clone() * dinv_ut[j][c].clone();
                        }
                    }
                    i_small[r][c] = s.clone();
                    i_small[c][r] = s;
                }
            }
            let i_small = name_m6(tape, &format!("Ia_{name}"), i_small);
            let ic = mul6(&i_small, &o.c);
            let p_small: V6 = std::array::from_fn(|r| {
                let mut s = pab[r].clone() + ic[r].clone();
                for j in 0..k {
                    if !u_mat[j][r].is_zero() {
                        s = s + u_mat[j][r].clone() * dinv_u[j].clone();
                    }
                }
                s
            });
            let p_small = name6(tape, &format!("pa_{name}"), p_small);
            // to the parent: X^T I_a X and X^T p_a
            let x = &o.x;
            let mut ix: M6 = std::array::from_fn(|_| zero6());
            for r in 0..6 {
                for c in 0..6 {
                    let col: Vec<Atom> = (0..6).map(|j| x[j][c].clone()).collect();
                    ix[r][c] = dot6(&i_small[r], &col);
                }
            }
            let ix: M6 = std::array::from_fn(|r| {
                std::array::from_fn(|c| {
                    tape.define(&format!("IaX{}{}_{name}", r + 1, c + 1), ix[r][c].clone())
                })
            });
            for r in 0..6 {
                for c in r..6 {
                    let col_r: Vec<Atom> = (0..6).map(|j| x[j][r].clone()).collect();
                    let col_c: Vec<Atom> = (0..6).map(|j| ix[j][c].clone()).collect();
                    let add = dot6(&col_r, &col_c);
                    ia[p][r][c] = ia[p][r][c].clone() + add.clone();
                    if r != c {
                        ia[p][c][r] = ia[p][c][r].clone() + add;
                    }
                }
            }
            let xp = mul6_t(x, &p_small);
            for r in 0..6 {
                pa[p][r] = pa[p][r].clone() + xp[r].clone();
            }
        }
        joint[b] = Some(Joint { dinv_ut, dinv_u });
    }
    // outward: a' = X a_p + c, u' = D^-1 u - D^-1 U^T a', a = a' + S u'
    let a0 = base_acceleration(g);
    let mut acc: Vec<Option<V6>> = (0..n).map(|_| None).collect();
    let mut udot = vec![Atom::num(0); tau.len()];
    for &b in order {
        let name = &names[b];
        let o = &ob[b];
        let j = joint[b].as_ref().expect("inward pass done");
        let ap = match links[b].parent {
            Some(p) => acc[p].clone().expect("parents first"),
            None => a0.clone(),
        };
        let xa = mul6(&o.x, &ap);
        let a1 = name6(
            tape,
            &format!("a1_{name}"),
            std::array::from_fn(|i| xa[i].clone() + o.c[i].clone()),
        );
        let mut a = a1.clone();
        for (jj, &sp) in links[b].speeds.iter().enumerate() {
            let e = j.dinv_u[jj].clone() - dot6(&j.dinv_ut[jj], &a1);
            let e = tape.define(&format!("u{}_dot_{name}", jj + 1), e);
            udot[sp] = e.clone();
            for i in 0..6 {
                if !o.s[jj][i].is_zero() {
                    a[i] = a[i].clone() + o.s[jj][i].clone() * e.clone();
                }
            }
        }
        acc[b] = Some(name6(tape, &format!("a_{name}"), a));
    }
    udot
}

/// Recursive Newton-Euler: the generalized forces `tau = M(q) a + b(q, u)` (gravity
/// `g` included, loads not) that give the speeds the rates `a`.
pub fn inverse_dynamics(
    links: &[Link],
    ob: &[Outward],
    order: &[usize],
    names: &[String],
    a: &[Atom],
    g: &V3,
    tape: &mut Tape,
) -> Vec<Atom> {
    let n = links.len();
    let a0 = base_acceleration(g);
    // outward: a_b = X a_p + S a_J + c; f_b = I a_b + v x* I v
    let mut acc: Vec<Option<V6>> = (0..n).map(|_| None).collect();
    let mut force: Vec<V6> = (0..n).map(|_| zero6()).collect();
    for &b in order {
        let name = &names[b];
        let o = &ob[b];
        let ap = match links[b].parent {
            Some(p) => acc[p].clone().expect("parents first"),
            None => a0.clone(),
        };
        let xa = mul6(&o.x, &ap);
        let mut ab: V6 = std::array::from_fn(|i| xa[i].clone() + o.c[i].clone());
        for (j, &sp) in links[b].speeds.iter().enumerate() {
            for i in 0..6 {
                if !o.s[j][i].is_zero() {
                    ab[i] = ab[i].clone() + o.s[j][i].clone() * a[sp].clone();
                }
            }
        }
        let ab = name6(tape, &format!("aid_{name}"), ab);
        let ia = mul6(&o.inertia, &ab);
        force[b] = std::array::from_fn(|i| ia[i].clone() + o.bias[i].clone());
        acc[b] = Some(ab);
    }
    // inward: tau_J = S^T f, f_p += X^T f
    let mut tau = vec![Atom::num(0); a.len()];
    for &b in order.iter().rev() {
        let name = &names[b];
        let f = name6(tape, &format!("fid_{name}"), force[b].clone());
        for (j, &sp) in links[b].speeds.iter().enumerate() {
            tau[sp] = tape.define(&format!("tau{}_{name}", j + 1), dot6(&ob[b].s[j], &f));
        }
        if let Some(p) = links[b].parent {
            let xf = mul6_t(&ob[b].x, &f);
            for i in 0..6 {
                force[p][i] = force[p][i].clone() + xf[i].clone();
            }
        }
    }
    tau
}
