//! Contract: undrained monotonic shear (`kind = "undrained"`) keeps the
//! area constant, shears in the asked direction (compression `q > 0`,
//! extension `q < 0`) until `|γ|` reaches its target, and records the peak
//! `|q|` and the phase transformation (the smallest `p'`) it passed.
//! It refuses an unconsolidated sample.

mod common;

use grainlab::prep::build::Orientation;
use grainlab::protocol::stages::consolidate::Consolidate;
use grainlab::protocol::stages::undrained::{Direction, Undrained};
use grainlab::protocol::{Run, StageSpec};
use grainlab::Params;

fn lattice_run(direction: Direction, consolidate: bool) -> Run {
    let params = Params {
        mu: 0.0,
        ..Params::default()
    };
    let scene = common::square_lattice(6, 1e-4, 1e-7, params);
    let mut stages = Vec::new();
    if consolidate {
        stages.push(StageSpec::Consolidate(Consolidate::default()));
    }
    stages.push(StageSpec::Undrained(Undrained {
        direction,
        strain: 0.004,
        ..Undrained::default()
    }));
    Run::new(scene, stages, None, Orientation::Random, 1, 100, false).unwrap()
}

#[test]
fn undrained_shear_keeps_the_area_and_records_its_path() {
    for direction in [Direction::Compression, Direction::Extension] {
        let mut run = lattice_run(direction, true);
        run.run_to_end().unwrap();
        let area0 = {
            let rows: Vec<_> = run
                .history()
                .iter()
                .filter(|r| r.stage == "undrained")
                .collect();
            assert!(rows.len() > 2, "rows recorded while shearing");
            for r in &rows {
                assert!(r.eps_v.abs() < 1e-6, "area kept: eps_v {}", r.eps_v);
            }
            rows[0].eps_v
        };
        let u = *run.undrained().expect("a result");
        println!("{direction:?}: {u:?} (eps_v at start {area0:e})");
        assert!(u.end.gamma.abs() >= 0.004 && u.end.gamma.abs() < 0.0041);
        let sign = if direction == Direction::Compression {
            1.0
        } else {
            -1.0
        };
        assert!(sign * u.end.gamma > 0.0, "sheared the asked way");
        assert!(sign * u.peak.q > 0.0, "q has the sign of the direction");
        assert!(u.peak.q.abs() >= u.end.q.abs());
        assert!(u.phase_transformation.p <= u.p0);
        assert_eq!(u.p0, 40e3);
    }
}

#[test]
fn undrained_shear_needs_a_consolidated_sample() {
    let mut run = lattice_run(Direction::Compression, false);
    let e = run.run_to_end().unwrap_err().to_string();
    assert!(e.contains("undrained") && e.contains("consolidated"), "{e}");
}
