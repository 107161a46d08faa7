//! `flexarm-cosim`: the co-simulation master of the project, one subcommand per job:
//! - `simulate`: an SSP system (.ssp, .ssd or a directory) to CSV or Parquet;
//! - `compare`: the paper's comparison (docs/results.md); `table`: its figures from recorded runs;
//! - `truth`: every controller on the design plant, the stiffened 6-mode plant and the exact arm;
//! - `robust`: the robustness study over held-out scenarios;
//! - `sweep`: a system over a grid and a random sample of parameters; `merge`: its shard tables;
//! - `tune`: the tuning procedure; `loop`: plant and controller in-process (no FMI);
//!   `pulse`: the plant FMU under a joint-torque pulse.
//!
//! A test (`every_subcommand_is_listed_in_the_header`) keeps this list whole.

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

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    #[test]
    fn every_subcommand_is_listed_in_the_header() {
        let header = include_str!("main.rs")
            .lines()
            .take_while(|l| l.starts_with("//!"))
            .collect::<Vec<_>>()
            .join("\n");
        let cli = super::Cli::command();
        let names: Vec<&str> = cli.get_subcommands().map(|c| c.get_name()).collect();
        assert!(names.len() >= 10, "{names:?}");
        for name in names {
            assert!(
                header.contains(&format!("`{name}`")),
                "the header of cosim/src/main.rs does not list `{name}`"
            );
        }
    }
}
