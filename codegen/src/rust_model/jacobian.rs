//! The Jacobian of the state derivative from the inverse dynamics' partials.

use super::{body, Ctx};
use crate::dag::NodeId;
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
    let mut ops_jac = 0;
    if has_jac {
        let mut jr = Vec::new();
        let mut jt = Vec::new();
        for (j, row) in roots.dtau_dq.iter().enumerate() {
            for (l, &id) in row.iter().enumerate() {
                jr.push(id);
                jt.push(format!("__dq[({j}, {l})]"));
            }
        }
        for (j, row) in roots.dtau_du.iter().enumerate() {
            for (l, &id) in row.iter().enumerate() {
                jr.push(id);
                jt.push(format!("__du[({j}, {l})]"));
            }
        }
        let all: Vec<NodeId> = m_roots.iter().copied().chain(jr).collect();
        let targets: Vec<String> = m_targets.iter().cloned().chain(jt).collect();
        let (jb, je) = body(lw, model, &all, &targets);
        ops_jac = je.ops;
        let _ = writeln!(
            w,
            "/// Mass matrix and the partial derivatives of the inverse dynamics `tau = M(q) a - f(q, u)`\n/// with respect to `q` and `u`, at acceleration `a` (derived symbolically).\n{attrs}\npub fn inverse_dynamics_partials(__p: &Params, __q: &[f64; NQ], __u: &[f64; NV], __a: &[f64; NV], __inputs: &[f64; NI]) -> (SMatrix<f64, NV, NV>, SMatrix<f64, NV, NQ>, SMatrix<f64, NV, NV>) {{"
        );
        let _ = writeln!(
            w,
            "    let mut __m = SMatrix::<f64, NV, NV>::zeros();\n    let mut __dq = SMatrix::<f64, NV, NQ>::zeros();\n    let mut __du = SMatrix::<f64, NV, NV>::zeros();\n{jb}    (__m, __dq, __du)\n}}\n"
        );
        let _ = writeln!(
            w,
            r#"/// Jacobian of the state derivative with respect to the state: with `q'' = M^-1 f`,
/// `d q''/d x = -M^-1 d tau/d x` at `a = q''`.
pub fn jacobian(p: &Params, x: &[f64; NX], inputs: &[f64; NI]) -> Result<SMatrix<f64, NX, NX>, ModelError> {{
    let (q, u) = split_state(x);
    let a = accelerations(p, &q, &u, inputs)?;
    let mut a_arr = [0.0; NV];
    a_arr.copy_from_slice(a.as_slice());
    let (m, dq, du) = inverse_dynamics_partials(p, &q, &u, &a_arr, inputs);
    let chol = ::biomotion_runtime::ldlt::Ldlt::factor(&m).ok_or_else(|| ModelError::SingularMassMatrix {{ q: q.to_vec() }})?;
    let mut jac = SMatrix::<f64, NX, NX>::zeros();
    {kinematic}
    jac.fixed_view_mut::<NV, NQ>(NQ, 0).copy_from(&dq);
    jac.fixed_view_mut::<NV, NV>(NQ, NQ).copy_from(&du);
    // the lower half of each (column-major, so contiguous) column becomes -M^-1 of itself
    for col in jac.as_mut_slice().chunks_exact_mut(NX) {{
        let lower = &mut col[NQ..];
        chol.solve_in_place(lower);
        for v in lower.iter_mut() {{
            *v = -*v;
        }}
    }}
    Ok(jac)
}}
"#,
            kinematic = if roots.coordinate_rates.is_empty() {
                "// q' = u
    for i in 0..NQ {
        jac[(i, NQ + i)] = 1.0;
    }"
            } else {
                "// q' = N(q) u
    let (rq, ru) = coordinate_rates_partials(p, &q, &u);
    jac.fixed_view_mut::<NQ, NQ>(0, 0).copy_from(&rq);
    jac.fixed_view_mut::<NQ, NV>(0, NQ).copy_from(&ru);"
            }
        );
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
