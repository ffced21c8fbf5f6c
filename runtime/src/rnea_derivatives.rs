//! The analytical inverse-dynamics derivatives' dynamics and pair products.  The
//! generated code computes, per speed, the kinematics, in ground coordinates at zero
//! accelerations (the generator's `spatial_derivatives.rs` says which and why): the
//! motion subspace, the body's velocity and acceleration and its parent's, `psi'`, and
//! the body's inertia about the ground origin.  The rest is the same for every model, so
//! it lives here, over contiguous speeds (the layout `terms[component][speed]`, so the
//! compiler vectorises across speeds): each body's momentum, force and velocity
//! operator, the subtrees' composites, the inverse dynamics at rest, [`accelerate`]'s
//! correction for the accelerations (they enter linearly), the per-speed products
//! `Y S`, `B^T S`, `G_q`, `G_u`, and every entry of the mass matrix, `d tau/d q` and
//! `d tau/d u` as one or two dot products of a row speed's vectors with a column
//! speed's, in tiles.

use crate::lanes::{self, Lanes};
use crate::ldlt::Ldlt;
use crate::ModelError;
use nalgebra::SMatrix;

/// What the generated code writes per speed, in order, with each vector's length (the
/// generator reads this table): the motion subspace `S`, the body's velocity `v` and
/// acceleration at rest `a`, its parent's `v_p` and `a_p` (gravity as the ground's
/// acceleration), `psi' = v_p x S`, and the body's inertia about the ground origin with
/// the bodies welded to it (mass, first moment, rotational inertia
/// `[xx, yy, zz, xy, xz, yz]`).
pub const TERMS: [(&str, usize); 7] = [
    ("S", 6),
    ("v", 6),
    ("a", 6),
    ("v_p", 6),
    ("a_p", 6),
    ("psi_d", 6),
    ("Y", 10),
];
/// What the runtime makes of them, after them in the workspace: the subtree's velocity
/// operator `B = [sym - l~, 0; -2 p~, 0]` (`sym` as `Y`'s, then `l`, `p`) and force
/// `F` (with `Y`, the last of the terms, which [`composites`] turns from the body's
/// inertia into the subtree's in place), `psi''`, `Y S`, the angular part of `B^T S`,
/// `G_q` and `G_u`.
const MADE: [(&str, usize); 7] = [
    ("B", 12),
    ("F", 6),
    ("psi_dd", 6),
    ("YS", 6),
    ("BS", 3),
    ("G_q", 6),
    ("G_u", 6),
];

/// Where entry `k` of a layout table starts: the lengths before it summed.
const fn start(table: &[(&str, usize)], k: usize) -> usize {
    let mut at = 0;
    let mut i = 0;
    while i < k {
        at += table[i].1;
        i += 1;
    }
    at
}

/// Numbers per speed the generated code writes.
pub const RNEA_TERMS: usize = start(&TERMS, TERMS.len());
const S: usize = start(&TERMS, 0);
const V: usize = start(&TERMS, 1);
const A: usize = start(&TERMS, 2);
const V_P: usize = start(&TERMS, 3);
const A_P: usize = start(&TERMS, 4);
const PSI_D: usize = start(&TERMS, 5);
/// the body's inertia, then (after [`composites`]) its subtree's
const Y: usize = start(&TERMS, 6);
/// Numbers per speed of the whole workspace: the generated terms, then [`MADE`].
pub const RNEA_WORK: usize = RNEA_TERMS + start(&MADE, MADE.len());
const B: usize = RNEA_TERMS + start(&MADE, 0);
const F: usize = RNEA_TERMS + start(&MADE, 1);
const PSI_DD: usize = RNEA_TERMS + start(&MADE, 2);
const YS: usize = RNEA_TERMS + start(&MADE, 3);
const BS: usize = RNEA_TERMS + start(&MADE, 4);
const G_Q: usize = RNEA_TERMS + start(&MADE, 5);
const G_U: usize = RNEA_TERMS + start(&MADE, 6);
// the generated code asserts 46; the workspace's rows are 91; the composites add `Y`,
// `B` and `F` up the tree as one run of rows
const _: () = assert!(RNEA_TERMS == 46 && RNEA_WORK == 91 && Y + 10 == B && B + 12 == F);

/// The per-speed workspace: the generated terms in its first [`RNEA_TERMS`] rows.
pub type Terms<const NV: usize> = [[f64; NV]; RNEA_WORK];

/// A speed without a parent speed (its joint's parent is the ground, or welded to it).
pub const NO_PARENT: usize = usize::MAX;

type V6 = [f64; 6];

/// Run `$tile::<R, W>(i0, j0)` over tiles covering the `NV x NV` pairs: blocks of
/// [`ROWS`] rows (then 2, then 1) by blocks of 8 columns (then 4, 2, 1).  A
/// macro, not a function taking a closure: closures do not inherit the caller's target
/// features, and the tiles must be compiled with them.
macro_rules! for_each_tile {
    ($nv:expr, $tile:ident) => {{
        let nv = $nv;
        macro_rules! columns {
            ($r:expr, $i0:expr) => {{
                let mut j0 = 0;
                while j0 + 8 <= nv {
                    $tile!($r, 8, $i0, j0);
                    j0 += 8;
                }
                if j0 + 4 <= nv {
                    $tile!($r, 4, $i0, j0);
                    j0 += 4;
                }
                if j0 + 2 <= nv {
                    $tile!($r, 2, $i0, j0);
                    j0 += 2;
                }
                if j0 < nv {
                    $tile!($r, 1, $i0, j0);
                }
            }};
        }
        let mut i0 = 0;
        while i0 + ROWS <= nv {
            columns!(ROWS, i0);
            i0 += ROWS;
        }
        if i0 + 2 <= nv {
            columns!(2, i0);
            i0 += 2;
        }
        if i0 < nv {
            columns!(1, i0);
        }
    }};
}

/// How a model's speeds hang together, for the pairing and the correction: `relation`
/// (see [`assemble_with`]), each speed's parent speed ([`NO_PARENT`] at the ground), the
/// speeds parents first, and whether that order is the speeds' own.
pub struct SpeedTree<const NV: usize> {
    pub relation: [[u8; NV]; NV],
    pub parent: [usize; NV],
    pub order: [usize; NV],
    pub ordered: bool,
}

/// The mass matrix into `m` and the inverse dynamics' partials at the speeds' rates `a`
/// added to `rows`, from the generated terms.
pub fn partials_at<const NV: usize, const NX: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    a: &[f64; NV],
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) {
    mass_stage(terms, tree, m);
    rates_stage(terms, tree, a, rows);
}

/// The inverse dynamics at zero accelerations less the loads' generalized forces,
/// `tau_0 = S . F - Q`, once [`partials_at`]'s first stage has made the composites.
fn at_rest<const NV: usize>(terms: &Terms<NV>, applied: &[f64; NV]) -> [f64; NV] {
    std::array::from_fn(|j| {
        let s: V6 = column(terms, S, j);
        let f: V6 = column(terms, F, j);
        (0..6).map(|k| s[k] * f[k]).sum::<f64>() - applied[j]
    })
}

/// [`partials_at`] at the model's own accelerations `u' = -M^-1 tau_0` (`tau_0` the
/// inverse dynamics at zero accelerations less the loads' generalized forces
/// `applied`), with the mass matrix's factor into `chol`, which the Jacobian's solve
/// reuses; a mass matrix that is not positive definite is an error naming `q`.
#[allow(clippy::too_many_arguments)]
pub fn partials_at_own_rates<const NV: usize, const NX: usize>(
    q: &[f64],
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    applied: &[f64; NV],
    m: &mut SMatrix<f64, NV, NV>,
    chol: &mut Ldlt<NV>,
    rows: &mut [[f64; NX]; NV],
) -> Result<(), ModelError> {
    mass_stage(terms, tree, m);
    let tau0 = at_rest(terms, applied);
    if !chol.factor_into(m) {
        return Err(ModelError::SingularMassMatrix { q: q.to_vec() });
    }
    let mut a = tau0.map(|t| -t);
    chol.solve_in_place(&mut a);
    rates_stage(terms, tree, &a, rows);
    Ok(())
}

/// The bodies' dynamics, the composites, `psi''`, `Y S` and the mass matrix.
fn mass_stage<const NV: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    m: &mut SMatrix<f64, NV, NV>,
) {
    match lanes::widest() {
        // SAFETY (both): `widest` found the tier's features on this CPU.
        #[cfg(target_arch = "x86_64")]
        Lanes::Avx512 => unsafe { mass_stage_avx512(terms, tree, m) },
        #[cfg(target_arch = "x86_64")]
        Lanes::Avx2 => unsafe { mass_stage_avx2(terms, tree, m) },
        _ => mass_stage_with::<NV, false>(terms, tree, m),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn mass_stage_avx2<const NV: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    m: &mut SMatrix<f64, NV, NV>,
) {
    mass_stage_with::<NV, true>(terms, tree, m);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn mass_stage_avx512<const NV: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    m: &mut SMatrix<f64, NV, NV>,
) {
    mass_stage_with::<NV, true>(terms, tree, m);
}

#[inline(always)]
fn mass_stage_with<const NV: usize, const FMA: bool>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    m: &mut SMatrix<f64, NV, NV>,
) {
    bodies(terms);
    composites(terms, &tree.parent, &tree.order);
    inertia_times_subspace(terms);
    mass_matrix_with::<NV, FMA>(terms, &tree.relation, tree.ordered, m);
}

/// The correction for the rates `a`, the per-speed products and the pairs.
fn rates_stage<const NV: usize, const NX: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    a: &[f64; NV],
    rows: &mut [[f64; NX]; NV],
) {
    assert_eq!(NX, 2 * NV, "rows of {NX} for {NV} speeds");
    match lanes::widest() {
        // SAFETY (both): `widest` found the tier's features on this CPU.
        #[cfg(target_arch = "x86_64")]
        Lanes::Avx512 => unsafe { rates_stage_avx512(terms, tree, a, rows) },
        #[cfg(target_arch = "x86_64")]
        Lanes::Avx2 => unsafe { rates_stage_avx2(terms, tree, a, rows) },
        _ => rates_stage_with::<NV, NX, false>(terms, tree, a, rows),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn rates_stage_avx2<const NV: usize, const NX: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    a: &[f64; NV],
    rows: &mut [[f64; NX]; NV],
) {
    rates_stage_with::<NV, NX, true>(terms, tree, a, rows);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn rates_stage_avx512<const NV: usize, const NX: usize>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    a: &[f64; NV],
    rows: &mut [[f64; NX]; NV],
) {
    rates_stage_with::<NV, NX, true>(terms, tree, a, rows);
}

#[inline(always)]
fn rates_stage_with<const NV: usize, const NX: usize, const FMA: bool>(
    terms: &mut Terms<NV>,
    tree: &SpeedTree<NV>,
    a: &[f64; NV],
    rows: &mut [[f64; NX]; NV],
) {
    accelerate(terms, &tree.parent, &tree.order, a);
    operators(terms);
    assemble_with::<NV, NX, FMA>(terms, &tree.relation, rows);
}

#[inline(always)]
fn column<const NV: usize, const K: usize>(terms: &Terms<NV>, start: usize, j: usize) -> [f64; K] {
    std::array::from_fn(|k| terms[start + k][j])
}

#[inline(always)]
fn cross3(a: &[f64], b: &[f64]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `v x m` (motion cross motion).
#[inline(always)]
fn cross_motion(v: &V6, m: &V6) -> V6 {
    let a = cross3(&v[..3], &m[..3]);
    let b = cross3(&v[..3], &m[3..]);
    let c = cross3(&v[3..], &m[..3]);
    [a[0], a[1], a[2], b[0] + c[0], b[1] + c[1], b[2] + c[2]]
}

/// `v x* f` (motion cross force).
#[inline(always)]
fn cross_force(v: &V6, f: &V6) -> V6 {
    let a = cross3(&v[..3], &f[..3]);
    let b = cross3(&v[3..], &f[3..]);
    let c = cross3(&v[..3], &f[3..]);
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], c[0], c[1], c[2]]
}

/// `Y x` for the composite inertia `y` (`[m, h, I]`) and a motion `x = [w; n]`:
/// `[I w + h x n; m n - h x w]`.
#[inline(always)]
fn inertia_apply(y: &[f64; 10], x: &V6) -> V6 {
    let (m, h, i) = (y[0], &y[1..4], &y[4..10]);
    let hn = cross3(h, &x[3..]);
    let hw = cross3(h, &x[..3]);
    [
        i[0] * x[0] + i[3] * x[1] + i[4] * x[2] + hn[0],
        i[3] * x[0] + i[1] * x[1] + i[5] * x[2] + hn[1],
        i[4] * x[0] + i[5] * x[1] + i[2] * x[2] + hn[2],
        m * x[3] - hw[0],
        m * x[4] - hw[1],
        m * x[5] - hw[2],
    ]
}

/// Per speed, side by side: the body's momentum `Y v`, its force at rest
/// `Y a + v x* (Y v)` and its velocity operator `B` (the change of its inertial force
/// with its velocity, `B x = -Y (v x x) + x x* (Y v) + v x* (Y x)`, in ground
/// coordinates `[T 0; -2 p~ 0]` with `T = w~ I - I w~ - (n h^T + h n^T - 2 (h . n) 1) - L~`,
/// `[L; p] = Y v`, `v = [w; n]`), written as the subtree's before [`composites`]; `psi''`.
#[inline(always)]
fn bodies<const NV: usize>(terms: &mut Terms<NV>) {
    for j in 0..NV {
        let s: V6 = column(terms, S, j);
        let v: V6 = column(terms, V, j);
        let a: V6 = column(terms, A, j);
        let vp: V6 = column(terms, V_P, j);
        let ap: V6 = column(terms, A_P, j);
        let psi_d: V6 = column(terms, PSI_D, j);
        let y: [f64; 10] = column(terms, Y, j);
        let mom = inertia_apply(&y, &v);
        let ya = inertia_apply(&y, &a);
        let vm = cross_force(&v, &mom);
        let (w, n, h, i) = (&v[..3], &v[3..], &y[1..4], &y[4..10]);
        // w~ I (its transpose is -I w~, so w~ I - I w~ is its symmetric part twice)
        let wi = |r: usize, c: usize| -> f64 {
            let col = |k: usize| match (k, c) {
                (0, 0) => i[0],
                (1, 1) => i[1],
                (2, 2) => i[2],
                (0, 1) | (1, 0) => i[3],
                (0, 2) | (2, 0) => i[4],
                _ => i[5],
            };
            match r {
                0 => -w[2] * col(1) + w[1] * col(2),
                1 => w[2] * col(0) - w[0] * col(2),
                _ => -w[1] * col(0) + w[0] * col(1),
            }
        };
        let hn = h[0] * n[0] + h[1] * n[1] + h[2] * n[2];
        let idx = [(0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)];
        for (e, &(r, c)) in idx.iter().enumerate() {
            let mut outer = n[r] * h[c] + h[r] * n[c];
            if r == c {
                outer -= 2.0 * hn;
            }
            terms[B + e][j] = wi(r, c) + wi(c, r) - outer;
        }
        for k in 0..3 {
            terms[B + 6 + k][j] = mom[k];
            terms[B + 9 + k][j] = mom[3 + k];
        }
        let axs = cross_motion(&ap, &s);
        let vpsi = cross_motion(&vp, &psi_d);
        for k in 0..6 {
            terms[F + k][j] = ya[k] + vm[k];
            terms[PSI_DD + k][j] = axs[k] + vpsi[k];
        }
    }
}

/// Each subtree's inertia, velocity operator and force: the bodies' summed up the tree
/// (in ground coordinates about one origin they add without transforms).
#[inline(always)]
fn composites<const NV: usize>(terms: &mut Terms<NV>, parent: &[usize; NV], order: &[usize; NV]) {
    for &j in order.iter().rev() {
        let p = parent[j];
        if p == NO_PARENT {
            continue;
        }
        for k in Y..F + 6 {
            terms[k][p] += terms[k][j];
        }
    }
}

/// Add to the terms, made at zero accelerations, what the speeds' rates `a` change:
/// each body's acceleration by `da = da_p + S a` (ground coordinates need no
/// transform), so `psi''_j` by `da_p x S_j` and the subtree's force by
/// `dF_j = Y_j da_p + sum_{k in subtree} a_k Y_k S_k`.  `parent[j]` is the speed of
/// the body `j`'s joint hangs from ([`NO_PARENT`] at the ground) and `order` the speeds
/// parents first; `Y S` must be there ([`inertia_times_subspace`]).
#[inline(always)]
fn accelerate<const NV: usize>(
    terms: &mut Terms<NV>,
    parent: &[usize; NV],
    order: &[usize; NV],
    a: &[f64; NV],
) {
    // down the tree: each speed's body's change of acceleration, and its parent's (by
    // component, as the per-speed products below read it)
    let mut da = [[0.0; 6]; NV];
    let mut dap = [[0.0; NV]; 6];
    for &j in order {
        let s: V6 = column(terms, S, j);
        let base = if parent[j] == NO_PARENT {
            [0.0; 6]
        } else {
            da[parent[j]]
        };
        for k in 0..6 {
            dap[k][j] = base[k];
        }
        da[j] = std::array::from_fn(|k| base[k] + s[k] * a[j]);
    }
    // up: each subtree's sum of a_k Y_k S_k, by component
    let mut zc = [[0.0; NV]; 6];
    for &j in order.iter().rev() {
        for k in 0..6 {
            zc[k][j] += terms[YS + k][j] * a[j];
        }
        if parent[j] != NO_PARENT {
            let p = parent[j];
            for k in 0..6 {
                zc[k][p] += zc[k][j];
            }
        }
    }
    for j in 0..NV {
        let dp: V6 = std::array::from_fn(|k| dap[k][j]);
        let s: V6 = column(terms, S, j);
        let y: [f64; 10] = column(terms, Y, j);
        let yd = inertia_apply(&y, &dp);
        let dpsi = cross_motion(&dp, &s);
        for k in 0..6 {
            terms[F + k][j] += yd[k] + zc[k][j];
            terms[PSI_DD + k][j] += dpsi[k];
        }
    }
}

/// `Y S` per speed.
#[inline(always)]
fn inertia_times_subspace<const NV: usize>(terms: &mut Terms<NV>) {
    for j in 0..NV {
        let s: V6 = column(terms, S, j);
        let y: [f64; 10] = column(terms, Y, j);
        let ys = inertia_apply(&y, &s);
        for k in 0..6 {
            terms[YS + k][j] = ys[k];
        }
    }
}

/// `B x = [sym x_w - l x x_w; -2 p x x_w]` for the velocity operator `b`
/// (`[sym, l, p]`).
#[inline(always)]
fn operator_apply(b: &[f64; 12], x: &V6) -> V6 {
    let (sym, l, p) = (&b[..6], &b[6..9], &b[9..12]);
    let sw = sym_apply(sym, &x[..3]);
    let lw = cross3(l, &x[..3]);
    let pw = cross3(p, &x[..3]);
    [
        sw[0] - lw[0],
        sw[1] - lw[1],
        sw[2] - lw[2],
        -2.0 * pw[0],
        -2.0 * pw[1],
        -2.0 * pw[2],
    ]
}

/// The angular part of `B^T x`: `sym x_w + l x x_w + 2 p x x_n` (its linear part is zero).
#[inline(always)]
fn operator_apply_t(b: &[f64; 12], x: &V6) -> [f64; 3] {
    let (sym, l, p) = (&b[..6], &b[6..9], &b[9..12]);
    let sw = sym_apply(sym, &x[..3]);
    let lw = cross3(l, &x[..3]);
    let pn = cross3(p, &x[3..]);
    std::array::from_fn(|i| sw[i] + lw[i] + 2.0 * pn[i])
}

/// A symmetric `[xx, yy, zz, xy, xz, yz]` times a 3-vector.
#[inline(always)]
fn sym_apply(i: &[f64], x: &[f64]) -> [f64; 3] {
    [
        i[0] * x[0] + i[3] * x[1] + i[4] * x[2],
        i[3] * x[0] + i[1] * x[1] + i[5] * x[2],
        i[4] * x[0] + i[5] * x[1] + i[2] * x[2],
    ]
}

/// Per speed, from the corrected terms: the angular part of `B^T S`,
/// `G_q = S x* F + Y psi'' + B psi'` and `G_u = Y psi_u + B S` with `psi_u = 2 psi'`.
#[inline(always)]
fn operators<const NV: usize>(terms: &mut Terms<NV>) {
    for j in 0..NV {
        let s: V6 = column(terms, S, j);
        let y: [f64; 10] = column(terms, Y, j);
        let b: [f64; 12] = column(terms, B, j);
        let psi_d: V6 = column(terms, PSI_D, j);
        let psi_dd: V6 = column(terms, PSI_DD, j);
        let f: V6 = column(terms, F, j);
        let bs = operator_apply_t(&b, &s);
        let sf = cross_force(&s, &f);
        let ypdd = inertia_apply(&y, &psi_dd);
        let bpd = operator_apply(&b, &psi_d);
        let ypd = inertia_apply(&y, &psi_d);
        let bsv = operator_apply(&b, &s);
        for k in 0..3 {
            terms[BS + k][j] = bs[k];
        }
        for k in 0..6 {
            terms[G_Q + k][j] = sf[k] + ypdd[k] + bpd[k];
            terms[G_U + k][j] = 2.0 * ypd[k] + bsv[k];
        }
    }
}

/// The mass matrix into `m`: `M_ij = (Y_i S_i) . S_j` where `j`'s joint is `i`'s or an
/// ancestor of it (`tree[i][j] == 1`, see [`SpeedTree`]), zero across branches; with
/// `ordered` only `j <= i` is visited.
#[inline(always)]
fn mass_matrix_with<const NV: usize, const FMA: bool>(
    terms: &Terms<NV>,
    tree: &[[u8; NV]; NV],
    ordered: bool,
    m: &mut SMatrix<f64, NV, NV>,
) {
    for i in 0..NV {
        let ys: V6 = column(terms, YS, i);
        let end = if ordered { i + 1 } else { NV };
        let mut j = 0;
        macro_rules! block {
            ($w:expr) => {{
                let mut acc = [0.0; $w];
                for (k, &x) in ys.iter().enumerate() {
                    let col: &[f64; $w] = terms[S + k][j..j + $w].try_into().expect("inside");
                    for w in 0..$w {
                        acc[w] = if FMA {
                            x.mul_add(col[w], acc[w])
                        } else {
                            acc[w] + x * col[w]
                        };
                    }
                }
                for (o, v) in acc.into_iter().enumerate() {
                    let j = j + o;
                    let e = if tree[i][j] == 1 {
                        v
                    } else if tree[j][i] == 1 {
                        m[(i, j)]
                    } else {
                        0.0
                    };
                    m[(i, j)] = e;
                    m[(j, i)] = e;
                }
                j += $w;
            }};
        }
        while j + 8 <= end {
            block!(8);
        }
        if j + 4 <= end {
            block!(4);
        }
        while j < end {
            block!(1);
        }
    }
}

/// Rows of a tile of the pair products.
const ROWS: usize = 4;

/// Whether any pair of the tile has relation `rel`.
#[inline(always)]
fn any<const NV: usize, const R: usize, const W: usize>(
    tree: &[[u8; NV]; NV],
    i0: usize,
    j0: usize,
    rel: u8,
) -> bool {
    (0..R).any(|r| tree[i0 + r][j0..j0 + W].contains(&rel))
}

/// `acc[r][w] += sum_k terms[a + k][i0 + r] * terms[b + k][j0 + w]` for `k < len`: a
/// tile of a row speed's vectors against a column speed's, every column vector read
/// used by all the tile's rows.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn tile_sum<const NV: usize, const R: usize, const W: usize, const FMA: bool>(
    acc: &mut [[f64; W]; R],
    terms: &Terms<NV>,
    a: usize,
    b: usize,
    len: usize,
    i0: usize,
    j0: usize,
) {
    for k in 0..len {
        let col: &[f64; W] = terms[b + k][j0..j0 + W].try_into().expect("inside");
        for (r, acc_r) in acc.iter_mut().enumerate() {
            let x = terms[a + k][i0 + r];
            for w in 0..W {
                acc_r[w] = if FMA {
                    x.mul_add(col[w], acc_r[w])
                } else {
                    acc_r[w] + x * col[w]
                };
            }
        }
    }
}

/// Add the inverse dynamics' partials to `rows` (row `i` holds `d tau_i/d q` in its
/// first `NV` entries and `d tau_i/d u` in the next `NV`, the loads' own partials
/// already there) from the per-speed `terms` (after [`accelerate`] and [`operators`])
/// and each pair's relation `tree[i][j]`: 1 where `j`'s joint is `i`'s or an ancestor
/// of it, 2 where `i`'s joint is an ancestor of `j`'s, 0 otherwise; tiles wholly of
/// other relations are skipped.
#[inline(always)]
fn assemble_with<const NV: usize, const NX: usize, const FMA: bool>(
    terms: &Terms<NV>,
    tree: &[[u8; NV]; NV],
    rows: &mut [[f64; NX]; NV],
) {
    macro_rules! tile {
        ($r:expr, $w:expr, $i0:expr, $j0:expr) => {
            pairs_tile::<NV, NX, { $r }, { $w }, FMA>(terms, tree, $i0, $j0, rows)
        };
    }
    for_each_tile!(NV, tile);
}

/// A tile of `d tau/d q` and `d tau/d u`: where `j`'s joint supports `i`'s,
/// `S_i . (Y_i psi''_j + B_i psi'_j)` and for `u` the same with `psi_u = 2 psi'` and `S_j`
/// (`Y` symmetric, so `(Y_i S_i) . psi''_j`; `B` acts on angular parts); where `i`'s
/// supports `j`'s, `S_i . G_j`.
#[inline(always)]
fn pairs_tile<const NV: usize, const NX: usize, const R: usize, const W: usize, const FMA: bool>(
    terms: &Terms<NV>,
    tree: &[[u8; NV]; NV],
    i0: usize,
    j0: usize,
    rows: &mut [[f64; NX]; NV],
) {
    if any::<NV, R, W>(tree, i0, j0, 1) {
        let (mut q, mut u) = ([[0.0; W]; R], [[0.0; W]; R]);
        tile_sum::<NV, R, W, FMA>(&mut q, terms, YS, PSI_DD, 6, i0, j0);
        tile_sum::<NV, R, W, FMA>(&mut q, terms, BS, PSI_D, 3, i0, j0);
        tile_sum::<NV, R, W, FMA>(&mut u, terms, YS, PSI_D, 6, i0, j0);
        for e in u.iter_mut().flatten() {
            *e *= 2.0;
        }
        tile_sum::<NV, R, W, FMA>(&mut u, terms, BS, S, 3, i0, j0);
        put::<NV, NX, R, W>(tree, 1, &q, &u, i0, j0, rows);
    }
    if any::<NV, R, W>(tree, i0, j0, 2) {
        let (mut q, mut u) = ([[0.0; W]; R], [[0.0; W]; R]);
        tile_sum::<NV, R, W, FMA>(&mut q, terms, S, G_Q, 6, i0, j0);
        tile_sum::<NV, R, W, FMA>(&mut u, terms, S, G_U, 6, i0, j0);
        put::<NV, NX, R, W>(tree, 2, &q, &u, i0, j0, rows);
    }
}

/// Add a tile's `d tau/d q` and `d tau/d u` entries where the pair's relation is `rel`.
#[inline(always)]
fn put<const NV: usize, const NX: usize, const R: usize, const W: usize>(
    tree: &[[u8; NV]; NV],
    rel: u8,
    q: &[[f64; W]; R],
    u: &[[f64; W]; R],
    i0: usize,
    j0: usize,
    rows: &mut [[f64; NX]; NV],
) {
    let whole = (0..R).all(|r| tree[i0 + r][j0..j0 + W].iter().all(|&t| t == rel));
    for r in 0..R {
        let i = i0 + r;
        if whole {
            // the common case, without a test per entry
            for w in 0..W {
                rows[i][j0 + w] += q[r][w];
            }
            for w in 0..W {
                rows[i][NV + j0 + w] += u[r][w];
            }
            continue;
        }
        for w in 0..W {
            let j = j0 + w;
            if tree[i][j] == rel {
                rows[i][j] += q[r][w];
                rows[i][NV + j] += u[r][w];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const NV: usize = 7;

    /// A branched tree declared out of order: 0 - 1 - 2 and 0 - 3 - 4, 5 on 2, 6 on 0,
    /// with the relation the pairing reads.
    fn branched() -> ([[u8; NV]; NV], [usize; NV]) {
        let parent = [NO_PARENT, 0, 1, 0, 3, 2, 0];
        let supports = |a: usize, mut b: usize| loop {
            if a == b {
                return true;
            }
            if parent[b] == NO_PARENT {
                return false;
            }
            b = parent[b];
        };
        let rel = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                if supports(j, i) {
                    1
                } else if supports(i, j) {
                    2
                } else {
                    0
                }
            })
        });
        (rel, parent)
    }

    fn random_terms(seed: &mut u64) -> Terms<NV> {
        let mut next = || {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        std::array::from_fn(|_| std::array::from_fn(|_| next()))
    }

    fn dot(t: &Terms<NV>, a: usize, i: usize, b: usize, j: usize, n: usize) -> f64 {
        (0..n).map(|k| t[a + k][i] * t[b + k][j]).sum()
    }

    /// The tiles give every pair's formula of the module's header, pair by pair.
    #[test]
    fn tiles_pair_up_like_the_formulas() {
        let (rel, _) = branched();
        let mut seed = 3;
        let t = random_terms(&mut seed);
        let loads: [[f64; 2 * NV]; NV] =
            std::array::from_fn(|i| std::array::from_fn(|c| (i * 31 + c) as f64 * 1e-3));
        let mut rows = loads;
        let mut m = SMatrix::<f64, NV, NV>::zeros();
        mass_matrix_with::<NV, false>(&t, &rel, false, &mut m);
        assemble_with::<NV, { 2 * NV }, false>(&t, &rel, &mut rows);
        for i in 0..NV {
            for j in 0..NV {
                let (q, u, mij) = match rel[i][j] {
                    1 => (
                        dot(&t, YS, i, PSI_DD, j, 6) + dot(&t, BS, i, PSI_D, j, 3),
                        2.0 * dot(&t, YS, i, PSI_D, j, 6) + dot(&t, BS, i, S, j, 3),
                        dot(&t, YS, i, S, j, 6),
                    ),
                    2 => (
                        dot(&t, S, i, G_Q, j, 6),
                        dot(&t, S, i, G_U, j, 6),
                        dot(&t, YS, j, S, i, 6),
                    ),
                    _ => (0.0, 0.0, 0.0),
                };
                assert!((rows[i][j] - loads[i][j] - q).abs() < 1e-14, "q ({i}, {j})");
                assert!(
                    (rows[i][NV + j] - loads[i][NV + j] - u).abs() < 1e-14,
                    "u ({i}, {j})"
                );
                assert!((m[(i, j)] - mij).abs() < 1e-14, "M ({i}, {j})");
            }
        }
    }

    /// The stages give the same bits in 256- and 512-bit registers (where the CPU has
    /// both), and the portable ones agree with them to rounding.
    #[test]
    fn the_fused_tiers_agree_to_the_bit() {
        let (relation, parent) = branched();
        let order = [0, 1, 3, 6, 2, 4, 5];
        let tree = SpeedTree {
            relation,
            parent,
            order,
            ordered: false,
        };
        let mut seed = 11;
        let t = random_terms(&mut seed);
        let a: [f64; NV] = std::array::from_fn(|i| (i as f64 - 3.0) * 0.3);
        let run = |tier: Lanes| {
            let (mut x, mut m) = (t, SMatrix::<f64, NV, NV>::zeros());
            let mut rows = [[0.0; 2 * NV]; NV];
            match tier {
                // SAFETY (both): called only where the CPU runs the tier.
                #[cfg(target_arch = "x86_64")]
                Lanes::Avx512 => unsafe {
                    mass_stage_avx512(&mut x, &tree, &mut m);
                    rates_stage_avx512(&mut x, &tree, &a, &mut rows);
                },
                #[cfg(target_arch = "x86_64")]
                Lanes::Avx2 => unsafe {
                    mass_stage_avx2(&mut x, &tree, &mut m);
                    rates_stage_avx2(&mut x, &tree, &a, &mut rows);
                },
                _ => {
                    mass_stage_with::<NV, false>(&mut x, &tree, &mut m);
                    rates_stage_with::<NV, { 2 * NV }, false>(&mut x, &tree, &a, &mut rows);
                }
            }
            (m, rows)
        };
        let (m0, r0) = run(Lanes::Portable);
        let close = |(m, r): &(SMatrix<f64, NV, NV>, [[f64; 2 * NV]; NV])| {
            assert!((m - m0).amax() < 1e-13);
            for (a, b) in r.iter().flatten().zip(r0.iter().flatten()) {
                assert!((a - b).abs() < 1e-13, "{a} against {b}");
            }
        };
        if lanes::runs(Lanes::Avx2) {
            let r2 = run(Lanes::Avx2);
            close(&r2);
            if lanes::runs(Lanes::Avx512) {
                let r5 = run(Lanes::Avx512);
                assert_eq!(r5.0, r2.0);
                assert_eq!(r5.1, r2.1);
            }
        }
    }

    /// Bodies without mass give a mass matrix that is not positive definite: an error
    /// naming the coordinates, not a factor of it.
    #[test]
    fn a_massless_tree_is_an_error_naming_q() {
        let (relation, parent) = branched();
        let tree = SpeedTree {
            relation,
            parent,
            order: [0, 1, 3, 6, 2, 4, 5],
            ordered: false,
        };
        let mut seed = 7;
        let mut t = random_terms(&mut seed);
        for row in &mut t[Y..Y + 10] {
            row.fill(0.0);
        }
        let q = [0.5; NV];
        let (mut m, mut chol) = (SMatrix::<f64, NV, NV>::zeros(), Ldlt::zeroed());
        let mut rows = [[0.0; 2 * NV]; NV];
        let r = partials_at_own_rates(&q, &mut t, &tree, &[0.0; NV], &mut m, &mut chol, &mut rows);
        match r {
            Err(ModelError::SingularMassMatrix { q: at }) => assert_eq!(at, q.to_vec()),
            other => panic!("{other:?}"),
        }
    }

    /// The correction for the accelerations is linear in them, zero at zero, and moves
    /// only `psi''` and the subtrees' forces.
    #[test]
    fn the_correction_is_linear_in_the_accelerations() {
        let (_, parent) = branched();
        let order = [0, 1, 3, 6, 2, 4, 5];
        let mut seed = 5;
        let t = random_terms(&mut seed);
        let a: [f64; NV] = std::array::from_fn(|i| (i as f64 - 2.5) * 0.7);
        let at = |s: f64| {
            let mut x = t;
            accelerate(&mut x, &parent, &order, &a.map(|e| s * e));
            x
        };
        let (t0, t1, t2) = (at(0.0), at(1.0), at(2.0));
        assert_eq!(t0, t);
        let mut changed = 0;
        for (k, (r1, r2)) in t1.iter().zip(&t2).enumerate() {
            for j in 0..NV {
                let (d1, d2) = (r1[j] - t[k][j], r2[j] - t[k][j]);
                assert!((d2 - 2.0 * d1).abs() < 1e-13, "term {k} of speed {j}");
                if d1 != 0.0 {
                    changed += 1;
                    let moves = (PSI_DD..PSI_DD + 6).contains(&k) || (F..F + 6).contains(&k);
                    assert!(moves, "term {k}");
                }
            }
        }
        assert!(changed > 0);
    }
}
