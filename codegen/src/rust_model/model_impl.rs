//! `impl biomotion_runtime::Model` for the generated `Model`.

use super::Ctx;
use std::fmt::Write;

/// The `Model` struct and its runtime trait implementation.
pub(super) fn model_impl(w: &mut String, cx: &Ctx) {
    let has_m = cx.has_m;
    let has_jac = cx.has_jac;
    let fma = cx.fma;
    let jac_impl = if has_jac {
        "jac.resize_mut(NX, NX, 0.0);\n        jacobian_into(&self.params, &x, &i, jac.as_mut_slice())?;\n        Ok(true)"
    } else {
        "let _ = (x, i, jac);\n        Ok(false)"
    };
    let _ = writeln!(
        w,
        r#"/// The model with its parameter values, as the runtime sees it.
#[derive(Clone, Debug, Default)]
pub struct Model {{
    pub params: Params,
}}

fn state_of(x: &[f64]) -> Result<[f64; NS], ModelError> {{
    x.try_into().map_err(|_| ModelError::StateLength {{ model: NAME, expected: NS, got: x.len() }})
}}

fn inputs_of(i: &[f64]) -> Result<[f64; NI], ModelError> {{
    i.try_into().map_err(|_| ModelError::InputLength {{ model: NAME, expected: NI, got: i.len() }})
}}

impl ::biomotion_runtime::Model for Model {{
    fn name(&self) -> &'static str {{ NAME }}
    fn title(&self) -> &'static str {{ TITLE }}
    fn n_coordinates(&self) -> usize {{ NQ }}
    fn n_speeds(&self) -> usize {{ NV }}
    fn quaternions(&self) -> Vec<usize> {{ QUATERNIONS.to_vec() }}
    fn coordinate_rates(&self, x: &[f64], qd: &mut [f64]) -> Result<(), ModelError> {{
        let x = state_of(x)?;
        let (q, u) = split_state(&x);
        {rates}
        Ok(())
    }}
    fn n_states(&self) -> usize {{ NS }}
    fn state_names(&self) -> Vec<String> {{ STATE_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn coordinate_is_angle(&self) -> Vec<bool> {{ COORDINATE_IS_ANGLE.to_vec() }}
    fn input_names(&self) -> Vec<String> {{ INPUT_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn output_names(&self) -> Vec<String> {{ OUTPUT_NAMES.iter().map(|s| s.to_string()).collect() }}
    fn params_info(&self) -> Vec<ParamInfo> {{ PARAMS.to_vec() }}
    fn param(&self, name: &str) -> Result<f64, ModelError> {{
        self.params.get(name).ok_or_else(|| ModelError::UnknownParameter {{
            name: name.to_string(),
            known: PARAMS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
        }})
    }}
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), ModelError> {{ self.params.set(name, value) }}
    fn default_state(&self) -> Vec<f64> {{ DEFAULT_STATE.to_vec() }}
    fn default_settings(&self) -> SimSettings {{ SETTINGS }}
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
        {muscle_outputs}let _ = k;
        Ok(())
    }}
    fn mass_matrix(&self, x: &[f64], out: &mut ::nalgebra::DMatrix<f64>) -> Result<(), ModelError> {{
        let (q, _) = split_state(&state_of(x)?);
        let m = mass_matrix(&self.params, &q);
        out.resize_mut(NV, NV, 0.0);
        out.copy_from(&m);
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
    fn kinetic_energy(&self, x: &[f64]) -> Result<f64, ModelError> {{
        let (q, u) = split_state(&state_of(x)?);
        Ok(kinetic_energy(&self.params, &q, &u))
    }}
    fn potential_energy(&self, x: &[f64]) -> Result<f64, ModelError> {{
        let (q, _) = split_state(&state_of(x)?);
        Ok(potential_energy(&self.params, &q))
    }}
    fn equations_text(&self) -> &'static str {{ EQUATIONS_TEXT }}
    fn equations_latex(&self) -> &'static str {{ EQUATIONS_LATEX }}
    fn derive_seconds(&self) -> f64 {{ DERIVE_SECONDS }}
    fn op_count(&self) -> usize {{ OP_COUNT }}
    fn boxed_clone(&self) -> Box<dyn ::biomotion_runtime::Model> {{ Box::new(self.clone()) }}
    fn stop_names(&self) -> Vec<String> {{ STOP_NAMES.iter().map(|s| s.to_string()).collect() }}{muscle_names}
    fn stop_values(&self, x: &[f64], out: &mut [f64]) -> Result<(), ModelError> {{
        let (q, u) = split_state(&state_of(x)?);
        let s = stop_values(&self.params, &q, &u);
        out[..s.len()].copy_from_slice(&s);
        Ok(())
    }}
    fn check_params(&self) -> Result<(), ModelError> {{
        check_params(&self.params)
    }}{check_state}
}}"#,
        check_state = if has_m {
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
        muscle_outputs = if has_m {
            "// per muscle: F, L_m, V_CE, F0, F_PEE, activation, then the moment arms\n        let ms = muscle_states(&self.params, _t, &x, &inputs_of(_inputs)?, EvalMode::Output)?;\n        let arms = moment_arms(_t, &self.params, &q, &inputs_of(_inputs)?);\n        let lm = muscle_lengths(_t, &self.params, &q, &inputs_of(_inputs)?);\n        for i in 0..NM {\n            out[k..k + 6].copy_from_slice(&[ms[i].force, lm[i], ms[i].v_ce, ms[i].f0, ms[i].f_pee, ms[i].activation]);\n            out[k + 6..k + 6 + NV].copy_from_slice(&arms[i]);\n            k += 6 + NV;\n        }\n        "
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
