//! The errors of the engine: bad scenes and bad input files (the user's to
//! fix, exit code 2) and numerical instability found while stepping (exit
//! code 1). Every message names what it is about: the file and line, or the
//! step, the grain and the quantity.

use crate::math::Real;
use std::path::PathBuf;

/// A problem with what the user gave: a scene, a parameter or a file.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum InputError {
    /// A parameter or scene field outside its allowed range.
    #[error("{field} = {value}: {allowed}")]
    OutOfRange {
        /// Name of the field, e.g. `params.kn`.
        field: String,
        /// The value given, as text.
        value: String,
        /// What is allowed, e.g. "must be finite and > 0 (N/m)".
        allowed: String,
    },
    /// A scene that cannot be simulated at all.
    #[error("invalid scene: {0}")]
    Scene(String),
    /// A file that cannot be read or is malformed.
    #[error("{}{}: {message}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    File {
        /// The file.
        path: PathBuf,
        /// The 1-based line, where one is to blame.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
}

impl InputError {
    /// A TOML parse error in `text` (the contents of `path`), at its line.
    pub fn toml(path: &std::path::Path, text: &str, e: &toml::de::Error) -> Self {
        InputError::File {
            path: path.to_path_buf(),
            line: e.span().map(|s| text[..s.start].matches('\n').count() + 1),
            message: e.message().to_string(),
        }
    }

    /// Shorthand for [`InputError::OutOfRange`].
    pub fn range(field: &str, value: impl std::fmt::Display, allowed: &str) -> Self {
        InputError::OutOfRange {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}

/// The engine found that the integration has gone wrong and stopped.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum SimError {
    /// A position, velocity or spin became NaN or infinite.
    #[error("unstable at step {step}: grain {grain}: {quantity} is not finite ({value}); reduce the time step or the stiffness")]
    NonFinite {
        /// The step at which it was found.
        step: u64,
        /// The grain.
        grain: u32,
        /// Which quantity, e.g. "velocity".
        quantity: &'static str,
        /// Its value.
        value: Real,
    },
    /// Kinetic plus elastic energy grew beyond all the work put in.
    #[error("unstable at step {step}: kinetic + elastic energy {energy:.3e} J exceeds twice the energy put in ({budget:.3e} J); the fastest grain is {grain} with kinetic energy {grain_kinetic:.3e} J; reduce the time step or the stiffness")]
    RunawayEnergy {
        /// The step.
        step: u64,
        /// The grain with the largest kinetic energy.
        grain: u32,
        /// Its kinetic energy (J).
        grain_kinetic: Real,
        /// Kinetic + elastic energy of the system (J).
        energy: Real,
        /// Initial energy + external work (J).
        budget: Real,
    },
    /// Two grains (or a grain and a wall) overlap by more than a grain radius.
    #[error("unstable at step {step}: grain {grain} overlaps {other} by {overlap:.3e} m, more than the radius {radius:.3e} m; reduce the time step, the loading rate or the initial overlaps")]
    DeepOverlap {
        /// The step.
        step: u64,
        /// The grain.
        grain: u32,
        /// What it overlaps: "grain N" or "the left wall", etc.
        other: String,
        /// The overlap (m).
        overlap: Real,
        /// The radius it exceeds (m): the larger equivalent grain radius.
        radius: Real,
    },
    /// Walls moved past each other.
    #[error("step {step}: the walls would invert the box ({axis} extent {extent:.3e} m); stop the wall motion earlier")]
    WallsInverted {
        /// The step.
        step: u64,
        /// "horizontal" or "vertical".
        axis: &'static str,
        /// The extent that became non-positive (m).
        extent: Real,
    },
}
