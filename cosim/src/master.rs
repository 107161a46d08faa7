//! The co-simulation master: fixed communication step, Gauss-Seidel propagation along the
//! feedthrough order (default) or Jacobi, initialisation in dependency order, CSV results,
//! optional real-time pacing with overrun and step-time statistics. An FMU that returns Error
//! or Discard stops the run; everything recorded until then is written.

use crate::model_info::VarType;
use crate::ssp::Value;
use crate::system::{Link, System};
use anyhow::{Context, Result, anyhow, bail};
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use std::path::Path;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ordering {
    /// Outputs that depend on inputs are propagated in topological order before the FMUs step.
    GaussSeidel,
    /// All outputs are read first, then all inputs are set.
    Jacobi,
}

impl Ordering {
    pub fn parse(s: &str) -> Result<Self> {
        match s {
            "gauss-seidel" | "gs" => Ok(Ordering::GaussSeidel),
            "jacobi" => Ok(Ordering::Jacobi),
            other => bail!("unknown ordering {other:?} (gauss-seidel or jacobi)"),
        }
    }
}

pub struct RunOptions {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub ordering: Ordering,
    /// Real-time factor: simulated seconds per wall second (1.0 = real time).
    pub realtime: Option<f64>,
    pub progress: bool,
    /// Recorded variables as component.variable; None: every output.
    pub variables: Option<Vec<String>>,
    /// Most communication steps a run may take (checked before the run starts).
    pub max_steps: u64,
}

#[derive(Debug, Default)]
pub struct RunReport {
    pub steps: usize,
    pub rows: usize,
    pub wall: Duration,
    pub step_time_max: Duration,
    pub step_time_mean: Duration,
    pub step_time_p99: Duration,
    pub overruns: usize,
    /// What the FMUs logged, and the file it was written to.
    pub messages: crate::fmu_log::Messages,
}

/// Step-time statistics in bounded memory, whatever the number of steps: count, sum, max and
/// a histogram of 1 us buckets up to 100 ms (longer steps in the last bucket), so the p99 has
/// a resolution of 1 us.
struct StepTimes {
    count: u64,
    sum: Duration,
    max: Duration,
    buckets: Vec<u32>,
}

const STEP_TIME_BUCKETS: usize = 100_000;

impl Default for StepTimes {
    fn default() -> Self {
        StepTimes {
            count: 0,
            sum: Duration::ZERO,
            max: Duration::ZERO,
            buckets: vec![0; STEP_TIME_BUCKETS],
        }
    }
}

impl StepTimes {
    fn add(&mut self, d: Duration) {
        self.count += 1;
        self.sum += d;
        self.max = self.max.max(d);
        let us = (d.as_micros() as usize).min(STEP_TIME_BUCKETS - 1);
        self.buckets[us] = self.buckets[us].saturating_add(1);
    }

    fn mean(&self) -> Duration {
        if self.count == 0 {
            Duration::ZERO
        } else {
            Duration::from_secs_f64(self.sum.as_secs_f64() / self.count as f64)
        }
    }

    /// The upper edge of the bucket holding the q-quantile.
    fn quantile(&self, q: f64) -> Duration {
        let rank = (q * self.count as f64).ceil().max(1.0) as u64;
        let mut seen = 0u64;
        for (us, &n) in self.buckets.iter().enumerate() {
            seen += n as u64;
            if seen >= rank {
                return Duration::from_micros(us as u64 + 1).min(self.max);
            }
        }
        self.max
    }
}

/// A value travelling along a link.
#[derive(Clone, Copy)]
enum Sample {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

fn read(inst: &mut InstanceCS, ty: VarType, vr: u32) -> Result<Sample> {
    Ok(match ty {
        VarType::Real => {
            let mut v = [0.0];
            inst.get_real(&[vr], &mut v)
                .map_err(|e| anyhow!("fmi2GetReal: {e}"))?;
            Sample::Real(v[0])
        }
        VarType::Integer => {
            let mut v = [0];
            inst.get_integer(&[vr], &mut v)
                .map_err(|e| anyhow!("fmi2GetInteger: {e}"))?;
            Sample::Integer(v[0])
        }
        VarType::Boolean => {
            let mut v = [0];
            inst.get_boolean(&[vr], &mut v)
                .map_err(|e| anyhow!("fmi2GetBoolean: {e}"))?;
            Sample::Boolean(v[0] != 0)
        }
        VarType::String => bail!("String connections are not supported"),
    })
}

fn write(inst: &mut InstanceCS, vr: u32, s: Sample) -> Result<()> {
    match s {
        Sample::Real(x) => inst
            .set_real(&[vr], &[x])
            .map_err(|e| anyhow!("fmi2SetReal: {e}")),
        Sample::Integer(x) => inst
            .set_integer(&[vr], &[x])
            .map_err(|e| anyhow!("fmi2SetInteger: {e}")),
        Sample::Boolean(x) => inst
            .set_boolean(&[vr], &[x as i32])
            .map_err(|e| anyhow!("fmi2SetBoolean: {e}")),
    }
    .map(|_| ())
}

fn propagate(instances: &mut [InstanceCS], links: &[Link], ordering: Ordering) -> Result<()> {
    match ordering {
        Ordering::GaussSeidel => {
            for l in links {
                let v = read(&mut instances[l.from.0], l.ty, l.from.1)
                    .with_context(|| l.label.clone())?;
                write(&mut instances[l.to.0], l.to.1, v).with_context(|| l.label.clone())?;
            }
        }
        Ordering::Jacobi => {
            let values = links
                .iter()
                .map(|l| {
                    read(&mut instances[l.from.0], l.ty, l.from.1).with_context(|| l.label.clone())
                })
                .collect::<Result<Vec<_>>>()?;
            for (l, v) in links.iter().zip(values) {
                write(&mut instances[l.to.0], l.to.1, v).with_context(|| l.label.clone())?;
            }
        }
    }
    Ok(())
}

/// The recorded variables: the chosen ones, or every output of every component, as
/// "component.variable".
struct Recorder {
    columns: Vec<(usize, u32, VarType)>,
    /// Consecutive Real columns of one component, read with one fmi2GetReal: (component,
    /// first column, value references).
    real_runs: Vec<(usize, usize, Vec<u32>)>,
    writer: csv::Writer<std::fs::File>,
    rows: usize,
    buffer: Vec<f64>,
    values: Vec<Sample>,
}

impl Recorder {
    fn new(system: &System, out: &Path, chosen: Option<&[String]>) -> Result<Self> {
        let mut header = vec!["time".to_string()];
        let mut columns = Vec::new();
        match chosen {
            None => {
                for (ci, c) in system.components.iter().enumerate() {
                    for v in c.fmu.info.outputs().filter(|v| v.ty != VarType::String) {
                        header.push(format!("{}.{}", c.name, v.name));
                        columns.push((ci, v.vr, v.ty));
                    }
                }
            }
            Some(names) => {
                for n in names {
                    let (comp, var) = n
                        .split_once('.')
                        .with_context(|| format!("variable {n:?}: write component.variable"))?;
                    let ci = system
                        .components
                        .iter()
                        .position(|c| c.name == comp)
                        .with_context(|| format!("variable {n}: no component {comp}"))?;
                    let v = system.components[ci]
                        .fmu
                        .info
                        .variable(var)
                        .with_context(|| format!("variable {n}: {comp} has no variable {var}"))?;
                    if v.ty == VarType::String {
                        bail!("variable {n}: String variables are not recorded");
                    }
                    header.push(n.clone());
                    columns.push((ci, v.vr, v.ty));
                }
            }
        }
        if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("cannot create {}", dir.display()))?;
        }
        let mut writer = csv::Writer::from_path(out)
            .with_context(|| format!("cannot write {}", out.display()))?;
        writer.write_record(&header)?;
        let mut real_runs: Vec<(usize, usize, Vec<u32>)> = Vec::new();
        for (k, &(ci, vr, ty)) in columns.iter().enumerate() {
            if ty != VarType::Real {
                continue;
            }
            match real_runs.last_mut() {
                Some((c, first, vrs)) if *c == ci && *first + vrs.len() == k => vrs.push(vr),
                _ => real_runs.push((ci, k, vec![vr])),
            }
        }
        Ok(Recorder {
            columns,
            real_runs,
            writer,
            rows: 0,
            buffer: Vec::new(),
            values: Vec::new(),
        })
    }

    /// One row: the numbers go through ryu (shortest round-trip decimal, no allocation) field
    /// by field into the csv writer's own buffer; the values read back are bit-identical.
    fn record(&mut self, t: f64, instances: &mut [InstanceCS]) -> Result<()> {
        self.values.resize(self.columns.len(), Sample::Real(0.0));
        for (ci, first, vrs) in &self.real_runs {
            self.buffer.resize(vrs.len(), 0.0);
            instances[*ci]
                .get_real(vrs, &mut self.buffer)
                .map_err(|e| anyhow!("fmi2GetReal: {e}"))?;
            for (k, x) in self.buffer.iter().enumerate() {
                self.values[first + k] = Sample::Real(*x);
            }
        }
        for (k, &(ci, vr, ty)) in self.columns.iter().enumerate() {
            if ty != VarType::Real {
                self.values[k] = read(&mut instances[ci], ty, vr)?;
            }
        }
        let mut number = ryu::Buffer::new();
        let mut int = itoa::Buffer::new();
        self.writer.write_field(number.format(t))?;
        for v in &self.values {
            match *v {
                Sample::Real(x) => self.writer.write_field(number.format(x))?,
                Sample::Integer(x) => self.writer.write_field(int.format(x))?,
                Sample::Boolean(x) => self.writer.write_field(if x { "1" } else { "0" })?,
            }
        }
        self.writer.write_record(None::<&[u8]>)?;
        self.rows += 1;
        Ok(())
    }
}

/// Runs `system` and writes the results to `out` and the FMUs' messages to `out` with the
/// extension `.log` (fmu_log), also when the run fails: the error then ends with the first
/// messages and the file's name.
pub fn run(system: &System, opts: &RunOptions, out: &Path) -> Result<RunReport> {
    crate::fmu_log::Messages::take(); // anything logged before this run is not its business
    let result = run_collecting(system, opts, out);
    let mut messages = crate::fmu_log::Messages::take();
    let log_path = crate::fmu_log::log_path(out);
    if let Some(dir) = log_path.parent().filter(|d| !d.as_os_str().is_empty()) {
        let _ = std::fs::create_dir_all(dir);
    }
    let written = messages.write(&log_path);
    match result {
        Ok(mut report) => {
            written.with_context(|| format!("cannot write {}", log_path.display()))?;
            report.messages = messages;
            Ok(report)
        }
        Err(e) if messages.messages.is_empty() => Err(e),
        Err(e) => Err(e.context(messages.summary())),
    }
}

fn run_collecting(system: &System, opts: &RunOptions, out: &Path) -> Result<RunReport> {
    let steps =
        crate::limits::step_count(opts.start, opts.stop, opts.step, opts.max_steps)? as usize;
    if let Some(f) = opts.realtime {
        crate::limits::check_realtime(f)?;
    }
    let mut instances = Vec::with_capacity(system.components.len());
    for c in &system.components {
        instances.push(c.fmu.instantiate(&c.name)?);
    }
    for (c, inst) in system.components.iter().zip(instances.iter_mut()) {
        Common::setup_experiment(inst, None, opts.start, None)
            .map_err(|e| anyhow!("{}: fmi2SetupExperiment: {e}", c.name))?;
        for (v, value, at) in &c.parameters {
            let s = match value {
                Value::Real(x) => Sample::Real(*x),
                Value::Integer(x) => Sample::Integer(*x),
                Value::Boolean(x) => Sample::Boolean(*x),
                Value::String(text) => {
                    let c_text = std::ffi::CString::new(text.as_str()).map_err(|_| {
                        anyhow!(
                            "{}: parameter {} from {at}: the text holds a NUL byte",
                            c.name,
                            v.name
                        )
                    })?;
                    inst.set_string(&[v.vr], &[c_text]).map_err(|e| {
                        anyhow!(
                            "{}: parameter {} from {at}: fmi2SetString: {e}",
                            c.name,
                            v.name
                        )
                    })?;
                    continue;
                }
            };
            write(inst, v.vr, s)
                .with_context(|| format!("{}: parameter {} from {at}", c.name, v.name))?;
        }
    }
    for (c, inst) in system.components.iter().zip(instances.iter_mut()) {
        Common::enter_initialization_mode(inst).map_err(|e| {
            anyhow!(
                "{}: fmi2EnterInitializationMode: {e} (see the FMU's messages)",
                c.name
            )
        })?;
    }
    // Initial values of the inputs, in dependency order, before the FMUs leave initialisation.
    propagate(&mut instances, &system.links, Ordering::GaussSeidel).context("initialisation")?;
    for (c, inst) in system.components.iter().zip(instances.iter_mut()) {
        Common::exit_initialization_mode(inst).map_err(|e| {
            anyhow!(
                "{}: fmi2ExitInitializationMode: {e} (see the FMU's messages)",
                c.name
            )
        })?;
    }
    let mut rec = Recorder::new(system, out, opts.variables.as_deref())?;
    let bar = if opts.progress {
        let b = indicatif::ProgressBar::new(steps as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let started = Instant::now();
    let mut step_times = StepTimes::default();
    let mut overruns = 0;
    let mut failure = None;
    for k in 0..=steps {
        let t = opts.start + k as f64 * opts.step;
        let t0 = Instant::now();
        if let Err(e) = propagate(&mut instances, &system.links, opts.ordering) {
            failure = Some(e.context(format!("t = {t}")));
            break;
        }
        rec.record(t, &mut instances)?;
        if k == steps {
            break;
        }
        for (c, inst) in system.components.iter().zip(instances.iter_mut()) {
            if let Err(e) = inst.do_step(t, opts.step, true) {
                failure = Some(anyhow!(
                    "{}: fmi2DoStep at t = {t} returned {e}; the run stopped, the results up to t = {t} are written",
                    c.name
                ));
                break;
            }
        }
        if failure.is_some() {
            break;
        }
        step_times.add(t0.elapsed());
        if let Some(b) = &bar {
            b.inc(1);
        }
        if let Some(f) = opts.realtime {
            // f is inside limits::REALTIME_RANGE, so this is finite and >= 0
            let due = Duration::try_from_secs_f64((k + 1) as f64 * opts.step / f)
                .unwrap_or(Duration::MAX);
            let now = started.elapsed();
            if now > due {
                overruns += 1;
            } else {
                std::thread::sleep(due - now);
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    rec.writer.flush().context("writing the results")?;
    for (c, inst) in system.components.iter().zip(instances.iter_mut()) {
        if failure.is_none() {
            Common::terminate(inst).map_err(|e| anyhow!("{}: fmi2Terminate: {e}", c.name))?;
        }
    }
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(RunReport {
        steps,
        rows: rec.rows,
        wall: started.elapsed(),
        step_time_max: step_times.max,
        step_time_mean: step_times.mean(),
        step_time_p99: step_times.quantile(0.99),
        overruns,
        messages: Default::default(),
    })
}
