//! Contract: the automatic time step keeps a clump's dashpot-dominated
//! modes stable. `tests/fixtures/spinning_clump.json` is a state found in
//! the packing screen (issue 31): an Ottawa Angular clump of 12 disks,
//! caged by its neighbours at 40 kPa, spinning at 640 rad/s while the
//! sample around it was at rest, with β = 0.7 (limited) and local damping
//! 0.7. Its five contacts sit far out from its centre: the rotational
//! damping ratio on its own dashpots is 1.1, and local damping adds 0.7 of
//! that, so at the step the old rule gave (every mode scaled by
//! β = 0.7 alone) the leapfrog fed the spin as fast as friction took it,
//! and consolidation stalled for 19 M steps. The step chosen now (each
//! mode's ζ measured on the grain's dashpots, times 1 + α) lets it stop.
//! The neighbours are held fixed here, which takes away the feedback of
//! the sample around it: at the old step the spin still keeps a tenth of
//! its energy after 200,000 steps, at the new one it is gone (below 1e-6
//! of it; 1e-38 here).

use grainlab::model::DiskShape;
use grainlab::params::{NormalDamping, Params};
use grainlab::{GrainSpec, Scene, Simulation, Vec2};

fn scene() -> (Scene, f64) {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/spinning_clump.json"),
    )
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let f = |x: &serde_json::Value| x.as_f64().unwrap();
    let vec = |x: &serde_json::Value| Vec2::new(f(&x[0]), f(&x[1]));
    let grains = v["grains"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| {
            let disks = g["disks"]
                .as_array()
                .unwrap()
                .iter()
                .map(|d| DiskShape {
                    offset: Vec2::new(f(&d[0]), f(&d[1])),
                    radius: f(&d[2]),
                })
                .collect();
            let spec = GrainSpec::clump(disks, vec(&g["pos"]))
                .rotated(f(&g["theta"]))
                .with_velocity(vec(&g["vel"]))
                .with_spin(f(&g["omega"]));
            if g["free"].as_bool().unwrap() {
                spec
            } else {
                spec.kinematic()
            }
        })
        .collect();
    let params = Params {
        damping: NormalDamping::Beta(0.7),
        damping_limit: true,
        local_damping: 0.7,
        gravity: Vec2::zeros(),
        ..Params::default()
    };
    let scene = Scene {
        params,
        grains,
        boundary: None,
    };
    (scene, f(&v["old_dt"]))
}

/// The free grain's kinetic energy (translation and spin).
fn energy(sim: &Simulation) -> f64 {
    let g = sim.grains();
    (0..g.len())
        .filter(|&k| !g.kinematic[k])
        .map(|k| {
            let s = &g.state[k];
            0.5 * g.mass[k] * s.vel.norm_squared() + 0.5 * g.inertia[k] * s.omega * s.omega
        })
        .sum()
}

#[test]
fn a_caged_clump_stops_spinning_at_the_automatic_step() {
    let (scene, old_dt) = scene();
    let mut sim = Simulation::new(scene).unwrap();
    let e0 = energy(&sim);
    assert!(e0 > 1e-7, "the fixture spins: {e0:e} J");
    sim.run(200_000).unwrap();
    let dt = sim.dt();
    let e1 = energy(&sim);
    println!(
        "automatic dt {dt:.3e} s (the old rule's {old_dt:.3e}); energy {e0:.3e} -> {e1:.3e} J"
    );
    assert!(
        dt < 0.6 * old_dt,
        "the step is shortened for the clump's damped rotation: {dt:e} against {old_dt:e}"
    );
    assert!(
        e1 < 1e-6 * e0,
        "the spin dies out at the automatic step: {e0:e} -> {e1:e} J"
    );
}

#[test]
fn at_the_old_step_the_spin_is_fed() {
    let (mut scene, old_dt) = scene();
    scene.params.dt = grainlab::params::TimeStep::Fixed(old_dt);
    let mut sim = Simulation::new(scene).unwrap();
    let e0 = energy(&sim);
    sim.run(200_000).unwrap();
    let e1 = energy(&sim);
    println!("fixed dt {old_dt:.3e} s; energy {e0:.3e} -> {e1:.3e} J");
    assert!(
        e1 > 1e-2 * e0,
        "at the old rule's step the clump keeps spinning: {e0:e} -> {e1:e} J"
    );
}
