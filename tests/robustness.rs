//! Contract: nothing lost, nothing trusted blindly. One case (at least)
//! from each class of the adversarial review (issue 15):
//!
//! * checkpoints are versioned, checksummed and checked field by field: a
//!   damaged or edited one is refused (exit code 2) naming the field;
//! * output directories: `summary.json` is written last, stale temporary
//!   files are removed, one writer per directory (a second exits 2 naming
//!   the holder), `shapes svg -o DIR` and `accuracy --out` on a bad path
//!   fail at once and leave nothing behind;
//! * sweeps: an unknown material is the sweep file's error;
//! * magnitudes: a sample too large for the machine, or larger than asked
//!   for, a NaN measure, a packing box far larger than its grains, a radius
//!   beyond any length; type errors name the key's line; inputs that are
//!   not regular files; a library that is not there; CLI numbers;
//! * outline geometry at any scale, large outlines, BOM and CRLF.

use grainlab::io::checkpoint_file;
use grainlab::io::preset::Preset;
use grainlab::protocol::Run;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn lib() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shape_library")
}

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("grainlab-robust-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn grainlab(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grainlab"))
        .args(args)
        .env("GRAINLAB_LIBRARY", lib())
        .output()
        .unwrap()
}

/// Runs grainlab and expects exit code 2: the stderr.
fn refused(args: &[&str]) -> String {
    let out = grainlab(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?} should exit 2: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    err
}

/// A preset of the teaching sample (68 grains, from a shipped packing).
const SMALL: &str = r#"
name = "small"
[sample]
material = "ottawa_rounded"
width = 3e-3
height = 3e-3
[preparation]
method = "packing"
file = "packings/teaching_ottawa_rounded.csv"
[consolidation]
p0 = 40e3
[output]
record_every = 100
"#;

fn small_run() -> Run {
    let p = Preset::parse(SMALL, Path::new("small.toml")).unwrap();
    let mut run = p.build(&lib(), Path::new("presets")).unwrap();
    run.advance(300).unwrap();
    run
}

// ---------------------------------------------------------------- checkpoints

/// The checkpoint's body as JSON, edited by `edit`, wrapped again with a
/// valid checksum, then read and restored: the error.
fn restore_edited(run: &Run, edit: impl Fn(&mut serde_json::Value)) -> String {
    let mut body = serde_json::to_value(run.checkpoint()).unwrap();
    edit(&mut body);
    let text = checkpoint_file::wrap(&serde_json::to_string(&body).unwrap());
    let path = Path::new("checkpoint.json");
    match checkpoint_file::parse(path, &text) {
        Err(e) => e.to_string(),
        Ok(l) => match Run::restore(l.checkpoint, None) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("an edited checkpoint was restored"),
        },
    }
}

/// An edit of a checkpoint's JSON.
type Edit = dyn Fn(&mut serde_json::Value);

#[test]
fn damaged_checkpoints_are_refused_naming_the_field() {
    let run = small_run();
    let cases: Vec<(&str, Box<Edit>)> = vec![
        (
            "checkpoint.sim.specs[0].disks[0].radius",
            Box::new(|v| v["sim"]["specs"][0]["disks"][0]["radius"] = (-1e-4).into()),
        ),
        (
            "checkpoint.sim.dt",
            Box::new(|v| v["sim"]["dt"] = (-1e-7).into()),
        ),
        (
            "checkpoint.sim.pairs[0].(i, j)",
            Box::new(|v| v["sim"]["pairs"][0]["j"] = 999_999.into()),
        ),
        (
            "checkpoint.sim.wall_candidates[0].(disk, wall)",
            Box::new(|v| v["sim"]["wall_candidates"][0]["wall"] = 7.into()),
        ),
        (
            "checkpoint.sim.states",
            Box::new(|v| {
                v["sim"]["states"].as_array_mut().unwrap().pop();
            }),
        ),
        (
            "checkpoint.sim.walls",
            Box::new(|v| v["sim"]["walls"] = serde_json::Value::Null),
        ),
        (
            "checkpoint.rig.record_every",
            Box::new(|v| v["rig"]["record_every"] = 0.into()),
        ),
        (
            "checkpoint.data.current",
            Box::new(|v| v["data"]["current"] = 99.into()),
        ),
        (
            "checkpoint.sim.specs[0].mass",
            Box::new(|v| v["sim"]["specs"][0]["mass"] = "heavy".into()),
        ),
    ];
    for (field, edit) in cases {
        let e = restore_edited(&run, edit);
        assert!(e.contains(field), "expected {field} in: {e}");
    }
    // The untouched body restores.
    let text = checkpoint_file::to_string(&run);
    let l = checkpoint_file::parse(Path::new("c.json"), &text).unwrap();
    Run::restore(l.checkpoint, None).unwrap();
}

#[test]
fn resume_refuses_an_edited_a_foreign_and_a_truncated_checkpoint() {
    let d = dir("resume");
    let out = d.join("run");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("preset.toml"), SMALL).unwrap();
    let good = checkpoint_file::to_string(&small_run());
    let ck = out.join("checkpoint.json");
    let o = out.to_str().unwrap();
    // One digit of the body changed, the checksum left as it was.
    let at = good.find("\"step\":").unwrap() + 7;
    let mut edited = good.clone().into_bytes();
    edited[at] = if edited[at] == b'1' { b'2' } else { b'1' };
    std::fs::write(&ck, &edited).unwrap();
    let e = refused(&["resume", o]);
    assert!(e.contains("checkpoint.json") && e.contains("sha256"), "{e}");
    // Another format version.
    std::fs::write(&ck, good.replacen("\"version\":1", "\"version\":2", 1)).unwrap();
    let e = refused(&["resume", o]);
    assert!(e.contains("version = 2"), "{e}");
    // An older grainlab's bare body.
    let body = &good[good.find("\"run\":").unwrap() + 6..good.len() - 2];
    std::fs::write(&ck, body).unwrap();
    let e = refused(&["resume", o]);
    assert!(e.contains("unversioned checkpoint"), "{e}");
    // Cut in half.
    std::fs::write(&ck, &good[..good.len() / 2]).unwrap();
    let e = refused(&["resume", o]);
    assert!(e.contains("not a grainlab checkpoint"), "{e}");
    // A valid checksum over a body no run can hold: the file and the field.
    let mut body = serde_json::to_value(small_run().checkpoint()).unwrap();
    body["sim"]["dt"] = (-3.8e-7).into();
    std::fs::write(
        &ck,
        checkpoint_file::wrap(&serde_json::to_string(&body).unwrap()),
    )
    .unwrap();
    let e = refused(&["resume", o]);
    assert!(
        e.contains("checkpoint.json") && e.contains("checkpoint.sim.dt"),
        "the file and the field: {e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

/// Bad input leaves nothing behind: an unknown material makes no run
/// directory, `resume` of a directory that is not there creates none, and
/// NaN anywhere in a preset or contacts too soft for its stress are input
/// errors (exit code 2) naming the field.
#[test]
fn bad_input_leaves_no_directory_and_names_the_field() {
    let d = dir("bad_input");
    let preset = d.join("p.toml");
    let base = "name = \"bad\"\n[sample]\nmaterial = \"circles\"\n[preparation]\nmethod = \"compaction\"\n";
    std::fs::write(&preset, base.replace("circles", "no_such_sand")).unwrap();
    let out = d.join("out");
    let e = refused(&[
        "run",
        preset.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(e.contains("no_such_sand"), "{e}");
    assert!(!out.exists(), "no directory for a run that never started");
    let missing = d.join("missing");
    let e = refused(&["resume", missing.to_str().unwrap()]);
    assert!(e.contains("no such run directory"), "{e}");
    assert!(!missing.exists(), "resume creates nothing");
    for (edit, field) in [
        (
            "[sample]\norientation = { fixed = nan }",
            "sample.orientation.fixed = NaN: must be finite",
        ),
        (
            "[engine]\nkn = 1e-30\n[sample]",
            "engine.kn = 1e-30: too soft",
        ),
    ] {
        let text = base.replacen("[sample]", edit, 1);
        std::fs::write(&preset, text).unwrap();
        let e = refused(&[
            "run",
            preset.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(e.contains("p.toml:") && e.contains(field), "{field}: {e}");
        assert!(!out.exists());
    }
    let _ = std::fs::remove_dir_all(&d);
}

// --------------------------------------------------------- output directories

#[test]
fn summary_comes_last_so_a_failed_write_leaves_none() {
    let d = dir("summary");
    // `sample.svg` cannot be written: a directory is in its place.
    std::fs::create_dir_all(d.join("sample.svg")).unwrap();
    let run = small_run();
    let label = grainlab::io::run_dir::RunLabel {
        name: "small",
        preset_path: "small.toml",
        seed: 1,
        status: "finished",
        wall_s: 0.0,
    };
    let extras = grainlab::io::run_dir::Extras {
        svg: true,
        ..Default::default()
    };
    let e = grainlab::io::run_dir::write(&d, &run, label, extras).unwrap_err();
    assert!(e.contains("sample"), "{e}");
    assert!(
        d.join("history.csv").exists(),
        "the files before it are written"
    );
    assert!(
        !d.join("summary.json").exists(),
        "no summary beside missing files"
    );
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.contains("tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn one_writer_per_directory_and_stale_temporaries_removed() {
    let d = dir("lock");
    let out = d.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let stale = out.join(".history.csv.grainlab-tmp");
    std::fs::write(&stale, "half a history").unwrap();
    let held = grainlab::io::dir_lock::lock(&out, "the robustness test").unwrap();
    assert!(
        !stale.exists(),
        "taking the lock removes stale temporary files"
    );
    let e = refused(&[
        "run",
        "teaching_liquefaction",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        e.contains("in use") && e.contains("the robustness test"),
        "{e}"
    );
    drop(held);
    // Released: another writer may take it.
    grainlab::io::dir_lock::lock(&out, "again").unwrap();
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn bad_output_paths_fail_at_once_and_leave_nothing() {
    let d = dir("paths");
    let target = d.join("gallery");
    std::fs::create_dir_all(&target).unwrap();
    let e = refused(&[
        "shapes",
        "svg",
        "glass_beads",
        "-o",
        target.to_str().unwrap(),
    ]);
    assert!(e.contains("is a directory"), "{e}");
    assert_eq!(
        std::fs::read_dir(&d).unwrap().count(),
        1,
        "nothing beside it"
    );
    // Under a regular file no directory can be made: refused before any study runs.
    std::fs::write(d.join("file"), "").unwrap();
    let bad = d.join("file").join("report");
    let e = refused(&["accuracy", "--quick", "--out", bad.to_str().unwrap()]);
    assert!(e.contains("cannot create"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

// ---------------------------------------------------------------------- sweeps

#[test]
fn a_sweep_of_an_unknown_material_is_refused_before_it_runs() {
    let d = dir("sweep");
    let f = d.join("sweep.toml");
    std::fs::write(
        &f,
        "name = \"s\"\nmaterials = [\"no_such_sand\"]\npreparations = [\"compaction\"]\ncsr = [0.1]\nseeds = 1\n",
    )
    .unwrap();
    let e = refused(&[
        "sweep",
        f.to_str().unwrap(),
        "--out",
        d.join("o").to_str().unwrap(),
    ]);
    assert!(
        e.contains("no_such_sand") && !e.contains("summary.json"),
        "{e}"
    );
    assert!(!d.join("o").exists(), "nothing run, nothing written");
    let _ = std::fs::remove_dir_all(&d);
}

// ------------------------------------------------------------------ magnitudes

fn preset_with(d: &Path, name: &str, text: &str) -> String {
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

const COMPACTION: &str = "name = \"x\"\n[sample]\nmaterial = \"glass_beads\"\nwidth = WIDTH\nheight = WIDTH\n[preparation]\nmethod = \"compaction\"\n";

#[test]
fn samples_beyond_the_machine_or_beyond_the_limit_are_refused_with_the_estimate() {
    let d = dir("size");
    let out = d.join("o");
    let huge = preset_with(&d, "huge.toml", &COMPACTION.replace("WIDTH", "1e308"));
    let e = refused(&["run", &huge, "--out", out.to_str().unwrap()]);
    assert!(
        e.contains("huge.toml") && e.contains("sample.width = 1e308"),
        "{e}"
    );
    assert!(e.contains("can index"), "{e}");
    let large = preset_with(&d, "large.toml", &COMPACTION.replace("WIDTH", "0.15"));
    let e = refused(&["run", &large, "--out", out.to_str().unwrap()]);
    assert!(e.contains("grains") && e.contains("memory"), "{e}");
    assert!(
        e.contains("--allow-large") || e.contains("available"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_nan_measure_is_an_instability_not_a_run_to_the_step_limit() {
    let text = SMALL.replace("[output]", "[engine]\nkn = 1e308\n[output]");
    let p = Preset::parse(&text, Path::new("stiff.toml")).unwrap();
    let mut run = p.build(&lib(), Path::new("presets")).unwrap();
    let e = run.run_to_end().unwrap_err().to_string();
    assert!(
        e.contains("not finite") && e.contains("unstable at step"),
        "{e}"
    );
}

#[test]
fn packings_far_larger_than_their_box_or_beyond_any_length_are_refused() {
    let d = dir("packing");
    let csv = include_str!("../presets/packings/teaching_ottawa_rounded.csv");
    let bx = include_str!("../presets/packings/teaching_ottawa_rounded.box");
    let preset = SMALL.replace("packings/teaching_ottawa_rounded.csv", "p.csv");
    let p = preset_with(&d, "p.toml", &preset);
    let out = d.join("o");
    std::fs::write(d.join("p.csv"), csv).unwrap();
    std::fs::write(d.join("p.box"), "-1e300 1e300 -1e300 1e300\n").unwrap();
    let e = refused(&["run", &p, "--out", out.to_str().unwrap()]);
    assert!(
        e.contains("p.box") && e.contains("more than 10 times"),
        "{e}"
    );
    std::fs::write(d.join("p.box"), bx).unwrap();
    let mut lines: Vec<String> = csv.lines().map(String::from).collect();
    let f: Vec<&str> = lines[1].split(',').collect();
    lines[1] = format!("{},{},1e308,{}", f[0], f[1], f[3]);
    std::fs::write(d.join("p.csv"), lines.join("\n")).unwrap();
    let e = refused(&["run", &p, "--out", out.to_str().unwrap()]);
    assert!(e.contains("p.csv:2") && e.contains("r = 1e308"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_type_error_inside_a_tagged_table_names_the_key_line() {
    let text = "name = \"x\"\n[sample]\nmaterial = \"glass_beads\"\n\n[preparation]\nmethod = \"compaction\"\ninitial_void_ratio = \"loose\"\n";
    let e = Preset::parse(text, Path::new("t.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("t.toml:7:"), "{e}");
    let text = "name = \"x\"\n[sample]\nmaterial = \"glass_beads\"\n[preparation]\nmethod = \"compaction\"\n[[stage]]\nkind = \"cyclic\"\nmax_cycles = 3\ncsrr = 0.1\n";
    let e = Preset::parse(text, Path::new("t.toml"))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("t.toml:9:") && e.contains("csrr"), "{e}");
}

#[test]
fn inputs_that_are_not_regular_files_and_missing_libraries_are_refused() {
    let d = dir("inputs");
    let out = d.join("o");
    let fifo = d.join("fifo.toml");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let e = refused(&[
            "run",
            fifo.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(e.contains("FIFO"), "{e}");
    }
    let e = refused(&["run", "/dev/zero", "--out", out.to_str().unwrap()]);
    assert!(e.contains("character device"), "{e}");
    let e = refused(&[
        "run",
        "teaching_liquefaction",
        "--out",
        out.to_str().unwrap(),
        "--library",
        "/no/such/library",
    ]);
    assert!(
        e.contains("/no/such/library") && e.contains("not a directory"),
        "{e}"
    );
    for args in [
        &["ui", "--bench", "nan"][..],
        &["presets", "--speed", "nan"],
        &["presets", "--speed", "0"],
        &["sweep", "sweep_quick", "--out", "x", "--jobs", "0"],
    ] {
        let e = refused(args);
        assert!(e.contains("invalid value"), "{args:?}: {e}");
    }
    let _ = std::fs::remove_dir_all(&d);
}

// -------------------------------------------------------------------- geometry

#[test]
fn outlines_are_judged_alike_at_every_scale_and_size() {
    use grainlab::geometry::Outline;
    use grainlab::Vec2;
    for s in [1e-20, 1e-6, 1.0, 1e120, 1e150, 1e200] {
        let sq = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(s, 0.0),
            Vec2::new(s, s),
            Vec2::new(0.0, s),
        ];
        let o = Outline::new(sq).unwrap_or_else(|e| panic!("a square of side {s}: {e}"));
        assert_eq!(o.convex_hull().len(), 4, "side {s}");
        let bow = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(s, s),
            Vec2::new(s, 0.0),
            Vec2::new(0.0, s),
        ];
        assert!(
            Outline::new(bow).is_err(),
            "a bow tie of side {s} crosses itself"
        );
    }
    // 20,000 points: the sweep finishes (all pairs would be 2e8 tests).
    let n = 20_000;
    let circle: Vec<Vec2> = (0..n)
        .map(|k| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            Vec2::new(t.cos(), t.sin())
        })
        .collect();
    let o = Outline::new(circle).unwrap();
    assert!((o.area() - std::f64::consts::PI).abs() < 1e-6);
    // 100,000 points of a concave grain: described (rotating calipers) and
    // fitted (banded containment) like any other outline; once a scan of
    // the hull per edge and of every edge per query, ~50 s.
    let n = 100_000;
    let grain: Vec<Vec2> = (0..n)
        .map(|k| {
            let t = k as f64 / n as f64 * std::f64::consts::TAU;
            let r = 1.0 + 0.2 * (3.0 * t).cos() + 0.05 * (17.0 * t).sin();
            Vec2::new(r * t.cos(), 0.7 * r * t.sin())
        })
        .collect();
    let o = Outline::new(grain).unwrap();
    let d = grainlab::shapes::descriptors::describe(&o);
    assert!(d.aspect_ratio > 1.3 && d.aspect_ratio < 1.5, "{d:?}");
    let fit = grainlab::shapes::fit::fit(&o, &grainlab::shapes::fit::FitParams::default());
    assert!(fit.coverage > 0.95, "coverage {}", fit.coverage);
}

#[test]
fn bom_and_crlf_are_read() {
    let d = dir("bom");
    let outline = d.join("o.csv");
    std::fs::write(&outline, "\u{feff}x,y\r\n0,0\r\n1,0\r\n1,1\r\n0,1\r\n").unwrap();
    let o = grainlab::io::outline_csv::read(&outline).unwrap();
    assert!((o.area() - 1.0).abs() < 1e-12);
    let csv = include_str!("../presets/packings/teaching_ottawa_rounded.csv");
    let p = d.join("p.csv");
    std::fs::write(&p, format!("\u{feff}{}", csv.replace('\n', "\r\n"))).unwrap();
    std::fs::write(
        d.join("p.box"),
        include_str!("../presets/packings/teaching_ottawa_rounded.box"),
    )
    .unwrap();
    let a = grainlab::io::Packing::read(&p, true).unwrap();
    let b = grainlab::io::Packing::parse(csv, Path::new("x.csv")).unwrap();
    assert_eq!(a.grains().len(), b.grains().len());
    let preset = d.join("s.toml");
    std::fs::write(&preset, format!("\u{feff}{}", SMALL.replace('\n', "\r\n"))).unwrap();
    Preset::read(&preset).unwrap();
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_restored_run_measures_as_the_original_before_its_first_step() {
    let run = small_run();
    let text = checkpoint_file::to_string(&run);
    let l = checkpoint_file::parse(Path::new("c.json"), &text).unwrap();
    let restored = Run::restore(l.checkpoint, None).unwrap();
    let (a, b) = (run.measure_now(), restored.measure_now());
    assert!(a.z > 0.0, "the sample has contacts");
    assert_eq!(
        (a.z, a.ubf, a.p_contacts, a.sigma_x),
        (b.z, b.ubf, b.p_contacts, b.sigma_x)
    );
}

/// A scene far longer than wide (a disk 5e12 m away: 1e9 cells uncapped) asks for more cells
/// than memory holds: the grid is capped, and it finds the same pairs.
#[test]
fn a_far_away_disk_does_not_blow_up_the_cell_grid() {
    use grainlab::geometry::BroadPhase;
    use grainlab::model::DiskKin;
    use grainlab::Vec2;
    let disk = |x: f64, y: f64| DiskKin {
        p: Vec2::new(x, y),
        r: 1e-3,
        ..Default::default()
    };
    let mut kin: Vec<DiskKin> = (0..100).map(|k| disk(1.9e-3 * k as f64, 0.0)).collect();
    kin.push(disk(5e12, 1e-3));
    let grain: Vec<u32> = (0..kin.len() as u32).collect();
    let mut out = Vec::new();
    let mut broad = BroadPhase::default();
    broad.find_pairs(&kin, &grain, 1e-4, |_, _| 0.0, |_, _| 1e-3, &mut out);
    assert_eq!(
        out.len(),
        99,
        "each disk touches the next, the far one none"
    );
    assert!(broad.heap_bytes() < 1 << 20, "{} bytes", broad.heap_bytes());
}
