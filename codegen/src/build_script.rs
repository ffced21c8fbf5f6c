//! What the root `build.rs` does: derive every model under `models/` into
//! `OUT_DIR`, with a cache so that an unchanged model is never derived again, and
//! a file lock around all Symbolica work so that parallel builds wait for each
//! other instead of aborting (restricted Symbolica allows one thread per user).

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

/// One lock for every build and test process of this user, whatever its target
/// directory: the restricted licence counts Symbolica threads per user.
pub fn symbolica_lock_path() -> PathBuf {
    std::env::temp_dir().join("biomotion-symbolica.lock")
}

const OUTPUTS: [&str; 4] = ["rs", "equations.txt", "equations.tex", "stats.json"];

pub fn run() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("CARGO_MANIFEST_DIR"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("OUT_DIR"));
    let models_dir = manifest.join("models");
    println!("cargo:rerun-if-changed={}", models_dir.display());
    let out_models = out.join("models");
    fs::create_dir_all(&out_models).expect("create OUT_DIR/models");
    let cache = cache_dir(&out);
    fs::create_dir_all(&cache).expect("create target/biomotion-cache");

    // --- read and check every declaration (no algebra yet) ----------------------------
    let mut files: Vec<PathBuf> = fs::read_dir(&models_dir)
        .expect("models/ directory")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .collect();
    files.sort();
    let mut entries = Vec::new();
    for path in files {
        println!("cargo:rerun-if-changed={}", path.display());
        let stem = path.file_stem().unwrap().to_string_lossy().to_string();
        let text = fs::read_to_string(&path).expect("read model file");
        let rel = format!("models/{stem}.rs");
        let model = match linkage_spec::find_linkage(&text).and_then(|t| {
            linkage_spec::parse_model(t).map_err(|e| linkage_spec::format_error(&rel, &e))
        }) {
            Ok(m) => Some(m),
            Err(msg) => {
                // the linkage! macro reports the same error at its span; skip the model
                for line in msg.lines() {
                    println!("cargo:warning={line}");
                }
                None
            }
        };
        if let Some(m) = &model {
            if m.name != stem {
                panic!(
                    "{rel} declares `name: {}`; a model's name must equal its file stem (`{stem}`)",
                    m.name
                );
            }
        }
        entries.push(Entry { stem, path, model });
    }

    // --- cache hits are copied; misses are derived under the lock ------------------------
    let mut misses = Vec::new();
    for e in &entries {
        let Some(m) = &e.model else { continue };
        let dir = cache.join(format!("{}-{}", m.name, cache_key(m)));
        if OUTPUTS
            .iter()
            .all(|x| dir.join(format!("model.{x}")).exists())
        {
            copy_out(&dir, &out_models, &m.name);
        } else {
            misses.push((m, dir));
        }
    }
    if !misses.is_empty() {
        let lock_path = symbolica_lock_path();
        let lock = fs::File::create(&lock_path).expect("create lock file");
        // blocks until no other build holds it: Symbolica allows one thread per user
        lock.lock()
            .unwrap_or_else(|e| panic!("cannot lock {}: {e}", lock_path.display()));
        for (m, dir) in misses {
            let source = format!("models/{}.rs", m.name);
            let g = crate::generate(m, &source);
            let tmp = cache.join(format!(".{}-tmp", m.name));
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
            let _ = fs::remove_dir_all(&dir);
            fs::rename(&tmp, &dir).expect("publish cache entry");
            prune_stale(&cache, &m.name, &dir);
            copy_out(&dir, &out_models, &m.name);
            eprint!("derived {stats}");
        }
        lock.unlock().ok();
    }

    // --- the module index ----------------------------------------------------------------
    let mut idx = String::new();
    let _ = writeln!(
        idx,
        "// @generated by {GENERATOR}: one module per file under models/."
    );
    for e in &entries {
        let _ = writeln!(
            idx,
            "#[path = {:?}]\npub mod {};",
            e.path.display().to_string(),
            e.stem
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
    for v in &valid {
        let _ = writeln!(
            idx,
            "        {v:?} => Some(Box::new({v}::Model::default())),"
        );
    }
    let _ = writeln!(idx, "        _ => None,\n    }}\n}}");
    fs::write(out.join("models_index.rs"), idx).expect("write models_index.rs");
}

fn copy_out(dir: &Path, out_models: &Path, name: &str) {
    for x in OUTPUTS {
        let dst = out_models.join(format!("{name}.{x}"));
        let src = dir.join(format!("model.{x}"));
        let new = fs::read(&src).expect("read cache entry");
        // leave an identical file untouched so rustc sees no change
        if fs::read(&dst).ok().as_deref() != Some(&new[..]) {
            fs::write(&dst, new).expect("write OUT_DIR model");
        }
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
