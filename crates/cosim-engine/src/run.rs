//! A whole run in one call, as the command line makes it: an execution with a recorder, the
//! step-time statistics, a progress bar and real-time pacing if asked, from the start to the
//! stop time; the FMUs' messages written beside the results, also when the run fails.

use crate::algorithm::AlgorithmKind;
use crate::execution::Execution;
use crate::messages::{Forward, Messages};
use crate::observer::{Pacing, Progress, StepTimes};
use crate::recorder::{Output, Recorder, Table};
use crate::system::System;
use crate::{Error, Result};
use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Start time (s).
    pub start: f64,
    /// Stop time (s).
    pub stop: f64,
    /// Communication step (s).
    pub step: f64,
    /// The algorithm.
    pub algorithm: AlgorithmKind,
    /// Real-time factor: simulated seconds per wall second (1.0 = real time).
    pub realtime: Option<f64>,
    /// A progress bar on stderr.
    pub progress: bool,
    /// Recorded variables as component.variable; None: every output.
    pub variables: Option<Vec<String>>,
    /// Most communication steps a run may take (checked before the run starts).
    pub max_steps: u64,
    /// Where the FMUs' messages go as they arrive, besides the report (and the log file).
    pub forward: Forward,
}

impl Default for RunOptions {
    /// 0 to 1 s at 2 ms, propagating, every output, no pacing, no bar.
    fn default() -> Self {
        RunOptions {
            start: 0.0,
            stop: 1.0,
            step: 0.002,
            algorithm: AlgorithmKind::default(),
            realtime: None,
            progress: false,
            variables: None,
            max_steps: crate::limits::DEFAULT_MAX_STEPS,
            forward: Forward::Nowhere,
        }
    }
}

/// What a run measured.
#[derive(Debug, Default)]
pub struct RunReport {
    /// Communication steps taken.
    pub steps: usize,
    /// A component ended the simulation before the stop time (the run is complete to that
    /// time, not failed).
    pub ended: Option<crate::Ended>,
    /// Rows recorded.
    pub rows: usize,
    /// The algorithm's name.
    pub algorithm: String,
    /// Wall time of the stepping (initialisation excluded).
    pub wall: Duration,
    /// The longest step.
    pub step_time_max: Duration,
    /// The mean step.
    pub step_time_mean: Duration,
    /// The 99th percentile of the steps (1 us resolution).
    pub step_time_p99: Duration,
    /// Steps that ended after their real-time due time.
    pub overruns: usize,
    /// What the FMUs logged, and the file it was written to.
    pub messages: Messages,
}

/// Runs `system` and writes the results to `out` (CSV, or Parquet for a `.parquet` name)
/// and the FMUs' messages to `out` with the extension `.log`, also when the run fails: the
/// error then ends with the first messages and the file's name.
pub fn run(system: impl Into<Arc<System>>, opts: &RunOptions, out: &Path) -> Result<RunReport> {
    let mut exec = Execution::new(system, opts.step)?;
    run_on(&mut exec, opts, &Output::File(out.to_path_buf())).map(|(report, _)| report)
}

/// `run` on an execution that may have run before (it is reset first: a sweep's cases reuse
/// their instances), into any `Output`. An in-memory run returns its table and writes no log;
/// its messages are in the report (and in the error, if it fails).
pub fn run_on(
    exec: &mut Execution,
    opts: &RunOptions,
    out: &Output,
) -> Result<(RunReport, Option<Table>)> {
    let _ = exec.take_messages(); // what was logged before this run is not its business
    let result = run_collecting(exec, opts, out);
    let mut messages = exec.take_messages();
    let written = match out.log_path() {
        Some(log_path) => {
            if let Some(dir) = log_path.parent().filter(|d| !d.as_os_str().is_empty()) {
                let _ = std::fs::create_dir_all(dir);
            }
            messages
                .write(&log_path)
                .map_err(|e| Error::Observer(format!("cannot write {}: {e}", log_path.display())))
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
        Err(e) => Err(e.with_appendix(&messages.summary())),
    }
}

fn run_collecting(
    exec: &mut Execution,
    opts: &RunOptions,
    out: &Output,
) -> Result<(RunReport, Option<Table>)> {
    let steps = crate::limits::step_count(opts.start, opts.stop, opts.step, opts.max_steps)?;
    if let Some(f) = opts.realtime {
        crate::limits::check_realtime(f)?;
    }
    // an execution that ran (or failed) is reset; a fresh one keeps its parameters
    if exec.is_running() {
        exec.terminate()?;
    }
    if !exec.is_instantiated() {
        exec.reset()?;
    }
    exec.set_start(opts.start)?;
    exec.set_step_size(opts.step)?;
    exec.set_algorithm(opts.algorithm.build())?;
    exec.forward_messages(opts.forward);
    let recorder = exec.add_observer(Recorder::new(
        exec.system(),
        out,
        opts.variables.as_deref(),
    )?);
    let times = exec.add_observer(StepTimes::default());
    if opts.progress {
        exec.add_observer(Progress::new(steps));
    }
    let pacing = match opts.realtime {
        Some(f) => Some(exec.add_observer(Pacing::new(f)?)),
        None => None,
    };
    exec.initialize()?;
    let started = Instant::now();
    exec.simulate_until(opts.stop, opts.max_steps)?;
    let wall = started.elapsed();
    let ended = exec.ended().cloned();
    let steps = exec.steps();
    exec.terminate()?;
    let rows = exec
        .observer::<Recorder>(recorder)
        .map_or(0, Recorder::rows);
    let overruns = pacing
        .and_then(|id| exec.observer::<Pacing>(id))
        .map_or(0, |p| p.overruns() as usize);
    let t = exec.remove_observer::<StepTimes>(times).unwrap_or_default();
    let table = exec
        .remove_observer::<Recorder>(recorder)
        .and_then(Recorder::into_table);
    Ok((
        RunReport {
            steps: steps as usize,
            ended,
            rows,
            algorithm: exec.algorithm().to_string(),
            wall,
            step_time_max: t.max(),
            step_time_mean: t.mean(),
            step_time_p99: t.quantile(0.99),
            overruns,
            messages: Messages::default(),
        },
        table,
    ))
}
