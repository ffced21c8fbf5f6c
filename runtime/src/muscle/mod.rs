//! Hill-type muscle force elements (the chapter's Models 3 and 4, eqs. 15-22).
//!
//! - [`elastic`]: [`QuadraticSpring`], eq. (15), for the SEE (tendon) and PEE.
//! - [`force_length`](mod@force_length): the clipped parabola `F0(L_CE)`, eq. (17).
//! - [`force_velocity`]: the CE velocity from the force it carries, eq. (20),
//!   and the eccentric branch of exercise 6 ([`Eccentric`]), with the caps that
//!   keep it finite.
//! - [`activation`]: activation dynamics, eqs. (21) and (22).
//! - [`hill`]: [`HillMuscle`], the muscle-tendon unit, eq. (19).
//! - [`thelen`]: [`Thelen2003`], OpenSim's `Thelen2003Muscle` (compliant tendon,
//!   fixed-width pennation, first-order activation dynamics), as OpenSim 4.6 computes it.
//! - [`degroote`]: [`DeGroote2016`], De Groote et al. (2016) (elastic tendon, constant-thickness
//!   pennation, fiber damping, smooth first-order activation dynamics), as SymPy's
//!   `MusculotendonDeGroote2016` computes it.
//! - [`physical_state`]: the rule a given (initial) muscle state must keep.
//! - [`valid_range`]: [`ValidRange`], the coordinates' ranges a fitted length holds over.
//! - [`element`]: [`MuscleElement`], the one interface generated models call, over
//!   the muscle models above.
//!
//! Sign convention: CE velocity `dL_CE/dt` positive = lengthening (eccentric),
//! negative = shortening (concentric).  Forces are tensions, >= 0 for the
//! elastic elements.  SI units (N, m, s).

pub mod activation;
pub mod degroote;
pub mod elastic;
pub mod element;
pub mod force_length;
pub mod force_velocity;
pub mod hill;
pub mod physical_state;
pub mod thelen;
pub mod valid_range;

pub use activation::Activation;
pub use degroote::{DeGroote2016, DeGrooteEval};
pub use elastic::QuadraticSpring;
pub use element::MuscleElement;
pub use force_length::{force_length, force_length_derivative};
pub use force_velocity::{Eccentric, ForceVelocity, ABORT_TOLERANCE, ECCENTRIC_CAP_FRACTION};
pub use hill::{EvalMode, HillMuscle, MuscleEval};
pub use thelen::{Thelen2003, ThelenEval};
pub use valid_range::ValidRange;
