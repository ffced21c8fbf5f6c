//! The pair products of the analytical inverse-dynamics derivatives: the generated
//! code computes, per speed, a few spatial vectors in ground coordinates (the
//! generator's `spatial_derivatives.rs` says which and why); every entry of the mass
//! matrix, `d tau/d q` and `d tau/d u` is then one or two dot products of a row
//! speed's vectors with a column speed's.  Those `O(nv^2)` products are the same for
//! every model, so they live here, written over contiguous columns of terms (the
//! generated layout `terms[component][speed]`) so the compiler vectorises them.

use nalgebra::SMatrix;

/// Numbers per speed, and where each vector starts among them.
pub const RNEA_TERMS: usize = 42;
const S: usize = 0;
const YS: usize = 6;
const BS: usize = 12;
const PSI_DD: usize = 15;
const PSI_D: usize = 21;
const PSI_U: usize = 24;
const G_Q: usize = 30;
const G_U: usize = 36;

/// Add the inverse dynamics' partials to `rows` (row `i` holds `d tau_i/d q` in its
/// first `NV` entries and `d tau_i/d u` in the next `NV`, the loads' own partials
/// already there) and write the mass matrix into `m`, from the per-speed `terms` and
/// each pair's relation `tree[i][j]`: 1 where `j`'s joint is `i`'s or an ancestor of
/// it, 2 where `i`'s joint is an ancestor of `j`'s, 0 otherwise.  `ordered` says that
/// every joint's speeds come after its ancestors' (then only `j <= i` can be 1 and
/// only `j > i` can be 2, and the other half of the products is skipped).
pub fn assemble<const NV: usize, const NX: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) {
    assert_eq!(NX, 2 * NV, "rows of {NX} for {NV} speeds");
    #[cfg(target_arch = "x86_64")]
    if crate::ldlt::avx2_fma() {
        // SAFETY: both features are present, checked on the line above.
        unsafe { assemble_fma(terms, tree, ordered, m, rows) };
        return;
    }
    assemble_with::<NV, NX, false>(terms, tree, ordered, m, rows);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn assemble_fma<const NV: usize, const NX: usize>(
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    ordered: bool,
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) {
    assemble_with::<NV, NX, true>(terms, tree, ordered, m, rows);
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

/// Row `i`'s speed vectors: `S_i`, `Y_i S_i`, and the angular part of `B_i^T S_i`.
struct RowTerms {
    s: [f64; 6],
    ys: [f64; 6],
    bs: [f64; 3],
}

/// The entries `j0..j0 + W` of row `i` where `j`'s joint supports `i`'s.
#[inline(always)]
fn supported_block<const NV: usize, const NX: usize, const W: usize, const FMA: bool>(
    r: &RowTerms,
    i: usize,
    j0: usize,
    terms: &[[f64; NV]; RNEA_TERMS],
    tree: &[[u8; NV]; NV],
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) {
    let (mut q1, mut u1, mut m1) = ([0.0; W], [0.0; W], [0.0; W]);
    gather::<NV, W, FMA>(&mut q1, &r.ys, terms, PSI_DD, j0);
    gather::<NV, W, FMA>(&mut q1, &r.bs, terms, PSI_D, j0);
    gather::<NV, W, FMA>(&mut u1, &r.ys, terms, PSI_U, j0);
    gather::<NV, W, FMA>(&mut u1, &r.bs, terms, S, j0);
    gather::<NV, W, FMA>(&mut m1, &r.ys, terms, S, j0);
    for o in 0..W {
        let j = j0 + o;
        if tree[i][j] == 1 {
            rows[i][j] += q1[o];
            rows[i][NV + j] += u1[o];
            m[(i, j)] = m1[o];
            m[(j, i)] = m1[o];
        }
    }
}

/// The entries `j0..j0 + W` of row `i` where `i`'s joint supports `j`'s.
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
    m: &mut SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
) {
    for i in 0..NV {
        let r = RowTerms {
            s: std::array::from_fn(|k| terms[S + k][i]),
            ys: std::array::from_fn(|k| terms[YS + k][i]),
            bs: std::array::from_fn(|k| terms[BS + k][i]),
        };
        let (ancestors, descendants) = if ordered {
            (0..i + 1, i + 1..NV)
        } else {
            (0..NV, 0..NV)
        };
        // j's joint supports i's: S_i . (Y_i psi''_j + B_i psi'_j), and for u the same
        // with psi_u and S_j; M_ij = S_i . Y_i S_j
        let mut j = ancestors.start;
        while j + 8 <= ancestors.end {
            supported_block::<NV, NX, 8, FMA>(&r, i, j, terms, tree, m, rows);
            j += 8;
        }
        while j < ancestors.end {
            supported_block::<NV, NX, 1, FMA>(&r, i, j, terms, tree, m, rows);
            j += 1;
        }
        // i's joint supports j's: S_i . G_j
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
