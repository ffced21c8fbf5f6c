//! A spatial segment's central inertia tensor at run time (after `set_param`): it
//! must be positive semi-definite and its principal moments must satisfy the
//! triangle inequality `I1 + I2 >= I3`, as the declaration checks with the defaults.

use crate::error::ModelError;
use nalgebra::{Matrix3, SymmetricEigen};

/// Checks `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` of segment `segment`; `params` names the
/// parameters it uses, for the message.
pub fn check_tensor(segment: &str, i: [f64; 6], params: &str) -> Result<(), ModelError> {
    let bad = |value: f64, requirement: &'static str| ModelError::InvalidParameter {
        what: format!("the inertia tensor of segment `{segment}` {i:?}"),
        value,
        requirement,
        params: params.to_string(),
    };
    if i.iter().any(|v| !v.is_finite()) {
        return Err(bad(f64::NAN, "must be finite"));
    }
    let m = Matrix3::new(i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2]);
    let mut p: Vec<f64> = SymmetricEigen::new(m).eigenvalues.iter().copied().collect();
    p.sort_by(f64::total_cmp);
    // rounding of the eigenvalues, relative to the largest moment
    let tol = 1e-12 * p[2].abs().max(f64::MIN_POSITIVE);
    if p[0] < -tol {
        return Err(bad(
            p[0],
            "must be positive semi-definite (its smallest principal moment is negative)",
        ));
    }
    if p[0] + p[1] < p[2] - tol {
        return Err(bad(
            p[0] + p[1] - p[2],
            "must satisfy the triangle inequality of its principal moments, I1 + I2 >= I3",
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_bodies_and_refuses_impossible_tensors() {
        assert!(check_tensor("rod", [0.01, 0.01, 0.0, 0.0, 0.0, 0.0], "").is_ok());
        assert!(check_tensor("plate", [0.02, 0.03, 0.05, 0.0, 0.0, 0.0], "").is_ok());
        // a rotated box: products of inertia, still a body
        assert!(check_tensor("box", [0.02, 0.03, 0.025, 0.001, -0.002, 0.0015], "").is_ok());
        let e = check_tensor("thin", [0.01, 0.01, 0.03, 0.0, 0.0, 0.0], "`Izz`").unwrap_err();
        assert!(e.to_string().contains("triangle inequality"), "{e}");
        let e = check_tensor("twisted", [0.01, 0.01, 0.01, 0.02, 0.0, 0.0], "`Ixy`").unwrap_err();
        assert!(e.to_string().contains("positive semi-definite"), "{e}");
    }
}
