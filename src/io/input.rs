//! Reading an input file: presets, packings, outlines, images, sweeps and
//! checkpoints all come through here, so each is checked the same way — it
//! must be a regular file (a FIFO would block and `/dev/zero` would never
//! end), of a size the machine can hold, and text loses a UTF-8 byte-order
//! mark. Errors name the file.

use crate::error::InputError;
use std::path::Path;

/// The largest input file read (bytes): far above any real preset,
/// packing or checkpoint, far below what would exhaust memory.
pub const MAX_BYTES: u64 = 1 << 30;

fn err(path: &Path, message: String) -> InputError {
    InputError::File {
        path: path.to_path_buf(),
        line: None,
        message,
    }
}

/// Checks that `path` is a regular file of at most [`MAX_BYTES`].
pub fn check_file(path: &Path) -> Result<(), InputError> {
    let meta = std::fs::metadata(path).map_err(|e| err(path, format!("cannot read: {e}")))?;
    let kind = meta.file_type();
    if !kind.is_file() {
        let what = if kind.is_dir() {
            "a directory"
        } else {
            special_kind(&kind)
        };
        return Err(err(
            path,
            format!("is {what}, not a regular file; give the path of a file"),
        ));
    }
    if meta.len() > MAX_BYTES {
        return Err(err(
            path,
            format!(
                "is {} bytes; input files are read whole and must be at most {MAX_BYTES} bytes",
                meta.len()
            ),
        ));
    }
    Ok(())
}

#[cfg(unix)]
fn special_kind(kind: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_char_device() {
        "a character device"
    } else if kind.is_block_device() {
        "a block device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "not a file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::FileType) -> &'static str {
    "not a file"
}

/// The bytes of the regular file `path`.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, InputError> {
    check_file(path)?;
    std::fs::read(path).map_err(|e| err(path, format!("cannot read: {e}")))
}

/// The text of the regular file `path`, without a UTF-8 byte-order mark.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let bytes = read_bytes(path)?;
    let mut text = String::from_utf8(bytes).map_err(|e| {
        err(
            path,
            format!(
                "is not UTF-8 text (byte {} is invalid)",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..3);
    }
    Ok(text)
}
