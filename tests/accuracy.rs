//! Contract: the pieces of `grainlab accuracy`.
//! * The collision error against the analytic duration and restitution
//!   falls with the time-step factor, and is small at 0.05.
//! * The outline traced around a disk union has the union's area, and a
//!   single disk's is round (SF ≈ 0).
//! * More disks per clump cover an angular outline better.
//! * The report writes one markdown table row and CSV line per setting,
//!   with unstable settings named, not printed as numbers.

use grainlab::accuracy::clumps::{shape_errors, union_outline};
use grainlab::accuracy::report;
use grainlab::accuracy::timestep::collision;
use grainlab::accuracy::{Row, Study};
use grainlab::model::clump::union_moments;
use grainlab::model::DiskShape;
use grainlab::params::DtMode;
use grainlab::shapes::descriptors::shape_factor;
use grainlab::shapes::fit::FitParams;
use grainlab::shapes::library::{build_material, builtin};
use grainlab::Vec2;

#[test]
fn collision_error_falls_with_the_factor() {
    let errs: Vec<(f64, f64)> = [0.05, 0.3, 1.0]
        .iter()
        .map(|&f| collision(f, DtMode::Clump).unwrap())
        .collect();
    println!("{errs:?}");
    assert!(errs[0].0 < 5e-3 && errs[0].1 < 5e-3, "{:?}", errs[0]);
    assert!(errs[0].0 < errs[1].0 && errs[1].0 < errs[2].0);
    assert!(errs[0].1 < errs[2].1);
}

#[test]
fn union_outline_has_the_union_area() {
    let disks = vec![
        DiskShape {
            offset: Vec2::new(-0.3, 0.0),
            radius: 0.5,
        },
        DiskShape {
            offset: Vec2::new(0.4, 0.1),
            radius: 0.4,
        },
    ];
    let o = union_outline(&disks, 2000).unwrap();
    let want = union_moments(&disks).area;
    assert!(
        (o.area() / want - 1.0).abs() < 1e-4,
        "{} vs {want}",
        o.area()
    );
    let one = union_outline(&disks[..1], 720).unwrap();
    assert!(
        shape_factor(&one) < 0.5,
        "a disk is round: SF {}",
        shape_factor(&one)
    );
}

#[test]
fn more_disks_cover_an_angular_grain_better() {
    let m = builtin("ottawa_angular").unwrap();
    let errors = |budget| {
        shape_errors(&build_material(
            m,
            &FitParams {
                budget,
                ..FitParams::default()
            },
        ))
    };
    let (three, twelve) = (errors(3), errors(12));
    println!("3 disks {three:?}, 12 disks {twelve:?}");
    assert!(twelve.0 < three.0 / 4.0, "uncovered area");
    assert!(twelve.1 < three.1 / 2.0, "largest gap");
    assert!(twelve.2 < three.2, "SF of the union");
    // Area-matched: what the union leaves uncovered it adds outside, so
    // coverage is a little below the unscaled fit's 99.4 %.
    assert!(twelve.0 < 0.015, "the library's default covers 98.5 %");
}

#[test]
fn report_has_a_row_per_setting_and_names_unstable_ones() {
    let s = Study {
        key: "demo",
        title: "Demo".into(),
        setting: "factor".into(),
        quantities: vec!["a".into(), "b".into()],
        plotted: vec![0],
        rows: vec![
            Row {
                setting: "0.1".into(),
                wall_s: 2.0,
                values: vec![1e-3, 0.5],
            },
            Row {
                setting: "2.0".into(),
                wall_s: 0.1,
                values: vec![f64::INFINITY, f64::NAN],
            },
        ],
        notes: vec!["a note".into()],
    };
    let md = report::markdown(&s);
    let table: Vec<&str> = md.lines().filter(|l| l.starts_with('|')).collect();
    assert_eq!(table.len(), 4, "{md}");
    assert!(table.iter().all(|l| l.matches('|').count() == 5), "{md}");
    assert!(
        table[3].contains("unstable") && table[3].contains("—"),
        "{md}"
    );
    assert!(md.contains("- a note"));
    let csv = report::csv(&s);
    assert_eq!(csv.lines().count(), 3);
    assert_eq!(csv.lines().next().unwrap(), "setting,wall_s,a,b");
    let fig = report::figure(&s).unwrap();
    assert!(fig.svg.starts_with("<svg") && fig.svg.contains("wall time (s)"));
    assert!(!fig.svg.contains("log10"), "log axes, not log10 values");
    let dir = tempfile::tempdir().unwrap();
    report::write(dir.path(), &[s], "header").unwrap();
    for f in ["accuracy.md", "demo.csv", "demo.svg", "demo.png"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
}
