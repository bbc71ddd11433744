//! The presets compiled into the binary, by name: everything in
//! `presets/` that needs no other file; and how a file-or-name argument
//! finds a shipped text (presets and sweeps alike).

use crate::error::InputError;
use std::path::{Path, PathBuf};

/// A file-or-name argument: `Ok(None)` when `arg` is a file that exists
/// (read it), else the shipped text named by its stem with the path to
/// report it under (`presets/NAME.toml (built in)`), else an error naming
/// `arg` and listing the shipped names: "no such file, nor a {what}
/// ({listed}: …)".
pub fn shipped(
    arg: &Path,
    texts: &[(&str, &'static str)],
    what: &str,
    listed: &str,
) -> Result<Option<(&'static str, PathBuf)>, InputError> {
    if arg.exists() {
        return Ok(None);
    }
    let name = arg.file_stem().and_then(|s| s.to_str()).unwrap_or_default();
    match texts.iter().find(|(n, _)| *n == name) {
        Some((n, text)) => Ok(Some((
            text,
            PathBuf::from(format!("presets/{n}.toml (built in)")),
        ))),
        None => Err(InputError::File {
            path: arg.to_path_buf(),
            line: None,
            message: format!(
                "no such file, nor a {what} ({listed}: {})",
                texts.iter().map(|b| b.0).collect::<Vec<_>>().join(", ")
            ),
        }),
    }
}

/// Name and text of each built-in preset.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "teaching_liquefaction",
        include_str!("../../../presets/teaching_liquefaction.toml"),
    ),
    (
        "daytona_beach_cyclic",
        include_str!("../../../presets/daytona_beach_cyclic.toml"),
    ),
    (
        "ottawa_rounded_periodic",
        include_str!("../../../presets/ottawa_rounded_periodic.toml"),
    ),
    (
        "teaching_consolidation",
        include_str!("../../../presets/teaching_consolidation.toml"),
    ),
    (
        "ottawa_rounded_cyclic",
        include_str!("../../../presets/ottawa_rounded_cyclic.toml"),
    ),
    (
        "glass_beads_pluviation",
        include_str!("../../../presets/glass_beads_pluviation.toml"),
    ),
    (
        "glass_beads_compaction",
        include_str!("../../../presets/glass_beads_compaction.toml"),
    ),
    (
        "ottawa_rounded_pluviation",
        include_str!("../../../presets/ottawa_rounded_pluviation.toml"),
    ),
    (
        "ottawa_rounded_compaction",
        include_str!("../../../presets/ottawa_rounded_compaction.toml"),
    ),
    (
        "daytona_beach_pluviation",
        include_str!("../../../presets/daytona_beach_pluviation.toml"),
    ),
    (
        "daytona_beach_compaction",
        include_str!("../../../presets/daytona_beach_compaction.toml"),
    ),
    (
        "ottawa_angular_pluviation",
        include_str!("../../../presets/ottawa_angular_pluviation.toml"),
    ),
    (
        "ottawa_angular_compaction",
        include_str!("../../../presets/ottawa_angular_compaction.toml"),
    ),
    (
        "paper_glass_beads_pluviation",
        include_str!("../../../presets/paper_glass_beads_pluviation.toml"),
    ),
    (
        "paper_glass_beads_compaction",
        include_str!("../../../presets/paper_glass_beads_compaction.toml"),
    ),
    (
        "paper_ottawa_rounded_pluviation",
        include_str!("../../../presets/paper_ottawa_rounded_pluviation.toml"),
    ),
    (
        "paper_ottawa_rounded_compaction",
        include_str!("../../../presets/paper_ottawa_rounded_compaction.toml"),
    ),
    (
        "paper_michigan_dune_pluviation",
        include_str!("../../../presets/paper_michigan_dune_pluviation.toml"),
    ),
    (
        "paper_michigan_dune_compaction",
        include_str!("../../../presets/paper_michigan_dune_compaction.toml"),
    ),
    (
        "paper_syncrude_tailings_pluviation",
        include_str!("../../../presets/paper_syncrude_tailings_pluviation.toml"),
    ),
    (
        "paper_syncrude_tailings_compaction",
        include_str!("../../../presets/paper_syncrude_tailings_compaction.toml"),
    ),
    (
        "paper_daytona_beach_pluviation",
        include_str!("../../../presets/paper_daytona_beach_pluviation.toml"),
    ),
    (
        "paper_daytona_beach_compaction",
        include_str!("../../../presets/paper_daytona_beach_compaction.toml"),
    ),
    (
        "paper_ottawa_angular_pluviation",
        include_str!("../../../presets/paper_ottawa_angular_pluviation.toml"),
    ),
    (
        "paper_ottawa_angular_compaction",
        include_str!("../../../presets/paper_ottawa_angular_compaction.toml"),
    ),
    (
        "paper_ottawa_rounded_cyclic",
        include_str!("../../../presets/paper_ottawa_rounded_cyclic.toml"),
    ),
    (
        "paper_daytona_beach_cyclic",
        include_str!("../../../presets/paper_daytona_beach_cyclic.toml"),
    ),
];

/// The console's preset when none is named.
pub const DEFAULT_PRESET: &str = "teaching_liquefaction";
