//! Muscles: `NAME: hill { length: EXPR | path: [POINTS], f_max: EXPR, .. }` (the
//! chapter's Hill muscle) or `NAME: thelen { path: [POINTS], max_isometric_force: EXPR,
//! .. }` (OpenSim's Thelen2003Muscle, with its property names).
//!
//! A muscle's length is an expression of parameters, inputs, coordinates and time, or
//! the length of its path: straight lines through named points of the segments, origin
//! first, via points between, insertion last (its moment arms `-dL/dq` are derived from
//! either); its excitation one of parameters, inputs and time; every other field uses
//! parameters only.  A `defaults: KIND { .. }` entry gives the muscles of that kind
//! the fields they do not give themselves (all but the length, path and wraps).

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
    (
        "wrap",
        false,
        None,
        "surfaces the path wraps over, as OpenSim's PathWrap: [SEGMENT.SURFACE, ..] over the whole path, SEGMENT.SURFACE(FROM_POINT, TO_POINT) over part of it",
    ),
    (
        "valid",
        false,
        None,
        "the coordinates' ranges the length holds over (a regression's): [range(COORDINATE, FROM, TO), ..]; a run that leaves one stops with an error",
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

/// The fields every muscle kind takes (its geometry and its drive).
const COMMON: &[(&str, bool, Option<f64>, &str)] = &[
    ("length", false, None, "muscle-tendon length (or `path`)"),
    (
        "path",
        false,
        None,
        "the path's points, origin to insertion: [SEGMENT.POINT, ..] (or `length`)",
    ),
    (
        "wrap",
        false,
        None,
        "surfaces the path wraps over, as OpenSim's PathWrap: [SEGMENT.SURFACE, ..] over the whole path, SEGMENT.SURFACE(FROM_POINT, TO_POINT) over part of it",
    ),
    (
        "valid",
        false,
        None,
        "the coordinates' ranges the length holds over (a regression's): [range(COORDINATE, FROM, TO), ..]; a run that leaves one stops with an error",
    ),
    ("excitation", false, Some(1.0), "neural excitation"),
];

/// The muscle kinds: `hill`, then the tabled models' keywords.
fn kinds() -> Vec<&'static str> {
    std::iter::once("hill")
        .chain(ir::TabledMuscle::ALL.iter().map(|k| k.keyword()))
        .collect()
}

/// The tabled model of a keyword.
fn tabled(kind: &str) -> Option<ir::TabledMuscle> {
    ir::TabledMuscle::ALL
        .into_iter()
        .find(|k| k.keyword() == kind)
}

/// A kind's fields: (name, required, default, what it is).
fn kind_fields(kind: &str) -> Vec<(&'static str, bool, Option<f64>, &'static str)> {
    match tabled(kind) {
        None => FIELDS.to_vec(),
        Some(t) => COMMON
            .iter()
            .copied()
            .chain(
                t.properties()
                    .iter()
                    .map(|&(n, default, what)| (n, default.is_none(), default, what)),
            )
            .collect(),
    }
}

/// The entry name that holds a kind's shared field values instead of a muscle:
/// `defaults: thelen { activation_time_constant: 0.015, .. }`.
const DEFAULTS: &str = "defaults";

/// Fields that belong to one muscle and are not shared by `defaults`.
const OWN: &[&str] = &["length", "path", "wrap"];

pub(super) fn muscles(d: &mut Diag, entries: &[Entry], scope: &Scope) -> Vec<ir::Muscle> {
    let (shared, entries): (Vec<&Entry>, Vec<&Entry>) =
        entries.iter().partition(|e| e.name == DEFAULTS);
    let defaults = shared_defaults(d, &shared, &entries);
    let mut out = Vec::new();
    let mut unique = Unique::default();
    let single = entries.len() == 1;
    // a default's error is the same for every muscle that takes it: reported once
    let mut reported: Vec<String> = Vec::new();
    for m in entries {
        let name = m.name.to_string();
        if !unique.first(&name) {
            d.push(err(
                m.name.span(),
                format!("duplicate muscle `{name}`; it is already declared"),
            ));
            continue;
        }
        let kind = m.kind.to_string();
        if !kinds().contains(&kind.as_str()) {
            d.push(err(
                m.kind.span(),
                format!(
                    "unknown muscle kind `{kind}`; the muscle kinds are: {}{}",
                    list(&kinds()),
                    suggestion(&kind, kinds())
                ),
            ));
            continue;
        }
        let shared = defaults.get(kind.as_str()).map_or(&[][..], |f| &f[..]);
        match muscle(m, &kind, shared, scope, if single { "" } else { &name }) {
            Ok(muscle) => out.push(muscle),
            Err(e) => {
                let text = e.to_string();
                if !reported.contains(&text) {
                    reported.push(text);
                    d.push(e);
                }
            }
        }
    }
    out
}

/// The `defaults: KIND { .. }` entries by kind, checked: a known kind, at most one
/// per kind, a muscle of that kind to take it, and only fields the kind takes that
/// are not a muscle's own (its length, path and wraps).
fn shared_defaults<'a>(
    d: &mut Diag,
    shared: &[&'a Entry],
    muscles: &[&Entry],
) -> std::collections::HashMap<String, Vec<&'a crate::parse::Field>> {
    let mut out = std::collections::HashMap::new();
    for e in shared {
        let kind = e.kind.to_string();
        if !kinds().contains(&kind.as_str()) {
            d.push(err(
                e.kind.span(),
                format!(
                    "unknown muscle kind `{kind}` for `{DEFAULTS}`; the muscle kinds are: {}{}",
                    list(&kinds()),
                    suggestion(&kind, kinds())
                ),
            ));
            continue;
        }
        if out.contains_key(&kind) {
            d.push(err(
                e.kind.span(),
                format!(
                    "a second `{DEFAULTS}` for {kind} muscles; give each field once, in one block"
                ),
            ));
            continue;
        }
        if !muscles.iter().any(|m| m.kind == kind.as_str()) {
            d.push(err(
                e.kind.span(),
                format!("`{DEFAULTS}` for {kind} muscles, but the model has no {kind} muscle"),
            ));
            continue;
        }
        let fields = kind_fields(&kind);
        let names: Vec<&str> = fields
            .iter()
            .map(|f| f.0)
            .filter(|f| !OWN.contains(f))
            .collect();
        let mut fu = Unique::default();
        let mut ok = Vec::new();
        for f in &e.fields {
            let k = f.key.to_string();
            if OWN.contains(&k.as_str()) {
                d.push(err(
                    f.key.span(),
                    format!("`{k}` is each muscle's own; `{DEFAULTS}` shares the other fields"),
                ));
            } else if !names.contains(&k.as_str()) {
                d.push(err(
                    f.key.span(),
                    format!(
                        "unknown field `{k}` for {kind} muscles' `{DEFAULTS}`; they take: {}{}",
                        list(&names),
                        suggestion(&k, names.iter().copied())
                    ),
                ));
            } else if !fu.first(&k) {
                d.push(err(f.key.span(), format!("duplicate field `{k}`")));
            } else {
                ok.push(f);
            }
        }
        out.insert(kind, ok);
    }
    out
}

/// One muscle from its own fields and, for those it does not give, its kind's shared
/// `defaults` (whose errors point at the default).
fn muscle(
    m: &Entry,
    kind: &str,
    shared: &[&crate::parse::Field],
    scope: &Scope,
    prefix_name: &str,
) -> Result<ir::Muscle> {
    let name = m.name.to_string();
    let fields = kind_fields(kind);
    let field_names: Vec<&str> = fields.iter().map(|f| f.0).collect();
    let mut given: std::collections::HashMap<&'static str, &Expr> = Default::default();
    let mut fu = Unique::default();
    for f in &m.fields {
        let k = f.key.to_string();
        let Some(spec) = fields.iter().find(|s| s.0 == k) else {
            return Err(err(
                f.key.span(),
                format!(
                    "unknown field `{k}` for a {kind} muscle; {kind} muscles take: {}{}",
                    list(&field_names),
                    suggestion(&k, field_names.iter().copied())
                ),
            ));
        };
        if !fu.first(&k) {
            return Err(err(f.key.span(), format!("duplicate field `{k}`")));
        }
        given.insert(spec.0, &f.value);
    }
    for f in shared {
        if let Some(spec) = fields.iter().find(|s| f.key == s.0) {
            given.entry(spec.0).or_insert(&f.value);
        }
    }
    for (f, required, _, what) in &fields {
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
                fields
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
        (None, Some(e)) => path_length(e, given.get("wrap").copied(), scope)?,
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
    if let (Some(w), None) = (given.get("wrap"), given.get("path")) {
        return Err(Error::new_spanned(
            w,
            format!("muscle `{name}` wraps over surfaces but has no `path`; `wrap` applies to a path's points"),
        ));
    }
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
    let valid = match given.get("valid") {
        None => Vec::new(),
        Some(e) => valid_ranges(e, scope)?,
    };
    let prefix = if prefix_name.is_empty() {
        String::new()
    } else {
        format!("{prefix_name}_")
    };
    if let Some(t) = tabled(kind) {
        let values = t
            .properties()
            .iter()
            .map(|p| params(p.0))
            .collect::<Result<Vec<_>>>()?;
        return Ok(ir::Muscle {
            name,
            length,
            excitation,
            model: ir::MuscleModel::Tabled(t, values),
            prefix,
            valid,
        });
    }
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
        name,
        length,
        excitation,
        model: ir::MuscleModel::Hill(ir::HillMuscle {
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
        }),
        prefix,
        valid,
    })
}

/// `valid: [range(COORDINATE, FROM, TO), ..]`: the ranges of the coordinates a length
/// (a regression's) was fitted over, constants with `FROM < TO`, each coordinate once.
fn valid_ranges(e: &Expr, scope: &Scope) -> Result<Vec<ir::ValidRange>> {
    let usage = "write `valid: [range(COORDINATE, FROM, TO), ..]` (constants, FROM < TO): the ranges the length holds over";
    let Expr::Array(a) = strip(e) else {
        return Err(Error::new_spanned(e, format!("expected a list; {usage}")));
    };
    let mut out: Vec<ir::ValidRange> = Vec::new();
    for item in &a.elems {
        let call = match strip(item) {
            Expr::Call(c) if single_ident(&c.func).is_some_and(|f| f == "range") => c,
            _ => {
                return Err(Error::new_spanned(
                    item,
                    format!("expected `range(..)`; {usage}"),
                ))
            }
        };
        if call.args.len() != 3 {
            return Err(Error::new_spanned(
                call,
                format!("`range` takes three arguments; {usage}"),
            ));
        }
        let coordinate = coordinate(&call.args[0], scope, usage)?;
        if out.iter().any(|r| r.coordinate == coordinate) {
            return Err(Error::new_spanned(
                &call.args[0],
                format!("`{}` has a valid range already", scope.coords[coordinate]),
            ));
        }
        let from = expr::constant(&call.args[1], scope, "a valid range's bound")?;
        let to = expr::constant(&call.args[2], scope, "a valid range's bound")?;
        if from >= to {
            return Err(Error::new_spanned(
                call,
                format!("an empty valid range: from {from} to {to}; {usage}"),
            ));
        }
        out.push(ir::ValidRange {
            coordinate,
            from,
            to,
        });
    }
    if out.is_empty() {
        return Err(Error::new_spanned(e, format!("no ranges; {usage}")));
    }
    Ok(out)
}

/// The index of the coordinate `e` names (`usage` says what was expected).
fn coordinate(e: &Expr, scope: &Scope, usage: &str) -> Result<usize> {
    let Some(id) = single_ident(e) else {
        return Err(Error::new_spanned(
            e,
            format!("expected a coordinate; {usage}"),
        ));
    };
    scope
        .coords
        .iter()
        .position(|q| *q == id.to_string())
        .ok_or_else(|| {
            Error::new_spanned(
                e,
                format!(
                    "unknown coordinate `{id}`; coordinates are: {}{}",
                    list(scope.coords),
                    suggestion(&id.to_string(), scope.coords.iter().map(String::as_str))
                ),
            )
        })
}

/// A path point: a named point, and for a conditional one the coordinate and range
/// over which it is active; or a wrapping surface the piece between its neighbours
/// wraps over.
struct PathPoint {
    at: (usize, Option<usize>),
    when: Option<(ir::Expr, ir::Expr, ir::Expr)>,
    /// a surface (segment, index) instead of a point
    surface: Option<(usize, usize)>,
}

/// Most conditional points between two fixed ones (the length sums over every subset
/// of them that can be active).
const MAX_CONDITIONAL_RUN: usize = 3;

/// `SEGMENT.SURFACE`: a wrapping surface of the segment, if `e` names one.
fn surface_ref(e: &Expr, scope: &Scope) -> Option<(usize, usize)> {
    let Expr::Field(f) = strip(e) else {
        return None;
    };
    let (Some(seg), syn::Member::Named(name)) = (single_ident(&f.base), &f.member) else {
        return None;
    };
    let s = scope.segments.iter().position(|(n, _)| seg == n)?;
    let k = scope.surfaces.get(s)?.iter().position(|n| name == n)?;
    Some((s, k))
}

fn path_point(e: &Expr, scope: &Scope, usage: &str) -> Result<PathPoint> {
    if let Some(surface) = surface_ref(e, scope) {
        return Ok(PathPoint {
            at: (surface.0, None),
            when: None,
            surface: Some(surface),
        });
    }
    let Expr::Call(c) = strip(e) else {
        return Ok(PathPoint {
            at: expr::point_ref(e, scope, usage)?,
            when: None,
            surface: None,
        });
    };
    let cusage = "write `conditional(SEGMENT.POINT, COORDINATE, FROM, TO)`: the point is on the path while FROM <= COORDINATE <= TO";
    if single_ident(&c.func).map(|f| f.to_string()).as_deref() != Some("conditional") {
        return Err(Error::new_spanned(
            &c.func,
            format!("a path point is `SEGMENT.POINT` or a conditional one; {cusage}"),
        ));
    }
    if c.args.len() != 4 {
        return Err(Error::new_spanned(
            c,
            format!("`conditional` takes four arguments; {cusage}"),
        ));
    }
    let at = expr::point_ref(&c.args[0], scope, cusage)?;
    let coord = ir::Expr::Coord(coordinate(&c.args[1], scope, cusage)?);
    // constant bounds must make a range (as `valid` ranges must); bounds of parameters
    // are the parameters' business
    let place = "a conditional path point's range";
    if let (Ok(from), Ok(to)) = (
        expr::constant(&c.args[2], scope, place),
        expr::constant(&c.args[3], scope, place),
    ) {
        if from >= to {
            return Err(Error::new_spanned(
                c,
                format!("an empty range: from {from} to {to}, so the point is never on the path; {cusage}"),
            ));
        }
    }
    let bound = |e: &Expr| {
        expr::convert(
            e,
            scope,
            Ctx {
                allowed: Allowed::Params,
                place: "a conditional path point's range",
            },
        )
    };
    Ok(PathPoint {
        at,
        when: Some((coord, bound(&c.args[2])?, bound(&c.args[3])?)),
        surface: None,
    })
}

/// The length of a path `[A, B, ..]` of named points: the sum of the straight pieces'
/// lengths between consecutive points.  A conditional point is on the path while its
/// coordinate is in its range (`step` switches, whose derivative is zero): between two
/// fixed points the length is the sum over which conditional points are on, each term
/// weighted by its on/off indicators.  A surface between two fixed points makes their
/// piece wrap over it ([`ir::Expr::Wrap`]).
pub(super) fn path_length(e: &Expr, wrap: Option<&Expr>, scope: &Scope) -> Result<ir::Expr> {
    let usage = "write `path: [SEGMENT.POINT, SEGMENT.POINT, ..]`, origin first, insertion last \
                 (a segment's surface between two points: the piece wraps over it)";
    let Expr::Array(a) = strip(e) else {
        return Err(Error::new_spanned(
            e,
            format!("a muscle's path is a list of points; {usage}"),
        ));
    };
    let points = a
        .elems
        .iter()
        .map(|p| path_point(p, scope, usage))
        .collect::<Result<Vec<_>>>()?;
    if points.is_empty() {
        return Err(Error::new_spanned(
            e,
            format!("a muscle's path needs at least two points (origin and insertion); {usage}"),
        ));
    }
    for (k, p) in [
        (0, &points[0]),
        (points.len() - 1, &points[points.len() - 1]),
    ] {
        if p.surface.is_some() {
            return Err(Error::new_spanned(
                &a.elems[k],
                "a path's origin and insertion are points; a surface goes between two points (the piece between them wraps over it)",
            ));
        }
        if p.when.is_some() {
            return Err(Error::new_spanned(
                &a.elems[k],
                "a path's origin and insertion are fixed points; only via points can be conditional",
            ));
        }
    }
    let n_points = points.iter().filter(|p| p.surface.is_none()).count();
    if n_points < 2 {
        return Err(Error::new_spanned(
            e,
            format!(
                "a muscle's path needs at least two points (origin and insertion), found {n_points}; {usage}"
            ),
        ));
    }
    for (k, p) in points.iter().enumerate() {
        if p.surface.is_none() {
            continue;
        }
        for n in [k - 1, k + 1] {
            if points[n].surface.is_some() || points[n].when.is_some() {
                return Err(Error::new_spanned(
                    &a.elems[n],
                    "a surface's neighbours on the path must be fixed points (one surface per piece, between two points that are always on the path)",
                ));
            }
        }
    }
    for (k, w) in points.windows(2).enumerate() {
        if w[0].surface.is_none() && w[1].surface.is_none() && w[0].at == w[1].at {
            return Err(Error::new_spanned(
                &a.elems[k + 1],
                "a path's consecutive points must differ (a piece of zero length has no direction)",
            ));
        }
    }
    let add = |x: ir::Expr, y: ir::Expr| ir::Expr::Add(Box::new(x), Box::new(y));
    let mul = |x: ir::Expr, y: ir::Expr| ir::Expr::Mul(Box::new(x), Box::new(y));
    let step = |x: ir::Expr| ir::Expr::Call(ir::Func::Step, vec![x]);
    let sub = |x: ir::Expr, y: ir::Expr| ir::Expr::Sub(Box::new(x), Box::new(y));
    let through = |pts: &[(usize, Option<usize>)]| {
        pts.windows(2)
            .map(|w| expr::point_distance(w[0], w[1], scope.dim, false))
            .reduce(add)
            .expect("at least one piece")
    };
    // the fixed points, and the conditional ones (or a surface) between each pair
    let fixed: Vec<usize> = (0..points.len())
        .filter(|&k| points[k].when.is_none() && points[k].surface.is_none())
        .collect();
    let ranges = match wrap {
        None => Vec::new(),
        Some(w) => wrap_ranges(w, &a.elems, &points, scope)?,
    };
    // each range its own stretch, unless two share a piece: then one stretch over all
    // of them (OpenSim's passes take every surface of the path in turn)
    let shared = ranges.iter().enumerate().any(|(i, r)| {
        ranges[..i]
            .iter()
            .any(|o| r.first < o.last && o.first < r.last)
    });
    let stretches: Vec<(usize, usize, Vec<&WrapRange>)> = if shared {
        let first = ranges.iter().map(|r| r.first).min().expect("two ranges");
        let last = ranges.iter().map(|r| r.last).max().expect("two ranges");
        if let Some(k) =
            (first..=last).find(|&k| points[k].surface.is_some() || points[k].when.is_some())
        {
            return Err(Error::new_spanned(
                &a.elems[k],
                "a path wrapped over several surfaces that share pieces has fixed points only from the first surface's range to the last's (no conditional points, no surface between points)",
            ));
        }
        vec![(first, last, ranges.iter().collect())]
    } else {
        ranges.iter().map(|r| (r.first, r.last, vec![r])).collect()
    };
    let mut total: Option<ir::Expr> = None;
    for w in fixed.windows(2) {
        let (from, to) = (w[0], w[1]);
        if let Some((first, last, over)) = stretches.iter().find(|r| r.0 <= from && to <= r.1) {
            if from == *first {
                let stretch = ir::Expr::Wrap {
                    points: (*first..=*last).map(|k| points[k].at).collect(),
                    wraps: over
                        .iter()
                        .map(|r| ir::PathWrap {
                            surface: r.surface,
                            first: r.first - first,
                            last: r.last - first,
                        })
                        .collect(),
                };
                total = Some(match total {
                    None => stretch,
                    Some(t) => add(t, stretch),
                });
            }
            continue;
        }
        let run: Vec<usize> = (from + 1..to).collect();
        if run.len() > MAX_CONDITIONAL_RUN {
            return Err(Error::new_spanned(
                &a.elems[run[MAX_CONDITIONAL_RUN]],
                format!("at most {MAX_CONDITIONAL_RUN} conditional points in a row between two fixed ones"),
            ));
        }
        let stretch = if run.is_empty() {
            through(&[points[from].at, points[to].at])
        } else if let Some(surface) = points[run[0]].surface {
            if points[from].at == points[to].at {
                return Err(Error::new_spanned(
                    &a.elems[to],
                    "a surface's neighbours on the path must differ (a piece of zero length has no direction)",
                ));
            }
            ir::Expr::Wrap {
                points: vec![points[from].at, points[to].at],
                wraps: vec![ir::PathWrap {
                    surface,
                    first: 0,
                    last: 1,
                }],
            }
        } else {
            // on(c) = step(q - lo) step(hi - q)
            let on: Vec<ir::Expr> = run
                .iter()
                .map(|&k| {
                    let (q, lo, hi) = points[k].when.clone().expect("conditional");
                    mul(step(sub(q.clone(), lo)), step(sub(hi, q)))
                })
                .collect();
            (0..1usize << run.len())
                .map(|mask| {
                    let mut pts = vec![points[from].at];
                    let mut weight: Option<ir::Expr> = None;
                    for (b, &k) in run.iter().enumerate() {
                        let w = if mask & (1 << b) != 0 {
                            pts.push(points[k].at);
                            on[b].clone()
                        } else {
                            sub(ir::Expr::Num(1.0), on[b].clone())
                        };
                        weight = Some(match weight {
                            None => w,
                            Some(x) => mul(x, w),
                        });
                    }
                    pts.push(points[to].at);
                    pts.dedup();
                    let len = if pts.len() < 2 {
                        ir::Expr::Num(0.0)
                    } else {
                        through(&pts)
                    };
                    mul(weight.expect("a conditional point"), len)
                })
                .reduce(add)
                .expect("two subsets at least")
        };
        total = Some(match total {
            None => stretch,
            Some(t) => add(t, stretch),
        });
    }
    Ok(total.expect("origin and insertion"))
}

/// A surface the path wraps over (a `wrap` entry): from path point `first` to `last`.
struct WrapRange {
    surface: (usize, usize),
    first: usize,
    last: usize,
}

/// The `wrap` field: `[SEGMENT.SURFACE, SEGMENT.SURFACE(FROM, TO), ..]`, each over the
/// whole path or from point `FROM` to point `TO` of it (OpenSim's `PathWrap` and its
/// `range`).  Its points must be fixed (conditional points would make the pieces
/// themselves switch).  Ranges that share a piece are wrapped together, by OpenSim's
/// passes over the surfaces in turn.
fn wrap_ranges(
    w: &Expr,
    elems: &syn::punctuated::Punctuated<Expr, syn::token::Comma>,
    points: &[PathPoint],
    scope: &Scope,
) -> Result<Vec<WrapRange>> {
    let usage = "write `wrap: [SEGMENT.SURFACE, ..]` (over the whole path) or `wrap: [SEGMENT.SURFACE(FROM_POINT, TO_POINT)]` (over the path from one of its points to a later one)";
    let Expr::Array(entries) = strip(w) else {
        return Err(Error::new_spanned(
            w,
            format!("`wrap` is a list of surfaces; {usage}"),
        ));
    };
    let position = |e: &Expr, after: Option<usize>| -> Result<usize> {
        let at = expr::point_ref(e, scope, usage)?;
        points
            .iter()
            .enumerate()
            .position(|(k, p)| {
                p.surface.is_none() && p.when.is_none() && p.at == at && after.map_or(true, |a| k > a)
            })
            .ok_or_else(|| {
                Error::new_spanned(
                    e,
                    match after {
                        None => "this point is not a fixed point of the muscle's path; a wrap's range runs between two of them",
                        Some(_) => "this point is not a fixed point of the muscle's path after the range's first point; a wrap's range runs from one path point to a later one",
                    },
                )
            })
    };
    // `SEGMENT.SURFACE`, named by the segment and the surface (spans for errors)
    let named = |seg: &Expr, name: &syn::Ident, whole: &Expr| -> Result<(usize, usize)> {
        let segment =
            single_ident(seg).and_then(|id| scope.segments.iter().position(|(n, _)| id == n));
        let Some(s) = segment else {
            return Err(Error::new_spanned(
                seg,
                format!(
                    "not a segment; segments are: {}; {usage}",
                    list(
                        &scope
                            .segments
                            .iter()
                            .map(|(n, _)| n.as_str())
                            .collect::<Vec<_>>()
                    )
                ),
            ));
        };
        let surfaces = &scope.surfaces[s];
        match surfaces.iter().position(|n| name == n) {
            Some(k) => Ok((s, k)),
            None => Err(Error::new_spanned(
                whole,
                format!(
                    "segment `{}` has no surface `{name}`; its surfaces are: {}{}",
                    scope.segments[s].0,
                    if surfaces.is_empty() {
                        "none".to_string()
                    } else {
                        list(&surfaces.iter().map(String::as_str).collect::<Vec<_>>())
                    },
                    suggestion(&name.to_string(), surfaces.iter().map(String::as_str))
                ),
            )),
        }
    };
    let mut out: Vec<WrapRange> = Vec::new();
    for entry in &entries.elems {
        let (surface, first, last) = match strip(entry) {
            Expr::MethodCall(c) => {
                let surface = named(&c.receiver, &c.method, entry)?;
                if c.args.len() != 2 {
                    return Err(Error::new_spanned(
                        entry,
                        format!("a wrap's range is two path points; {usage}"),
                    ));
                }
                let first = position(&c.args[0], None)?;
                (surface, first, position(&c.args[1], Some(first))?)
            }
            Expr::Field(f) => match &f.member {
                syn::Member::Named(name) => (named(&f.base, name, entry)?, 0, points.len() - 1),
                syn::Member::Unnamed(_) => {
                    return Err(Error::new_spanned(
                        entry,
                        format!("not a wrapping surface of a segment; {usage}"),
                    ))
                }
            },
            _ => {
                return Err(Error::new_spanned(
                    entry,
                    format!("not a wrapping surface of a segment; {usage}"),
                ))
            }
        };
        for k in first..=last {
            if points[k].surface.is_some() || points[k].when.is_some() {
                return Err(Error::new_spanned(
                    &elems[k],
                    "a path that wraps over a `wrap` surface has fixed points only there (no conditional points, no surface between points) over the wrap's range",
                ));
            }
        }
        if out.iter().any(|r| r.surface == surface) {
            return Err(Error::new_spanned(
                entry,
                "this surface is already in the path's `wrap` list; a path wraps over each surface once",
            ));
        }
        out.push(WrapRange {
            surface,
            first,
            last,
        });
    }
    Ok(out)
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
