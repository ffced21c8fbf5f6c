//! Force-velocity relation of the contractile element, solved for the CE
//! velocity from the force it must carry (the state equation, eq. 20).
//!
//! Sign convention: `v` = dL_CE/dt, positive = lengthening (eccentric).
//!
//! Shortening (`v <= 0`), eq. (18): `F_CE = A (b F0 + a v) / (b - v)`, inverted
//! as eq. (20): `v = b (G - A F0) / (G + A a)` with `G = F_SEE - F_PEE`.
//!
//! Lengthening (`v > 0`), exercise 6, a Katz-type hyperbola:
//! `F_CE = A F0 (r - (r - 1) b_e / (b_e + v))`, equal to `A F0` at `v = 0` and
//! tending to `r A F0` (r = `force_ratio`, 1.5) as `v -> inf`.
//!
//! Choice of `b_e` (eccentric slope `slope_ratio` = s times the concentric one):
//! - `dF/dv` at `0-` from eq. (18): `A (a (b - v) + (b F0 + a v)) / (b - v)^2` at
//!   `v = 0`, i.e. `A (F0 + a) / b`;
//! - `dF/dv` at `0+` from the hyperbola: `A F0 (r - 1) b_e / (b_e + v)^2`, i.e.
//!   `A F0 (r - 1) / b_e`;
//! - equal to s times the former when `b_e = b (r - 1) F0 / (s (F0 + a))`
//!   (A cancels; `b_e -> 0` with F0).
//!
//! Inverse of the hyperbola, for `A F0 < G < r A F0`:
//! `v = b_e (G - A F0) / (r A F0 - G)`, which has a pole at the asymptote.
//!
//! Caps, so that `v(G)` is finite, continuous and increasing for every `G`:
//! - Eccentric: beyond `G_c = A F0 (1 + c (r - 1))`, c = [`ECCENTRIC_CAP_FRACTION`]
//!   of the way from `A F0` to the asymptote, `v` continues linearly with the
//!   slope at `G_c`: `v = v_c + (G - G_c) b / (s A (F0 + a) (1 - c)^2)`, where
//!   `v_c = b_e c / (1 - c)`.  Both terms stay finite as `F0 -> 0`
//!   (`G_c, v_c -> 0`), so with `F0 = 0` (outside the force-length width)
//!   `v = G b / (s A a (1 - c)^2)`, the limit of the `F0 > 0` case.
//! - `G < 0` (the PEE pulls harder than the tendon; the CE would have to push):
//!   eq. (20) has a pole at `G = -A a` and the wrong sign below it, so `v`
//!   continues linearly from `G = 0` with the slope there,
//!   `v = -b F0 / a + G b (F0 + a) / (A a^2)`.
//!
//! [`ForceVelocity::force`] is the uncapped curve (the chapter's relation);
//! [`ForceVelocity::velocity`] is its exact inverse for `0 <= G < G_c`.

use crate::error::ModelError;

/// Fraction of the way from `A F0` to the eccentric asymptote `r A F0` beyond
/// which the inverse continues linearly (see the module doc).  At 0.95 and the
/// default hyperbola the cap starts at `G = 1.475 A F0`, `v_c = 19 b_e`
/// (about 9.5 L_CEopt/s with Listing 3's constants at L_CEopt).
pub const ECCENTRIC_CAP_FRACTION: f64 = 0.95;

/// With [`Eccentric::Abort`], `G` may exceed `A F0` by this fraction of
/// `A (F0 + a)` before it is an error: the muscle is then loaded eccentrically by
/// more than a solver's error at an isometric equilibrium.  There rounding alone puts
/// `G` a few ulps above `A F0`, and an adaptive solver's accepted states cross the
/// equilibrium by up to its tolerance (radau5 at 1e-4 on `muscle_ramp`: 6e-5 of it;
/// with 1e-9 here, radau5 and bdf aborted that chapter run at every tolerance down to
/// 1e-10).  Eq. (20) is used in that sliver (a lengthening of at most 1e-4 b).
pub const ABORT_TOLERANCE: f64 = 1e-4;

/// What the CE does when loaded beyond its isometric force `A F0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eccentric {
    /// No eccentric branch: an error, as in Listings 3 and 4 (up to
    /// [`ABORT_TOLERANCE`]).
    Abort,
    /// Katz-type hyperbola (see the module doc).
    Hyperbola {
        /// Asymptotic force at fast lengthening over `A F0` (> 1; 1.5 in the chapter).
        force_ratio: f64,
        /// Eccentric over concentric slope of `F(v)` at `v = 0` (> 0; 2.0 default).
        slope_ratio: f64,
    },
}

impl Eccentric {
    /// The chapter's asymptote 1.5 `A F0` with a slope ratio of 2.
    pub const DEFAULT_HYPERBOLA: Eccentric = Eccentric::Hyperbola {
        force_ratio: 1.5,
        slope_ratio: 2.0,
    };
}

/// The force-velocity relation at one instant: Hill constants and the
/// isometric force at the current CE length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForceVelocity {
    /// Activation A (> 0: with A = 0 the relation is degenerate).
    pub activation: f64,
    /// Force-length value `F0(L_CE)` at full activation [N] (eq. 17).
    pub f0: f64,
    /// Hill constant a [N] (`a_rel Fmax`).
    pub a: f64,
    /// Hill constant b [m/s] (`b_rel L_CEopt`).
    pub b: f64,
}

impl ForceVelocity {
    /// Isometric CE force `A F0` [N].
    pub fn isometric(&self) -> f64 {
        self.activation * self.f0
    }

    /// `dF/dv` of eq. (18) at `v = 0-`: `A (F0 + a) / b` [N s/m].
    pub fn concentric_slope(&self) -> f64 {
        self.activation * (self.f0 + self.a) / self.b
    }

    /// The hyperbola's `b_e` [m/s] (module doc): `b (r - 1) F0 / (s (F0 + a))`.
    pub fn eccentric_b(&self, force_ratio: f64, slope_ratio: f64) -> f64 {
        self.b * (force_ratio - 1.0) * self.f0 / (slope_ratio * (self.f0 + self.a))
    }

    /// CE force at CE velocity `v` [N], uncapped: eq. (18) for `v <= 0`, the
    /// hyperbola for `v > 0`; `None` for `v > 0` with [`Eccentric::Abort`].
    pub fn force(&self, v: f64, eccentric: Eccentric) -> Option<f64> {
        let (act, f0, a, b) = (self.activation, self.f0, self.a, self.b);
        if v <= 0.0 {
            return Some(act * (b * f0 + a * v) / (b - v));
        }
        match eccentric {
            Eccentric::Abort => None,
            Eccentric::Hyperbola {
                force_ratio,
                slope_ratio,
            } => {
                let be = self.eccentric_b(force_ratio, slope_ratio);
                Some(act * f0 * (force_ratio - (force_ratio - 1.0) * be / (be + v)))
            }
        }
    }

    /// CE velocity [m/s] at which the CE carries `g = F_SEE - F_PEE` [N], with the
    /// caps of the module doc.  With [`Eccentric::Abort`], `g > A F0` (beyond
    /// [`ABORT_TOLERANCE`]) is a [`ModelError::Eccentric`] naming `muscle`.
    pub fn velocity(
        &self,
        muscle: &'static str,
        g: f64,
        eccentric: Eccentric,
    ) -> Result<f64, ModelError> {
        let (act, f0, a, b) = (self.activation, self.f0, self.a, self.b);
        if act.is_nan() || act <= 0.0 {
            return Err(ModelError::Other(format!(
                "muscle `{muscle}`: activation {act} must be > 0 for the force-velocity relation \
                 (eq. 20 is 0/0 at A = 0; set min_activation > 0)"
            )));
        }
        let iso = act * f0;
        let shortening_limit = match eccentric {
            Eccentric::Abort => iso + ABORT_TOLERANCE * act * (f0 + a),
            Eccentric::Hyperbola { .. } => iso,
        };
        if g <= shortening_limit {
            if g >= 0.0 {
                // Eq. (20).
                return Ok(b * (g - iso) / (g + act * a));
            }
            // Below G = 0: linear with the slope of eq. (20) at G = 0,
            // b (A a + A F0) / (A a)^2.
            let v0 = -b * f0 / a;
            let slope0 = b * (a + f0) / (act * a * a);
            return Ok(v0 + slope0 * g);
        }
        match eccentric {
            Eccentric::Abort => Err(ModelError::Eccentric {
                muscle,
                force: g,
                f0: iso,
            }),
            Eccentric::Hyperbola {
                force_ratio: r,
                slope_ratio: s,
            } => {
                let be = self.eccentric_b(r, s);
                let c = ECCENTRIC_CAP_FRACTION;
                let g_cap = iso * (1.0 + c * (r - 1.0));
                if g < g_cap {
                    Ok(be * (g - iso) / (r * iso - g))
                } else {
                    // Written without dividing by F0, so that F0 = 0 is finite.
                    let v_cap = be * c / (1.0 - c);
                    let slope_cap = b / (s * act * (f0 + a) * (1.0 - c) * (1.0 - c));
                    Ok(v_cap + slope_cap * (g - g_cap))
                }
            }
        }
    }
}
