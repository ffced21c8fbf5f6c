//! Wrapping surfaces: `surfaces { NAME: cylinder { center: [..], radius: R, axis: [..],
//! side: [..], length: L }, NAME: sphere { center: [..], radius: R }, NAME: ellipsoid {
//! center: [..], radii: [A, B, C], orientation: [X, Y, Z], side: [..], method: M } }` in a
//! segment.
//!
//! An ellipsoid (spatial models) has its radii along its own axes, turned from the
//! segment's by the body-fixed angles `orientation` (OpenSim's `xyz_body_rotation`,
//! constants); its `side` (OpenSim's `quadrant`) must be one of those axes, either way;
//! its `method` is OpenSim's PathWrap method (`hybrid`, the default, `midpoint`, `axial`).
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

const FIELDS: [(&str, &str); 8] = [
    ("center", "centre in the segment frame (default its origin)"),
    ("radius", "radius (required)"),
    ("radii", "an ellipsoid's radii along its axes (required)"),
    (
        "orientation",
        "an ellipsoid's body-fixed x-y-z angles (default none)",
    ),
    ("axis", "a spatial cylinder's axis (default [0, 0, 1])"),
    (
        "side",
        "the side the path passes (default: the shorter way)",
    ),
    ("length", "a spatial cylinder's length (default unbounded)"),
    (
        "method",
        "how an ellipsoid's path plane is chosen: hybrid (default), midpoint or axial",
    ),
];

pub(super) fn surface(
    name: &str,
    e: &Expr,
    scope: &Scope,
    defaults: &[(Option<f64>, Option<&Expr>)],
) -> Result<ir::Surface> {
    let form = "write `NAME: cylinder { center: [..], radius: R, side: [..] }`, \
                `NAME: sphere { center: [..], radius: R }` or \
                `NAME: ellipsoid { center: [..], radii: [A, B, C], orientation: [..] }`";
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
                {
                    let k = keywords.map(|k| format!("`{k}`"));
                    format!("{} and {}", k[..k.len() - 1].join(", "), k[k.len() - 1])
                },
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
            .filter(|&f| match shape {
                ir::SurfaceShape::Cylinder => {
                    f != "radii"
                        && f != "orientation"
                        && f != "method"
                        && (scope.dim == 3 || f != "axis" && f != "length")
                }
                ir::SurfaceShape::Sphere => f == "center" || f == "radius",
                ir::SurfaceShape::Ellipsoid => {
                    matches!(f, "center" | "radii" | "orientation" | "side" | "method")
                }
            })
            .collect();
        if !allowed.contains(&key.as_str()) {
            return Err(Error::new_spanned(
                id,
                format!(
                    "{} {}{kind} takes {}; not `{key}`{}",
                    if scope.dim == 3 && shape == ir::SurfaceShape::Ellipsoid {
                        "an"
                    } else {
                        "a"
                    },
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
    if shape == ir::SurfaceShape::Ellipsoid && scope.dim != 3 {
        return Err(Error::new_spanned(
            &st.path,
            format!("surface `{name}`: an ellipsoid needs a spatial model (3-D vectors)"),
        ));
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
    let radii = if shape == ir::SurfaceShape::Ellipsoid {
        let Some(r) = get("radii") else {
            return Err(Error::new_spanned(
                st,
                format!("surface `{name}` has no `radii`; add `radii: [A, B, C]`"),
            ));
        };
        let Expr::Array(a) = strip(r) else {
            return Err(Error::new_spanned(
                r,
                "expected an ellipsoid's three radii `[A, B, C]`",
            ));
        };
        if a.elems.len() != 3 {
            return Err(Error::new_spanned(
                r,
                format!("expected three radii, not {}", a.elems.len()),
            ));
        }
        a.elems
            .iter()
            .map(|e| positive(e, "radius", "an ellipsoid's radius"))
            .collect::<Result<Vec<_>>>()?
    } else {
        let Some(r) = get("radius") else {
            return Err(Error::new_spanned(
                st,
                format!("surface `{name}` has no `radius`; add `radius: EXPR`"),
            ));
        };
        vec![positive(r, "radius", "a surface's radius")?]
    };
    let rotation = match get("orientation") {
        None => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        Some(o) => {
            let c = vector_exprs(o, scope, |x| {
                expr::constant(x, scope, "an ellipsoid's orientation").map(ir::Expr::Num)
            })?;
            let v: Vec<f64> = c
                .iter()
                .map(|x| match x {
                    ir::Expr::Num(x) => *x,
                    _ => 0.0,
                })
                .collect();
            body_fixed_xyz(v[0], v[1], v[2])
        }
    };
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
        Some(s) if shape == ir::SurfaceShape::Ellipsoid => {
            let v = unit(s, scope, "side")?;
            let along = (0..3).find(|&k| {
                let c: f64 = (0..3).map(|i| v[i] * rotation[i][k]).sum();
                (c.abs() - 1.0).abs() < 1e-6
            });
            let Some(k) = along else {
                return Err(Error::new_spanned(
                    s,
                    "an ellipsoid's `side` must be one of its axes (either way; in the \
                     segment frame, the columns of its orientation): it names the half of \
                     the ellipsoid the path passes over",
                ));
            };
            let sign: f64 = (0..3).map(|i| v[i] * rotation[i][k]).sum::<f64>().signum();
            Some([0, 1, 2].map(|i| sign * rotation[i][k]))
        }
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
    let method = match get("method") {
        None => ir::WrapMethod::Hybrid,
        Some(m) => {
            let word = match strip(m) {
                Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
                _ => None,
            };
            let keywords = ir::WrapMethod::ALL.map(ir::WrapMethod::keyword);
            match ir::WrapMethod::ALL
                .into_iter()
                .find(|k| Some(k.keyword()) == word.as_deref())
            {
                Some(k) => k,
                None => {
                    return Err(Error::new_spanned(
                        m,
                        format!(
                            "an ellipsoid's `method` is one of {} (OpenSim's PathWrap methods){}",
                            list(&keywords),
                            suggestion(word.as_deref().unwrap_or(""), keywords)
                        ),
                    ))
                }
            }
        }
    };
    Ok(ir::Surface {
        name: name.to_string(),
        shape,
        center,
        radii,
        rotation,
        axis,
        side,
        length,
        method,
    })
}

/// `Rx(a) Ry(b) Rz(c)`: body-fixed rotations about x, the turned y, the twice turned z.
fn body_fixed_xyz(a: f64, b: f64, c: f64) -> [[f64; 3]; 3] {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let (sc, cc) = c.sin_cos();
    let rx = [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]];
    let ry = [[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]];
    let rz = [[cc, -sc, 0.0], [sc, cc, 0.0], [0.0, 0.0, 1.0]];
    let mul = |x: [[f64; 3]; 3], y: [[f64; 3]; 3]| {
        std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| x[i][k] * y[k][j]).sum()))
    };
    mul(mul(rx, ry), rz)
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
