//! `grainlab bench`: the engine on a packing file in the reference scene.

use super::Fail;
use grainlab::bench;
use std::path::Path;

/// `grainlab bench`.
pub fn bench(
    packing: &Path,
    steps: u64,
    warmup: u64,
    threads: usize,
    json: bool,
    periodic: bool,
) -> Result<(), Fail> {
    let boundary = if periodic {
        grainlab::protocol::recipe::Boundary::Periodic
    } else {
        grainlab::protocol::recipe::Boundary::Walls
    };
    let r = bench::run(packing, steps, warmup, threads, boundary).map_err(|e| match e {
        bench::BenchError::Input(e) => Fail::Input(e.to_string()),
        bench::BenchError::Sim(e) => Fail::Run(e.to_string()),
    })?;
    if json {
        println!("{}", serde_json::to_string(&r).expect("report serialises"));
    } else {
        println!(
            "{} disks in {} grains{}; threads: {}, parallel blocks: {}; {} steps in {:.3} s\n\
             {:.1} ns per particle-step, {:.1} ns per grain-step\n\
             {} contacts, {:.3e} contacts per second, {} neighbour rebuilds, {:.0} heap bytes per disk",
            r.disks,
            r.grains,
            if periodic { " in a periodic cell" } else { "" },
            r.threads,
            r.parallel_blocks,
            r.steps,
            r.wall_s,
            r.ns_per_particle_step,
            r.ns_per_grain_step,
            r.contacts,
            r.contacts_per_s,
            r.rebuilds,
            r.heap_bytes_per_disk
        );
    }
    Ok(())
}
