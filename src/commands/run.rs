//! `grainlab run` and `grainlab resume`: a preset headless, with a progress
//! bar and periodic checkpoints, into a run directory.

use super::Fail;
use crate::cli::RunOptions;
use grainlab::io::output::write_atomic;
use grainlab::io::run_dir::{self, Extras, RunLabel};
use grainlab::shapes::library;
use std::path::Path;

/// `grainlab run`.
pub fn run(preset_path: &Path, out: &Path, options: &RunOptions) -> Result<(), Fail> {
    use grainlab::io::preset::Preset;
    let (preset, preset_dir) = Preset::open(preset_path)?;
    let lib = library::library_dir(options.library.as_deref());
    let run = preset.build(&lib, &preset_dir)?;
    std::fs::create_dir_all(out)
        .map_err(|e| Fail::Input(format!("{}: cannot create: {e}", out.display())))?;
    let text = preset
        .source_text()
        .expect("a preset read from text keeps it");
    write_atomic(&out.join("preset.toml"), text)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    let _ = std::fs::remove_file(out.join("checkpoint.json"));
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
    use grainlab::io::preset::Preset;
    use grainlab::protocol::{Run, RunCheckpoint};
    let preset = Preset::read(&dir.join("preset.toml"))?;
    let lib = library::library_dir(options.library.as_deref());
    let ck = dir.join("checkpoint.json");
    let text = std::fs::read_to_string(&ck).map_err(|e| {
        Fail::Input(format!(
            "{}: cannot read ({e}); was the run started with --checkpoint-every?",
            ck.display()
        ))
    })?;
    let c: RunCheckpoint =
        serde_json::from_str(&text).map_err(|e| Fail::Input(format!("{}: {e}", ck.display())))?;
    let run = Run::restore(c, preset.material(&lib)?)?;
    drive(
        run,
        &preset,
        &dir.join("preset.toml").display().to_string(),
        dir,
        options,
    )
}

fn drive(
    mut run: grainlab::protocol::Run,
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
    use grainlab::protocol::Status;
    let t0 = std::time::Instant::now();
    let n = run.stages().len() as u64;
    let bar = if quiet {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(1000 * n)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{prefix:>12} [{bar:32}] {percent:>3}% {msg} ETA {eta}",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let chunk = checkpoint_every.unwrap_or(5_000).min(5_000);
    let mut since_checkpoint = 0;
    let result = loop {
        match run.advance(chunk) {
            Ok(Status::Finished) => break Ok(()),
            Ok(Status::WaitingForIncrement) => run.next_increment(),
            Ok(Status::Running) => {}
            Err(e) => break Err(e),
        }
        since_checkpoint += chunk;
        if let Some(every) = checkpoint_every {
            if since_checkpoint >= every {
                since_checkpoint = 0;
                let c = serde_json::to_string(&run.checkpoint()).expect("checkpoints serialise");
                write_atomic(&out.join("checkpoint.json"), &c)
                    .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
            }
        }
        bar.set_prefix(run.stage_name());
        bar.set_message(format!("step {}", run.total_steps()));
        bar.set_position((1000.0 * (run.current() as f64 + run.stage_progress())) as u64);
    };
    bar.finish_and_clear();
    let status = match &result {
        Ok(()) => "finished".to_string(),
        Err(e) => format!("failed: {e}"),
    };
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
            if !quiet {
                let sim = run.sim();
                let p = grainlab::measure::wall_stresses(sim)
                    .map_or(0.0, |s| s.iter().sum::<f64>() / 4.0);
                println!(
                    "{}: {} grains, e = {:.4}, Z = {:.2}, p' = {:.0} Pa after {} steps ({:.1} s); wrote {}",
                    preset.name,
                    sim.grains().len(),
                    grainlab::measure::void_ratio(sim).unwrap_or(f64::NAN),
                    grainlab::measure::coordination(sim).z,
                    p,
                    run.total_steps(),
                    wall,
                    out.display()
                );
            }
            Ok(())
        }
        Err(e) => Err(Fail::Run(format!(
            "{e} (outputs so far written to {})",
            out.display()
        ))),
    }
}
