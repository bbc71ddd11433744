//! Command-line interface (clap): what the user can ask for.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// grainlab — 2D DEM lab console for sand liquefaction.
#[derive(Debug, Parser)]
#[command(name = "grainlab", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Time the engine on a packing file (SPEC §8), in the scene of
    /// shared/data/README.md, to compare with LAMMPS and YADE.
    Bench {
        /// Packing CSV (`x,y,r[,grain]`) with its `.box` sidecar.
        #[arg(long)]
        packing: PathBuf,
        /// Timed steps.
        #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..))]
        steps: u64,
        /// Untimed steps first.
        #[arg(long, default_value_t = 100)]
        warmup: u64,
        /// Threads for force evaluation (results are identical for any count).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=1024))]
        threads: u16,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
}
