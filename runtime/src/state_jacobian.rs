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
/// are overwritten); a mass matrix that is not positive definite is an error naming `q`.
pub fn state_jacobian<const NQ: usize, const NV: usize, const NX: usize>(
    q: &[f64; NQ],
    m: &SMatrix<f64, NV, NV>,
    rows: &mut [[f64; NX]; NV],
    rates: Option<RatePartials<'_, NQ, NV>>,
) -> Result<SMatrix<f64, NX, NX>, ModelError> {
    assert_eq!(
        NX,
        NQ + NV,
        "state of {NX} for {NQ} coordinates and {NV} speeds"
    );
    let chol = Ldlt::factor(m).ok_or_else(|| ModelError::SingularMassMatrix { q: q.to_vec() })?;
    // the lower block -M^-1 d tau/d x, solved along the contiguous rows (and negated
    // as it is copied out)
    chol.solve_rows(rows);
    let mut jac = SMatrix::<f64, NX, NX>::zeros();
    match rates {
        // q' = N(q) u
        Some((rq, ru)) => {
            jac.fixed_view_mut::<NQ, NQ>(0, 0).copy_from(rq);
            jac.fixed_view_mut::<NQ, NV>(0, NQ).copy_from(ru);
        }
        // q' = u
        None => {
            for i in 0..NQ.min(NV) {
                jac[(i, NQ + i)] = 1.0;
            }
        }
    }
    for c in 0..NX {
        let col = &mut jac.as_mut_slice()[c * NX + NQ..(c + 1) * NX];
        for (v, row) in col.iter_mut().zip(rows.iter()) {
            *v = -row[c];
        }
    }
    Ok(jac)
}
