//! Contract: sweeps. Every job's directory is complete on its own; a rerun
//! skips finished jobs; two shards merged give the same csr_n.csv as the
//! unsharded sweep; `seeds = N` means seeds 1 to N; the per-CSR summary
//! and the CRR table are written beside `csr_n.csv`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

const SWEEP: &str = r#"
name = "tiny sweep"
materials = ["circles"]
preparations = ["compaction"]
csr = [0.05, 0.3]
seeds = 2
max_cycles = 2
size = 2.5e-3
"#;

fn grainlab(args: &[&str]) -> String {
    common::grainlab_ok(args)
}

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("grainlab-sweep-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn rerun_skips_finished_and_shards_merge_to_the_whole() {
    let d = dir("all");
    let sweep = d.join("sweep.toml");
    std::fs::write(&sweep, SWEEP).unwrap();
    let whole = d.join("whole");
    let first = grainlab(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        whole.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert!(
        first.contains("ran 6 jobs") && first.contains("skipped 0"),
        "{first}"
    );
    // One progress line per job, counted out of the total, with its outcome.
    assert!(first.contains("6 jobs to run"), "{first}");
    for k in 1..=6 {
        assert!(
            first.contains(&format!("[{k}/6] ")),
            "progress {k}/6: {first}"
        );
    }
    assert!(
        first.contains("circles_compaction_undrained_compression_seed1: undrained peak q/p0' = "),
        "{first}"
    );
    assert!(
        first.contains("circles_compaction_csr0.300_seed1: liquefied at N = ")
            || first.contains("circles_compaction_csr0.300_seed1: no liquefaction in "),
        "{first}"
    );
    for entry in std::fs::read_dir(&whole).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            for f in ["summary.json", "history.csv", "preset.toml"] {
                assert!(p.join(f).exists(), "{} lacks {f}", p.display());
            }
            let cyclic = p.to_string_lossy().contains("_csr");
            for f in ["stress_path.svg", "stress_path.png", "ru_gamma.png"] {
                assert_eq!(p.join(f).exists(), cyclic, "{} {f}", p.display());
            }
        }
    }
    let again = grainlab(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        whole.to_str().unwrap(),
    ]);
    assert!(
        again.contains("ran 0 jobs") && again.contains("skipped 6"),
        "a rerun recomputes nothing: {again}"
    );

    let (s1, s2) = (d.join("shard1"), d.join("shard2"));
    grainlab(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        s1.to_str().unwrap(),
        "--shard",
        "1/2",
    ]);
    grainlab(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        s2.to_str().unwrap(),
        "--shard",
        "2/2",
    ]);
    let merged = grainlab(&["sweep", "merge", s1.to_str().unwrap(), s2.to_str().unwrap()]);
    assert!(merged.contains("merged 6 runs"), "{merged}");
    let a = std::fs::read_to_string(whole.join("csr_n.csv")).unwrap();
    let b = std::fs::read_to_string(s1.join("csr_n.csv")).unwrap();
    assert_eq!(a, b, "shard + merge equals the unsharded sweep");
    assert_eq!(a.lines().count(), 5);
    assert!(s1.join("csr_n_compaction.svg").exists());
    assert!(s1.join("csr_n_compaction.png").exists());
    let seeds: Vec<&str> = a
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(3).unwrap())
        .collect();
    assert_eq!(
        seeds,
        ["1", "1", "2", "2"],
        "seeds = 2 is seeds 1 and 2: {a}"
    );
    let summary = std::fs::read_to_string(whole.join("csr_n_summary.csv")).unwrap();
    let rows: Vec<&str> = summary.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "one row per CSR: {summary}");
    for r in &rows {
        assert_eq!(r.split(',').nth(3), Some("2"), "two runs at each CSR: {r}");
    }
    let crr = std::fs::read_to_string(whole.join("crr.csv")).unwrap();
    assert!(
        crr.starts_with("material,preparation,points,a,b,CRR15,CRR15_lo,CRR15_hi,CRR15_interval,undrained_tests,peak_q_p0,pt_p_p0"),
        "{crr}"
    );
    assert_eq!(crr.lines().count(), 2, "one curve: {crr}");
    let curve: Vec<&str> = crr.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(curve[9], "2", "both samples sheared undrained: {crr}");
    assert_eq!(
        curve[8], "none: no liquefied run",
        "no interval, and why: {crr}"
    );
    let undrained = std::fs::read_to_string(whole.join("undrained.csv")).unwrap();
    let rows: Vec<Vec<&str>> = undrained
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2, "one undrained test per sample: {undrained}");
    let mut peaks = Vec::new();
    for r in &rows {
        assert_eq!((r[2], r[9]), ("compression", "finished"), "{undrained}");
        let (peak, pt, end): (f64, f64, f64) = (
            r[5].parse().unwrap(),
            r[7].parse().unwrap(),
            r[8].parse().unwrap(),
        );
        assert!(
            peak > 0.0 && peak >= end && pt > 0.0 && pt <= 1.0 + 1e-9,
            "{undrained}"
        );
        peaks.push(peak);
    }
    let mean = (peaks[0] + peaks[1]) / 2.0;
    let reported: f64 = curve[10].parse().unwrap();
    assert!(
        (reported - mean).abs() < 1e-4,
        "crr.csv gives the mean peak: {crr}"
    );
}

#[test]
fn a_shared_preparation_gives_the_numbers_of_a_separate_run() {
    let d = dir("branch");
    let sweep = d.join("sweep.toml");
    std::fs::write(&sweep, SWEEP.replace("seeds = 2", "seeds = [3]")).unwrap();
    let out = d.join("out");
    grainlab(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "1",
    ]);
    for key in [
        "circles_compaction_csr0.050_seed3",
        "circles_compaction_csr0.300_seed3",
    ] {
        same_as_a_separate_run(&out.join(key), &d.join(format!("alone_{key}")));
    }
}

/// Runs the preset of the sweep job in `job` on its own into `alone` and
/// asserts that its history and final packing are the job's, bit for bit.
fn same_as_a_separate_run(job: &Path, alone: &Path) {
    grainlab(&[
        "run",
        job.join("preset.toml").to_str().unwrap(),
        "--out",
        alone.to_str().unwrap(),
        "--quiet",
    ]);
    for f in ["history.csv", "final_packing.csv"] {
        let a = std::fs::read_to_string(job.join(f)).unwrap();
        let b = std::fs::read_to_string(alone.join(f)).unwrap();
        assert!(
            a == b,
            "{}/{f}: the sweep's job differs from a separate run of its preset",
            job.display()
        );
    }
}

#[test]
fn an_unknown_preparation_is_refused_by_name() {
    let d = dir("badprep");
    let sweep = d.join("sweep.toml");
    std::fs::write(
        &sweep,
        SWEEP.replace("[\"compaction\"]", "[\"compaction\", \"tamping\"]"),
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_grainlab"))
        .args(["sweep", sweep.to_str().unwrap(), "--out"])
        .arg(d.join("out"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`tamping` is not pluviation, compaction or compaction_cycles"),
        "{err}"
    );
}

#[test]
fn shipped_sweeps_are_found_by_name() {
    use grainlab::sweep::SweepSpec;
    for (name, _) in grainlab::sweep::BUILTIN {
        // A path that is not there falls back to the shipped sweep of its
        // name, whatever the working directory.
        let by_name = SweepSpec::open(&dir("byname").join(format!("{name}.toml"))).unwrap();
        let by_path = SweepSpec::read(
            &Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("presets")
                .join(format!("{name}.toml")),
        )
        .unwrap();
        assert_eq!(by_name, by_path, "{name}");
    }
    let paper = SweepSpec::open(&dir("byname").join("sweep_paper")).unwrap();
    assert_eq!((paper.materials.len(), paper.seeds.len()), (6, 5));
    let err = SweepSpec::open(Path::new("sweep_nonesuch"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("sweep_nonesuch") && err.contains("shipped: sweep_quick, sweep_paper"),
        "{err}"
    );
}

/// SIGINT stops a sweep: the job under way writes what it has (status
/// "interrupted"), the results so far are written, and it exits 130 saying
/// to rerun; the rerun runs what is left and ends with the csr_n.csv of an
/// uninterrupted sweep.
#[test]
fn an_interrupted_sweep_goes_on_when_rerun() {
    let d = dir("int");
    let sweep = d.join("sweep.toml");
    std::fs::write(
        &sweep,
        SWEEP.replace("csr = [0.05, 0.3]", "csr = [0.05, 0.1, 0.2, 0.3]"),
    )
    .unwrap();
    let lib = Path::new(env!("CARGO_MANIFEST_DIR")).join("shape_library");
    let out = d.join("stopped");
    let args = |o: &Path| {
        vec![
            "sweep".to_string(),
            sweep.display().to_string(),
            "--out".into(),
            o.display().to_string(),
            "--jobs".into(),
            "1".into(),
            "--library".into(),
            lib.display().to_string(),
        ]
    };
    let (code, err) = common::interrupt_when(
        Command::new(env!("CARGO_BIN_EXE_grainlab")).args(args(&out)),
        |line| line.starts_with("[1/"),
    );
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("rerun the same command"), "{err}");
    // Interrupted is not failed.
    assert!(
        err.contains("jobs interrupted or not begun, 0 failed"),
        "{err}"
    );
    let partial = std::fs::read_to_string(out.join("csr_n.csv")).unwrap();
    let again = grainlab(
        &args(&out)[..6]
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    assert!(again.contains("skipped"), "{again}");
    let whole = d.join("whole");
    grainlab(
        &args(&whole)[..6]
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    let a = std::fs::read_to_string(out.join("csr_n.csv")).unwrap();
    let b = std::fs::read_to_string(whole.join("csr_n.csv")).unwrap();
    assert_eq!(
        a, b,
        "after the rerun, as if never stopped (partial: {partial})"
    );
}

/// Inputs that would lose results are refused with exit code 2: CSRs equal
/// to 3 decimals (one job directory for two jobs), and a shard to merge
/// that is not there.
#[test]
fn duplicate_jobs_and_missing_shards_are_refused() {
    let d = dir("dup");
    let sweep = d.join("sweep.toml");
    std::fs::write(&sweep, SWEEP.replace("[0.05, 0.3]", "[0.2, 0.2001]")).unwrap();
    let run = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_grainlab"))
            .args(args)
            .output()
            .unwrap()
    };
    let out = d.join("out");
    let r = run(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains("sweep.toml") && err.contains("csr0.200") && err.contains("listed once"),
        "{err}"
    );
    let missing = d.join("no_such_shard");
    let r = run(&[
        "sweep",
        "merge",
        d.to_str().unwrap(),
        missing.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&r.stderr);
    assert_eq!(r.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no_such_shard") && err.contains("no such sweep directory"),
        "{err}"
    );
}

/// `boundary = "periodic"` puts every job of a sweep in a periodic cell of
/// the sample's size (each job's preset says so, and a separate run of it
/// gives the job's numbers); a sweep that would pluviate in a cell is
/// refused, naming the field, with exit code 2.
#[test]
fn a_periodic_sweep_runs_its_jobs_in_cells() {
    let d = dir("periodic");
    let sweep = d.join("sweep.toml");
    let text = SWEEP.replace("seeds = 2", "seeds = [1]\nboundary = \"periodic\"");
    std::fs::write(&sweep, text.replace("[0.05, 0.3]", "[0.3]")).unwrap();
    let out = d.join("out");
    grainlab(&[
        "sweep",
        sweep.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "1",
    ]);
    let key = "circles_compaction_csr0.300_seed1";
    let job = out.join(key);
    let preset = std::fs::read_to_string(job.join("preset.toml")).unwrap();
    assert!(preset.contains("boundary = \"periodic\""), "{preset}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(job.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["boundary"], "periodic", "{summary}");
    assert!(summary["cell"].is_object(), "{summary}");
    same_as_a_separate_run(&job, &d.join("alone"));

    std::fs::write(&sweep, text.replace("[\"compaction\"]", "[\"pluviation\"]")).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_grainlab"))
        .args(["sweep", sweep.to_str().unwrap(), "--out"])
        .arg(d.join("refused"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{err}");
    assert!(
        err.contains("sweep.toml") && err.contains("sample.boundary") && err.contains("pluviation"),
        "{err}"
    );
}
