//! Contract: the same scene gives the same numbers, bit for bit — run twice,
//! and on 1, 2 or 3 threads — through neighbour rebuilds, contacts made and
//! broken, clumps, friction, damping and a servo wall.

mod common;

use grainlab::Simulation;

fn run(threads: usize) -> Vec<u64> {
    // Enough grains for one parallel block per thread (2,048 grains each).
    let mut sim = Simulation::new(common::settling_scene(6200, 9, threads)).unwrap();
    assert_eq!(
        sim.contacts().blocks(),
        threads,
        "the test must split the scene into one block per thread"
    );
    sim.run(3000).unwrap();
    assert!(
        sim.rebuilds() > 3,
        "the test must cross neighbour rebuilds ({})",
        sim.rebuilds()
    );
    assert!(
        sim.contacts().active_pairs() > 500,
        "the test must have contacts"
    );
    common::state_bits(&sim)
}

#[test]
fn same_input_same_bits() {
    assert_eq!(run(1), run(1));
}

#[test]
fn thread_count_does_not_change_bits() {
    let one = run(1);
    assert_eq!(one, run(2), "2 threads differ from 1");
    assert_eq!(one, run(3), "3 threads differ from 1");
}

fn run_periodic(threads: usize) -> Vec<u64> {
    let mut sim = Simulation::new(common::periodic_scene(6200, 9, threads)).unwrap();
    assert_eq!(sim.contacts().blocks(), threads);
    sim.run(3000).unwrap();
    assert!(sim.rebuilds() > 3, "rebuilds: {}", sim.rebuilds());
    assert!(
        sim.contacts().active_pairs() > 500,
        "the test must have contacts"
    );
    assert!(
        sim.contacts().images.iter().any(|n| *n != [0, 0]),
        "the test must have contacts across the cell's sides"
    );
    common::state_bits(&sim)
}

#[test]
fn periodic_cell_same_bits_on_any_thread_count() {
    let one = run_periodic(1);
    assert_eq!(one, run_periodic(1), "two runs differ");
    assert_eq!(one, run_periodic(2), "2 threads differ from 1");
    assert_eq!(one, run_periodic(3), "3 threads differ from 1");
}
