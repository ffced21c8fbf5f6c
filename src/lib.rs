//! biomotion: equations of motion of declared linkages, derived symbolically at
//! build time and simulated by the runtime.
//!
//! Every file under `models/` holds one `linkage!` declaration; the build script
//! derives it and `models::by_name` returns it as a runtime [`Model`].

pub use biomotion_runtime as runtime;
pub use biomotion_runtime::Model;
pub use linkage_macro::linkage;

/// The models declared under `models/`, one module each.
pub mod models {
    include!(concat!(env!("OUT_DIR"), "/models_index.rs"));
}

pub mod bench;
pub mod dynamics_json;
pub mod experiments;
pub mod hand;
pub mod hand_check;
pub mod induced;
pub mod moment_arms;
pub mod number;
pub mod plot;
pub mod reactions;
pub mod setup;
pub mod simulation;
