//! The derived equations as a person reads them: text and LaTeX.  Named
//! quantities are listed in evaluation order, then `M` and `f` in terms of them.
//! For small models the fully substituted forms follow, as one would write them
//! by hand.

use crate::dag::{Leaf, NodeId};
use crate::emit::{self, latex_name, Syntax};
use crate::lower::Lowerer;
use crate::rust_model::Roots;
use linkage_spec::ir;
use std::fmt::Write;

/// A leaf's declared name (the emitter turns it into LaTeX where it writes LaTeX).
fn leaf_name(model: &ir::Model, _syntax: Syntax) -> impl Fn(&Leaf) -> String + '_ {
    move |l| {
        let n = match l {
            Leaf::Param(i) => model.params[*i].name.clone(),
            Leaf::Input(i) => model.inputs[*i].name.clone(),
            Leaf::Coord(i) => model.coordinates[*i].clone(),
            Leaf::Speed(i) => model.speeds[*i].clone(),
            Leaf::Accel(i) => acceleration_name(&model.speeds[*i]),
            Leaf::Pi => "pi".into(),
            Leaf::Time => "t".into(),
            Leaf::MuscleForce(i) => format!("F_{}", model.muscles[*i].name),
            Leaf::MuscleLength(i) => format!("L_{}", model.muscles[*i].name),
            Leaf::MuscleState(j) => model
                .muscles
                .iter()
                .flat_map(|m| m.state_names())
                .nth(*j)
                .unwrap_or_default(),
            Leaf::Excitation(i) => format!("e_{}", model.muscles[*i].name),
            Leaf::MuscleRoot(i) => format!("v_norm_{}", model.muscles[*i].name),
        };
        n
    }
}

/// The name of a speed's rate: `q_ddot` for `q_dot`, `wx_dot` for a declared `wx`.
fn acceleration_name(speed: &str) -> String {
    match speed.strip_suffix("_dot") {
        Some(c) => format!("{c}_ddot"),
        None => format!("{speed}_dot"),
    }
}

fn entries(model: &ir::Model, roots: &Roots) -> (Vec<NodeId>, Vec<(String, String)>) {
    let n = model.speeds.len();
    let mut ids = Vec::new();
    let mut labels = Vec::new();
    // large models have no symbolic M and f (the recursions compute them)
    let n_mf = if roots.recursive_only() { 0 } else { n };
    for j in 0..n_mf {
        for k in j..n {
            ids.push(roots.mass[j][k]);
            labels.push((
                format!("M[{},{}]", j + 1, k + 1),
                format!("M_{{{}{}}}", j + 1, k + 1),
            ));
        }
    }
    for j in 0..n_mf {
        ids.push(roots.forcing[j]);
        labels.push((format!("f[{}]", j + 1), format!("f_{{{}}}", j + 1)));
    }
    // the kinematic equations q' = N(q) u, where they are not q' = u
    for (k, &id) in roots.coordinate_rates.iter().enumerate() {
        let c = &model.coordinates[k];
        ids.push(id);
        labels.push((format!("{c}'"), format!("\\dot{{{}}}", latex_name(c))));
    }
    // muscle-tendon lengths and moment arms -dL/dq (their forces enter f through these)
    for (i, mu) in model.muscles.iter().enumerate() {
        ids.push(roots.muscle_lengths[i]);
        labels.push((
            format!("L[{}]", mu.name),
            format!("L_{{\\mathrm{{{}}}}}", mu.name.replace('_', "\\_")),
        ));
        // about the coordinates, or the speeds with quaternion coordinates (-dL'/du)
        let about = crate::muscles::arm_names(model);
        let rate = if model.minimal_coordinates() { "" } else { "'" };
        for (k, c) in about.iter().enumerate() {
            ids.push(roots.moment_arms[i][k]);
            labels.push((
                format!("moment_arm[{}, {c}] = -dL{rate}/d{c}", mu.name),
                format!(
                    "r_{{\\mathrm{{{}}},{}}}",
                    mu.name.replace('_', "\\_"),
                    latex_name(c)
                ),
            ));
        }
    }
    // the muscle equations: each force along its path, and the muscle states' rates
    let states: Vec<String> = model.muscles.iter().flat_map(|m| m.state_names()).collect();
    for (i, mu) in model.muscles.iter().enumerate() {
        if let Some(&id) = roots.muscle_forces.get(i) {
            ids.push(id);
            labels.push((
                format!("F[{}]", mu.name),
                format!("F_{{\\mathrm{{{}}}}}", mu.name.replace('_', "\\_")),
            ));
        }
    }
    for (j, &id) in roots.muscle_rates.iter().enumerate() {
        ids.push(id);
        labels.push((
            format!("{}'", states[j]),
            format!("\\dot{{{}}}", latex_name(&states[j])),
        ));
    }
    // each contact's normal force
    for (name, vals) in &roots.contacts {
        ids.push(vals[1]);
        labels.push((
            format!("Fn[{name}]"),
            format!("F_{{n,\\mathrm{{{}}}}}", name.replace('_', "\\_")),
        ));
    }
    (ids, labels)
}

/// `(text, latex)` of the equations.  `expanded` holds the fully substituted
/// mass matrix and forcing (lowered into their own graph), for small models.
pub fn render(
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    expanded: Option<(&Lowerer, &Roots)>,
) -> (String, String) {
    let method = match model.method {
        ir::Method::Kane => "Kane's method",
        ir::Method::Lagrange => "Lagrange's equations",
    };
    let mut text = String::new();
    let mut tex = String::new();
    let _ = writeln!(text, "Model `{}`: {}", model.name, model.title);
    if model.minimal_coordinates() {
        let _ = writeln!(
            text,
            "Derived with {method}. Coordinates q = ({}), speeds u = q'.",
            model.coordinates.join(", ")
        );
        let _ = writeln!(text, "Equations of motion: M(q) q'' = f(q, q', inputs)\n");
    } else {
        let _ = writeln!(
            text,
            "Derived with {method}. Coordinates q = ({}), speeds u = ({}); the unit quaternions'\nrates follow from the angular velocities: q' = N(q) u (listed below).",
            model.coordinates.join(", "),
            model.speeds.join(", ")
        );
        let _ = writeln!(text, "Equations of motion: M(q) u' = f(q, u, inputs)\n");
    }
    // the splines the equations name (spline1(x), its derivatives spline1'(x), ..)
    for (k, (xs, ys)) in lw.dag.splines.iter().enumerate() {
        let _ = writeln!(
            text,
            "spline{}: OpenSim's SimmSpline through x = {xs:?}, y = {ys:?} (linear beyond the ends)",
            k + 1
        );
        if k + 1 == lw.dag.splines.len() {
            let _ = writeln!(text);
        }
    }
    // the same words in both forms where the equations are not expanded
    let recursive = if roots.spatial_recursive_only() {
        Some((
            "u' is computed by the articulated-body algorithm, M and f by recursive Newton-Euler",
            "$\\dot u$ is computed by the articulated-body algorithm, $M$ and $f$ by recursive Newton-Euler",
            format!("{} degrees of freedom", model.speeds.len()),
        ))
    } else if roots.recursive_only() {
        Some((
            "M and f are computed by the composite-rigid-body and recursive Newton-Euler algorithms",
            "$M$ and $f$ are computed by the composite-rigid-body and recursive Newton-Euler algorithms",
            format!("{} coordinates", model.coordinates.len()),
        ))
    } else {
        None
    };
    let _ = writeln!(tex, "% Model `{}`: {} ({method})", model.name, model.title);
    if let Some((plain, latex, size)) = &recursive {
        let _ = writeln!(
            text,
            "{plain}\n({size}: too many to expand symbolically); see the generated module.\n"
        );
        let _ = writeln!(
            tex,
            "\\noindent {latex} ({size}: too many to expand symbolically); see the generated module.\n"
        );
    }
    let (ids, labels) = entries(model, roots);
    for (syntax, out) in [(Syntax::Text, &mut text), (Syntax::Latex, &mut tex)] {
        let names = leaf_name(model, syntax);
        let e = emit::emit(&lw.dag, &ids, syntax, &names);
        if syntax == Syntax::Latex
            && e.locals.is_empty()
            && e.roots.is_empty()
            && expanded.is_none()
        {
            // nothing to align (the paragraph above says why)
            continue;
        }
        if syntax == Syntax::Latex {
            let _ = writeln!(out, "\\begin{{aligned}}");
        } else if !e.locals.is_empty() {
            let _ = writeln!(out, "where");
        }
        for st in &e.locals {
            match syntax {
                Syntax::Latex => {
                    let _ = writeln!(out, "{} &= {} \\\\", st.name, st.expr);
                }
                _ => {
                    let _ = writeln!(out, "  {} = {}", st.name, st.expr);
                }
            }
        }
        if syntax == Syntax::Text {
            let _ = writeln!(out);
        }
        for ((t, l), r) in labels.iter().zip(&e.roots) {
            match syntax {
                Syntax::Latex => {
                    let _ = writeln!(out, "{l} &= {r} \\\\");
                }
                _ => {
                    let _ = writeln!(out, "  {t} = {r}");
                }
            }
        }
        if let Some((lx, rx)) = expanded {
            let (xids, _) = entries(model, rx);
            if syntax == Syntax::Text {
                let _ = writeln!(out, "\nFully substituted:");
            }
            for (id, (t, l)) in xids.iter().zip(&labels) {
                let full = emit::inline(&lx.dag, *id, syntax, &names);
                match syntax {
                    Syntax::Latex => {
                        let _ = writeln!(out, "{l} &= {full} \\\\");
                    }
                    _ => {
                        let _ = writeln!(out, "  {t} = {full}");
                    }
                }
            }
        }
        if syntax == Syntax::Latex {
            let _ = writeln!(out, "\\end{{aligned}}");
        }
    }
    (text, tex)
}
