//! Energies, point kinematics, stop conditions and the parameter rules.

use super::{body, str_list, Ctx};
use linkage_spec::ir;
use std::fmt::Write;

/// The body of a function filling a table `var[i][k]` with row `i`'s `k`-th root.
fn table_body<'r>(
    cx: &Ctx,
    rows: impl IntoIterator<Item = &'r Vec<crate::dag::NodeId>>,
    var: &str,
) -> String {
    let (mut roots, mut targets) = (Vec::new(), Vec::new());
    for (i, row) in rows.into_iter().enumerate() {
        for (k, id) in row.iter().enumerate() {
            roots.push(*id);
            targets.push(format!("{var}[{i}][{k}]"));
        }
    }
    body(cx.lw, cx.model, &roots, &targets).0
}

/// Kinetic and potential energy, points, stop conditions, `check_params`.
pub(super) fn outputs(w: &mut String, cx: &Ctx) {
    let model = cx.model;
    let lw = cx.lw;
    let roots = cx.roots;
    let attrs = cx.attrs;
    let pd = 2 * model.dim;
    let (kb, _) = body(lw, model, &[roots.kinetic], &["__t".to_string()]);
    let (vb, _) = body(lw, model, &[roots.potential], &["__v".to_string()]);
    let _ = writeln!(w, "/// Kinetic energy.\n{attrs}\npub fn kinetic_energy(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> f64 {{\n    let __t;\n{kb}    __t\n}}\n");
    let _ = writeln!(w, "/// Potential energy of gravity (zero at the ground origin).\n{attrs}\npub fn potential_energy(__p: &Params, __q: &[f64; NQ]) -> f64 {{\n    let __v;\n{vb}    __v\n}}\n");
    let pb = table_body(cx, roots.points.iter().map(|(_, v)| v), "__out");
    let _ = writeln!(
        w,
        "/// Position and velocity `[{}]` of each named point (ground frame).\n{attrs}\npub fn points(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [[f64; {pd}]; NPT] {{\n    let mut __out = [[0.0; {pd}]; NPT];\n{pb}    __out\n}}\n",
        super::point_components(model).join(", "),
    );

    // --- contacts ----------------------------------------------------------------------
    let nc = roots.contacts.len();
    let width = 2 + 2 * model.dim;
    let cb = table_body(cx, roots.contacts.iter().map(|(_, v)| v), "__c");
    let names: Vec<String> = roots.contacts.iter().map(|(n, _)| n.clone()).collect();
    let _ = writeln!(
        w,
        "/// Names of the contact elements.\npub const CONTACT_NAMES: [&str; {nc}] = [{}];\n",
        str_list(&names)
    );
    let _ = writeln!(w, "/// Each contact's penetration, normal force, force on its segment (ground components)\n/// and its point's position (ground).\n{attrs}\npub fn contacts(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [[f64; {width}]; {nc}] {{\n    let mut __c = [[0.0; {width}]; {nc}];\n{cb}    __c\n}}\n");

    // --- joint reactions ----------------------------------------------------------------
    let nj = roots.reactions.len();
    let rw = crate::reactions::components(model.dim).len();
    let rb = table_body(cx, roots.reactions.iter().map(|(_, v)| v), "__r");
    let names: Vec<String> = roots.reactions.iter().map(|(n, _)| n.clone()).collect();
    let comps = crate::reactions::components(model.dim);
    let _ = writeln!(
        w,
        "/// Names of the joints whose reactions `joint_reactions` gives (empty above the\n/// symbolic size).\npub const JOINT_NAMES: [&str; {nj}] = [{}];\n\n/// The components of each joint's reaction row.\npub const REACTION_COMPONENTS: [&str; {rw}] = [{}];\n",
        str_list(&names),
        str_list(&comps)
    );
    let _ = writeln!(w, "/// Each joint's reaction on its child, at the joint's centre on the child (the child\n/// joint frame's origin): that point (ground), then the force and the moment about it in\n/// ground, child-body and parent-body components (`REACTION_COMPONENTS`), from\n/// Newton-Euler of the child's subtree at accelerations `__a` and muscle forces.\n{attrs}\npub fn joint_reactions(__t: f64, __p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __a: &[f64; NV], __inputs: &[f64; NI]{fmp}) -> [[f64; {rw}]; {nj}] {{\n    let mut __r = [[0.0; {rw}]; {nj}];\n{rb}    __r\n}}\n", fmp = cx.fmp);

    // --- stop conditions -------------------------------------------------------------------
    let nstop = model.stops.len();
    let stop_names: Vec<String> = model.stops.iter().map(|(n, _)| n.clone()).collect();
    let (sb, _) = body(
        lw,
        model,
        &roots.stops,
        &(0..nstop).map(|i| format!("__s[{i}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(w, "/// Names of the declared stop conditions.\npub const STOP_NAMES: [&str; {nstop}] = [{}];\n", str_list(&stop_names));
    let nev = model.events.len();
    let event_names: Vec<String> = model.events.iter().map(|(n, _)| n.clone()).collect();
    let (eb, _) = body(
        lw,
        model,
        &roots.events,
        &(0..nev).map(|i| format!("__e[{i}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(
        w,
        "/// Names of the declared events.\npub const EVENT_NAMES: [&str; {nev}] = [{}];\n",
        str_list(&event_names)
    );
    let _ = writeln!(w, "/// Values of the declared events; a run reports each zero crossing.\n{attrs}\npub fn event_values(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [f64; {nev}] {{\n    let mut __e = [0.0; {nev}];\n{eb}    __e\n}}\n");
    check_params_fn(w, model);
    let nh = roots.momentum.len();
    let targets: Vec<String> = (0..nh).map(|i| format!("__h[{i}]")).collect();
    let (hb, _) = body(lw, model, &roots.momentum, &targets);
    let _ = writeln!(w, "/// Linear momentum, then angular momentum about the ground origin, of the whole\n/// system in ground components: `[{}]`.\n{attrs}\npub fn momentum(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [f64; {nh}] {{\n    let mut __h = [0.0; {nh}];\n{hb}    __h\n}}\n", super::momentum_names(model).join(", "));
    // --- the generalized forces by source: gravity and each load ------------------------
    let n = model.speeds.len();
    let (gb, _) = body(
        lw,
        model,
        &roots.gravity_forces,
        &(0..n).map(|j| format!("__g[{j}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(w, "/// Gravity's generalized forces `sum_b m_b (d v_b / d u_j) . g`.\n{attrs}\npub fn gravity_forces(__p: &Params, __q: &[f64; NQ]) -> [f64; NV] {{\n    let mut __g = [0.0; NV];\n{gb}    __g\n}}\n");
    let nl = model.loads.len();
    let lb = table_body(cx, &roots.load_forces, "__l");
    let load_names: Vec<String> = model.loads.iter().map(|l| l.name.clone()).collect();
    let _ = writeln!(w, "/// Names of the declared loads.\npub const LOAD_NAMES: [&str; {nl}] = [{}];\n\n/// Each declared load's generalized forces (the rows follow `LOAD_NAMES`).\n{attrs}\npub fn load_forces(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]) -> [[f64; NV]; {nl}] {{\n    let mut __l = [[0.0; NV]; {nl}];\n{lb}    __l\n}}\n", str_list(&load_names));
    let nb = roots.orientations.len();
    let ob = table_body(cx, roots.orientations.iter().map(|(_, v)| v), "__o");
    let _ = writeln!(
        w,
        "/// Each segment's frame: its origin `[x, y, z]` in the ground frame, the unit
/// quaternion `[w, x, y, z]` of its frame in the ground frame, then its angular
/// velocity `[wx, wy, wz]` in its own frame (spatial models; none in planar ones).
{attrs}
pub fn orientations(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [[f64; 10]; {nb}] {{
    let mut __o = [[0.0; 10]; {nb}];
{ob}    __o
}}
"
    );
    let _ = writeln!(w, "/// Values of the stop conditions; a run ends when one becomes >= 0.\n{attrs}\npub fn stop_values(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [f64; {nstop}] {{\n    let mut __s = [0.0; {nstop}];\n{sb}    __s\n}}\n");
}

/// `check_params`: the declaration's rules on masses and inertias, and each muscle's
/// properties, evaluated with the current parameter values.
/// One run-time rule of `check_params`: `e` positive (else not negative), or an error
/// naming `what`, `requirement` and the parameters it reads; nothing for a literal (the
/// declaration checks those at compile time).
fn param_rule(
    w: &mut String,
    model: &ir::Model,
    e: &ir::Expr,
    positive: bool,
    what: &str,
    requirement: &str,
) {
    let mut used = Vec::new();
    e.visit_params(&mut |i| used.push(model.params[i].name.clone()));
    used.sort();
    used.dedup();
    if used.is_empty() {
        return;
    }
    let test = if positive { "v > 0.0" } else { "v >= 0.0" };
    let _ = writeln!(
        w,
        "    let v: f64 = {};\n    if !(v.is_finite() && {test}) {{\n        return Err(ModelError::InvalidParameter {{ what: {what:?}.to_string(), value: v, requirement: {requirement:?}, params: {:?}.to_string() }});\n    }}",
        crate::recursive::rust_top(e, model),
        used.iter().map(|u| format!("`{u}`")).collect::<Vec<_>>().join(", ")
    );
}

fn check_params_fn(w: &mut String, model: &ir::Model) {
    let _ = writeln!(w, "/// The declaration's rules on parameter values, with the current values: each\n/// segment's mass positive and inertia not negative (0 is a point mass), each\n/// muscle's properties valid.\n#[allow(unused_variables, clippy::all)]\npub fn check_params(__p: &Params) -> Result<(), ModelError> {{");
    for (k, seg) in model.segments.iter().enumerate() {
        // a segment welded to its parent may be massless (a frame that carries points)
        let welded = model
            .joints
            .iter()
            .any(|j| j.child == k && matches!(j.kind, ir::JointKind::Weld));
        // planar: the moment; spatial: the principal moments along the frame (the full
        // tensor's definiteness and triangle inequality are checked at compile time)
        let moments: Vec<(&str, &ir::Expr)> = if model.dim == 2 {
            vec![("inertia", &seg.inertia[0])]
        } else {
            vec![
                ("Ixx", &seg.inertia[0]),
                ("Iyy", &seg.inertia[1]),
                ("Izz", &seg.inertia[2]),
            ]
        };
        let rules = std::iter::once(("mass", &seg.mass, !welded))
            .chain(moments.into_iter().map(|(w, e)| (w, e, false)));
        for (what, e, positive) in rules {
            let req = if positive {
                "must be positive"
            } else if what == "mass" {
                "must not be negative (0 for a massless frame welded to its parent)"
            } else {
                "must not be negative (0 for a point mass)"
            };
            param_rule(
                w,
                model,
                e,
                positive,
                &format!("the {what} of segment `{}`", seg.name),
                req,
            );
        }
    }
    // spatial: the whole tensor (positive semi-definite, triangle inequality)
    if model.dim == 3 {
        for seg in &model.segments {
            let mut used = Vec::new();
            for e in &seg.inertia {
                e.visit_params(&mut |i| used.push(model.params[i].name.clone()));
            }
            used.sort();
            used.dedup();
            if used.is_empty() {
                continue; // literals, checked at compile time
            }
            let entries: Vec<String> = (0..6)
                .map(|k| match seg.inertia.get(k) {
                    Some(e) => crate::recursive::rust_top(e, model),
                    None => "0.0".to_string(),
                })
                .collect();
            let _ = writeln!(
                w,
                "    ::biomotion_runtime::inertia::check_tensor({:?}, [{}], {:?})?;",
                seg.name,
                entries.join(", "),
                used.iter()
                    .map(|u| format!("`{u}`"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    // contacts: stiffness and the like positive, damping and friction not negative
    for load in &model.loads {
        let ir::LoadKind::Contact(c) = &load.kind else {
            continue;
        };
        for (what, e, positive) in c.rules() {
            let req = if positive {
                "must be positive"
            } else {
                "must not be negative"
            };
            param_rule(
                w,
                model,
                e,
                positive,
                &format!("the {what} of contact `{}`", load.name),
                req,
            );
        }
    }
    // wrapping surfaces: radius and length positive
    for seg in &model.segments {
        for s in &seg.surfaces {
            let rules = s
                .radii
                .iter()
                .map(|r| ("radius", r))
                .chain(s.length.iter().map(|l| ("length", l)));
            for (what, e) in rules {
                param_rule(
                    w,
                    model,
                    e,
                    true,
                    &format!("the {what} of surface `{}.{}`", seg.name, s.name),
                    "must be positive",
                );
            }
        }
    }
    if !model.muscles.is_empty() {
        let _ = writeln!(
            w,
            "    for m in muscle_elements(__p).iter() {{\n        m.validate()?;\n    }}"
        );
    }
    let _ = writeln!(w, "    Ok(())\n}}\n");
}
