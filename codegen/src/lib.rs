//! biomotion's build-time generator: from a checked `linkage!` declaration to
//! symbolic equations of motion (Kane or Lagrange, with Symbolica) and on to
//! plain Rust source.  Only the root build script and the single-threaded symbolic
//! test binary may call into this crate (Symbolica runs one thread per user).

pub mod bodies;
pub mod contact;
pub mod dag;
pub mod dynamics;
pub mod embed;
pub mod emit;
pub mod frames;
pub mod inverse_dynamics;
pub mod joints;
pub mod kane;
pub mod kinematics;
pub mod lagrange;
pub mod loads;
pub mod lower;
pub mod muscle_models;
pub mod muscles;
pub mod outputs;
pub mod reactions;
pub mod recursive;
pub mod spatial;
pub mod spatial_derivatives;
pub mod spatial_recursive;
pub mod symbols;
pub mod tape;
pub mod wrapping;

pub use linkage_spec;
pub mod equations;
pub mod generate;
pub mod rust_model;

pub use generate::{generate, Generated};
pub mod build_script;
pub mod checks;
pub mod symbolica_lock;
