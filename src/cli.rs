//! Command-line interface (clap): what the user can ask for.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// grainlab — 2D DEM lab console for sand liquefaction.
#[derive(Debug, Parser)]
#[command(name = "grainlab", version, about)]
pub struct Cli {
    /// What to do (nothing: the console on the default preset).
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The lab console: the run live in the terminal, driven from the
    /// keyboard (`?` lists the keys).
    Ui(UiArgs),
    /// Error against run time: the time-step, disks-per-clump and
    /// loading-rate studies, as markdown, CSV and log–log SVG plots.
    Accuracy {
        /// Output directory (created).
        #[arg(long)]
        out: PathBuf,
        /// The short variant: smaller samples, fewer cycles (under 5 min on 2 cores).
        #[arg(long)]
        quick: bool,
        /// Only this study.
        #[arg(long, value_enum)]
        study: Option<Study>,
        /// Shape library directory.
        #[arg(long)]
        library: Option<PathBuf>,
    },
    /// The built-in presets: what each builds, and (with --speed) how fast
    /// it runs headless.
    Presets {
        /// Run each headless for this many seconds and report steps/s.
        #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
        speed: Option<f64>,
        /// Print the reference of every preset and sweep field (unit,
        /// default, range) as markdown: docs/reference/presets.md.
        #[arg(long, conflicts_with = "speed")]
        reference: bool,
        /// Shape library directory.
        #[arg(long)]
        library: Option<PathBuf>,
    },
    /// Time the engine on a packing file (docs/physics.md §8), in the scene of
    /// docs/performance.md, to compare with LAMMPS and YADE.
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
        /// Time the same grains between the walls and in a periodic cell,
        /// both without gravity and at rest, in 20 alternating slices of
        /// the steps (so both see the same machine); prints both and the
        /// ratio of their ns per grain-step.
        #[arg(long)]
        periodic: bool,
        /// With `--periodic`: the packing the cell is built on (its box
        /// the cell), e.g. the same grains consolidated in a cell. Default:
        /// `--packing`.
        #[arg(long, requires = "periodic")]
        cell_packing: Option<PathBuf>,
    },
    /// Run a preset headless: prepare and consolidate the sample, write the
    /// history, summary, final state and figures into `--out`.
    Run {
        /// The preset: a TOML file or a built-in preset's name.
        preset: PathBuf,
        /// Output directory (created).
        #[arg(long)]
        out: PathBuf,
        /// How to run it.
        #[command(flatten)]
        options: RunOptions,
    },
    /// Continue an interrupted run from the last checkpoint in its directory.
    Resume {
        /// The run's output directory.
        dir: PathBuf,
        /// How to run it.
        #[command(flatten)]
        options: RunOptions,
    },
    /// CSR–N sweeps over materials × preparations × CSR × seeds (rerunning
    /// resumes; `merge` joins shards).
    Sweep(SweepArgs),
    /// Studies over any preset field: factors × materials × seeds, full or
    /// fractional designs, the tidy table and factor effects (rerunning
    /// resumes; `merge` joins shards).
    Study(StudyArgs),
    /// The shape library: grain outlines of six materials and their disk clumps.
    Shapes {
        /// Library directory (default: $GRAINLAB_LIBRARY, else ./shape_library;
        /// the built-in materials are also compiled in).
        #[arg(long, global = true)]
        library: Option<PathBuf>,
        /// Which set of outlines: the generated convex ones, or the concave
        /// set (the library's `concave/` directory).
        #[arg(long, global = true, value_enum, default_value = "convex")]
        outlines: grainlab::model::material::Outlines,
        /// What to do with it.
        #[command(subcommand)]
        action: ShapesAction,
    },
}

/// `grainlab shapes …`
#[derive(Debug, Subcommand)]
pub enum ShapesAction {
    /// Table of materials: grains, SF and AF (mean ± sd), coverage, disks.
    List {
        /// One JSON object per material instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// One grain drawn in the terminal with its numbers.
    Show {
        /// Material key, e.g. ottawa_angular.
        material: String,
        /// Grain index.
        #[arg(long, default_value_t = 0)]
        grain: usize,
    },
    /// Fit disks to an outline (CSV of `x,y` rows) and add it to a material.
    Fit {
        /// The outline, `x,y` per row, optional header.
        #[arg(long)]
        outline: PathBuf,
        /// Disk budget.
        #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u32).range(1..=64))]
        disks: u32,
        /// Material to add the grain to (created if new); without it, only show the fit.
        #[arg(long)]
        into: Option<String>,
    },
    /// Fit many outlines (CSVs of `x,y` rows) and add them all to a material.
    Import {
        /// The outline files, one grain each.
        #[arg(required = true, value_name = "OUTLINE")]
        files: Vec<PathBuf>,
        /// Disk budget.
        #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u32).range(1..=64))]
        disks: u32,
        /// Material to add the grains to (created if new).
        #[arg(long)]
        into: String,
    },
    /// Digitise a grain from a PNG silhouette (dark grain, light background), fit it.
    ImportImage {
        /// The PNG, one grain per image.
        image: PathBuf,
        /// Disk budget.
        #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u32).range(1..=64))]
        disks: u32,
        /// Material to add the grain to (created if new); without it, only show the fit.
        #[arg(long)]
        into: Option<String>,
    },
    /// Draw a material's grains with their disks as SVG, and as PNG beside it (the paper's Fig. 1).
    Svg {
        /// Material key.
        material: String,
        /// Output file.
        #[arg(short, long)]
        output: PathBuf,
        /// Which fit's disks to draw: the library's (`area-matched`) or the
        /// paper's (`inscribed`).
        #[arg(long, value_enum, default_value = "area-matched")]
        fit: grainlab::model::material::ClumpFit,
    },
    /// Rebuild the built-in materials' files, convex and concave, bit for bit.
    Regenerate,
    /// Mean coverage against the disk budget, for the fit and the plain
    /// greedy-inscribed baseline.
    Coverage {
        /// Grains per material to fit (the first N).
        #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(1..))]
        grains: u32,
        /// Disk budgets, each 1 to 64.
        #[arg(long, value_delimiter = ',', default_value = "1,3,5,8,12,20,32", value_parser = clap::value_parser!(u32).range(1..=64))]
        budgets: Vec<u32>,
    },
}

/// `grainlab sweep SWEEP.toml --out DIR` or `grainlab sweep merge DIR...`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct SweepArgs {
    /// `merge`.
    #[command(subcommand)]
    pub merge: Option<SweepCommand>,
    /// The sweep file, or a shipped sweep by name (`presets/sweep_*.toml`; an unknown name lists them).
    pub file: Option<PathBuf>,
    /// Output directory: one directory per job, plus csr_n.csv and figures.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only every N-th job, starting at the K-th: `K/N` (cluster arrays).
    #[arg(long, default_value = "1/1", value_parser = parse_shard)]
    pub shard: Shard,
    /// Jobs at a time (default: the number of cores).
    #[arg(long, value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// Build samples of more than 100,000 grains.
    #[arg(long)]
    pub allow_large: bool,
    /// Shape library directory.
    #[arg(long, global = true)]
    pub library: Option<PathBuf>,
}

/// `grainlab study STUDY.toml --out DIR` or `grainlab study merge DIR...`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct StudyArgs {
    /// `merge`.
    #[command(subcommand)]
    pub merge: Option<StudyCommand>,
    /// The study file.
    pub file: Option<PathBuf>,
    /// Output directory: one directory per run, plus the study's tables
    /// (runs.csv, cells.csv, effects.csv, design.txt, design.csv and, as
    /// the study asks, contrasts, CRR and undrained tables; listed in
    /// docs/guide/studies.md).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only every N-th sample, starting at the K-th: `K/N`.
    #[arg(long, default_value = "1/1", value_parser = parse_shard)]
    pub shard: Shard,
    /// Samples at a time (default: the number of cores).
    #[arg(long, value_parser = parse_jobs)]
    pub jobs: Option<usize>,
    /// Shape library directory.
    #[arg(long, global = true)]
    pub library: Option<PathBuf>,
}

/// Study subcommands.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Join shard directories: the study's tables (as `--out` lists them)
    /// go into the first (which holds the study file the shard wrote).
    Merge {
        /// The shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
}

/// Sweep subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Join shard directories: csr_n.csv and figures go into the first.
    Merge {
        /// The shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
    },
}

/// `grainlab ui [PRESET]`.
#[derive(Debug, Default, clap::Args)]
pub struct UiArgs {
    /// A preset file or a built-in preset's name (default: teaching_liquefaction).
    pub preset: Option<PathBuf>,
    /// Most redraws per second (lower it over slow links).
    #[arg(long, default_value_t = 15.0, value_parser = parse_fps)]
    pub fps: f64,
    /// Where `s` saves snapshots.
    #[arg(long, default_value = "grainlab-snapshots")]
    pub save_dir: PathBuf,
    /// Show force chains from the start.
    #[arg(long)]
    pub chains: bool,
    /// Open paused on the first frame (space starts the physics; a preset
    /// consolidated by hand always opens paused).
    #[arg(long)]
    pub paused: bool,
    /// Shape library directory.
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Run headless beside the console for this many seconds each and print
    /// steps/s with and without it, and the bytes written per second at
    /// 120×40 (no terminal needed).
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub bench: Option<f64>,
    /// Build a sample of more than 100,000 grains.
    #[arg(long)]
    pub allow_large: bool,
}

/// One of the accuracy studies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Study {
    /// The time-step factor and bound.
    Timestep,
    /// Disks per clump.
    Clumps,
    /// The loading rate of cyclic shear.
    Rate,
}

impl Study {
    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Study::Timestep => "timestep",
            Study::Clumps => "clumps",
            Study::Rate => "rate",
        }
    }
}

/// `--shard K/N`: the K-th of N shards, 1 ≤ K ≤ N.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 1.
    pub k: usize,
    /// How many.
    pub n: usize,
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.split_once('/')
        .and_then(|(k, n)| Some((k.trim().parse().ok()?, n.trim().parse().ok()?)))
        .filter(|&(k, n)| n >= 1 && (1..=n).contains(&k))
        .map(|(k, n)| Shard { k, n })
        .ok_or_else(|| format!("`{s}`: expected K/N with 1 <= K <= N"))
}

/// Seconds of a measurement: finite, in (0, 86400].
fn parse_seconds(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("`{s}`: {e}"))?;
    if v.is_finite() && v > 0.0 && v <= 86_400.0 {
        Ok(v)
    } else {
        Err(format!("{v}: must be a number of seconds in (0, 86400]"))
    }
}

/// `--jobs`: 1 to 1024.
fn parse_jobs(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!("`{s}`: must be a whole number of jobs in 1..=1024")),
    }
}

fn parse_fps(s: &str) -> Result<f64, String> {
    let v: f64 = s.parse().map_err(|e| format!("{e}"))?;
    if (0.5..=120.0).contains(&v) {
        Ok(v)
    } else {
        Err(format!("{v} is outside 0.5..=120 frames per second"))
    }
}

/// The options of a headless run, `run` and `resume` alike.
#[derive(Debug, clap::Args)]
pub struct RunOptions {
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Write a resumable checkpoint every this many steps.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    pub checkpoint_every: Option<u64>,
    /// Shape library directory (default: $GRAINLAB_LIBRARY, else ./shape_library, else built in).
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Build a sample of more than 100,000 grains (never one beyond the
    /// machine's memory).
    #[arg(long)]
    pub allow_large: bool,
}
