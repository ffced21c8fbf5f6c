//! `M x = f` for a symmetric positive-definite mass matrix by its `L D L^T`
//! factorisation.  Cholesky needs a square root per row (tens of cycles each, on the
//! critical path); `L D L^T` needs none, and with the size fixed at compile time the
//! loops unroll into straight-line code for the small matrices of generated models.
//! A pivot that is not positive means `M` is not positive definite: no factor.

use crate::lanes::{self, Lanes};
use nalgebra::{SMatrix, SVector};

/// Unit lower-triangular `L` (strictly lower part, by columns: `lc[k][i] = L_ik`) and
/// `1 / D`.
pub struct Ldlt<const N: usize> {
    lc: [[f64; N]; N],
    inv_d: [f64; N],
}

impl<const N: usize> Ldlt<N> {
    /// Factor `m` (only its lower triangle is read); `None` unless every pivot is
    /// positive and finite.
    #[inline]
    pub fn factor(m: &SMatrix<f64, N, N>) -> Option<Self> {
        let mut f = Self::zeroed();
        f.factor_into(m).then_some(f)
    }

    /// A factor of nothing yet, to be filled by [`Self::factor_into`].
    #[inline]
    pub fn zeroed() -> Self {
        Ldlt {
            lc: [[0.0; N]; N],
            inv_d: [0.0; N],
        }
    }

    /// Overwrite `self` with the factor of `m`, in place (the factor is as large as
    /// `m`: building it elsewhere and moving it costs more than a small solve); `false`
    /// unless every pivot is positive and finite (`self` is then unusable).
    #[inline]
    pub fn factor_into(&mut self, m: &SMatrix<f64, N, N>) -> bool {
        if N <= BY_ROWS_MAX {
            return self.factor_by_rows(m);
        }
        match lanes::widest() {
            // SAFETY (both): `widest` found the tier's features on this CPU.
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx512 => unsafe { self.factor_by_columns_avx512(m) },
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx2 => unsafe { self.factor_by_columns_avx2(m) },
            _ => self.factor_by_columns(m),
        }
    }

    /// Row by row: entry `(i, j)` of `L D` is `m_ij` less the products of row `i`'s
    /// entries before it with row `j`'s, in order.  Short chains of dependent
    /// operations: the faster form for small matrices.
    #[inline(always)]
    fn factor_by_rows(&mut self, m: &SMatrix<f64, N, N>) -> bool {
        let Ldlt { lc, inv_d } = self;
        for i in 0..N {
            // w_j = L_ij D_j, built left to right
            let mut w = [0.0; N];
            for j in 0..i {
                let mut s = m[(i, j)];
                for k in 0..j {
                    s -= w[k] * lc[k][j];
                }
                w[j] = s;
                lc[j][i] = s * inv_d[j];
            }
            let mut d = m[(i, i)];
            for k in 0..i {
                d -= w[k] * lc[k][i];
            }
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            inv_d[i] = 1.0 / d;
        }
        true
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn factor_by_columns_avx2(&mut self, m: &SMatrix<f64, N, N>) -> bool {
        self.factor_by_columns(m)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn factor_by_columns_avx512(&mut self, m: &SMatrix<f64, N, N>) -> bool {
        self.factor_by_columns(m)
    }

    /// Column by column: column `j` of `L D` is column `j` of `m` less `L_jk` times
    /// column `k` of `L D` for each `k < j`, whole columns at a time (independent
    /// lanes), each entry's sum in the row-by-row order and unfused, so the factor is
    /// [`Self::factor_by_rows`]'s to the bit.
    #[inline(always)]
    fn factor_by_columns(&mut self, m: &SMatrix<f64, N, N>) -> bool {
        let Ldlt { lc, inv_d } = self;
        // column k of L D (before the division by d_k); only entries below the
        // diagonal are read
        let mut ldc = [[0.0; N]; N];
        // column j's pivot, then its columns of L D and L
        #[inline(always)]
        fn finish<const N: usize>(
            j: usize,
            v: &[f64; N],
            ldc: &mut [[f64; N]; N],
            lc: &mut [[f64; N]; N],
            inv_d: &mut [f64; N],
        ) -> bool {
            let d = v[j];
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            inv_d[j] = 1.0 / d;
            for i in j + 1..N {
                ldc[j][i] = v[i];
                lc[j][i] = v[i] * inv_d[j];
            }
            true
        }
        // two columns at a time: every column of L D read serves both, and their
        // chains of subtractions run side by side; the second then takes the first's
        let mut j = 0;
        while j + 2 <= N {
            let mut v0: [f64; N] = std::array::from_fn(|i| m[(i, j)]);
            let mut v1: [f64; N] = std::array::from_fn(|i| m[(i, j + 1)]);
            let pairs = (0..j).map(|k| (&ldc[k], lc[k][j], lc[k][j + 1]));
            update_two_from::<N>(&mut v0, &mut v1, j, pairs);
            if !finish(j, &v0, &mut ldc, lc, inv_d) {
                return false;
            }
            let l = lc[j][j + 1];
            for i in j + 1..N {
                v1[i] -= l * ldc[j][i];
            }
            if !finish(j + 1, &v1, &mut ldc, lc, inv_d) {
                return false;
            }
            j += 2;
        }
        // an odd last column alone, beside a row nothing reads
        if j < N {
            let mut v: [f64; N] = std::array::from_fn(|i| m[(i, j)]);
            let mut unused = [0.0; N];
            let pairs = (0..j).map(|k| (&ldc[k], lc[k][j], 0.0));
            update_two_from::<N>(&mut v, &mut unused, j, pairs);
            if !finish(j, &v, &mut ldc, lc, inv_d) {
                return false;
            }
        }
        true
    }

    /// `x` with `M x = b`.
    #[inline]
    pub fn solve(&self, b: &SVector<f64, N>) -> SVector<f64, N> {
        let mut x = *b;
        self.solve_in_place(x.as_mut_slice());
        x
    }

    /// Overwrite `x` (length `N`) with `M^-1 x`: both substitutions by subtracting each
    /// solved entry from the entries still to solve.
    #[inline]
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(
            x.len(),
            N,
            "right-hand side of length {} for a {N}x{N} matrix",
            x.len()
        );
        // forward, by L's columns: each solved entry subtracted from those below it
        // (the entries' subtractions in the same order as along L's rows, but the
        // chains run side by side instead of one after another)
        for k in 0..N {
            let xk = x[k];
            for i in k + 1..N {
                x[i] -= self.lc[k][i] * xk;
            }
        }
        for i in 0..N {
            x[i] *= self.inv_d[i];
        }
        for i in (0..N).rev() {
            let xi = x[i];
            for k in 0..i {
                x[k] -= self.lc[k][i] * xi;
            }
        }
    }

    /// Overwrite `b` (`N` rows of `C` right-hand sides each, row by row) with
    /// `M^-1 b`.  Each substitution takes a block of rows by a block of columns into
    /// registers and subtracts the multiples of the rows solved before it: every
    /// solved row read is used for all the block's rows (so the loads do not bound
    /// it), `C` independent lanes, and each entry's operations in the one-column
    /// solve's order.  The same loops are compiled for each of [`crate::lanes`]'
    /// tiers, with fused multiply-adds where the CPU has them (which round once where
    /// the portable loops round twice); blocks of 16 columns in 512-bit registers
    /// (measured at 30 speeds: 1.77 us in 256-bit tiles of 8, 1.45 in 512-bit tiles of
    /// 8, 1.13 in tiles of 16; 8 rows by 16 spilled, 10.9 us).
    pub fn solve_rows<const C: usize>(&self, b: &mut [[f64; C]; N]) {
        match lanes::widest() {
            // SAFETY (both): `widest` found the tier's features on this CPU.
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx512 => unsafe { self.solve_rows_avx512(b) },
            #[cfg(target_arch = "x86_64")]
            Lanes::Avx2 => unsafe { self.solve_rows_avx2(b) },
            _ => self.solve_rows_with::<C, false, 8>(b),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_rows_avx2<const C: usize>(&self, b: &mut [[f64; C]; N]) {
        self.solve_rows_with::<C, true, 8>(b);
    }

    /// Tiles twice as wide: 32 registers of eight lanes hold them.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    unsafe fn solve_rows_avx512<const C: usize>(&self, b: &mut [[f64; C]; N]) {
        self.solve_rows_with::<C, true, 16>(b);
    }

    #[inline(always)]
    fn solve_rows_with<const C: usize, const FMA: bool, const WIDE: usize>(
        &self,
        b: &mut [[f64; C]; N],
    ) {
        // forward: y_i = b_i - sum_{k<i} L_ik y_k, four rows at a time
        let mut i0 = 0;
        while i0 + ROWS <= N {
            self.rows_block::<C, ROWS, FMA, true, WIDE>(b, i0);
            i0 += ROWS;
        }
        self.rows_rest::<C, FMA, true, WIDE>(b, i0, N - i0);
        for (row, &d) in b.iter_mut().zip(&self.inv_d) {
            for v in row.iter_mut() {
                *v *= d;
            }
        }
        // backward: x_k = z_k - sum_{i>k} L_ik x_i, i from the last down, the last
        // rows first
        let mut end = N;
        while end >= ROWS {
            self.rows_block::<C, ROWS, FMA, false, WIDE>(b, end - ROWS);
            end -= ROWS;
        }
        self.rows_rest::<C, FMA, false, WIDE>(b, 0, end);
    }

    /// The `r < ROWS` rows from `i0` left over by the blocks of [`ROWS`].
    #[inline(always)]
    fn rows_rest<const C: usize, const FMA: bool, const FORWARD: bool, const WIDE: usize>(
        &self,
        b: &mut [[f64; C]; N],
        i0: usize,
        r: usize,
    ) {
        match r {
            0 => {}
            1 => self.rows_block::<C, 1, FMA, FORWARD, WIDE>(b, i0),
            2 => self.rows_block::<C, 2, FMA, FORWARD, WIDE>(b, i0),
            _ => self.rows_block::<C, 3, FMA, FORWARD, WIDE>(b, i0),
        }
    }

    /// Rows `i0..i0 + R` of a substitution, every column, in blocks of columns.
    #[inline(always)]
    fn rows_block<
        const C: usize,
        const R: usize,
        const FMA: bool,
        const FORWARD: bool,
        const WIDE: usize,
    >(
        &self,
        b: &mut [[f64; C]; N],
        i0: usize,
    ) {
        let mut c = 0;
        if WIDE >= 16 {
            while c + 16 <= C {
                self.tile::<C, R, 16, FMA, FORWARD>(b, i0, c);
                c += 16;
            }
        }
        while c + 8 <= C {
            self.tile::<C, R, 8, FMA, FORWARD>(b, i0, c);
            c += 8;
        }
        if c + 4 <= C {
            self.tile::<C, R, 4, FMA, FORWARD>(b, i0, c);
            c += 4;
        }
        while c < C {
            self.tile::<C, R, 1, FMA, FORWARD>(b, i0, c);
            c += 1;
        }
    }

    /// Rows `i0..i0 + R` by columns `c..c + W` of a substitution, held in registers:
    /// first the rows solved before the block (forward: above it, backward: below it),
    /// then the block's own triangle.
    #[inline(always)]
    fn tile<
        const C: usize,
        const R: usize,
        const W: usize,
        const FMA: bool,
        const FORWARD: bool,
    >(
        &self,
        b: &mut [[f64; C]; N],
        i0: usize,
        c: usize,
    ) {
        let sub = |acc: &mut [f64; W], l: f64, x: &[f64; W]| {
            for w in 0..W {
                acc[w] = if FMA {
                    (-l).mul_add(x[w], acc[w])
                } else {
                    acc[w] - l * x[w]
                };
            }
        };
        let mut acc: [[f64; W]; R] =
            std::array::from_fn(|r| b[i0 + r][c..c + W].try_into().expect("inside"));
        if FORWARD {
            for k in 0..i0 {
                let x: &[f64; W] = b[k][c..c + W].try_into().expect("inside");
                for (r, a) in acc.iter_mut().enumerate() {
                    sub(a, self.lc[k][i0 + r], x);
                }
            }
            for r in 1..R {
                for s in 0..r {
                    let x = acc[s];
                    sub(&mut acc[r], self.lc[i0 + s][i0 + r], &x);
                }
            }
        } else {
            for i in (i0 + R..N).rev() {
                let x: &[f64; W] = b[i][c..c + W].try_into().expect("inside");
                for (r, a) in acc.iter_mut().enumerate() {
                    sub(a, self.lc[i0 + r][i], x);
                }
            }
            for r in (0..R).rev() {
                for s in (r + 1..R).rev() {
                    let x = acc[s];
                    sub(&mut acc[r], self.lc[i0 + r][i0 + s], &x);
                }
            }
        }
        for (r, a) in acc.iter().enumerate() {
            b[i0 + r][c..c + W].copy_from_slice(a);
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

/// Rows of a substitution taken into registers at a time.
const ROWS: usize = 4;

/// Up to this size the row-by-row factorisation is the faster (measured: 30 against
/// 105 ns at 6, even at 12; 2.1 against 1.4 us at 30 without AVX2).
const BY_ROWS_MAX: usize = 12;

/// `row0[i] -= sum l0 * src[i]` and `row1[i] -= sum l1 * src[i]` over the triples
/// `(src, l0, l1)` in their order, for the entries from `start` on (from the block of
/// four that holds it), in blocks of at most 16 entries (two rows' accumulators then
/// fit the registers), so that the chains of dependent subtractions run side by side.
#[inline(always)]
fn update_two_from<'a, const C: usize>(
    row0: &mut [f64; C],
    row1: &mut [f64; C],
    start: usize,
    terms: impl Iterator<Item = (&'a [f64; C], f64, f64)> + Clone,
) {
    let mut c = start / 4 * 4;
    while c + 16 <= C {
        block_two::<C, 16>(row0, row1, c, terms.clone());
        c += 16;
    }
    let t = terms.clone();
    match (C - c) / 4 {
        0 => {}
        1 => block_two::<C, 4>(row0, row1, c, t),
        2 => block_two::<C, 8>(row0, row1, c, t),
        _ => block_two::<C, 12>(row0, row1, c, t),
    }
    c += (C - c) / 4 * 4;
    while c < C {
        block_two::<C, 1>(row0, row1, c, terms.clone());
        c += 1;
    }
}

#[inline(always)]
fn block_two<'a, const C: usize, const W: usize>(
    row0: &mut [f64; C],
    row1: &mut [f64; C],
    c: usize,
    terms: impl Iterator<Item = (&'a [f64; C], f64, f64)>,
) {
    let mut a0: [f64; W] = row0[c..c + W].try_into().expect("block inside the row");
    let mut a1: [f64; W] = row1[c..c + W].try_into().expect("block inside the row");
    for (src, l0, l1) in terms {
        let x: &[f64; W] = src[c..c + W].try_into().expect("block inside the row");
        for w in 0..W {
            // unfused: the factor keeps the row-by-row algorithm's bits
            a0[w] -= l0 * x[w];
            a1[w] -= l1 * x[w];
        }
    }
    row0[c..c + W].copy_from_slice(&a0);
    row1[c..c + W].copy_from_slice(&a1);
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
        f.solve_rows_with::<5, false, 8>(&mut portable);
        let xp = SMatrix::<f64, 7, 5>::from_fn(|i, c| portable[i][c]);
        assert_eq!(xp, f.solve_matrix(&b));
    }

    /// The column-by-column factor is the row-by-row one to the bit, and the blocked
    /// many-column solve the one-column solve's (without fused multiply-adds), at sizes
    /// that leave remainders of every kind of block.
    #[test]
    fn both_factorisations_and_both_solves_agree_to_the_bit() {
        fn check<const N: usize, const C: usize>() {
            let mut seed = 0x51ed ^ N as u64;
            let m = spd::<N>(&mut seed);
            let (mut rows, mut cols) = (Ldlt::zeroed(), Ldlt::zeroed());
            assert!(rows.factor_by_rows(&m) && cols.factor_by_columns(&m));
            assert_eq!(rows.lc, cols.lc);
            assert_eq!(rows.inv_d, cols.inv_d);
            // and as this CPU's widest registers compile it
            let widest = Ldlt::factor(&m).expect("positive definite");
            assert_eq!((widest.lc, widest.inv_d), (cols.lc, cols.inv_d));
            let b: [[f64; C]; N] =
                std::array::from_fn(|i| std::array::from_fn(|c| ((i * C + c) as f64).cos()));
            let mut x = b;
            cols.solve_rows_with::<C, false, 8>(&mut x);
            let bm = SMatrix::<f64, N, C>::from_fn(|i, c| b[i][c]);
            let xm = SMatrix::<f64, N, C>::from_fn(|i, c| x[i][c]);
            assert_eq!(xm, cols.solve_matrix(&bm));
            let mut fused = b;
            cols.solve_rows(&mut fused);
            let xf = SMatrix::<f64, N, C>::from_fn(|i, c| fused[i][c]);
            assert!((m * xf - bm).norm() < 1e-10 * bm.norm());
            // the fused solve gives the same bits in 256- and 512-bit registers
            #[cfg(target_arch = "x86_64")]
            if lanes::runs(Lanes::Avx512) {
                let (mut x2, mut x5) = (b, b);
                // SAFETY: the CPU runs both tiers, checked above.
                unsafe {
                    cols.solve_rows_avx2(&mut x2);
                    cols.solve_rows_avx512(&mut x5);
                }
                assert_eq!(x2, x5);
            }
        }
        check::<13, 27>();
        check::<30, 60>();
        check::<4, 3>();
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
