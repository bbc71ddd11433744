//! Contract: the `paper_*` presets are the runs of the stage-3 studies
//! that produced them (issue 31): for each material and preparation,
//! `presets/paper_<material>_<prep>.toml` has the sample, engine,
//! preparation and consolidation of `presets/studies/paper_<prep>.toml`'s
//! run of that material and seed, and the Fig. 9 pair is that run with
//! the study's cyclic stage at the figure's CSR.

use grainlab::io::preset::Preset;
use grainlab::study::Study;
use grainlab::sweep::{Job, Test};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn study_jobs(prep: &str) -> Vec<Job> {
    let path = root().join(format!("presets/studies/paper_{prep}.toml"));
    let s = Study::read(&path).unwrap_or_else(|e| panic!("{e}"));
    s.jobs().unwrap_or_else(|e| panic!("{e}"))
}

/// The parts of a run that make its numbers (not its name or outputs).
fn assert_same_run(preset: &Preset, job: &Job, path: &Path) {
    let what = format!("{} and the study's run {}", path.display(), job.key);
    assert_eq!(preset.seed, job.preset.seed, "seed: {what}");
    assert_eq!(preset.sample, job.preset.sample, "sample: {what}");
    assert_eq!(preset.engine, job.preset.engine, "engine: {what}");
    assert_eq!(
        preset.preparation, job.preset.preparation,
        "preparation: {what}"
    );
    assert_eq!(
        preset.consolidation, job.preset.consolidation,
        "consolidation: {what}"
    );
}

fn paper_presets() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("presets"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("paper_"))
        })
        .collect();
    out.sort();
    out
}

#[test]
fn paper_presets_are_the_stage_3_studies_runs() {
    let mut checked = 0;
    for prep in ["pluviation", "compaction"] {
        let jobs = study_jobs(prep);
        for path in paper_presets() {
            let name = path.file_stem().unwrap().to_string_lossy().to_string();
            if !name.ends_with(&format!("_{prep}")) {
                continue;
            }
            let preset = Preset::read(&path).unwrap_or_else(|e| panic!("{e}"));
            let job = jobs
                .iter()
                .find(|j| j.material == preset.sample.material && j.preset.seed == preset.seed)
                .unwrap_or_else(|| {
                    panic!(
                        "{}: no run of {} at seed {} in presets/studies/paper_{prep}.toml",
                        path.display(),
                        preset.sample.material,
                        preset.seed
                    )
                });
            assert_same_run(&preset, job, &path);
            assert!(
                preset.stages.is_empty(),
                "{}: a preparation preset",
                path.display()
            );
            checked += 1;
        }
    }
    assert_eq!(
        checked, 12,
        "six materials, pluviation and compaction, each a preset"
    );
}

#[test]
fn the_fig_9_pair_is_the_compaction_studys_run_at_its_csr() {
    let jobs = study_jobs("compaction");
    for (name, csr) in [
        ("paper_ottawa_rounded_cyclic", 0.05),
        ("paper_daytona_beach_cyclic", 0.16),
    ] {
        let path = root().join(format!("presets/{name}.toml"));
        let preset = Preset::read(&path).unwrap_or_else(|e| panic!("{e}"));
        let job = jobs
            .iter()
            .find(|j| {
                j.material == preset.sample.material
                    && j.preset.seed == preset.seed
                    && j.test == Test::Cyclic(csr)
            })
            .unwrap_or_else(|| panic!("{name}: no run at CSR {csr} in the compaction study"));
        assert_same_run(&preset, job, &path);
        assert_eq!(
            preset.stages,
            job.preset.stages,
            "{}: the cyclic stage of the study's run {}",
            path.display(),
            job.key
        );
    }
}
