//! Derivation + emission time of the n-link chains, from the checked declaration to
//! formatted Rust (what the build script does per model), single thread.
//! `cargo bench --bench derive` (`BIOMOTION_BENCH_REPEATS`, `BIOMOTION_BENCH_LENGTHS`).
//!
//! Symbolica is compiled only into the build script, and (unlicensed) allows one
//! instance per user: this bench starts the build-script binary as the
//! `bench-derive` worker, which times every run on its main thread under the lock.

fn main() {
    // `cargo bench` passes harness flags such as `--bench`: nothing to filter here
    let status = std::process::Command::new(env!("BIOMOTION_BUILD_SCRIPT"))
        .env("BIOMOTION_WORKER", "bench-derive")
        .env("BIOMOTION_PROJECT_DIR", env!("CARGO_MANIFEST_DIR"))
        .status()
        .expect("start the build script as the bench-derive worker");
    if !status.success() {
        eprintln!("the derivation bench failed: {status}");
        std::process::exit(1);
    }
}
