//! The co-simulation master: fixed communication step, Gauss-Seidel propagation along the
//! feedthrough order (default) or Jacobi, initialisation in dependency order, CSV results,
//! optional real-time pacing with overrun and step-time statistics. An FMU that returns Error
//! or Discard stops the run; everything recorded until then is written.

use crate::model_info::VarType;
use crate::recording::{Output, Recorder, Table};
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
#[derive(Clone, Copy, Debug)]
pub(crate) enum Sample {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// An FMI Boolean read as an int: fmi2True is 1 and fmi2False 0 (FMI 2.0.4 section 2.1.2);
/// any other non-zero value an FMU returns is read as true, as C would. The one decoding of
/// both the recorded Booleans and the Boolean links.
fn fmi_true(x: i32) -> bool {
    x != 0
}

pub(crate) fn read(inst: &mut InstanceCS, ty: VarType, vr: u32) -> Result<Sample> {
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
            Sample::Boolean(fmi_true(v[0]))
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

/// Consecutive links (in propagation order) from one component to another of one type: one
/// get and one set call for all of them. Resolved once per run.
struct Batch {
    from: usize,
    to: usize,
    ty: VarType,
    from_vrs: Vec<u32>,
    to_vrs: Vec<u32>,
    label: String,
}

fn batches(links: &[Link]) -> Vec<Batch> {
    let mut out: Vec<Batch> = Vec::new();
    for l in links {
        match out.last_mut() {
            Some(b) if b.from == l.from.0 && b.to == l.to.0 && b.ty == l.ty => {
                b.from_vrs.push(l.from.1);
                b.to_vrs.push(l.to.1);
                b.label.push_str(", ");
                b.label.push_str(&l.label);
            }
            _ => out.push(Batch {
                from: l.from.0,
                to: l.to.0,
                ty: l.ty,
                from_vrs: vec![l.from.1],
                to_vrs: vec![l.to.1],
                label: l.label.clone(),
            }),
        }
    }
    out
}

/// The values of one batch in transit.
#[derive(Default)]
struct Transit {
    reals: Vec<f64>,
    ints: Vec<i32>,
}

fn get_batch(instances: &mut [InstanceCS], b: &Batch, v: &mut Transit) -> Result<()> {
    let inst = &mut instances[b.from];
    match b.ty {
        VarType::Real => {
            v.reals.resize(b.from_vrs.len(), 0.0);
            inst.get_real(&b.from_vrs, &mut v.reals)
                .map_err(|e| anyhow!("fmi2GetReal: {e}"))?;
        }
        VarType::Integer => {
            v.ints.resize(b.from_vrs.len(), 0);
            inst.get_integer(&b.from_vrs, &mut v.ints)
                .map_err(|e| anyhow!("fmi2GetInteger: {e}"))?;
        }
        VarType::Boolean => {
            v.ints.resize(b.from_vrs.len(), 0);
            inst.get_boolean(&b.from_vrs, &mut v.ints)
                .map_err(|e| anyhow!("fmi2GetBoolean: {e}"))?;
            // pass on fmi2True / fmi2False, whatever non-zero int the source used
            v.ints.iter_mut().for_each(|x| *x = i32::from(fmi_true(*x)));
        }
        VarType::String => bail!("String connections are not supported"),
    }
    Ok(())
}

fn set_batch(instances: &mut [InstanceCS], b: &Batch, v: &Transit) -> Result<()> {
    let inst = &mut instances[b.to];
    match b.ty {
        VarType::Real => inst
            .set_real(&b.to_vrs, &v.reals)
            .map_err(|e| anyhow!("fmi2SetReal: {e}")),
        VarType::Integer => inst
            .set_integer(&b.to_vrs, &v.ints)
            .map_err(|e| anyhow!("fmi2SetInteger: {e}")),
        VarType::Boolean => inst
            .set_boolean(&b.to_vrs, &v.ints)
            .map_err(|e| anyhow!("fmi2SetBoolean: {e}")),
        VarType::String => bail!("String connections are not supported"),
    }
    .map(|_| ())
}

/// The links of a system resolved into batches, with the buffers they travel in: no
/// allocation per step.
struct Propagation {
    batches: Vec<Batch>,
    transit: Vec<Transit>,
}

impl Propagation {
    fn new(links: &[Link]) -> Self {
        let batches = batches(links);
        let transit = batches.iter().map(|_| Transit::default()).collect();
        Propagation { batches, transit }
    }

    fn run(&mut self, instances: &mut [InstanceCS], ordering: Ordering) -> Result<()> {
        match ordering {
            Ordering::GaussSeidel => {
                for (b, v) in self.batches.iter().zip(&mut self.transit) {
                    get_batch(instances, b, v).with_context(|| b.label.clone())?;
                    set_batch(instances, b, v).with_context(|| b.label.clone())?;
                }
            }
            Ordering::Jacobi => {
                for (b, v) in self.batches.iter().zip(&mut self.transit) {
                    get_batch(instances, b, v).with_context(|| b.label.clone())?;
                }
                for (b, v) in self.batches.iter().zip(&self.transit) {
                    set_batch(instances, b, v).with_context(|| b.label.clone())?;
                }
            }
        }
        Ok(())
    }
}

/// FMU instances kept between runs of one system (a sweep's cases): the first run
/// instantiates them, later runs call fmi2Reset instead; a failed run drops them.
#[derive(Default)]
pub struct InstancePool {
    instances: Vec<InstanceCS>,
}

impl InstancePool {
    /// Instances held (0 before the first run or after a failed one).
    pub fn len(&self) -> usize {
        self.instances.len()
    }

    pub fn is_empty(&self) -> bool {
        self.instances.is_empty()
    }
}

/// Runs `system` and writes the results to `out` (CSV, or Parquet for a `.parquet` name;
/// recording.rs) and the FMUs' messages to `out` with the extension `.log` (fmu_log), also
/// when the run fails: the error then ends with the first messages and the file's name.
pub fn run(system: &System, opts: &RunOptions, out: &Path) -> Result<RunReport> {
    run_to(
        system,
        opts,
        &Output::File(out.to_path_buf()),
        &mut InstancePool::default(),
    )
    .map(|(report, _)| report)
}

/// `run` into any `Output`, with instances from `pool` (reset) or new ones (kept in the
/// pool afterwards). An in-memory run returns its table and writes no log; its messages are
/// in the report (and in the error, if it fails).
pub fn run_to(
    system: &System,
    opts: &RunOptions,
    out: &Output,
    pool: &mut InstancePool,
) -> Result<(RunReport, Option<Table>)> {
    crate::fmu_log::Messages::take(); // anything logged before this run is not its business
    let result = run_collecting(system, opts, out, pool);
    if result.is_err() {
        // an instance that failed may be in the error state; the next run starts afresh
        pool.instances.clear();
    }
    let mut messages = crate::fmu_log::Messages::take();
    let written = match out.log_path() {
        Some(log_path) => {
            if let Some(dir) = log_path.parent().filter(|d| !d.as_os_str().is_empty()) {
                let _ = std::fs::create_dir_all(dir);
            }
            messages
                .write(&log_path)
                .with_context(|| format!("cannot write {}", log_path.display()))
        }
        None => Ok(()),
    };
    match result {
        Ok((mut report, table)) => {
            written?;
            report.messages = messages;
            Ok((report, table))
        }
        Err(e) if messages.messages.is_empty() => Err(e),
        Err(e) => Err(e.context(messages.summary())),
    }
}

/// The pool's instances reset, or new ones for every component.
fn instances_for<'p>(
    system: &System,
    pool: &'p mut InstancePool,
) -> Result<&'p mut Vec<InstanceCS>> {
    if pool.instances.len() == system.components.len() {
        for (c, inst) in system.components.iter().zip(pool.instances.iter_mut()) {
            Common::reset(inst).map_err(|e| anyhow!("{}: fmi2Reset: {e}", c.name))?;
        }
    } else {
        pool.instances.clear();
        for c in &system.components {
            pool.instances.push(c.fmu.instantiate(&c.name)?);
        }
    }
    Ok(&mut pool.instances)
}

fn run_collecting(
    system: &System,
    opts: &RunOptions,
    out: &Output,
    pool: &mut InstancePool,
) -> Result<(RunReport, Option<Table>)> {
    let steps =
        crate::limits::step_count(opts.start, opts.stop, opts.step, opts.max_steps)? as usize;
    if let Some(f) = opts.realtime {
        crate::limits::check_realtime(f)?;
    }
    let instances = instances_for(system, pool)?;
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
    let mut propagation = Propagation::new(&system.links);
    propagation
        .run(instances, Ordering::GaussSeidel)
        .context("initialisation")?;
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
        if let Err(e) = propagation.run(instances, opts.ordering) {
            failure = Some(e.context(format!("t = {t}")));
            break;
        }
        if let Err(e) = rec.record(t, instances) {
            failure = Some(e.context(format!("recording at t = {t}")));
            break;
        }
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
    let rows = rec.rows();
    let table = rec.finish()?;
    for (c, inst) in system.components.iter().zip(instances.iter_mut()) {
        if failure.is_none() {
            Common::terminate(inst).map_err(|e| anyhow!("{}: fmi2Terminate: {e}", c.name))?;
        }
    }
    if let Some(e) = failure {
        return Err(e);
    }
    Ok((
        RunReport {
            steps,
            rows,
            wall: started.elapsed(),
            step_time_max: step_times.max,
            step_time_mean: step_times.mean(),
            step_time_p99: step_times.quantile(0.99),
            overruns,
            messages: Default::default(),
        },
        table,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn us(x: f64) -> Duration {
        Duration::from_secs_f64(x * 1e-6)
    }

    fn link(from: (usize, u32), to: (usize, u32), ty: VarType, label: &str) -> Link {
        Link {
            from,
            to,
            ty,
            label: label.into(),
        }
    }

    /// Links merge into one batch exactly when they are consecutive and share the source
    /// component, the target component and the type; order and labels are kept.
    #[test]
    fn consecutive_links_of_one_pair_and_type_share_a_batch() {
        let links = [
            link((0, 1), (1, 10), VarType::Real, "a"),
            link((0, 2), (1, 11), VarType::Real, "b"),
            link((0, 3), (1, 12), VarType::Integer, "c"),
            link((1, 5), (0, 1), VarType::Real, "d"),
            link((0, 6), (2, 7), VarType::Real, "e"),
            link((0, 4), (1, 13), VarType::Real, "f"),
            link((2, 8), (1, 14), VarType::Real, "g"),
        ];
        let got: Vec<_> = batches(&links)
            .into_iter()
            .map(|b| (b.from, b.to, b.ty, b.from_vrs, b.to_vrs, b.label))
            .collect();
        let want = vec![
            (
                0,
                1,
                VarType::Real,
                vec![1, 2],
                vec![10, 11],
                "a, b".to_string(),
            ),
            (0, 1, VarType::Integer, vec![3], vec![12], "c".into()),
            (1, 0, VarType::Real, vec![5], vec![1], "d".into()),
            (0, 2, VarType::Real, vec![6], vec![7], "e".into()),
            (0, 1, VarType::Real, vec![4], vec![13], "f".into()),
            (2, 1, VarType::Real, vec![8], vec![14], "g".into()),
        ];
        assert_eq!(got, want);
    }

    /// The statistics the real-time report prints, from durations whose count, mean, maximum
    /// and quantiles are known: 0.3, 1.3, ..., 99.3 us.
    #[test]
    fn step_time_statistics_are_the_count_mean_max_and_bucketed_quantiles() {
        let empty = StepTimes::default();
        assert_eq!(empty.mean(), Duration::ZERO);
        assert_eq!(empty.quantile(0.99), Duration::ZERO);

        let mut t = StepTimes::default();
        for k in 0..100 {
            t.add(us(k as f64 + 0.3));
        }
        assert_eq!(t.count, 100);
        assert_eq!(t.max, us(99.3));
        let mean = t.mean().as_secs_f64() * 1e6;
        assert!((mean - 49.8).abs() < 1e-6, "mean {mean} us, expected 49.8");
        // the 99th of 100 is 98.3 us, in the bucket [98, 99) us: its upper edge
        assert_eq!(t.quantile(0.99), Duration::from_micros(99));
        assert_eq!(t.quantile(0.5), Duration::from_micros(50));
        // the top quantile is capped by the maximum itself
        assert_eq!(t.quantile(1.0), us(99.3));

        // a step longer than the histogram lands in its last bucket; the maximum stays exact
        t.add(Duration::from_millis(500));
        assert_eq!(t.max, Duration::from_millis(500));
        assert_eq!(
            t.quantile(1.0),
            Duration::from_micros(STEP_TIME_BUCKETS as u64)
        );
        assert_eq!(t.quantile(0.5), Duration::from_micros(51));
    }
}
