//! Equations of motion derived by hand, kept to check the generator against.
pub mod arm;
