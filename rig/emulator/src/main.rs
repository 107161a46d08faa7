//! `rig-emulator`: the arm behind a DCP slave on UDP, for the rig variant of a system
//! without the rig. Prints `listening on <host>:<port>` once ready, serves masters until
//! `--max-runs` runs are over or `--max-seconds` have passed, then prints a summary.

use clap::Parser;
use dcp::udp::Faults;
use rig_emulator::description::{DEFAULT_PORT, arm_rig};
use rig_emulator::sensors::SensorModel;
use rig_emulator::{Emulator, EmulatorConfig};
use std::io::Write;
use std::net::{Ipv4Addr, SocketAddrV4};
use std::time::Duration;

#[derive(Parser)]
#[command(about = "The rigid-flexible arm rig, emulated behind a DCP 1.0 slave on UDP/IPv4")]
struct Args {
    /// IPv4 address to listen on.
    #[arg(long, default_value = "127.0.0.1")]
    host: Ipv4Addr,
    /// UDP port (0: any free port, printed at start).
    #[arg(long, default_value_t = DEFAULT_PORT)]
    port: u16,
    /// Write the slave description (.dcpx) for these settings to this file and exit.
    #[arg(long)]
    write_dcpx: Option<std::path::PathBuf>,
    /// Torque limit (N.m): the slave clamps u1 and u2 to +-this, whatever the master sends.
    #[arg(long, default_value_t = 1000.0)]
    torque_limit: f64,
    /// Heartbeat interval the description asks of the master (ms).
    #[arg(long, default_value_t = 500)]
    heartbeat_ms: u32,
    /// The slave's clock: ticks per second (its one fixed resolution is 1/this s; a master's
    /// step must be whole ticks). The default steps of a 2 ms communication step follow.
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    ticks_per_second: u32,
    /// Master silence (no PDU at all) that trips the watchdog (ms), besides the heartbeat
    /// monitor (no INF_state for the heartbeat interval); default: none.
    #[arg(long)]
    silence_ms: Option<u64>,
    /// In the error state, forget a master that sent nothing for this long (ms); default
    /// 60 000. A master that recovers the rig (INF_error, STC_reset, STC_deregister) does so
    /// well within it.
    #[arg(long)]
    forget_after_ms: Option<u64>,
    /// Ports the description offers for inputs, FROM-TO (an AvailablePortRange) or one port;
    /// default: the control port only.
    #[arg(long, value_parser = parse_port_range)]
    data_ports: Option<(u16, u16)>,
    /// maxConsecMissedPdus of the inputs: more consecutive input PDUs missing than this trip
    /// the error state; default: no limit.
    #[arg(long)]
    max_missed_pdus: Option<u32>,
    /// Return after this many runs (a run ends when its master deregisters or is forgotten).
    #[arg(long)]
    max_runs: Option<u32>,
    /// Return after this many seconds whatever happens.
    #[arg(long, default_value_t = 3600.0)]
    max_seconds: f64,
    /// Fault injection: probability that a datagram is lost (each direction).
    #[arg(long, default_value_t = 0.0)]
    loss: f64,
    /// Fault injection: probability that a datagram is delivered twice.
    #[arg(long, default_value_t = 0.0)]
    duplicate: f64,
    /// Fault injection: probability that a sent datagram is held back behind the next one.
    #[arg(long, default_value_t = 0.0)]
    reorder: f64,
    /// Fault injection: probability of a stall before handling a datagram.
    #[arg(long, default_value_t = 0.0)]
    spike_probability: f64,
    /// Fault injection: length of a stall (ms).
    #[arg(long, default_value_t = 0)]
    spike_ms: u64,
    /// Fault injection: fall silent after this many received datagrams.
    #[arg(long)]
    mute_after: Option<u64>,
    /// Fault injection: reboot (close and reopen the slave) after this many steps of a run.
    #[arg(long)]
    restart_after_steps: Option<u64>,
    /// Seed of the fault generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Encoder counts per revolution for theta1, theta2 (0: exact).
    #[arg(long, default_value_t = 0)]
    encoder_counts: u32,
    /// Standard deviation of the noise on strain1, strain2 (0: exact).
    #[arg(long, default_value_t = 0.0)]
    strain_noise: f64,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 1)]
    sensor_seed: u64,
    /// The authenticated mode (an extension outside DCP 1.0): the pre-shared key as 32 or more
    /// hexadecimal digits; the proxy's rig_key must be the same.
    #[arg(long)]
    key: Option<String>,
    /// Try mlockall and SCHED_FIFO (priority 50), and report the outcome.
    #[arg(long)]
    realtime: bool,
    /// Append one line per step to this file: `k,u1,u2`, the step's number in its run and the
    /// torques it used (shortest round-trip text), written through at every step.
    #[arg(long)]
    trace: Option<std::path::PathBuf>,
}

fn main() -> anyhow::Result<()> {
    let a = Args::parse();
    for (name, p) in [
        ("loss", a.loss),
        ("duplicate", a.duplicate),
        ("reorder", a.reorder),
        ("spike-probability", a.spike_probability),
    ] {
        anyhow::ensure!(
            (0.0..=1.0).contains(&p),
            "--{name} {p} is not a probability in [0, 1]"
        );
    }
    anyhow::ensure!(a.torque_limit > 0.0, "--torque-limit must be > 0");
    anyhow::ensure!(
        a.max_seconds > 0.0 && a.max_seconds.is_finite(),
        "--max-seconds must be > 0"
    );
    let mut description = arm_rig(&a.host.to_string(), a.port, a.torque_limit, a.heartbeat_ms);
    description.resolutions = vec![(1, a.ticks_per_second)];
    description.default_steps = (a.ticks_per_second / 500).max(1);
    if let (Some(range), Some(u)) = (a.data_ports, description.udp.as_mut()) {
        u.data_ports = vec![range];
    }
    for v in &mut description.variables {
        if v.causality == dcp::dcpx::Causality::Input {
            v.max_consec_missed_pdus = a.max_missed_pdus;
        }
    }
    if let Some(path) = &a.write_dcpx {
        std::fs::write(path, description.to_xml())?;
        return Ok(());
    }
    if a.realtime {
        println!("{}", rig_slave::rt::try_realtime(50));
    }
    let config = EmulatorConfig {
        bind: SocketAddrV4::new(a.host, a.port),
        description,
        silence_timeout: a.silence_ms.map(Duration::from_millis),
        forget_after: a.forget_after_ms.map(Duration::from_millis),
        faults: Faults {
            loss: a.loss,
            duplicate: a.duplicate,
            reorder: a.reorder,
            spike_probability: a.spike_probability,
            spike: Duration::from_millis(a.spike_ms),
            mute_after: a.mute_after,
            seed: a.seed,
        },
        sensors: SensorModel {
            encoder_counts: a.encoder_counts,
            strain_noise: a.strain_noise,
            seed: a.sensor_seed,
        },
        restart_after_steps: a.restart_after_steps,
        max_runs: a.max_runs,
        max_time: Duration::from_secs_f64(a.max_seconds),
        key: match &a.key {
            None => None,
            Some(k) => Some(dcp::auth::key_from_hex(k).map_err(|e| anyhow::anyhow!("--key: {e}"))?),
        },
        trace: a.trace.clone(),
    };
    let emulator = Emulator::new(config)?;
    println!("listening on {}:{}", a.host, emulator.port());
    std::io::stdout().flush()?;
    let s = emulator.run();
    // the report goes to whoever still listens: a closed stdout is not an error here
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "runs {} steps {} restarts {} faults {} dropped-foreign {} refused {} clamped {} missed-ticks {} auth-rejected {} held-early {} misaddressed {} stale-data {}",
        s.runs,
        s.steps,
        s.restarts,
        s.faults.len(),
        s.dropped_foreign,
        s.refused,
        s.clamped_inputs,
        s.missed_ticks,
        s.auth_rejected,
        s.held_early,
        s.misaddressed,
        s.stale_data
    );
    for f in &s.faults {
        let _ = writeln!(out, "fault: {f}");
    }
    for r in &s.watchdog_reactions {
        let _ = writeln!(out, "watchdog reaction: {:.3} ms", r.as_secs_f64() * 1e3);
    }
    for m in s.messages.iter().take(20) {
        let _ = writeln!(out, "model: {m}");
    }
    Ok(())
}

/// "FROM-TO" or "PORT".
fn parse_port_range(s: &str) -> Result<(u16, u16), String> {
    let (a, b) = s.split_once('-').unwrap_or((s, s));
    let a: u16 = a
        .trim()
        .parse()
        .map_err(|_| format!("{s}: not a port or FROM-TO"))?;
    let b: u16 = b
        .trim()
        .parse()
        .map_err(|_| format!("{s}: not a port or FROM-TO"))?;
    if a == 0 || a > b {
        return Err(format!("{s}: FROM must be 1..=TO"));
    }
    Ok((a, b))
}
