//! The `biomotion` command line run as a user would (the built binary): running it,
//! its exit status and output, scratch directories, reading its CSV files.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

pub const BIN: &str = env!("CARGO_BIN_EXE_biomotion");

/// A fresh directory for one test's files.
pub fn scratch(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join(concat!("biomotion-", env!("CARGO_CRATE_NAME")))
        .join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

pub fn run(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .output()
        .expect("run biomotion")
}

pub fn run_stdin(args: &[&str], stdin: &str) -> Output {
    use std::io::Write;
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run biomotion");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn success(o: &Output) -> String {
    assert!(
        o.status.success(),
        "biomotion failed ({}):\n{}",
        o.status,
        stderr(o)
    );
    stdout(o)
}

pub fn failure(o: &Output) -> String {
    assert!(
        !o.status.success(),
        "biomotion should have failed:\n{}",
        stdout(o)
    );
    // 1: our error; 2: clap's usage error; anything else (101 = panic, signals) is a crash.
    assert!(
        matches!(o.status.code(), Some(1 | 2)),
        "a clean error, not a crash: {}\n{}",
        o.status,
        stderr(o)
    );
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
    stderr(o)
}

/// Header and numeric rows of a CSV file.
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}
