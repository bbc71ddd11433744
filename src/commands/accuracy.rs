//! `grainlab accuracy`: error against run time, the three studies.

use super::Fail;
use crate::cli::Study;
use grainlab::shapes::library;
use std::path::Path;

/// `grainlab accuracy`.
pub fn accuracy(
    out: &Path,
    quick: bool,
    only: Option<Study>,
    library: Option<&Path>,
) -> Result<(), Fail> {
    use grainlab::accuracy::{self, clumps, rate, report, timestep, AccuracyError, Options};
    // Before hours of computing: the directory must take files.
    let _lock = grainlab::io::dir_lock::lock(out, "grainlab accuracy")?;
    let opts = Options {
        quick,
        library: library::library_dir(library)?,
        work: out.join("work"),
        verbose: true,
    };
    let fail = |e: AccuracyError| match e {
        AccuracyError::Input(e) => Fail::Input(e.to_string()),
        e => Fail::Run(e.to_string()),
    };
    let t = std::time::Instant::now();
    let studies = match only {
        None => accuracy::run(&opts).map_err(fail)?,
        Some(Study::Timestep) => vec![timestep::study(&opts).map_err(fail)?],
        Some(Study::Clumps) => vec![clumps::study(&opts).map_err(fail)?],
        Some(Study::Rate) => vec![rate::study(&opts).map_err(fail)?],
    };
    let header = format!(
        "`grainlab accuracy{}{}` took {:.0} s (grainlab {}).",
        if quick { " --quick" } else { "" },
        only.map(|s| format!(" --study {}", s.name()))
            .unwrap_or_default(),
        t.elapsed().as_secs_f64(),
        env!("CARGO_PKG_VERSION")
    );
    report::write(out, &studies, &header)
        .map_err(|e| Fail::Run(format!("{}: {e}", out.display())))?;
    for s in &studies {
        say!("{}", report::markdown(s));
    }
    say!("{header} Report: {}", out.join("accuracy.md").display());
    Ok(())
}
