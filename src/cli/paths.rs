//! A command's files must be distinct: an output that is one of its inputs (or another
//! of its outputs) would be overwritten while it is read, or replace what the summary
//! says was written.  Paths are compared as the files they name (symbolic links and
//! `..` resolved; an output that does not exist yet by its directory).

use anyhow::{bail, Result};
use std::path::{Path, PathBuf};

/// The file `path` names: the canonical path of an existing file, else its
/// directory's canonical path joined with its name (as written when it has none).
fn identity(path: &Path) -> PathBuf {
    if let Ok(p) = path.canonicalize() {
        return p;
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    match (dir.canonicalize(), path.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => path.to_path_buf(),
    }
}

/// Refuse when an output (`--out FILE`, ...) names an input's file or another output's.
/// Each path comes with the flag that gave it, for the message.
pub fn distinct(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<()> {
    let named = |list: &[(&str, &Path)]| -> Vec<(String, PathBuf, PathBuf)> {
        list.iter()
            .map(|(flag, p)| (flag.to_string(), p.to_path_buf(), identity(p)))
            .collect()
    };
    let (ins, outs) = (named(inputs), named(outputs));
    for (k, (flag, path, id)) in outs.iter().enumerate() {
        if let Some((iflag, ipath, _)) = ins.iter().find(|(_, _, i)| i == id) {
            bail!(
                "{flag} {} is the input {iflag} {} (both {}): refusing to overwrite an input; write elsewhere",
                path.display(),
                ipath.display(),
                id.display()
            );
        }
        if let Some((oflag, opath, _)) = outs[..k].iter().find(|(_, _, o)| o == id) {
            bail!(
                "{oflag} {} and {flag} {} are the same file ({}): one would replace the other; give them different names",
                opath.display(),
                path.display(),
                id.display()
            );
        }
    }
    Ok(())
}
