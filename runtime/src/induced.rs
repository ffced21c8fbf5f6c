//! Induced accelerations: the generalized accelerations each force produces on its own,
//! `M(q)^-1 f_part`, for gravity, each declared load, each muscle and the velocity
//! products (what remains of the forcing `f`: Coriolis, centrifugal and gyroscopic
//! terms), at one state.  Their sum is the acceleration `u'`.

use crate::error::ModelError;
use crate::model::Model;
use nalgebra::{DMatrix, DVector};

/// A model's forcing `f(q, u, t)` and its parts by source: gravity, then each load,
/// then each muscle's `r F` (what the generated code computes apart).
#[derive(Clone, Debug)]
pub struct ForceParts {
    pub total: Vec<f64>,
    pub parts: Vec<(String, Vec<f64>)>,
}

/// Each source's induced accelerations (named `gravity`, the loads' and muscles'
/// names, and `velocity` for the velocity products), in that order; `None` when the
/// model does not split its forces.
pub fn induced_accelerations(
    model: &dyn Model,
    t: f64,
    x: &[f64],
    inputs: &[f64],
) -> Result<Option<Vec<(String, Vec<f64>)>>, ModelError> {
    let Some(parts) = model.force_parts(t, x, inputs)? else {
        return Ok(None);
    };
    let nv = model.n_speeds();
    let mut m = DMatrix::zeros(nv, nv);
    model.mass_matrix(x, &mut m)?;
    let chol = m.cholesky().ok_or_else(|| {
        ModelError::Other(format!(
            "the mass matrix is not positive definite at t = {t}, state {x:?}"
        ))
    })?;
    let mut rest = DVector::from_column_slice(&parts.total);
    let mut out = Vec::with_capacity(parts.parts.len() + 1);
    for (name, f) in parts.parts {
        let f = DVector::from_vec(f);
        rest -= &f;
        out.push((name, chol.solve(&f).as_slice().to_vec()));
    }
    out.push((
        "velocity".to_string(),
        chol.solve(&rest).as_slice().to_vec(),
    ));
    Ok(Some(out))
}
