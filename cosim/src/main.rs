//! `flexarm-cosim`: runs the project's FMUs. For now one subcommand, `pulse`: the arm FMU's
//! response to a joint-torque pulse, loaded like any importer would load it (the `fmi` crate:
//! unzip, parse modelDescription.xml, dlopen), written as CSV. The co-simulation master of
//! plant + controller (SSP systems, comparison) replaces this as the main job later.

mod pulse;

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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Pulse(args) => pulse::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("flexarm-cosim: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
