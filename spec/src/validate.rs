//! Checks of a parsed declaration and its conversion to the IR: names resolved
//! to indices, fields checked per joint kind, the joint tree verified.
//!
//! Errors are collected (combined into one `syn::Error`), and checks that would
//! only repeat an earlier error (a segment "without a joint" because the joint
//! naming it had a typo) are skipped.

mod contact;
mod custom_joint;
mod frames;
mod inertia;
mod joint_limit;
mod loads;
mod muscles;
mod settings;
mod surfaces;
mod tree;

use std::collections::HashMap;

use crate::expr::{self, single_ident, Allowed, Ctx, Scope};
use crate::ir;
use crate::names::{list, suggestion};
use crate::parse::{self as raw, Block, Field};
use proc_macro2::Span;
use syn::{Error, Expr, Ident, Result};

/// Collected errors.
#[derive(Default)]
struct Diag {
    err: Option<Error>,
    count: usize,
}

impl Diag {
    fn push(&mut self, e: Error) {
        self.count += 1;
        match &mut self.err {
            Some(all) => all.combine(e),
            None => self.err = Some(e),
        }
    }
    fn ok<T>(&mut self, r: Result<T>) -> Option<T> {
        match r {
            Ok(v) => Some(v),
            Err(e) => {
                self.push(e);
                None
            }
        }
    }
}

fn entries<T>(b: &Option<Block<T>>) -> &[T] {
    b.as_ref().map_or(&[], |b| &b.entries[..])
}

fn err(span: Span, msg: impl std::fmt::Display) -> Error {
    Error::new(span, msg)
}

/// The names expressions may use (parameters, inputs, coordinates, speeds) share one namespace.
#[derive(Default)]
struct Namespace {
    /// name -> (kind, joint that declares it, for coordinates and speeds)
    seen: HashMap<String, (&'static str, Option<String>)>,
}

impl Namespace {
    /// Declares `name` (spanned by `id`); reports reserved names and clashes.
    fn declare(
        &mut self,
        d: &mut Diag,
        id: &Ident,
        name: &str,
        kind: &'static str,
        joint: Option<&str>,
    ) -> bool {
        if crate::names::is_generated_name(name) {
            d.push(err(
                id.span(),
                format!("`{name}`: names starting with `__` are reserved for the generated code; choose another {kind} name"),
            ));
            // still declared, so that its uses are not reported as unknown as well
            self.seen
                .insert(name.to_string(), (kind, joint.map(str::to_string)));
            return true;
        }
        if name == "pi" || name == "t" {
            let what = if name == "pi" {
                "the constant π"
            } else {
                "time"
            };
            d.push(err(
                id.span(),
                format!("`{name}` is reserved for {what}; choose another {kind} name"),
            ));
            return false;
        }
        if let Some((prev, prev_joint)) = self.seen.get(name) {
            let of_joint = prev_joint
                .as_ref()
                .map_or(String::new(), |j| format!(" of joint `{j}`"));
            let subject = match name.strip_suffix("_dot") {
                Some(c) if kind == "speed" => format!("speed `{name}` of coordinate `{c}`"),
                _ => format!("{kind} `{name}`"),
            };
            let msg = if *prev == kind {
                match prev_joint {
                    Some(j) => format!("duplicate {kind} `{name}`; joint `{j}` already has it"),
                    None => format!("duplicate {kind} `{name}`; it is already declared"),
                }
            } else {
                format!(
                    "{subject} clashes with the {prev} `{name}`{of_joint}; parameters, \
                     inputs, coordinates and speeds (`COORD_dot`) need distinct names"
                )
            };
            d.push(err(id.span(), msg));
            return false;
        }
        self.seen
            .insert(name.to_string(), (kind, joint.map(str::to_string)));
        true
    }
}

/// Checks names within one list (segments, joints, points, loads, fields).
#[derive(Default)]
struct Unique(HashMap<String, ()>);

impl Unique {
    fn first(&mut self, name: &str) -> bool {
        self.0.insert(name.to_string(), ()).is_none()
    }
}

fn ident<'a>(e: &'a Expr, expected: &str) -> Result<&'a Ident> {
    single_ident(e).ok_or_else(|| Error::new_spanned(e, format!("expected {expected}")))
}

fn strip(e: &Expr) -> &Expr {
    match e {
        Expr::Group(g) => strip(&g.expr),
        Expr::Paren(p) => strip(&p.expr),
        _ => e,
    }
}

/// A vector of the model's dimension (`scope.dim`): `[x, y]` or `[x, y, z]`.
fn vec2(e: &Expr, scope: &Scope, ctx: Ctx) -> Result<ir::Vector> {
    let form = if scope.dim == 3 {
        "[x, y, z]"
    } else {
        "[x, y]"
    };
    let kind = if scope.dim == 3 { "spatial" } else { "planar" };
    match strip(e) {
        Expr::Array(a) if a.elems.len() == scope.dim => a
            .elems
            .iter()
            .map(|x| expr::convert(x, scope, ctx))
            .collect(),
        Expr::Array(a) => Err(Error::new_spanned(
            e,
            format!(
                "expected a vector `{form}` for {} (the model is {kind}), found {} components",
                ctx.place,
                a.elems.len()
            ),
        )),
        _ => Err(Error::new_spanned(
            e,
            format!("expected a vector `{form}` for {}", ctx.place),
        )),
    }
}

/// `v` unless it is zero with the parameter defaults (an axis or a direction).
fn nonzero(v: ir::Vector, e: &Expr, params: &[ir::Param], what: &str) -> Result<ir::Vector> {
    let p: Vec<f64> = params.iter().map(|p| p.default).collect();
    if v.iter().all(|x| x.eval(&p, &[], &[], &[]) == 0.0) {
        Err(Error::new_spanned(e, format!("{what} must not be zero")))
    } else {
        Ok(v)
    }
}

/// A universal joint's two axes: `[[x, y, z], [x, y, z]]`, neither zero nor parallel to
/// the other with the parameter defaults (a universal joint about one axis twice has one
/// degree of freedom, not two).
fn universal_axes(e: &Expr, scope: &Scope, params: &[ir::Param]) -> Result<Vec<ir::Vector>> {
    let Expr::Array(a) = strip(e) else {
        return Err(Error::new_spanned(
            e,
            "expected two axes: `axes: [[x, y, z], [x, y, z]]`",
        ));
    };
    if a.elems.len() != 2 {
        return Err(Error::new_spanned(
            e,
            format!(
                "expected two axes: `axes: [[x, y, z], [x, y, z]]`, found {}",
                a.elems.len()
            ),
        ));
    }
    let ctx = params_ctx("a universal joint's axis");
    let axes = a
        .elems
        .iter()
        .map(|x| {
            vec2(x, scope, ctx).and_then(|v| nonzero(v, x, params, "a universal joint's axis"))
        })
        .collect::<Result<Vec<_>>>()?;
    let p: Vec<f64> = params.iter().map(|p| p.default).collect();
    let v: Vec<Vec<f64>> = axes
        .iter()
        .map(|ax| ax.iter().map(|c| c.eval(&p, &[], &[], &[])).collect())
        .collect();
    let cross = [
        v[0][1] * v[1][2] - v[0][2] * v[1][1],
        v[0][2] * v[1][0] - v[0][0] * v[1][2],
        v[0][0] * v[1][1] - v[0][1] * v[1][0],
    ];
    let norm = |x: &[f64]| x.iter().map(|c| c * c).sum::<f64>().sqrt();
    if norm(&cross) <= 1e-12 * norm(&v[0]) * norm(&v[1]) {
        return Err(Error::new_spanned(
            e,
            "the two axes of a universal joint must not be parallel",
        ));
    }
    Ok(axes)
}

/// A gimbal joint's sequence: three of `x`, `y`, `z`, no two in a row the same.
fn gimbal_sequence(e: &Expr) -> Result<String> {
    let s = single_ident(e).map(|i| i.to_string()).unwrap_or_default();
    let ok = s.len() == 3
        && s.chars().all(|c| matches!(c, 'x' | 'y' | 'z'))
        && s.as_bytes()[0] != s.as_bytes()[1]
        && s.as_bytes()[1] != s.as_bytes()[2];
    if ok {
        Ok(s)
    } else {
        Err(Error::new_spanned(
            e,
            "expected a sequence of three axes of the rotated frames, no two in a row the same: `sequence: zyx` (default), `xyz`, `zxz`, ...",
        ))
    }
}

/// The unit vector along `x`, `y` or `z`.
fn unit_axis(c: char) -> ir::Vector {
    let mut v = zero(3);
    v[match c {
        'x' => 0,
        'y' => 1,
        _ => 2,
    }] = ir::Expr::Num(1.0);
    v
}

/// The zero vector of dimension `dim`.
fn zero(dim: usize) -> ir::Vector {
    vec![ir::Expr::Num(0.0); dim]
}

/// The model's dimension, told by its vectors: the length most of them have
/// (gravity, centres of mass, points, joint locations, directions and axes, with an
/// inertia written as a tensor counting for three), planar on a tie.  A vector of the
/// other length is then an error at it, and a slip of one vector is reported there.
fn model_dim(m: &raw::Model) -> usize {
    let (mut two, mut three) = (0, 0);
    let mut count = |e: &Expr, tensor: bool| match strip(e) {
        Expr::Array(_) if tensor => three += 1,
        Expr::Array(a) if a.elems.len() == 2 => two += 1,
        Expr::Array(a) if a.elems.len() == 3 => three += 1,
        _ => {}
    };
    if let Some(f) = &m.gravity {
        count(&f.value, false);
    }
    for s in entries(&m.segments) {
        for f in &s.fields {
            if f.key == "com" || f.key == "inertia" {
                count(&f.value, f.key == "inertia");
            }
        }
        for p in &s.points {
            count(&p.value, false);
        }
    }
    for j in entries(&m.joints) {
        for f in &j.fields {
            if matches!(
                f.key.to_string().as_str(),
                "at" | "direction" | "axis" | "child_at"
            ) {
                count(&f.value, false);
            }
        }
    }
    if three > two {
        3
    } else {
        2
    }
}

fn params_ctx(place: &str) -> Ctx<'_> {
    Ctx {
        allowed: Allowed::Params,
        place,
    }
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Revolute,
    Prismatic,
    Planar,
    Universal,
    Gimbal,
    Ball,
    Free,
    Weld,
    Custom,
}

impl Kind {
    /// How its `coordinates` are written (the multi-coordinate kinds).
    fn coordinates_form(self) -> &'static str {
        match self {
            Kind::Universal => "[a, b]",
            Kind::Gimbal => "[a, b, c]",
            Kind::Ball => "[qw, qx, qy, qz]",
            Kind::Free => "[x, y, z, qw, qx, qy, qz]",
            _ => "[x, y, theta]",
        }
    }

    /// How its `speeds` are written (the kinds whose speeds are not coordinate rates).
    fn speeds_form(self) -> &'static str {
        match self {
            Kind::Free => "[vx, vy, vz, wx, wy, wz]",
            _ => "[wx, wy, wz]",
        }
    }

    /// Whether the kind has a unit quaternion among its coordinates.
    fn has_quaternion(self) -> bool {
        matches!(self, Kind::Ball | Kind::Free)
    }

    fn name(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Prismatic => "prismatic",
            Kind::Planar => "planar",
            Kind::Universal => "universal",
            Kind::Gimbal => "gimbal",
            Kind::Ball => "ball",
            Kind::Free => "free",
            Kind::Weld => "weld",
            Kind::Custom => "custom",
        }
    }
    fn fields(self) -> &'static [&'static str] {
        match self {
            Kind::Revolute => &[
                "parent",
                "child",
                "at",
                "coordinate",
                "angle",
                "axis",
                "orientation",
                "child_at",
                "child_orientation",
            ],
            Kind::Prismatic => &[
                "parent",
                "child",
                "at",
                "coordinate",
                "direction",
                "angle",
                "orientation",
                "child_at",
                "child_orientation",
            ],
            Kind::Planar => &["parent", "child", "at", "coordinates"],
            Kind::Universal => &[
                "parent",
                "child",
                "at",
                "coordinates",
                "axes",
                "orientation",
                "child_at",
                "child_orientation",
            ],
            Kind::Gimbal => &[
                "parent",
                "child",
                "at",
                "coordinates",
                "sequence",
                "orientation",
                "child_at",
                "child_orientation",
            ],
            Kind::Ball | Kind::Free => &[
                "parent",
                "child",
                "at",
                "coordinates",
                "speeds",
                "orientation",
                "child_at",
                "child_orientation",
            ],
            Kind::Weld => &[
                "parent",
                "child",
                "at",
                "orientation",
                "child_at",
                "child_orientation",
            ],
            Kind::Custom => &[
                "parent",
                "child",
                "at",
                "coordinates",
                "rotations",
                "translation",
                "orientation",
                "child_at",
                "child_orientation",
            ],
        }
    }
}

/// A segment's raw fields, sorted out.
struct Seg<'a> {
    ident: &'a Ident,
    name: String,
    mass: Option<&'a Expr>,
    inertia: Option<&'a Expr>,
    com: Option<&'a Expr>,
    points: Vec<(&'a Ident, String, &'a Expr)>,
    surfaces: Vec<(&'a Ident, String, &'a Expr)>,
}

/// A joint's raw fields, sorted out.
struct Jnt<'a> {
    ident: &'a Ident,
    name: String,
    kind: Option<Kind>,
    /// `Some(None)` = ground
    parent: Option<Option<usize>>,
    child: Option<usize>,
    child_expr: Option<&'a Expr>,
    fields: HashMap<&'static str, &'a Expr>,
    coords: Vec<usize>,
    speeds: Vec<usize>,
}

pub fn check(m: &raw::Model) -> Result<ir::Model> {
    let mut d = Diag::default();
    let dim = model_dim(m);
    let mut ns = Namespace::default();

    // ---- name, title
    let name = match &m.name {
        Some(f) => d
            .ok(ident(&f.value, "the model name, an identifier: `name: arm,`").and_then(|i| {
                let s = i.to_string();
                if crate::names::is_rust_keyword(&s) || crate::names::is_generated_name(&s) {
                    Err(err(
                        i.span(),
                        format!("`{s}` cannot name a model: the name becomes a Rust module name, so it may not be a keyword or start with `__`; choose another name (and file name)"),
                    ))
                } else {
                    Ok(i)
                }
            }))
            .map(|i| i.to_string()),
        None => {
            d.push(err(
                Span::call_site(),
                "missing `name: IDENT,`; every model needs a name (the stem of its file under `models/`)",
            ));
            None
        }
    }
    .unwrap_or_default();
    let title = m
        .title_docs
        .iter()
        .find(|l| !l.is_empty())
        .cloned()
        .unwrap_or_default();

    // ---- parameters
    let mut params = Vec::new();
    // default value and its expression, for the mass/inertia checks
    let mut defaults: Vec<(Option<f64>, Option<&Expr>)> = Vec::new();
    // all parameter names, for the message when a default uses one
    let declared_names: Vec<String> = entries(&m.parameters)
        .iter()
        .map(|p| p.name.to_string())
        .collect();
    let declared = Scope {
        params: &declared_names,
        ..Scope::EMPTY
    };
    for p in entries(&m.parameters) {
        let pname = p.name.to_string();
        if !ns.declare(&mut d, &p.name, &pname, "parameter", None) {
            continue;
        }
        let value = match &p.default {
            None => {
                d.push(err(
                    p.name.span(),
                    format!(
                        "parameter `{pname}` has no default value; write `{pname}: VALUE [UNIT],`"
                    ),
                ));
                None
            }
            Some(e) => d.ok(expr::constant(e, &declared, "a parameter default")),
        };
        defaults.push((value, p.default.as_ref()));
        params.push(ir::Param {
            name: pname,
            default: value.unwrap_or(0.0),
            unit: p.unit.clone(),
            doc: p.docs.join(" ").trim().to_string(),
        });
    }
    let param_names: Vec<String> = params.iter().map(|p| p.name.clone()).collect();

    // ---- inputs
    let mut inputs = Vec::new();
    for i in entries(&m.inputs) {
        let iname = i.name.to_string();
        if !ns.declare(&mut d, &i.name, &iname, "input", None) {
            continue;
        }
        inputs.push(ir::Input {
            name: iname,
            unit: i.unit.clone(),
            doc: i.docs.join(" ").trim().to_string(),
        });
    }
    let input_names: Vec<String> = inputs.iter().map(|i| i.name.clone()).collect();

    // ---- segments: names and fields (expressions are converted once all names are known)
    let mut segs: Vec<Seg> = Vec::new();
    // a model of muscles alone (an imposed muscle-tendon length) has no segments
    let has_muscles = !entries(&m.muscles).is_empty();
    match &m.segments {
        None if !has_muscles => d.push(err(
            Span::call_site(),
            "missing `segments { .. }`; a model needs at least one segment (or a muscle)",
        )),
        Some(b) if b.entries.is_empty() && !has_muscles => d.push(err(
            b.key.span(),
            "`segments` is empty; a model needs at least one segment (or a muscle)",
        )),
        _ => {}
    }
    let mut seg_unique = Unique::default();
    for s in entries(&m.segments) {
        let sname = s.name.to_string();
        if sname == "ground" {
            d.push(err(
                s.name.span(),
                "`ground` is reserved for the fixed frame; choose another segment name",
            ));
            continue;
        }
        if !seg_unique.first(&sname) {
            d.push(err(
                s.name.span(),
                format!("duplicate segment `{sname}`; it is already declared"),
            ));
            continue;
        }
        let mut seg = Seg {
            ident: &s.name,
            name: sname.clone(),
            mass: None,
            inertia: None,
            com: None,
            points: Vec::new(),
            surfaces: Vec::new(),
        };
        for Field { key, value } in &s.fields {
            let slot = match key.to_string().as_str() {
                "mass" => &mut seg.mass,
                "inertia" => &mut seg.inertia,
                "com" => &mut seg.com,
                other => {
                    d.push(err(
                        key.span(),
                        format!(
                            "unknown field `{other}` in segment `{sname}`; segments take: \
                             mass, inertia, com, points {{ .. }}{}",
                            suggestion(other, ["mass", "inertia", "com", "points"])
                        ),
                    ));
                    continue;
                }
            };
            if slot.is_some() {
                d.push(err(
                    key.span(),
                    format!("duplicate field `{key}` in segment `{sname}`"),
                ));
            } else {
                *slot = Some(value);
            }
        }
        for (field, what) in [(seg.mass, "mass"), (seg.inertia, "inertia")] {
            if field.is_none() {
                d.push(err(
                    s.name.span(),
                    format!("segment `{sname}` has no `{what}`; add `{what}: EXPR`"),
                ));
            }
        }
        let mut point_unique = Unique::default();
        for Field { key, value } in &s.points {
            let pname = key.to_string();
            if pname == "com" {
                d.push(err(
                    key.span(),
                    "`com` is reserved for the segment's centre of mass; choose another point name",
                ));
            } else if !point_unique.first(&pname) {
                d.push(err(
                    key.span(),
                    format!("duplicate point `{pname}` in segment `{sname}`"),
                ));
            } else {
                seg.points.push((key, pname, value));
            }
        }
        for Field { key, value } in &s.surfaces {
            let sname = key.to_string();
            if sname == "com" || !point_unique.first(&sname) {
                d.push(err(
                    key.span(),
                    format!("surface `{sname}` of segment `{}` has the name of one of its points; a segment's points and surfaces need different names", seg.name),
                ));
            } else {
                seg.surfaces.push((key, sname, value));
            }
        }
        segs.push(seg);
    }
    let seg_names: Vec<String> = segs.iter().map(|s| s.name.clone()).collect();

    // ---- joints: kinds, fields, parent/child, coordinates
    let mut coords: Vec<String> = Vec::new();
    let mut speeds: Vec<String> = Vec::new();
    let mut jnts: Vec<Jnt> = Vec::new();
    let mut parents_children_ok = true;
    // some joint's coordinates could not be read: unknown names in `initial` are then not reported
    let mut coords_incomplete = false;
    if m.joints.is_none() && !(has_muscles && entries(&m.segments).is_empty()) {
        d.push(err(
            Span::call_site(),
            "missing `joints { .. }`; every segment is carried by a joint",
        ));
        parents_children_ok = false;
    }
    let mut joint_unique = Unique::default();
    for j in entries(&m.joints) {
        let jname = j.name.to_string();
        if !joint_unique.first(&jname) {
            d.push(err(
                j.name.span(),
                format!("duplicate joint `{jname}`; it is already declared"),
            ));
        }
        let kind = match j.kind.to_string().as_str() {
            "revolute" => Some(Kind::Revolute),
            "prismatic" => Some(Kind::Prismatic),
            "planar" => Some(Kind::Planar),
            "universal" => Some(Kind::Universal),
            "gimbal" => Some(Kind::Gimbal),
            "ball" => Some(Kind::Ball),
            "free" => Some(Kind::Free),
            "weld" => Some(Kind::Weld),
            "custom" => Some(Kind::Custom),
            other => {
                const KINDS: [&str; 9] = [
                    "revolute",
                    "prismatic",
                    "planar",
                    "universal",
                    "gimbal",
                    "ball",
                    "free",
                    "weld",
                    "custom",
                ];
                d.push(err(
                    j.kind.span(),
                    format!(
                        "unknown joint kind `{other}`; expected one of: {}{}",
                        KINDS.join(", "),
                        suggestion(other, KINDS)
                    ),
                ));
                None
            }
        };
        let mut jnt = Jnt {
            ident: &j.name,
            name: jname.clone(),
            kind,
            parent: None,
            child: None,
            child_expr: None,
            fields: HashMap::new(),
            coords: Vec::new(),
            speeds: Vec::new(),
        };
        const ALL_FIELDS: &[&str] = &[
            "parent",
            "child",
            "at",
            "coordinate",
            "coordinates",
            "direction",
            "angle",
            "axis",
            "axes",
            "sequence",
            "speeds",
            "orientation",
            "child_at",
            "child_orientation",
            "rotations",
            "translation",
        ];
        // `coordinates` on a revolute joint (or the reverse) is reported once, as the wrong field
        let mut misnamed_coords = false;
        for Field { key, value } in &j.fields {
            let k = key.to_string();
            let allowed = kind.map_or(ALL_FIELDS, Kind::fields);
            let Some(&known) = allowed.iter().find(|f| **f == k) else {
                let kname = kind.map_or("", Kind::name);
                let hint = match (kind, k.as_str()) {
                    (Some(Kind::Planar), "coordinate") => {
                        misnamed_coords = true;
                        "; planar joints have three: `coordinates: [x, y, theta]`".to_string()
                    }
                    (Some(Kind::Universal), "coordinate") => {
                        misnamed_coords = true;
                        "; universal joints have two: `coordinates: [a, b]`".to_string()
                    }
                    (Some(Kind::Gimbal), "coordinate") => {
                        misnamed_coords = true;
                        "; gimbal joints have three: `coordinates: [a, b, c]`".to_string()
                    }
                    (Some(k @ (Kind::Ball | Kind::Free)), "coordinate") => {
                        misnamed_coords = true;
                        format!(
                            "; {kname} joints have a quaternion: `coordinates: {}, speeds: {}`",
                            k.coordinates_form(),
                            k.speeds_form()
                        )
                    }
                    (Some(Kind::Weld), "coordinate" | "coordinates") => {
                        "; a weld joint has no coordinates".to_string()
                    }
                    (Some(_), "coordinates") => {
                        misnamed_coords = true;
                        format!("; {kname} joints have one: `coordinate: NAME`")
                    }
                    _ => suggestion(&k, allowed.iter().copied()),
                };
                d.push(err(
                    key.span(),
                    format!(
                        "unknown field `{k}` for a {kname} joint; {kname} joints take: {}{hint}",
                        allowed.join(", ")
                    ),
                ));
                continue;
            };
            if jnt.fields.insert(known, value).is_some() {
                d.push(err(
                    key.span(),
                    format!("duplicate field `{k}` in joint `{jname}`"),
                ));
            }
        }
        // parent and child
        match jnt.fields.get("parent") {
            None => {
                d.push(err(
                    j.name.span(),
                    format!(
                        "joint `{jname}` has no `parent`; add `parent: ground` or `parent: SEGMENT`"
                    ),
                ));
                parents_children_ok = false;
            }
            Some(e) => match d.ok(resolve_segment(e, &seg_names, true)) {
                Some(p) => jnt.parent = Some(p),
                None => parents_children_ok = false,
            },
        }
        match jnt.fields.get("child") {
            None => {
                d.push(err(
                    j.name.span(),
                    format!("joint `{jname}` has no `child`; add `child: SEGMENT` (the segment it carries)"),
                ));
                parents_children_ok = false;
            }
            Some(e) => {
                jnt.child_expr = Some(e);
                match d.ok(resolve_segment(e, &seg_names, false)) {
                    Some(c) => jnt.child = c,
                    None => parents_children_ok = false,
                }
            }
        }
        // coordinates, and their speeds: `COORD_dot`, except for a quaternion's
        // coordinates, whose joint declares its speeds
        let mut declare_coord = |d: &mut Diag,
                                 id: &Ident,
                                 coords: &mut Vec<String>,
                                 speeds: &mut Vec<String>,
                                 rate_is_speed: bool|
         -> (usize, Option<usize>) {
            let c = id.to_string();
            // a clash is reported, but the coordinate is kept so that its uses
            // do not raise follow-up errors (the model is rejected anyway)
            if ns.declare(d, id, &c, "coordinate", Some(&jname)) && rate_is_speed {
                ns.declare(d, id, &format!("{c}_dot"), "speed", Some(&jname));
            }
            coords.push(c.clone());
            let speed = rate_is_speed.then(|| {
                speeds.push(format!("{c}_dot"));
                speeds.len() - 1
            });
            (coords.len() - 1, speed)
        };
        match kind {
            _ if misnamed_coords => coords_incomplete = true,
            Some(Kind::Weld) => {}
            Some(Kind::Revolute | Kind::Prismatic) => match jnt.fields.get("coordinate") {
                None => {
                    coords_incomplete = true;
                    d.push(err(
                        j.name.span(),
                        format!("joint `{jname}` has no `coordinate`; add `coordinate: NAME`"),
                    ))
                }
                Some(e) => match d.ok(ident(e, "a coordinate name")) {
                    Some(id) => {
                        let (c, s) = declare_coord(&mut d, id, &mut coords, &mut speeds, true);
                        jnt.coords.push(c);
                        jnt.speeds.extend(s);
                    }
                    None => coords_incomplete = true,
                },
            },
            Some(k @ (Kind::Planar | Kind::Universal | Kind::Gimbal | Kind::Ball | Kind::Free)) => {
                match jnt.fields.get("coordinates") {
                    None => {
                        coords_incomplete = true;
                        d.push(err(
                            j.name.span(),
                            format!(
                                "{} joint `{jname}` has no `coordinates`; add `coordinates: {}`",
                                k.name(),
                                k.coordinates_form()
                            ),
                        ))
                    }
                    Some(e) => match strip(e) {
                        Expr::Array(a)
                            if a.elems.len() == k.coordinates_form().split(',').count() =>
                        {
                            // ball and free joints declare their speeds (`speeds`)
                            let rate_is_speed = !k.has_quaternion();
                            for el in &a.elems {
                                match d.ok(ident(el, "a coordinate name")) {
                                    Some(id) => {
                                        let (c, s) = declare_coord(
                                            &mut d,
                                            id,
                                            &mut coords,
                                            &mut speeds,
                                            rate_is_speed,
                                        );
                                        jnt.coords.push(c);
                                        jnt.speeds.extend(s);
                                    }
                                    None => coords_incomplete = true,
                                }
                            }
                        }
                        _ => {
                            coords_incomplete = true;
                            let count = k.coordinates_form().split(',').count();
                            d.push(Error::new_spanned(
                            e,
                            format!(
                                "expected {} coordinate names: `coordinates: {}`{}",
                                ["", "one", "two", "three", "four", "five", "six", "seven"][count],
                                k.coordinates_form(),
                                if k.has_quaternion() {
                                    " (a unit quaternion [w, x, y, z] of the child frame in the parent frame)"
                                } else {
                                    ""
                                }
                            ),
                        ))
                        }
                    },
                }
            }
            // a custom joint: any number of coordinates (none for one driven by other
            // joints' coordinates)
            Some(Kind::Custom) => match jnt.fields.get("coordinates").map(|e| (e, strip(e))) {
                None => {}
                Some((_, Expr::Array(a))) => {
                    for el in &a.elems {
                        match d.ok(ident(el, "a coordinate name")) {
                            Some(id) => {
                                let (c, s) =
                                    declare_coord(&mut d, id, &mut coords, &mut speeds, true);
                                jnt.coords.push(c);
                                jnt.speeds.extend(s);
                            }
                            None => coords_incomplete = true,
                        }
                    }
                }
                Some((e, _)) => {
                    coords_incomplete = true;
                    d.push(Error::new_spanned(
                        e,
                        "expected coordinate names: `coordinates: [a, b, ..]` (or `[]`)",
                    ))
                }
            },
            None => coords_incomplete = true,
        }
        if let Some(k @ (Kind::Ball | Kind::Free)) = kind {
            // a free joint's speeds: the origin's velocity, then the angular velocity
            let n_declared = k.speeds_form().split(',').count();
            let form = k.speeds_form();
            match jnt.fields.get("speeds") {
                None => {
                    coords_incomplete = true;
                    d.push(err(
                        j.name.span(),
                        format!(
                            "{} joint `{jname}` has no `speeds`; add `speeds: {form}` (the child's angular velocity relative to the parent, in child-frame components{})",
                            k.name(),
                            if k == Kind::Free { ", after the origin's velocity in parent-frame components" } else { "" }
                        ),
                    ))
                }
                Some(e) => match strip(e) {
                    Expr::Array(a) if a.elems.len() == n_declared => {
                        for el in &a.elems {
                            match d.ok(ident(el, "a speed name")) {
                                Some(id) => {
                                    let sname = id.to_string();
                                    ns.declare(&mut d, id, &sname, "speed", Some(&jname));
                                    speeds.push(sname);
                                    jnt.speeds.push(speeds.len() - 1);
                                }
                                None => coords_incomplete = true,
                            }
                        }
                    }
                    _ => {
                        coords_incomplete = true;
                        d.push(Error::new_spanned(
                            e,
                            format!("expected {n_declared} speed names: `speeds: {form}`"),
                        ))
                    }
                },
            }
        }
        jnts.push(jnt);
    }

    let seg_point_names: Vec<(String, Vec<String>)> = segs
        .iter()
        .map(|s| {
            (
                s.name.clone(),
                s.points.iter().map(|p| p.1.clone()).collect(),
            )
        })
        .collect();
    let seg_surface_names: Vec<Vec<String>> = segs
        .iter()
        .map(|s| s.surfaces.iter().map(|p| p.1.clone()).collect())
        .collect();
    let scope = Scope {
        params: &param_names,
        inputs: &input_names,
        coords: &coords,
        speeds: &speeds,
        segments: &seg_point_names,
        surfaces: &seg_surface_names,
        dim,
    };

    // ---- segment expressions
    let mut segments = Vec::new();
    // point positions by segment: (name, position), `com` included
    let mut seg_points: Vec<Vec<(String, Option<ir::Vector>)>> = Vec::new();
    // a parameter used as several masses has its bad default reported once
    let mut reported = vec![false; params.len()];
    for (k, s) in segs.iter().enumerate() {
        // a segment welded to its parent may be massless (a frame that carries points,
        // surfaces and other segments, as OpenSim's massless bodies)
        let welded = jnts
            .iter()
            .any(|j| j.child == Some(k) && j.kind == Some(Kind::Weld));
        let mut positive_field = |e: &Expr, what: &str, d: &mut Diag| {
            let ctx = params_ctx(if what == "mass" {
                "a segment's mass"
            } else {
                "a segment's inertia"
            });
            let v = d.ok(expr::convert(e, &scope, ctx))?;
            if let ir::Expr::Param(i) = v {
                if std::mem::replace(&mut reported[i], true) {
                    return Some(v);
                }
            }
            let what = if what == "mass" && welded {
                "welded mass"
            } else {
                what
            };
            d.ok(positive(&v, e, what, &s.name, &params, &defaults))?;
            Some(v)
        };
        let mass = s.mass.and_then(|e| positive_field(e, "mass", &mut d));
        let inertia = if dim == 2 {
            s.inertia
                .and_then(|e| positive_field(e, "inertia", &mut d))
                .map(|v| vec![v])
        } else {
            s.inertia
                .and_then(|e| d.ok(inertia::tensor(e, &scope, &s.name, &params)))
        };
        let com = match s.com {
            None => Some(zero(dim)),
            Some(e) => d.ok(vec2(e, &scope, params_ctx("a centre of mass (`com`)"))),
        };
        let mut points = Vec::new();
        let mut named = vec![("com".to_string(), com.clone())];
        for (_, pname, e) in &s.points {
            let pos = d.ok(vec2(
                e,
                &scope,
                Ctx {
                    allowed: Allowed::PointPosition,
                    place: "a point's position",
                },
            ));
            named.push((pname.clone(), pos.clone()));
            if let Some(pos) = pos {
                points.push(ir::Point {
                    name: pname.clone(),
                    pos,
                });
            }
        }
        seg_points.push(named);
        let surfaces = s
            .surfaces
            .iter()
            .filter_map(|(_, sname, e)| d.ok(surfaces::surface(sname, e, &scope, &defaults)))
            .collect();
        segments.push(ir::Segment {
            name: s.name.clone(),
            mass: mass.unwrap_or(ir::Expr::Num(1.0)),
            inertia: inertia
                .unwrap_or_else(|| vec![ir::Expr::Num(1.0); if dim == 2 { 1 } else { 6 }]),
            com: com.unwrap_or_else(|| zero(dim)),
            points,
            surfaces,
        });
    }

    // ---- joint expressions
    let mut joints = Vec::new();
    for j in &jnts {
        let at = match j.fields.get("at") {
            None => Some(zero(dim)),
            Some(e) => match single_ident(e) {
                Some(pid) => match j.parent {
                    Some(None) => {
                        d.push(err(
                            pid.span(),
                            format!("`ground` has no named points; write the location as `at: [x, y]` instead of `{pid}`"),
                        ));
                        None
                    }
                    Some(Some(p)) => {
                        match d.ok(resolve_point(pid, &segs[p], &seg_points[p])).flatten() {
                            Some(v) if v.iter().any(ir::Expr::uses_coordinates) => {
                                d.push(err(
                                pid.span(),
                                format!("point `{pid}` moves with a coordinate; a joint's location must be fixed in its parent (moving points are for muscle paths and loads)"),
                            ));
                                None
                            }
                            other => other,
                        }
                    }
                    None => None,
                },
                None if !matches!(strip(e), Expr::Array(_)) => {
                    d.push(Error::new_spanned(
                        e,
                        "expected a named point of the parent (`at: elbow`) or a vector in the \
                         parent frame (`at: [x, y]`)",
                    ));
                    None
                }
                None => d.ok(vec2(e, &scope, params_ctx("a joint location (`at`)"))),
            },
        };
        let kind = match j.kind {
            Some(Kind::Revolute) => {
                let absolute = match j.fields.get("angle") {
                    None => Some(false),
                    Some(e) => match single_ident(e).map(|i| i.to_string()).as_deref() {
                        Some("relative") => Some(false),
                        Some("absolute") => Some(true),
                        _ => {
                            d.push(Error::new_spanned(
                                e,
                                "expected `angle: relative` (to the parent, the default) or \
                                 `angle: absolute` (from the ground x axis) for a revolute joint",
                            ));
                            None
                        }
                    },
                };
                let axis = match (dim, j.fields.get("axis")) {
                    (2, Some(e)) => {
                        d.push(Error::new_spanned(
                            e,
                            "`axis` is for revolute joints of spatial models; a planar model's joints turn about the plane's normal",
                        ));
                        None
                    }
                    (2, None) => Some(Vec::new()),
                    (_, None) => Some(vec![
                        ir::Expr::Num(0.0),
                        ir::Expr::Num(0.0),
                        ir::Expr::Num(1.0),
                    ]),
                    (_, Some(e)) => {
                        let ctx = params_ctx("a revolute joint's axis");
                        d.ok(vec2(e, &scope, ctx)
                            .and_then(|v| nonzero(v, e, &params, "the axis of a revolute joint")))
                    }
                };
                if dim == 3 && absolute == Some(true) {
                    d.push(Error::new_spanned(
                        j.fields["angle"],
                        "`angle: absolute` is for planar models; a spatial revolute joint's angle is relative to its parent",
                    ));
                }
                absolute
                    .zip(axis)
                    .map(|(absolute, axis)| ir::JointKind::Revolute { absolute, axis })
            }
            Some(Kind::Prismatic) => {
                let direction = match j.fields.get("direction") {
                    None => {
                        let mut x = zero(dim);
                        x[0] = ir::Expr::Num(1.0);
                        Some(x)
                    }
                    Some(e) => {
                        let ctx = params_ctx("a prismatic joint's direction");
                        d.ok(vec2(e, &scope, ctx).and_then(|v| {
                            nonzero(v, e, &params, "the direction of a prismatic joint")
                        }))
                    }
                };
                if let (3, Some(e)) = (dim, j.fields.get("angle")) {
                    d.push(Error::new_spanned(
                        e,
                        "a prismatic joint's fixed `angle` is for planar models",
                    ));
                }
                let angle = match j.fields.get("angle") {
                    None => Some(ir::Expr::Num(0.0)),
                    Some(e) => d.ok(expr::convert(
                        e,
                        &scope,
                        params_ctx("a prismatic joint's fixed angle"),
                    )),
                };
                direction
                    .zip(angle)
                    .map(|(direction, angle)| ir::JointKind::Prismatic { direction, angle })
            }
            Some(Kind::Planar) if dim == 3 => {
                d.push(err(
                    j.ident.span(),
                    "planar joints belong to planar models; this model is spatial (its vectors have three components)",
                ));
                None
            }
            Some(Kind::Planar) => Some(ir::JointKind::Planar),
            Some(
                k @ (Kind::Universal
                | Kind::Gimbal
                | Kind::Ball
                | Kind::Free
                | Kind::Weld
                | Kind::Custom),
            ) if dim == 2 => {
                d.push(err(
                    j.ident.span(),
                    format!(
                        "{} joints belong to spatial models (their vectors have three components)",
                        k.name()
                    ),
                ));
                None
            }
            Some(Kind::Universal) => match j.fields.get("axes") {
                None => {
                    d.push(err(
                        j.ident.span(),
                        format!("universal joint `{}` has no `axes`; add `axes: [[x, y, z], [x, y, z]]` (the first in the parent frame, the second in the frame the first turns)", j.name),
                    ));
                    None
                }
                Some(e) => d
                    .ok(universal_axes(e, &scope, &params))
                    .map(|axes| ir::JointKind::Universal { axes }),
            },
            Some(Kind::Gimbal) => {
                let sequence = match j.fields.get("sequence") {
                    None => Some("zyx".to_string()),
                    Some(e) => d.ok(gimbal_sequence(e)),
                };
                sequence.map(|sequence| {
                    let axes = sequence.chars().map(unit_axis).collect();
                    ir::JointKind::Gimbal { sequence, axes }
                })
            }
            Some(Kind::Ball) => Some(ir::JointKind::Ball),
            Some(Kind::Free) => Some(ir::JointKind::Free),
            Some(Kind::Weld) => Some(ir::JointKind::Weld),
            Some(Kind::Custom) => d.ok(custom_joint::transform(j, &scope, &params)),
            None => None,
        };
        let frames = frames::joint_frames(&mut d, j, &segs, &seg_points, &scope, &params);
        if let (
            Some(kind),
            Some(parent),
            Some(child),
            Some(at),
            Some((orientation, child_at, child_orientation)),
        ) = (kind, j.parent, j.child, at, frames)
        {
            joints.push(ir::Joint {
                name: j.name.clone(),
                kind,
                parent,
                child,
                at,
                orientation,
                child_at,
                child_orientation,
                coords: j.coords.clone(),
                speeds: j.speeds.clone(),
            });
        }
    }

    // ---- the tree: one joint per segment, every chain of parents ends at ground
    if parents_children_ok {
        tree::check_tree(&mut d, &segs, &jnts);
    }

    // ---- gravity, method
    let gravity = match &m.gravity {
        None => Some(zero(dim)),
        Some(f) => d.ok(vec2(&f.value, &scope, params_ctx("gravity"))),
    }
    .unwrap_or_else(|| zero(dim));
    let method = match &m.method {
        None => ir::Method::Kane,
        Some(f) => match single_ident(&f.value).map(|i| i.to_string()).as_deref() {
            Some("kane") => ir::Method::Kane,
            Some("lagrange") => ir::Method::Lagrange,
            _ => {
                d.push(Error::new_spanned(
                    &f.value,
                    "unknown method; expected `kane` or `lagrange`",
                ));
                ir::Method::Kane
            }
        },
    };

    // Lagrange's equations are written for minimal coordinates
    if let (ir::Method::Lagrange, Some(f)) = (method, &m.method) {
        if let Some(j) = jnts
            .iter()
            .find(|j| j.kind.is_some_and(Kind::has_quaternion))
        {
            d.push(Error::new_spanned(
                &f.value,
                format!(
                    "`method: lagrange` needs minimal coordinates, but joint `{}` has a quaternion (four coordinates for three speeds); use `method: kane`",
                    j.name
                ),
            ));
        }
    }

    // ---- loads
    let mut loads = Vec::new();
    let mut load_unique = Unique::default();
    for f in entries(&m.loads) {
        let lname = f.key.to_string();
        if !load_unique.first(&lname) {
            d.push(err(
                f.key.span(),
                format!("duplicate load `{lname}`; it is already declared"),
            ));
            continue;
        }
        let env = loads::Env {
            scope: &scope,
            segs: &segs,
            seg_points: &seg_points,
            jnts: &jnts,
            joints: &joints,
            defaults: &defaults,
        };
        if let Some(kind) = d.ok(loads::load(&f.value, &env)) {
            loads.push(ir::Load { name: lname, kind });
        }
    }

    // ---- muscles, their state names in the shared namespace
    let muscles = muscles::muscles(&mut d, entries(&m.muscles), &scope);
    let mut muscle_states = Vec::new();
    for mu in &muscles {
        let id = &entries(&m.muscles)
            .iter()
            .find(|e| e.name == mu.name.as_str())
            .expect("muscle from its entry")
            .name;
        for st in mu.state_names() {
            if ns.declare(&mut d, id, &st, "muscle state", None) {
                muscle_states.push(st);
            }
        }
    }

    // ---- stop conditions
    let mut stops = Vec::new();
    let mut stop_unique = Unique::default();
    for f in entries(&m.stop) {
        let sname = f.key.to_string();
        if !stop_unique.first(&sname) {
            d.push(err(
                f.key.span(),
                format!("duplicate stop condition `{sname}`"),
            ));
            continue;
        }
        let ctx = Ctx {
            allowed: Allowed::Stop,
            place: "a stop condition",
        };
        if let Some(e) = d.ok(expr::convert(&f.value, &scope, ctx)) {
            stops.push((sname, e));
        }
    }

    // ---- reported events, the same expressions as stop conditions
    let mut events = Vec::new();
    let mut event_unique = Unique::default();
    for f in entries(&m.events) {
        let ename = f.key.to_string();
        if !event_unique.first(&ename) || stops.iter().any(|(n, _)| *n == ename) {
            d.push(err(
                f.key.span(),
                format!("duplicate event `{ename}` (a stop condition or an event has this name)"),
            ));
            continue;
        }
        let ctx = Ctx {
            allowed: Allowed::Stop,
            place: "an event",
        };
        if let Some(e) = d.ok(expr::convert(&f.value, &scope, ctx)) {
            events.push((ename, e));
        }
    }

    // ---- initial state, simulation settings
    let quaternions: Vec<usize> = jnts
        .iter()
        .filter(|j| j.kind.is_some_and(Kind::has_quaternion) && j.coords.len() >= 4)
        .map(|j| j.coords[j.coords.len() - 4])
        .collect();
    let mut initial = settings::initial(
        &mut d,
        &m.initial,
        &scope,
        &muscle_states,
        &quaternions,
        coords_incomplete,
    );
    // a contractile-element length not given starts with the SEE just slack
    // (Listing 3's `L_CE(0) = L_m(0) - L_slack`); activations start at 0
    let n = coords.len();
    let pdef: Vec<f64> = params.iter().map(|p| p.default).collect();
    let mut k = n + speeds.len();
    for mu in &muscles {
        for (j, _) in mu.state_names().iter().enumerate() {
            if k < initial.len() && initial[k].is_nan() {
                initial[k] = if j == 0 {
                    let lm =
                        mu.length
                            .eval_at(0.0, &pdef, &vec![0.0; inputs.len()], &initial[..n], &[]);
                    mu.slack_tendon_fiber_length(lm, &pdef)
                } else {
                    0.0
                };
            }
            k += 1;
        }
    }
    let simulate = settings::simulate(&mut d, &m.simulate, &scope);

    // ---- size: what the generator can build (docs/linkage-dsl.md, "Size")
    if let Some(b) = &m.joints {
        let recursive = dim == 2
            && muscles.is_empty()
            && joints.iter().all(|j| {
                matches!(
                    j.kind,
                    ir::JointKind::Revolute { .. } | ir::JointKind::Prismatic { .. }
                )
            });
        let limit = if recursive {
            ir::MAX_COORDINATES
        } else {
            ir::MAX_DENSE_COORDINATES
        };
        if n > limit {
            let why = if recursive {
                "the generated recursions (code growing as n^2) are built up to this size"
            } else {
                "spatial models and models with planar joints or muscles get a symbolic mass matrix, whose code grows as n^3 and more"
            };
            d.push(err(
                b.key.span(),
                format!("{n} coordinates are more than the {limit} this generator builds: {why}; split the model or join segments"),
            ));
        }
    }

    if let Some(e) = d.err {
        return Err(e);
    }
    Ok(ir::Model {
        name,
        title,
        method,
        dim,
        gravity,
        params,
        segments,
        joints,
        coordinates: coords,
        speeds,
        inputs,
        loads,
        muscles,
        stops,
        events,
        initial,
        simulate,
    })
}

/// `parent`/`child` value: a segment, or `ground` where allowed (`None`).
fn resolve_segment(e: &Expr, segs: &[String], parent: bool) -> Result<Option<usize>> {
    let what = if parent {
        "`ground` or a segment name"
    } else {
        "a segment name"
    };
    let id = ident(e, what)?;
    let name = id.to_string();
    if name == "ground" {
        return if parent {
            Ok(None)
        } else {
            Err(err(
                id.span(),
                format!(
                    "`ground` cannot be a joint's child; expected one of the segments: {}",
                    list(segs)
                ),
            ))
        };
    }
    match segs.iter().position(|s| *s == name) {
        Some(i) => Ok(Some(i)),
        None => Err(err(
            id.span(),
            format!(
                "unknown segment `{name}`; {}{}",
                if parent {
                    format!("expected `ground` or one of the segments: {}", list(segs))
                } else {
                    format!("segments are: {}", list(segs))
                },
                suggestion(&name, segs.iter().map(String::as_str))
            ),
        )),
    }
}

/// A named point (or `com`) of `seg`; `Ok(None)` when its position had an error already.
fn resolve_point(
    id: &Ident,
    seg: &Seg,
    points: &[(String, Option<ir::Vector>)],
) -> Result<Option<ir::Vector>> {
    let name = id.to_string();
    if let Some((_, pos)) = points.iter().find(|(n, _)| *n == name) {
        return Ok(pos.clone());
    }
    let declared: Vec<&str> = seg.points.iter().map(|p| p.1.as_str()).collect();
    let msg = if declared.is_empty() {
        format!(
            "segment `{}` has no point `{name}`; it declares no points (add `points {{ {name}: [x, y] }}` \
             to it), and `com` is its centre of mass",
            seg.name
        )
    } else {
        format!(
            "segment `{}` has no point `{name}`; its points are: {}, and `com` for its centre of mass{}",
            seg.name,
            declared.join(", "),
            suggestion(&name, declared.iter().copied().chain(["com"]))
        )
    };
    Err(err(id.span(), msg))
}

/// Masses must be positive and inertias non-negative (0 is a point mass) with the
/// parameter defaults.
fn positive(
    v: &ir::Expr,
    e: &Expr,
    what: &str,
    seg: &str,
    params: &[ir::Param],
    defaults: &[(Option<f64>, Option<&Expr>)],
) -> Result<()> {
    let inertia = what == "inertia";
    let welded = what == "welded mass";
    let what = if welded { "mass" } else { what };
    let ok = |x: f64| x.is_finite() && (x > 0.0 || ((inertia || welded) && x == 0.0));
    let must = if inertia {
        "must not be negative (0 for a point mass)"
    } else if welded {
        "must not be negative (0 for a massless frame welded to its parent)"
    } else {
        "must be positive (0 only for a segment welded to its parent)"
    };
    if let ir::Expr::Param(i) = v {
        return match defaults[*i] {
            (Some(x), Some(def)) if !ok(x) => Err(Error::new_spanned(
                def,
                format!(
                    "parameter `{}` is the {what} of segment `{seg}`, so its default {}; found {x}",
                    params[*i].name, must
                ),
            )),
            _ => Ok(()),
        };
    }
    let mut uses_params = false;
    let mut all_known = true;
    v.visit_params(&mut |i| {
        uses_params = true;
        all_known &= defaults[i].0.is_some();
    });
    if !all_known {
        return Ok(());
    }
    let vals: Vec<f64> = defaults.iter().map(|d| d.0.unwrap_or(0.0)).collect();
    let x = v.eval(&vals, &[], &[], &[]);
    if ok(x) {
        Ok(())
    } else if uses_params {
        Err(Error::new_spanned(
            e,
            format!(
                "the {what} of segment `{seg}` {must}, but this is {x} with the parameter defaults"
            ),
        ))
    } else {
        Err(Error::new_spanned(
            e,
            format!("the {what} of segment `{seg}` {must}, found {x}"),
        ))
    }
}
