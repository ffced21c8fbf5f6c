//! What the root `build.rs` does: derive every model under `models/` (and the test
//! declarations under `tests/models/`) into `OUT_DIR`, with a cache so that an
//! unchanged model is never derived again.
//!
//! Symbolica work never runs in the build script's own process: when a model must be
//! derived, the build script starts itself again as a *worker* (same binary,
//! `BIOMOTION_WORKER=derive`), which takes the per-user lock
//! ([`crate::symbolica_lock`]), fills the cache on its main thread and exits.  The
//! supervising process only copies cache entries out.  So when Symbolica refuses to
//! start (an unlicensed instance that is not a biomotion build is running, which the
//! lock cannot see), the worker dies and the build waits and retries, then fails with a
//! message that says what to do, instead of aborting.
//!
//! The same binary serves the symbolic checks (`BIOMOTION_WORKER=symbolic-checks`,
//! [`crate::checks`]) and the derivation benchmark (`BIOMOTION_WORKER=bench-derive`), so
//! Symbolica is compiled once, as a build dependency, and never linked into a test.

use crate::rust_model::GENERATOR;
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};

const SOURCE_HASH: &str = env!("BIOMOTION_CODEGEN_SOURCE_HASH");

/// FNV-1a (64 bit): stable across compilers and runs, unlike std's hasher.
pub fn fnv64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// Cache key of a model: its checked declaration, the generator and its source.
pub fn cache_key(model: &linkage_spec::ir::Model) -> String {
    format!(
        "{:016x}",
        fnv64(format!("{model:?}|{GENERATOR}|{SOURCE_HASH}").as_bytes())
    )
}

struct Entry {
    stem: String,
    path: PathBuf,
    model: Option<linkage_spec::ir::Model>,
}

/// Directory of the project's `target/` from `OUT_DIR` (target/<profile>/build/<pkg>/out).
fn cache_dir(out: &Path) -> PathBuf {
    let target = out.ancestors().nth(4).unwrap_or(out);
    target.join("biomotion-cache")
}

const OUTPUTS: [&str; 5] = [
    "rs",
    "equations.txt",
    "equations.tex",
    "stats.json",
    "seconds",
];

/// The build script's entry point: the build itself, or one of the worker modes the
/// build (or a test) starts this same binary in.
pub fn run() {
    match std::env::var("BIOMOTION_WORKER").as_deref() {
        Err(_) => build(),
        Ok("derive") => worker_derive(),
        Ok("symbolic-checks") => crate::checks::main(),
        Ok("bench-derive") => crate::checks::bench_derive(),
        Ok(other) => {
            eprintln!("biomotion build script: unknown BIOMOTION_WORKER `{other}` (derive, symbolic-checks, bench-derive)");
            std::process::exit(2);
        }
    }
}

/// The model files of a directory, sorted (none when it does not exist).
fn model_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .collect();
    files.sort();
    files
}

/// Reads and checks one declaration (no algebra).  `None`, with the errors printed as
/// warnings, when it has errors: the `linkage!` macro reports them at their spans.
fn read_entry(path: &Path, rel_dir: &str) -> Entry {
    println!("cargo:rerun-if-changed={}", path.display());
    let stem = path.file_stem().unwrap().to_string_lossy().to_string();
    let text = fs::read_to_string(path).expect("read model file");
    let rel = format!("{rel_dir}/{stem}.rs");
    let model = match linkage_spec::find_linkage(&text).and_then(|t| {
        linkage_spec::parse_model(t).map_err(|e| linkage_spec::format_error(&rel, &e))
    }) {
        Ok(m) if m.name == stem => Some(m),
        Ok(m) => {
            // the macro reports this at the `name` token
            println!(
                "cargo:warning={rel} declares `name: {}`; a model's name must equal its file stem",
                m.name
            );
            None
        }
        Err(msg) => {
            for line in msg.lines() {
                println!("cargo:warning={line}");
            }
            None
        }
    };
    Entry {
        stem,
        path: path.to_path_buf(),
        model,
    }
}

/// The module name of a model file in `models_index.rs`: the stem when it is an
/// identifier (raw for a keyword that allows it), else a placeholder, so that the
/// file is still compiled and its `linkage!` reports the bad name at its token.
fn module_ident(stem: &str, k: usize) -> String {
    let ident = !stem.is_empty()
        && stem.chars().all(|c| c == '_' || c.is_ascii_alphanumeric())
        && !stem.starts_with(|c: char| c.is_ascii_digit())
        && stem != "_";
    if !ident {
        return format!("invalid_model_file_{k}");
    }
    if linkage_spec::is_rust_keyword(stem) {
        return if ["crate", "self", "super", "Self"].contains(&stem) {
            format!("invalid_model_file_{k}")
        } else {
            format!("r#{stem}")
        };
    }
    stem.to_string()
}

fn build() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let models_dir = manifest.join("models");
    let test_models_dir = manifest.join("tests").join("models");
    println!("cargo:rerun-if-changed={}", models_dir.display());
    println!("cargo:rerun-if-changed={}", test_models_dir.display());
    // the symbolic test binary and the derivation bench start this binary as a worker
    if let Ok(exe) = std::env::current_exe() {
        println!("cargo:rustc-env=BIOMOTION_BUILD_SCRIPT={}", exe.display());
    }
    let out_models = out.join("models");
    fs::create_dir_all(&out_models).expect("create OUT_DIR/models");
    let cache = cache_dir(&out);
    fs::create_dir_all(&cache).expect("create target/biomotion-cache");

    // --- read and check every declaration (no algebra yet) ----------------------------
    let entries: Vec<Entry> = model_files(&models_dir)
        .iter()
        .map(|p| read_entry(p, "models"))
        .collect();
    let mut test_entries: Vec<Entry> = model_files(&test_models_dir)
        .iter()
        .map(|p| read_entry(p, "tests/models"))
        .collect();
    for t in &mut test_entries {
        if entries.iter().any(|e| e.stem == t.stem) {
            println!(
                "cargo:warning=tests/models/{}.rs has the name of a model under models/; rename it",
                t.stem
            );
            t.model = None;
        }
    }

    // --- misses are derived by a worker, then every entry is copied out --------------
    let keyed: Vec<(&linkage_spec::ir::Model, &Path, PathBuf)> = entries
        .iter()
        .chain(&test_entries)
        .filter_map(|e| {
            let m = e.model.as_ref()?;
            Some((
                m,
                e.path.as_path(),
                cache.join(format!("{}-{}", m.name, cache_key(m))),
            ))
        })
        .collect();
    for (m, path, dir) in &keyed {
        let cached = OUTPUTS
            .iter()
            .all(|x| dir.join(format!("model.{x}")).exists());
        if !cached {
            // one worker per model: Symbolica orders terms by the order its symbols were
            // made in, so a model derived after others would come out in other (equal)
            // terms; alone in its process, a model's source depends on its declaration
            derive_in_worker(path, dir);
            prune_stale(&cache, &m.name, dir);
        }
        copy_out(dir, &out_models, &m.name);
    }

    // --- the module index ----------------------------------------------------------------
    let mut idx = String::new();
    let _ = writeln!(
        idx,
        "// @generated by {GENERATOR}: one module per file under models/."
    );
    for (k, e) in entries.iter().enumerate() {
        let _ = writeln!(
            idx,
            "#[path = {:?}]\npub mod {};",
            e.path.display().to_string(),
            module_ident(&e.stem, k)
        );
    }
    let valid: Vec<&str> = entries
        .iter()
        .filter(|e| e.model.is_some())
        .map(|e| e.stem.as_str())
        .collect();
    let _ = writeln!(
        idx,
        "\n/// Names of all models, sorted.\npub const NAMES: &[&str] = &{valid:?};\n"
    );
    let _ = writeln!(idx, "/// A model by name, with its default parameters.\npub fn by_name(name: &str) -> Option<Box<dyn ::biomotion_runtime::Model>> {{\n    match name {{");
    for (k, e) in entries.iter().enumerate() {
        if e.model.is_some() {
            let _ = writeln!(
                idx,
                "        {:?} => Some(Box::new({}::Model::default())),",
                e.stem,
                module_ident(&e.stem, k)
            );
        }
    }
    let _ = writeln!(idx, "        _ => None,\n    }}\n}}");
    write_if_changed(&out.join("models_index.rs"), idx.as_bytes());
}

/// Seconds a build waits for Symbolica when it refuses to start (another unlicensed
/// instance of this user that is not a biomotion build); `BIOMOTION_SYMBOLICA_WAIT`.
const DEFAULT_WAIT_SECONDS: u64 = 300;

/// Runs this binary as the derivation worker of the model file `model` into the cache
/// entry `entry`; waits and retries while Symbolica refuses to start, then fails with
/// what to do.
fn derive_in_worker(model: &Path, entry: &Path) {
    use std::time::{Duration, Instant};
    let exe = std::env::current_exe().expect("the build script's own path");
    let wait = std::env::var("BIOMOTION_SYMBOLICA_WAIT")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
        .unwrap_or(DEFAULT_WAIT_SECONDS);
    let start = Instant::now();
    loop {
        let status = std::process::Command::new(&exe)
            .env("BIOMOTION_WORKER", "derive")
            .env("BIOMOTION_MODEL_FILE", model)
            .env("BIOMOTION_CACHE_ENTRY", entry)
            .status()
            .unwrap_or_else(|e| {
                panic!("cannot start the derivation worker {}: {e}", exe.display())
            });
        if status.success() {
            return;
        }
        if !refused(&status) {
            eprintln!(
                "biomotion: deriving the models failed ({status}); the messages above say why"
            );
            std::process::exit(1);
        }
        if start.elapsed() >= Duration::from_secs(wait) {
            eprintln!(
                "biomotion: Symbolica refused to start for {wait} s: another unlicensed Symbolica instance of this \
                 user is running that is not a biomotion build (a Python session, another project). \
                 Close it, or set SYMBOLICA_LICENSE to your licence key, then run the build again \
                 (BIOMOTION_SYMBOLICA_WAIT sets how long a build waits, in seconds)."
            );
            std::process::exit(1);
        }
        eprintln!(
            "biomotion: Symbolica refused to start (another unlicensed instance of this user is running); retrying in 5 s, for up to {wait} s"
        );
        std::thread::sleep(Duration::from_secs(5));
    }
}

/// Symbolica refuses a second unlicensed instance by aborting the process.
fn refused(status: &std::process::ExitStatus) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        status.signal() == Some(6)
    }
    #[cfg(not(unix))]
    {
        status.code() == Some(3) || status.code().is_none()
    }
}

/// The worker: derives one model (`BIOMOTION_MODEL_FILE`) into its cache entry
/// (`BIOMOTION_CACHE_ENTRY`), on this process's main thread, under the per-user lock held
/// until the process exits.
fn worker_derive() {
    let var =
        |k: &str| PathBuf::from(std::env::var_os(k).unwrap_or_else(|| panic!("{k} is not set")));
    let (path, dir) = (var("BIOMOTION_MODEL_FILE"), var("BIOMOTION_CACHE_ENTRY"));
    if let Err(e) = crate::symbolica_lock::hold() {
        eprintln!("biomotion: {e}");
        std::process::exit(1);
    }
    let src = fs::read_to_string(&path).expect("read model file");
    let rel = path
        .strip_prefix(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default())
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| path.display().to_string());
    let m = linkage_spec::find_linkage(&src)
        .and_then(|t| {
            linkage_spec::parse_model(t).map_err(|e| linkage_spec::format_error(&rel, &e))
        })
        .unwrap_or_else(|e| panic!("{e}"));
    derive_entry(&m, &rel, &dir);
}

/// Derives one model and publishes its cache entry atomically (written to a temporary
/// directory, then renamed).
fn derive_entry(m: &linkage_spec::ir::Model, source: &str, dir: &Path) {
    let cache = dir.parent().expect("cache entry in the cache directory");
    let g = crate::generate(m, source);
    let tmp = cache.join(format!(".{}-tmp-{}", m.name, std::process::id()));
    let _ = fs::remove_dir_all(&tmp);
    fs::create_dir_all(&tmp).expect("cache temp dir");
    let stats = format!(
        "{{\"model\": {:?}, \"coordinates\": {}, \"derive_seconds\": {:.6}, \"ops_mass_forcing\": {}, \"ops_jacobian\": {}, \"quantities\": {}, \"rust_bytes\": {}}}\n",
        m.name,
        m.coordinates.len(),
        g.seconds,
        g.ops_mass_forcing,
        g.ops_jacobian,
        g.quantities,
        g.rust.len()
    );
    fs::write(tmp.join("model.rs"), &g.rust).unwrap();
    fs::write(tmp.join("model.equations.txt"), &g.text).unwrap();
    fs::write(tmp.join("model.equations.tex"), &g.latex).unwrap();
    fs::write(tmp.join("model.stats.json"), &stats).unwrap();
    fs::write(tmp.join("model.seconds"), format!("{:.6}\n", g.seconds)).unwrap();
    let _ = fs::remove_dir_all(dir);
    fs::rename(&tmp, dir).expect("publish cache entry");
    eprint!("derived {stats}");
}

/// Leaves an identical file untouched, so that rustc sees no change.
fn write_if_changed(dst: &Path, new: &[u8]) {
    if fs::read(dst).ok().as_deref() != Some(new) {
        fs::write(dst, new).unwrap_or_else(|e| panic!("write {}: {e}", dst.display()));
    }
}

fn copy_out(dir: &Path, out_models: &Path, name: &str) {
    for x in OUTPUTS {
        let dst = out_models.join(format!("{name}.{x}"));
        let src = dir.join(format!("model.{x}"));
        let new = fs::read(&src).expect("read cache entry");
        write_if_changed(&dst, &new);
    }
}

/// Remove older cache entries of a model once a new one is published.
fn prune_stale(cache: &Path, name: &str, keep: &Path) {
    let prefix = format!("{name}-");
    for e in fs::read_dir(cache).into_iter().flatten().flatten() {
        let p = e.path();
        let file = e.file_name().to_string_lossy().to_string();
        let is_entry = file
            .strip_prefix(&prefix)
            .is_some_and(|h| h.len() == 16 && h.chars().all(|c| c.is_ascii_hexdigit()));
        if is_entry && p != keep {
            let _ = fs::remove_dir_all(&p);
        }
    }
}
