//! `grainlab sweep`: CSR–N sweeps, and `sweep merge` of shard directories.

use super::Fail;
use grainlab::shapes::library;
use std::sync::atomic::{AtomicBool, Ordering};

/// `grainlab sweep`.
pub fn sweep(a: crate::cli::SweepArgs) -> Result<(), Fail> {
    use grainlab::sweep;
    if let Some(crate::cli::SweepCommand::Merge { dirs }) = a.merge {
        // A shard that is not there would be merged as if it had no jobs.
        if let Some(d) = dirs.iter().find(|d| !d.is_dir()) {
            return Err(Fail::Input(format!(
                "{}: no such sweep directory to merge",
                d.display()
            )));
        }
        let _lock = grainlab::io::dir_lock::lock(&dirs[0], "grainlab sweep merge")?;
        let outcomes = sweep::collect(&dirs);
        sweep::write_results(&outcomes, &dirs[0])
            .map_err(|e| Fail::Run(format!("{}: {e}", dirs[0].display())))?;
        say!(
            "merged {} runs into {}",
            outcomes.cyclic.len() + outcomes.undrained.len(),
            dirs[0].join("csr_n.csv").display()
        );
        return Ok(());
    }
    let file = a
        .file
        .ok_or_else(|| Fail::Input("sweep: give a sweep file, or `merge DIR...`".into()))?;
    let out = a
        .out
        .ok_or_else(|| Fail::Input("sweep: --out DIR is required".into()))?;
    let shard = a.shard;
    let mut spec = sweep::SweepSpec::open(&file)?;
    spec.allow_large = a.allow_large;
    let lib = library::library_dir(a.library.as_deref())?;
    // Every material is loaded before any job runs: a wrong key is the
    // sweep file's error, not a failure of each of its jobs.
    // So is a sample too large to build.
    let jobs_list = spec.jobs();
    for m in &spec.materials {
        let material =
            if m == "circles" {
                None
            } else {
                Some(library::load(&lib, m).map_err(|e| {
                    Fail::Input(format!("{}: materials: `{m}`: {e}", file.display()))
                })?)
            };
        if let Some(j) = jobs_list.iter().find(|j| &j.material == m) {
            j.preset
                .check_size(material.as_ref())
                .map_err(|e| Fail::Input(format!("{}: size: {e}", file.display())))?;
        }
    }
    let _lock = grainlab::io::dir_lock::lock(&out, "grainlab sweep")?;
    let jobs = a
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let t0 = std::time::Instant::now();
    let todo = sweep::pending(&spec, &out, (shard.k, shard.n));
    note!(
        "{}: {todo} jobs to run into {}, {jobs} at a time",
        spec.name,
        out.display()
    );
    let count = std::sync::atomic::AtomicUsize::new(0);
    let failures = std::sync::Mutex::new(Vec::new());
    let progress = |job: &sweep::Job, outcome: &str| {
        if outcome.starts_with("failed") || outcome.starts_with("not written") {
            let mut f = failures.lock().unwrap_or_else(|e| e.into_inner());
            let written = out.join(&job.key).join("summary.json").exists();
            f.push(format!(
                "{} ({outcome}){}",
                job.key,
                if written {
                    ""
                } else {
                    ", no directory written"
                }
            ));
        }
        let k = count.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        let elapsed = t0.elapsed().as_secs_f64();
        // Jobs differ in length, so the estimate is the mean so far.
        let eta = elapsed / k as f64 * todo.saturating_sub(k) as f64;
        note!(
            "[{k}/{todo}] {}: {outcome} ({} elapsed, about {} left)",
            job.key,
            minutes(elapsed),
            minutes(eta)
        );
    };
    // SIGINT or SIGTERM: the jobs under way stop at their next chunk and
    // write what they have (status "interrupted"); rerunning goes on.
    static STOP: AtomicBool = AtomicBool::new(false);
    let _ = ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let (ran, skipped, ended) = sweep::run_jobs(
        spec.jobs(),
        &out,
        &lib,
        (shard.k, shard.n),
        jobs,
        &progress,
        &STOP,
    );
    let outcomes = sweep::collect(std::slice::from_ref(&out));
    sweep::write_results(&outcomes, &out)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    let failed = ended.failed;
    let stopped = if ended.stopped > 0 {
        format!(", {} interrupted or not begun", ended.stopped)
    } else {
        String::new()
    };
    say!(
        "{}: ran {ran} jobs ({failed} failed{stopped}), skipped {skipped} finished ones, in {:.1} s; wrote {}",
        spec.name,
        t0.elapsed().as_secs_f64(),
        out.join("csr_n.csv").display()
    );
    if STOP.load(Ordering::SeqCst) {
        return Err(Fail::Interrupted(format!(
            "interrupted ({} jobs interrupted or not begun, {failed} failed); the finished \
             jobs are kept in {} and the results so far written; rerun the same command \
             to run the rest",
            ended.stopped,
            out.display()
        )));
    }
    if failed > 0 {
        let list = failures.into_inner().unwrap_or_else(|e| e.into_inner());
        return Err(Fail::Run(format!(
            "{failed} jobs failed: {}",
            list.join("; ")
        )));
    }
    Ok(())
}

/// Seconds as `42 s` or `3.5 min`.
fn minutes(s: f64) -> String {
    if s < 90.0 {
        format!("{s:.0} s")
    } else {
        format!("{:.1} min", s / 60.0)
    }
}
