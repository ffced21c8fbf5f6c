//! The Jacobian of the state derivative `x' = [N(q) u, u']` of a generated model,
//! from the partial derivatives its code gives: with `u' = M^-1 f`,
//! `d u'/d x = -M^-1 d tau/d x` at `a = u'`, `tau = M a - f` the inverse dynamics.
//! The same for every model, so it lives here rather than in each generated module.

use crate::ldlt::Ldlt;
use crate::ModelError;
use nalgebra::SMatrix;

/// The kinematic rows' partials `(d q'/d q, d q'/d u)`, for models whose `q' = N(q) u`
/// is not `q' = u`.
pub type RatePartials<'a, const NQ: usize, const NV: usize> =
    (&'a SMatrix<f64, NQ, NQ>, &'a SMatrix<f64, NQ, NV>);

/// `d x'/d x` (`NX = NQ + NV`) from the mass matrix `m` and the inverse dynamics'
/// partials at `q`, row `i` of `rows` holding `d tau_i/d q` then `d tau_i/d u` (they
/// are overwritten), into `out` (`NX x NX`, column-major: a `DMatrix`'s or an
/// `SMatrix`'s storage); a mass matrix that is not positive definite is an error
/// naming `q`.
pub fn state_jacobian_into<const NQ: usize, const NV: usize, const NX: usize>(
    q: &[f64; NQ],
    m: &SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
    rates: Option<RatePartials<'_, NQ, NV>>,
    out: &mut [f64],
) -> Result<(), ModelError> {
    assert_eq!(
        NX,
        NQ + NV,
        "state of {NX} for {NQ} coordinates and {NV} speeds"
    );
    assert_eq!(out.len(), NX * NX, "a Jacobian of {NX} x {NX}");
    let chol = Ldlt::factor(m).ok_or_else(|| ModelError::SingularMassMatrix { q: q.to_vec() })?;
    // the lower block -M^-1 d tau/d x, solved along the contiguous rows (and negated
    // as it is copied out)
    chol.solve_rows(rows);
    for c in 0..NX {
        let col = &mut out[c * NX..(c + 1) * NX];
        // the kinematic rows: q' = N(q) u, or q' = u
        match rates {
            Some((rq, ru)) => {
                for (r, v) in col[..NQ].iter_mut().enumerate() {
                    *v = if c < NQ { rq[(r, c)] } else { ru[(r, c - NQ)] };
                }
            }
            None => {
                col[..NQ].fill(0.0);
                if c >= NQ {
                    col[c - NQ] = 1.0;
                }
            }
        }
        for (v, row) in col[NQ..].iter_mut().zip(rows.iter()) {
            *v = -row[c];
        }
    }
    Ok(())
}
