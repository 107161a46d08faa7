//! The proxy's DCP link: the master toward the slave, shared with a heartbeat thread, and
//! step-time statistics. The heartbeat (INF_state) goes out at its period from STC_register
//! to STC_deregister whatever else is sent: the master sends it before any request once it
//! is due (while the importer steps), the thread whenever the importer is away (pauses of
//! any length), so a slave that counts only INF_state (DCP 1.0 section 3.4.9.2; DCPLib)
//! never trips.
//!
//! Inputs go to the slave's control port whenever its description allows it (one socket:
//! the slave reads them before the STC_do_step sent after them). A description that offers
//! inputs only on other ports cannot keep NRT lock-step with every slave (DCP 1.0 orders no
//! datagrams across two sockets): NRT is then refused unless `allow_separate_data_port`.
//!
//! NRT: each doStep is one lock-step exchange (inputs, STC_do_step, outputs). SRT: the slave
//! runs on its own clock from STC_run on; doStep sends the inputs and returns at the wall
//! time of the step's end with the newest outputs that arrived, waiting up to half a step
//! longer for the outputs of the slave's tick at that time (the previous outputs if none
//! came, counted).

use dcp::master::{InputPort, Master, MasterCounters, MasterSettings, input_port, param_port};
use dcp::{Binding, OpMode, SlaveDescription, State};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How the proxy reaches the slave.
#[derive(Clone, Debug)]
pub struct LinkSettings {
    /// The slave's IPv4 address.
    pub host: Ipv4Addr,
    /// The slave's control port.
    pub port: u16,
    /// NRT or SRT.
    pub mode: OpMode,
    /// How long to wait for each reply before resending.
    pub reply_timeout: Duration,
    /// How many times a request is resent.
    pub retries: u32,
    /// The heartbeat thread's period.
    pub heartbeat: Duration,
    /// The authenticated mode's key (dcp::auth), None for plain DCP.
    pub key: Option<Vec<u8>>,
    /// The DCP id given to the slave (STC_register's receiver).
    pub slave_id: u8,
    /// NRT with inputs on a port other than the control port, accepted although a step may
    /// then run on the previous step's inputs.
    pub allow_separate_data_port: bool,
}

struct Shared {
    master: Mutex<Master>,
    stop: AtomicBool,
    failure: Mutex<Option<String>>,
}

/// Step times in 1 us buckets up to 100 ms (longer ones in the last bucket): bounded memory
/// for any run length.
#[derive(Clone, Debug)]
pub struct StepTimes {
    buckets: Vec<u32>,
    /// Durations added.
    pub count: u64,
    /// Their sum.
    pub sum: Duration,
    /// The longest.
    pub max: Duration,
}

impl Default for StepTimes {
    fn default() -> Self {
        StepTimes {
            buckets: vec![0; 100_001],
            count: 0,
            sum: Duration::ZERO,
            max: Duration::ZERO,
        }
    }
}

impl StepTimes {
    /// Adds one duration.
    pub fn add(&mut self, d: Duration) {
        let us = (d.as_micros() as usize).min(self.buckets.len() - 1);
        self.buckets[us] += 1;
        self.count += 1;
        self.sum += d;
        self.max = self.max.max(d);
    }

    /// The q-quantile (0..=1), to the microsecond.
    pub fn quantile(&self, q: f64) -> Duration {
        let want = ((self.count as f64) * q).ceil().max(1.0) as u64;
        let mut seen = 0u64;
        for (us, &n) in self.buckets.iter().enumerate() {
            seen += u64::from(n);
            if seen >= want {
                return Duration::from_micros(us as u64);
            }
        }
        self.max
    }

    /// The mean (zero when empty).
    pub fn mean(&self) -> Duration {
        if self.count == 0 {
            Duration::ZERO
        } else {
            self.sum / self.count as u32
        }
    }
}

/// What the link measured over a run.
#[derive(Clone, Debug, Default)]
pub struct LinkStats {
    /// Wall time of each doStep's exchange (NRT: the round trip of one lock-step).
    pub step_times: StepTimes,
    /// SRT: how far after its wall-clock deadline each doStep returned (the jitter).
    pub deadline_offsets: StepTimes,
    /// SRT: steps whose end the importer reached after its wall-clock time.
    pub late_steps: u64,
    /// SRT: steps in which no new outputs arrived (the previous ones were kept).
    pub stale_steps: u64,
    /// Heartbeats the thread sent while the importer was away (the master's counters have
    /// them all).
    pub heartbeats: u64,
}

/// The DCP master toward the rig and its heartbeat thread (module documentation).
pub struct Link {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<u64>>,
    mode: OpMode,
    /// Seconds per tick.
    pub resolution: f64,
    t0: Option<Instant>,
    outputs: Vec<f64>,
    /// What the link measured.
    pub stats: LinkStats,
    closed: bool,
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    // a poisoned lock only means the other thread panicked; the data is still consistent
    // for our use (counters and a master whose every call is self-contained)
    m.lock().unwrap_or_else(|p| p.into_inner())
}

impl Link {
    /// Registers and configures the slave, and fetches the initial outputs for `inputs`.
    pub fn open(
        s: &LinkSettings,
        desc: &SlaveDescription,
        binding: &Binding,
        inputs: &[f64],
    ) -> Result<(Link, Vec<f64>), String> {
        let (n, d) = *desc
            .resolutions
            .first()
            .ok_or("the slave description offers no time resolution")?;
        let data_port = match input_port(desc, s.port) {
            InputPort::Control => s.port,
            InputPort::Separate(p) if s.mode != OpMode::Nrt || s.allow_separate_data_port => p,
            InputPort::Separate(p) => {
                return Err(format!(
                    "the slave description offers inputs (DAT_input_output) only on ports other than its Control port (first: {p}); DCP 1.0 orders no datagrams across two sockets, so in NRT a step could run on the previous step's inputs without an error (DCPLib does so). Offer the Control port for inputs, use SRT, or set rig_allow_separate_data_port = true to accept that risk"
                ));
            }
        };
        // tunable parameters by the same rule: a DAT_parameter on another socket than the
        // STC_do_step after it may arrive after the step
        let params_port = match param_port(desc, s.port) {
            InputPort::Control => s.port,
            InputPort::Separate(p) if s.mode != OpMode::Nrt || s.allow_separate_data_port => p,
            InputPort::Separate(p) if binding.tunables.is_empty() => p,
            InputPort::Separate(p) => {
                return Err(format!(
                    "the slave description offers tunable parameters (DAT_parameter) only on ports other than its Control port (first: {p}); in NRT a step could run on the previous value without an error. Offer the Control port for DAT_parameter, use SRT, or set rig_allow_separate_data_port = true to accept that risk"
                ));
            }
        };
        let settings = MasterSettings {
            slave: SocketAddrV4::new(s.host, s.port),
            slave_data_port: data_port,
            slave_param_port: params_port,
            bind: SocketAddrV4::new(
                if s.host.is_loopback() {
                    Ipv4Addr::LOCALHOST
                } else {
                    Ipv4Addr::UNSPECIFIED
                },
                0,
            ),
            op_mode: s.mode,
            time_res: (n, d),
            steps: desc.default_steps.max(1),
            reply_timeout: s.reply_timeout,
            retries: s.retries,
            key: s.key.clone(),
            slave_id: s.slave_id,
            heartbeat_period: Some(s.heartbeat),
        };
        let keyed = s.key.is_some();
        let hint = move |e: dcp::LinkError| match e {
            dcp::LinkError::Timeout { .. } if keyed => format!(
                "{e} (authenticated mode: a slave without the same key drops every datagram; check rig_key)"
            ),
            e => e.to_string(),
        };
        let mut master = Master::connect(settings, desc, binding).map_err(hint)?;
        let outputs = master.initialize(inputs).map_err(|e| e.to_string())?;
        let shared = Arc::new(Shared {
            master: Mutex::new(master),
            stop: AtomicBool::new(false),
            failure: Mutex::new(None),
        });
        let thread = {
            let shared = shared.clone();
            let period = s.heartbeat;
            std::thread::Builder::new()
                .name("rig-heartbeat".into())
                .spawn(move || heartbeat_loop(&shared, period))
                .map_err(|e| format!("cannot start the heartbeat thread: {e}"))?
        };
        Ok((
            Link {
                shared,
                thread: Some(thread),
                mode: s.mode,
                resolution: f64::from(n) / f64::from(d),
                t0: None,
                outputs: outputs.clone(),
                stats: LinkStats::default(),
                closed: false,
            },
            outputs,
        ))
    }

    fn check_failure(&self) -> Result<(), String> {
        match lock(&self.shared.failure).as_ref() {
            Some(f) => Err(format!("heartbeat: {f}")),
            None => Ok(()),
        }
    }

    /// STC_run: the run starts now (SRT: the wall clock of the steps starts here).
    pub fn start(&mut self) -> Result<(), String> {
        self.check_failure()?;
        let mut m = lock(&self.shared.master);
        m.run(0).map_err(|e| e.to_string())?;
        self.t0 = Some(Instant::now());
        Ok(())
    }

    /// One communication step of `steps` ticks ending at `t_end` seconds after the start.
    pub fn step(&mut self, inputs: &[f64], steps: u32, t_end: f64) -> Result<Vec<f64>, String> {
        self.check_failure()?;
        let step_seconds = f64::from(steps) * self.resolution;
        let began = Instant::now();
        let mut m = lock(&self.shared.master);
        let r = match self.mode {
            OpMode::Nrt => m.step(inputs, steps).map_err(|e| e.to_string()),
            _ => {
                let t0 = self.t0.ok_or("doStep before the run started")?;
                let until = t0 + Duration::from_secs_f64(t_end.max(0.0));
                if until < began {
                    self.stats.late_steps += 1;
                }
                // the slave's tick for this step falls at about `until`: its outputs may
                // arrive just after; wait for them up to half a step longer (the schedule
                // of the following steps stays absolute)
                let grace = until + Duration::from_secs_f64(0.5 * step_seconds.max(0.0));
                let got = m
                    .exchange(inputs, until)
                    .and_then(|o| match o {
                        Some(o) => Ok(Some(o)),
                        None => m.wait_outputs(grace),
                    })
                    .map_err(|e| e.to_string());
                self.stats
                    .deadline_offsets
                    .add(Instant::now().saturating_duration_since(until));
                match got {
                    Ok(Some(out)) => Ok(out),
                    Ok(None) => {
                        self.stats.stale_steps += 1;
                        Ok(self.outputs.clone())
                    }
                    Err(e) => Err(e),
                }
            }
        };
        drop(m);
        self.stats.step_times.add(began.elapsed());
        let out = r?;
        self.outputs.clone_from(&out);
        Ok(out)
    }

    /// New values of the tunable parameters (the binding's order): a change goes to the rig
    /// before the next step's inputs (`dcp::master::Master::set_tunables`).
    pub fn set_tunables(&mut self, values: &[f64]) -> Result<(), String> {
        if values.is_empty() {
            return Ok(());
        }
        let mut m = lock(&self.shared.master);
        m.set_tunables(values)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }

    /// The master's counters (resends, heartbeats, dropped datagrams).
    pub fn counters(&self) -> MasterCounters {
        lock(&self.shared.master).counters()
    }

    /// Stops the heartbeat, then STC_stop, STC_reset, STC_deregister (each bounded); returns
    /// what failed, for the log. Idempotent.
    pub fn close(&mut self) -> Vec<String> {
        if self.closed {
            return Vec::new();
        }
        self.closed = true;
        self.shared.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            self.stats.heartbeats = t.join().unwrap_or(0);
        }
        let mut m = lock(&self.shared.master);
        let mut problems = Vec::new();
        if !matches!(m.slave_state(), State::ErrorHandling | State::ErrorResolved)
            && let Err(e) = m.stop()
        {
            problems.push(e.to_string());
        }
        if let Err(e) = m.deregister() {
            problems.push(e.to_string());
        }
        problems
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        let _ = self.close();
    }
}

/// Sends the heartbeat whenever it is due and the importer is not using the link; returns
/// the heartbeats this thread sent. A failed heartbeat, or a slave in its error state, is
/// kept for the next doStep to report, and ends the thread.
fn heartbeat_loop(shared: &Shared, period: Duration) -> u64 {
    let nap = (period / 8).clamp(Duration::from_millis(1), Duration::from_millis(25));
    let mut beats = 0;
    while !shared.stop.load(Ordering::SeqCst) {
        std::thread::sleep(nap);
        // the importer's thread has the master: its call sends the heartbeat when due
        let Ok(mut m) = shared.master.try_lock() else {
            continue;
        };
        match m.heartbeat_if_due() {
            Ok(sent) => {
                if matches!(m.slave_state(), State::ErrorHandling | State::ErrorResolved) {
                    *lock(&shared.failure) = Some("the slave is in its error state".into());
                    return beats;
                }
                beats += u64::from(sent);
            }
            Err(e) => {
                *lock(&shared.failure) = Some(e.to_string());
                return beats;
            }
        }
    }
    beats
}

#[cfg(test)]
mod tests {
    use super::*;

    fn us(n: u64) -> Duration {
        Duration::from_micros(n)
    }

    #[test]
    fn step_times_are_the_count_sum_mean_max_and_bucketed_quantiles() {
        let mut t = StepTimes::default();
        assert_eq!(
            (t.count, t.mean(), t.quantile(0.5)),
            (0, Duration::ZERO, t.max)
        );
        // 1 .. 100 us, and one step of 1.5 us that lands in the 1 us bucket
        for k in 1..=100 {
            t.add(us(k));
        }
        t.add(Duration::from_nanos(1_500));
        assert_eq!(t.count, 101);
        assert_eq!(t.sum, us(5050) + Duration::from_nanos(1_500));
        assert_eq!(t.mean(), (us(5050) + Duration::from_nanos(1_500)) / 101);
        assert_eq!(t.max, us(100));
        // ceil(101 q)-th smallest, to the microsecond: 1, 1, 2, ...
        assert_eq!(t.quantile(0.0), us(1));
        assert_eq!(t.quantile(2.0 / 101.0), us(1));
        assert_eq!(t.quantile(0.5), us(50));
        assert_eq!(t.quantile(0.99), us(99));
        assert_eq!(t.quantile(1.0), us(100));
    }

    #[test]
    fn step_times_beyond_the_last_bucket_count_there_and_keep_their_maximum() {
        let mut t = StepTimes::default();
        t.add(us(10));
        t.add(Duration::from_secs(3));
        assert_eq!(t.max, Duration::from_secs(3));
        assert_eq!(t.quantile(0.5), us(10));
        // the last bucket is 100 ms: what is known of a longer step
        assert_eq!(t.quantile(1.0), Duration::from_millis(100));
        assert_eq!(t.mean(), (Duration::from_secs(3) + us(10)) / 2);
    }
}
