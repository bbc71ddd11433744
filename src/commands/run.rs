//! `grainlab run` and `grainlab resume`: a preset headless, with a progress
//! bar and periodic checkpoints, into a run directory.

use super::Fail;
use crate::cli::RunOptions;
use grainlab::io::dir_lock;
use grainlab::io::output::write_atomic;
use grainlab::io::run_dir::{self, Extras, RunLabel};
use grainlab::protocol::{Run, StageSpec, Status};
use grainlab::shapes::library;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// `grainlab run`.
pub fn run(preset_path: &Path, out: &Path, options: &RunOptions) -> Result<(), Fail> {
    use grainlab::io::preset::Preset;
    let (mut preset, preset_dir) = Preset::open(preset_path)?;
    preset.allow_large(options.allow_large);
    let lib = library::library_dir(options.library.as_deref())?;
    // Built before the directory is touched: bad input (an unknown
    // material, a missing packing) leaves no directory behind.
    let run = preset.build(&lib, &preset_dir)?;
    let _lock = dir_lock::lock(out, "grainlab run")?;
    run_dir::clear(out).map_err(Fail::Run)?;
    let text = preset
        .source_text()
        .expect("a preset read from text keeps it");
    write_atomic(&out.join("preset.toml"), text)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    drive(
        run,
        &preset,
        &preset_path.display().to_string(),
        out,
        options,
    )
}

/// `grainlab resume`.
pub fn resume(dir: &Path, options: &RunOptions) -> Result<(), Fail> {
    use grainlab::io::checkpoint_file;
    use grainlab::io::preset::Preset;
    use grainlab::protocol::Run;
    // Nothing is created for a directory that is not there.
    if !dir.is_dir() {
        return Err(Fail::Input(format!(
            "{}: no such run directory",
            dir.display()
        )));
    }
    // A finished run is left as it is, its outputs and lock untouched (a
    // run writing into the directory removes its summary first).
    if summary_status(dir).as_deref() == Some("finished") {
        say!(
            "{}: the run is finished (summary.json says so); nothing to resume",
            dir.display()
        );
        return Ok(());
    }
    let _lock = dir_lock::lock(dir, "grainlab resume")?;
    let preset = Preset::read(&dir.join("preset.toml"))?;
    let lib = library::library_dir(options.library.as_deref())?;
    let ck = dir.join("checkpoint.json");
    if !ck.exists() {
        return Err(Fail::Input(format!(
            "{}: missing; was the run started with --checkpoint-every?",
            ck.display()
        )));
    }
    let loaded = checkpoint_file::read(&ck)?;
    if loaded.written_by != env!("CARGO_PKG_VERSION") {
        note!(
            "note: {} was written by grainlab {}; this is {}",
            ck.display(),
            loaded.written_by,
            env!("CARGO_PKG_VERSION")
        );
    }
    // A body that passes its checksum but holds what no run can is refused
    // naming the file as well as the field.
    let run = Run::restore(loaded.checkpoint, preset.material(&lib)?).map_err(|e| match e {
        grainlab::InputError::File { .. } => e,
        other => grainlab::InputError::File {
            path: ck.clone(),
            line: None,
            message: other.to_string(),
        },
    })?;
    drive(
        run,
        &preset,
        &dir.join("preset.toml").display().to_string(),
        dir,
        options,
    )
}

/// The `status` of `DIR/summary.json`, if there is a readable one.
fn summary_status(dir: &Path) -> Option<String> {
    let text = std::fs::read_to_string(dir.join("summary.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("status")?.as_str().map(String::from)
}

/// Set by SIGINT or SIGTERM; the run stops at the end of its chunk.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Steps between progress updates and interruption checks.
const CHUNK: u64 = 5_000;

fn drive(
    mut run: Run,
    preset: &grainlab::io::preset::Preset,
    preset_path: &str,
    out: &Path,
    options: &RunOptions,
) -> Result<(), Fail> {
    let RunOptions {
        quiet,
        checkpoint_every,
        ..
    } = *options;
    // A second signal while the first is handled kills at once, as usual.
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let t0 = std::time::Instant::now();
    let checkpoint = |run: &Run| {
        let c = grainlab::io::checkpoint_file::to_string(run);
        write_atomic(&out.join("checkpoint.json"), &c)
            .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))
    };
    let chunk = checkpoint_every.unwrap_or(CHUNK).min(CHUNK);
    let mut since_checkpoint = 0;
    let mut progress = StageProgress::new(quiet);
    let result = loop {
        if INTERRUPTED.load(Ordering::SeqCst) {
            break Err(None);
        }
        let stage = run.current();
        progress.show(&run);
        match run.advance_in_stage(chunk) {
            Ok(Status::Finished) if run.current() == stage => break Ok(()),
            Ok(Status::WaitingForIncrement) => run.next_increment(),
            Ok(_) => {}
            Err(e) => break Err(Some(e)),
        }
        if run.current() != stage {
            progress.done(&run, stage);
            if matches!(run.stages()[stage], StageSpec::Pluviate(_)) {
                run_dir::write_packing(out, run.sim(), "pluviated_packing").map_err(Fail::Run)?;
            }
        }
        since_checkpoint += chunk;
        if let Some(every) = checkpoint_every {
            if since_checkpoint >= every {
                since_checkpoint = 0;
                checkpoint(&run)?;
            }
        }
    };
    progress.clear();
    let status = match &result {
        Ok(()) => "finished".to_string(),
        Err(None) => "interrupted".to_string(),
        Err(Some(e)) => format!("failed: {e}"),
    };
    if matches!(result, Err(None)) {
        checkpoint(&run)?;
    }
    // Whatever happened, keep what there is.
    let wall = t0.elapsed().as_secs_f64();
    let label = RunLabel {
        name: &preset.name,
        preset_path,
        seed: preset.seed,
        status: &status,
        wall_s: wall,
    };
    run_dir::write(out, &run, label, Extras::of(&preset.output)).map_err(Fail::Run)?;
    match result {
        Ok(()) => {
            // Finished: no checkpoint is left for a later resume to go
            // back to (final_state.json is the state at the end).
            let ck = out.join("checkpoint.json");
            if ck.exists() {
                std::fs::remove_file(&ck)
                    .map_err(|e| Fail::Run(format!("{}: {e}", ck.display())))?;
            }
            // --quiet drops the progress, never the result.
            say!("{}", ending(&run, preset, wall, out));
            Ok(())
        }
        Err(None) => Err(Fail::Interrupted(format!(
            "interrupted at step {} ({} {}/{}); history, summary and a checkpoint are in {}; \
             go on with: grainlab resume {}",
            run.total_steps(),
            run.stage_name(),
            (run.current() + 1).min(run.stages().len()),
            run.stages().len(),
            out.display(),
            out.display()
        ))),
        Err(Some(e)) => Err(Fail::Run(format!(
            "{e} (outputs so far written to {})",
            out.display()
        ))),
    }
}

/// The last line of a finished run: the sample, the test's result and
/// where everything is.
fn ending(run: &Run, preset: &grainlab::io::preset::Preset, wall: f64, out: &Path) -> String {
    let sim = run.sim();
    let p = grainlab::measure::mean_stress(sim).unwrap_or(0.0);
    let result = match (run.result(), run.liquefaction()) {
        (Some(r), Some(l)) => format!("; {r} at CSR {:.3}", l.csr),
        (Some(r), None) => format!("; {r}"),
        _ => String::new(),
    };
    format!(
        "{}: {} grains, e = {:.4}, Z = {:.2}, p' = {:.0} Pa{result}; {} steps in {:.1} s; wrote {}",
        preset.name,
        sim.grains().len(),
        grainlab::measure::void_ratio(sim).unwrap_or(f64::NAN),
        grainlab::measure::coordination(sim).z,
        p,
        run.total_steps(),
        wall,
        out.display()
    )
}

/// The progress line of the current stage: a bar with its time to go for
/// a stage of known length (strain, cycles), else a spinner with what it
/// waits on; a line for each stage that ends.
struct StageProgress {
    bar: indicatif::ProgressBar,
    stage: Option<usize>,
    quiet: bool,
}

impl StageProgress {
    fn new(quiet: bool) -> StageProgress {
        let bar = if quiet {
            indicatif::ProgressBar::hidden()
        } else {
            indicatif::ProgressBar::new(1000)
        };
        StageProgress {
            bar,
            stage: None,
            quiet,
        }
    }

    fn prefix(run: &Run, k: usize) -> String {
        format!(
            "[{}/{}] {}",
            k + 1,
            run.stages().len(),
            run.stages().get(k).map_or("done", |s| s.name())
        )
    }

    /// Updates the line for the stage under way.
    fn show(&mut self, run: &Run) {
        let k = run.current();
        if k >= run.stages().len() {
            return;
        }
        let known = run.stage_progress();
        if self.stage != Some(k) {
            self.stage = Some(k);
            let template = match (known.is_some(), run.cycling()) {
                (true, true) => "{prefix} [{bar:24}] {msg}  {elapsed}, {eta} to the cycle limit",
                (true, false) => "{prefix} [{bar:24}] {percent:>3}% {msg}  {elapsed}, ETA {eta}",
                (false, _) => "{prefix} {spinner} {msg}  {elapsed}",
            };
            self.bar.reset();
            self.bar.set_style(
                indicatif::ProgressStyle::with_template(template)
                    .expect("a valid template")
                    .progress_chars("=> "),
            );
            self.bar.set_prefix(Self::prefix(run, k));
        }
        if let Some(f) = known {
            self.bar.set_position((1000.0 * f) as u64);
        } else {
            self.bar.tick();
        }
        let r = run.measure_now();
        let msg = if run.cycling() {
            let max = run.cyclic_stage().map_or(0.0, |c| c.max_cycles);
            format!(
                "N {:.1}/{max:.0}  R_u {:.3}  gamma {:.2} %",
                run.cycles(),
                r.r_u,
                100.0 * r.gamma
            )
        } else {
            format!(
                "e {:.4}  p' {:.1} kPa  UBF {:.1e}  step {}",
                r.e,
                r.p / 1e3,
                r.ubf,
                run.total_steps()
            )
        };
        self.bar.set_message(msg);
    }

    /// Prints the line of stage `k`, just ended.
    fn done(&mut self, run: &Run, k: usize) {
        let Some(r) = run.results().last() else {
            return;
        };
        let line = format!(
            "{} done: {} steps in {:.1} s; e {:.4}, Z {:.2}, p' {:.1} kPa, {} grains",
            Self::prefix(run, k),
            r.steps,
            r.wall_s,
            r.e,
            r.z,
            r.p / 1e3,
            r.grains
        );
        // Into a log file too, where no bar is drawn.
        if self.bar.is_hidden() && !self.quiet {
            note!("{line}");
        } else {
            // Nothing when quiet (the bar is hidden then).
            self.bar.println(line);
        }
        self.stage = None;
    }

    fn clear(&self) {
        self.bar.finish_and_clear();
    }
}
