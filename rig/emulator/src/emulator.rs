//! The emulator's loop: one `RigSlave`, the plant adapter behind it, masters served one
//! after another.

use crate::sensors::{SensorModel, Sensors};
use dcp::dcpx::{Causality, SlaveDescription};
use dcp::udp::Faults;
use dcp::{ErrorCode, State};
use fmi_slave::FmuModel;
use fmi_slave::description::Fmi2Type;
use fmi_slave::logger::{Level, Logger, Sink};
use rig_slave::{RigConfig, RigEvent, RigSlave};
use rigid_flexible_arm::adapter::ArmFmu;
use rigid_flexible_arm::description::DESCRIPTION;
use std::net::SocketAddrV4;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What the emulator runs and how.
#[derive(Clone, Debug)]
pub struct EmulatorConfig {
    /// Where the slave listens.
    pub bind: SocketAddrV4,
    /// The slave description it offers.
    pub description: SlaveDescription,
    /// Master silence (no PDU at all) that trips the watchdog besides the heartbeat monitor
    /// (None: the heartbeat monitor only).
    pub silence_timeout: Option<Duration>,
    /// In the error state, a master silent this long is forgotten (None: 60 s).
    pub forget_after: Option<Duration>,
    /// Faults to inject on the link.
    pub faults: Faults,
    /// Rig-like measurement errors.
    pub sensors: SensorModel,
    /// A rig restart: after this many steps of a run the slave is closed and opened again on
    /// the same port (it forgets its master, as a rebooted rig does).
    pub restart_after_steps: Option<u64>,
    /// Return after this many runs (a run ends when its master deregisters or is forgotten).
    pub max_runs: Option<u32>,
    /// Return after this long, whatever happens.
    pub max_time: Duration,
    /// The authenticated mode's pre-shared key, None for plain DCP 1.0.
    pub key: Option<Vec<u8>>,
    /// A file that gets one line per step computed, `k,u1,u2`: the step's number in its run
    /// (1 at the first step of every run) and the torques it used, each in the shortest text
    /// that reads back to the same f64 (so that a test can tell which inputs a step ran on).
    /// Written through at every step, so that a killed emulator loses none.
    pub trace: Option<std::path::PathBuf>,
}

/// What happened, for the report and the tests.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Runs served to their end.
    pub runs: u32,
    /// Steps computed.
    pub steps: u64,
    /// Rig restarts (`restart_after_steps`).
    pub restarts: u32,
    /// Causes of every error state entered.
    pub faults: Vec<String>,
    /// Master silence measured when the watchdog fired (the time until zero torque).
    pub watchdog_reactions: Vec<Duration>,
    /// Model messages (validity warnings and the like), "category: text".
    pub messages: Vec<String>,
    /// Datagrams from addresses other than the master's.
    pub dropped_foreign: u64,
    /// Requests refused.
    pub refused: u64,
    /// Requests that came one sequence id early and were held for their predecessor.
    pub held_early: u64,
    /// Requests addressed to another receiver id (dropped).
    pub misaddressed: u64,
    /// Input PDUs dropped as duplicates or older than the newest.
    pub stale_data: u64,
    /// Inputs clamped to their range.
    pub clamped_inputs: u64,
    /// Datagrams the authenticated mode dropped (wrong tag, replayed).
    pub auth_rejected: u64,
    /// SRT: slave clock ticks whose deadline had passed before they were served.
    pub missed_ticks: u64,
    /// Torque inputs the drive was given in the last step (zero after a fault).
    pub last_torques: [f64; 2],
}

/// One emulator variable: its DCP value reference and the plant variable behind it.
#[derive(Clone, Copy, Debug)]
struct Port {
    dcp_vr: u64,
    ty: Fmi2Type,
    fmi_vr: u32,
    causality: Causality,
    /// A tunable parameter: read again before every step (DAT_parameter may change it).
    tunable: bool,
    sensor: Option<SensorKind>,
}

#[derive(Clone, Copy, Debug)]
enum SensorKind {
    Encoder,
    Strain,
}

/// The plant behind a rig slave: the rig program of the emulator.
pub struct Emulator {
    config: EmulatorConfig,
    rig: RigSlave,
    ports: Vec<Port>,
    torque_vrs: [u64; 2],
}

fn open(config: &EmulatorConfig) -> std::io::Result<RigSlave> {
    RigSlave::open(RigConfig {
        description: config.description.clone(),
        bind: config.bind,
        silence_timeout: config.silence_timeout,
        forget_after: config.forget_after,
        faults: config.faults,
        key: config.key.clone(),
    })
}

impl Emulator {
    /// Binds the slave's socket. Every variable of the description must be a plant variable
    /// of the same name (a description may offer fewer).
    pub fn new(config: EmulatorConfig) -> anyhow::Result<Emulator> {
        let mut ports = Vec::new();
        for v in &config.description.variables {
            let p = DESCRIPTION.by_name(&v.name).ok_or_else(|| {
                anyhow::anyhow!(
                    "the description's variable {} is not a plant variable",
                    v.name
                )
            })?;
            let sensor = match v.name.as_str() {
                "theta1" | "theta2" => Some(SensorKind::Encoder),
                "strain1" | "strain2" => Some(SensorKind::Strain),
                _ => None,
            };
            ports.push(Port {
                dcp_vr: v.vr,
                ty: p.ty,
                fmi_vr: p.vr,
                causality: v.causality,
                tunable: v.tunable,
                sensor,
            });
        }
        let vr_of = |name: &str| config.description.variable(name).map(|v| v.vr);
        let torque_vrs = [
            vr_of("u1").unwrap_or(u64::MAX),
            vr_of("u2").unwrap_or(u64::MAX),
        ];
        let rig = open(&config)?;
        Ok(Emulator {
            config,
            rig,
            ports,
            torque_vrs,
        })
    }

    /// The slave's UDP port.
    pub fn port(&self) -> u16 {
        self.rig.port()
    }

    fn configure(&mut self) -> Result<ArmFmu, String> {
        let mut m: ArmFmu = fmi_slave::fresh_model()?;
        for p in self
            .ports
            .iter()
            .filter(|p| p.causality == Causality::Parameter)
        {
            let x = self.rig.value(p.dcp_vr).unwrap_or(0.0);
            match p.ty {
                Fmi2Type::Real => m.set_real(p.fmi_vr, x)?,
                Fmi2Type::Integer => m.set_integer(p.fmi_vr, x as i32)?,
                Fmi2Type::Boolean => m.set_boolean(p.fmi_vr, x != 0.0)?,
                Fmi2Type::String => {}
            }
        }
        Ok(m)
    }

    fn write_outputs(&mut self, m: &mut ArmFmu, sensors: &mut Sensors) -> Result<(), String> {
        for p in self
            .ports
            .iter()
            .filter(|p| p.causality == Causality::Output)
        {
            let x = match p.ty {
                Fmi2Type::Real => m.get_real(p.fmi_vr)?,
                Fmi2Type::Integer => f64::from(m.get_integer(p.fmi_vr)?),
                Fmi2Type::Boolean => f64::from(u8::from(m.get_boolean(p.fmi_vr)?)),
                Fmi2Type::String => continue,
            };
            let x = match p.sensor {
                Some(SensorKind::Encoder) => sensors.encoder(x),
                Some(SensorKind::Strain) => sensors.strain(x),
                None => x,
            };
            self.rig.set_output(p.dcp_vr, x);
        }
        Ok(())
    }

    /// The tunable parameters' current values (a DAT_parameter may have changed them since
    /// the last step) into the model, before a step.
    fn read_tunables(&mut self, m: &mut ArmFmu) -> Result<(), String> {
        for p in self.ports.iter().filter(|p| p.tunable) {
            let x = self.rig.value(p.dcp_vr).unwrap_or(0.0);
            // the range an FMI importer is held to (a DCP master is not checked by DCP)
            if let Some(v) = DESCRIPTION.variable(p.ty, p.fmi_vr)
                && (v.min.is_some_and(|lo| x < lo) || v.max.is_some_and(|hi| x > hi) || x.is_nan())
            {
                return Err(format!(
                    "tunable parameter {} = {x} from DAT_parameter is outside its range [{}, {}]",
                    v.name,
                    v.min.unwrap_or(f64::NEG_INFINITY),
                    v.max.unwrap_or(f64::INFINITY)
                ));
            }
            match p.ty {
                Fmi2Type::Real => m.set_real(p.fmi_vr, x)?,
                Fmi2Type::Integer => m.set_integer(p.fmi_vr, x as i32)?,
                Fmi2Type::Boolean => m.set_boolean(p.fmi_vr, x != 0.0)?,
                Fmi2Type::String => {}
            }
        }
        Ok(())
    }

    fn read_inputs(&mut self, m: &mut ArmFmu, torques: &mut [f64; 2]) -> Result<(), String> {
        for p in self
            .ports
            .iter()
            .filter(|p| p.causality == Causality::Input)
        {
            let x = self.rig.input(p.dcp_vr);
            if let Some(k) = self.torque_vrs.iter().position(|&t| t == p.dcp_vr) {
                torques[k] = x;
            }
            m.set_real(p.fmi_vr, x)?;
        }
        Ok(())
    }

    /// Serves masters until `max_runs` runs are over or `max_time` has passed.
    pub fn run(mut self) -> Summary {
        let mut summary = Summary::default();
        let messages = Arc::new(Mutex::new(Vec::<String>::new()));
        let sink_messages = messages.clone();
        let sink: Sink = Arc::new(move |level: Level, category: &str, text: &str| {
            if let Ok(mut m) = sink_messages.lock() {
                keep_message(&mut m, || format!("{level:?} {category}: {text}"));
            }
        });
        let log = Logger::to_sink(DESCRIPTION.log_categories, false, sink);
        let end = Instant::now() + self.config.max_time;
        let trace = match self.config.trace.as_ref().map(std::fs::File::create) {
            None => None,
            Some(Ok(f)) => Some(f),
            Some(Err(e)) => {
                summary.faults.push(format!("trace file: {e}"));
                return summary;
            }
        };
        let mut run = Served {
            model: None,
            t: 0.0,
            steps: 0,
            registered: false,
            sensors: Sensors::new(self.config.sensors),
            trace,
        };
        while Instant::now() < end {
            if self.config.max_runs.is_some_and(|n| summary.runs >= n) {
                break;
            }
            let wait = end
                .saturating_duration_since(Instant::now())
                .min(Duration::from_millis(50));
            let ev = match self.rig.wait(wait) {
                Ok(Some(ev)) => ev,
                Ok(None) => continue,
                Err(e) => {
                    summary.faults.push(format!("socket: {e}"));
                    break;
                }
            };
            match ev {
                RigEvent::Configure => {
                    run.registered = true;
                    run.steps = 0;
                    run.t = 0.0;
                    run.sensors = Sensors::new(self.config.sensors);
                    match self.configure() {
                        Ok(m) => run.model = Some(m),
                        Err(e) => {
                            summary.faults.push(format!("configuration: {e}"));
                            self.rig.fail(ErrorCode::InvalidPayload);
                        }
                    }
                }
                RigEvent::Initialize => match self.initialize(&mut run, &log) {
                    Ok(()) => self.rig.initialized(),
                    Err(e) => {
                        summary.faults.push(format!("initialisation: {e}"));
                        self.rig.fail(ErrorCode::ProtocolErrorGeneric);
                    }
                },
                RigEvent::Step { dt, .. } => {
                    if !self.step(&mut run, dt, &log, &mut summary) {
                        break;
                    }
                }
                RigEvent::Running => {}
                RigEvent::Stopped => {
                    run.model = None;
                    summary.last_torques = [0.0; 2];
                }
                RigEvent::Fault { cause, .. } => {
                    if let Some(s) = self.rig.last_silence() {
                        summary.watchdog_reactions.push(s);
                    }
                    summary.faults.push(cause);
                    run.model = None;
                    summary.last_torques = [
                        self.rig.input(self.torque_vrs[0]),
                        self.rig.input(self.torque_vrs[1]),
                    ];
                }
                RigEvent::Reset => {
                    run.model = None;
                    if run.registered && self.rig.state() == State::Alive {
                        summary.runs += 1;
                        run.registered = false;
                    }
                }
            }
        }
        self.absorb_counters(&mut summary);
        if let Ok(m) = messages.lock() {
            summary.messages = m.clone();
        }
        summary
    }

    /// STC_initialize: the inputs read, the model initialised, the first outputs written.
    fn initialize(&mut self, run: &mut Served, log: &Logger) -> Result<(), String> {
        let Some(m) = run.model.as_mut() else {
            return Err("no model (configuration failed)".to_string());
        };
        let mut torques = [0.0; 2];
        self.read_inputs(m, &mut torques)?;
        m.enter_initialization(0.0, log)?;
        m.exit_initialization(log)?;
        self.write_outputs(m, &mut run.sensors)
    }

    /// One step of `dt`: the tunable parameters and the inputs read, the model stepped, the
    /// outputs written and traced; then the rig's reboot when the configuration asks for one.
    /// False when the rig could not reboot (the serving ends).
    fn step(&mut self, run: &mut Served, dt: f64, log: &Logger, summary: &mut Summary) -> bool {
        let Some(mut m) = run.model.take() else {
            self.rig.fail(ErrorCode::ProtocolErrorGeneric);
            return true;
        };
        let mut torques = [0.0; 2];
        let t = run.t;
        let r = self
            .read_tunables(&mut m)
            .and_then(|_| self.read_inputs(&mut m, &mut torques))
            .and_then(|_| m.do_step(t, dt, log).map(|_| ()))
            .and_then(|_| self.write_outputs(&mut m, &mut run.sensors));
        summary.last_torques = torques;
        match r {
            Ok(()) => {
                run.t += dt;
                summary.steps += 1;
                run.steps += 1;
                run.model = Some(m);
                // traced before the outputs leave: a step the master has is traced
                if let Some(f) = run.trace.as_mut() {
                    use std::io::Write;
                    let line = format!("{},{:?},{:?}\n", run.steps, torques[0], torques[1]);
                    if let Err(e) = f.write_all(line.as_bytes()) {
                        summary.faults.push(format!("trace file: {e}"));
                        run.trace = None;
                    }
                }
                self.rig.step_done();
            }
            Err(e) => {
                summary.faults.push(format!("t = {t} s: model: {e}"));
                self.rig.fail(ErrorCode::ProtocolErrorGeneric);
            }
        }
        if self
            .config
            .restart_after_steps
            .is_some_and(|n| run.steps == n)
        {
            summary.restarts += 1;
            self.absorb_counters(summary);
            run.model = None;
            run.registered = false;
            // the rig reboots: its socket closes, a new slave opens on the port
            if let Err(e) = self.rig.reboot() {
                summary.faults.push(format!("restart: {e}"));
                return false;
            }
            self.config.restart_after_steps = None;
        }
        true
    }

    fn absorb_counters(&self, s: &mut Summary) {
        s.absorb(
            self.rig.counters(),
            self.rig.clamped_inputs(),
            self.rig.auth_counters(),
        );
    }
}

/// What serving keeps between the events of one run.
struct Served {
    /// The plant, from a successful configuration to the end of the run.
    model: Option<ArmFmu>,
    /// The run's time.
    t: f64,
    /// The steps of this run (the trace's first column, and the restart's count).
    steps: u64,
    /// A master configured this slave since the last counted run.
    registered: bool,
    sensors: Sensors,
    trace: Option<std::fs::File>,
}

impl Summary {
    /// Adds one slave's counters (the slave of a run before a restart, or the last one).
    fn absorb(&mut self, c: dcp::slave::Counters, clamped: u64, a: dcp::auth::AuthCounters) {
        self.dropped_foreign += c.foreign;
        self.refused += c.refused;
        self.held_early += c.held;
        self.misaddressed += c.misaddressed;
        self.stale_data += c.stale_data;
        self.clamped_inputs += clamped;
        self.missed_ticks += c.missed_ticks;
        self.auth_rejected += a.bad_tag + a.replayed;
    }
}

/// The model's messages the summary keeps at most (bounded: a model that warns often would
/// otherwise grow the summary for as long as the rig runs).
pub const MAX_MODEL_MESSAGES: usize = 1000;

/// Appends the message `text` makes unless `MAX_MODEL_MESSAGES` are kept already.
fn keep_message(messages: &mut Vec<String>, text: impl FnOnce() -> String) {
    if messages.len() < MAX_MODEL_MESSAGES {
        messages.push(text());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_summary_keeps_the_first_thousand_model_messages() {
        let mut m = Vec::new();
        for k in 0..MAX_MODEL_MESSAGES + 5 {
            keep_message(&mut m, || format!("message {k}"));
        }
        assert_eq!(m.len(), MAX_MODEL_MESSAGES);
        assert_eq!(m.last().map(String::as_str), Some("message 999"));
    }

    /// Each of the slave's counters lands in its own field of the summary, and the counters of
    /// the slaves before a restart add up with the last one's (distinct values, so a counter
    /// in the wrong field, a subtraction or a product shows).
    #[test]
    fn the_summary_adds_each_slave_counter_into_its_own_field() {
        let c = dcp::slave::Counters {
            foreign: 1,
            malformed: 0,
            stale_data: 2,
            refused: 3,
            missed_ticks: 4,
            misaddressed: 5,
            missed_data: 0,
            held: 6,
        };
        let a = dcp::auth::AuthCounters {
            bad_tag: 7,
            replayed: 8,
        };
        let mut s = Summary::default();
        s.absorb(c, 9, a);
        s.absorb(c, 9, a);
        let got = (
            s.dropped_foreign,
            s.stale_data,
            s.refused,
            s.missed_ticks,
            s.misaddressed,
            s.held_early,
            s.clamped_inputs,
            s.auth_rejected,
        );
        assert_eq!(got, (2, 4, 6, 8, 10, 12, 18, 30));
    }
}
