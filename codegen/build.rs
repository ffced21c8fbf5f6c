//! Hash of the generator's own source, so that the model cache of the root build
//! script is invalidated whenever the generator changes (not only on version bumps).
use std::{env, fs, path::Path};

fn visit(dir: &Path, files: &mut Vec<std::path::PathBuf>) {
    for e in fs::read_dir(dir).expect("read codegen/src").flatten() {
        let p = e.path();
        if p.is_dir() {
            visit(&p, files);
        } else if p.extension().is_some_and(|x| x == "rs") {
            files.push(p);
        }
    }
}

fn main() {
    let root = Path::new(&env::var("CARGO_MANIFEST_DIR").unwrap()).to_path_buf();
    let mut files = Vec::new();
    visit(&root.join("src"), &mut files);
    visit(&root.join("../spec/src"), &mut files);
    files.sort();
    // FNV-1a, 64 bit: tiny, stable across compilers (std's hasher is not)
    let mut h: u64 = 0xcbf29ce484222325;
    for f in &files {
        println!("cargo:rerun-if-changed={}", f.display());
        for b in fs::read(f).unwrap() {
            h ^= b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
    }
    println!("cargo:rustc-env=BIOMOTION_CODEGEN_SOURCE_HASH={h:016x}");
}
