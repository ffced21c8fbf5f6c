//! The Hill-type muscle-tendon unit of Models 3 and 4: a contractile element
//! (CE) in parallel with an optional PEE, in series with the SEE (tendon).
//! Equilibrium, eq. (19): `F_SEE(L_m - L_CE) = F_CE(L_CE, L_CE', A) + F_PEE(L_CE)`.

use super::elastic::QuadraticSpring;
use super::force_length::force_length;
use super::force_velocity::{Eccentric, ForceVelocity};
use crate::error::ModelError;

/// Muscle parameters.  Generated code builds one on every right-hand-side call,
/// so it is a plain `Copy` value; [`HillMuscle::validate`] once, then
/// [`HillMuscle::eval`] does not re-check the parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HillMuscle {
    /// Name used in error messages.
    pub name: &'static str,
    /// Maximal isometric force `Fmax` [N].
    pub f_max: f64,
    /// Optimal CE length `L_CEopt` [m].
    pub l_ce_opt: f64,
    /// Width `W` of the force-length parabola, relative to `L_CEopt`.
    pub width: f64,
    /// Hill constant `a / Fmax`.
    pub a_rel: f64,
    /// Hill constant `b / L_CEopt` [1/s].
    pub b_rel: f64,
    /// Series elastic element (tendon), function of `L_m - L_CE`.
    pub see: QuadraticSpring,
    /// Parallel elastic element, function of `L_CE`; `None` when the muscle
    /// stays shorter than its slack length (Listing 3).
    pub pee: Option<QuadraticSpring>,
    /// What happens when the CE is loaded beyond `A F0`.
    pub eccentric: Eccentric,
    /// Lower bound on the activation used in the force-velocity relation, in
    /// [0, 1).  Needed because with A = 0 and G = 0 eq. (20) is 0/0 (and any
    /// G > 0 lengthens infinitely fast); activation dynamics start at A(0) = 0
    /// (exercise 9), so A = 0 does occur.  0 is allowed, but then an activation
    /// of 0 is an error in [`HillMuscle::eval`].
    pub min_activation: f64,
}

/// How [`HillMuscle::eval_mode`] treats a CE loaded beyond its isometric force under
/// [`Eccentric::Abort`] (the listings' "cannot do eccentric work").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalMode {
    /// An error ([`ModelError::Eccentric`]): at the states a solver accepts.
    Strict,
    /// Continue on the default eccentric hyperbola (continuous with eq. 20 at the
    /// isometric force): at a solver's trial states (Runge-Kutta stages, Newton
    /// iterates), which may overshoot by round-off or by the stage itself while the
    /// accepted states stay concentric.  The abort is then decided at the accepted
    /// state ([`crate::OdeSystem::check_accepted`]).
    Trial,
    /// Forces reported for the output, `v_ce` NaN where the abort applies.
    Output,
}

/// One evaluation of the muscle: forces, and the CE velocity (the state
/// derivative `dL_CE/dt`, positive = lengthening).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleEval {
    /// Muscle-tendon force `F_SEE` [N]: what acts on origin and insertion.
    pub force: f64,
    /// SEE force [N] (equal to `force`).
    pub f_see: f64,
    /// PEE force [N] (0 without a PEE).
    pub f_pee: f64,
    /// Force-length value `F0(L_CE)` [N], before activation.
    pub f0: f64,
    /// CE velocity `dL_CE/dt` [m/s].
    pub v_ce: f64,
    /// SEE length `L_m - L_CE` [m].
    pub l_see: f64,
    /// The activation used (clamped to `[min_activation, 1]`).
    pub activation: f64,
}

impl HillMuscle {
    /// Hill constant a [N].
    pub fn a(&self) -> f64 {
        self.a_rel * self.f_max
    }

    /// Hill constant b [m/s].
    pub fn b(&self) -> f64 {
        self.b_rel * self.l_ce_opt
    }

    /// The activation actually used: clamped to `[min_activation, 1]`.
    /// (`max`/`min`, not `clamp`: `clamp` panics on unvalidated NaN bounds.)
    pub fn clamped_activation(&self, activation: f64) -> f64 {
        activation.max(self.min_activation).min(1.0)
    }

    /// Check every parameter; the message names the muscle, the field and the value.
    pub fn validate(&self) -> Result<(), ModelError> {
        const POSITIVE: &str = "positive and finite";
        let bad = |field, value, requirement| ModelError::InvalidMuscleParameter {
            muscle: self.name,
            field,
            value,
            requirement,
        };
        let positive = |field, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(bad(field, value, POSITIVE))
            }
        };
        positive("f_max", self.f_max)?;
        positive("l_ce_opt", self.l_ce_opt)?;
        positive("width", self.width)?;
        positive("a_rel", self.a_rel)?;
        positive("b_rel", self.b_rel)?;
        positive("see.slack", self.see.slack)?;
        positive("see.k", self.see.k)?;
        if let Some(pee) = self.pee {
            positive("pee.slack", pee.slack)?;
            positive("pee.k", pee.k)?;
        }
        if let Eccentric::Hyperbola {
            force_ratio,
            slope_ratio,
        } = self.eccentric
        {
            if !(force_ratio > 1.0 && force_ratio.is_finite()) {
                return Err(bad(
                    "eccentric.force_ratio",
                    force_ratio,
                    "finite and greater than 1",
                ));
            }
            positive("eccentric.slope_ratio", slope_ratio)?;
        }
        if !(0.0..1.0).contains(&self.min_activation) {
            return Err(bad("min_activation", self.min_activation, "in [0, 1)"));
        }
        Ok(())
    }

    fn check_finite(&self, inputs: &[(&str, f64)]) -> Result<(), ModelError> {
        for &(what, value) in inputs {
            if !value.is_finite() {
                return Err(ModelError::Other(format!(
                    "muscle `{}`: {what} = {value} is not finite",
                    self.name
                )));
            }
        }
        Ok(())
    }

    /// [`HillMuscle::eval`] as `mode` asks (see [`EvalMode`]).
    pub fn eval_mode(
        &self,
        l_m: f64,
        l_ce: f64,
        activation: f64,
        mode: EvalMode,
    ) -> Result<MuscleEval, ModelError> {
        match mode {
            EvalMode::Strict => self.eval(l_m, l_ce, activation),
            EvalMode::Output => self.eval_for_output(l_m, l_ce, activation),
            EvalMode::Trial => match self.eval(l_m, l_ce, activation) {
                Err(ModelError::Eccentric { .. }) => {
                    let mut m = *self;
                    m.eccentric = Eccentric::DEFAULT_HYPERBOLA;
                    m.eval(l_m, l_ce, activation)
                }
                r => r,
            },
        }
    }

    /// [`HillMuscle::eval`] for reporting: where `Eccentric::Abort` stops a run the
    /// forces are still reported (so the last sample of an aborted run has its
    /// force in the output), with `v_ce` NaN since the listing's model has none.
    pub fn eval_for_output(
        &self,
        l_m: f64,
        l_ce: f64,
        activation: f64,
    ) -> Result<MuscleEval, ModelError> {
        match self.eval(l_m, l_ce, activation) {
            Err(ModelError::Eccentric { .. }) => {
                let mut m = *self;
                m.eccentric = Eccentric::DEFAULT_HYPERBOLA;
                let mut e = m.eval(l_m, l_ce, activation)?;
                e.v_ce = f64::NAN;
                Ok(e)
            }
            r => r,
        }
    }

    /// Forces and CE velocity at muscle-tendon length `l_m`, CE length `l_ce`
    /// and `activation` (clamped to `[min_activation, 1]`).
    pub fn eval(&self, l_m: f64, l_ce: f64, activation: f64) -> Result<MuscleEval, ModelError> {
        self.check_finite(&[("l_m", l_m), ("l_ce", l_ce), ("activation", activation)])?;
        let act = self.clamped_activation(activation);
        let l_see = l_m - l_ce;
        let f_see = self.see.force(l_see);
        let f_pee = self.pee.map_or(0.0, |p| p.force(l_ce));
        let f0 = force_length(l_ce, self.l_ce_opt, self.width, self.f_max);
        let fv = ForceVelocity {
            activation: act,
            f0,
            a: self.a(),
            b: self.b(),
        };
        let v_ce = fv.velocity(self.name, f_see - f_pee, self.eccentric)?;
        Ok(MuscleEval {
            force: f_see,
            f_see,
            f_pee,
            f0,
            v_ce,
            l_see,
            activation: act,
        })
    }

    /// CE length at isometric equilibrium (eq. 19 with `L_CE' = 0`):
    /// `F_SEE(l_m - L_CE) = A F0(L_CE) + F_PEE(L_CE)`, by bisection.  Useful for
    /// initial conditions.  On the descending limb with a compliant tendon there
    /// can be several equilibria; bisection returns one of them.
    pub fn isometric_length(&self, l_m: f64, activation: f64) -> Result<f64, ModelError> {
        self.check_finite(&[("l_m", l_m), ("activation", activation)])?;
        let act = self.clamped_activation(activation);
        let pee = |l: f64| self.pee.map_or(0.0, |p| p.force(l));
        let excess = |l: f64| {
            self.see.force(l_m - l)
                - act * force_length(l, self.l_ce_opt, self.width, self.f_max)
                - pee(l)
        };
        // Upper end: the SEE is slack, so the excess is <= 0.
        let mut hi = l_m - self.see.slack;
        if excess(hi) >= 0.0 {
            return Ok(hi);
        }
        // Lower end: the SEE carries A Fmax + F_PEE(hi), at least the CE and
        // PEE forces anywhere below hi (F0 <= Fmax, the PEE force grows with
        // L_CE), so the excess is >= 0; 1.001 keeps rounding from spoiling it.
        let mut lo = hi - 1.001 * ((act * self.f_max + pee(hi)) / self.see.k).sqrt();
        if !(excess(lo) >= 0.0 && lo.is_finite()) {
            return Err(ModelError::Other(format!(
                "muscle `{}`: cannot bracket the isometric equilibrium at l_m = {l_m} \
                 (check the parameters)",
                self.name
            )));
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if excess(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Muscle-tendon force at isometric equilibrium (see
    /// [`HillMuscle::isometric_length`]) [N].
    pub fn isometric_force(&self, l_m: f64, activation: f64) -> Result<f64, ModelError> {
        let l_ce = self.isometric_length(l_m, activation)?;
        Ok(self.see.force(l_m - l_ce))
    }
}
