//! `grainlab presets`: the built-in presets, what each builds, how fast.

use super::Fail;
use grainlab::shapes::library;
use std::path::Path;

/// `grainlab presets`.
pub fn presets(speed: Option<f64>, library: Option<&Path>) -> Result<(), Fail> {
    use grainlab::io::preset::{Preset, BUILTIN};
    use grainlab::protocol::{Status, Subsystems};
    let lib = library::library_dir(library)?;
    say!("Headless, no preset renders or copies force chains; the console does, while shown.\n");
    say!(
        "| preset | grains | disks | builds (headless) |{}",
        if speed.is_some() {
            " steps/s | grain-steps/s |"
        } else {
            ""
        }
    );
    say!(
        "|---|---|---|---|{}",
        if speed.is_some() { "---|---|" } else { "" }
    );
    for (name, _) in BUILTIN {
        let (preset, dir) = Preset::open(Path::new(name))?;
        let mut run = preset.build(&lib, &dir)?;
        // Headless, none of them renders or copies force chains: only the
        // console does (tests/lean_scenes.rs counts the copies).
        let mut line = format!(
            "| {name} | {} | {} | {} |",
            run.sim().grains().len(),
            run.sim().disks().len(),
            Subsystems::of_run(&run).names()
        );
        if let Some(s) = speed {
            let t = std::time::Instant::now();
            let (mut steps, mut grain_steps) = (0u64, 0.0);
            while t.elapsed().as_secs_f64() < s {
                let before = run.total_steps();
                let status = run.advance(1000).map_err(|e| Fail::Run(e.to_string()))?;
                let n = run.total_steps() - before;
                steps += n;
                grain_steps += n as f64 * run.sim().grains().len() as f64;
                if status != Status::Running {
                    break;
                }
            }
            let secs = t.elapsed().as_secs_f64();
            line += &format!(" {:.0} | {:.3e} |", steps as f64 / secs, grain_steps / secs);
        }
        say!("{line}");
    }
    Ok(())
}
