//! Derives every model under `models/` at build time (see `codegen/src/build_script.rs`).
fn main() {
    biomotion_codegen::build_script::run();
}
