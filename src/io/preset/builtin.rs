//! The presets compiled into the binary, by name: everything in
//! `presets/` that needs no other file.

/// Name and text of each built-in preset.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "daytona_beach_cyclic",
        include_str!("../../../presets/daytona_beach_cyclic.toml"),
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
];

/// The console's preset when none is named.
pub const DEFAULT_PRESET: &str = "daytona_beach_cyclic";
