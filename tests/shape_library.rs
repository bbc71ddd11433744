//! Contract: the shape library files.
//! * Six materials, ≥ 30 distinct grains each, every outline a simple
//!   polygon of unit area, each grain with descriptors, coverage, gap, mass
//!   properties (both models) and provenance.
//! * The files are exactly what `grainlab shapes regenerate` writes.
//! * Materials rank as the paper says by mean AF, Ottawa Angular has the
//!   highest mean SF; at the default budget of 12 disks every grain covers
//!   ≥ 88 %, means ≥ 94 % (rounded), ≥ 90 % (angular), ≥ 99 % (glass beads).
//! * The union of every grain's disks has its outline's area (1.000 ±
//!   0.002, by construction) and every glass bead is one disk.
//! * The loader names the grain whose area is off.

use grainlab::shapes::fit::FitParams;
use grainlab::shapes::library::{build_material, load, MaterialFile, MATERIALS};
use std::path::Path;

fn lib() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/shape_library"))
}

fn mean(f: &MaterialFile, g: impl Fn(&grainlab::shapes::library::GrainRecord) -> f64) -> f64 {
    f.grains.iter().map(g).sum::<f64>() / f.grains.len() as f64
}

#[test]
fn files_load_with_everything_each_grain_needs() {
    for m in MATERIALS.iter() {
        let f = load(lib(), m.key).unwrap();
        assert_eq!(f.material, m.name);
        assert!(f.grains.len() >= 30, "{}: {} grains", m.key, f.grains.len());
        for (k, g) in f.grains.iter().enumerate() {
            let o = g.outline().unwrap();
            assert!((o.area() - 1.0).abs() < 1e-3);
            assert!(o.centroid().norm() < 1e-9, "about the centroid");
            assert!(!g.disks.is_empty() && g.disks.len() <= 12);
            assert!(
                g.provenance.starts_with("generated: seed"),
                "{}",
                g.provenance
            );
            let union = grainlab::model::clump::union_moments(&g.disk_shapes()).area;
            assert!(
                (union / o.area() - 1.0).abs() < 2e-3,
                "{} grain {}: union/outline {}",
                m.key,
                g.id,
                union / o.area()
            );
            assert!((g.mass.union_area - union).abs() < 1e-12, "recorded union");
            if m.key == "glass_beads" {
                assert_eq!(g.disks.len(), 1, "glass bead {} is one disk", g.id);
            }
            assert!(g.mass.inertia_exact > 0.0 && g.mass.inertia_paper > 0.0);
            // Distinct grains.
            for h in &f.grains[..k] {
                assert_ne!(
                    h.outline, g.outline,
                    "{}: grains {} and {} are equal",
                    m.key, h.id, g.id
                );
            }
        }
    }
}

#[test]
fn files_are_what_regenerate_writes() {
    for m in MATERIALS.iter() {
        let on_disk = std::fs::read_to_string(lib().join(format!("{}.toml", m.key))).unwrap();
        let fresh = build_material(m, &FitParams::default()).to_toml();
        assert!(
            on_disk == fresh,
            "{}.toml differs from `grainlab shapes regenerate`",
            m.key
        );
    }
}

#[test]
fn materials_rank_as_the_paper_says_and_cover_enough() {
    let f: Vec<MaterialFile> = MATERIALS
        .iter()
        .map(|m| load(lib(), m.key).unwrap())
        .collect();
    let af: Vec<f64> = f.iter().map(|x| mean(x, |g| g.descriptors.af)).collect();
    let sf: Vec<f64> = f.iter().map(|x| mean(x, |g| g.descriptors.sf)).collect();
    println!("mean AF {af:.1?}\nmean SF {sf:.1?}");
    // Glass < Ottawa Rounded ≤ Michigan < Syncrude ≤ Daytona < Ottawa Angular.
    assert!(
        af[0] < af[1] && af[1] <= af[2] && af[2] < af[3] && af[3] <= af[4] && af[4] < af[5],
        "AF ranking {af:?}"
    );
    assert!(
        sf[5] == sf.iter().cloned().fold(f64::MIN, f64::max),
        "Ottawa Angular has the highest SF: {sf:?}"
    );
    for (m, x) in MATERIALS.iter().zip(&f) {
        let cov = mean(x, |g| g.coverage);
        let worst = x.grains.iter().map(|g| g.coverage).fold(1.0, f64::min);
        println!(
            "{}: mean coverage {:.2} %, worst {:.2} %",
            m.key,
            100.0 * cov,
            100.0 * worst
        );
        assert!(worst >= 0.88);
        let floor = match m.key {
            "glass_beads" => 0.99,
            "ottawa_rounded" | "michigan_dune" => 0.94,
            _ => 0.90,
        };
        assert!(cov >= floor, "{}: mean coverage {cov}", m.key);
    }
}

#[test]
fn loader_names_the_grain_with_a_wrong_area() {
    let text = std::fs::read_to_string(lib().join("ottawa_rounded.toml")).unwrap();
    let mut f: MaterialFile = toml::from_str(&text).unwrap();
    for p in f.grains[3].outline.iter_mut() {
        p[0] *= 1.01;
    }
    let dir = std::env::temp_dir().join(format!("grainlab-lib-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    f.write(&dir.join("ottawa_rounded.toml")).unwrap();
    let e = load(&dir, "ottawa_rounded").unwrap_err().to_string();
    assert!(
        e.contains("grain 3") && e.contains("area") && e.contains("ottawa_rounded.toml"),
        "{e}"
    );
    let e = load(&dir, "no_such_sand").unwrap_err().to_string();
    assert!(
        e.contains("no_such_sand") && e.contains("ottawa_angular"),
        "{e}"
    );
}

/// A file with no grains, a disk of radius 1e308 or a disk far outside its
/// outline is refused on load, naming the file and the grain (once, a file
/// with no grains panicked when a sample drew from it).
#[test]
fn loader_refuses_no_grains_and_disks_far_off() {
    let text = std::fs::read_to_string(lib().join("ottawa_rounded.toml")).unwrap();
    let dir = std::env::temp_dir().join(format!("grainlab-lib-far-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ottawa_rounded.toml");
    type Edit = fn(&mut MaterialFile);
    let edits: [(&str, Edit); 3] = [
        ("no grains", |f| f.grains.clear()),
        ("disk 0", |f| f.grains[2].disks[0][2] = 1e308),
        ("disk 0", |f| f.grains[2].disks[0][0] = 50.0),
    ];
    for (want, edit) in edits {
        let mut f: MaterialFile = toml::from_str(&text).unwrap();
        edit(&mut f);
        f.write(&path).unwrap();
        let e = load(&dir, "ottawa_rounded").unwrap_err().to_string();
        assert!(
            e.contains(want) && e.contains("ottawa_rounded.toml"),
            "{want}: {e}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
