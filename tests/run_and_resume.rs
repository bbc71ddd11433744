//! Contract: headless runs and checkpoints.
//! * `grainlab run PRESET --out DIR` writes history.csv (docs/physics.md §7 columns),
//!   summary.json, the final state (resumable, plus a packing CSV and box)
//!   and an SVG with force chains; consolidation ends with both wall
//!   stresses within 1 % of p0.
//! * A run stopped at any step and resumed from its checkpoint ends
//!   bit-identical to the uninterrupted run, in the library and through
//!   `grainlab resume`.
//! * `--quiet` drops the progress, not the result line.
//! * A finished run leaves no checkpoint behind, and `grainlab resume` of
//!   it says so, exits 0 and changes no file.

mod common;

use common::physics;
use grainlab::io::preset::Preset;
use grainlab::protocol::Run;
use std::path::{Path, PathBuf};
use std::process::Command;

const PRESET: &str = r#"
name = "test: small glass-bead pluviation"
seed = 3

[sample]
material = "glass_beads"
width = 2.5e-3
height = 2.5e-3

[preparation]
method = "pluviation"

[consolidation]
p0 = 20e3

[output]
record_every = 500
vtk = true
"#;

fn setup(tag: &str) -> (PathBuf, PathBuf) {
    let d = std::env::temp_dir().join(format!("grainlab-run-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join("preset.toml");
    std::fs::write(&p, PRESET).unwrap();
    (d, p)
}

fn lib() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/shape_library"))
}

fn build() -> Run {
    let p = Preset::parse(PRESET, Path::new("preset.toml")).unwrap();
    p.build(lib(), Path::new(".")).unwrap()
}

#[test]
fn resumed_run_ends_bit_identical() {
    let mut whole = build();
    whole.run_to_end().unwrap();
    let want = serde_json::to_string(&whole.checkpoint()).unwrap();

    // Stop at an awkward step, save, reload from text, finish.
    let mut part = build();
    part.advance(50_037).unwrap();
    let text = grainlab::io::checkpoint_file::to_string(&part);
    drop(part);
    let c = grainlab::io::checkpoint_file::parse(Path::new("checkpoint.json"), &text)
        .unwrap()
        .checkpoint;
    let p = Preset::parse(PRESET, Path::new("preset.toml")).unwrap();
    let mut resumed = Run::restore(c, p.material(lib()).unwrap()).unwrap();
    resumed.run_to_end().unwrap();
    let got = serde_json::to_string(&resumed.checkpoint()).unwrap();
    assert!(
        physics(&got) == physics(&want),
        "resumed state differs from the uninterrupted run"
    );
    assert_eq!(resumed.history(), whole.history());
    println!(
        "{} steps, {} history rows, identical",
        whole.total_steps(),
        whole.history().len()
    );
}

#[test]
fn run_writes_its_outputs_and_resume_reproduces_them() {
    let (d, p) = setup("cli");
    let out = d.join("out");
    let exe = env!("CARGO_BIN_EXE_grainlab");
    let r = Command::new(exe)
        .args([
            "run",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--checkpoint-every",
            "20000",
        ])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let said = String::from_utf8_lossy(&r.stdout);
    assert!(
        said.contains("steps in") && said.contains("wrote"),
        "--quiet drops the progress, not the result line: {said:?}"
    );
    for f in [
        "history.csv",
        "summary.json",
        "final_state.json",
        "final_packing.csv",
        "final_packing.box",
        "sample.svg",
        "final.vtk",
        "preset.toml",
    ] {
        assert!(out.join(f).exists(), "missing {f}");
    }
    assert!(
        !out.join("checkpoint.json").exists(),
        "a finished run leaves no checkpoint for a resume to go back to"
    );
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert_eq!(
        history.lines().next().unwrap(),
        grainlab::protocol::history::HEADER
    );
    assert!(history.lines().count() > 10);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "finished");
    for w in ["left", "right", "bottom", "top"] {
        let sigma = s["wall_stresses"][w].as_f64().unwrap();
        assert!((sigma - 20e3).abs() < 0.01 * 20e3, "{w} wall at {sigma} Pa");
    }
    let e = s["e"].as_f64().unwrap();
    assert!(e > 0.1 && e < 0.5, "void ratio {e}");
    assert!(
        std::fs::read_to_string(out.join("sample.svg"))
            .unwrap()
            .contains("<polyline"),
        "force chains drawn"
    );

    // Resume of the finished run: it says so and touches nothing.
    let files = |dir: &Path| {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap())
            .map(|e| {
                (
                    e.file_name().to_string_lossy().to_string(),
                    std::fs::read(e.path()).unwrap(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let before = files(&out);
    let r = Command::new(exe)
        .args(["resume", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    assert!(
        String::from_utf8_lossy(&r.stdout).contains("the run is finished"),
        "{}",
        String::from_utf8_lossy(&r.stdout)
    );
    assert!(
        files(&out) == before,
        "resume of a finished run changed its files"
    );

    // Resume from a checkpoint in the middle of the run, as an interrupted
    // run leaves one: the same end, bit for bit.
    let mut mid = build();
    mid.advance(20_000).unwrap();
    std::fs::write(
        out.join("checkpoint.json"),
        grainlab::io::checkpoint_file::to_string(&mid),
    )
    .unwrap();
    std::fs::remove_file(out.join("summary.json")).unwrap();
    let first_state = std::fs::read_to_string(out.join("final_state.json")).unwrap();
    let first_packing = std::fs::read_to_string(out.join("final_packing.csv")).unwrap();
    let r = Command::new(exe)
        .args(["resume", out.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let again = std::fs::read_to_string(out.join("final_state.json")).unwrap();
    assert!(
        physics(&again) == physics(&first_state),
        "resume reproduces the final state"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("final_packing.csv")).unwrap(),
        first_packing
    );
    assert_eq!(
        std::fs::read_to_string(out.join("history.csv")).unwrap(),
        history
    );
}

/// SIGINT (as Ctrl-C) stops a headless run at the end of its chunk: it
/// keeps the history, a summary that says "interrupted" and a checkpoint,
/// says how to go on, and exits 130; `resume` then ends where an
/// uninterrupted run ends, bit for bit. The signal is sent once a stage
/// line shows the run is under way, with the cyclic stage still to come.
#[test]
fn sigint_keeps_history_summary_and_checkpoint_and_exits_130() {
    let d = std::env::temp_dir().join(format!("grainlab-run-int-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    let exe = env!("CARGO_BIN_EXE_grainlab");
    let out = d.join("interrupted");
    let (code, err) = common::interrupt_when(
        Command::new(exe).args([
            "run",
            "teaching_liquefaction",
            "--out",
            out.to_str().unwrap(),
        ]),
        |line| line.contains("compact done"),
    );
    assert_eq!(code, Some(130), "exit code; stderr: {err}");
    assert!(
        err.contains("interrupted at step") && err.contains("grainlab resume"),
        "the message says how to go on: {err}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "interrupted");
    let history = std::fs::read_to_string(out.join("history.csv")).unwrap();
    assert!(history.lines().count() > 10, "the history so far is kept");
    assert!(out.join("checkpoint.json").exists());

    let r = Command::new(exe)
        .args(["resume", out.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let whole = d.join("whole");
    let r = Command::new(exe)
        .args([
            "run",
            "teaching_liquefaction",
            "--out",
            whole.to_str().unwrap(),
            "--quiet",
        ])
        .output()
        .unwrap();
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for f in ["history.csv", "final_packing.csv"] {
        assert!(
            std::fs::read(out.join(f)).unwrap() == std::fs::read(whole.join(f)).unwrap(),
            "{f}: the resumed run differs from the uninterrupted one"
        );
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "finished");
    let _ = std::fs::remove_dir_all(&d);
}
