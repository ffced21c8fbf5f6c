//! The two-segment arm of Listing 2, derived by hand exactly as the listing does
//! (Model 2 of the chapter): absolute angles phi1, phi2, no gravity, and
//!
//! ```text
//! A = I1 + m1 cm1^2 + m2 d1^2      D = I2 + m2 cm2^2      K = m2 d1 cm2
//! B = C = K cos(phi1 - phi2)       E = -K sin(phi1 - phi2)  F = -K sin(phi2 - phi1)
//! A phi1'' + B phi2'' = E phi2'^2
//! C phi1'' + D phi2'' = F phi1'^2
//! ```
//!
//! solved by Cramer's rule.  Joint torques (exercise 4) enter by virtual work with
//! absolute angles: `Q1 = M_shoulder - M_elbow`, `Q2 = M_elbow`.

/// Parameters of the listing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    pub m1: f64,
    pub m2: f64,
    pub i1: f64,
    pub i2: f64,
    pub d1: f64,
    pub cm1: f64,
    pub cm2: f64,
}

impl Default for ArmParams {
    fn default() -> Self {
        ArmParams {
            m1: 3.0,
            m2: 20.0,
            i1: 0.01,
            i2: 0.01,
            d1: 0.3,
            cm1: 0.15,
            cm2: 0.15,
        }
    }
}

/// The listing's coefficients at a configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
    pub f: f64,
}

pub fn coefficients(p: &ArmParams, phi1: f64, phi2: f64) -> Coefficients {
    let k = p.m2 * p.d1 * p.cm2;
    Coefficients {
        a: p.i1 + p.m1 * p.cm1 * p.cm1 + p.m2 * p.d1 * p.d1,
        b: k * (phi1 - phi2).cos(),
        c: k * (phi1 - phi2).cos(),
        d: p.i2 + p.m2 * p.cm2 * p.cm2,
        e: -k * (phi1 - phi2).sin(),
        f: -k * (phi2 - phi1).sin(),
    }
}

/// Mass matrix `[[A, B], [C, D]]` and forcing `[E phi2'^2 + Q1, F phi1'^2 + Q2]`.
pub fn mass_matrix_and_forcing(
    p: &ArmParams,
    q: [f64; 2],
    u: [f64; 2],
    torques: [f64; 2],
) -> ([[f64; 2]; 2], [f64; 2]) {
    let k = coefficients(p, q[0], q[1]);
    let [m_shoulder, m_elbow] = torques;
    (
        [[k.a, k.b], [k.c, k.d]],
        [
            k.e * u[1] * u[1] + m_shoulder - m_elbow,
            k.f * u[0] * u[0] + m_elbow,
        ],
    )
}

/// Accelerations by Cramer's rule, as in the listing.
pub fn accelerations(p: &ArmParams, q: [f64; 2], u: [f64; 2], torques: [f64; 2]) -> [f64; 2] {
    let ([[a, b], [c, d]], [r1, r2]) = mass_matrix_and_forcing(p, q, u, torques);
    let det = a * d - b * c;
    [(r1 * d - b * r2) / det, (a * r2 - c * r1) / det]
}

/// The hand derivation as text, for `biomotion equations arm --compare-hand`.
pub const TEXT: &str = "\
Hand derivation (Listing 2):
  A = I1 + m1*cm1^2 + m2*d1^2
  B = C = m2*d1*cm2*cos(phi1 - phi2)
  D = I2 + m2*cm2^2
  E = -m2*d1*cm2*sin(phi1 - phi2)
  F = -m2*d1*cm2*sin(phi2 - phi1)
  A*phi1'' + B*phi2'' = E*phi2_dot^2 + M_shoulder - M_elbow
  C*phi1'' + D*phi2'' = F*phi1_dot^2 + M_elbow
";
