//! A custom joint's transform (OpenSim's `CustomJoint` and its `SpatialTransform`):
//! `rotations: [axis_angle([x, y, z], ANGLE), ..]` (body-fixed, in order) and
//! `translation: [x, y, z]` (parent joint-frame components), the angles and the
//! translation expressions of the parameters and coordinates (splines of a knee angle,
//! or another joint's coordinate where OpenSim couples coordinates).

use super::{nonzero, single_ident, strip, vec2, zero, Jnt};
use crate::expr::{self, Allowed, Ctx, Scope};
use crate::ir;
use syn::{Error, Expr, Result};

const ROTATION_FORM: &str = "`rotations: [axis_angle([x, y, z], ANGLE), ..]` (each axis in the frame the rotations before it leave, the angle an expression of parameters and coordinates)";

fn moving(place: &str) -> Ctx<'_> {
    Ctx {
        allowed: Allowed::PointPosition,
        place,
    }
}

/// The transform of custom joint `j`; each of its own coordinates must move it.
pub(super) fn transform(j: &Jnt, scope: &Scope, params: &[ir::Param]) -> Result<ir::JointKind> {
    let mut rotations = Vec::new();
    if let Some(e) = j.fields.get("rotations") {
        let Expr::Array(a) = strip(e) else {
            return Err(Error::new_spanned(e, format!("expected {ROTATION_FORM}")));
        };
        for r in &a.elems {
            match strip(r) {
                Expr::Call(c)
                    if single_ident(&c.func).is_some_and(|f| f == "axis_angle")
                        && c.args.len() == 2 =>
                {
                    let axis_e = &c.args[0];
                    let ctx = Ctx {
                        allowed: Allowed::Params,
                        place: "a custom joint's rotation axis",
                    };
                    let axis = vec2(axis_e, scope, ctx)?;
                    let axis = nonzero(axis, axis_e, params, "the axis of a rotation")?;
                    let angle = expr::convert(
                        &c.args[1],
                        scope,
                        moving("a custom joint's rotation angle"),
                    )?;
                    rotations.push((axis, angle));
                }
                _ => return Err(Error::new_spanned(r, format!("expected {ROTATION_FORM}"))),
            }
        }
    }
    let translation = match j.fields.get("translation") {
        None => zero(3),
        Some(e) => vec2(e, scope, moving("a custom joint's translation"))?,
    };
    let kind = ir::JointKind::Custom {
        rotations,
        translation,
    };
    // a coordinate that moves nothing would be a degree of freedom without inertia
    let mut used = Vec::new();
    kind.expressions()
        .for_each(|e| e.coordinates_used(&mut used));
    if let Some(Expr::Array(a)) = j.fields.get("coordinates").map(|e| strip(e)) {
        for (el, c) in a.elems.iter().zip(&j.coords) {
            if !used.contains(c) {
                return Err(Error::new_spanned(
                    el,
                    format!(
                        "coordinate `{}` moves nothing: no rotation angle or translation of custom joint `{}` reads it",
                        scope.coords[*c], j.name
                    ),
                ));
            }
        }
    }
    Ok(kind)
}
