//! `flexarm-cosim`: the co-simulation master of the project. `simulate` runs an SSP system,
//! `compare` the paper's comparison; `loop` (in-process reference), `tune` (the tuning
//! procedure) and `pulse` (the plant FMU under a torque pulse) are the helpers.

mod cli;

use clap::{Parser, Subcommand};
use cli::{in_process, pulse, simulate, tune};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "flexarm-cosim",
    version,
    about = "Co-simulation runner for the rigid-flexible arm FMUs"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the paper's comparison (Table 4 form, sensitivity, torque-limited case, plots).
    Compare(cli::compare::CompareArgs),
    /// Run an SSP system (.ssp, .ssd or a directory) and write its outputs as CSV.
    Simulate(simulate::SimulateArgs),
    /// Simulate RigidFlexibleArm.fmu under a joint-torque pulse and write every output as CSV.
    Pulse(pulse::PulseArgs),
    /// Run plant and controller code in-process (no FMI) for the 0.5 rad step; write CSV.
    Loop(in_process::LoopArgs),
    /// Run the tuning procedure (cosim/src/tuning/mod.rs) and print the gains and costs.
    Tune(tune::TuneArgs),
    /// Print the comparison's figures table for recorded step runs (CSV files).
    Table(cli::compare::TableArgs),
    /// Run a system over a grid and a seeded random sample of parameters (a TOML spec), one
    /// row of metrics per case; --jobs N on N threads, --shard i/N for clusters.
    Sweep(cli::sweep::SweepArgs),
    /// Join the shard tables of a sweep into the table an unsharded run writes.
    Merge(cli::sweep::MergeArgs),
    /// The truth-model study: each controller on its design plant and on the 6-mode stiffened
    /// plant, with the spillover into modes 3-6 and the adequacy verdict (docs/truth-model.md).
    Truth(cli::truth::TruthArgs),
    /// The robustness study: per torque-limit regime, every method tuned on seeded training
    /// scenarios, evaluated on held-out ones on the truth model (docs/robustness.md).
    Robust(cli::robust::RobustArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run_cli(&args),
        Command::Compare(args) => cli::compare::run(&args),
        Command::Pulse(args) => pulse::run(&args),
        Command::Loop(args) => in_process::run(&args),
        Command::Tune(args) => tune::run(&args),
        Command::Table(args) => cli::compare::table(&args),
        Command::Sweep(args) => cli::sweep::run(&args),
        Command::Merge(args) => cli::sweep::merge(&args),
        Command::Truth(args) => cli::truth::run(&args),
        Command::Robust(args) => cli::robust::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flexarm-cosim: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
