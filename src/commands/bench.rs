//! `grainlab bench`: the engine on a packing file in the reference scene,
//! or that scene against the same grains in a periodic cell.

use super::Fail;
use grainlab::bench::{self, BenchError, BenchReport};
use grainlab::protocol::recipe::Boundary;
use std::path::{Path, PathBuf};

/// Alternating slices of a `--periodic` comparison.
const SLICES: u64 = 20;

/// `grainlab bench`.
pub fn bench(
    packing: &Path,
    steps: u64,
    warmup: u64,
    threads: usize,
    json: bool,
    periodic: Option<PathBuf>,
) -> Result<(), Fail> {
    let fail = |e: BenchError| match e {
        BenchError::Input(e) => Fail::Input(e.to_string()),
        BenchError::Sim(e) => Fail::Run(e.to_string()),
    };
    if let Some(cell_packing) = periodic {
        let c =
            bench::compare(packing, &cell_packing, steps, warmup, threads, SLICES).map_err(fail)?;
        if json {
            say!("{}", serde_json::to_string(&c).expect("report serialises"));
        } else {
            say!("{}\n", text(&c.walls));
            say!("{}\n", text(&c.periodic));
            say!(
                "periodic / walls, ns per grain-step: {:.3} over all steps, median {:.3} \
                 over {} alternating slices",
                c.ratio,
                c.median_slice_ratio,
                c.slices
            );
        }
        return Ok(());
    }
    let r = bench::run(packing, steps, warmup, threads, Boundary::Walls).map_err(fail)?;
    if json {
        say!("{}", serde_json::to_string(&r).expect("report serialises"));
    } else {
        say!("{}", text(&r));
    }
    Ok(())
}

fn text(r: &BenchReport) -> String {
    let mut s = format!(
        "{} disks in {} grains{}; threads: {}, parallel blocks: {}; {} steps in {:.3} s\n\
         {:.1} ns per particle-step, {:.1} ns per grain-step\n\
         {} contacts, {:.3e} contacts per second, {} neighbour rebuilds, {:.0} heap bytes per disk\n\
         {:.1} µs per neighbour build ({:.1} ns per disk)",
        r.disks,
        r.grains,
        match r.boundary {
            Boundary::Periodic => " in a periodic cell",
            Boundary::Walls => " between walls",
        },
        r.threads,
        r.parallel_blocks,
        r.steps,
        r.wall_s,
        r.ns_per_particle_step,
        r.ns_per_grain_step,
        r.contacts,
        r.contacts_per_s,
        r.rebuilds,
        r.heap_bytes_per_disk,
        r.neighbour_build_us,
        r.neighbour_build_us * 1e3 / r.disks as f64
    );
    if let Some(b) = &r.block_us_per_step {
        for (phase, blocks) in [
            ("contact phase", &b.compute_contacts),
            ("integration", &b.integrate),
        ] {
            let each: Vec<String> = blocks
                .iter()
                .map(|t| format!("{:.1} from {:.2}", t.work, t.start))
                .collect();
            s += &format!(
                "\n{phase}, µs per step, each block's work from its start: {}",
                each.join(", ")
            );
        }
    }
    s
}
