//! One writer per output directory. `run`, `resume`, `sweep` and
//! `accuracy` hold an advisory lock on `DIR/.grainlab.lock` while they
//! write into `DIR`; a second command on the same directory is refused,
//! naming the holder. The operating system drops the lock when its holder
//! exits, however it exits (kill -9 included), so a lock is never stale;
//! the file itself stays and only says who held it last.
//!
//! Taking the lock also clears what an earlier writer may have left: its
//! temporary files (a kill between write and rename).

use super::output::remove_stale_temps;
use crate::error::InputError;
use std::io::{Read, Seek, Write};
use std::path::Path;

/// The lock file's name inside the directory.
pub const LOCK_FILE: &str = ".grainlab.lock";

/// Held while writing into a directory; dropping it releases the lock.
#[derive(Debug)]
pub struct DirLock {
    _file: std::fs::File,
}

fn err(dir: &Path, message: String) -> InputError {
    InputError::File {
        path: dir.to_path_buf(),
        line: None,
        message,
    }
}

/// Creates `dir` if need be and locks it for `command` (e.g. `grainlab
/// run`), then removes stale temporary files. Errors name the directory,
/// and the holder when another command has it.
pub fn lock(dir: &Path, command: &str) -> Result<DirLock, InputError> {
    std::fs::create_dir_all(dir).map_err(|e| err(dir, format!("cannot create: {e}")))?;
    let path = dir.join(LOCK_FILE);
    let mut file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .map_err(|e| err(&path, format!("cannot create the lock file: {e}")))?;
    match file.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut holder = String::new();
            let _ = file.read_to_string(&mut holder);
            let holder = holder.trim();
            return Err(err(
                dir,
                format!(
                    "in use by another grainlab ({}); wait for it to finish or give another output directory",
                    if holder.is_empty() {
                        "that has not said who it is yet".to_string()
                    } else {
                        holder.replace('\n', ", ")
                    }
                ),
            ));
        }
        Err(std::fs::TryLockError::Error(e)) => {
            return Err(err(&path, format!("cannot lock: {e}")));
        }
    }
    let started = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let who = format!(
        "{command}, pid {}, started at unix time {started}\n",
        std::process::id()
    );
    file.set_len(0)
        .and_then(|()| file.rewind())
        .and_then(|()| file.write_all(who.as_bytes()))
        .and_then(|()| file.flush())
        .map_err(|e| err(&path, format!("cannot write: {e}")))?;
    remove_stale_temps(dir).map_err(|e| err(dir, format!("cannot clear temporary files: {e}")))?;
    Ok(DirLock { _file: file })
}
