//! `flexarm-cosim tune`: runs the tuning procedure of cosim/src/tuning/mod.rs for the paper's
//! 2-mode and 1-mode parameter sets and prints the gains, the costs of every method, and the
//! start-value lines for modelDescription/IFNTSMC.xml (2-mode set).

use anyhow::{Result, anyhow};
use flexarm::control::ControllerParams;
use flexarm_cosim::tuning::tune;

/// `tune`: no options.
#[derive(clap::Args)]
pub struct TuneArgs {}

/// Runs `tune`: prints the tuned gains and costs.
pub fn run(_: &TuneArgs) -> Result<()> {
    for (name, base) in [
        ("2-mode", ControllerParams::paper_two_mode()),
        ("1-mode", ControllerParams::paper_one_mode()),
    ] {
        let started = std::time::Instant::now();
        let t = tune(&base).map_err(|e| anyhow!("{name}: {e}"))?;
        println!(
            "{name} set (paper section 6), tuned in {:.2} s:",
            started.elapsed().as_secs_f64()
        );
        println!(
            "  kq21 = {:?}  kqd21 = {:?}  (NTSMC cost J {:.4})",
            t.kq21, t.kqd21, t.kq_cost
        );
        println!("  SMC slope c = {:?}", t.c);
        println!(
            "  fuzzy: D_s = {:?}, G_max = {:.4}, FNTSMC Y = {:?}, D_sd = {:?}; IFNTSMC Y = {:?}, tau = {:?}, xi = {:?}, D_sd = {:?}",
            t.d_s, t.g_max, t.y_fntsmc, t.d_sd_fntsmc, t.y_ifntsmc, t.tau, t.xi, t.d_sd
        );
        print!("  cost J:");
        for (m, j) in &t.costs {
            print!("  {} {:.4}", m.name(), j);
        }
        println!();
        let edges: Vec<String> = t
            .edges
            .iter()
            .map(|(name, e)| format!("{name} {e:?}"))
            .collect();
        println!("  grid searches ended: {}", edges.join(", "));
    }
    Ok(())
}
