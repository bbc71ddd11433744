//! The `grainlab` binary: parse arguments, hand off, map errors to exit
//! codes (2: bad input, 1: the run failed).

mod cli;

use clap::Parser;
use grainlab::bench::{self, BenchError};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match args.command {
        cli::Command::Bench {
            packing,
            steps,
            warmup,
            threads,
            json,
        } => match bench::run(&packing, steps, warmup, threads as usize) {
            Ok(r) => {
                if json {
                    println!("{}", serde_json::to_string(&r).expect("report serialises"));
                } else {
                    println!(
                        "{} disks in {} grains; threads: {}, parallel blocks: {}; {} steps in {:.3} s\n\
                         {:.1} ns per particle-step, {:.1} ns per grain-step\n\
                         {} contacts, {:.3e} contacts per second, {} neighbour rebuilds, {:.0} heap bytes per disk",
                        r.disks,
                        r.grains,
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
                ExitCode::SUCCESS
            }
            Err(BenchError::Input(e)) => {
                eprintln!("grainlab: {e}");
                ExitCode::from(2)
            }
            Err(BenchError::Sim(e)) => {
                eprintln!("grainlab: {e}");
                ExitCode::from(1)
            }
        },
    }
}
