//! Contract: automatic clump fitting on analytic shapes. A circle is one
//! disk covering 100 %; an ellipse and a square are covered more as the
//! disk budget grows; every disk stays inside the outline within the
//! tolerance; the fit beats the plain greedy largest-inscribed-circle fill.

use grainlab::geometry::Outline;
use grainlab::shapes::fit::{fit, FitParams, Method};
use grainlab::Vec2;
use std::f64::consts::TAU;

fn polygon(n: usize, f: impl Fn(f64) -> Vec2) -> Outline {
    Outline::new((0..n).map(|k| f(TAU * k as f64 / n as f64)).collect())
        .unwrap()
        .normalized()
}

#[test]
fn circle_is_one_disk_covering_everything() {
    let circle = polygon(256, |t| Vec2::new(t.cos(), t.sin()));
    let f = fit(&circle, &FitParams::default());
    assert_eq!(f.disks.len(), 1, "a circle needs one disk: {:?}", f.disks);
    assert!(f.coverage > 0.9999, "coverage {}", f.coverage);
    assert!(
        f.disks[0].offset.norm() < 0.02,
        "centred: {:?}",
        f.disks[0].offset
    );
}

fn inside_within_tolerance(o: &Outline, f: &grainlab::shapes::fit::Fit, tol: f64) {
    let d = grainlab::shapes::fit::equivalent_diameter(o);
    let b = o.boundary();
    for k in &f.disks {
        assert!(b.contains(k.offset), "disk centre {:?} outside", k.offset);
        let protrusion = k.radius - b.distance(k.offset);
        assert!(
            protrusion <= tol * d + 1e-12,
            "disk leaves the outline by {:.4} D",
            protrusion / d
        );
    }
}

#[test]
fn ellipse_and_square_coverage_rise_with_the_budget() {
    let ellipse = polygon(256, |t| Vec2::new(2.0 * t.cos(), t.sin()));
    let square = Outline::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ])
    .unwrap()
    .normalized();
    for (name, shape) in [("ellipse 2:1", &ellipse), ("square", &square)] {
        let mut last = 0.0;
        let mut line = String::new();
        for budget in [1, 2, 4, 8, 12, 24, 48] {
            let p = FitParams {
                budget,
                ..FitParams::default()
            };
            let f = fit(shape, &p);
            inside_within_tolerance(shape, &f, p.tolerance);
            assert!(f.disks.len() <= budget);
            assert!(
                f.coverage >= last - 1e-3,
                "{name}: coverage fell from {last} to {} at budget {budget}",
                f.coverage
            );
            line += &format!(" {budget}:{:.2}%", 100.0 * f.coverage);
            last = f.coverage;
        }
        println!("{name}:{line}");
        assert!(last > 0.99, "{name}: 48 disks cover {last}");
        let one = fit(
            shape,
            &FitParams {
                budget: 1,
                ..FitParams::default()
            },
        )
        .coverage;
        assert!(
            last > one + 0.05,
            "{name}: more disks must cover more ({one} → {last})"
        );
    }
}

#[test]
fn fit_beats_the_greedy_inscribed_baseline() {
    let square = Outline::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(1.0, 1.0),
        Vec2::new(0.0, 1.0),
    ])
    .unwrap()
    .normalized();
    let opt = fit(&square, &FitParams::default());
    let base = fit(
        &square,
        &FitParams {
            method: Method::GreedyInscribed,
            ..FitParams::default()
        },
    );
    println!(
        "square, 12 disks: fit {:.2}%, greedy inscribed {:.2}%",
        100.0 * opt.coverage,
        100.0 * base.coverage
    );
    assert!(opt.coverage > base.coverage);
}
