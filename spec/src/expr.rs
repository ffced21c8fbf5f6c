//! Expressions: `syn::Expr` -> [`ir::Expr`], with the names an expression may use
//! depending on where it stands.

use crate::ir::{self, Func};
use crate::names::{list, suggestion};
use syn::{BinOp, Error, Expr, Ident, Lit, Result, UnOp};

/// Which names an expression may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allowed {
    /// numbers, `pi`, arithmetic and functions only (parameter defaults, `initial`, `simulate`)
    Constant,
    /// parameters (geometry, masses, inertias, gravity)
    Params,
    /// parameters, inputs, coordinates and speeds (loads)
    Loads,
    /// parameters, inputs, coordinates and time `t` (a muscle's length)
    MuscleLength,
    /// parameters, inputs and time `t` (a muscle's excitation)
    Excitation,
    /// parameters, coordinates and speeds (stop conditions)
    Stop,
    /// parameters and coordinates (a named point's position: a point may move with a
    /// joint angle, as OpenSim's moving path points do)
    PointPosition,
}

/// The names declared in the model, in index order.
pub struct Scope<'a> {
    pub params: &'a [String],
    pub inputs: &'a [String],
    pub coords: &'a [String],
    /// the speeds' names (`COORD_dot`, or a ball or free joint's declared speeds)
    pub speeds: &'a [String],
    /// segments with their named points (for `SEGMENT.POINT.x` in loads and stops)
    pub segments: &'a [(String, Vec<String>)],
    /// each segment's wrapping surfaces' names (for muscle paths), by segment index
    pub surfaces: &'a [Vec<String>],
    /// the model's dimension: 2 (planar) or 3 (spatial)
    pub dim: usize,
}

impl Scope<'_> {
    pub const EMPTY: Scope<'static> = Scope {
        params: &[],
        inputs: &[],
        coords: &[],
        speeds: &[],
        segments: &[],
        surfaces: &[],
        dim: 2,
    };
}

/// Where an expression stands: what it may use and how to name the place in messages.
#[derive(Clone, Copy)]
pub struct Ctx<'a> {
    pub allowed: Allowed,
    /// e.g. "a parameter default", "the mass of a segment", "a load"
    pub place: &'a str,
}

const CONSTANT_FORMS: &str = "numbers, `pi`, + - * /, parentheses and functions";

/// Converts `e`; the first problem found is returned as an error at its span.
pub fn convert(e: &Expr, scope: &Scope, ctx: Ctx) -> Result<ir::Expr> {
    let conv = |e: &Expr| convert(e, scope, ctx).map(Box::new);
    match e {
        Expr::Lit(lit) => number(&lit.lit).map(ir::Expr::Num),
        Expr::Paren(p) => convert(&p.expr, scope, ctx),
        Expr::Group(g) => convert(&g.expr, scope, ctx),
        Expr::Path(_) => match single_ident(e) {
            Some(id) => resolve(id, scope, ctx),
            None => Err(Error::new_spanned(
                e,
                "expected a plain name here, not a path",
            )),
        },
        Expr::Unary(u) => match u.op {
            UnOp::Neg(_) => Ok(ir::Expr::Neg(conv(&u.expr)?)),
            _ => Err(Error::new_spanned(
                u.op,
                "unsupported operator; the only unary operator is `-`",
            )),
        },
        Expr::Binary(b) => {
            let (l, r) = (&*b.left, &*b.right);
            match b.op {
                BinOp::Add(_) => Ok(ir::Expr::Add(conv(l)?, conv(r)?)),
                BinOp::Sub(_) => Ok(ir::Expr::Sub(conv(l)?, conv(r)?)),
                BinOp::Mul(_) => Ok(ir::Expr::Mul(conv(l)?, conv(r)?)),
                BinOp::Div(_) => Ok(ir::Expr::Div(conv(l)?, conv(r)?)),
                BinOp::BitXor(_) => Err(Error::new_spanned(
                    b.op,
                    "`^` is not a power operator here; write `pow(base, exponent)`",
                )),
                _ => Err(Error::new_spanned(
                    b.op,
                    "unsupported operator; expected one of + - * /",
                )),
            }
        }
        Expr::Call(call) => {
            let Some(fname) = single_ident(&call.func) else {
                return Err(Error::new_spanned(
                    &call.func,
                    "expected a function name, one of: sin, cos, tan, exp, ln, sqrt, abs, atan2, pow, min, max, step, spline",
                ));
            };
            let name = fname.to_string();
            if name == "distance" || name == "distance_rate" {
                return distance(call, &name, scope, ctx);
            }
            if name == "spline" {
                return spline(call, scope, ctx);
            }
            let Some(f) = Func::from_name(&name) else {
                let all: Vec<&str> = Func::ALL.iter().map(|f| f.name()).collect();
                return Err(Error::new(
                    fname.span(),
                    format!(
                        "unknown function `{name}`; functions are: {}{}",
                        all.join(", "),
                        suggestion(&name, all.iter().copied())
                    ),
                ));
            };
            if call.args.len() != f.arity() {
                let usage = match f {
                    Func::Atan2 => "atan2(y, x)".to_string(),
                    Func::Pow => "pow(base, exponent)".to_string(),
                    Func::Min | Func::Max => format!("{name}(a, b)"),
                    _ => format!("{name}(x)"),
                };
                let plural = if f.arity() == 1 { "" } else { "s" };
                return Err(Error::new_spanned(
                    call,
                    format!(
                        "`{name}` takes {} argument{plural}, found {}: write `{usage}`",
                        f.arity(),
                        call.args.len()
                    ),
                ));
            }
            let args = call
                .args
                .iter()
                .map(|a| convert(a, scope, ctx))
                .collect::<Result<Vec<_>>>()?;
            Ok(ir::Expr::Call(f, args))
        }
        Expr::Field(f) => point(f, scope, ctx),
        Expr::MethodCall(m) => Err(Error::new_spanned(
            e,
            format!(
                "method calls are not supported; write `{}(..)` as a function call",
                m.method
            ),
        )),
        _ => Err(Error::new_spanned(
            e,
            format!("unsupported expression; expected {CONSTANT_FORMS}, and names"),
        )),
    }
}

/// `SEGMENT.POINT.C` (or `SEGMENT.com.C`) with `C` one of `x y vx vy`: a named
/// point's position or velocity in ground components, in loads and stop conditions.
fn point(f: &syn::ExprField, scope: &Scope, ctx: Ctx) -> Result<ir::Expr> {
    let usage =
        "write `SEGMENT.POINT.x` (or `.y`, `.z`, `.vx`, `.vy`, `.vz`; `SEGMENT.com.x` for the centre of mass)";
    if !matches!(
        ctx.allowed,
        Allowed::Loads | Allowed::Stop | Allowed::MuscleLength
    ) {
        return Err(Error::new_spanned(
            f,
            format!(
                "point kinematics may be used in loads, stop conditions and muscle lengths, not in {}",
                ctx.place
            ),
        ));
    }
    let comp_name = match &f.member {
        syn::Member::Named(id) => id.to_string(),
        syn::Member::Unnamed(_) => String::new(),
    };
    let found = ir::PointComponent::ALL
        .iter()
        .find(|(n, _)| *n == comp_name)
        .filter(|(_, c)| c.index(scope.dim).is_some());
    let Some(&(_, component)) = found else {
        let z = if scope.dim == 2 && matches!(comp_name.as_str(), "z" | "vz") {
            " (a planar model has no z)"
        } else {
            ""
        };
        return Err(Error::new_spanned(
            &f.member,
            format!("unknown point quantity `{comp_name}`{z}; {usage}"),
        ));
    };
    if ctx.allowed == Allowed::MuscleLength && comp_name.starts_with('v') {
        return Err(Error::new_spanned(
            &f.member,
            format!(
                "a muscle's length depends on positions only (its moment arms are -dL/dq), not on `{comp_name}`"
            ),
        ));
    }
    let (segment, point) = point_ref(&f.base, scope, usage)?;
    Ok(ir::Expr::Point {
        segment,
        point,
        component,
    })
}

/// `SEGMENT.POINT` (or `SEGMENT.com`): the segment and the point (`None` = the centre of
/// mass); `usage` ends the messages.
pub(crate) fn point_ref(e: &Expr, scope: &Scope, usage: &str) -> Result<(usize, Option<usize>)> {
    let syn::Expr::Field(inner) = strip_parens(e) else {
        return Err(Error::new_spanned(
            e,
            format!("expected `SEGMENT.POINT`; {usage}"),
        ));
    };
    let (Some(seg_id), syn::Member::Named(pt_id)) = (single_ident(&inner.base), &inner.member)
    else {
        return Err(Error::new_spanned(
            inner,
            format!("expected `SEGMENT.POINT`; {usage}"),
        ));
    };
    let seg_name = seg_id.to_string();
    let Some(segment) = scope.segments.iter().position(|(n, _)| *n == seg_name) else {
        let names: Vec<&str> = scope.segments.iter().map(|(n, _)| n.as_str()).collect();
        return Err(Error::new(
            seg_id.span(),
            format!(
                "unknown segment `{seg_name}`; segments are: {}{}",
                list(&names),
                suggestion(&seg_name, names.iter().copied())
            ),
        ));
    };
    let pt_name = pt_id.to_string();
    let points = &scope.segments[segment].1;
    let point = if pt_name == "com" {
        None
    } else {
        match points.iter().position(|p| *p == pt_name) {
            Some(i) => Some(i),
            None => {
                let names: Vec<&str> = points.iter().map(String::as_str).chain(["com"]).collect();
                let surfaces: Vec<&str> = scope
                    .surfaces
                    .get(segment)
                    .map(|v| v.iter().map(String::as_str).collect())
                    .unwrap_or_default();
                let also = if surfaces.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; its surfaces (between two points of a path): {}",
                        list(&surfaces)
                    )
                };
                return Err(Error::new(
                    pt_id.span(),
                    format!(
                        "segment `{seg_name}` has no point `{pt_name}`; its points are: {}{also}{}",
                        list(&names),
                        suggestion(&pt_name, names.iter().chain(&surfaces).copied())
                    ),
                ));
            }
        }
    };
    Ok((segment, point))
}

/// `spline(x, [x0, x1, ..], [y0, y1, ..])`: OpenSim's `SimmSpline` through the knots
/// (constant numbers, `x` strictly increasing, at least two), at `x` (`spline.rs`).
fn spline(call: &syn::ExprCall, scope: &Scope, ctx: Ctx) -> Result<ir::Expr> {
    let usage = "write `spline(x, [x0, x1, ..], [y0, y1, ..])` with constant knots, x increasing";
    if call.args.len() != 3 {
        return Err(Error::new_spanned(
            call,
            format!("`spline` takes three arguments; {usage}"),
        ));
    }
    let arg = convert(&call.args[0], scope, ctx)?;
    let knots = |e: &Expr, what: &str| -> Result<Vec<f64>> {
        let Expr::Array(a) = strip_parens(e) else {
            return Err(Error::new_spanned(
                e,
                format!("expected the knots' {what} as a list; {usage}"),
            ));
        };
        a.elems
            .iter()
            .map(|v| constant(v, scope, "a spline's knots"))
            .collect()
    };
    let xs = knots(&call.args[1], "abscissae")?;
    let ys = knots(&call.args[2], "values")?;
    if xs.len() < 2 || xs.len() != ys.len() {
        return Err(Error::new_spanned(
            call,
            format!(
                "a spline needs two knots or more, as many values as abscissae (found {} and {}); {usage}",
                xs.len(),
                ys.len()
            ),
        ));
    }
    if let Some(k) = (1..xs.len()).find(|&k| xs[k] <= xs[k - 1]) {
        let Expr::Array(a) = strip_parens(&call.args[1]) else {
            unreachable!("read as a list above")
        };
        return Err(Error::new_spanned(
            &a.elems[k],
            format!(
                "a spline's abscissae must increase: {} after {}",
                xs[k],
                xs[k - 1]
            ),
        ));
    }
    let args = std::iter::once(arg)
        .chain(xs.into_iter().chain(ys).map(ir::Expr::Num))
        .collect();
    Ok(ir::Expr::Call(Func::Spline, args))
}

/// `distance(A, B)` and `distance_rate(A, B)` of two named points (`SEGMENT.POINT`):
/// `|p_A - p_B|` and its time derivative `(p_A - p_B) . (v_A - v_B) / |p_A - p_B|`,
/// written out in the points' ground components.
fn distance(call: &syn::ExprCall, name: &str, scope: &Scope, ctx: Ctx) -> Result<ir::Expr> {
    let usage = format!(
        "write `{name}(SEGMENT.POINT, SEGMENT.POINT)` (`SEGMENT.com` for a centre of mass)"
    );
    let length_ok = ctx.allowed == Allowed::MuscleLength && name == "distance";
    if !matches!(ctx.allowed, Allowed::Loads | Allowed::Stop) && !length_ok {
        let also = if ctx.allowed == Allowed::MuscleLength {
            " (a muscle's length may use `distance`, not its rate)"
        } else {
            ""
        };
        return Err(Error::new_spanned(
            call,
            format!(
                "`{name}` of points may be used in loads and stop conditions, not in {}{also}",
                ctx.place
            ),
        ));
    }
    if call.args.len() != 2 {
        return Err(Error::new_spanned(
            call,
            format!("`{name}` takes two points: {usage}"),
        ));
    }
    let a = point_ref(&call.args[0], scope, &usage)?;
    let b = point_ref(&call.args[1], scope, &usage)?;
    Ok(point_distance(a, b, scope.dim, name == "distance_rate"))
}

/// `|p_A - p_B|` of two points (segment, point or `None` for the centre of mass), or with
/// `rate` its time derivative, in the points' ground components.
pub(crate) fn point_distance(
    a: (usize, Option<usize>),
    b: (usize, Option<usize>),
    dim: usize,
    rate: bool,
) -> ir::Expr {
    use ir::PointComponent as C;
    let (pos, vel): (&[C], &[C]) = if dim == 3 {
        (&[C::X, C::Y, C::Z], &[C::Vx, C::Vy, C::Vz])
    } else {
        (&[C::X, C::Y], &[C::Vx, C::Vy])
    };
    let at = |(segment, point): (usize, Option<usize>), component| ir::Expr::Point {
        segment,
        point,
        component,
    };
    let diff = |c: C| ir::Expr::Sub(Box::new(at(a, c)), Box::new(at(b, c)));
    let sum = |terms: Vec<ir::Expr>| {
        terms
            .into_iter()
            .reduce(|x, y| ir::Expr::Add(Box::new(x), Box::new(y)))
            .expect("two or three components")
    };
    let length = ir::Expr::Call(
        Func::Sqrt,
        vec![sum(pos
            .iter()
            .map(|&c| ir::Expr::Mul(Box::new(diff(c)), Box::new(diff(c))))
            .collect())],
    );
    if !rate {
        length
    } else {
        let dot = sum(pos
            .iter()
            .zip(vel)
            .map(|(&p, &v)| ir::Expr::Mul(Box::new(diff(p)), Box::new(diff(v))))
            .collect());
        ir::Expr::Div(Box::new(dot), Box::new(length))
    }
}

fn strip_parens(e: &Expr) -> &Expr {
    match e {
        Expr::Paren(p) => strip_parens(&p.expr),
        Expr::Group(g) => strip_parens(&g.expr),
        _ => e,
    }
}

/// Converts a constant expression and evaluates it (`scope` only serves the
/// messages about names, which a constant may not use).
pub fn constant(e: &Expr, scope: &Scope, place: &str) -> Result<f64> {
    let ctx = Ctx {
        allowed: Allowed::Constant,
        place,
    };
    let v = convert(e, scope, ctx)?.eval(&[], &[], &[], &[]);
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::new_spanned(
            e,
            format!("{place} must be a finite number, but this evaluates to {v}"),
        ))
    }
}

/// The identifier of a path expression that is a single plain name.
pub fn single_ident(e: &Expr) -> Option<&Ident> {
    match e {
        Expr::Path(p) if p.qself.is_none() => p.path.get_ident(),
        Expr::Group(g) => single_ident(&g.expr),
        Expr::Paren(p) => single_ident(&p.expr),
        _ => None,
    }
}

fn number(lit: &Lit) -> Result<f64> {
    let (value, suffix) = match lit {
        Lit::Int(i) => (i.base10_parse::<f64>(), i.suffix()),
        Lit::Float(f) => (f.base10_parse::<f64>(), f.suffix()),
        _ => {
            return Err(Error::new(
                lit.span(),
                "expected a number (like `2`, `0.5` or `1e-3`)",
            ))
        }
    };
    if !suffix.is_empty() {
        return Err(Error::new(
            lit.span(),
            format!("numeric suffixes are not supported; remove `{suffix}`"),
        ));
    }
    value
}

fn resolve(id: &Ident, scope: &Scope, ctx: Ctx) -> Result<ir::Expr> {
    let name = id.to_string();
    if name == "pi" {
        return Ok(ir::Expr::Pi);
    }
    if name == "t" {
        return match ctx.allowed {
            Allowed::MuscleLength | Allowed::Excitation => Ok(ir::Expr::Time),
            _ => Err(Error::new(
                id.span(),
                format!(
                    "time `t` may be used only in a muscle's `length` and `excitation`, not in {}; \
                     supply time-varying loads as inputs",
                    ctx.place
                ),
            )),
        };
    }
    let pos = |names: &[String], n: &str| names.iter().position(|x| x == n);
    let found = if let Some(i) = pos(scope.params, &name) {
        Some((ir::Expr::Param(i), "a parameter"))
    } else if let Some(i) = pos(scope.inputs, &name) {
        Some((ir::Expr::Input(i), "an input"))
    } else if let Some(i) = pos(scope.coords, &name) {
        Some((ir::Expr::Coord(i), "a coordinate"))
    } else {
        pos(scope.speeds, &name).map(|i| (ir::Expr::Speed(i), "a speed"))
    };
    let place = ctx.place;
    if found.is_none() {
        if let Some(c) = name
            .strip_suffix("_dot")
            .filter(|c| scope.coords.contains(&c.to_string()))
        {
            return Err(Error::new(
                id.span(),
                format!(
                    "`{c}` is a quaternion coordinate, whose rate is not a speed (it follows from the angular velocity); use the speeds ({})",
                    scope.speeds.join(", ")
                ),
            ));
        }
    }
    let msg = match (ctx.allowed, found) {
        (Allowed::Loads, Some((e, _))) => return Ok(e),
        (Allowed::Stop, Some((e, _))) if !matches!(e, ir::Expr::Input(_)) => return Ok(e),
        (Allowed::Stop, Some((_, what))) => {
            format!(
                "`{name}` is {what}, but {place} may use only parameters, coordinates and speeds"
            )
        }
        (Allowed::Stop, None) => {
            let known: Vec<&str> = scope
                .params
                .iter()
                .chain(scope.coords)
                .chain(scope.speeds)
                .map(String::as_str)
                .collect();
            format!(
                "unknown name `{name}` in {place}; known names are: {}{}",
                known.join(", "),
                suggestion(&name, known.iter().copied())
            )
        }
        (Allowed::MuscleLength, Some((e, _))) if !matches!(e, ir::Expr::Speed(_)) => return Ok(e),
        (Allowed::Excitation, Some((e @ (ir::Expr::Param(_) | ir::Expr::Input(_)), _))) => {
            return Ok(e)
        }
        (Allowed::MuscleLength | Allowed::Excitation, Some((_, what))) => format!(
            "`{name}` is {what}, but {place} may use only {}",
            if ctx.allowed == Allowed::MuscleLength {
                "parameters, inputs, coordinates and time `t`"
            } else {
                "parameters, inputs and time `t`"
            }
        ),
        (Allowed::MuscleLength | Allowed::Excitation, None) => {
            let mut known: Vec<&str> = scope
                .params
                .iter()
                .chain(scope.inputs)
                .map(String::as_str)
                .collect();
            if ctx.allowed == Allowed::MuscleLength {
                known.extend(scope.coords.iter().map(String::as_str));
            }
            format!(
                "unknown name `{name}` in {place}; known names are: {}, t{}",
                known.join(", "),
                suggestion(&name, known.iter().copied())
            )
        }
        (Allowed::PointPosition, Some((e @ (ir::Expr::Param(_) | ir::Expr::Coord(_)), _))) => {
            return Ok(e)
        }
        (Allowed::PointPosition, Some((_, what))) => {
            format!("`{name}` is {what}, but {place} may use only parameters and coordinates")
        }
        (Allowed::PointPosition, None) => {
            let known: Vec<&str> = scope
                .params
                .iter()
                .chain(scope.coords)
                .map(String::as_str)
                .collect();
            format!(
                "unknown name `{name}` in {place}; known names are: {}{}",
                known.join(", "),
                suggestion(&name, known.iter().copied())
            )
        }
        (Allowed::Params, Some((e @ ir::Expr::Param(_), _))) => return Ok(e),
        (Allowed::Constant, Some((_, what))) => {
            format!("`{name}` is {what}, but {place} must be a constant: {CONSTANT_FORMS}")
        }
        (Allowed::Constant, None) => {
            format!("unknown name `{name}`; {place} must be a constant: {CONSTANT_FORMS}")
        }
        (Allowed::Params, Some((_, what))) => format!(
            "`{name}` is {what}, but {place} may only use parameters{}",
            if scope.params.is_empty() {
                String::new()
            } else {
                format!(" ({})", list(scope.params))
            }
        ),
        (Allowed::Params, None) if scope.params.is_empty() => format!(
            "unknown parameter `{name}`; the model declares no parameters \
             (declare it in `parameters {{ {name}: VALUE, }}`)"
        ),
        (Allowed::Params, None) => format!(
            "unknown parameter `{name}`; parameters are: {}{}",
            list(scope.params),
            suggestion(&name, scope.params.iter().map(String::as_str))
        ),
        (Allowed::Loads, None) => {
            let mut known = Vec::new();
            for (what, names) in [
                ("parameters", scope.params),
                ("inputs", scope.inputs),
                ("coordinates", scope.coords),
                ("speeds", scope.speeds),
            ] {
                if !names.is_empty() {
                    known.push(format!("{what} {}", list(names)));
                }
            }
            let all = scope
                .params
                .iter()
                .chain(scope.inputs)
                .chain(scope.coords)
                .chain(scope.speeds)
                .map(String::as_str);
            format!(
                "unknown name `{name}` in {place}; known names are: {}{}",
                if known.is_empty() {
                    "none (declare parameters or inputs)".to_string()
                } else {
                    known.join("; ")
                },
                suggestion(&name, all)
            )
        }
    };
    Err(Error::new(id.span(), msg))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn conv(src: &str, allowed: Allowed) -> Result<ir::Expr> {
        let e: Expr = syn::parse_str(src).unwrap();
        let params = ["m".to_string(), "l".to_string()];
        let inputs = ["F".to_string()];
        let coords = ["x".to_string(), "phi".to_string()];
        let speeds = ["x_dot".to_string(), "phi_dot".to_string()];
        let segments = [("arm".to_string(), vec!["hand".to_string()])];
        let scope = Scope {
            params: &params,
            inputs: &inputs,
            coords: &coords,
            speeds: &speeds,
            segments: &segments,
            surfaces: &[],
            dim: 2,
        };
        convert(
            &e,
            &scope,
            Ctx {
                allowed,
                place: "this place",
            },
        )
    }

    #[test]
    fn converts_all_forms() {
        use ir::Expr::*;
        let e = conv("-m * l / (2 + 3.5) - F + x * phi_dot", Allowed::Loads).unwrap();
        let b = Box::new;
        let expected = Add(
            b(Sub(
                b(Div(
                    b(Mul(b(Neg(b(Param(0)))), b(Param(1)))),
                    b(Add(b(Num(2.0)), b(Num(3.5)))),
                )),
                b(Input(0)),
            )),
            b(Mul(b(Coord(0)), b(Speed(1)))),
        );
        assert_eq!(e, expected);
        let e = conv("atan2(sin(phi), pow(l, 2)) + pi", Allowed::Loads).unwrap();
        assert_eq!(
            e,
            Add(
                b(Call(
                    Func::Atan2,
                    vec![
                        Call(Func::Sin, vec![Coord(1)]),
                        Call(Func::Pow, vec![Param(1), Num(2.0)])
                    ]
                )),
                b(Pi)
            )
        );
    }

    #[test]
    fn scopes() {
        assert!(conv("m * l", Allowed::Params).is_ok());
        let err = conv("m * x", Allowed::Params).unwrap_err().to_string();
        assert!(err.contains("`x` is a coordinate"), "{err}");
        let err = conv("F", Allowed::Params).unwrap_err().to_string();
        assert!(err.contains("`F` is an input"), "{err}");
        let err = conv("m", Allowed::Constant).unwrap_err().to_string();
        assert!(err.contains("must be a constant"), "{err}");
        let err = conv("ll", Allowed::Params).unwrap_err().to_string();
        assert!(err.contains("did you mean `l`?"), "{err}");
        let err = conv("G", Allowed::Loads).unwrap_err().to_string();
        assert!(err.contains("unknown name `G`"), "{err}");
    }

    #[test]
    fn rejects_unsupported() {
        for (src, msg) in [
            ("sine(x)", "unknown function `sine`"),
            ("atan2(x)", "`atan2` takes 2 arguments, found 1"),
            ("sin(x, m)", "`sin` takes 1 argument, found 2"),
            ("x ^ 2", "`^` is not a power"),
            ("x % 2", "unsupported operator"),
            ("!x", "unary operator"),
            ("x.sin()", "method calls"),
            ("1.0f32", "suffixes"),
            ("\"a\"", "expected a number"),
            ("[1, 2]", "unsupported expression"),
            ("a::b", "plain name"),
        ] {
            let err = conv(src, Allowed::Loads).unwrap_err().to_string();
            assert!(err.contains(msg), "{src}: {err}");
        }
    }

    #[test]
    fn constants_evaluate() {
        let e: Expr = syn::parse_str("2 * pi / 4 + sqrt(9) - 1e-1").unwrap();
        let v = constant(&e, &Scope::EMPTY, "x").unwrap();
        assert!((v - (std::f64::consts::PI / 2.0 + 3.0 - 0.1)).abs() < 1e-15);
        let e: Expr = syn::parse_str("1 / 0").unwrap();
        assert!(constant(&e, &Scope::EMPTY, "x").is_err());
    }
}
