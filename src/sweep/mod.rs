//! CSR–N sweeps: materials × preparations × seeds, each sample sheared
//! cyclically at every CSR and monotonically undrained, each job a complete
//! run in its own directory. This module owns the sweep file and its jobs;
//! `run` prepares each sample once and runs its jobs on branches of it;
//! `results` turns job directories into `csr_n.csv`, the per-CSR summary,
//! CRR with its interval, the undrained strength beside each curve, and
//! the CSR–N figures.

mod results;
mod run;

pub use results::{
    collect, crr_csv, read_runs, summary_csv, write_results, Outcome, Results, UndrainedOutcome,
};
pub use run::{by_sample, outcome, pending, pending_jobs, run_jobs, run_sample, Done, Ended};

use crate::error::InputError;
use crate::io::preset::{OutputSpec, PreparationSpec, Preset, SampleSpec};
use crate::math::Real;
use crate::protocol::recipe::Boundary;
use crate::protocol::stages::cyclic::Cyclic;
use crate::protocol::stages::undrained::{Direction, Undrained};
use crate::protocol::StageSpec;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Title.
    pub name: String,
    /// Material keys.
    pub materials: Vec<String>,
    /// `pluviation`, `compaction` (the friction ladder, our default) and/or
    /// `compaction_cycles` (the paper's unload/reload cycles alone).
    pub preparations: Vec<String>,
    /// Cyclic stress ratios.
    pub csr: Vec<Real>,
    /// Seeds: a count `N` (seeds 1 to N) or a list.
    #[serde(deserialize_with = "seeds")]
    pub seeds: Vec<u64>,
    /// Cycle limit of each test. Default 30.
    #[serde(default = "thirty")]
    pub max_cycles: Real,
    /// Sample size (m). Default 5 mm.
    #[serde(default = "five_mm")]
    pub size: Real,
    /// `"walls"` (the paper's box, the default) or `"periodic"` (a
    /// periodic cell of the same size; compaction preparations only).
    #[serde(default)]
    pub boundary: Boundary,
    /// Undrained monotonic shear of every sample to γ = 15 %, in these
    /// directions: its peak and phase transformation are reported beside
    /// the CSR–N curves. Default `["compression"]`; `[]` for none.
    #[serde(default = "compression")]
    pub undrained: Vec<Direction>,
    /// Build samples beyond the large-sample limit (`--allow-large`).
    #[serde(skip)]
    pub allow_large: bool,
}

fn compression() -> Vec<Direction> {
    vec![Direction::Compression]
}

/// `seeds = N` (1 to N) or `seeds = [..]`.
pub(crate) fn seeds<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<u64>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Seeds {
        Count(u64),
        List(Vec<u64>),
    }
    match Seeds::deserialize(d).map_err(|_| {
        serde::de::Error::custom("seeds: expected a count (seeds 1 to N) or a list of seeds")
    })? {
        Seeds::Count(n) => Ok((1..=n).collect()),
        Seeds::List(v) => Ok(v),
    }
}

fn thirty() -> Real {
    30.0
}
fn five_mm() -> Real {
    5e-3
}

/// One job of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// Directory name.
    pub key: String,
    /// The run.
    pub preset: Preset,
    /// Material key.
    pub material: String,
    /// Preparation.
    pub preparation: String,
    /// Seed.
    pub seed: u64,
    /// What the prepared sample is sheared by.
    pub test: Test,
}

/// The test a job runs on its prepared sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Test {
    /// Undrained cyclic shear at this CSR.
    Cyclic(Real),
    /// Undrained monotonic shear.
    Undrained(Direction),
    /// The preset's own stages and no test of the sweep's (a study's cell
    /// without cyclic or undrained tests).
    Preset,
}

/// The shipped sweeps, found by name from any directory.
pub const BUILTIN: &[(&str, &str)] = &[
    (
        "sweep_quick",
        include_str!("../../presets/sweep_quick.toml"),
    ),
    (
        "sweep_paper",
        include_str!("../../presets/sweep_paper.toml"),
    ),
    (
        "sweep_paper_cycles",
        include_str!("../../presets/sweep_paper_cycles.toml"),
    ),
    (
        "sweep_periodic",
        include_str!("../../presets/sweep_periodic.toml"),
    ),
    (
        "sweep_periodic_large",
        include_str!("../../presets/sweep_periodic_large.toml"),
    ),
    (
        "sweep_periodic_low",
        include_str!("../../presets/sweep_periodic_low.toml"),
    ),
];

impl SweepSpec {
    /// A sweep file, or else a shipped sweep by name (`presets/NAME.toml`
    /// names it too), as presets are found.
    pub fn open(arg: &Path) -> Result<SweepSpec, InputError> {
        match crate::io::preset::shipped(arg, BUILTIN, "shipped sweep", "shipped")? {
            None => SweepSpec::read(arg),
            Some((text, path)) => SweepSpec::parse(text, &path),
        }
    }

    /// Reads and checks a sweep file.
    pub fn read(path: &Path) -> Result<SweepSpec, InputError> {
        let text = crate::io::input::read_text(path)?;
        SweepSpec::parse(&text, path)
    }

    /// Parses and checks the text of a sweep file read from `path`.
    fn parse(text: &str, path: &Path) -> Result<SweepSpec, InputError> {
        let s: SweepSpec = toml::from_str(text).map_err(|e| InputError::toml(path, text, &e))?;
        let bad = |m: String| InputError::File {
            path: path.to_path_buf(),
            line: None,
            message: m,
        };
        if s.materials.is_empty()
            || s.preparations.is_empty()
            || s.csr.is_empty()
            || s.seeds.is_empty()
        {
            return Err(bad(
                "materials, preparations, csr and seeds must each list at least one value".into(),
            ));
        }
        for p in &s.preparations {
            if PreparationSpec::named(p).is_none() {
                return Err(bad(format!(
                    "preparations: `{p}` is not pluviation, compaction or compaction_cycles"
                )));
            }
        }
        // A job's directory is its key: two jobs with one key would run
        // into one directory and lose a result.
        let mut keys = std::collections::BTreeSet::new();
        for j in s.jobs() {
            if !keys.insert(j.key.clone()) {
                return Err(bad(format!(
                    "two jobs would share the directory `{}`: each material, preparation, \
                     seed and CSR (to 3 decimals) must be listed once",
                    j.key
                )));
            }
            j.preset
                .check()
                .map_err(|e| bad(format!("job {}: {e}", j.key)))?;
        }
        Ok(s)
    }

    /// Every job, in a fixed order: per material and preparation, per
    /// seed, the CSRs and then the undrained tests (so that one sample's
    /// jobs sit together).
    pub fn jobs(&self) -> Vec<Job> {
        let mut out = Vec::new();
        for m in &self.materials {
            for p in &self.preparations {
                for &seed in &self.seeds {
                    let tests = self.csr.iter().map(|&c| Test::Cyclic(c));
                    for test in tests.chain(self.undrained.iter().map(|&d| Test::Undrained(d))) {
                        out.push(self.job(m, p, seed, test));
                    }
                }
            }
        }
        out
    }

    fn job(&self, material: &str, preparation: &str, seed: u64, test: Test) -> Job {
        let (key, stage) = match test {
            Test::Cyclic(csr) => (
                format!("{material}_{preparation}_csr{csr:.3}_seed{seed}"),
                StageSpec::Cyclic(Cyclic {
                    csr,
                    max_cycles: self.max_cycles,
                    ..Cyclic::default()
                }),
            ),
            Test::Preset => unreachable!("sweep jobs are cyclic or undrained"),
            Test::Undrained(direction) => (
                format!(
                    "{material}_{preparation}_undrained_{}_seed{seed}",
                    direction.name()
                ),
                StageSpec::Undrained(Undrained {
                    direction,
                    ..Undrained::default()
                }),
            ),
        };
        let sample = SampleSpec {
            material: material.to_string(),
            width: self.size,
            height: self.size,
            boundary: self.boundary,
            ..SampleSpec::default()
        };
        let prep =
            PreparationSpec::named(preparation).expect("sweep files name known preparations");
        let mut preset = Preset::new(
            key.clone(),
            seed,
            sample,
            prep,
            vec![stage],
            OutputSpec {
                record_every: 200,
                svg: false,
                vtk: false,
            },
        );
        preset.allow_large(self.allow_large);
        Job {
            key,
            preset,
            material: material.to_string(),
            preparation: preparation.to_string(),
            seed,
            test,
        }
    }
}

/// Whether a job's directory holds a finished run.
pub fn finished(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["status"] == "finished")
}
