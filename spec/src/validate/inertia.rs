//! A spatial segment's central inertia: `[Ixx, Iyy, Izz]` (principal axes along the
//! segment frame) or `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (the tensor's entries, as
//! OpenSim and Pinocchio write them), checked with the parameter defaults: positive
//! semi-definite, and its principal moments satisfy the triangle inequality
//! (`I1 + I2 >= I3`), which every rigid body's do.

use super::strip;
use crate::expr::{self, Allowed, Ctx, Scope};
use crate::ir;
use syn::{Error, Expr, Result};

/// The six entries `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` of the declared inertia.
pub(super) fn tensor(
    e: &Expr,
    scope: &Scope,
    segment: &str,
    params: &[ir::Param],
) -> Result<Vec<ir::Expr>> {
    let ctx = Ctx {
        allowed: Allowed::Params,
        place: "a segment's inertia",
    };
    let form =
        "`[Ixx, Iyy, Izz]` or `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (central, in the segment frame)";
    let Expr::Array(a) = strip(e) else {
        return Err(Error::new_spanned(
            e,
            format!("a spatial segment's inertia is a tensor: {form}"),
        ));
    };
    if a.elems.len() != 3 && a.elems.len() != 6 {
        return Err(Error::new_spanned(
            e,
            format!("expected {form}, found {} components", a.elems.len()),
        ));
    }
    let mut v: Vec<ir::Expr> = a
        .elems
        .iter()
        .map(|x| expr::convert(x, scope, ctx))
        .collect::<Result<_>>()?;
    v.resize(6, ir::Expr::Num(0.0));
    let p: Vec<f64> = params.iter().map(|p| p.default).collect();
    let x: Vec<f64> = v.iter().map(|c| c.eval(&p, &[], &[], &[])).collect();
    if let Some(why) = invalid([x[0], x[1], x[2], x[3], x[4], x[5]]) {
        return Err(Error::new_spanned(
            e,
            format!("the inertia of segment `{segment}` {why} with the parameter defaults"),
        ));
    }
    Ok(v)
}

/// Why `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` is not a rigid body's central inertia, if it is not.
pub fn invalid(i: [f64; 6]) -> Option<String> {
    if i.iter().any(|x| !x.is_finite()) {
        return Some(format!("is not finite ({i:?})"));
    }
    let m = principal_moments(i);
    let scale = m[2].abs().max(f64::MIN_POSITIVE);
    let tol = 1e-12 * scale;
    if m[0] < -tol {
        return Some(format!(
            "is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
            m[0], m[1], m[2]
        ));
    }
    if m[0] + m[1] < m[2] - tol {
        return Some(format!(
            "breaks the triangle inequality: principal moments {:.6e} + {:.6e} < {:.6e}, which no rigid body has",
            m[0], m[1], m[2]
        ));
    }
    None
}

/// Eigenvalues of the symmetric tensor, ascending (the trigonometric closed form).
fn principal_moments(i: [f64; 6]) -> [f64; 3] {
    let [a, b, c, d, e, f] = i; // xx, yy, zz, xy, xz, yz
    let p1 = d * d + e * e + f * f;
    let mut m = if p1 == 0.0 {
        [a, b, c]
    } else {
        let q = (a + b + c) / 3.0;
        let p2 = (a - q).powi(2) + (b - q).powi(2) + (c - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        // B = (A - q I) / p, r = det(B) / 2
        let (ba, bb, bc, bd, be, bf) = ((a - q) / p, (b - q) / p, (c - q) / p, d / p, e / p, f / p);
        let det = ba * (bb * bc - bf * bf) - bd * (bd * bc - bf * be) + be * (bd * bf - bb * be);
        let r = (det / 2.0).clamp(-1.0, 1.0);
        let phi = r.acos() / 3.0;
        let e1 = q + 2.0 * p * phi.cos();
        let e3 = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        [e1, 3.0 * q - e1 - e3, e3]
    };
    m.sort_by(f64::total_cmp);
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn principal_moments_of_a_rotated_box() {
        // diag(1, 2, 3) rotated by 30 degrees about z
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let xx = c * c * 1.0 + s * s * 2.0;
        let yy = s * s * 1.0 + c * c * 2.0;
        let xy = c * s * (1.0 - 2.0);
        let m = principal_moments([xx, yy, 3.0, xy, 0.0, 0.0]);
        for (got, want) in m.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12, "{m:?}");
        }
        assert!(invalid([xx, yy, 3.0, xy, 0.0, 0.0]).is_none());
    }

    #[test]
    fn tensors_no_body_has_are_refused() {
        assert!(invalid([1.0, 1.0, 3.0, 0.0, 0.0, 0.0])
            .unwrap()
            .contains("triangle"));
        assert!(invalid([1.0, 1.0, 1.0, 2.0, 0.0, 0.0])
            .unwrap()
            .contains("semi-definite"));
        assert!(invalid([0.0; 6]).is_none(), "a point mass");
        assert!(
            invalid([1.0, 1.0, 2.0, 0.0, 0.0, 0.0]).is_none(),
            "a thin disc: 1 + 1 = 2"
        );
    }
}
