//! Contract: a preset can state a LAMMPS or YADE deck exactly.
//! * A packing without `[consolidation]` goes straight to its stages.
//! * `[engine] damping = { gamma_n }` and `dt = { fixed }` reach the engine.
//! * `kind = "relax"` with `steps` runs exactly that many steps, with
//!   `time` ends on the first step at or past it.
//! * A strain stage ends on the area strain; the history's cumulative
//!   strains equal `1 − L/L0` and `1 − A/A0` of the walls.
//! * Bad values name the file, the line and the field; a damaged
//!   checkpoint's stage state is refused.

use grainlab::io::preset::Preset;
use grainlab::params::{NormalDamping, TimeStep};
use grainlab::protocol::{Run, RunCheckpoint, StageSpec};
use std::path::Path;

/// A 4×4 square lattice of touching disks in a box that fits it, as a
/// packing file; returns its path.
fn lattice_packing(dir: &Path) -> std::path::PathBuf {
    let r = 2.5e-4;
    let mut csv = String::from("x,y,r\n");
    for i in 0..4 {
        for j in 0..4 {
            csv += &format!(
                "{},{},{r}\n",
                r + 2.0 * r * i as f64,
                r + 2.0 * r * j as f64
            );
        }
    }
    let path = dir.join("lattice.csv");
    std::fs::write(&path, csv).unwrap();
    std::fs::write(dir.join("lattice.box"), "0 0.002 0 0.002\n").unwrap();
    path
}

fn deck(stages: &str) -> String {
    format!(
        r#"
name = "deck"
[sample]
material = "circles"
width = 2e-3
height = 2e-3
[engine]
local_damping = 0.0
damping = {{ gamma_n = 333942 }}
dt = {{ fixed = 1e-7 }}
[preparation]
method = "packing"
file = "lattice.csv"
{stages}
[output]
record_every = 50
"#
    )
}

fn build(dir: &Path, text: &str) -> Run {
    lattice_packing(dir);
    let path = dir.join("deck.toml");
    std::fs::write(&path, text).unwrap();
    let (p, pdir) = Preset::open(&path).unwrap();
    p.build(Path::new("shape_library"), &pdir).unwrap()
}

#[test]
fn a_packing_deck_runs_exactly_its_stages() {
    let dir = tempfile::tempdir().unwrap();
    let mut run = build(
        dir.path(),
        &deck(
            "[[stage]]\nkind = \"relax\"\nsteps = 250\n\
             [[stage]]\nkind = \"strain\"\nrate_x = 1.0\nrate_y = 1.0\nvolumetric_strain = 0.01\n",
        ),
    );
    let names: Vec<_> = run.stages().iter().map(StageSpec::name).collect();
    assert_eq!(
        names,
        ["relax", "strain"],
        "no relax or consolidation added"
    );
    let p = run.sim().params();
    assert_eq!(p.damping, NormalDamping::GammaN(333942.0));
    assert_eq!(p.dt, TimeStep::Fixed(1e-7));
    assert_eq!(run.sim().dt(), 1e-7);
    run.run_to_end().unwrap();
    let results = run.results();
    assert_eq!(
        results[0].steps, 250,
        "relax by steps is exact, not by chunks"
    );
    // Walls at 0.5·rate·L each: area strain 1 − (1 − t)^2 reaches 1 % at
    // t = 1 − sqrt(0.99); the stage ends at the next check (100 steps).
    let t_end = 1.0 - 0.99f64.sqrt();
    let steps = results[1].steps as f64;
    assert!(
        steps * 1e-7 >= t_end && (steps - 100.0) * 1e-7 < t_end,
        "strain stage ended after {steps} steps"
    );
    let w = run.sim().walls().unwrap();
    let last = run.history().last().unwrap();
    let (ex, ey) = (1.0 - w.width() / 2e-3, 1.0 - w.height() / 2e-3);
    assert_eq!(last.eps_x_total, ex);
    assert_eq!(last.eps_y_total, ey);
    assert_eq!(last.eps_v_total, 1.0 - w.width() * w.height() / 4e-6);
    assert!(last.eps_v_total >= 0.01 && last.eps_v_total < 0.0101);
    assert!(
        last.p > 0.0 && last.p_contacts > 0.0,
        "the lattice is loaded"
    );
}

#[test]
fn relax_for_a_time_ends_on_the_first_step_past_it() {
    let dir = tempfile::tempdir().unwrap();
    let mut run = build(
        dir.path(),
        &deck("[[stage]]\nkind = \"relax\"\ntime = 3.33e-5\n"),
    );
    run.run_to_end().unwrap();
    let t = run.total_time();
    assert!(t >= 3.33e-5 && t - 1e-7 < 3.33e-5, "ended at t = {t}");
    assert_eq!(run.results()[0].steps, run.total_steps());
}

#[test]
fn bad_deck_values_name_the_field_and_line() {
    for (text, field, line) in [
        (
            deck("").replace("fixed = 1e-7", "fixed = -1e-7"),
            "engine.dt.fixed",
            10,
        ),
        (
            deck("").replace("gamma_n = 333942", "gamma_n = 3, beta = 0.1"),
            "give beta or gamma_n, not both",
            9,
        ),
        (
            deck("[[stage]]\nkind = \"relax\"\nsteps = 10\ntime = 1e-3\n"),
            "give steps or time, not both",
            17,
        ),
        (
            deck("[[stage]]\nkind = \"strain\"\nrate_x = 1.0\n"),
            "give strain (axial) or volumetric_strain",
            0,
        ),
    ] {
        let e = Preset::parse(&text, Path::new("deck.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("deck.toml"), "names the file: {e}");
        assert!(e.contains(field), "names {field}: {e}");
        if line > 0 {
            assert!(
                e.contains(&format!("deck.toml:{line}")),
                "names line {line}: {e}"
            );
        }
    }
}

#[test]
fn a_checkpoint_whose_stage_state_does_not_match_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut run = build(
        dir.path(),
        &deck("[[stage]]\nkind = \"relax\"\nsteps = 300\n"),
    );
    run.advance(120).unwrap();
    let mut v: serde_json::Value = serde_json::to_value(run.checkpoint()).unwrap();
    // The relax stage's state replaced by a cyclic stage's.
    v["data"]["state"] = serde_json::json!({"cyclic": {
        "direction": 1.0, "area0": 1.0, "d50": 1.0, "e0": 0.2, "inertial_max": 0.0}});
    let c: RunCheckpoint = serde_json::from_value(v.clone()).unwrap();
    let e = Run::restore(c, None).err().expect("refused").to_string();
    assert!(e.contains("checkpoint.data.state"), "{e}");
    v["data"]["state"] = serde_json::to_value(run.checkpoint()).unwrap()["data"]["state"].clone();
    v["data"]["current"] = serde_json::json!(7);
    let c: RunCheckpoint = serde_json::from_value(v).unwrap();
    let e = Run::restore(c, None).err().expect("refused").to_string();
    assert!(e.contains("checkpoint.data.current"), "{e}");
    // Unharmed, it resumes and finishes the 300 steps exactly.
    let mut resumed = Run::restore(run.checkpoint(), None).unwrap();
    resumed.run_to_end().unwrap();
    assert_eq!(resumed.results()[0].steps, 300);
}
