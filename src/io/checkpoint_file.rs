//! The checkpoint file (`checkpoint.json`, `final_state.json`): a run's
//! checkpoint inside an envelope that names the format, its version, the
//! grainlab that wrote it and the SHA-256 of the body. A truncated, damaged
//! or hand-edited file, or one of another format version, is refused
//! before anything in it is trusted; a body that passes is then checked
//! field by field ([`Run::restore`]).

use crate::error::InputError;
use crate::protocol::{Run, RunCheckpoint};
use serde::Deserialize;
use serde_json::value::RawValue;
use sha2::{Digest, Sha256};
use std::path::Path;

/// What the envelope's `format` says.
pub const FORMAT: &str = "grainlab checkpoint";
/// The version of the body's layout this grainlab writes and reads.
pub const VERSION: u32 = 1;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Envelope<'a> {
    format: String,
    version: u32,
    grainlab: String,
    sha256: String,
    #[serde(borrow)]
    run: &'a RawValue,
}

/// A checkpoint read from a file.
pub struct Loaded {
    /// The checkpoint, not yet checked field by field.
    pub checkpoint: RunCheckpoint,
    /// The grainlab version that wrote it.
    pub written_by: String,
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The file's text for the checkpoint of `run`.
pub fn to_string(run: &Run) -> String {
    wrap(&serde_json::to_string(&run.checkpoint()).expect("checkpoints serialise"))
}

/// The file's text for a checkpoint body (JSON): the envelope with this
/// version and the body's SHA-256.
pub fn wrap(body: &str) -> String {
    format!(
        "{{\"format\":\"{FORMAT}\",\"version\":{VERSION},\"grainlab\":\"{}\",\"sha256\":\"{}\",\"run\":{body}}}\n",
        env!("CARGO_PKG_VERSION"),
        sha256_hex(body.as_bytes())
    )
}

/// Reads the checkpoint in `text`, the contents of `path`. Errors name the
/// file, and the line or the field.
pub fn parse(path: &Path, text: &str) -> Result<Loaded, InputError> {
    let file = |line: Option<usize>, message: String| InputError::File {
        path: path.to_path_buf(),
        line,
        message,
    };
    // Before the envelope, a checkpoint was the bare body.
    if text.starts_with("{\"sim\":") {
        return Err(file(
            None,
            "an unversioned checkpoint of an older grainlab (before format version 1): it has no checksum and cannot be trusted; rerun from preset.toml".into(),
        ));
    }
    let envelope: Envelope = serde_json::from_str(text).map_err(|e| {
        file(
            Some(e.line()),
            format!("not a grainlab checkpoint ({e}); a checkpoint is written by `grainlab run --checkpoint-every`"),
        )
    })?;
    if envelope.format != FORMAT {
        return Err(file(
            None,
            format!("format = {:?}: must be {FORMAT:?}", envelope.format),
        ));
    }
    if envelope.version != VERSION {
        return Err(file(
            None,
            format!(
                "version = {}: this grainlab ({}) reads checkpoint version {VERSION} only; resume with grainlab {}, which wrote it, or rerun from preset.toml",
                envelope.version,
                env!("CARGO_PKG_VERSION"),
                envelope.grainlab
            ),
        ));
    }
    let body = envelope.run.get();
    let sum = sha256_hex(body.as_bytes());
    if sum != envelope.sha256 {
        return Err(file(
            None,
            format!(
                "sha256 = {}: the body's is {sum}; the file is damaged or was edited, so it cannot be trusted (rerun from preset.toml)",
                envelope.sha256
            ),
        ));
    }
    let mut de = serde_json::Deserializer::from_str(body);
    let checkpoint: RunCheckpoint = serde_path_to_error::deserialize(&mut de)
        .map_err(|e| file(None, format!("checkpoint.{}: {}", e.path(), e.inner())))?;
    Ok(Loaded {
        checkpoint,
        written_by: envelope.grainlab,
    })
}

/// Reads the checkpoint file at `path`; see [`parse`].
pub fn read(path: &Path) -> Result<Loaded, InputError> {
    let text = super::input::read_text(path)?;
    parse(path, &text)
}
