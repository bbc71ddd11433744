//! The `grainlab` binary: parse arguments, hand off, map errors to exit
//! codes (2: bad input, 1: the run failed).

mod cli;
mod commands;
mod console;

use clap::Parser;
use commands::Fail;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    let command = args.command.unwrap_or(cli::Command::Ui(cli::UiArgs {
        fps: 15.0,
        save_dir: "grainlab-snapshots".into(),
        ..cli::UiArgs::default()
    }));
    let result = match command {
        cli::Command::Ui(a) => console::ui(a),
        cli::Command::Presets { speed, library } => commands::presets(speed, library.as_deref()),
        cli::Command::Accuracy {
            out,
            quick,
            study,
            library,
        } => commands::accuracy(&out, quick, study.as_deref(), library.as_deref()),
        cli::Command::Bench {
            packing,
            steps,
            warmup,
            threads,
            json,
        } => commands::bench(&packing, steps, warmup, threads as usize, json),
        cli::Command::Sweep(a) => commands::sweep(a),
        cli::Command::Shapes { library, action } => commands::shapes(library.as_deref(), action),
        cli::Command::Run {
            preset,
            out,
            options,
        } => commands::run(&preset, &out, &options),
        cli::Command::Resume { dir, options } => commands::resume(&dir, &options),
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
    }
}
