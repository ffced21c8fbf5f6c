//! Wrapping surfaces: `surfaces { NAME: cylinder { center: [..], radius: R, axis: [..],
//! side: [..], length: L }, NAME: sphere { center: [..], radius: R } }` in a segment.
//!
//! The centre, radius and length are expressions of the parameters (the centre in the
//! segment frame, default its origin); the axis (a spatial cylinder's, default `z` as
//! OpenSim's `WrapCylinder`; a planar model's cylinder is a circle in the plane) and
//! the side the path passes (OpenSim's `quadrant`: `side: [1, 0, 0]` is `+x`) are
//! constant directions, made unit length here.  A radius or length that is not
//! positive with the parameters' defaults, a zero axis or side, or a side along the
//! axis is an error at its span; `check_params` keeps the radius rule at run time.

use super::strip;
use crate::expr::{self, Allowed, Ctx, Scope};
use crate::ir;
use crate::names::{list, suggestion};
use syn::{Error, Expr, Member, Result};

const FIELDS: [(&str, &str); 5] = [
    ("center", "centre in the segment frame (default its origin)"),
    ("radius", "radius (required)"),
    ("axis", "a spatial cylinder's axis (default [0, 0, 1])"),
    (
        "side",
        "the side the path passes (default: the shorter way)",
    ),
    ("length", "a spatial cylinder's length (default unbounded)"),
];

pub(super) fn surface(
    name: &str,
    e: &Expr,
    scope: &Scope,
    defaults: &[(Option<f64>, Option<&Expr>)],
) -> Result<ir::Surface> {
    let form = "write `NAME: cylinder { center: [..], radius: R, side: [..] }` or \
                `NAME: sphere { center: [..], radius: R }`";
    let Expr::Struct(st) = strip(e) else {
        return Err(Error::new_spanned(
            e,
            format!("expected a wrapping surface; {form}"),
        ));
    };
    let kind = st
        .path
        .get_ident()
        .map(|i| i.to_string())
        .unwrap_or_default();
    let keywords = ir::SurfaceShape::ALL.map(ir::SurfaceShape::keyword);
    let Some(shape) = ir::SurfaceShape::ALL
        .into_iter()
        .find(|s| s.keyword() == kind)
    else {
        return Err(Error::new_spanned(
            &st.path,
            format!(
                "unknown surface `{kind}`; the surfaces are {}{}",
                keywords.map(|k| format!("`{k}`")).join(" and "),
                suggestion(&kind, keywords)
            ),
        ));
    };
    let mut fields: Vec<(String, &Expr)> = Vec::new();
    for f in &st.fields {
        let Member::Named(id) = &f.member else {
            return Err(Error::new_spanned(
                &f.member,
                format!("expected a field name; {form}"),
            ));
        };
        let key = id.to_string();
        let allowed: Vec<&str> = FIELDS
            .iter()
            .map(|f| f.0)
            .filter(|&f| {
                shape == ir::SurfaceShape::Cylinder
                    && (scope.dim == 3 || f != "axis" && f != "length")
                    || f == "center"
                    || f == "radius"
            })
            .collect();
        if !allowed.contains(&key.as_str()) {
            return Err(Error::new_spanned(
                id,
                format!(
                    "a {}{kind} takes {}; not `{key}`{}",
                    if scope.dim == 3 {
                        ""
                    } else {
                        "planar model's "
                    },
                    list(&allowed),
                    suggestion(&key, allowed.iter().copied())
                ),
            ));
        }
        if fields.iter().any(|(k, _)| *k == key) {
            return Err(Error::new_spanned(
                id,
                format!("duplicate field `{key}` in surface `{name}`"),
            ));
        }
        fields.push((key, &f.expr));
    }
    let get = |k: &str| fields.iter().find(|(f, _)| f == k).map(|(_, e)| *e);
    let params = |e: &Expr, place: &'static str| {
        expr::convert(
            e,
            scope,
            Ctx {
                allowed: Allowed::Params,
                place,
            },
        )
    };
    let vals: Vec<f64> = defaults.iter().map(|d| d.0.unwrap_or(f64::NAN)).collect();
    let positive = |e: &Expr, what: &str, place: &'static str| -> Result<ir::Expr> {
        let v = params(e, place)?;
        let x = v.eval(&vals, &[], &[], &[]);
        if !x.is_nan() && !(x.is_finite() && x > 0.0) {
            return Err(Error::new_spanned(
                e,
                format!("surface `{name}`'s {what} must be positive, but this is {x} (with the parameters' defaults)"),
            ));
        }
        Ok(v)
    };
    let Some(r) = get("radius") else {
        return Err(Error::new_spanned(
            st,
            format!("surface `{name}` has no `radius`; add `radius: EXPR`"),
        ));
    };
    let radius = positive(r, "radius", "a surface's radius")?;
    let length = get("length")
        .map(|e| positive(e, "length", "a cylinder's length"))
        .transpose()?;
    let center = match get("center") {
        None => vec![ir::Expr::Num(0.0); scope.dim],
        Some(c) => vector_exprs(c, scope, |x| params(x, "a surface's centre"))?,
    };
    let axis = match get("axis") {
        None => [0.0, 0.0, 1.0],
        Some(a) => unit(a, scope, "axis")?,
    };
    let side = match get("side") {
        None => None,
        Some(s) => {
            let v = unit(s, scope, "side")?;
            // the side's part across the axis
            let along: f64 = (0..3).map(|i| v[i] * axis[i]).sum();
            let w: [f64; 3] = std::array::from_fn(|i| v[i] - along * axis[i]);
            let n = w.iter().map(|x| x * x).sum::<f64>().sqrt();
            if n < 1e-9 {
                return Err(Error::new_spanned(
                    s,
                    "a cylinder's `side` must point across its axis (it names the side of the \
                     cylinder the path passes), but this is along the axis",
                ));
            }
            Some(w.map(|x| x / n))
        }
    };
    Ok(ir::Surface {
        name: name.to_string(),
        shape,
        center,
        radius,
        axis,
        side,
        length,
    })
}

/// A vector of the model's dimension, each component converted by `conv`.
fn vector_exprs(
    e: &Expr,
    scope: &Scope,
    conv: impl Fn(&Expr) -> Result<ir::Expr>,
) -> Result<Vec<ir::Expr>> {
    match strip(e) {
        Expr::Array(a) if a.elems.len() == scope.dim => a.elems.iter().map(conv).collect(),
        _ => Err(Error::new_spanned(
            e,
            format!(
                "expected a vector of {} components (the model is {})",
                scope.dim,
                if scope.dim == 3 { "spatial" } else { "planar" }
            ),
        )),
    }
}

/// A constant direction of the model's dimension made unit length (planar: in the
/// plane, `z = 0`); zero is an error.
fn unit(e: &Expr, scope: &Scope, what: &str) -> Result<[f64; 3]> {
    let c = vector_exprs(e, scope, |x| {
        expr::constant(x, scope, "a surface's direction").map(ir::Expr::Num)
    })?;
    let mut v = [0.0; 3];
    for (i, x) in c.iter().enumerate() {
        if let ir::Expr::Num(x) = x {
            v[i] = *x;
        }
    }
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if n == 0.0 {
        return Err(Error::new_spanned(
            e,
            format!("a surface's `{what}` must be a nonzero direction"),
        ));
    }
    Ok(v.map(|x| x / n))
}
