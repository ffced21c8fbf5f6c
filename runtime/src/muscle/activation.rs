//! Activation dynamics: how activation A follows neural excitation u (both in
//! [0, 1]).

use crate::error::ModelError;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Activation {
    /// No activation state: A = u (Listings 3 and 4 with u = 1).
    Fixed,
    /// Eq. (21): `dA/dt = (u - A) / T`.
    Linear {
        /// Time constant T [s].
        t: f64,
    },
    /// Eq. (22), He et al. (1991), faster activation than deactivation:
    /// `dA/dt = (u - A) (u / T_act + (1 - u) / T_deact)`.
    He {
        /// Activation time constant [s] (typically 0.01).
        t_act: f64,
        /// Deactivation time constant [s] (typically 0.04).
        t_deact: f64,
    },
}

impl Activation {
    /// Does this model add a state A?
    pub fn has_state(&self) -> bool {
        !matches!(self, Activation::Fixed)
    }

    /// `dA/dt` [1/s] at excitation `excitation` and activation `a`; 0 for `Fixed`.
    pub fn rate(&self, excitation: f64, a: f64) -> f64 {
        let u = excitation;
        match *self {
            Activation::Fixed => 0.0,
            Activation::Linear { t } => (u - a) / t,
            Activation::He { t_act, t_deact } => (u - a) * (u / t_act + (1.0 - u) / t_deact),
        }
    }

    /// Time constants must be positive and finite.
    pub fn validate(&self) -> Result<(), ModelError> {
        let check = |model: &str, field: &str, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(ModelError::Other(format!(
                    "activation dynamics `{model}`: time constant `{field}` = {value} is invalid \
                     (must be positive and finite)"
                )))
            }
        };
        match *self {
            Activation::Fixed => Ok(()),
            Activation::Linear { t } => check("Linear", "t", t),
            Activation::He { t_act, t_deact } => {
                check("He", "t_act", t_act)?;
                check("He", "t_deact", t_deact)
            }
        }
    }
}
