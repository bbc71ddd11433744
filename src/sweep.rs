//! CSR–N sweeps: materials × preparations × CSR values × seeds, each job a
//! complete run in its own directory. Each (material, preparation, seed)
//! sample is prepared once and every CSR sheared on a branch of it, the
//! same numbers as a separate run of each job; samples run in parallel
//! (rayon, one thread each); a job whose `summary.json` says finished is
//! never run again, so rerunning a sweep resumes it; `shard K/N` takes
//! every N-th sample for cluster arrays; `merge` joins shard directories into `csr_n.csv` and
//! one CSR–N figure (log N) per preparation.

use crate::error::InputError;
use crate::io::figures::{plot, Series};
use crate::io::output::write_atomic;
use crate::io::preset::{OutputSpec, PreparationSpec, Preset, SampleSpec};
use crate::io::run_dir::{self, Extras, RunLabel};
use crate::math::Real;
use crate::protocol::stages::cyclic::Cyclic;
use crate::protocol::{Run, StageSpec, Status};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Title.
    pub name: String,
    /// Material keys.
    pub materials: Vec<String>,
    /// `pluviation` and/or `compaction`.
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
}

/// `seeds = N` (1 to N) or `seeds = [..]`.
fn seeds<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<u64>, D::Error> {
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
    /// CSR.
    pub csr: Real,
    /// Seed.
    pub seed: u64,
}

/// One row of `csr_n.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// Material key.
    pub material: String,
    /// Preparation.
    pub preparation: String,
    /// CSR.
    pub csr: Real,
    /// Seed.
    pub seed: u64,
    /// Void ratio when cycling began.
    pub e0: Real,
    /// Cycles to liquefaction (or run, for `none`).
    pub n: Real,
    /// `R_u`, `strain`, `none`, or `failed: …`.
    pub criterion: String,
}

impl SweepSpec {
    /// Reads and checks a sweep file.
    pub fn read(path: &Path) -> Result<SweepSpec, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| InputError::File {
            path: path.to_path_buf(),
            line: None,
            message: format!("cannot read: {e}"),
        })?;
        let s: SweepSpec = toml::from_str(&text).map_err(|e| InputError::toml(path, &text, &e))?;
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
        for j in s.jobs() {
            j.preset
                .check()
                .map_err(|e| bad(format!("job {}: {e}", j.key)))?;
        }
        for p in &s.preparations {
            if PreparationSpec::named(p).is_none() {
                return Err(bad(format!(
                    "preparations: `{p}` is not pluviation or compaction"
                )));
            }
        }
        Ok(s)
    }

    /// Every job, in a fixed order.
    pub fn jobs(&self) -> Vec<Job> {
        let mut out = Vec::new();
        for m in &self.materials {
            for p in &self.preparations {
                for &csr in &self.csr {
                    for &seed in &self.seeds {
                        let key = format!("{m}_{p}_csr{csr:.3}_seed{seed}");
                        let sample = SampleSpec {
                            material: m.clone(),
                            width: self.size,
                            height: self.size,
                            ..SampleSpec::default()
                        };
                        let stage = StageSpec::Cyclic(Cyclic {
                            csr,
                            max_cycles: self.max_cycles,
                            ..Cyclic::default()
                        });
                        let prep = PreparationSpec::named(p)
                            .expect("sweep files name pluviation or compaction");
                        let preset = Preset::new(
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
                        out.push(Job {
                            key,
                            preset,
                            material: m.clone(),
                            preparation: p.clone(),
                            csr,
                            seed,
                        });
                    }
                }
            }
        }
        out
    }
}

/// Whether a job's directory holds a finished run.
pub fn finished(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v["status"] == "finished")
}

/// The jobs that shear one prepared sample: those of the same material,
/// preparation and seed, in the sweep's order.
pub fn by_sample(jobs: Vec<Job>) -> Vec<Vec<Job>> {
    let mut out: Vec<Vec<Job>> = Vec::new();
    for j in jobs {
        let same = |g: &&mut Vec<Job>| {
            let f = &g[0];
            (&f.material, &f.preparation, f.seed) == (&j.material, &j.preparation, j.seed)
        };
        match out.iter_mut().find(|g| same(g)) {
            Some(g) => g.push(j),
            None => out.push(vec![j]),
        }
    }
    out
}

/// Prepares the jobs' common sample once, then runs each job's own stages
/// on a branch of it ([`crate::protocol::Run::branch`]: the same numbers,
/// bit for bit, as preparing it again for every job), each into
/// `out/<key>` as a complete run directory. Returns how many failed.
pub fn run_sample(jobs: &[&Job], out: &Path, library: &Path) -> usize {
    let Some(first) = jobs.first() else {
        return 0;
    };
    let t0 = std::time::Instant::now();
    let mut prep = match first.preset.build(library, Path::new(".")) {
        Ok(r) => r,
        Err(_) => return jobs.len(),
    };
    // The stages the jobs differ in are their presets' own, at the end.
    let at = prep.stages().len() - first.preset.stages.len();
    let mut prepared: Result<(), String> = Ok(());
    while prep.current() < at && prepared.is_ok() {
        prepared = match prep.advance_stage() {
            Ok(Status::WaitingForIncrement) => Err("waiting for a load increment by hand".into()),
            Ok(_) => Ok(()),
            Err(e) => Err(e.to_string()),
        };
    }
    let prep_s = t0.elapsed().as_secs_f64();
    if let Err(e) = prepared {
        // Every job failed with its sample: each directory says so.
        for job in jobs {
            let _ = write_job(
                job,
                &out.join(&job.key),
                &prep,
                &format!("failed: {e}"),
                prep_s,
            );
        }
        return jobs.len();
    }
    let mut failed = 0;
    for job in jobs {
        let t1 = std::time::Instant::now();
        let dir = out.join(&job.key);
        let (status, run) = match prep.branch(job.preset.stages.clone()) {
            Err(e) => (format!("failed: {e}"), None),
            Ok(mut run) => match run.run_to_end() {
                Ok(_) => ("finished".to_string(), Some(run)),
                Err(e) => (format!("failed: {e}"), Some(run)),
            },
        };
        let wall_s = prep_s + t1.elapsed().as_secs_f64();
        let written = write_job(job, &dir, run.as_ref().unwrap_or(&prep), &status, wall_s);
        if status != "finished" || written.is_err() {
            failed += 1;
        }
    }
    failed
}

/// Writes one job's run directory.
fn write_job(job: &Job, dir: &Path, run: &Run, status: &str, wall_s: f64) -> Result<(), String> {
    let preset_text = toml::to_string(&job.preset).map_err(|e| e.to_string())?;
    let label = RunLabel {
        name: &job.key,
        preset_path: &job.key,
        seed: job.seed,
        status,
        wall_s,
    };
    let extras = Extras {
        preset_text: Some(&preset_text),
        ..Extras::of(&job.preset.output)
    };
    run_dir::write(dir, run, label, extras)
}

/// Runs the sweep's jobs into `out`, one prepared sample (all its CSRs) at
/// a time on each of `jobs` threads. `shard` = (k, n) takes the samples
/// with index ≡ k−1 mod n, so no sample is prepared in two shards. Returns
/// (run, skipped, failed) in jobs.
pub fn run(
    spec: &SweepSpec,
    out: &Path,
    library: &Path,
    shard: (usize, usize),
    jobs: usize,
) -> (usize, usize, usize) {
    use rayon::prelude::*;
    let mine: Vec<Vec<Job>> = by_sample(spec.jobs())
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % shard.1 == shard.0 - 1)
        .map(|(_, g)| g)
        .collect();
    let todo: Vec<Vec<&Job>> = mine
        .iter()
        .map(|g| g.iter().filter(|j| !finished(&out.join(&j.key))).collect())
        .collect();
    let ran: usize = todo.iter().map(Vec::len).sum();
    let skipped = mine.iter().map(Vec::len).sum::<usize>() - ran;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .expect("a thread pool");
    let failed = pool.install(|| {
        todo.par_iter()
            .filter(|g| !g.is_empty())
            .map(|g| run_sample(g, out, library))
            .sum()
    });
    (ran, skipped, failed)
}

/// Reads the outcome of every job directory under `dirs`.
pub fn collect(dirs: &[PathBuf]) -> Vec<Outcome> {
    let mut out = Vec::new();
    for d in dirs {
        let Ok(rd) = std::fs::read_dir(d) else {
            continue;
        };
        let mut entries: Vec<PathBuf> = rd
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.join("summary.json").exists())
            .collect();
        entries.sort();
        for e in entries {
            let Ok(v) = std::fs::read_to_string(e.join("summary.json"))
                .map(|t| serde_json::from_str::<serde_json::Value>(&t).unwrap_or_default())
            else {
                continue;
            };
            let Ok(p) = std::fs::read_to_string(e.join("preset.toml")) else {
                continue;
            };
            let Ok(preset) = toml::from_str::<Preset>(&p) else {
                continue;
            };
            let prep = preset.preparation.name();
            let csr = preset
                .stages
                .iter()
                .find_map(|s| {
                    if let StageSpec::Cyclic(c) = s {
                        Some(c.csr)
                    } else {
                        None
                    }
                })
                .unwrap_or(Real::NAN);
            let l = &v["liquefaction"];
            let status = v["status"].as_str().unwrap_or("").to_string();
            out.push(Outcome {
                material: preset.sample.material.clone(),
                preparation: prep.to_string(),
                csr,
                seed: preset.seed,
                e0: l["e0"].as_f64().unwrap_or(Real::NAN),
                n: l["cycles"].as_f64().unwrap_or(Real::NAN),
                criterion: if status == "finished" {
                    l["criterion"].as_str().unwrap_or("none").to_string()
                } else {
                    status
                },
            });
        }
    }
    out.sort_by(|a, b| {
        (&a.material, &a.preparation, a.seed)
            .cmp(&(&b.material, &b.preparation, b.seed))
            .then(a.csr.total_cmp(&b.csr))
    });
    out
}

/// Writes `csr_n.csv` and `csr_n_{preparation}.svg` into `into`.
pub fn write_results(outcomes: &[Outcome], into: &Path) -> std::io::Result<()> {
    let mut csv = String::from("material,preparation,csr,seed,e0,N,criterion\n");
    for o in outcomes {
        csv += &format!(
            "{},{},{},{},{},{},{}\n",
            o.material,
            o.preparation,
            o.csr,
            o.seed,
            o.e0,
            o.n,
            o.criterion.replace(',', ";")
        );
    }
    write_atomic(&into.join("csr_n.csv"), &csv)?;
    write_atomic(&into.join("csr_n_summary.csv"), &summary_csv(outcomes))?;
    write_atomic(&into.join("crr.csv"), &crr_csv(outcomes))?;
    let colours = [
        "#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02",
    ];
    let mut preps: Vec<&str> = outcomes.iter().map(|o| o.preparation.as_str()).collect();
    preps.sort();
    preps.dedup();
    for prep in preps {
        let mut mats: Vec<&str> = outcomes
            .iter()
            .filter(|o| o.preparation == prep)
            .map(|o| o.material.as_str())
            .collect();
        mats.sort();
        mats.dedup();
        let series: Vec<Series> = mats
            .iter()
            .enumerate()
            .map(|(k, m)| Series {
                name: m,
                // log10 N (at least half a cycle); runs without liquefaction are left out.
                points: outcomes
                    .iter()
                    .filter(|o| {
                        o.preparation == prep
                            && o.material == *m
                            && (o.criterion == "R_u" || o.criterion == "strain")
                    })
                    .map(|o| (o.n.max(0.5).log10(), o.csr))
                    .collect(),
                colour: colours[k % colours.len()],
            })
            .collect();
        write_atomic(
            &into.join(format!("csr_n_{prep}.svg")),
            &plot(
                &format!("CSR against cycles to liquefaction — {prep}"),
                "log10 N (cycles)",
                "CSR",
                &series,
                &[],
            ),
        )?;
    }
    Ok(())
}

/// Whether an outcome liquefied (by either criterion).
fn liquefied(o: &Outcome) -> bool {
    o.criterion == "R_u" || o.criterion == "strain"
}

/// Whether an outcome is a finished test (liquefied or run out).
fn finished_test(o: &Outcome) -> bool {
    liquefied(o) || o.criterion == "none"
}

/// The (material, preparation) curves, and their CSR groups, in order.
fn groups(outcomes: &[Outcome]) -> Vec<((String, String), Vec<&Outcome>)> {
    let mut out: Vec<((String, String), Vec<&Outcome>)> = Vec::new();
    for o in outcomes.iter().filter(|o| finished_test(o)) {
        let key = (o.material.clone(), o.preparation.clone());
        match out.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push(o),
            None => out.push((key, vec![o])),
        }
    }
    out
}

/// `csr_n_summary.csv`: per (material, preparation, CSR), the runs, how
/// many liquefied, the median and range of N over all runs (a run-out
/// counts with the cycles it ran, a lower bound) and the mean e0.
pub fn summary_csv(outcomes: &[Outcome]) -> String {
    let mut s = String::from(
        "material,preparation,csr,runs,liquefied,fraction_liquefied,N_median,N_min,N_max,e0_mean\n",
    );
    for ((m, p), runs) in groups(outcomes) {
        let mut csrs: Vec<Real> = runs.iter().map(|o| o.csr).collect();
        csrs.sort_by(Real::total_cmp);
        csrs.dedup();
        for csr in csrs {
            let at: Vec<&&Outcome> = runs.iter().filter(|o| o.csr == csr).collect();
            let n: Vec<Real> = at.iter().map(|o| o.n).collect();
            let liq = at.iter().filter(|o| liquefied(o)).count();
            let e0 = at.iter().map(|o| o.e0).sum::<Real>() / at.len() as Real;
            s += &format!(
                "{m},{p},{csr},{},{liq},{:.3},{},{},{},{:.4}\n",
                at.len(),
                liq as Real / at.len() as Real,
                crate::stats::median(&n),
                n.iter().copied().fold(Real::INFINITY, Real::min),
                n.iter().copied().fold(Real::NEG_INFINITY, Real::max),
                e0
            );
        }
    }
    s
}

/// `crr.csv`: per (material, preparation), the fit `CSR = a·N^(−b)` over
/// the liquefied runs and CRR at N = 15 with its 95 % bootstrap interval
/// (empty fields where fewer than two distinct N liquefied).
pub fn crr_csv(outcomes: &[Outcome]) -> String {
    let mut s = String::from("material,preparation,points,a,b,CRR15,CRR15_lo,CRR15_hi\n");
    for (k, ((m, p), runs)) in groups(outcomes).into_iter().enumerate() {
        let pts: Vec<(Real, Real)> = runs
            .iter()
            .filter(|o| liquefied(o))
            .map(|o| (o.n.max(0.5), o.csr))
            .collect();
        match crate::stats::resistance(&pts, k as u64 + 1) {
            Some(r) => {
                s += &format!(
                    "{m},{p},{},{:.5},{:.5},{:.5},{:.5},{:.5}\n",
                    r.points, r.fit.a, r.fit.b, r.crr, r.lo, r.hi
                )
            }
            None => s += &format!("{m},{p},{},,,,,\n", pts.len()),
        }
    }
    s
}
