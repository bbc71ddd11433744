//! The `grainlab` binary: parse arguments, hand off, map errors to exit
//! codes (2: bad input, 1: the run failed).

mod cli;
mod commands;

use clap::Parser;
use commands::Fail;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    // No subcommand: the console, with clap's own defaults.
    let command = args.command.unwrap_or_else(|| {
        cli::Cli::parse_from(["grainlab", "ui"])
            .command
            .expect("`ui` is a subcommand")
    });
    let result = match command {
        cli::Command::Ui(a) => commands::ui::ui(a),
        cli::Command::Presets {
            reference: true, ..
        } => {
            print!("{}", grainlab::io::preset::reference::markdown());
            Ok(())
        }
        cli::Command::Presets { speed, library, .. } => {
            commands::presets::presets(speed, library.as_deref())
        }
        cli::Command::Accuracy {
            out,
            quick,
            study,
            library,
        } => commands::accuracy::accuracy(&out, quick, study, library.as_deref()),
        cli::Command::Bench {
            packing,
            steps,
            warmup,
            threads,
            json,
            periodic,
            cell_packing,
        } => commands::bench::bench(
            &packing,
            steps,
            warmup,
            threads as usize,
            json,
            periodic.then(|| cell_packing.unwrap_or_else(|| packing.clone())),
        ),
        cli::Command::Sweep(a) => commands::sweep::sweep(a),
        cli::Command::Shapes { library, action } => {
            commands::shapes::shapes(library.as_deref(), action)
        }
        cli::Command::Run {
            preset,
            out,
            options,
        } => commands::run::run(&preset, &out, &options),
        cli::Command::Resume { dir, options } => commands::run::resume(&dir, &options),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Fail::Input(msg)) => {
            eprintln!("grainlab: {msg}");
            ExitCode::from(2)
        }
        Err(Fail::Run(msg)) => {
            eprintln!("grainlab: {msg}");
            ExitCode::from(1)
        }
        Err(Fail::Interrupted(msg)) => {
            eprintln!("grainlab: {msg}");
            ExitCode::from(130)
        }
    }
}
