//! Running a sweep: each sample prepared once, its jobs run on branches
//! of it, samples in parallel.

use super::{finished, Job, SweepSpec};
use crate::io::run_dir::{self, Extras, RunLabel};
use crate::protocol::{Run, Status};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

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
/// `out/<key>` as a complete run directory, and tells `done` each job's
/// outcome as it ends ([`outcome`]). Returns how many failed and how many
/// a signal stopped (or kept from starting).
pub fn run_sample(
    jobs: &[&Job],
    out: &Path,
    library: &Path,
    done: &Done<'_>,
    stop: &AtomicBool,
) -> Ended {
    let Some(first) = jobs.first() else {
        return Ended::default();
    };
    let t0 = std::time::Instant::now();
    let mut prep = match first.preset.build(library, Path::new(".")) {
        Ok(r) => r,
        Err(e) => {
            for job in jobs {
                done(job, &format!("failed: {e}"));
            }
            return Ended {
                failed: jobs.len(),
                stopped: 0,
            };
        }
    };
    // The stages the jobs differ in are their presets' own, at the end.
    let at = prep.stages().len() - first.preset.stages.len();
    let mut prepared: Result<(), String> = Ok(());
    while prep.current() < at && prepared.is_ok() {
        prepared = if stop.load(Ordering::SeqCst) {
            Err(INTERRUPTED.into())
        } else {
            match prep.advance_in_stage(CHUNK) {
                Ok(Status::WaitingForIncrement) => {
                    Err("waiting for a load increment by hand".into())
                }
                Ok(_) => Ok(()),
                Err(e) => Err(e.to_string()),
            }
        };
    }
    let prep_s = t0.elapsed().as_secs_f64();
    if let Err(e) = prepared {
        // Every job failed (or stopped) with its sample: each directory
        // says so.
        let status = if e == INTERRUPTED {
            e
        } else {
            format!("failed: {e}")
        };
        for job in jobs {
            let _ = write_job(job, &out.join(&job.key), &prep, &status, prep_s);
            done(job, &status);
        }
        return if status == INTERRUPTED {
            Ended {
                failed: 0,
                stopped: jobs.len(),
            }
        } else {
            Ended {
                failed: jobs.len(),
                stopped: 0,
            }
        };
    }
    let mut ended = Ended::default();
    for job in jobs {
        if stop.load(Ordering::SeqCst) {
            // Not begun: nothing written, so a rerun runs it.
            ended.stopped += 1;
            continue;
        }
        let t1 = std::time::Instant::now();
        let dir = out.join(&job.key);
        let (status, run) = match prep.branch(job.preset.stages.clone()) {
            Err(e) => (format!("failed: {e}"), None),
            Ok(mut run) => match run_until(&mut run, stop) {
                Ok(true) => ("finished".to_string(), Some(run)),
                Ok(false) => (INTERRUPTED.to_string(), Some(run)),
                Err(e) => (format!("failed: {e}"), Some(run)),
            },
        };
        let wall_s = prep_s + t1.elapsed().as_secs_f64();
        let run = run.as_ref().unwrap_or(&prep);
        let written = write_job(job, &dir, run, &status, wall_s);
        if status == INTERRUPTED && written.is_ok() {
            ended.stopped += 1;
        } else if status != "finished" || written.is_err() {
            ended.failed += 1;
        }
        match written {
            Ok(()) => done(job, &outcome(run, &status)),
            Err(e) => done(job, &format!("not written: {e}")),
        }
    }
    ended
}

/// How the jobs of a sweep (or of one sample) that did not finish ended.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Ended {
    /// Failed (unstable, or not written).
    pub failed: usize,
    /// Stopped by a signal, or not begun because of one: a rerun runs them.
    pub stopped: usize,
}

impl std::iter::Sum for Ended {
    fn sum<I: Iterator<Item = Ended>>(it: I) -> Ended {
        it.fold(Ended::default(), |a, b| Ended {
            failed: a.failed + b.failed,
            stopped: a.stopped + b.stopped,
        })
    }
}

/// The status of a job stopped by a signal; a rerun runs it again.
pub const INTERRUPTED: &str = "interrupted";

/// Steps between checks of the stop flag.
const CHUNK: u64 = 5_000;

/// Runs `run` to its end (or a pause by hand), checking `stop` every
/// [`CHUNK`] steps: `Ok(true)` at the end, `Ok(false)` when stopped.
fn run_until(run: &mut Run, stop: &AtomicBool) -> Result<bool, crate::protocol::RunError> {
    loop {
        if stop.load(Ordering::SeqCst) {
            return Ok(false);
        }
        match run.advance(CHUNK)? {
            Status::Running => {}
            _ => return Ok(true),
        }
    }
}

/// What a sweep reports each job's end to: the job and its outcome.
pub type Done<'a> = dyn Fn(&Job, &str) + Sync + 'a;

/// A job's outcome in a few words: [`Run::result`], or the failure.
pub fn outcome(run: &Run, status: &str) -> String {
    match run.result() {
        Some(r) if status == "finished" => r,
        _ => status.to_string(),
    }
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
    // A job run again (interrupted or failed before) starts clean.
    if dir.is_dir() {
        run_dir::clear(dir)?;
        crate::io::output::remove_stale_temps(dir)
            .map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    run_dir::write(dir, run, label, extras)
}

/// The shard's samples, each with its jobs not yet finished in `out`.
fn todo<'a>(mine: &'a [Vec<Job>], out: &Path) -> Vec<Vec<&'a Job>> {
    mine.iter()
        .map(|g| g.iter().filter(|j| !finished(&out.join(&j.key))).collect())
        .collect()
}

/// The shard's samples of `jobs` (`shard` as in [`run_jobs`]).
fn mine(jobs: Vec<Job>, shard: (usize, usize)) -> Vec<Vec<Job>> {
    by_sample(jobs)
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % shard.1 == shard.0 - 1)
        .map(|(_, g)| g)
        .collect()
}

/// How many of the shard's jobs [`run_jobs`] would run now.
pub fn pending(spec: &SweepSpec, out: &Path, shard: (usize, usize)) -> usize {
    pending_jobs(spec.jobs(), out, shard)
}

/// How many of the shard's `jobs` [`run_jobs`] would run now.
pub fn pending_jobs(jobs: Vec<Job>, out: &Path, shard: (usize, usize)) -> usize {
    todo(&mine(jobs, shard), out).iter().map(Vec::len).sum()
}

/// Runs jobs (a sweep's, or a study's) into `out`, one prepared sample (all
/// its tests) at a time on each of `threads` threads, the finished ones
/// skipped. `shard` = (k, n) takes the samples with index ≡ k−1 mod n, so
/// no sample is prepared in two shards. Returns (run, skipped, how the
/// unfinished ended) in jobs; `done` hears of every job as it ends.
pub fn run_jobs(
    all: Vec<Job>,
    out: &Path,
    library: &Path,
    shard: (usize, usize),
    threads: usize,
    done: &Done<'_>,
    stop: &AtomicBool,
) -> (usize, usize, Ended) {
    use rayon::prelude::*;
    let mine = mine(all, shard);
    let todo = todo(&mine, out);
    let ran: usize = todo.iter().map(Vec::len).sum();
    let skipped = mine.iter().map(Vec::len).sum::<usize>() - ran;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .expect("a thread pool");
    let ended = pool.install(|| {
        todo.par_iter()
            .filter(|g| !g.is_empty())
            .map(|g| run_sample(g, out, library, done, stop))
            .sum()
    });
    (ran, skipped, ended)
}
