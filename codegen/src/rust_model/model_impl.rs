//! `impl biomotion_runtime::Model` for the generated `Model`: the runtime's `impl_model!`
//! with the methods that differ between models (the shared ones are the macro's).

use super::Ctx;
use std::fmt::Write;

/// The `Model` struct and its runtime trait implementation.
pub(super) fn model_impl(w: &mut String, cx: &Ctx) {
    let has_m = cx.has_m;
    let has_jac = cx.has_jac;
    let fma = cx.fma;
    let jac_impl = if has_jac && has_m {
        "// resizing to the same shape still copies the matrix\n        if jac.shape() != (NS, NS) {\n            jac.resize_mut(NS, NS, 0.0);\n        }\n        jacobian_into(&self.params, _t, &x, &i, jac.as_mut_slice())?;\n        Ok(true)"
    } else if has_jac {
        "// resizing to the same shape still copies the matrix\n        if jac.shape() != (NX, NX) {\n            jac.resize_mut(NX, NX, 0.0);\n        }\n        jacobian_into(&self.params, &x, &i, jac.as_mut_slice())?;\n        Ok(true)"
    } else {
        "let _ = (x, i, jac);\n        Ok(false)"
    };
    let _ = writeln!(
        w,
        r#"// the methods every model shares come from the runtime's `impl_model!`
::biomotion_runtime::impl_model! {{
    fn coordinate_rates(&self, x: &[f64], qd: &mut [f64]) -> Result<(), ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        {rates}
        Ok(())
    }}
    fn state_derivative(&self, _t: f64, x: &[f64], inputs: &[f64], dx: &mut [f64]) -> Result<(), ModelError> {{
        let d = state_derivative(&self.params, {time_arg}&state_of(x)?, &inputs_of(inputs)?)?;
        dx[..NS].copy_from_slice(&d);
        Ok(())
    }}
    {acc_impl}
    fn jacobian(&self, _t: f64, x: &[f64], inputs: &[f64], jac: &mut ::nalgebra::DMatrix<f64>) -> Result<bool, ModelError> {{
        let x = state_of(x)?;
        let i = inputs_of(inputs)?;
        {jac_impl}
    }}
    fn outputs(&self, _t: f64, x: &[f64], _inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        let pts = points(&self.params, &q, &u);
        for (i, p) in pts.iter().enumerate() {{
            out[{pd} * i..{pd} * i + {pd}].copy_from_slice(p);
        }}
        out[{pd} * NPT] = kinetic_energy(&self.params, &q, &u);
        out[{pd} * NPT + 1] = potential_energy(&self.params, &q);
        let h = momentum(&self.params, &q, &u);
        out[{pd} * NPT + 2..{pd} * NPT + 2 + h.len()].copy_from_slice(&h);
        let mut k = {pd} * NPT + 2 + h.len();
        for o in orientations(&self.params, &q, &u) {{
            out[k..k + 10].copy_from_slice(&o);
            k += 10;
        }}
        {muscle_outputs}{contact_outputs}let _ = k;
        Ok(())
    }}
    fn forcing(&self, x: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        let inputs = inputs_of(inputs)?;
        {forcing_fm}let f = forcing(&self.params, &q, &u, &inputs{fma});
        out[..NV].copy_from_slice(f.as_slice());
        Ok(())
    }}
    fn force_parts(&self, _t: f64, x: &[f64], inputs: &[f64]) -> Result<Option<::biomotion_runtime::induced::ForceParts>, ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        let inputs = inputs_of(inputs)?;
        {parts_fm}let total = forcing(&self.params, &q, &u, &inputs{fma}).as_slice().to_vec();
        let mut parts = vec![("gravity".to_string(), gravity_forces(&self.params, &q).to_vec())];
        for (name, f) in LOAD_NAMES.iter().zip(load_forces(&self.params, &q, &u, &inputs)) {{
            parts.push((name.to_string(), f.to_vec()));
        }}
        {parts_muscles}Ok(Some(::biomotion_runtime::induced::ForceParts {{ total, parts }}))
    }}{reactions}{equilibrate}{muscle_names}{check_state}
}}"#,
        parts_fm = if has_m {
            "let ms = muscle_states(&self.params, _t, &x, &inputs, EvalMode::Output)?;\n        let fm: [f64; NM] = ::core::array::from_fn(|i| ms[i].force);\n        "
        } else {
            ""
        },
        reactions = if cx.roots.reactions.is_empty() {
            String::new()
        } else {
            let fm = if has_m {
                "        let ms = muscle_states(&self.params, t, &s, &i, EvalMode::Output)?;\n        let fm: [f64; NM] = ::core::array::from_fn(|k| ms[k].force);\n"
            } else {
                ""
            };
            format!("\n    fn joint_reactions(&self, t: f64, x: &[f64], inputs: &[f64]) -> Result<Option<Vec<::biomotion_runtime::reactions::JointReaction>>, ModelError> {{\n        let s = state_of(x)?;\n        let (q, u) = split_state(&s);\n        let i = inputs_of(inputs)?;\n        // the accelerations of the state derivative\n        let mut dx = [0.0; NS];\n        self.state_derivative(t, x, inputs, &mut dx)?;\n        let a: [f64; NV] = ::core::array::from_fn(|k| dx[NQ + k]);\n{fm}        let r = joint_reactions(t, &self.params, &q, &u, &a, &i{fma});\n        Ok(Some(JOINT_NAMES.iter().zip(r.iter()).map(|(n, row)| ::biomotion_runtime::reactions::JointReaction::from_row(n, {dim}, row)).collect()))\n    }}", dim = cx.model.dim)
        },
        equilibrate = if has_m {
            let mut body = String::new();
            for (i, (l_idx, a_idx)) in cx.muscle_idx.iter().enumerate() {
                let act = match a_idx {
                    Some(a) => format!("s[{a}]"),
                    None => format!("e[{i}]"),
                };
                body.push_str(&format!(
                    "        x[{l_idx}] = el[{i}].equilibrium_length(l[{i}], {act})?;\n"
                ));
            }
            // the excitations only where a muscle has no activation state
            let e = if cx.muscle_idx.iter().any(|(_, a)| a.is_none()) {
                "        let e = excitations(t, &self.params, &inputs);\n"
            } else {
                ""
            };
            format!("\n    fn equilibrate_muscles(&self, t: f64, x: &mut [f64], inputs: &[f64]) -> Result<(), ModelError> {{\n        let s = state_of(x)?;\n        let (q, _) = split_state(&s);\n        let inputs = inputs_of(inputs)?;\n        let l = muscle_lengths(t, &self.params, &q, &inputs);\n{e}        let el = muscle_elements(&self.params);\n{body}        Ok(())\n    }}")
        } else {
            String::new()
        },
        parts_muscles = if has_m {
            "let arms = moment_arms(_t, &self.params, &q, &inputs);\n        for (i, name) in self.muscle_names().into_iter().enumerate() {\n            parts.push((name, arms[i].iter().map(|r| r * fm[i]).collect()));\n        }\n        "
        } else {
            ""
        },
        check_state = if has_m && cx.model.muscles.iter().any(|m| !m.valid.is_empty()) {
            "\n    fn check_state(&self, t: f64, x: &[f64], inputs: &[f64]) -> Result<(), ModelError> {\n        let s = state_of(x)?;\n        ::biomotion_runtime::muscle::valid_range::check(&VALID_RANGES, &s[..NQ])?;\n        muscle_states(&self.params, t, &s, &inputs_of(inputs)?, EvalMode::Strict).map(|_| ())\n    }\n    fn valid_ranges(&self) -> &'static [::biomotion_runtime::muscle::ValidRange] {\n        &VALID_RANGES\n    }"
        } else if has_m {
            "\n    fn check_state(&self, t: f64, x: &[f64], inputs: &[f64]) -> Result<(), ModelError> {\n        muscle_states(&self.params, t, &state_of(x)?, &inputs_of(inputs)?, EvalMode::Strict).map(|_| ())\n    }"
        } else {
            ""
        },
        pd = 2 * cx.model.dim,
        muscle_names = if has_m {
            let names: Vec<String> = cx
                .model
                .muscles
                .iter()
                .map(|m| format!("{:?}.to_string()", m.name))
                .collect();
            format!(
                "\n    fn muscle_names(&self) -> Vec<String> {{ vec![{}] }}",
                names.join(", ")
            )
        } else {
            String::new()
        },
        rates = if cx.roots.coordinate_rates.is_empty() {
            "let _ = q;\n        qd[..NQ].copy_from_slice(&u);"
        } else {
            "qd[..NQ].copy_from_slice(&coordinate_rates(&self.params, &q, &u));"
        },
        time_arg = if has_m { "_t, " } else { "" },
        acc_impl = if has_m {
            ""
        } else {
            "fn accelerations(&self, x: &[f64], inputs: &[f64], qdd: &mut [f64]) -> Result<(), ModelError> {\n        let (q, u) = split_state(&state_of(x)?);\n        let a = accelerations(&self.params, &q, &u, &inputs_of(inputs)?)?;\n        qdd[..NV].copy_from_slice(a.as_slice());\n        Ok(())\n    }"
        },
        contact_outputs = if cx.roots.contacts.is_empty() {
            String::new()
        } else {
            let d = cx.model.dim;
            format!("// per contact: penetration, normal force, force (ground); then the ground reaction\n        // force (their sum) and the centre of pressure (the points weighted by their normal\n        // forces, projected on the plane; 0 while no contact carries force)\n        let cs = contacts(&self.params, &q, &u);\n        let (mut grf, mut cop, mut fn_sum) = ([0.0; {d}], [0.0; {d}], 0.0);\n        for c in &cs {{\n            out[k..k + 2 + {d}].copy_from_slice(&c[..2 + {d}]);\n            k += 2 + {d};\n            fn_sum += c[1];\n            for i in 0..{d} {{\n                grf[i] += c[2 + i];\n                cop[i] += c[1] * c[2 + {d} + i];\n            }}\n        }}\n        if fn_sum > 0.0 {{\n            for v in cop.iter_mut() {{\n                *v /= fn_sum;\n            }}\n        }}\n        out[k..k + {d}].copy_from_slice(&grf);\n        out[k + {d}..k + 2 * {d}].copy_from_slice(&cop);\n        k += 2 * {d};\n        ")
        },
        muscle_outputs = if has_m {
            "// per muscle: F, L_m, V_CE, F0, F_PEE, activation, power (F times the shortening\n        // rate sum_k r_k u_k: positive while it shortens under tension), then the moment arms\n        let ms = muscle_states(&self.params, _t, &x, &inputs_of(_inputs)?, EvalMode::Output)?;\n        let arms = moment_arms(_t, &self.params, &q, &inputs_of(_inputs)?);\n        let lm = muscle_lengths(_t, &self.params, &q, &inputs_of(_inputs)?);\n        for i in 0..NM {\n            let power = ms[i].force * arms[i].iter().zip(&u).map(|(r, v)| r * v).sum::<f64>();\n            out[k..k + 7].copy_from_slice(&[ms[i].force, lm[i], ms[i].v_ce, ms[i].f0, ms[i].f_pee, ms[i].activation, power]);\n            out[k + 7..k + 7 + NV].copy_from_slice(&arms[i]);\n            k += 7 + NV;\n        }\n        "
        } else {
            ""
        },
        forcing_fm = if has_m {
            "// muscle forces at t = 0 (the trait's forcing has no time)\n        let ms = muscle_states(&self.params, 0.0, &x, &inputs, EvalMode::Output)?;\n        let fm: [f64; NM] = ::core::array::from_fn(|i| ms[i].force);\n        "
        } else {
            ""
        },
    );
}
