//! Derivation + emission time of the n-link chains, from the checked declaration to
//! formatted Rust (what the build script does per model), single thread.
//! `cargo bench --bench derive`.
//!
//! Symbolica (unlicensed) allows one thread per user: criterion runs every
//! iteration on this binary's main thread, under the build script's global lock.

use biomotion_codegen::build_script::symbolica_lock_path;
use biomotion_codegen::generate::generate;
use criterion::{BenchmarkId, Criterion};
use std::time::Duration;

fn load(name: &str) -> linkage_spec::ir::Model {
    let path = format!("{}/models/{name}.rs", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("model file");
    let tokens = linkage_spec::find_linkage(&text).expect("one linkage! in the file");
    linkage_spec::parse_model(tokens)
        .unwrap_or_else(|e| panic!("{}", linkage_spec::format_error(&path, &e)))
}

fn main() {
    let lock = std::fs::File::create(symbolica_lock_path()).expect("lock file");
    lock.lock().expect("take the Symbolica lock");
    let mut c = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .configure_from_args();
    let mut g = c.benchmark_group("derive_and_emit");
    for n in [1, 2, 3, 5, 8, 10, 20, 50] {
        let model = load(&format!("nlink{n}"));
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter(|| generate(&model, "models/nlinkN.rs").rust.len())
        });
    }
    g.finish();
    c.final_summary();
}
