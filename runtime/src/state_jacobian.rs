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
    let mut chol = Ldlt::zeroed();
    if !chol.factor_into(m) {
        return Err(ModelError::SingularMassMatrix { q: q.to_vec() });
    }
    factored_state_jacobian_into(&chol, rows, rates, out);
    Ok(())
}

/// [`state_jacobian_into`] with the mass matrix already factored (where the
/// accelerations were solved with the same factor).
pub fn factored_state_jacobian_into<const NQ: usize, const NV: usize, const NX: usize>(
    chol: &Ldlt<NV>,
    rows: &mut [[f64; NX]; NV],
    rates: Option<RatePartials<'_, NQ, NV>>,
    out: &mut [f64],
) {
    assert_eq!(
        NX,
        NQ + NV,
        "state of {NX} for {NQ} coordinates and {NV} speeds"
    );
    assert_eq!(out.len(), NX * NX, "a Jacobian of {NX} x {NX}");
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
}

/// The muscles' part of a model's state Jacobian, from its generated muscle equations.
pub struct MusclePartials<'a, const NQ: usize, const NV: usize, const NM: usize> {
    /// per muscle, the generalized force per unit muscle force about each speed (its
    /// moment arms): `d f/d F_i`
    pub arms: &'a [[f64; NV]; NM],
    /// per muscle, `dL_i/d q_k`
    pub length_dq: &'a [[f64; NQ]; NM],
    /// per muscle, the partials of (force, first state's rate, second state's rate) with
    /// respect to (length, first state, second state)
    pub local: &'a [[[f64; 3]; 3]; NM],
    /// per muscle, where its states are in the state (`L_CE`, and `A` if it has one)
    pub states: &'a [(usize, Option<usize>); NM],
}

/// `d x'/d x` of a model with muscles (`NS` states: `[q, u]` then the muscle states),
/// into `out` (`NS x NS`, column-major).  `rows` are the inverse dynamics' partials at
/// the muscle forces (`d tau_i/d q`, `d tau_i/d u`, the forces held); with
/// `tau = M a - f(q, u, F)` and `f` linear in the forces (`d f/d F_i` the moment arms),
/// the forces' dependence on `q` (through `L(q)`) and on the muscle states enters as
/// `- arms_i dF_i/d x`.  The muscle states' rows are their rates' partials through the
/// lengths and the states; no muscle equation reads the speeds.
pub fn state_jacobian_with_muscles_into<
    const NQ: usize,
    const NV: usize,
    const NX: usize,
    const NS: usize,
    const NM: usize,
>(
    q: &[f64; NQ],
    m: &SMatrix<f64, NV, NV>,
    rows: &[[f64; NX]; NV],
    rates: Option<RatePartials<'_, NQ, NV>>,
    muscles: &MusclePartials<'_, NQ, NV, NM>,
    out: &mut [f64],
) -> Result<(), ModelError> {
    let mut chol = Ldlt::zeroed();
    if !chol.factor_into(m) {
        return Err(ModelError::SingularMassMatrix { q: q.to_vec() });
    }
    factored_state_jacobian_with_muscles_into::<NQ, NV, NX, NS, NM>(
        &chol, rows, rates, muscles, out,
    );
    Ok(())
}

/// [`state_jacobian_with_muscles_into`] with the mass matrix already factored.
pub fn factored_state_jacobian_with_muscles_into<
    const NQ: usize,
    const NV: usize,
    const NX: usize,
    const NS: usize,
    const NM: usize,
>(
    chol: &Ldlt<NV>,
    rows: &[[f64; NX]; NV],
    rates: Option<RatePartials<'_, NQ, NV>>,
    muscles: &MusclePartials<'_, NQ, NV, NM>,
    out: &mut [f64],
) {
    assert_eq!(
        NX,
        NQ + NV,
        "state of {NX} for {NQ} coordinates and {NV} speeds"
    );
    assert!(NS >= NX, "{NS} states, fewer than {NX}");
    assert_eq!(out.len(), NS * NS, "a Jacobian of {NS} x {NS}");
    let mut ext = [[0.0; NS]; NV];
    for (e, r) in ext.iter_mut().zip(rows) {
        e[..NX].copy_from_slice(r);
    }
    let state_cols = |s: &(usize, Option<usize>)| [Some(s.0), s.1];
    for i in 0..NM {
        let d = &muscles.local[i];
        let arms = &muscles.arms[i];
        let cols = state_cols(&muscles.states[i]);
        for (j, e) in ext.iter_mut().enumerate() {
            let r = arms[j];
            if r == 0.0 {
                continue;
            }
            for k in 0..NQ {
                e[k] -= r * d[0][0] * muscles.length_dq[i][k];
            }
            for (s, c) in cols.iter().enumerate() {
                if let Some(c) = c {
                    e[*c] -= r * d[0][1 + s];
                }
            }
        }
    }
    chol.solve_rows(&mut ext);
    out.fill(0.0);
    for c in 0..NS {
        let col = &mut out[c * NS..(c + 1) * NS];
        if c < NX {
            match rates {
                Some((rq, ru)) => {
                    for (r, v) in col[..NQ].iter_mut().enumerate() {
                        *v = if c < NQ { rq[(r, c)] } else { ru[(r, c - NQ)] };
                    }
                }
                None => {
                    if c >= NQ {
                        col[c - NQ] = 1.0;
                    }
                }
            }
        }
        for (v, row) in col[NQ..NX].iter_mut().zip(ext.iter()) {
            *v = -row[c];
        }
    }
    // the muscle states' rows
    for i in 0..NM {
        let d = &muscles.local[i];
        let cols = state_cols(&muscles.states[i]);
        for (s, row) in cols.iter().enumerate() {
            let Some(row) = *row else { continue };
            for k in 0..NQ {
                out[k * NS + row] = d[1 + s][0] * muscles.length_dq[i][k];
            }
            for (s2, c) in cols.iter().enumerate() {
                if let Some(c) = c {
                    out[c * NS + row] = d[1 + s][1 + s2];
                }
            }
        }
    }
}
