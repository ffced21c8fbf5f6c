//! The per-user lock every process takes before its first Symbolica call.
//!
//! Unlicensed Symbolica allows one instance per user at a time and aborts a second
//! one.  So the lock is per user whatever the environment (not under `$TMPDIR`, which
//! an editor's background build and a terminal build may set differently), and it is
//! held until the process exits: the OS releases it then, once the process can no
//! longer touch Symbolica.  A process that finds the lock taken waits, saying whom it
//! waits for.

use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::PathBuf;
use std::sync::OnceLock;

/// The lock file of this user: `/tmp/biomotion-symbolica-<uid>.lock` on Unix (one
/// place for every process of the user, whatever `TMPDIR` says).
pub fn lock_path() -> PathBuf {
    #[cfg(unix)]
    {
        PathBuf::from(format!("/tmp/biomotion-symbolica-{}.lock", user_id()))
    }
    #[cfg(not(unix))]
    {
        let user = std::env::var("USERNAME").unwrap_or_else(|_| "user".into());
        std::env::temp_dir().join(format!("biomotion-symbolica-{user}.lock"))
    }
}

/// The real user id of this process (the owner of `/proc/self` on Linux; else the
/// owner of a file this process creates).
#[cfg(unix)]
fn user_id() -> u32 {
    use std::os::unix::fs::MetadataExt;
    if let Ok(m) = std::fs::metadata("/proc/self") {
        return m.uid();
    }
    let probe = std::env::temp_dir().join(format!("biomotion-uid-probe-{}", std::process::id()));
    let uid = File::create(&probe)
        .and_then(|f| f.metadata())
        .map(|m| m.uid())
        .unwrap_or(0);
    let _ = std::fs::remove_file(&probe);
    uid
}

static HELD: OnceLock<File> = OnceLock::new();

/// Takes the lock (waiting for another holder) and keeps it until the process exits.
/// Idempotent within a process.  Errors say what to do.
pub fn hold() -> Result<(), String> {
    if HELD.get().is_some() {
        return Ok(());
    }
    let path = lock_path();
    let mut file = OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| {
            format!(
                "cannot open the Symbolica lock `{}`: {e}; remove it if it belongs to another user's old run",
                path.display()
            )
        })?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            eprintln!(
                "biomotion: waiting for the Symbolica lock `{}`, held by {} (unlicensed Symbolica runs one instance per user; this build continues when that process ends)",
                path.display(),
                if holder.trim().is_empty() { "another process".to_string() } else { holder.trim().to_string() }
            );
            file.lock()
                .map_err(|e| format!("cannot take the Symbolica lock `{}`: {e}", path.display()))?;
        }
        Err(std::fs::TryLockError::Error(e)) => {
            return Err(format!(
                "cannot take the Symbolica lock `{}`: {e}",
                path.display()
            ))
        }
    }
    // who holds it, for the message of the next process that waits
    let _ = file.set_len(0);
    let _ = file.seek(SeekFrom::Start(0));
    let exe = std::env::current_exe()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    let _ = writeln!(file, "pid {} ({exe})", std::process::id());
    let _ = file.flush();
    let _ = HELD.set(file);
    Ok(())
}
