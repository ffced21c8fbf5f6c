//! Elastic elements (SEE tendon, PEE), eq. (15): `F = k (L - L_slack)^2` for
//! `L > L_slack`, else 0.

/// A quadratic spring that only pulls, and only beyond its slack length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QuadraticSpring {
    /// Slack length `L_slack` [m]: no force at or below it.
    pub slack: f64,
    /// Stiffness coefficient `k` [N/m^2].
    pub k: f64,
}

impl QuadraticSpring {
    /// The spring that carries `force` at strain `strain` (extension / slack), as
    /// the SEE of Listing 3: `k = Fmax / (Umax L_slack)^2`.
    pub fn from_strain_at_force(slack: f64, strain: f64, force: f64) -> Self {
        let extension = strain * slack;
        QuadraticSpring {
            slack,
            k: force / (extension * extension),
        }
    }

    /// Force at `length` [N].
    pub fn force(&self, length: f64) -> f64 {
        let extension = length - self.slack;
        if extension > 0.0 {
            self.k * extension * extension
        } else {
            0.0
        }
    }

    /// `dF/dL` at `length` [N/m]; continuous (0 at the slack length).
    pub fn stiffness(&self, length: f64) -> f64 {
        let extension = length - self.slack;
        if extension > 0.0 {
            2.0 * self.k * extension
        } else {
            0.0
        }
    }

    /// The length at which the spring carries `force` (>= 0); the slack length
    /// for `force <= 0`.  Useful for initial conditions.
    pub fn length_at_force(&self, force: f64) -> f64 {
        if force > 0.0 {
            self.slack + (force / self.k).sqrt()
        } else {
            self.slack
        }
    }
}
