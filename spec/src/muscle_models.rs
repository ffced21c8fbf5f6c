//! The muscle models whose properties are named numbers, each the runtime's force
//! element of the same field names (`biomotion_runtime::muscle`): the declaration's
//! keyword, the properties with their defaults, the runtime type.  A new one is a
//! variant here, its table, and its runtime file.

/// A muscle model declared by its named properties.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TabledMuscle {
    /// OpenSim's `Thelen2003Muscle`
    Thelen2003,
    /// De Groote, Kinney, Rao and Fregly (2016), as SymPy's `MusculotendonDeGroote2016`
    DeGroote2016,
}

impl TabledMuscle {
    pub const ALL: [TabledMuscle; 2] = [TabledMuscle::Thelen2003, TabledMuscle::DeGroote2016];

    /// Its keyword in `muscles { NAME: KEYWORD { .. } }`.
    pub fn keyword(self) -> &'static str {
        match self {
            TabledMuscle::Thelen2003 => "thelen",
            TabledMuscle::DeGroote2016 => "degroote",
        }
    }

    /// The runtime's `MuscleElement` variant and struct.
    pub fn runtime(self) -> (&'static str, &'static str) {
        match self {
            TabledMuscle::Thelen2003 => ("Thelen", "Thelen2003"),
            TabledMuscle::DeGroote2016 => ("DeGroote", "DeGroote2016"),
        }
    }

    /// (name, default (`None` = required), what it is), in the order of the values.
    pub fn properties(self) -> &'static [(&'static str, Option<f64>, &'static str)] {
        match self {
            TabledMuscle::Thelen2003 => THELEN2003,
            TabledMuscle::DeGroote2016 => DEGROOTE2016,
        }
    }
}

/// A Thelen 2003 muscle's properties with OpenSim's names: (name, default (`None` =
/// required), what it is).
const THELEN2003: &[(&str, Option<f64>, &str)] = &[
    ("max_isometric_force", None, "maximal isometric force, N"),
    ("optimal_fiber_length", None, "optimal fiber length, m"),
    ("tendon_slack_length", None, "tendon slack length, m"),
    (
        "pennation_angle_at_optimal",
        Some(0.0),
        "pennation angle at the optimal fiber length, rad",
    ),
    (
        "max_contraction_velocity",
        Some(10.0),
        "maximal contraction velocity, optimal fiber lengths per second",
    ),
    (
        "activation_time_constant",
        Some(0.015),
        "activation time constant, s",
    ),
    (
        "deactivation_time_constant",
        Some(0.05),
        "deactivation time constant, s",
    ),
    (
        "fmax_tendon_strain",
        Some(0.04),
        "tendon strain at the maximal isometric force",
    ),
    (
        "fmax_muscle_strain",
        Some(0.6),
        "passive fiber strain at the maximal isometric force",
    ),
    (
        "kshape_active",
        Some(0.45),
        "shape factor of the active force-length Gaussian",
    ),
    (
        "kshape_passive",
        Some(5.0),
        "exponential shape factor of the passive force-length curve",
    ),
    ("af", Some(0.25), "force-velocity shape factor"),
    ("flen", Some(1.4), "maximal normalized lengthening force"),
    (
        "fv_linear_extrap_threshold",
        Some(0.95),
        "fraction of flen above which the force-velocity inverse is linear",
    ),
    ("minimum_activation", Some(0.01), "activation floor"),
    (
        "maximum_pennation_angle",
        Some(1.4706289056333368),
        "largest pennation angle (acos 0.1), rad",
    ),
];

/// SymPy's defaults (`physics.biomechanics`, 1.14); the damping as De Groote et al. have
/// it (SymPy's explicit fiber-length form leaves it out; 0 gives that form).
const DEGROOTE2016: &[(&str, Option<f64>, &str)] = &[
    ("max_isometric_force", None, "maximal isometric force, N"),
    ("optimal_fiber_length", None, "optimal fiber length, m"),
    ("tendon_slack_length", None, "tendon slack length, m"),
    (
        "pennation_angle_at_optimal",
        Some(0.0),
        "pennation angle at the optimal fiber length, rad",
    ),
    (
        "max_contraction_velocity",
        Some(10.0),
        "maximal contraction velocity, optimal fiber lengths per second",
    ),
    (
        "activation_time_constant",
        Some(0.015),
        "activation time constant, s",
    ),
    (
        "deactivation_time_constant",
        Some(0.060),
        "deactivation time constant, s",
    ),
    (
        "smoothing_rate",
        Some(10.0),
        "tanh smoothing between activation and deactivation",
    ),
    (
        "fiber_damping_coefficient",
        Some(0.1),
        "normalized fiber damping (force beta v~ F_max along the fiber)",
    ),
];
