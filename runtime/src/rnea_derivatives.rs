//! The pair products of the analytical inverse-dynamics derivatives: the generated
//! code computes, per speed, a few spatial vectors in ground coordinates (the
//! generator's `spatial_derivatives.rs` says which and why) at zero accelerations;
//! [`accelerate`] adds what the accelerations change (they enter linearly), and every
//! entry of the mass matrix, `d tau/d q` and `d tau/d u` is then one or two dot
//! products of a row speed's vectors with a column speed's.  Those `O(nv^2)` products
//! and the `O(nv)` correction are the same for every model, so they live here, written
//! over contiguous columns of terms (the generated layout `terms[component][speed]`)
//! so the compiler vectorises them.

use crate::ldlt::Ldlt;
use crate::ModelError;
use nalgebra::SMatrix;

/// Numbers per speed, and where each vector starts among them: the motion subspace
/// `S`, `Y S` and the angular part of `B^T S` (the subtree's composite inertia `Y` and
/// velocity operator `B`), `psi''` and `psi'` (`psi'` whole: the speeds' `psi_u` is
/// `2 psi'`), `G_q` and `G_u`, and the composite inertia `Y` itself (mass, first moment,
/// rotational inertia about the origin `[xx, yy, zz, xy, xz, yz]`) for [`accelerate`].
pub const RNEA_TERMS: usize = 49;
const S: usize = 0;
const YS: usize = 6;
const BS: usize = 12;
const PSI_DD: usize = 15;
const PSI_D: usize = 21;
const G_Q: usize = 27;
const G_U: usize = 33;
const Y: usize = 39;

/// A speed without a parent speed (its joint's parent is the ground, or welded to it).
pub const NO_PARENT: usize = usize::MAX;

type V6 = [f64; 6];

/// How a model's speeds hang together, for the pairing and the correction: `relation`
/// (see [`assemble`]), each speed's parent speed ([`NO_PARENT`] at the ground), the
/// speeds parents first, and whether that order is the speeds' own.
pub struct SpeedTree<const NV: usize> {
    pub relation: [[u8; NV]; NV],
    pub parent: [usize; NV],
    pub order: [usize; NV],
    pub ordered: bool,
}

/// The mass matrix into `m` and the inverse dynamics' partials at the speeds' rates `a`
/// added to `rows`, from the terms at zero accelerations.
pub fn partials_at<const NV: usize, const NX: usize>(
    terms: &mut [[f64; NV]; RNEA_TERMS],
    tree: &SpeedTree<NV>,
    a: &[f64; NV],
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) {
    mass_matrix(terms, &tree.relation, tree.ordered, m);
    accelerate(terms, &tree.parent, &tree.order, a);
    assemble(terms, &tree.relation, tree.ordered, rows);
}

/// [`partials_at`] at the model's own accelerations `u' = -M^-1 tau_0` (`tau_0` the
/// inverse dynamics at zero accelerations, the loads' forces subtracted): the mass
/// matrix's factor, which the Jacobian's solve reuses, and the accelerations; a mass
/// matrix that is not positive definite is an error naming `q`.
pub fn partials_at_own_rates<const NV: usize, const NX: usize>(
    q: &[f64],
    terms: &mut [[f64; NV]; RNEA_TERMS],
    tree: &SpeedTree<NV>,
    tau0: &[f64; NV],
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) -> Result<(Ldlt<NV>, [f64; NV]), ModelError> {
    mass_matrix(terms, &tree.relation, tree.ordered, m);
    let chol = Ldlt::factor(m).ok_or_else(|| ModelError::SingularMassMatrix { q: q.to_vec() })?;
    let mut a = tau0.map(|t| -t);
    chol.solve_in_place(&mut a);
    accelerate(terms, &tree.parent, &tree.order, &a);
    assemble(terms, &tree.relation, tree.ordered, rows);
    Ok((chol, a))
}

#[inline(always)]
fn column<const NV: usize, const K: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    start: usize,
    j: usize,
) -> [f64; K] {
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

/// Add to the terms, made at zero accelerations, what the speeds' rates `a` change:
/// each body's acceleration by `da = da_p + S a` (ground coordinates need no
/// transform), so `psi''_j` by `da_p x S_j`, the subtree's force by
/// `dF_j = Y_j da_p + sum_{k in subtree} a_k Y_k S_k` and `G_q` by
/// `S_j x* dF_j + Y_j (da_p x S_j)`.  `parent[j]` is the speed of the body `j`'s joint
/// hangs from ([`NO_PARENT`] at the ground) and `order` the speeds parents first.
pub fn accelerate<const NV: usize>(
    terms: &mut [[f64; NV]; RNEA_TERMS],
    parent: &[usize; NV],
    order: &[usize; NV],
    a: &[f64; NV],
) {
    let mut da = [[0.0; 6]; NV];
    for &j in order {
        let s: V6 = column(terms, S, j);
        let base = if parent[j] == NO_PARENT {
            [0.0; 6]
        } else {
            da[parent[j]]
        };
        da[j] = std::array::from_fn(|k| base[k] + s[k] * a[j]);
    }
    let mut df = [[0.0; 6]; NV];
    for &j in order.iter().rev() {
        let ys: V6 = column(terms, YS, j);
        for k in 0..6 {
            df[j][k] += ys[k] * a[j];
        }
        if parent[j] != NO_PARENT {
            let (p, z) = (parent[j], df[j]);
            for k in 0..6 {
                df[p][k] += z[k];
            }
        }
    }
    for j in 0..NV {
        if parent[j] == NO_PARENT {
            // the ground does not accelerate: only the subtree's own rates change F
            let s: V6 = column(terms, S, j);
            let sf = cross_force(&s, &df[j]);
            for k in 0..6 {
                terms[G_Q + k][j] += sf[k];
            }
            continue;
        }
        let dp = da[parent[j]];
        let s: V6 = column(terms, S, j);
        let y: [f64; 10] = column(terms, Y, j);
        let yd = inertia_apply(&y, &dp);
        let f: V6 = std::array::from_fn(|k| yd[k] + df[j][k]);
        let dpsi = cross_motion(&dp, &s);
        let ypsi = inertia_apply(&y, &dpsi);
        let sf = cross_force(&s, &f);
        for k in 0..6 {
            terms[PSI_DD + k][j] += dpsi[k];
            terms[G_Q + k][j] += sf[k] + ypsi[k];
        }
    }
}

/// Write the mass matrix into `m`: `M_ij = (Y_i S_i) . S_j` where `j`'s joint is `i`'s
/// or an ancestor of it (`tree[i][j] == 1`, see [`assemble`]), zero across branches.
pub fn mass_matrix<const NV: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    m: &mut SMatrix<f64, NV, NV>,
) {
    #[cfg(target_arch = "x86_64")]
    if crate::ldlt::avx2_fma() {
        // SAFETY: both features are present, checked on the line above.
        unsafe { mass_matrix_fma(terms, tree, ordered, m) };
        return;
    }
    mass_matrix_with::<NV, false>(terms, tree, ordered, m);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn mass_matrix_fma<const NV: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    m: &mut SMatrix<f64, NV, NV>,
) {
    mass_matrix_with::<NV, true>(terms, tree, ordered, m);
}

#[inline(always)]
fn mass_matrix_with<const NV: usize, const FMA: bool>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    m: &mut SMatrix<f64, NV, NV>,
) {
    for i in 0..NV {
        let ys: V6 = column(terms, YS, i);
        let end = if ordered { i + 1 } else { NV };
        let mut put = |j: usize, v: f64| {
            let e = if tree[i][j] == 1 {
                v
            } else if tree[j][i] == 1 {
                m[(i, j)]
            } else {
                0.0
            };
            m[(i, j)] = e;
            m[(j, i)] = e;
        };
        let mut j = 0;
        while j + 8 <= end {
            let mut acc = [0.0; 8];
            gather::<NV, 8, FMA>(&mut acc, &ys, terms, S, j);
            for (o, v) in acc.into_iter().enumerate() {
                put(j + o, v);
            }
            j += 8;
        }
        while j < end {
            let mut acc = [0.0; 1];
            gather::<NV, 1, FMA>(&mut acc, &ys, terms, S, j);
            put(j, acc[0]);
            j += 1;
        }
    }
}

/// Add the inverse dynamics' partials to `rows` (row `i` holds `d tau_i/d q` in its
/// first `NV` entries and `d tau_i/d u` in the next `NV`, the loads' own partials
/// already there) from the per-speed `terms` (after [`accelerate`]) and each pair's
/// relation `tree[i][j]`: 1 where `j`'s joint is `i`'s or an ancestor of it, 2 where
/// `i`'s joint is an ancestor of `j`'s, 0 otherwise.  `ordered` says that every joint's
/// speeds come after its ancestors' (then only `j <= i` can be 1 and only `j > i` can
/// be 2, and the other half of the products is skipped).
pub fn assemble<const NV: usize, const NX: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    rows: &mut [[f64; NX]; NV],
) {
    assert_eq!(NX, 2 * NV, "rows of {NX} for {NV} speeds");
    #[cfg(target_arch = "x86_64")]
    if crate::ldlt::avx2_fma() {
        // SAFETY: both features are present, checked on the line above.
        unsafe { assemble_fma(terms, tree, ordered, rows) };
        return;
    }
    assemble_with::<NV, NX, false>(terms, tree, ordered, rows);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn assemble_fma<const NV: usize, const NX: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    rows: &mut [[f64; NX]; NV],
) {
    assemble_with::<NV, NX, true>(terms, tree, ordered, rows);
}

/// `acc += sum_k a[k] * terms[start + k][j0..j0 + W]`, a block of columns.
#[inline(always)]
fn gather<const NV: usize, const W: usize, const FMA: bool>(
    acc: &mut [f64; W],
    a: &[f64],
    terms: &[[f64; NV]; RNEA_TERMS],
    start: usize,
    j0: usize,
) {
    for (k, &ak) in a.iter().enumerate() {
        let row: &[f64; W] = terms[start + k][j0..j0 + W]
            .try_into()
            .expect("block inside");
        for w in 0..W {
            acc[w] = if FMA {
                ak.mul_add(row[w], acc[w])
            } else {
                acc[w] + ak * row[w]
            };
        }
    }
}

/// Row `i`'s speed vectors: `S_i`, `Y_i S_i`, `2 Y_i S_i` (against `psi'`, for
/// `psi_u = 2 psi'`) and the angular part of `B_i^T S_i`.
struct RowTerms {
    s: [f64; 6],
    ys: [f64; 6],
    ys2: [f64; 6],
    bs: [f64; 3],
}

/// The entries `j0..j0 + W` of row `i` where `j`'s joint supports `i`'s:
/// `S_i . (Y_i psi''_j + B_i psi'_j)`, and for `u` the same with `psi_u` and `S_j`.
#[inline(always)]
fn supported_block<const NV: usize, const NX: usize, const W: usize, const FMA: bool>(
    r: &RowTerms,
    i: usize,
    j0: usize,
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    rows: &mut [[f64; NX]; NV],
) {
    let (mut q1, mut u1) = ([0.0; W], [0.0; W]);
    gather::<NV, W, FMA>(&mut q1, &r.ys, terms, PSI_DD, j0);
    gather::<NV, W, FMA>(&mut q1, &r.bs, terms, PSI_D, j0);
    gather::<NV, W, FMA>(&mut u1, &r.ys2, terms, PSI_D, j0);
    gather::<NV, W, FMA>(&mut u1, &r.bs, terms, S, j0);
    for o in 0..W {
        let j = j0 + o;
        if tree[i][j] == 1 {
            rows[i][j] += q1[o];
            rows[i][NV + j] += u1[o];
        }
    }
}

/// The entries `j0..j0 + W` of row `i` where `i`'s joint supports `j`'s: `S_i . G_j`.
#[inline(always)]
fn supporting_block<const NV: usize, const NX: usize, const W: usize, const FMA: bool>(
    r: &RowTerms,
    i: usize,
    j0: usize,
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    rows: &mut [[f64; NX]; NV],
) {
    let (mut q2, mut u2) = ([0.0; W], [0.0; W]);
    gather::<NV, W, FMA>(&mut q2, &r.s, terms, G_Q, j0);
    gather::<NV, W, FMA>(&mut u2, &r.s, terms, G_U, j0);
    for o in 0..W {
        let j = j0 + o;
        if tree[i][j] == 2 {
            rows[i][j] += q2[o];
            rows[i][NV + j] += u2[o];
        }
    }
}

#[inline(always)]
fn assemble_with<const NV: usize, const NX: usize, const FMA: bool>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    rows: &mut [[f64; NX]; NV],
) {
    for i in 0..NV {
        let ys: V6 = column(terms, YS, i);
        let r = RowTerms {
            s: column(terms, S, i),
            ys,
            ys2: ys.map(|e| 2.0 * e),
            bs: column(terms, BS, i),
        };
        let (ancestors, descendants) = if ordered {
            (0..i + 1, i + 1..NV)
        } else {
            (0..NV, 0..NV)
        };
        let mut j = ancestors.start;
        while j + 8 <= ancestors.end {
            supported_block::<NV, NX, 8, FMA>(&r, i, j, terms, tree, rows);
            j += 8;
        }
        while j < ancestors.end {
            supported_block::<NV, NX, 1, FMA>(&r, i, j, terms, tree, rows);
            j += 1;
        }
        let mut j = descendants.start;
        while j + 8 <= descendants.end {
            supporting_block::<NV, NX, 8, FMA>(&r, i, j, terms, tree, rows);
            j += 8;
        }
        while j < descendants.end {
            supporting_block::<NV, NX, 1, FMA>(&r, i, j, terms, tree, rows);
            j += 1;
        }
    }
}
