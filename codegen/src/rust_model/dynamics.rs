//! Mass matrix, forcing, accelerations (dense by `L D L^T`, recursive, or the recursions
//! alone for large models) and the state derivative.

use super::{body, muscles, Ctx};
use crate::lower::Lowerer;
use crate::rust_model::Roots;
use linkage_spec::ir;
use std::fmt::Write;

/// Mass matrix and forcing, accelerations and the state derivative.
pub(super) fn dynamics(w: &mut String, cx: &Ctx) {
    let model = cx.model;
    let lw = cx.lw;
    let roots = cx.roots;
    let n = cx.n;
    let has_m = cx.has_m;
    let fmp = cx.fmp;
    let attrs = cx.attrs;
    let m_body = &cx.m_body;
    let f_body = &cx.f_body;
    let mf_body = &cx.mf_body;
    let mf = &cx.mf;
    let muscle_idx = &cx.muscle_idx;
    if roots.spatial_recursive_only() {
        // too large for the symbolic forms: the recursive inverse dynamics
        spatial_mass_forcing(w, model, lw, roots, attrs);
    } else if roots.recursive_only() {
        // too large for the symbolic forms: the recursions, unrolled for the tree
        large_mass_forcing(w, model, lw, roots, attrs);
    } else {
        let _ = writeln!(w, "/// Mass matrix `M(q)` of `M q'' = f`.\n{attrs}\npub fn mass_matrix(__p: &Params, __q: &[f64; NQ]) -> SMatrix<f64, NV, NV> {{");
        let _ = writeln!(
            w,
            "    let mut __m = SMatrix::<f64, NV, NV>::zeros();\n{m_body}    __m\n}}\n"
        );
        let _ = writeln!(
            w,
            "/// Forcing vector `f(q, u, inputs)` of `M q'' = f` (applied, gravity, velocity-product{} terms).\n{attrs}\npub fn forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]{fmp}) -> SVector<f64, NV> {{",
            if has_m { " and muscle" } else { "" }
        );
        let _ = writeln!(
            w,
            "    let mut __f = SVector::<f64, NV>::zeros();\n{f_body}    __f\n}}\n"
        );
        let _ = writeln!(
            w,
            "/// Mass matrix and forcing together, sharing their subexpressions.\n{attrs}\npub fn mass_matrix_and_forcing(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]{fmp}) -> (SMatrix<f64, NV, NV>, SVector<f64, NV>) {{"
        );
        let _ = writeln!(w, "    let mut __m = SMatrix::<f64, NV, NV>::zeros();\n    let mut __f = SVector::<f64, NV>::zeros();\n{mf_body}    (__m, __f)\n}}\n");
    }
    let _ = writeln!(
        w,
        r#"/// Generalized accelerations `q''` by `L D L^T` factorisation of `M` (no symbolic inverse).
pub fn accelerations_dense(p: &Params, q: &[f64; NQ], u: &[f64; NV], inputs: &[f64; NI]{fm_a}) -> Result<SVector<f64, NV>, ModelError> {{
    let (m, f) = mass_matrix_and_forcing(p, q, u, inputs{fm_c});
    match ::biomotion_runtime::ldlt::Ldlt::factor(&m) {{
        Some(c) => Ok(c.solve(&f)),
        None => Err(ModelError::SingularMassMatrix {{ q: q.to_vec() }}),
    }}
}}

/// Positions and speeds `(q, u)` of a state `[q, u, ..]`.
pub fn split_state(x: &[f64]) -> ([f64; NQ], [f64; NV]) {{
    let mut q = [0.0; NQ];
    let mut u = [0.0; NV];
    q.copy_from_slice(&x[..NQ]);
    u.copy_from_slice(&x[NQ..NX]);
    (q, u)
}}
"#,
        fm_a = if has_m { ", fm: &[f64; NM]" } else { "" },
        fm_c = if has_m { ", fm" } else { "" },
    );
    // --- the recursive form, and which one `accelerations` uses ---------------------------
    let (_, applied) = body(
        lw,
        model,
        &roots.applied,
        &(0..cx.nv)
            .map(|k| format!("__tau[{k}]"))
            .collect::<Vec<_>>(),
    );
    let dense_cost = crate::recursive::predicted_dense_ops(model, mf.ops);
    let (recursive, rec_cost) = if roots.accelerations.is_empty() {
        (
            crate::recursive::emit(
                model,
                lw,
                roots,
                "#[allow(non_snake_case, unused_variables, unused_mut, clippy::all)]",
            ),
            crate::recursive::predicted_ops(model, applied.ops),
        )
    } else {
        // spatial: the articulated-body algorithm unrolled on the tape
        let targets: Vec<String> = (0..cx.nv).map(|k| format!("__a[{k}]")).collect();
        let (b, e) = body(lw, model, &roots.accelerations, &targets);
        let text = format!(
            "/// Generalized accelerations `u'` by the articulated-body algorithm, unrolled for\n/// this tree (spatial vectors in each body's frame; `spatial_recursive.rs` of the\n/// generator).  Equal to [`accelerations_dense`] up to rounding.\n{}\npub fn accelerations_recursive(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]{}) -> Result<SVector<f64, NV>, ModelError> {{\n    let mut __a = SVector::<f64, NV>::zeros();\n{b}    if __a.iter().all(|v| v.is_finite()) {{\n        Ok(__a)\n    }} else {{\n        Err(ModelError::SingularMassMatrix {{ q: __q.to_vec() }})\n    }}\n}}\n",
            "#[allow(non_snake_case, unused_variables, unused_mut, clippy::all)]",
            cx.fmp
        );
        // a quarter more than its operations for the divisions and the serial passes:
        // a guess against the dense form's L D L^T estimate, not fitted like the planar one
        (Some(text), e.ops + e.ops / 4)
    };
    let (chosen, why) = match (model.simulate.formulation.as_str(), recursive.is_some()) {
        (_, true) if roots.recursive_only() => ("recursive", format!("{n} coordinates: too many for the symbolic mass matrix, which would cost more to build and run than the recursion")),
        ("dense", _) => ("dense", "declared `formulation: dense`".to_string()),
        ("recursive", true) => ("recursive", "declared `formulation: recursive`".to_string()),
        ("recursive", false) => ("dense", "`formulation: recursive` declared, but the recursive form covers revolute and prismatic joints without muscles only".to_string()),
        (_, true) if rec_cost < dense_cost => ("recursive", format!("predicted {rec_cost} operations against {dense_cost} for the dense form")),
        (_, true) => ("dense", format!("predicted {dense_cost} operations against {rec_cost} for the recursive form")),
        (_, false) => ("dense", "the recursive form covers revolute and prismatic joints without muscles only".to_string()),
    };
    if let Some(r) = &recursive {
        w.push_str(r);
    }
    let _ = writeln!(
        w,
        "/// How [`accelerations`] computes `q''`: {chosen} ({why}).\npub const FORMULATION: &str = {chosen:?};\n\n/// Generalized accelerations `q''` (the {chosen} form: {why}).\npub fn accelerations(p: &Params, q: &[f64; NQ], u: &[f64; NV], inputs: &[f64; NI]{}) -> Result<SVector<f64, NV>, ModelError> {{\n    accelerations_{chosen}(p, q, u, inputs{})\n}}\n",
        if has_m { ", fm: &[f64; NM]" } else { "" },
        if has_m { ", fm" } else { "" },
    );
    let rates = coordinate_rates(w, cx);
    if has_m {
        muscles::muscle_functions(w, model, lw, roots, muscle_idx);
    } else {
        let (doc, qd) = if rates {
            ("q' = N(q) u", "coordinate_rates(p, &q, &u)")
        } else {
            ("q' = u", "u")
        };
        let _ = writeln!(
            w,
            r#"/// First-order state derivative (chapter eqs. 9-11): `[{doc}, u' = accelerations]`.
pub fn state_derivative(p: &Params, x: &[f64; NX], inputs: &[f64; NI]) -> Result<[f64; NX], ModelError> {{
    let (q, u) = split_state(x);
    let a = accelerations(p, &q, &u, inputs)?;
    let mut dx = [0.0; NX];
    dx[..NQ].copy_from_slice(&{qd});
    dx[NQ..].copy_from_slice(a.as_slice());
    Ok(dx)
}}
"#
        );
    }
}

/// `coordinate_rates`, the kinematic equations `q' = N(q) u`, for models whose
/// coordinates include quaternions; returns whether it was emitted.
fn coordinate_rates(w: &mut String, cx: &Ctx) -> bool {
    let roots = cx.roots;
    if roots.coordinate_rates.is_empty() {
        return false;
    }
    let targets: Vec<String> = (0..cx.n).map(|k| format!("__qd[{k}]")).collect();
    let (b, _) = body(cx.lw, cx.model, &roots.coordinate_rates, &targets);
    let _ = writeln!(
        w,
        "/// The kinematic equations `q' = N(q) u`: a coordinate's rate is its speed, a\n/// quaternion's is `q (x) [0, omega] / 2` (omega in the child frame).\n{}\npub fn coordinate_rates(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV]) -> [f64; NQ] {{\n    let mut __qd = [0.0; NQ];\n{b}    __qd\n}}\n",
        cx.attrs
    );
    true
}

/// `mass_matrix`, `forcing` and `mass_matrix_and_forcing` of a model too large for
/// the symbolic forms: the composite-rigid-body algorithm and recursive Newton-Euler
/// ([`crate::recursive::emit_mass_forcing`]), with the loads' generalized forces.
fn large_mass_forcing(w: &mut String, model: &ir::Model, lw: &Lowerer, roots: &Roots, attrs: &str) {
    let n = model.coordinates.len();
    let recursions = crate::recursive::emit_mass_forcing(
        model,
        "#[allow(non_snake_case, unused_variables, unused_mut, clippy::all)]",
    )
    .expect("large models are derived this way only when the recursions cover them");
    w.push_str(&recursions);
    let targets: Vec<String> = (0..n).map(|k| format!("__f[{k}]")).collect();
    let (applied, _) = body(lw, model, &roots.applied, &targets);
    let _ = writeln!(w, "/// Generalized forces of the loads (virtual work), without gravity.\n{attrs}\npub fn applied_forces(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]) -> SVector<f64, NV> {{\n    let mut __f = SVector::<f64, NV>::zeros();\n{applied}    __f\n}}\n");
    let _ = writeln!(w, "/// Mass matrix `M(q)` of `M q'' = f` ({n} coordinates: by the composite-rigid-body algorithm).\npub fn mass_matrix(p: &Params, q: &[f64; NQ]) -> SMatrix<f64, NV, NV> {{\n    mass_matrix_recursive(p, q)\n}}\n");
    let _ = writeln!(w, "/// Forcing vector `f(q, u, inputs)` of `M q'' = f`: the loads' generalized forces less\n/// the gravity and velocity-product terms (recursive Newton-Euler).\npub fn forcing(p: &Params, q: &[f64; NQ], u: &[f64; NV], inputs: &[f64; NI]) -> SVector<f64, NV> {{\n    applied_forces(p, q, u, inputs) - bias_forces_recursive(p, q, u)\n}}\n");
    let _ = writeln!(w, "/// Mass matrix and forcing together.\npub fn mass_matrix_and_forcing(p: &Params, q: &[f64; NQ], u: &[f64; NV], inputs: &[f64; NI]) -> (SMatrix<f64, NV, NV>, SVector<f64, NV>) {{\n    (mass_matrix(p, q), forcing(p, q, u, inputs))\n}}\n");
}

/// `mass_matrix`, `forcing` and `mass_matrix_and_forcing` of a spatial model too large
/// for the symbolic forms, from the recursive Newton-Euler inverse dynamics
/// `tau(q, u, a) = M(q) a + b(q, u)`: `M e_k = tau(q, 0, e_k) - tau(q, 0, 0)`, and
/// `f = Q - tau(q, u, 0)`.
fn spatial_mass_forcing(
    w: &mut String,
    model: &ir::Model,
    lw: &Lowerer,
    roots: &Roots,
    attrs: &str,
) {
    let nv = model.speeds.len();
    let targets: Vec<String> = (0..nv).map(|k| format!("__tau[{k}]")).collect();
    let (id, _) = body(lw, model, &roots.inverse_dynamics, &targets);
    let _ = writeln!(w, "/// The generalized forces `M(q) a + b(q, u)` that give the speeds the rates `a`\n/// (recursive Newton-Euler, unrolled for this tree; gravity included, loads not).\n{attrs}\npub fn inverse_dynamics(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __a: &[f64; NV]) -> SVector<f64, NV> {{\n    let mut __tau = SVector::<f64, NV>::zeros();\n{id}    __tau\n}}\n");
    let (applied, _) = body(
        lw,
        model,
        &roots.applied,
        &(0..nv).map(|k| format!("__f[{k}]")).collect::<Vec<_>>(),
    );
    let _ = writeln!(w, "/// Generalized forces of the loads (virtual work), without gravity.\n{attrs}\npub fn applied_forces(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __inputs: &[f64; NI]) -> SVector<f64, NV> {{\n    let mut __f = SVector::<f64, NV>::zeros();\n{applied}    __f\n}}\n");
    let _ = writeln!(w, "/// Mass matrix `M(q)` ({nv} speeds: column by column from the recursive inverse dynamics).\npub fn mass_matrix(p: &Params, q: &[f64; NQ]) -> SMatrix<f64, NV, NV> {{\n    let zero = [0.0; NV];\n    let b = inverse_dynamics(p, q, &zero, &zero);\n    let mut m = SMatrix::<f64, NV, NV>::zeros();\n    for k in 0..NV {{\n        let mut e = [0.0; NV];\n        e[k] = 1.0;\n        m.set_column(k, &(inverse_dynamics(p, q, &zero, &e) - b));\n    }}\n    m\n}}\n");
    let _ = writeln!(w, "/// Forcing vector `f(q, u, inputs)` of `M u' = f`: the loads' generalized forces less\n/// the gravity and velocity-product terms (recursive Newton-Euler at `u' = 0`).\npub fn forcing(p: &Params, q: &[f64; NQ], u: &[f64; NV], inputs: &[f64; NI]) -> SVector<f64, NV> {{\n    applied_forces(p, q, u, inputs) - inverse_dynamics(p, q, u, &[0.0; NV])\n}}\n");
    let _ = writeln!(w, "/// Mass matrix and forcing together.\npub fn mass_matrix_and_forcing(p: &Params, q: &[f64; NQ], u: &[f64; NV], inputs: &[f64; NI]) -> (SMatrix<f64, NV, NV>, SVector<f64, NV>) {{\n    (mass_matrix(p, q), forcing(p, q, u, inputs))\n}}\n");
}
