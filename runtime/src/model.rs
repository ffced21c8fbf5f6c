//! The interface every generated model implements.
//!
//! Split in the spirit of Pinocchio: a model value holds the immutable description
//! (its parameter values); solvers keep their own mutable workspaces.  The state
//! vector is always laid out as `[q (n_coordinates), u (n_speeds), extra...]` so that
//! second-order schemes (semi-implicit Euler) can find positions and speeds; `q' = u`
//! except for unit quaternions (ball and free joints), whose rates are `N(q) u`.

use crate::error::ModelError;
use nalgebra::DMatrix;

/// Default simulation settings declared with the model (`simulate { .. }` in `linkage!`).
#[derive(Clone, Debug, PartialEq)]
pub struct SimSettings {
    /// Solver name as accepted by [`crate::solver::SolverKind::from_name`].
    pub solver: &'static str,
    /// Fixed step (or initial step for adaptive solvers), seconds.
    pub step: f64,
    /// End time, seconds.
    pub t_end: f64,
}

/// A parameter's description, as declared.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamInfo {
    pub name: &'static str,
    pub default: f64,
    /// Unit as written in the declaration, e.g. `kg m^2`.
    pub unit: &'static str,
    pub doc: &'static str,
}

/// Everything a solver, the CLI or an optimizer needs from a model.
///
/// `x` is the full state, `inputs` the declared inputs in declaration order.
pub trait Model: Send + Sync {
    /// Model name (the file name under `models/`).
    fn name(&self) -> &'static str;
    /// One-line description.
    fn title(&self) -> &'static str;
    /// Number of generalized coordinates `q`.
    fn n_coordinates(&self) -> usize;
    /// Number of generalized speeds `u` (the coordinates less one per quaternion).
    fn n_speeds(&self) -> usize {
        self.n_coordinates()
    }
    /// Where each unit quaternion `[w, x, y, z]` starts in `q` (ball and free joints).
    fn quaternions(&self) -> Vec<usize> {
        Vec::new()
    }
    /// The kinematic equations `q' = N(q) u` at state `x` (the first `n_coordinates`
    /// entries of the state derivative, without the dynamics).
    fn coordinate_rates(&self, x: &[f64], qd: &mut [f64]) -> Result<(), ModelError> {
        let (nq, nv) = (self.n_coordinates(), self.n_speeds());
        if nq == nv {
            qd[..nq].copy_from_slice(&x[nq..2 * nq]);
            return Ok(());
        }
        // a model with quaternions that does not give its rates: they are the first
        // entries of its state derivative (the dynamics are computed for nothing)
        let mut dx = vec![0.0; self.n_states()];
        self.state_derivative(0.0, x, &vec![0.0; self.input_names().len()], &mut dx)?;
        qd[..nq].copy_from_slice(&dx[..nq]);
        Ok(())
    }
    /// Length of the state vector (`n_coordinates + n_speeds` plus any extra states).
    fn n_states(&self) -> usize;
    /// State names: coordinates, then speeds (`NAME_dot`, or a ball or free joint's
    /// declared names), then extra states.
    fn state_names(&self) -> Vec<String>;
    /// For each coordinate: is it an angle (radians) rather than a length (metres)?
    fn coordinate_is_angle(&self) -> Vec<bool>;
    /// Input names in declaration order.
    fn input_names(&self) -> Vec<String>;
    /// Output names (point positions/velocities, energies, ...).
    fn output_names(&self) -> Vec<String>;

    /// Declared parameters.
    fn params_info(&self) -> Vec<ParamInfo>;
    /// Current value of a parameter.
    fn param(&self, name: &str) -> Result<f64, ModelError>;
    /// Set a parameter; unknown names and non-finite values are errors.
    fn set_param(&mut self, name: &str, value: f64) -> Result<(), ModelError>;

    /// Declared initial state.
    fn default_state(&self) -> Vec<f64>;
    /// Declared simulation settings.
    fn default_settings(&self) -> SimSettings;

    /// `dx = f(t, x, inputs)`.
    fn state_derivative(
        &self,
        t: f64,
        x: &[f64],
        inputs: &[f64],
        dx: &mut [f64],
    ) -> Result<(), ModelError>;

    /// Generalized accelerations `q''` at state `x` (the `u'` part of the state
    /// derivative, without the rest).
    fn accelerations(&self, x: &[f64], inputs: &[f64], qdd: &mut [f64]) -> Result<(), ModelError> {
        let mut dx = vec![0.0; self.n_states()];
        self.state_derivative(0.0, x, inputs, &mut dx)?;
        let (nq, nv) = (self.n_coordinates(), self.n_speeds());
        qdd[..nv].copy_from_slice(&dx[nq..nq + nv]);
        Ok(())
    }

    /// `jac[i][j] = d f_i / d x_j`.  Returns `Ok(false)` when the model has no
    /// analytic Jacobian (callers then fall back to finite differences).
    fn jacobian(
        &self,
        t: f64,
        x: &[f64],
        inputs: &[f64],
        jac: &mut DMatrix<f64>,
    ) -> Result<bool, ModelError>;

    /// Outputs in the order of [`Model::output_names`].
    fn outputs(&self, t: f64, x: &[f64], inputs: &[f64], out: &mut [f64])
        -> Result<(), ModelError>;

    /// Mass matrix `M(q)` (`n_speeds x n_speeds`).
    fn mass_matrix(&self, x: &[f64], out: &mut DMatrix<f64>) -> Result<(), ModelError>;
    /// Forcing vector `f(q, u, inputs)` of `M q'' = f`.
    fn forcing(&self, x: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), ModelError>;
    /// Kinetic energy.
    fn kinetic_energy(&self, x: &[f64]) -> Result<f64, ModelError>;
    /// Potential energy (gravity).
    fn potential_energy(&self, x: &[f64]) -> Result<f64, ModelError>;

    /// The derived equations of motion as readable text (generated at build time).
    fn equations_text(&self) -> &'static str;
    /// The same equations in LaTeX.
    fn equations_latex(&self) -> &'static str;
    /// Seconds the build script spent deriving and emitting this model.
    fn derive_seconds(&self) -> f64;
    /// Arithmetic operations in the generated mass matrix + forcing code.
    fn op_count(&self) -> usize;
    /// A fresh boxed copy (models are small: their parameter values).
    fn boxed_clone(&self) -> Box<dyn Model>;

    /// The declaration's rules on parameter values (masses positive, inertias not
    /// negative, muscle properties), checked with the current values: after
    /// `set_param`, before a run ([`crate::ModelSystem::new`] calls it).
    fn check_params(&self) -> Result<(), ModelError> {
        Ok(())
    }

    /// Rules checked at accepted states only (see [`crate::OdeSystem::check_accepted`]):
    /// the listing's eccentric abort of a Hill muscle, whose state derivative
    /// continues smoothly past it at trial states.
    fn check_state(&self, _t: f64, _x: &[f64], _inputs: &[f64]) -> Result<(), ModelError> {
        Ok(())
    }

    /// The coordinates' ranges over which the muscles' lengths hold (`valid: [..]`);
    /// [`Model::check_state`] stops a run that leaves one.
    fn valid_ranges(&self) -> &'static [crate::muscle::ValidRange] {
        &[]
    }

    /// Names of the declared stop conditions (`stop { .. }` in `linkage!`).
    fn stop_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// The forcing `f` at time `t`, state `x`, and its parts by source (gravity, each
    /// load, each muscle's `r F`) for [`crate::induced::induced_accelerations`]; `None`
    /// for models that do not split it.
    fn force_parts(
        &self,
        _t: f64,
        _x: &[f64],
        _inputs: &[f64],
    ) -> Result<Option<crate::induced::ForceParts>, ModelError> {
        Ok(None)
    }
    /// Each joint's reaction on its child at time `t`, state `x` (from the model's
    /// accelerations there, and its muscle forces); `None` for models that do not
    /// derive them (above the symbolic size).
    fn joint_reactions(
        &self,
        _t: f64,
        _x: &[f64],
        _inputs: &[f64],
    ) -> Result<Option<Vec<crate::reactions::JointReaction>>, ModelError> {
        Ok(None)
    }
    /// Sets each muscle's contractile-element length in `x` to its static equilibrium at
    /// the state's coordinates, activations (excitations at time `t` for a muscle
    /// without activation dynamics) and inputs (OpenSim's `equilibrateMuscles`); no
    /// change for models without muscles.
    fn equilibrate_muscles(
        &self,
        _t: f64,
        _x: &mut [f64],
        _inputs: &[f64],
    ) -> Result<(), ModelError> {
        Ok(())
    }
    /// Names of the declared muscles, in declaration order (their outputs and states
    /// are prefixed `NAME_` when there are several).
    fn muscle_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Values of the stop conditions at state `x`, in the order of
    /// [`Model::stop_names`]; a run ends when one becomes `>= 0`.
    fn stop_values(&self, _x: &[f64], _out: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }
    /// Names of the declared events (`events { .. }` in `linkage!`).
    fn event_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// Values of the declared events at state `x`, in the order of
    /// [`Model::event_names`]; a run reports each zero crossing.
    fn event_values(&self, _x: &[f64], _out: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }
}
