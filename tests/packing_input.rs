//! Contract: packing files (docs/physics.md §8). A good file loads with its box and its
//! clumps; a malformed one gets one message naming the file, the line and
//! what is wrong, and the CLI exits with code 2 — never a panic.

use grainlab::io::Packing;
use std::path::{Path, PathBuf};
use std::process::Command;

fn write(dir: &Path, name: &str, csv: &str, bx: Option<&str>) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, csv).unwrap();
    if let Some(b) = bx {
        std::fs::write(p.with_extension("box"), b).unwrap();
    }
    p
}

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("grainlab-packing-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn good_files_load_with_box_and_clumps() {
    let d = tmp("good");
    let p = write(
        &d,
        "ok.csv",
        "x,y,r,grain\n0.001,0.001,0.0005,7\n0.0015,0.001,0.0004,7\n0.003,0.003,0.0005,2\n",
        Some("0 0.005 0 0.005\n"),
    );
    let pk = Packing::read(&p, true).unwrap();
    assert_eq!(pk.bounds, Some([0.0, 0.005, 0.0, 0.005]));
    let grains = pk.grains();
    assert_eq!(grains.len(), 2);
    assert_eq!(
        grains[0].disks.len(),
        2,
        "disks with the same label form one clump"
    );
}

#[test]
fn malformed_files_name_file_line_and_problem() {
    let d = tmp("bad");
    let cases = [
        (
            "header.csv",
            "x,y,radius\n1,1,1\n",
            Some("0 1 0 1"),
            ":1:",
            "header",
        ),
        (
            "nan.csv",
            "x,y,r\n0.1,0.1,0.01\n0.2,abc,0.01\n",
            Some("0 1 0 1"),
            ":3:",
            "y = `abc` is not a number",
        ),
        (
            "neg.csv",
            "x,y,r\n0.1,0.1,-0.01\n",
            Some("0 1 0 1"),
            ":2:",
            "radius must be > 0",
        ),
        (
            "fields.csv",
            "x,y,r\n0.1,0.1\n",
            Some("0 1 0 1"),
            ":2:",
            "2 fields; expected 3",
        ),
        (
            "inf.csv",
            "x,y,r\ninf,0.1,0.01\n",
            Some("0 1 0 1"),
            ":2:",
            "not finite",
        ),
        (
            "grain.csv",
            "x,y,r,grain\n0.1,0.1,0.01,-3\n",
            Some("0 1 0 1"),
            ":2:",
            "grain",
        ),
        (
            "nobox.csv",
            "x,y,r\n0.1,0.1,0.01\n",
            None,
            "nobox.box",
            "missing",
        ),
        (
            "badbox.csv",
            "x,y,r\n0.1,0.1,0.01\n",
            Some("0 1 1"),
            "badbox.box:1",
            "3 numbers; expected 4",
        ),
        (
            "flipbox.csv",
            "x,y,r\n0.1,0.1,0.01\n",
            Some("1 0 0 1"),
            "flipbox.box:1",
            "xmin < xmax",
        ),
        (
            "empty.csv",
            "x,y,r\n",
            Some("0 1 0 1"),
            "empty.csv",
            "no disks",
        ),
    ];
    let exe = env!("CARGO_BIN_EXE_grainlab");
    for (name, csv, bx, place, what) in cases {
        let p = write(&d, name, csv, bx);
        let msg = Packing::read(&p, true).unwrap_err().to_string();
        assert!(
            msg.contains(place) && msg.contains(what),
            "{name}: `{msg}` should contain `{place}` and `{what}`"
        );
        let out = Command::new(exe)
            .args(["bench", "--steps", "1", "--packing"])
            .arg(&p)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{name}: exit code");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(what) && err.lines().count() == 1,
            "{name}: one clear line, got `{err}`"
        );
    }
    let out = Command::new(exe)
        .args(["bench", "--packing", "/nonexistent/x.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.csv"));
}

/// An `n` × `n` lattice of touching 0.2 mm disks in its box, written to
/// `d/name`.
fn lattice(d: &std::path::Path, name: &str, n: usize) -> std::path::PathBuf {
    let mut csv = String::from("x,y,r\n");
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (2e-4 + 4e-4 * i as f64, 2e-4 + 4e-4 * j as f64);
            csv += &format!("{x},{y},2e-4\n");
        }
    }
    let side = 4e-4 * n as f64;
    write(d, name, &csv, Some(&format!("0 {side} 0 {side}")))
}

/// `grainlab bench --json` with `args` on `packing`, parsed.
fn bench_json(args: &[&str], packing: &std::path::Path) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_grainlab"))
        .arg("bench")
        .args(args)
        .args(["--json", "--packing"])
        .arg(packing)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn bench_json_has_the_documented_keys() {
    let d = tmp("bench");
    let p = lattice(&d, "lattice.csv", 10);
    let v = bench_json(&["--steps", "50", "--threads", "2"], &p);
    for key in [
        "steps",
        "wall_s",
        "ns_per_particle_step",
        "ns_per_grain_step",
        "contacts",
        "contacts_per_s",
        "threads",
        "neighbour_build_us",
    ] {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert!(v["neighbour_build_us"].as_f64().unwrap() > 0.0, "{v}");
    assert_eq!(v["steps"], 50);
    assert_eq!(v["threads"], 2);
    // A touching 10 x 10 lattice under gravity: every vertical contact is
    // loaded, horizontal ones touch within round-off.
    let c = v["contacts"].as_u64().unwrap();
    assert!((90..=180).contains(&c), "contacts {c}");
    // 100 grains stay serial: no blocks to clock.
    assert_eq!(v["parallel_blocks"], 1);
    assert!(v.get("block_us_per_step").is_none(), "{v}");

    // 70 x 70 grains split in two: each phase's two blocks clocked.
    let big = lattice(&d, "lattice70.csv", 70);
    let v = bench_json(&["--steps", "20", "--threads", "2"], &big);
    assert_eq!(v["parallel_blocks"], 2, "{v}");
    for phase in ["compute_contacts", "integrate"] {
        let blocks = v["block_us_per_step"][phase]
            .as_array()
            .expect("clocked blocks");
        assert_eq!(blocks.len(), 2, "{v}");
        for b in blocks {
            assert!(b["work"].as_f64().unwrap() > 0.0, "{v}");
            assert!(b["start"].as_f64().unwrap() >= 0.0, "{v}");
            // Every timed step once, by how late the block started.
            let counts = b["start_counts"].as_array().unwrap();
            let edges = v["block_us_per_step"]["start_edges_us"].as_array().unwrap();
            assert_eq!(counts.len(), edges.len() + 1, "{v}");
            let steps: u64 = counts.iter().map(|c| c.as_u64().unwrap()).sum();
            assert_eq!(steps, 20, "{v}");
        }
    }

    // --periodic times the walled scene and the cell on the same grains in
    // alternating slices, the same steps each, and gives their ratio.
    let v = bench_json(&["--steps", "50", "--periodic"], &p);
    assert_eq!(v["walls"]["boundary"], "walls", "{v}");
    assert_eq!(v["periodic"]["boundary"], "periodic", "{v}");
    assert_eq!(
        (
            v["walls"]["steps"].as_u64(),
            v["periodic"]["steps"].as_u64()
        ),
        (Some(50), Some(50))
    );
    assert_eq!(v["slices"], 20, "{v}");
    let (w, c) = (
        v["walls"]["ns_per_grain_step"].as_f64().unwrap(),
        v["periodic"]["ns_per_grain_step"].as_f64().unwrap(),
    );
    let ratio = v["ratio"].as_f64().unwrap();
    assert!((ratio - c / w).abs() < 1e-9 * ratio, "{v}");
    assert!(v["median_slice_ratio"].as_f64().unwrap() > 0.0, "{v}");
}

/// The shipped packings are in the binary: a `packings/NAME.csv` that is
/// not on disk reads as the shipped one, the same as the file in the
/// checkout (so the teaching preset works from any directory).
#[test]
fn shipped_packings_are_built_in() {
    let disk = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/presets/packings/teaching_ottawa_rounded.csv"
    ));
    let on_disk = Packing::read(disk, true).unwrap();
    let nowhere = Path::new("/nonexistent/packings/teaching_ottawa_rounded.csv");
    let built_in = Packing::read(nowhere, true).unwrap();
    assert_eq!(built_in, on_disk);
    assert!(built_in.bounds.is_some(), "with its box");
    let e = Packing::read(Path::new("/nonexistent/packings/other.csv"), true).unwrap_err();
    assert!(e.to_string().contains("cannot read"), "{e}");
}
