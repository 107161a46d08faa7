//! `flexarm-cosim`: runs the project's FMUs. For now one subcommand, `pulse`: the arm FMU's
//! response to a joint-torque pulse, loaded like any importer would load it (the `fmi` crate:
//! unzip, parse modelDescription.xml, dlopen), written as CSV. The co-simulation master of
//! plant + controller (SSP systems, comparison) replaces this as the main job later.

mod in_process;
mod pulse;
mod tune;

use clap::{Parser, Subcommand};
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
    /// Simulate RigidFlexibleArm.fmu under a joint-torque pulse and write every output as CSV.
    Pulse(pulse::PulseArgs),
    /// Run plant and controller code in-process (no FMI) for the 0.5 rad step; write CSV.
    Loop(in_process::LoopArgs),
    /// Run the tuning procedure (src/control/tuning.rs) and print the gains and costs.
    Tune(tune::TuneArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Pulse(args) => pulse::run(&args),
        Command::Loop(args) => in_process::run(&args),
        Command::Tune(args) => tune::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flexarm-cosim: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
