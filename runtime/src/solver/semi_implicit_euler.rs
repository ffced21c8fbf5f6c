//! Semi-implicit (symplectic) Euler, exactly as the chapter's Listings 2, 4 and 5:
//!
//! ```text
//! a      = f(t, x_old)[n..2n]          accelerations from the OLD state
//! u_new  = u_old + h a                 speeds first
//! q_new  = q_old + h u_new             positions with the NEW speeds
//! e_new  = e_old + h f(t, x_old)[2n..] extra first-order states: forward Euler
//! ```
//!
//! First order, one right-hand side per step, and for Hamiltonian systems the
//! energy error stays bounded (forward Euler's grows without bound).  Listing 4's
//! contractile-element length is such an extra state, updated with the CE
//! velocity of the old state.

use super::FixedStepper;
use crate::error::StepFailure;
use crate::system::OdeSystem;

/// Semi-implicit Euler for the layout `[q (n), u (n), extra...]`.
#[derive(Debug, Clone)]
pub struct SemiImplicitEuler {
    n: usize,
    dx: Vec<f64>,
}

impl SemiImplicitEuler {
    /// `n` is the number of coordinates; `dim >= 2 n`.
    pub fn new(dim: usize, n: usize) -> Self {
        assert!(
            2 * n <= dim,
            "state of length {dim} cannot hold {n} coordinates and speeds"
        );
        SemiImplicitEuler {
            n,
            dx: vec![0.0; dim],
        }
    }
}

impl FixedStepper for SemiImplicitEuler {
    fn step(
        &mut self,
        system: &dyn OdeSystem,
        t: f64,
        h: f64,
        x: &mut [f64],
    ) -> Result<(), StepFailure> {
        let n = self.n;
        // All derivatives from the old state, before anything is updated.
        system.rhs(t, x, &mut self.dx)?;
        // Speeds first.
        for i in n..2 * n {
            x[i] += h * self.dx[i];
        }
        // Positions with the new speeds (dx[0..n] = old speeds is not used).
        for i in 0..n {
            x[i] += h * x[n + i];
        }
        // Extra first-order states with the old derivative.
        for i in 2 * n..x.len() {
            x[i] += h * self.dx[i];
        }
        Ok(())
    }
}
