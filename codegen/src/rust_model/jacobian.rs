//! The Jacobian of the state derivative from the inverse dynamics' partials.

use super::{body, Ctx};
use crate::dag::NodeId;
use linkage_spec::ir;
use std::fmt::Write;

/// `inverse_dynamics_partials` and `jacobian` (models with a symbolic Jacobian); returns its operations.
pub(super) fn jacobian(w: &mut String, cx: &Ctx) -> usize {
    let model = cx.model;
    let lw = cx.lw;
    let roots = cx.roots;
    let has_jac = cx.has_jac;
    let attrs = cx.attrs;
    let m_roots = &cx.m_roots;
    let m_targets = &cx.m_targets;
    let fmp = cx.fmp;
    let mut ops_jac = 0;
    if has_jac && !roots.rnea_terms.is_empty() {
        ops_jac = analytic_partials(w, cx);
    } else if has_jac {
        let mut jr = Vec::new();
        let mut jt = Vec::new();
        for (j, row) in roots.dtau_dq.iter().enumerate() {
            for (l, &id) in row.iter().enumerate() {
                jr.push(id);
                jt.push(format!("__rows[{j}][{l}]"));
            }
        }
        for (j, row) in roots.dtau_du.iter().enumerate() {
            for (l, &id) in row.iter().enumerate() {
                jr.push(id);
                jt.push(format!("__rows[{j}][NQ + {l}]"));
            }
        }
        let all: Vec<NodeId> = m_roots.iter().copied().chain(jr).collect();
        let targets: Vec<String> = m_targets.iter().cloned().chain(jt).collect();
        let (jb, je) = body(lw, model, &all, &targets);
        ops_jac = je.ops;
        let _ = writeln!(
            w,
            "/// Mass matrix and the partial derivatives of the inverse dynamics `tau = M(q) a - f(q, u)`\n/// with respect to `q` and `u`, at acceleration `a` (derived symbolically), into `__m`\n/// and the rows of `__rows` (`d tau_i/d q`, then `d tau_i/d u`).\n{attrs}\npub fn inverse_dynamics_partials_rows(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __a: &[f64; NV], __inputs: &[f64; NI]{fmp}, __m: &mut SMatrix<f64, NV, NV>, __rows: &mut [[f64; NX]; NV]) {{\n{jb}}}\n"
        );
    }
    let rates_arg = if roots.coordinate_rates.is_empty() {
        "None"
    } else {
        "Some((&rq, &ru))"
    };
    let rates_eval = if roots.coordinate_rates.is_empty() {
        ""
    } else {
        "let (rq, ru) = coordinate_rates_partials(p, &q, &u);\n    "
    };
    // where q' = u the lengths' partials are the moment arms negated: not the paths again
    let length_dq = if model.minimal_coordinates() {
        "let dl: [[f64; NQ]; NM] = ::core::array::from_fn(|i| ::core::array::from_fn(|k| -arms[i][k]));"
    } else {
        "let dl = length_partials(t, p, &q, inputs);"
    };
    let analytic = !roots.rnea_terms.is_empty();
    let (partials, finish) = partials_and_finish(analytic, false, rates_arg);
    let (partials_muscles, finish_muscles) = partials_and_finish(analytic, true, rates_arg);
    if has_jac && cx.has_m {
        let _ = writeln!(
            w,
            r#"/// Jacobian of the state derivative with respect to the state, muscle states included:
/// the skeleton's `d q''/d x = -M^-1 d tau/d x` at the muscle forces, composed with the
/// muscle equations' partials (the forces through the lengths `L(q)` and the muscle
/// states, the muscle states' rates likewise) by the runtime's `state_jacobian`.
pub fn jacobian(p: &Params, t: f64, x: &[f64; NS], inputs: &[f64; NI]) -> Result<SMatrix<f64, NS, NS>, ModelError> {{
    let mut jac = SMatrix::<f64, NS, NS>::zeros();
    jacobian_into(p, t, x, inputs, jac.as_mut_slice())?;
    Ok(jac)
}}

/// [`jacobian`] into `out` (`NS x NS`, column-major).
pub fn jacobian_into(p: &Params, t: f64, x: &[f64; NS], inputs: &[f64; NI], out: &mut [f64]) -> Result<(), ModelError> {{
    let (q, u) = split_state(x);
    let l = muscle_lengths(t, p, &q, inputs);
    let e = excitations(t, p, inputs);
    let mut xm = [0.0; NMS];
    xm.copy_from_slice(&x[NX..]);
    let vr = muscle_roots(p, &l, &xm, &e)?;
    let (fm, _, local) = muscle_dynamics_partials(p, &l, &xm, &e, &vr);
    {partials_muscles}
    let arms = moment_arms(t, p, &q, inputs);
    {length_dq}
    {rates_eval}let muscles = ::biomotion_runtime::state_jacobian::MusclePartials {{ arms: &arms, length_dq: &dl, local: &local, states: &MUSCLE_STATES }};
    {finish_muscles}
}}

/// Mass matrix and the partial derivatives of the inverse dynamics `tau = M(q) a - f(q, u)`
/// with respect to `q` and `u`, at acceleration `a` and muscle forces `fm`.
pub fn inverse_dynamics_partials(p: &Params, q: &[f64; NQ], u: &[f64; NV], a: &[f64; NV], inputs: &[f64; NI], fm: &[f64; NM]) -> (SMatrix<f64, NV, NV>, SMatrix<f64, NV, NQ>, SMatrix<f64, NV, NV>) {{
    let mut m = SMatrix::<f64, NV, NV>::zeros();
    let mut rows = [[0.0; NX]; NV];
    inverse_dynamics_partials_rows(p, q, u, a, inputs, fm, &mut m, &mut rows);
    let dq = SMatrix::<f64, NV, NQ>::from_fn(|i, c| rows[i][c]);
    let du = SMatrix::<f64, NV, NV>::from_fn(|i, c| rows[i][NQ + c]);
    (m, dq, du)
}}
"#
        );
    } else if has_jac {
        let _ = writeln!(
            w,
            r#"/// Jacobian of the state derivative with respect to the state: with `q'' = M^-1 f`,
/// `d q''/d x = -M^-1 d tau/d x` at `a = q''`.
pub fn jacobian(p: &Params, x: &[f64; NX], inputs: &[f64; NI]) -> Result<SMatrix<f64, NX, NX>, ModelError> {{
    let mut jac = SMatrix::<f64, NX, NX>::zeros();
    jacobian_into(p, x, inputs, jac.as_mut_slice())?;
    Ok(jac)
}}

/// [`jacobian`] into `out` (`NX x NX`, column-major).
pub fn jacobian_into(p: &Params, x: &[f64; NX], inputs: &[f64; NI], out: &mut [f64]) -> Result<(), ModelError> {{
    let (q, u) = split_state(x);
    {partials}
    {rates_eval}{finish}
}}

/// Mass matrix and the partial derivatives of the inverse dynamics `tau = M(q) a - f(q, u)`
/// with respect to `q` and `u`, at acceleration `a`.
pub fn inverse_dynamics_partials(p: &Params, q: &[f64; NQ], u: &[f64; NV], a: &[f64; NV], inputs: &[f64; NI]) -> (SMatrix<f64, NV, NV>, SMatrix<f64, NV, NQ>, SMatrix<f64, NV, NV>) {{
    let mut m = SMatrix::<f64, NV, NV>::zeros();
    let mut rows = [[0.0; NX]; NV];
    inverse_dynamics_partials_rows(p, q, u, a, inputs, &mut m, &mut rows);
    let dq = SMatrix::<f64, NV, NQ>::from_fn(|i, c| rows[i][c]);
    let du = SMatrix::<f64, NV, NV>::from_fn(|i, c| rows[i][NQ + c]);
    (m, dq, du)
}}
"#
        );
    }
    if has_jac {
        if !roots.coordinate_rates.is_empty() {
            let mut rr = Vec::new();
            let mut rt = Vec::new();
            for (m, name) in [(&roots.rates_dq, "__rq"), (&roots.rates_du, "__ru")] {
                for (j, row) in m.iter().enumerate() {
                    for (l, &id) in row.iter().enumerate() {
                        rr.push(id);
                        rt.push(format!("{name}[({j}, {l})]"));
                    }
                }
            }
            let (rb, re) = body(lw, model, &rr, &rt);
            ops_jac += re.ops;
            let _ = writeln!(
                w,
                "/// The partial derivatives of the kinematic equations `q' = N(q) u` with respect to\n/// `q` and `u`.\n{attrs}\npub fn coordinate_rates_partials(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> (SMatrix<f64, NQ, NQ>, SMatrix<f64, NQ, NV>) {{\n    let mut __rq = SMatrix::<f64, NQ, NQ>::zeros();\n    let mut __ru = SMatrix::<f64, NQ, NV>::zeros();\n{rb}    (__rq, __ru)\n}}\n"
            );
        }
    }
    ops_jac
}

/// The Jacobian's partials and its last call, with or without the muscle forces: the
/// analytical derivatives solve the accelerations with the mass matrix they assemble and
/// the Jacobian reuses its factor; the forward-mode partials take the accelerations from
/// the model's own solve.
fn partials_and_finish(analytic: bool, muscles: bool, rates_arg: &str) -> (String, String) {
    let alloc = "let mut m = SMatrix::<f64, NV, NV>::zeros();\n    let mut rows = [[0.0; NX]; NV];";
    let (fm, rows, extra) = if muscles {
        (", &fm", "&rows", ", &muscles")
    } else {
        ("", "&mut rows", "")
    };
    let (jacobian, generics) = if muscles {
        ("state_jacobian_with_muscles_into", "::<NQ, NV, NX, NS, NM>")
    } else {
        ("state_jacobian_into", "")
    };
    if analytic {
        let generics = if muscles { generics } else { "::<NQ, NV, NX>" };
        (
            format!("{alloc}\n    let mut chol = ::biomotion_runtime::ldlt::Ldlt::zeroed();\n    inverse_dynamics_partials_at_rates(p, &q, &u, inputs{fm}, &mut m, &mut chol, &mut rows)?;"),
            format!("::biomotion_runtime::state_jacobian::factored_{jacobian}{generics}(&chol, {rows}, {rates_arg}{extra}, out);\n    Ok(())"),
        )
    } else {
        (
            format!("let a = accelerations(p, &q, &u, inputs{fm})?;\n    let mut a_arr = [0.0; NV];\n    a_arr.copy_from_slice(a.as_slice());\n    {alloc}\n    inverse_dynamics_partials_rows(p, &q, &u, &a_arr, inputs{fm}, &mut m, &mut rows);"),
            format!("::biomotion_runtime::state_jacobian::{jacobian}{generics}(&q, &m, {rows}, {rates_arg}{extra}, out)"),
        )
    }
}

/// Each speed's joint.
fn speed_joints(model: &ir::Model) -> Vec<usize> {
    let mut joint_of = vec![0; model.speeds.len()];
    for (j, joint) in model.joints.iter().enumerate() {
        for &s in &joint.speeds {
            joint_of[s] = j;
        }
    }
    joint_of
}

/// For each pair of speeds `(i, j)`: 1 where `j`'s joint is `i`'s or one of its
/// ancestors, 2 where `i`'s joint is an ancestor of `j`'s, 0 where neither (other
/// branches) -- which formula of the analytical derivatives gives the entry.
fn speed_tree(model: &ir::Model) -> Vec<Vec<u8>> {
    let nv = model.speeds.len();
    let seg_joint = model.segment_joint();
    let joint_of = speed_joints(model);
    // is joint a an ancestor of joint b, or b itself
    let supports = |a: usize, b: usize| {
        let mut k = Some(b);
        while let Some(j) = k {
            if j == a {
                return true;
            }
            k = model.joints[j].parent.map(|p| seg_joint[p]);
        }
        false
    };
    (0..nv)
        .map(|i| {
            (0..nv)
                .map(|j| {
                    let (ji, jj) = (joint_of[i], joint_of[j]);
                    if supports(jj, ji) {
                        1
                    } else if supports(ji, jj) {
                        2
                    } else {
                        0
                    }
                })
                .collect()
        })
        .collect()
}

/// Each speed's parent speed (the speed of the nearest joint above its own that has one;
/// `None` at the ground) and the speeds ordered parents first: the analytical
/// derivatives' trees have one speed per moving joint (`spatial_derivatives::derive`).
fn speed_parents(model: &ir::Model) -> (Vec<Option<usize>>, Vec<usize>) {
    let nv = model.speeds.len();
    let seg_joint = model.segment_joint();
    let joint_of = speed_joints(model);
    let parent: Vec<Option<usize>> = (0..nv)
        .map(|i| {
            let mut k = model.joints[joint_of[i]].parent.map(|p| seg_joint[p]);
            while let Some(j) = k {
                if let Some(&s) = model.joints[j].speeds.first() {
                    return Some(s);
                }
                k = model.joints[j].parent.map(|p| seg_joint[p]);
            }
            None
        })
        .collect();
    let depth = |mut i: usize| {
        let mut d = 0;
        while let Some(p) = parent[i] {
            d += 1;
            i = p;
        }
        d
    };
    let mut order: Vec<usize> = (0..nv).collect();
    order.sort_by_key(|&i| (depth(i), i));
    (parent, order)
}

/// `inverse_dynamics_partials` from the analytical derivatives' per-speed terms
/// (`spatial_derivatives.rs`), made at zero accelerations and completed by the runtime;
/// returns its operations.
fn analytic_partials(w: &mut String, cx: &Ctx) -> usize {
    let (model, lw, roots, attrs) = (cx.model, cx.lw, cx.roots, cx.attrs);
    let mut ids = Vec::new();
    let mut targets = Vec::new();
    for (sp, col) in roots.rnea_terms.iter().enumerate() {
        for (c, &id) in col.iter().enumerate() {
            ids.push(id);
            targets.push(format!("__rt[{c}][{sp}]"));
        }
    }
    for (sp, &id) in roots.rnea_applied.iter().enumerate() {
        ids.push(id);
        targets.push(format!("__applied[{sp}]"));
    }
    for (offset, m) in [("", &roots.applied_dq), ("NQ + ", &roots.applied_du)] {
        for (j, row) in m.iter().enumerate() {
            for (l, &id) in row.iter().enumerate() {
                ids.push(id);
                targets.push(format!("__rows[{j}][{offset}{l}]"));
            }
        }
    }
    let (b, e) = body(lw, model, &ids, &targets);
    let tree = speed_tree(model);
    // every joint's speeds after its ancestors'
    let ordered = (0..tree.len()).all(|i| {
        (0..tree.len()).all(|j| match tree[i][j] {
            1 => j <= i,
            2 => j > i,
            _ => true,
        })
    });
    let tree: Vec<String> = tree
        .iter()
        .map(|row| {
            let r: Vec<String> = row.iter().map(|x| x.to_string()).collect();
            format!("    [{}],", r.join(", "))
        })
        .collect();
    let (parent, order) = speed_parents(model);
    let parent: Vec<String> = parent
        .iter()
        .map(|p| match p {
            Some(p) => p.to_string(),
            None => "NO_PARENT".into(),
        })
        .collect();
    let order: Vec<String> = order.iter().map(|i| i.to_string()).collect();
    let k = crate::spatial_derivatives::RNEA_TERMS;
    let layout: Vec<String> = crate::spatial_derivatives::TERMS
        .iter()
        .map(|(name, len)| format!("{name} ({len})"))
        .collect();
    let fm = if cx.fmp.is_empty() { "" } else { ", __fm" };
    let _ = writeln!(
        w,
        "/// Which formula gives each pair of speeds' entry of the analytical derivatives: 1\n/// where the column's joint is the row's or an ancestor of it, 2 where the row's joint\n/// is an ancestor of the column's, 0 for other branches.\npub const SPEED_TREE: [[u8; NV]; NV] = [\n{}\n];\n",
        tree.join("\n")
    );
    let _ = writeln!(
        w,
        "/// The speeds' tree for the runtime's pairing and its correction for the accelerations:\n/// each speed's parent speed, and the speeds parents first.\npub const SPEEDS: ::biomotion_runtime::rnea_derivatives::SpeedTree<NV> = {{\n    use ::biomotion_runtime::rnea_derivatives::NO_PARENT;\n    ::biomotion_runtime::rnea_derivatives::SpeedTree {{\n        relation: SPEED_TREE,\n        parent: [{}],\n        order: [{}],\n        ordered: {ordered},\n    }}\n}};\n",
        parent.join(", "),
        order.join(", "),
    );
    let _ = writeln!(
        w,
        "/// What the analytical derivatives of recursive Newton-Euler (Carpentier and Mansard\n/// 2018) need of the kinematics, at zero accelerations: {k} terms per speed in ground\n/// coordinates ({}) into `__rt`, the loads' generalized forces `Q` into `__applied` and\n/// their own partials into `__rows`.\n{attrs}\npub fn inverse_dynamics_terms(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]{fmp}, __rt: &mut ::biomotion_runtime::rnea_derivatives::Terms<NV>, __applied: &mut [f64; NV], __rows: &mut [[f64; NX]; NV]) {{\n    const _: () = assert!(::biomotion_runtime::rnea_derivatives::RNEA_TERMS == {k});\n{b}}}\n",
        layout.join(", "),
        fmp = cx.fmp,
    );
    let _ = writeln!(
        w,
        "/// Mass matrix and the partial derivatives of the inverse dynamics `tau = M(q) a - f`\n/// with respect to `q` and `u`, at acceleration `a`: [`inverse_dynamics_terms`], whose\n/// dynamics, correction for `a` and pairs the runtime makes.\npub fn inverse_dynamics_partials_rows(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __a: &[f64; NV], __inputs: &[f64; NI]{fmp}, __m: &mut SMatrix<f64, NV, NV>, __rows: &mut [[f64; NX]; NV]) {{\n    let mut __rt = [[0.0; NV]; ::biomotion_runtime::rnea_derivatives::RNEA_WORK];\n    let mut __applied = [0.0; NV];\n    inverse_dynamics_terms(__p, __q, __u, __inputs{fm}, &mut __rt, &mut __applied, __rows);\n    ::biomotion_runtime::rnea_derivatives::partials_at(&mut __rt, &SPEEDS, __a, __m, __rows);\n}}\n\n/// [`inverse_dynamics_partials_rows`] at the model's own accelerations, solved with the\n/// mass matrix's factor, which it leaves in `__chol` for the Jacobian's solve.\npub fn inverse_dynamics_partials_at_rates(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]{fmp}, __m: &mut SMatrix<f64, NV, NV>, __chol: &mut ::biomotion_runtime::ldlt::Ldlt<NV>, __rows: &mut [[f64; NX]; NV]) -> Result<(), ModelError> {{\n    let mut __rt = [[0.0; NV]; ::biomotion_runtime::rnea_derivatives::RNEA_WORK];\n    let mut __applied = [0.0; NV];\n    inverse_dynamics_terms(__p, __q, __u, __inputs{fm}, &mut __rt, &mut __applied, __rows);\n    ::biomotion_runtime::rnea_derivatives::partials_at_own_rates(__q, &mut __rt, &SPEEDS, &__applied, __m, __chol, __rows)\n}}\n",
        fmp = cx.fmp,
    );
    e.ops
}
