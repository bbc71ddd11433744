//! Contract: clump mass properties (docs/physics.md §1).
//! * `exact`: the union area of two overlapping disks equals the analytic
//!   lens formula (within 1e-4 — we reach round-off); centroid and polar
//!   inertia match an independent fine integration, for two collinear disks
//!   (1D strip integration) and three non-collinear ones (2D grid).
//! * `paper` (Eq. 1): every disk gets `rho·A_p/ΣA_d`; mass is preserved,
//!   centroid and inertia are the disk sums — and differ from the union's.

use grainlab::model::clump::{mass_properties, union_moments, DiskShape};
use grainlab::params::MassModel;
use grainlab::Vec2;
use std::f64::consts::PI;

fn disk(x: f64, y: f64, r: f64) -> DiskShape {
    DiskShape {
        offset: Vec2::new(x, y),
        radius: r,
    }
}

fn lens_area(r1: f64, r2: f64, d: f64) -> f64 {
    r1 * r1 * ((d * d + r1 * r1 - r2 * r2) / (2.0 * d * r1)).acos()
        + r2 * r2 * ((d * d + r2 * r2 - r1 * r1) / (2.0 * d * r2)).acos()
        - 0.5 * ((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)).sqrt()
}

#[test]
fn two_disk_union_area_matches_the_lens_formula() {
    for (r1, r2, d) in [
        (1.0, 0.7, 1.2),
        (1.0, 1.0, 0.3),
        (0.5, 0.2, 0.6),
        (1.0, 0.9, 1.85),
    ] {
        let m = union_moments(&[disk(0.0, 0.0, r1), disk(d, 0.0, r2)]);
        let want = PI * (r1 * r1 + r2 * r2) - lens_area(r1, r2, d);
        let err = (m.area - want).abs() / want;
        println!(
            "r1 {r1} r2 {r2} d {d}: area {:.15} lens formula {want:.15} rel err {err:.1e}",
            m.area
        );
        assert!(err < 1e-12, "relative error {err}");
    }
}

/// Strip integration along x of the union of disks centred on the x axis:
/// the cross-section at x is [−h, h] with h the largest half-chord.
fn strip_moments(disks: &[DiskShape]) -> (f64, f64, f64) {
    let lo = disks
        .iter()
        .map(|d| d.offset.x - d.radius)
        .fold(f64::INFINITY, f64::min);
    let hi = disks
        .iter()
        .map(|d| d.offset.x + d.radius)
        .fold(f64::NEG_INFINITY, f64::max);
    let n = 2_000_000;
    let h = (hi - lo) / n as f64;
    let (mut a, mut mx, mut j) = (0.0, 0.0, 0.0);
    for k in 0..n {
        let x = lo + (k as f64 + 0.5) * h;
        let half = disks
            .iter()
            .map(|d| {
                (d.radius * d.radius - (x - d.offset.x).powi(2))
                    .max(0.0)
                    .sqrt()
            })
            .fold(0.0, f64::max);
        a += 2.0 * half * h;
        mx += 2.0 * half * x * h;
        j += (2.0 * half * x * x + 2.0 * half.powi(3) / 3.0) * h;
    }
    (a, mx / a, j - a * (mx / a).powi(2))
}

#[test]
fn collinear_clump_centroid_and_inertia_match_strip_integration() {
    let disks = [
        disk(0.0, 0.0, 1.0),
        disk(1.2, 0.0, 0.7),
        disk(-0.9, 0.0, 0.5),
    ];
    let (rho, t) = (2650.0, 1.0);
    let mp = mass_properties(&disks, MassModel::Exact, rho, t, None);
    let (a, cx, j) = strip_moments(&disks);
    let errs = [
        (mp.mass / (rho * t) - a).abs() / a,
        (mp.centroid.x - cx).abs() / 1.0,
        mp.centroid.y.abs(),
        (mp.inertia / (rho * t) - j).abs() / j,
    ];
    println!("area {a:.10} centroid {cx:.10} J {j:.10}; errors {errs:?}");
    for e in errs {
        assert!(e < 1e-6, "error {e:.3e} against strip integration");
    }
}

#[test]
fn non_collinear_clump_matches_grid_integration() {
    let disks = [
        disk(0.0, 0.0, 1.0),
        disk(1.1, 0.5, 0.6),
        disk(-0.3, 1.0, 0.7),
    ];
    let mp = mass_properties(&disks, MassModel::Exact, 1.0, 1.0, None);
    // Midpoint rule on a fine grid of the bounding box.
    let n = 4000;
    let (x0, x1, y0, y1) = (-1.0, 1.7, -1.0, 1.7);
    let (hx, hy) = ((x1 - x0) / n as f64, (y1 - y0) / n as f64);
    let (mut a, mut mx, mut my, mut j) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        let x = x0 + (i as f64 + 0.5) * hx;
        for k in 0..n {
            let y = y0 + (k as f64 + 0.5) * hy;
            if disks
                .iter()
                .any(|d| (x - d.offset.x).powi(2) + (y - d.offset.y).powi(2) < d.radius * d.radius)
            {
                a += 1.0;
                mx += x;
                my += y;
                j += x * x + y * y;
            }
        }
    }
    let da = hx * hy;
    let (a, c, j) = (a * da, Vec2::new(mx, my) * da / (a * da), j * da);
    let jc = j - a * c.norm_squared();
    let errs = [
        (mp.mass - a).abs() / a,
        (mp.centroid - c).norm(),
        (mp.inertia - jc).abs() / jc,
    ];
    println!("grid: area {a:.6} centroid {c:?} J_c {jc:.6}; errors {errs:?}");
    for e in errs {
        assert!(e < 1e-4, "error {e:.3e} against grid integration");
    }
}

#[test]
fn paper_model_scales_disk_density_by_eq1() {
    let disks = [disk(0.0, 0.0, 1.0), disk(1.2, 0.0, 0.7)];
    let (rho, t) = (2650.0, 1.0);
    let union = union_moments(&disks).area;
    let a_p = 1.05 * union; // an outline slightly larger than the disks cover
    let mp = mass_properties(&disks, MassModel::Paper, rho, t, Some(a_p));
    let sum_ad = PI * (1.0 + 0.49);
    let rho_d = rho * a_p / sum_ad;
    let (m1, m2) = (rho_d * PI, rho_d * PI * 0.49);
    let c = (m2 * 1.2) / (m1 + m2);
    let inertia = m1 * (0.5 + c * c) + m2 * (0.5 * 0.49 + (1.2 - c).powi(2));
    assert!(
        (mp.mass - rho * t * a_p).abs() < 1e-12 * mp.mass,
        "Eq. 1 preserves the mass rho·A_p"
    );
    assert!((mp.centroid.x - c).abs() < 1e-14);
    assert!((mp.inertia - inertia).abs() < 1e-12 * inertia);
    let exact = mass_properties(&disks, MassModel::Exact, rho, t, Some(a_p));
    println!(
        "paper: centroid {:.6} I {:.6e}; exact: centroid {:.6} I {:.6e}",
        mp.centroid.x, mp.inertia, exact.centroid.x, exact.inertia
    );
    assert!(
        (mp.centroid.x - exact.centroid.x).abs() > 1e-3,
        "the paper model moves the centroid"
    );
}
