//! Symbolic checks and the build's Symbolica lock, with no test harness.
//!
//! Symbolica (unlicensed) allows one instance per user, and it is compiled once, into
//! the build script: this binary links no Symbolica.  It starts the build-script binary
//! (`BIOMOTION_BUILD_SCRIPT`, recorded by the build) as a worker that runs the symbolic
//! checks (`biomotion_codegen::checks`) on its main thread under the per-user lock, and
//! then runs two real builds of temporary projects at once, with different `TMPDIR`s,
//! which must both succeed (the lock is per user, not per temporary directory).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const BUILD_SCRIPT: &str = env!("BIOMOTION_BUILD_SCRIPT");
const MANIFEST: &str = env!("CARGO_MANIFEST_DIR");

/// The symbolic checks, in the worker; returns (passed, failed).
fn symbolic_checks() -> (usize, usize) {
    let out = Command::new(BUILD_SCRIPT)
        .env("BIOMOTION_WORKER", "symbolic-checks")
        .env("BIOMOTION_PROJECT_DIR", MANIFEST)
        .stderr(Stdio::inherit())
        .output()
        .expect("start the build script as the symbolic-checks worker");
    let text = String::from_utf8_lossy(&out.stdout);
    let mut counts = None;
    for line in text.lines() {
        // the worker's own summary is folded into this binary's one closing line
        if let Some(rest) = line.strip_prefix("symbolic: ") {
            let n: Vec<usize> = rest
                .split(|c: char| !c.is_ascii_digit())
                .filter_map(|x| x.parse().ok())
                .collect();
            counts = Some((n[0], n[1]));
        } else {
            println!("{line}");
        }
    }
    match counts {
        Some(c) if out.status.success() == (c.1 == 0) => c,
        _ => {
            println!(
                "test symbolic_checks_worker ... FAILED\n  worker ended with {} and no summary",
                out.status
            );
            (0, 1)
        }
    }
}

/// A throw-away project with one model (a copy of `models/<model>.rs`), laid out as
/// cargo lays out a build: `<root>/target/release/build/biomotion-x/out`.
fn temp_project(root: &Path, model: &str) -> (PathBuf, PathBuf) {
    let _ = std::fs::remove_dir_all(root);
    let models = root.join("models");
    std::fs::create_dir_all(&models).unwrap();
    std::fs::copy(
        Path::new(MANIFEST).join(format!("models/{model}.rs")),
        models.join(format!("{model}.rs")),
    )
    .unwrap();
    let out = root.join("target/release/build/biomotion-x/out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::create_dir_all(root.join("tmp")).unwrap();
    (root.to_path_buf(), out)
}

/// Two builds that both must derive, started together with different `TMPDIR`s: both
/// succeed (one waits for the other) and derive the same bytes, the bytes this build
/// derived for the model among all the others.
fn concurrent_builds() -> Result<(), String> {
    let base = std::env::temp_dir().join(format!("biomotion-lock-test-{}", std::process::id()));
    let model = "nlink20";
    let projects: Vec<(PathBuf, PathBuf)> = ["a", "b"]
        .iter()
        .map(|k| temp_project(&base.join(k), model))
        .collect();
    let children: Vec<_> = projects
        .iter()
        .map(|(root, out)| {
            Command::new(BUILD_SCRIPT)
                .env_remove("BIOMOTION_WORKER")
                .env("CARGO_MANIFEST_DIR", root)
                .env("OUT_DIR", out)
                .env("TMPDIR", root.join("tmp"))
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .map_err(|e| format!("cannot start a build: {e}"))
        })
        .collect::<Result<_, _>>()?;
    let mut outputs = Vec::new();
    for (child, (_, out)) in children.into_iter().zip(&projects) {
        let o = child.wait_with_output().map_err(|e| e.to_string())?;
        if !o.status.success() {
            return Err(format!(
                "a build ended with {}: {}",
                o.status,
                String::from_utf8_lossy(&o.stderr)
            ));
        }
        let rs = std::fs::read(out.join(format!("models/{model}.rs")))
            .map_err(|e| format!("no generated model in {}: {e}", out.display()))?;
        outputs.push(rs);
    }
    if outputs[0] != outputs[1] {
        return Err("the two builds generated different bytes for the same model".into());
    }
    // derived alone, it is the same as derived beside every other model in this build
    let here = std::fs::read(format!("{}/models/{model}.rs", env!("OUT_DIR")))
        .map_err(|e| format!("this build's {model}: {e}"))?;
    if outputs[0] != here {
        return Err(format!(
            "{model} derived alone differs from this build's {model}: the generated source depends on what else was derived"
        ));
    }
    let _ = std::fs::remove_dir_all(&base);
    Ok(())
}

fn main() {
    let (mut passed, mut failed) = symbolic_checks();
    match concurrent_builds() {
        Ok(()) => {
            println!("test concurrent_builds_with_different_tmpdirs ... ok");
            passed += 1;
        }
        Err(e) => {
            println!("test concurrent_builds_with_different_tmpdirs ... FAILED\n  {e}");
            failed += 1;
        }
    }
    println!("\nsymbolic: {passed} passed, {failed} failed");
    if failed > 0 {
        std::process::exit(1);
    }
}
