//! Contract: friction-controlled compaction (`preparation.mu_prep`)
//! compacts with the lower friction, restores the sample's friction and
//! re-equilibrates at p0; from the same circles it ends denser than the
//! paper's compaction at full friction. A `mu_prep` at or above the
//! sample's friction is refused, naming the field.

use grainlab::io::preset::Preset;
use grainlab::protocol::RunEvent;
use std::path::Path;

fn preset(extra: &str) -> String {
    format!(
        r#"
name = "compaction"
seed = 3
[sample]
material = "circles"
width = 2.5e-3
height = 2.5e-3
[preparation]
method = "compaction"
max_cycles = 0
{extra}
[output]
record_every = 500
"#
    )
}

fn e_after(text: &str) -> (f64, grainlab::protocol::Run) {
    let p = Preset::parse(text, Path::new("c.toml")).unwrap();
    let mut run = p.build(Path::new("shape_library"), Path::new(".")).unwrap();
    run.run_to_end().unwrap();
    (grainlab::measure::void_ratio(run.sim()).unwrap(), run)
}

#[test]
fn lower_friction_compacts_denser_and_is_restored() {
    let (e_paper, _) = e_after(&preset(""));
    let (e_fc, run) = e_after(&preset("mu_prep = 0.0"));
    println!("e at 40 kPa: full friction {e_paper:.4}, friction-controlled {e_fc:.4}");
    assert!(e_fc < e_paper - 0.005, "{e_fc} vs {e_paper}");
    assert_eq!(run.sim().params().mu, 0.25, "friction restored");
    assert!(run
        .events()
        .iter()
        .any(|e| matches!(e, RunEvent::FrictionRestored { mu, .. } if *mu == 0.25)));
    let s = grainlab::measure::wall_stresses(run.sim()).unwrap();
    for x in s {
        assert!(
            (x / 40e3 - 1.0).abs() < 0.02,
            "re-equilibrated at p0: {s:?}"
        );
    }
    assert_eq!(run.p0(), 40e3);
}

#[test]
fn mu_prep_must_be_below_the_friction() {
    let e = Preset::parse(&preset("mu_prep = 0.3"), Path::new("c.toml"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("c.toml:") && e.contains("preparation.mu_prep") && e.contains("below"),
        "{e}"
    );
}
