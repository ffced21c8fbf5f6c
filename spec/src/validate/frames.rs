//! Joint frames of spatial models: where a joint's frame sits on the parent (`at`,
//! `orientation`) and on the child (`child_at`, `child_orientation`), as OpenSim's
//! `location_in_parent`, `orientation_in_parent`, `location` and `orientation`.

use super::{err, nonzero, resolve_point, single_ident, strip, vec2, zero, Jnt, Seg};
use crate::expr::{self, Allowed, Ctx, Scope};
use crate::ir;
use syn::{Error, Expr, Result};

const FORMS: &str = "`[a, b, c]` (body-fixed rotations about x, then y, then z, radians, as \
                     OpenSim's orientations) or `axis_angle([x, y, z], angle)`";

fn params(place: &str) -> Ctx<'_> {
    Ctx {
        allowed: Allowed::Params,
        place,
    }
}

/// A fixed orientation: `[a, b, c]` or `axis_angle([x, y, z], angle)`.
fn orientation(e: &Expr, scope: &Scope, ps: &[ir::Param]) -> Result<ir::Orientation> {
    match strip(e) {
        Expr::Array(a) if a.elems.len() == 3 => Ok(ir::Orientation::BodyFixedXyz(
            a.elems
                .iter()
                .map(|x| expr::convert(x, scope, params("a joint frame's orientation")))
                .collect::<Result<_>>()?,
        )),
        Expr::Call(c)
            if single_ident(&c.func).is_some_and(|f| f == "axis_angle") && c.args.len() == 2 =>
        {
            let axis_e = &c.args[0];
            let axis = vec2(axis_e, scope, params("the axis of an orientation"))?;
            let axis = nonzero(axis, axis_e, ps, "the axis of an orientation")?;
            let angle = expr::convert(&c.args[1], scope, params("the angle of an orientation"))?;
            Ok(ir::Orientation::AxisAngle { axis, angle })
        }
        _ => Err(Error::new_spanned(
            e,
            format!("expected an orientation: {FORMS}"),
        )),
    }
}

/// The joint frame's orientation in the parent, and its location and orientation in
/// the child; `None` when a field is in error (reported in `d`).
pub(super) fn joint_frames(
    d: &mut super::Diag,
    j: &Jnt,
    segs: &[Seg],
    seg_points: &[Vec<(String, Option<ir::Vector>)>],
    scope: &Scope,
    ps: &[ir::Param],
) -> Option<(Option<ir::Orientation>, ir::Vector, Option<ir::Orientation>)> {
    let dim = scope.dim;
    let mut ok = true;
    if dim == 2 {
        for f in ["orientation", "child_at", "child_orientation"] {
            if let Some(e) = j.fields.get(f) {
                d.push(Error::new_spanned(
                    e,
                    format!("`{f}` is for spatial models; a planar joint's frame is the parent's, at `at`"),
                ));
                ok = false;
            }
        }
    }
    let mut read = |f: &str, d: &mut super::Diag| match j.fields.get(f) {
        None => None,
        Some(e) => {
            let o = d.ok(orientation(e, scope, ps));
            ok &= o.is_some();
            o
        }
    };
    let in_parent = read("orientation", d);
    let in_child = read("child_orientation", d);
    let child_at = match j.fields.get("child_at") {
        None => zero(dim),
        Some(e) => match single_ident(e) {
            // a named point of the child
            Some(pid) => match j.child {
                Some(c) => match d.ok(resolve_point(pid, &segs[c], &seg_points[c])).flatten() {
                    Some(v) => v,
                    None => {
                        ok = false;
                        zero(dim)
                    }
                },
                None => {
                    ok = false;
                    zero(dim)
                }
            },
            None if !matches!(strip(e), Expr::Array(_)) => {
                d.push(err(
                    syn::spanned::Spanned::span(e),
                    "expected a named point of the child (`child_at: knee`) or a vector in the \
                     child frame (`child_at: [x, y, z]`)",
                ));
                ok = false;
                zero(dim)
            }
            None => match d.ok(vec2(e, scope, params("a joint's location on the child"))) {
                Some(v) => v,
                None => {
                    ok = false;
                    zero(dim)
                }
            },
        },
    };
    ok.then_some((in_parent, child_at, in_child))
}
