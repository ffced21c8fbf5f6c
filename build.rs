//! Derives every model under `models/` at build time (see `codegen/src/build_script.rs`).
fn main() {
    // The command line is started thousands of times by studies: linked as a
    // position-dependent executable it has no 16,000 relocations for the loader to
    // apply at every start (1.97 ms to 1.77 ms for `biomotion --version` here).
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-bins=-no-pie");
    }
    biomotion_codegen::build_script::run();
}
