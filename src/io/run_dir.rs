//! The run directory: every file a run leaves, written by one writer for
//! `grainlab run`, `resume`, every sweep job and the console's save. Each
//! file is written atomically, and `summary.json` comes last, so a summary
//! always speaks of files that are there.
//!
//! Files: `preset.toml` (when given), `history.csv`, `final_state.json` (a
//! resumable checkpoint; also as `checkpoint.json` when asked),
//! `final_packing.csv` and its `.box`, `sample.{svg,png}` and `final.vtk`
//! when the preset asks, the cyclic figures `stress_path.{svg,png}` and
//! `ru_gamma.{svg,png}` when the run has a cyclic stage, then
//! `summary.json`.

use super::figures;
use super::output::{self, write_atomic};
use super::preset::OutputSpec;
use crate::protocol::Run;
use std::path::Path;

/// Every file [`write`] and a run may leave, `summary.json` last.
pub const FILES: [&str; 16] = [
    "preset.toml",
    "history.csv",
    "final_state.json",
    "checkpoint.json",
    "pluviated_packing.csv",
    "pluviated_packing.box",
    "final_packing.csv",
    "final_packing.box",
    "sample.svg",
    "sample.png",
    "final.vtk",
    "stress_path.svg",
    "stress_path.png",
    "ru_gamma.svg",
    "ru_gamma.png",
    "summary.json",
];

/// Removes what an earlier run left in `dir` (its summary first, so that no
/// summary ever speaks of files of another run), keeping the user's files.
pub fn clear(dir: &Path) -> Result<(), String> {
    for name in FILES.iter().rev() {
        let path = dir.join(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(format!(
                    "{}: cannot remove the earlier run's file: {e}",
                    path.display()
                ));
            }
            _ => {}
        }
    }
    Ok(())
}

/// What the summary says about the run besides what the run knows.
#[derive(Debug, Clone, Copy)]
pub struct RunLabel<'a> {
    /// The preset's title.
    pub name: &'a str,
    /// Where the preset came from.
    pub preset_path: &'a str,
    /// The seed.
    pub seed: u64,
    /// `finished`, `failed: …`, `saved`, …
    pub status: &'a str,
    /// Wall-clock seconds.
    pub wall_s: f64,
}

/// Which optional files to write.
#[derive(Debug, Clone, Copy, Default)]
pub struct Extras<'a> {
    /// The preset's text, as `preset.toml`.
    pub preset_text: Option<&'a str>,
    /// `sample.svg` with force chains.
    pub svg: bool,
    /// `final.vtk`.
    pub vtk: bool,
    /// The state also as `checkpoint.json`, for `grainlab resume`.
    pub checkpoint: bool,
}

impl<'a> Extras<'a> {
    /// The files a preset's `[output]` asks for.
    pub fn of(output: &OutputSpec) -> Extras<'a> {
        Extras {
            svg: output.svg,
            vtk: output.vtk,
            ..Extras::default()
        }
    }
}

/// Writes the sample of `sim` into `dir` as a packing file (docs/physics.md §8),
/// `NAME.csv` and, with walls, `NAME.box`. Errors name the file.
pub fn write_packing(dir: &Path, sim: &crate::sim::Simulation, name: &str) -> Result<(), String> {
    let (csv, bx) = output::packing_csv(sim);
    let io = |file: String, text: &str| {
        write_atomic(&dir.join(&file), text)
            .map_err(|e| format!("{}: {e}", dir.join(&file).display()))
    };
    io(format!("{name}.csv"), &csv)?;
    if let Some(b) = bx {
        io(format!("{name}.box"), &b)?;
    }
    Ok(())
}

/// Writes the run directory `dir` (created if need be). Errors name the file.
pub fn write(dir: &Path, run: &Run, label: RunLabel, extras: Extras) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let io = |name: &str, text: &str| {
        write_atomic(&dir.join(name), text)
            .map_err(|e| format!("{}: {e}", dir.join(name).display()))
    };
    if let Some(text) = extras.preset_text {
        io("preset.toml", text)?;
    }
    io("history.csv", &output::history_csv(run))?;
    let state = super::checkpoint_file::to_string(run);
    io("final_state.json", &state)?;
    if extras.checkpoint {
        io("checkpoint.json", &state)?;
    }
    write_packing(dir, run.sim(), "final_packing")?;
    let figure = |name: &str, fig: Result<figures::Figure, String>| {
        fig.and_then(|f| {
            figures::write(dir, name, &f).map_err(|e| format!("{}: {e}", dir.join(name).display()))
        })
    };
    if extras.svg {
        // A degenerate box (an unstable run) has no picture; the rest is written.
        if let Some(fig) = figures::sample::sample(run.sim(), label.name)? {
            figure("sample", Ok(fig))?;
        }
    }
    if extras.vtk {
        io("final.vtk", &output::vtk(run.sim()))?;
    }
    if let Some(c) = run.cyclic_stage() {
        figure(
            "stress_path",
            figures::stress_path(
                run.history(),
                &format!("{} — effective stress path", label.name),
                run.p0(),
            ),
        )?;
        figure(
            "ru_gamma",
            figures::ru_gamma(
                run.history(),
                &format!("{} — R_u and shear strain", label.name),
                c.ru_limit,
                c.strain_limit,
            ),
        )?;
    }
    let summary = output::summary(
        run,
        label.name,
        label.preset_path,
        label.seed,
        label.status,
        label.wall_s,
    );
    io(
        "summary.json",
        &serde_json::to_string_pretty(&summary).expect("summaries serialise"),
    )
}
