//! Contract: studies over preset fields. A 2×2 study gives the numbers of
//! the four presets written by hand, bit for bit; its tidy table has one
//! row per run with every factor as a column; a rerun runs nothing; two
//! shards merged give the whole study's tables; a fraction's design says
//! its generators' aliasing; bad factors are named.

mod common;

use grainlab::study::{table, Study};
use std::path::{Path, PathBuf};

/// A tiny base preset: a 2.5 mm box of circles, compacted, consolidated.
const BASE: &str = r#"
name = "tiny base"
seed = 1
[sample]
material = "circles"
width = 2.5e-3
height = 2.5e-3
[engine]
mu = 0.25
[preparation]
method = "compaction"
max_cycles = 0
[consolidation]
p0 = 40e3
[output]
record_every = 100
svg = false
"#;

const STUDY: &str = r#"
name = "tiny study"
base = "base.toml"
seeds = [2]

[[factor]]
field = "engine.mu"
levels = [0.25, 0.5]

[[factor]]
field = "consolidation.p0"
levels = [40e3, 60e3]
"#;

/// Two two-level factors of the studies on built-in presets: the sample's
/// size (a table level) and the dashpot.
const SIZES: &str = r#"
[[factor]]
field = "sample"
levels = [{ width = 3e-3, height = 3e-3 }, { width = 4e-3, height = 4e-3 }]
[[factor]]
field = "engine.damping"
levels = [{ beta = 0.0 }, { beta = 0.7, limit = true }]
"#;

use common::{grainlab_cli as grainlab, grainlab_ok as ok};

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("grainlab-study-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("base.toml"), BASE).unwrap();
    d
}

#[test]
fn a_two_by_two_study_is_its_four_runs_and_resumes_and_shards() {
    let d = dir("2x2");
    let study = d.join("study.toml");
    std::fs::write(&study, STUDY).unwrap();
    let out = d.join("out");
    let first = ok(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        "2",
    ]);
    assert!(first.contains("4 runs to run"), "{first}");
    // The four cells against presets written by hand: the same numbers.
    for (cell, mu, p0) in [
        (0, "0.25", "40e3"),
        (1, "0.25", "60e3"),
        (2, "0.5", "40e3"),
        (3, "0.5", "60e3"),
    ] {
        let text = BASE
            .replace("seed = 1", "seed = 2")
            .replace("mu = 0.25", &format!("mu = {mu}"))
            .replace("p0 = 40e3", &format!("p0 = {p0}"));
        let preset = d.join(format!("hand_{cell}.toml"));
        std::fs::write(&preset, text).unwrap();
        let alone = d.join(format!("alone_{cell}"));
        ok(&[
            "run",
            preset.to_str().unwrap(),
            "--out",
            alone.to_str().unwrap(),
            "--quiet",
        ]);
        let run = out.join(format!("base_c{cell:02}_seed2"));
        for f in ["history.csv", "final_packing.csv"] {
            let a = std::fs::read_to_string(run.join(f)).unwrap();
            let b = std::fs::read_to_string(alone.join(f)).unwrap();
            assert!(
                a == b,
                "cell {cell} {f}: the study's run differs from the hand-written preset"
            );
        }
    }
    let runs = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let lines: Vec<&str> = runs.lines().collect();
    assert_eq!(lines.len(), 5, "a header and one row per run: {runs}");
    assert!(
        lines[0].starts_with("key,material,cell,seed,test,engine.mu,consolidation.p0,status,"),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains(",e,") && lines[0].contains(",fabric.rattlers,"),
        "{}",
        lines[0]
    );
    assert!(
        lines[4].starts_with("base_c03_seed2,,3,2,preparation,0.5,60000.0,finished,"),
        "{}",
        lines[4]
    );
    let cells = std::fs::read_to_string(out.join("cells.csv")).unwrap();
    assert_eq!(
        cells.lines().count(),
        5,
        "one row per cell (one material, test, response): {cells}"
    );
    assert!(
        cells.contains(",c02,engine.mu = 0.5; consolidation.p0 = 40000.0,e,1,"),
        "{cells}"
    );
    let effects = std::fs::read_to_string(out.join("effects.csv")).unwrap();
    for e in [
        ",A,engine.mu,",
        ",B,consolidation.p0,",
        ",AB,engine.mu x consolidation.p0,",
    ] {
        assert!(effects.contains(e), "{e} in {effects}");
    }
    // A rerun runs nothing and writes the same tables.
    let again = ok(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(again.contains("0 runs to run"), "{again}");
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap(), runs);
    // Two shards merged: the whole study's tables.
    let (s1, s2) = (d.join("s1"), d.join("s2"));
    for (s, k) in [(&s1, "1/2"), (&s2, "2/2")] {
        ok(&[
            "study",
            study.to_str().unwrap(),
            "--out",
            s.to_str().unwrap(),
            "--shard",
            k,
        ]);
    }
    ok(&["study", "merge", s1.to_str().unwrap(), s2.to_str().unwrap()]);
    for f in [
        "runs.csv",
        "cells.csv",
        "effects.csv",
        "design.txt",
        "design.csv",
    ] {
        let a = std::fs::read_to_string(out.join(f)).unwrap();
        let b = std::fs::read_to_string(s1.join(f)).unwrap();
        assert!(a == b, "{f}: merged shards differ from the whole study");
    }
}

#[test]
fn a_fraction_aliases_as_its_generators_say() {
    let text = r#"
name = "fraction"
base = "teaching_liquefaction"
seeds = 1
generators = ["D = ABC"]
[[factor]]
field = "engine.mu"
levels = [0.25, 0.5]
[[factor]]
field = "engine.ks_ratio"
levels = [0.5, 0.8]
[[factor]]
field = "engine.local_damping"
levels = [0.5, 0.7]
[[factor]]
field = "consolidation.p0"
levels = [40e3, 60e3]
"#;
    let s = Study::parse(text, Path::new("fraction.toml")).unwrap();
    assert_eq!(s.cells.len(), 8, "2^(4-1)");
    let d = table::design_txt(&s);
    assert!(d.contains("resolution 4") && d.contains("I = ABCD"), "{d}");
    // In every cell D's level is the product of A's, B's and C's (coded).
    let x = |l: usize| if l == 1 { 1 } else { -1 };
    for c in &s.cells {
        assert_eq!(x(c[3]), x(c[0]) * x(c[1]) * x(c[2]));
    }
    // design.csv: a row per cell and factor, the level as TOML.
    let csv = table::design_csv(&s);
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "cell,factor,field,index,level");
    assert_eq!(rows.len(), 1 + 8 * 4, "{csv}");
    for (c, cell) in s.cells.iter().enumerate() {
        let d = &rows[1 + 4 * c + 3];
        let level = ["40000.0", "60000.0"][cell[3]];
        assert_eq!(
            *d,
            format!("c{c:02},D,consolidation.p0,{},{level}", cell[3]),
            "{csv}"
        );
    }
    assert_eq!(s.plan().len(), 8);
    let three = text.replace("levels = [40e3, 60e3]", "levels = [40e3, 50e3, 60e3]");
    let e = Study::parse(&three, Path::new("fraction.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("fraction.toml") && e.contains("two levels per factor"),
        "{e}"
    );
}

#[test]
fn bad_factors_are_named() {
    let d = dir("bad");
    let study = d.join("study.toml");
    let out = d.join("out");
    for (text, want) in [
        (
            STUDY.replace("levels = [0.25, 0.5]", "levels = [0.25, -1.0]"),
            "engine.mu",
        ),
        (
            STUDY.replace("field = \"engine.mu\"", "field = \"engine.mew\""),
            "mew",
        ),
        (
            STUDY.replace("levels = [0.25, 0.5]", "levels = [0.25]"),
            "at least two",
        ),
        (STUDY.replace("base.toml", "nowhere.toml"), "nowhere"),
        (
            STUDY.replace("seeds = [2]", "seeds = [2]\ncolour = 1"),
            "colour",
        ),
        (
            format!("{STUDY}\n[set]\n\"engine.kn\" = -5.0\n"),
            "engine.kn",
        ),
        (
            format!("{STUDY}\n[set]\n\"engine.mu\" = 0.3\n"),
            "`engine.mu` is also factor A",
        ),
    ] {
        std::fs::write(&study, &text).unwrap();
        let (code, msg) = grainlab(&[
            "study",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, Some(2), "{want}: {msg}");
        assert!(
            msg.contains("study.toml") && msg.contains(want),
            "{want}: {msg}"
        );
    }
    assert!(!out.exists(), "nothing written for bad input");
}

#[test]
fn a_table_level_sets_several_fields_and_keeps_the_rest() {
    let text = format!(
        r#"
name = "sizes"
base = "teaching_liquefaction"
materials = ["glass_beads", "ottawa_angular"]
seeds = [1, 2]
csr = [0.1, 0.2]
[set]
"engine.mu" = 0.3
{SIZES}"#
    );
    let s = Study::parse(&text, Path::new("sizes.toml")).unwrap();
    let bad =
        format!("{text}\n[contrast]\nplus = [\"daytona_beach\"]\nminus = [\"glass_beads\"]\n");
    let e = Study::parse(&bad, Path::new("sizes.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("sizes.toml")
            && e.contains("`daytona_beach` is not one of the study's materials"),
        "{e}"
    );
    let jobs = s.jobs().unwrap();
    assert_eq!(
        jobs.len(),
        2 * 4 * 2 * 2,
        "materials × cells × seeds × CSRs"
    );
    let j = jobs
        .iter()
        .find(|j| j.key == "ottawa_angular_c03_seed2_csr0.200")
        .unwrap();
    assert_eq!(
        (j.preset.sample.width, j.preset.sample.height),
        (4e-3, 4e-3)
    );
    assert_eq!(j.preset.sample.material, "ottawa_angular");
    assert_eq!(j.preset.seed, 2);
    let damping = j.preset.engine.damping;
    assert_eq!((damping.beta, damping.limit), (Some(0.7), true));
    assert!(!j.preset.output.svg, "studies write no figures of samples");
    assert_eq!(j.preset.engine.mu, 0.3, "[set] applies to every run");
    // The base's other sample fields are kept.
    let base = grainlab::io::preset::Preset::open(Path::new("teaching_liquefaction"))
        .unwrap()
        .0;
    assert_eq!(j.preset.sample.d50, base.sample.d50);
}

/// The shipped study files parse and make every run's preset.
#[test]
fn shipped_studies_make_their_presets() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/studies");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let s = Study::read(&path).unwrap_or_else(|e| panic!("{e}"));
        let jobs = s.jobs().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(jobs.len(), s.plan().len(), "{}", path.display());
        n += 1;
    }
    assert!(n >= 1);
}

#[test]
fn a_study_without_factors_is_one_cell_and_writes_its_tests_curves() {
    let d = dir("tests");
    let study = d.join("study.toml");
    let text = r#"
name = "one cell"
base = "base.toml"
seeds = [1, 2]
csr = [0.3]
max_cycles = 5
undrained = ["compression"]
"#;
    std::fs::write(&study, text).unwrap();
    let out = d.join("out");
    let said = ok(&[
        "study",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(said.contains("1 cells, 4 runs to run"), "{said}");
    let read = |f: &str| std::fs::read_to_string(out.join(f)).unwrap();
    assert!(read("design.txt").contains("full factorial, 1 cells"));
    assert!(read("effects.csv").contains("without factors has no effects"));
    // The sweep's tables, the one cell under its preparation's name.
    let csr_n = read("csr_n.csv");
    let rows: Vec<&str> = csr_n.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csr_n}");
    assert!(
        rows.iter()
            .all(|r| r.starts_with("circles,compaction,0.3,")),
        "{csr_n}"
    );
    let crr = read("crr.csv");
    assert!(
        crr.lines()
            .nth(1)
            .unwrap()
            .starts_with("circles,compaction,"),
        "{crr}"
    );
    let row: Vec<&str> = crr.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(row[9], "2", "crr.csv: both samples' undrained tests: {crr}");
    let undrained = read("undrained.csv");
    assert_eq!(undrained.lines().count(), 3, "{undrained}");
    // With a factor, each cell is a curve of its own.
    let two = d.join("two.toml");
    std::fs::write(
        &two,
        format!("{text}\n[[factor]]\nfield = \"engine.mu\"\nlevels = [0.25, 0.5]\n"),
    )
    .unwrap();
    let out2 = d.join("out2");
    ok(&[
        "study",
        two.to_str().unwrap(),
        "--out",
        out2.to_str().unwrap(),
    ]);
    let crr = std::fs::read_to_string(out2.join("crr.csv")).unwrap();
    for cell in ["compaction_c00", "compaction_c01"] {
        assert!(crr.contains(&format!("circles,{cell},")), "{crr}");
    }
}

/// The contrast's effects, from a synthetic table: angular minus rounded
/// e is 0.03 + 0.01 at the second size (so the size factor's effect on the
/// contrast is 0.02), whatever the damping, which moves both materials.
#[test]
fn contrast_effects_say_which_factor_drives_the_contrast() {
    let text = format!(
        r#"
name = "sizes"
base = "teaching_liquefaction"
materials = ["glass_beads", "ottawa_angular"]
seeds = [1, 2, 3]
[contrast]
plus = ["ottawa_angular"]
minus = ["glass_beads"]
{SIZES}"#
    );
    let s = Study::parse(&text, Path::new("sizes.toml")).unwrap();
    let rows: Vec<table::Row> = s
        .plan()
        .into_iter()
        .map(|plan| {
            let c = &s.cells[plan.cell];
            let x = |l: usize| if l == 1 { 1.0 } else { -1.0 };
            let jitter = 0.001 * (plan.seed as f64 - 2.0);
            let e = if plan.material == "ottawa_angular" {
                0.28 + 0.01 * x(c[0]) + 0.005 * x(c[1])
            } else {
                0.25 + 0.005 * x(c[1])
            } + jitter;
            table::Row {
                plan,
                status: "finished".into(),
                numbers: [("e".to_string(), e)].into_iter().collect(),
                dir: None,
            }
        })
        .collect();
    let csv = table::contrast_effects_csv(&s, &rows);
    let field = |effect: &str, k: usize| -> f64 {
        let line = csv
            .lines()
            .find(|l| l.split(',').nth(2) == Some(effect))
            .unwrap_or_else(|| panic!("no effect {effect}: {csv}"));
        line.split(',').nth(k).unwrap().parse().unwrap()
    };
    assert!((field("A", 4) - 0.02).abs() < 1e-12, "{csv}");
    assert!(field("B", 4).abs() < 1e-12, "{csv}");
    assert!(field("AB", 4).abs() < 1e-12, "{csv}");
    assert_eq!(
        field("A", 7),
        24.0,
        "runs: 2 materials x 4 cells x 3 seeds: {csv}"
    );
    // Every cell's contrast (0.02 or 0.04) passes with three seeds; with
    // one seed a material has no spread, and nothing passes.
    let passes = |rows: &[table::Row]| -> Vec<String> {
        table::contrasts_csv(&s, rows)
            .lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().to_string())
            .collect()
    };
    assert_eq!(passes(&rows), vec!["true"; 4]);
    let one: Vec<table::Row> = rows.iter().filter(|r| r.plan.seed == 1).cloned().collect();
    assert_eq!(passes(&one), vec!["false"; 4]);
}
