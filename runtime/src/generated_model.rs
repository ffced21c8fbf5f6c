//! What every generated model's `impl Model` has in common, written once: the macro
//! [`impl_model!`](crate::impl_model) expands in each generated module into the `Model`
//! struct (its parameter values), the state and input length checks, and the trait
//! methods that only read the module's constants and functions (`NAME`, `PARAMS`,
//! `mass_matrix`, `kinetic_energy`, ...).  The generator passes the methods that differ
//! between models (state derivative, accelerations, Jacobian, outputs, forcing, and a
//! muscle model's own) as the macro's body.

/// The `Model` struct of a generated module and its [`Model`](crate::Model)
/// implementation: the shared methods here, the model's own from the body.
#[macro_export]
macro_rules! impl_model {
    ($($own:tt)*) => {
        /// The model with its parameter values, as the runtime sees it.
        #[derive(Clone, Debug, Default)]
        pub struct Model {
            pub params: Params,
        }

        fn state_of(x: &[f64]) -> Result<[f64; NS], $crate::ModelError> {
            x.try_into().map_err(|_| $crate::ModelError::StateLength { model: NAME, expected: NS, got: x.len() })
        }

        fn inputs_of(i: &[f64]) -> Result<[f64; NI], $crate::ModelError> {
            i.try_into().map_err(|_| $crate::ModelError::InputLength { model: NAME, expected: NI, got: i.len() })
        }

        impl $crate::Model for Model {
            fn name(&self) -> &'static str { NAME }
            fn title(&self) -> &'static str { TITLE }
            fn n_coordinates(&self) -> usize { NQ }
            fn n_speeds(&self) -> usize { NV }
            fn quaternions(&self) -> Vec<usize> { QUATERNIONS.to_vec() }
            fn n_states(&self) -> usize { NS }
            fn state_names(&self) -> Vec<String> { STATE_NAMES.iter().map(|s| s.to_string()).collect() }
            fn coordinate_is_angle(&self) -> Vec<bool> { COORDINATE_IS_ANGLE.to_vec() }
            fn input_names(&self) -> Vec<String> { INPUT_NAMES.iter().map(|s| s.to_string()).collect() }
            fn output_names(&self) -> Vec<String> { OUTPUT_NAMES.iter().map(|s| s.to_string()).collect() }
            fn params_info(&self) -> Vec<$crate::ParamInfo> { PARAMS.to_vec() }
            fn param(&self, name: &str) -> Result<f64, $crate::ModelError> {
                self.params.get(name).ok_or_else(|| $crate::ModelError::UnknownParameter {
                    name: name.to_string(),
                    known: PARAMS.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
                })
            }
            fn set_param(&mut self, name: &str, value: f64) -> Result<(), $crate::ModelError> { self.params.set(name, value) }
            fn default_state(&self) -> Vec<f64> { DEFAULT_STATE.to_vec() }
            fn default_settings(&self) -> $crate::SimSettings { SETTINGS }
            fn mass_matrix(&self, x: &[f64], out: &mut ::nalgebra::DMatrix<f64>) -> Result<(), $crate::ModelError> {
                let (q, _) = split_state(&state_of(x)?);
                let m = mass_matrix(&self.params, &q);
                // resizing to the same shape still copies the matrix
                if out.shape() != (NV, NV) {
                    out.resize_mut(NV, NV, 0.0);
                }
                out.copy_from(&m);
                Ok(())
            }
            fn kinetic_energy(&self, x: &[f64]) -> Result<f64, $crate::ModelError> {
                let (q, u) = split_state(&state_of(x)?);
                Ok(kinetic_energy(&self.params, &q, &u))
            }
            fn potential_energy(&self, x: &[f64]) -> Result<f64, $crate::ModelError> {
                let (q, _) = split_state(&state_of(x)?);
                Ok(potential_energy(&self.params, &q))
            }
            fn equations_text(&self) -> &'static str { EQUATIONS_TEXT }
            fn equations_latex(&self) -> &'static str { EQUATIONS_LATEX }
            fn derive_seconds(&self) -> f64 { DERIVE_SECONDS }
            fn op_count(&self) -> usize { OP_COUNT }
            fn boxed_clone(&self) -> Box<dyn $crate::Model> { Box::new(self.clone()) }
            fn stop_names(&self) -> Vec<String> { STOP_NAMES.iter().map(|s| s.to_string()).collect() }
            fn stop_values(&self, x: &[f64], out: &mut [f64]) -> Result<(), $crate::ModelError> {
                let (q, u) = split_state(&state_of(x)?);
                let s = stop_values(&self.params, &q, &u);
                out[..s.len()].copy_from_slice(&s);
                Ok(())
            }
            fn event_names(&self) -> Vec<String> { EVENT_NAMES.iter().map(|s| s.to_string()).collect() }
            fn event_values(&self, x: &[f64], out: &mut [f64]) -> Result<(), $crate::ModelError> {
                let (q, u) = split_state(&state_of(x)?);
                let s = event_values(&self.params, &q, &u);
                out[..s.len()].copy_from_slice(&s);
                Ok(())
            }
            fn check_params(&self) -> Result<(), $crate::ModelError> {
                check_params(&self.params)
            }
            $($own)*
        }
    };
}
