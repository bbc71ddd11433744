//! `grainlab accuracy`: what a faster setting costs in accuracy. Three
//! studies, each a table of settings with their errors against a reference
//! run and their wall time: the time-step factor and bound
//! ([`timestep`]), disks per clump ([`clumps`]) and the loading rate
//! ([`rate`]). [`report`] writes them as markdown, CSV and a log–log SVG of
//! error against wall time per study.

pub mod clumps;
pub mod rate;
pub mod report;
pub mod sample;
pub mod timestep;

use crate::error::InputError;
use crate::protocol::RunError;
use std::path::PathBuf;

/// How much to run.
#[derive(Debug, Clone)]
pub struct Options {
    /// The short variant (under 5 minutes on 2 cores): smaller samples,
    /// fewer cycles, the slowest loading rate left out.
    pub quick: bool,
    /// Shape library directory.
    pub library: PathBuf,
    /// Where the fitted libraries of the disk-budget study go.
    pub work: PathBuf,
    /// Print each run as it ends.
    pub verbose: bool,
}

/// One setting of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The setting, e.g. `clump 0.8`.
    pub setting: String,
    /// Wall time of the run (s).
    pub wall_s: f64,
    /// One value per quantity of the study (NaN: not measured).
    pub values: Vec<f64>,
}

/// One study.
#[derive(Debug, Clone, PartialEq)]
pub struct Study {
    /// File stem: `timestep`, `clumps`, `rate`.
    pub key: &'static str,
    /// Title.
    pub title: String,
    /// The setting column's name.
    pub setting: String,
    /// The quantities (columns), errors unless named otherwise.
    pub quantities: Vec<String>,
    /// Which columns are errors to plot against wall time.
    pub plotted: Vec<usize>,
    /// The rows.
    pub rows: Vec<Row>,
    /// What the reference is, what was measured, what it justifies.
    pub notes: Vec<String>,
}

/// Why a study could not run.
#[derive(Debug, thiserror::Error)]
pub enum AccuracyError {
    /// A preset or material could not be built.
    #[error("{0}")]
    Input(#[from] InputError),
    /// A run failed.
    #[error("{0}")]
    Run(#[from] RunError),
    /// Writing the report failed.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// Runs the three studies.
pub fn run(opts: &Options) -> Result<Vec<Study>, AccuracyError> {
    Ok(vec![
        timestep::study(opts)?,
        clumps::study(opts)?,
        rate::study(opts)?,
    ])
}

/// Relative difference `|a − b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}
