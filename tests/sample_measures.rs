//! Contract: the sample measures of docs/physics.md §2 beyond the box void ratio.
//! * The interior void ratio of a square lattice of touching disks is
//!   `4/π − 1 = 0.2732`, exactly when the window's edges run between
//!   disks, within the grid's error when they cut disks through their
//!   centres; the box's void ratio of the same lattice is the same. The
//!   window's solid on two areas in one pass is each one's own, bit for
//!   bit.
//! * Rattlers (fewer than two contacts) are removed repeatedly: a grain
//!   held only by a rattler rattles too, and `Z_m` counts the rest.
//! * The sliding fraction is 1 for a contact dragged past its Coulomb
//!   limit and 0 at rest.
//! * The solid fraction in thirds of the box is π/4 in every band of a
//!   square lattice; Z per contact point counts each point of a clump
//!   pair, Z per pair the pair once.
//!
//! (The union area of a two-disk clump against the lens formula is
//! `tests/clump_mass.rs`.)

mod common;

use grainlab::measure::interior::Solid;
use grainlab::measure::{self, interior};
use grainlab::model::Walls;
use grainlab::{GrainSpec, Params, Scene, Simulation, Vec2};

fn quiet() -> Params {
    Params {
        local_damping: 0.0,
        ..Params::default()
    }
}

#[test]
fn interior_void_ratio_of_a_square_lattice() {
    let r = 1e-4;
    let sim = Simulation::new(common::square_lattice(10, r, 0.0, quiet())).unwrap();
    let exact = 4.0 / std::f64::consts::PI - 1.0;
    let box_e = measure::void_ratio(&sim).unwrap();
    assert!((box_e - exact).abs() < 1e-12, "box e {box_e}");
    // Window edges between disks (two cells in from every wall): exact.
    let e = interior::void_ratio(&sim, 4.0 * r).unwrap();
    assert!((e - exact).abs() < 1e-12, "aligned window: e {e}");
    // Window edges through disk centres: half disks, by the grid.
    let e = interior::void_ratio(&sim, 3.0 * r).unwrap();
    println!("window through centres: e = {e:.5} (exact {exact:.5})");
    assert!((e - exact).abs() < 1e-3, "cut window: e {e}");
    // An inset that leaves no window has no void ratio.
    assert!(interior::void_ratio(&sim, 11.0 * r).is_none());
}

/// The interior window's solid on several areas at once (what each history
/// row's two interior void ratios share) is, area by area, the bits of a
/// pass over that area alone: with the window through disk centres and
/// corners, and areas that differ grain by grain.
#[test]
fn one_pass_over_the_window_gives_each_area_its_own_bits() {
    let r = 1e-4;
    let sim = Simulation::new(common::square_lattice(10, r, 0.0, quiet())).unwrap();
    let win = interior::window(&sim, 3.0 * r).unwrap();
    let solid = sim.grains().area.clone();
    let other: Vec<f64> = solid
        .iter()
        .enumerate()
        .map(|(g, a)| a * (1.0 + 0.37 * (g % 7) as f64))
        .collect();
    let both = interior::solids_in(&sim, &win, [&solid, &other]);
    let alone = [&solid, &other].map(|a| interior::solids_in(&sim, &win, [a])[0]);
    assert_eq!(
        both.map(f64::to_bits),
        alone.map(f64::to_bits),
        "{both:?} against {alone:?}"
    );
    assert_ne!(
        both[0], both[1],
        "the areas must differ for the test to tell them apart"
    );
    let [e, e_outline] = interior::void_ratios(&sim, 3.0 * r);
    assert_eq!(e, interior::void_ratio(&sim, 3.0 * r));
    assert_eq!(e_outline, interior::void_ratio_outline(&sim, 3.0 * r));
    assert_eq!(
        interior::void_ratios(&sim, 11.0 * r),
        [None, None],
        "no window"
    );
}

#[test]
fn rattlers_are_removed_repeatedly() {
    let r = 1e-4;
    let pitch = 1.98e-4;
    // A chain of five disks between the side walls, each pressing on the
    // next and the outer ones on the walls: every grain has two contacts.
    let mut grains: Vec<GrainSpec> = (0..5)
        .map(|k| GrainSpec::disk(Vec2::new(0.99e-4 + k as f64 * pitch, 5e-4), r))
        .collect();
    let side = 2.0 * 0.99e-4 + 4.0 * pitch;
    // F sits on the middle disk only; G sits on F only.
    grains.push(GrainSpec::disk(Vec2::new(grains[2].pos.x, 5e-4 + pitch), r));
    grains.push(GrainSpec::disk(
        Vec2::new(grains[2].pos.x, 5e-4 + 2.0 * pitch),
        r,
    ));
    let scene = Scene {
        params: quiet(),
        grains,
        boundary: Some(Walls::new([0.0, side, 0.0, 2e-3]).unwrap().into()),
    };
    let mut sim = Simulation::new(scene).unwrap();
    sim.run(1).unwrap();
    let c = measure::coordination(&sim);
    assert_eq!(
        c.grain_contacts, 6,
        "four chain links, F on the chain, G on F"
    );
    let f = measure::fabric(&sim);
    assert_eq!(f.rattlers, 2, "G rattles, and then F: {f:?}");
    assert!((f.z_mechanical - 2.0 * 4.0 / 5.0).abs() < 1e-12, "{f:?}");
    assert!((c.z - 2.0 * 6.0 / 7.0).abs() < 1e-12);
}

#[test]
fn sliding_fraction_counts_contacts_at_the_coulomb_limit() {
    let r = 1e-4;
    let params = Params { mu: 0.1, ..quiet() };
    let pair = |vel: Vec2| {
        let mut a = GrainSpec::disk(Vec2::new(0.0, 0.0), r);
        let mut b = GrainSpec::disk(Vec2::new(1.99e-4, 0.0), r);
        // Kinematic grains keep their speeds: b is dragged along a.
        a.kinematic = true;
        b.kinematic = true;
        b.vel = vel;
        Scene {
            params,
            grains: vec![a, b],
            boundary: None,
        }
    };
    let mut sim = Simulation::new(pair(Vec2::zeros())).unwrap();
    sim.run(10).unwrap();
    assert_eq!(measure::fabric(&sim).sliding_fraction, 0.0, "at rest");
    // Dragged tangentially: k_s·u_t passes μ·k_n·δ = 0.1·1e8·1e-6 after
    // u_t = 2e-7 m, a few hundred steps at 1e-3 m/s.
    let mut sim = Simulation::new(pair(Vec2::new(0.0, 1e-3))).unwrap();
    sim.run(5000).unwrap();
    let f = measure::fabric(&sim);
    assert_eq!(f.sliding_fraction, 1.0, "dragged past the limit: {f:?}");
}

/// The solid fraction in thirds of the box: a square lattice of touching
/// disks, six rows and columns, fills every band at π/4 (each band holds
/// two whole rows or columns); a lattice with its top rows removed is
/// empty at the top and full below.
#[test]
fn solid_fraction_bands_of_a_square_lattice() {
    let r = 1e-4;
    let quarter_pi = std::f64::consts::PI / 4.0;
    let sim = Simulation::new(common::square_lattice(6, r, 0.0, quiet())).unwrap();
    let b = interior::bands(&sim, Solid::Union).unwrap();
    for (name, f) in [
        ("bottom", b.bottom),
        ("middle", b.middle),
        ("top", b.top),
        ("left", b.left),
        ("centre", b.centre),
        ("right", b.right),
    ] {
        // Disks tangent to a band edge meet the segment formula at h ≈ r,
        // where it cancels to about 1e-11.
        assert!((f - quarter_pi).abs() < 1e-9, "{name}: {f}");
    }
    let mut scene = common::square_lattice(6, r, 0.0, quiet());
    scene.grains.retain(|g| g.pos.y < 8.0 * r);
    let sim = Simulation::new(scene).unwrap();
    let b = interior::bands(&sim, Solid::Union).unwrap();
    assert_eq!(b.top, 0.0);
    assert!((b.bottom - quarter_pi).abs() < 1e-9 && (b.middle - quarter_pi).abs() < 1e-9);
    assert!((b.left - 2.0 / 3.0 * quarter_pi).abs() < 1e-9, "{}", b.left);
    // On the outlines: grains whose outlines are 1.2 times their disks
    // fill every band 1.2 times as much; a disk's outline is itself.
    let mut scene = common::square_lattice(6, r, 0.0, quiet());
    let disk = interior::bands(&Simulation::new(scene.clone()).unwrap(), Solid::Outline).unwrap();
    assert_eq!(
        disk,
        interior::bands(&Simulation::new(scene.clone()).unwrap(), Solid::Union).unwrap()
    );
    for g in &mut scene.grains {
        g.outline_area = Some(1.2 * std::f64::consts::PI * r * r);
    }
    let b = interior::bands(&Simulation::new(scene).unwrap(), Solid::Outline).unwrap();
    assert!(
        (b.middle - 1.2 * quarter_pi).abs() < 1e-9 && (b.right - 1.2 * quarter_pi).abs() < 1e-9,
        "{b:?}"
    );
}

/// Z per grain pair and per contact point: two two-disk clumps side by
/// side touch at two points, one pair: `z` = 1 and `z_points` = 2; for
/// disks the two agree.
#[test]
fn coordination_per_pair_and_per_point() {
    let r = 1e-4;
    let clump = vec![
        grainlab::model::DiskShape {
            offset: Vec2::new(0.0, -r),
            radius: r,
        },
        grainlab::model::DiskShape {
            offset: Vec2::new(0.0, r),
            radius: r,
        },
    ];
    let gap = 2.0 * r - 1e-7;
    let mut sim = Simulation::new(Scene {
        params: quiet(),
        grains: vec![
            GrainSpec::clump(clump.clone(), Vec2::new(0.0, 0.0)),
            GrainSpec::clump(clump, Vec2::new(gap, 0.0)),
        ],
        boundary: None,
    })
    .unwrap();
    sim.step().unwrap();
    let c = measure::coordination(&sim);
    assert_eq!((c.grain_contacts, c.contact_points), (1, 2));
    assert_eq!((c.z, c.z_points), (1.0, 2.0));
    let mut sim = Simulation::new(common::square_lattice(4, r, 1e-7, quiet())).unwrap();
    sim.step().unwrap();
    let c = measure::coordination(&sim);
    assert!(c.z > 2.0, "the lattice touches: {}", c.z);
    assert_eq!(c.z, c.z_points, "disks: one point per pair");
}

/// Void ratio on both solids. Grains whose solid is their outline
/// (area-matched clumps, disks) give `e_outline = e`, bit for bit; a square
/// lattice of touching disks each standing for an outline 1.2 times its
/// area gives a known answer: box `(2r·n)²`, outlines
/// `1.2·π·r²` each, so `e_outline = 4/(1.2·π) − 1` over the box and in a
/// window whose edges run between the disks.
#[test]
fn void_ratio_on_the_outline_areas() {
    let r = 1e-4;
    let sim = Simulation::new(common::square_lattice(10, r, 0.0, quiet())).unwrap();
    assert_eq!(
        measure::void_ratio_outline(&sim).unwrap().to_bits(),
        measure::void_ratio(&sim).unwrap().to_bits()
    );
    assert_eq!(
        interior::void_ratio_outline(&sim, 2.0 * r)
            .unwrap()
            .to_bits(),
        interior::void_ratio(&sim, 2.0 * r).unwrap().to_bits()
    );
    let mut scene = common::square_lattice(10, r, 0.0, quiet());
    for g in scene.grains.iter_mut() {
        g.outline_area = Some(1.2 * std::f64::consts::PI * r * r);
    }
    let sim = Simulation::new(scene).unwrap();
    let want = 4.0 / (1.2 * std::f64::consts::PI) - 1.0;
    let e_outline = measure::void_ratio_outline(&sim).unwrap();
    assert!(
        (e_outline - want).abs() < 1e-12,
        "{e_outline} against {want}"
    );
    let inside = interior::void_ratio_outline(&sim, 2.0 * r).unwrap();
    // Tangent window edges: the segment formula's round-off, as above.
    assert!((inside - want).abs() < 1e-9, "{inside} against {want}");
    // The solid is still the disks: e itself is the lattice's 4/π − 1.
    let e = measure::void_ratio(&sim).unwrap();
    assert!(
        (e - (4.0 / std::f64::consts::PI - 1.0)).abs() < 1e-12,
        "{e}"
    );
    assert!(e_outline < e);
    // A checkpoint keeps the outline areas.
    let back = Simulation::restore(sim.checkpoint()).unwrap();
    assert_eq!(measure::void_ratio_outline(&back), Some(e_outline));
}
