//! Muscles: `NAME: hill { length: EXPR | path: [POINTS], f_max: EXPR, .. }`.
//!
//! A muscle's length is an expression of parameters, inputs, coordinates and time, or
//! the length of its path: straight lines through named points of the segments, origin
//! first, via points between, insertion last (its moment arms `-dL/dq` are derived from
//! either); its excitation one of parameters, inputs and time; every other field uses
//! parameters only.

use super::{err, strip, Diag, Unique};
use crate::expr::{self, single_ident, Allowed, Ctx, Scope};
use crate::ir;
use crate::names::{list, suggestion};
use crate::parse::Joint as Entry;
use syn::{Error, Expr, Result};

/// Fields of a `hill` muscle: (name, required, default, what it is).
const FIELDS: &[(&str, bool, Option<f64>, &str)] = &[
    ("length", false, None, "muscle-tendon length (or `path`)"),
    (
        "path",
        false,
        None,
        "the path's points, origin to insertion: [SEGMENT.POINT, ..] (or `length`)",
    ),
    ("f_max", true, None, "maximal isometric force"),
    ("l_ce_opt", true, None, "optimal contractile-element length"),
    ("width", true, None, "force-length width (relative)"),
    ("l_slack", true, None, "series elastic slack length"),
    ("see_strain", true, None, "series elastic strain at f_max"),
    ("a_rel", false, Some(0.25), "Hill's a / f_max"),
    ("b_rel", false, Some(2.5), "Hill's b / l_ce_opt"),
    ("pee_slack", false, None, "parallel elastic slack length"),
    (
        "pee_strain",
        false,
        None,
        "parallel elastic strain at f_max",
    ),
    (
        "eccentric",
        false,
        None,
        "abort | hyperbola | hyperbola(FORCE_RATIO, SLOPE_RATIO)",
    ),
    (
        "activation",
        false,
        None,
        "fixed | linear(T) | he(T_ACT, T_DEACT)",
    ),
    ("excitation", false, Some(1.0), "neural excitation"),
    ("min_activation", false, Some(0.001), "activation floor"),
];

fn field_names() -> Vec<&'static str> {
    FIELDS.iter().map(|f| f.0).collect()
}

pub(super) fn muscles(d: &mut Diag, entries: &[Entry], scope: &Scope) -> Vec<ir::Muscle> {
    let mut out = Vec::new();
    let mut unique = Unique::default();
    let single = entries.len() == 1;
    for m in entries {
        let name = m.name.to_string();
        if !unique.first(&name) {
            d.push(err(
                m.name.span(),
                format!("duplicate muscle `{name}`; it is already declared"),
            ));
            continue;
        }
        if m.kind != "hill" {
            d.push(err(
                m.kind.span(),
                format!(
                    "unknown muscle kind `{}`; the muscle kind is: hill{}",
                    m.kind,
                    suggestion(&m.kind.to_string(), ["hill"])
                ),
            ));
            continue;
        }
        if let Some(muscle) = d.ok(hill(m, scope, if single { "" } else { &name })) {
            out.push(muscle);
        }
    }
    out
}

fn hill(m: &Entry, scope: &Scope, prefix_name: &str) -> Result<ir::Muscle> {
    let name = m.name.to_string();
    let mut given: std::collections::HashMap<&'static str, &Expr> = Default::default();
    let mut fu = Unique::default();
    for f in &m.fields {
        let k = f.key.to_string();
        let Some(spec) = FIELDS.iter().find(|s| s.0 == k) else {
            return Err(err(
                f.key.span(),
                format!(
                    "unknown field `{k}` for a hill muscle; hill muscles take: {}{}",
                    list(&field_names()),
                    suggestion(&k, field_names())
                ),
            ));
        };
        if !fu.first(&k) {
            return Err(err(f.key.span(), format!("duplicate field `{k}`")));
        }
        given.insert(spec.0, &f.value);
    }
    for (f, required, _, what) in FIELDS {
        if *required && !given.contains_key(f) {
            return Err(err(
                m.name.span(),
                format!("muscle `{name}` has no `{f}` ({what}); write `{f}: EXPR,`"),
            ));
        }
    }
    let params = |f: &'static str| -> Result<ir::Expr> {
        match given.get(f) {
            Some(e) => expr::convert(
                e,
                scope,
                Ctx {
                    allowed: Allowed::Params,
                    place: "a muscle's property",
                },
            ),
            None => Ok(ir::Expr::Num(
                FIELDS
                    .iter()
                    .find(|s| s.0 == f)
                    .and_then(|s| s.2)
                    .unwrap_or(0.0),
            )),
        }
    };
    let length = match (given.get("length"), given.get("path")) {
        (Some(e), None) => expr::convert(
            e,
            scope,
            Ctx {
                allowed: Allowed::MuscleLength,
                place: "a muscle's length",
            },
        )?,
        (None, Some(e)) => path_length(e, scope)?,
        (Some(_), Some(e)) => {
            return Err(Error::new_spanned(
                e,
                format!("muscle `{name}` has both a `length` and a `path`; give one of them"),
            ))
        }
        (None, None) => {
            return Err(err(
                m.name.span(),
                format!(
                    "muscle `{name}` has no `length` or `path`; write `path: [SEGMENT.POINT, SEGMENT.POINT, ..],` (origin to insertion) or `length: EXPR,`"
                ),
            ))
        }
    };
    let excitation = match given.get("excitation") {
        Some(e) => expr::convert(
            e,
            scope,
            Ctx {
                allowed: Allowed::Excitation,
                place: "a muscle's excitation",
            },
        )?,
        None => ir::Expr::Num(1.0),
    };
    let pee = match (given.get("pee_slack"), given.get("pee_strain")) {
        (None, None) => None,
        (Some(_), Some(_)) => Some([params("pee_slack")?, params("pee_strain")?]),
        (Some(e), None) | (None, Some(e)) => {
            return Err(Error::new_spanned(
                e,
                "a parallel elastic element needs both `pee_slack` and `pee_strain`",
            ))
        }
    };
    let eccentric = match given.get("eccentric") {
        None => ir::Eccentric::Abort,
        Some(e) => eccentric(e, scope)?,
    };
    let activation = match given.get("activation") {
        None => ir::Activation::Fixed,
        Some(e) => activation(e, scope)?,
    };
    Ok(ir::Muscle {
        name: name.clone(),
        length,
        excitation,
        f_max: params("f_max")?,
        l_ce_opt: params("l_ce_opt")?,
        width: params("width")?,
        a_rel: params("a_rel")?,
        b_rel: params("b_rel")?,
        l_slack: params("l_slack")?,
        see_strain: params("see_strain")?,
        pee,
        eccentric,
        activation,
        min_activation: params("min_activation")?,
        prefix: if prefix_name.is_empty() {
            String::new()
        } else {
            format!("{prefix_name}_")
        },
    })
}

/// The length of a path `[A, B, ..]` of named points: the sum of the straight pieces'
/// lengths between consecutive points.
fn path_length(e: &Expr, scope: &Scope) -> Result<ir::Expr> {
    let usage = "write `path: [SEGMENT.POINT, SEGMENT.POINT, ..]`, origin first, insertion last";
    let Expr::Array(a) = strip(e) else {
        return Err(Error::new_spanned(
            e,
            format!("a muscle's path is a list of points; {usage}"),
        ));
    };
    if a.elems.len() < 2 {
        return Err(Error::new_spanned(
            e,
            format!(
                "a muscle's path needs at least two points (origin and insertion), found {}; {usage}",
                a.elems.len()
            ),
        ));
    }
    let points = a
        .elems
        .iter()
        .map(|p| expr::point_ref(p, scope, usage))
        .collect::<Result<Vec<_>>>()?;
    for (k, w) in points.windows(2).enumerate() {
        if w[0] == w[1] {
            return Err(Error::new_spanned(
                &a.elems[k + 1],
                "a path's consecutive points must differ (a piece of zero length has no direction)",
            ));
        }
    }
    Ok(points
        .windows(2)
        .map(|w| expr::point_distance(w[0], w[1], scope.dim, false))
        .reduce(|x, y| ir::Expr::Add(Box::new(x), Box::new(y)))
        .expect("at least one piece"))
}

/// `KIND` or `KIND(ARGS..)`: the kind's name and its argument expressions.
fn kind_call(e: &Expr) -> Option<(String, Vec<&Expr>)> {
    if let Some(id) = single_ident(e) {
        return Some((id.to_string(), Vec::new()));
    }
    match strip(e) {
        Expr::Call(c) => single_ident(&c.func).map(|id| (id.to_string(), c.args.iter().collect())),
        _ => None,
    }
}

fn param_args(args: &[&Expr], scope: &Scope) -> Result<Vec<ir::Expr>> {
    args.iter()
        .map(|a| {
            expr::convert(
                a,
                scope,
                Ctx {
                    allowed: Allowed::Params,
                    place: "a muscle's property",
                },
            )
        })
        .collect()
}

fn eccentric(e: &Expr, scope: &Scope) -> Result<ir::Eccentric> {
    let forms = "`abort` (stop, as the listings do), `hyperbola` (towards 1.5 F0, \
                 twice the concentric slope) or `hyperbola(FORCE_RATIO, SLOPE_RATIO)`";
    match kind_call(e) {
        Some((k, a)) if k == "abort" && a.is_empty() => Ok(ir::Eccentric::Abort),
        Some((k, a)) if k == "hyperbola" && a.is_empty() => Ok(ir::Eccentric::Hyperbola {
            force_ratio: ir::Expr::Num(1.5),
            slope_ratio: ir::Expr::Num(2.0),
        }),
        Some((k, a)) if k == "hyperbola" && a.len() == 2 => {
            let mut v = param_args(&a, scope)?;
            let slope_ratio = v.pop().expect("two arguments");
            let force_ratio = v.pop().expect("two arguments");
            Ok(ir::Eccentric::Hyperbola {
                force_ratio,
                slope_ratio,
            })
        }
        _ => Err(Error::new_spanned(
            e,
            format!("expected an eccentric branch: {forms}"),
        )),
    }
}

fn activation(e: &Expr, scope: &Scope) -> Result<ir::Activation> {
    let forms = "`fixed` (activation = excitation), `linear(T)` (eq. 21) or \
                 `he(T_ACT, T_DEACT)` (eq. 22)";
    match kind_call(e) {
        Some((k, a)) if k == "fixed" && a.is_empty() => Ok(ir::Activation::Fixed),
        Some((k, a)) if k == "linear" && a.len() == 1 => {
            let mut v = param_args(&a, scope)?;
            Ok(ir::Activation::Linear {
                t: v.pop().expect("one argument"),
            })
        }
        Some((k, a)) if k == "he" && a.len() == 2 => {
            let mut v = param_args(&a, scope)?;
            let t_deact = v.pop().expect("two arguments");
            let t_act = v.pop().expect("two arguments");
            Ok(ir::Activation::He { t_act, t_deact })
        }
        _ => Err(Error::new_spanned(
            e,
            format!("expected activation dynamics: {forms}"),
        )),
    }
}
