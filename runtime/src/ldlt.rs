//! `M x = f` for a symmetric positive-definite mass matrix by its `L D L^T`
//! factorisation.  Cholesky needs a square root per row (tens of cycles each, on the
//! critical path); `L D L^T` needs none, and with the size fixed at compile time the
//! loops unroll into straight-line code for the small matrices of generated models.
//! A pivot that is not positive means `M` is not positive definite: no factor.

use nalgebra::{SMatrix, SVector};

/// Unit lower-triangular `L` (strictly lower part) and `1 / D`.
pub struct Ldlt<const N: usize> {
    l: [[f64; N]; N],
    inv_d: [f64; N],
}

impl<const N: usize> Ldlt<N> {
    /// Factor `m` (only its lower triangle is read); `None` unless every pivot is
    /// positive and finite.
    #[inline]
    pub fn factor(m: &SMatrix<f64, N, N>) -> Option<Self> {
        let mut l = [[0.0; N]; N];
        let mut inv_d = [0.0; N];
        for i in 0..N {
            // w_j = L_ij D_j, built left to right
            let mut w = [0.0; N];
            for j in 0..i {
                let mut s = m[(i, j)];
                for k in 0..j {
                    s -= w[k] * l[j][k];
                }
                w[j] = s;
                l[i][j] = s * inv_d[j];
            }
            let mut d = m[(i, i)];
            for k in 0..i {
                d -= w[k] * l[i][k];
            }
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            inv_d[i] = 1.0 / d;
        }
        Some(Ldlt { l, inv_d })
    }

    /// `x` with `M x = b`.
    #[inline]
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = *b;
        self.solve_in_place(x.as_mut_slice());
        x
    }

    /// Overwrite `x` (length `N`) with `M^-1 x`.  Both substitutions run along rows
    /// of `L` (contiguous), the backward one by subtracting each solved entry from
    /// those above it.
    #[inline]
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(
            x.len(),
            N,
            "right-hand side of length {} for a {N}x{N} matrix",
            x.len()
        );
        for i in 0..N {
            let mut s = x[i];
            for k in 0..i {
                s -= self.l[i][k] * x[k];
            }
            x[i] = s;
        }
        for i in 0..N {
            x[i] *= self.inv_d[i];
        }
        for i in (0..N).rev() {
            let xi = x[i];
            for k in 0..i {
                x[k] -= self.l[i][k] * xi;
            }
        }
    }

    /// Overwrite `b` (`N` rows of `C` right-hand sides each, row by row) with
    /// `M^-1 b`.  Each substitution keeps a block of a row's entries in registers
    /// while it subtracts the multiples of the rows solved before it: `C` independent
    /// lanes, where one column's solve is a chain of dependent operations.  On x86-64
    /// with AVX2 and FMA (detected at run time, so the binary runs on any x86-64) the
    /// same loops are compiled for those registers with fused multiply-adds, which
    /// round once where the portable loops round twice.
    pub fn solve_rows<const C: usize>(&self, b: &mut [[f64; C]; N]) {
        #[cfg(target_arch = "x86_64")]
        if avx2_fma() {
            // SAFETY: both features are present, checked on the line above.
            unsafe { self.solve_rows_fma(b) };
            return;
        }
        self.solve_rows_with::<C, false>(b);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_rows_fma<const C: usize>(&self, b: &mut [[f64; C]; N]) {
        self.solve_rows_with::<C, true>(b);
    }

    #[inline(always)]
    fn solve_rows_with<const C: usize, const FMA: bool>(&self, b: &mut [[f64; C]; N]) {
        // forward: y_i = b_i - sum_{k<i} L_ik y_k
        for i in 1..N {
            let (done, rest) = b.split_at_mut(i);
            block_update::<C, FMA>(&mut rest[0], done.iter().zip(self.l[i].iter()));
        }
        for (row, &d) in b.iter_mut().zip(&self.inv_d) {
            for v in row.iter_mut() {
                *v *= d;
            }
        }
        // backward: x_k = z_k - sum_{i>k} L_ik x_i, i from the last down
        for k in (0..N.saturating_sub(1)).rev() {
            let (head, solved) = b.split_at_mut(k + 1);
            let l = &self.l;
            block_update::<C, FMA>(
                &mut head[k],
                solved
                    .iter()
                    .enumerate()
                    .rev()
                    .map(|(o, x)| (x, &l[k + 1 + o][k])),
            );
        }
    }

    /// `X` with `M X = B`, column by column in place (columns are contiguous).
    pub fn solve_matrix<const C: usize>(&self, b: &SMatrix<f64, N, C>) -> SMatrix<f64, N, C> {
        let mut x = *b;
        for col in x.as_mut_slice().chunks_exact_mut(N) {
            self.solve_in_place(col);
        }
        x
    }
}

/// Whether this x86-64 CPU has AVX2 and FMA, for which the kernels of the many-column
/// solves (here and `rnea_derivatives.rs`) are compiled a second time (the detection
/// is cached by std).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// `row -= sum l * src` over the pairs `(src, l)` in their order, blocks of entries
/// at a time held in registers (fixed widths, so the blocks stay out of memory).
#[inline(always)]
fn block_update<'a, const C: usize, const FMA: bool>(
    row: &mut [f64; C],
    terms: impl Iterator<Item = (&'a [f64; C], &'a f64)> + Clone,
) {
    let mut c = 0;
    while c + 32 <= C {
        block::<C, 32, FMA>(row, c, terms.clone());
        c += 32;
    }
    if c + 16 <= C {
        block::<C, 16, FMA>(row, c, terms.clone());
        c += 16;
    }
    if c + 8 <= C {
        block::<C, 8, FMA>(row, c, terms.clone());
        c += 8;
    }
    if c + 4 <= C {
        block::<C, 4, FMA>(row, c, terms.clone());
        c += 4;
    }
    while c < C {
        block::<C, 1, FMA>(row, c, terms.clone());
        c += 1;
    }
}

#[inline(always)]
fn block<'a, const C: usize, const W: usize, const FMA: bool>(
    row: &mut [f64; C],
    c: usize,
    terms: impl Iterator<Item = (&'a [f64; C], &'a f64)>,
) {
    let mut acc: [f64; W] = row[c..c + W].try_into().expect("block inside the row");
    for (src, &l) in terms {
        if l == 0.0 {
            continue;
        }
        let x: &[f64; W] = src[c..c + W].try_into().expect("block inside the row");
        for w in 0..W {
            acc[w] = if FMA {
                (-l).mul_add(x[w], acc[w])
            } else {
                acc[w] - l * x[w]
            };
        }
    }
    row[c..c + W].copy_from_slice(&acc);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random symmetric positive-definite matrix `A A^T + n I` (xorshift).
    fn spd<const N: usize>(seed: &mut u64) -> SMatrix<f64, N, N> {
        let mut next = || {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let a = SMatrix::<f64, N, N>::from_fn(|_, _| next());
        a * a.transpose() + SMatrix::<f64, N, N>::identity() * (0.01 * N as f64)
    }

    fn agrees_with_cholesky<const N: usize>() {
        let mut seed = 0x9e3779b97f4a7c15u64 ^ N as u64;
        for _ in 0..200 {
            let m = spd::<N>(&mut seed);
            let b = SVector::<f64, N>::from_fn(|i, _| (i as f64 + 1.0).sin());
            let x = Ldlt::factor(&m).expect("positive definite").solve(&b);
            // the residual is the independent check; Cholesky the second opinion
            let r = (m * x - b).norm() / b.norm();
            assert!(r < 1e-10, "N = {N}: residual {r}");
            let xc = m.cholesky().unwrap().solve(&b);
            assert!((x - xc).norm() <= 1e-9 * xc.norm().max(1.0));
        }
    }

    #[test]
    fn solves_like_cholesky_for_every_small_size() {
        agrees_with_cholesky::<1>();
        agrees_with_cholesky::<2>();
        agrees_with_cholesky::<3>();
        agrees_with_cholesky::<5>();
        agrees_with_cholesky::<8>();
        agrees_with_cholesky::<20>();
    }

    #[test]
    fn refuses_matrices_that_are_not_positive_definite() {
        let indefinite = SMatrix::<f64, 2, 2>::new(1.0, 2.0, 2.0, 1.0);
        assert!(Ldlt::factor(&indefinite).is_none());
        let singular = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
        assert!(Ldlt::factor(&singular).is_none());
        let nan = SMatrix::<f64, 2, 2>::new(f64::NAN, 0.0, 0.0, 1.0);
        assert!(Ldlt::factor(&nan).is_none());
    }

    #[test]
    fn solves_rows_of_right_hand_sides_like_columns() {
        let mut seed = 11u64;
        let m = spd::<7>(&mut seed);
        let f = Ldlt::factor(&m).unwrap();
        let mut rows = [[0.0; 5]; 7];
        for (i, row) in rows.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = ((i * 5 + c) as f64).sin();
            }
        }
        let b = SMatrix::<f64, 7, 5>::from_fn(|i, c| rows[i][c]);
        let mut portable = rows;
        f.solve_rows(&mut rows);
        let x = SMatrix::<f64, 7, 5>::from_fn(|i, c| rows[i][c]);
        assert!((m * x - b).norm() < 1e-10 * b.norm());
        assert!((x - f.solve_matrix(&b)).norm() < 1e-12 * x.norm());
        // without fused multiply-adds: the one-column solve's numbers, to the bit
        f.solve_rows_with::<5, false>(&mut portable);
        let xp = SMatrix::<f64, 7, 5>::from_fn(|i, c| portable[i][c]);
        assert_eq!(xp, f.solve_matrix(&b));
    }

    #[test]
    fn solves_several_right_hand_sides() {
        let mut seed = 7u64;
        let m = spd::<4>(&mut seed);
        let b = SMatrix::<f64, 4, 3>::from_fn(|i, j| (i * 3 + j) as f64 - 4.0);
        let x = Ldlt::factor(&m).unwrap().solve_matrix(&b);
        assert!((m * x - b).norm() < 1e-10 * b.norm());
    }
}
