//! What watches an execution, behind a trait: several observers at once, each told about the
//! run's start, every communication point (after the exchange and the manipulators), every
//! completed step and the run's end. An observer reads through a read-only [`View`]: what
//! changes a run is a manipulator's (manipulator.rs). The recorders (recorder.rs) are
//! observers; so are the step-time statistics, the real-time pacing and the progress bar here.

//!
//! An observer reads; it has no way to set a variable or step a slave:
//!
//! ```
//! use cosim_engine::{Observer, ObserverResult, Point};
//! struct Reads;
//! impl Observer for Reads {
//!     fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
//!         let mut x = [0.0];
//!         point.get_real(0, &[0], &mut x)?;
//!         Ok(())
//!     }
//! }
//! ```
//!
//! ```compile_fail
//! use cosim_engine::{Observer, ObserverResult, Point};
//! struct Meddles;
//! impl Observer for Meddles {
//!     fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
//!         point.set_real(0, &[0], &[1.0])?; // no such method on a read-only view
//!         Ok(())
//!     }
//! }
//! ```

use crate::view::View;
use std::any::Any;
use std::time::{Duration, Instant};

/// What an observer's call returns: any error (it becomes `Error::Observer`).
pub type ObserverResult = std::result::Result<(), Box<dyn std::error::Error + Send + Sync>>;

/// A communication point as observers see it: after the exchange, before the next step. It
/// reads the slaves as a [`View`] does (`point.get(&handle)`).
pub struct Point<'a, 'b> {
    /// Its time.
    pub time: f64,
    /// Steps taken so far (0 at the start time).
    pub steps: u64,
    /// The slaves, read-only.
    pub view: View<'a, 'b>,
}

impl<'a, 'b> std::ops::Deref for Point<'a, 'b> {
    type Target = View<'a, 'b>;
    fn deref(&self) -> &Self::Target {
        &self.view
    }
}

impl std::ops::DerefMut for Point<'_, '_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.view
    }
}

/// The start of a run, as observers see it.
#[derive(Clone, Copy, Debug)]
pub struct RunStart<'a> {
    /// The start time.
    pub time: f64,
    /// The communication step.
    pub step_size: f64,
    /// The algorithm's name.
    pub algorithm: &'a str,
}

/// A completed step.
#[derive(Clone, Copy, Debug)]
pub struct StepDone {
    /// Steps taken so far, this one included (1 for the first).
    pub steps: u64,
    /// The time it ended at.
    pub time: f64,
    /// Its length (the communication step).
    pub step_size: f64,
    /// Wall time the algorithm took for it (the FMUs' steps and the exchange after them;
    /// the observers not included).
    pub wall: Duration,
}

/// Watches an execution. Every method has an empty default; observers are called in the order
/// they were added, and an error stops the run like an FMU's.
pub trait Observer: Any + Send {
    /// The FMUs are initialised: the run starts.
    fn started(&mut self, run: &RunStart<'_>) -> ObserverResult {
        let _ = run;
        Ok(())
    }

    /// A communication point, after its exchange: the start time, then the end of every step.
    fn observe(&mut self, point: &mut Point<'_, '_>) -> ObserverResult {
        let _ = point;
        Ok(())
    }

    /// A step is complete (called after `observe` of the point it ended at).
    fn step_complete(&mut self, step: &StepDone) -> ObserverResult {
        let _ = step;
        Ok(())
    }

    /// The run ended: terminated, or stopped by a failure. Write out what was recorded.
    fn finished(&mut self) -> ObserverResult {
        Ok(())
    }
}

/// Step-time statistics in bounded memory, whatever the number of steps: count, sum, max and
/// a histogram of 1 us buckets up to 100 ms (longer steps in the last bucket), so the p99 has
/// a resolution of 1 us.
#[derive(Clone, Debug)]
pub struct StepTimes {
    count: u64,
    sum: Duration,
    max: Duration,
    buckets: Vec<u32>,
}

/// Buckets of `StepTimes` (1 us each).
pub const STEP_TIME_BUCKETS: usize = 100_000;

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
    /// Adds one duration.
    pub fn add(&mut self, d: Duration) {
        self.count += 1;
        self.sum += d;
        self.max = self.max.max(d);
        let us = (d.as_micros() as usize).min(STEP_TIME_BUCKETS - 1);
        self.buckets[us] = self.buckets[us].saturating_add(1);
    }

    /// How many were added.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The longest.
    pub fn max(&self) -> Duration {
        self.max
    }

    /// The mean (zero when empty).
    pub fn mean(&self) -> Duration {
        if self.count == 0 {
            Duration::ZERO
        } else {
            Duration::from_secs_f64(self.sum.as_secs_f64() / self.count as f64)
        }
    }

    /// The upper edge of the bucket holding the q-quantile (capped by the maximum).
    pub fn quantile(&self, q: f64) -> Duration {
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

impl Observer for StepTimes {
    fn step_complete(&mut self, step: &StepDone) -> ObserverResult {
        self.add(step.wall);
        Ok(())
    }
}

/// Real-time pacing: after each step, waits until `steps x h / factor` of wall time has
/// passed since the run started; a step that ends later is an overrun. Add it last, so that
/// the other observers' work counts against the step's budget and not after it.
#[derive(Debug)]
pub struct Pacing {
    factor: f64,
    started: Instant,
    overruns: u64,
}

impl Pacing {
    /// Pacing at `factor` simulated seconds per wall second (checked: `limits::REALTIME_RANGE`).
    pub fn new(factor: f64) -> crate::Result<Self> {
        Ok(Pacing {
            factor: crate::limits::check_realtime(factor)?,
            started: Instant::now(),
            overruns: 0,
        })
    }

    /// Steps that ended after their due time.
    pub fn overruns(&self) -> u64 {
        self.overruns
    }

    /// How long to wait after `steps` steps of `h` at wall time `now` since the start: None
    /// for an overrun.
    fn wait(&self, steps: u64, h: f64, now: Duration) -> Option<Duration> {
        // the factor is inside REALTIME_RANGE, so this is finite and >= 0
        let due =
            Duration::try_from_secs_f64(steps as f64 * h / self.factor).unwrap_or(Duration::MAX);
        if now > due { None } else { Some(due - now) }
    }
}

impl Observer for Pacing {
    fn started(&mut self, _run: &RunStart<'_>) -> ObserverResult {
        self.started = Instant::now();
        Ok(())
    }

    fn step_complete(&mut self, step: &StepDone) -> ObserverResult {
        match self.wait(step.steps, step.step_size, self.started.elapsed()) {
            None => self.overruns += 1,
            Some(d) => std::thread::sleep(d),
        }
        Ok(())
    }
}

/// A progress bar on stderr over a known number of steps.
pub struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    /// A bar for `steps` steps.
    pub fn new(steps: u64) -> Self {
        let bar = indicatif::ProgressBar::new(steps);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps {eta}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Progress { bar }
    }
}

impl Observer for Progress {
    fn step_complete(&mut self, _step: &StepDone) -> ObserverResult {
        self.bar.inc(1);
        Ok(())
    }

    fn finished(&mut self) -> ObserverResult {
        self.bar.finish_and_clear();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn us(x: f64) -> Duration {
        Duration::from_secs_f64(x * 1e-6)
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
        assert_eq!(t.count(), 100);
        assert_eq!(t.max(), us(99.3));
        let mean = t.mean().as_secs_f64() * 1e6;
        assert!((mean - 49.8).abs() < 1e-6, "mean {mean} us, expected 49.8");
        // the 99th of 100 is 98.3 us, in the bucket [98, 99) us: its upper edge
        assert_eq!(t.quantile(0.99), Duration::from_micros(99));
        assert_eq!(t.quantile(0.5), Duration::from_micros(50));
        // the top quantile is capped by the maximum itself
        assert_eq!(t.quantile(1.0), us(99.3));

        // a step longer than the histogram lands in its last bucket; the maximum stays exact
        t.add(Duration::from_millis(500));
        assert_eq!(t.max(), Duration::from_millis(500));
        assert_eq!(
            t.quantile(1.0),
            Duration::from_micros(STEP_TIME_BUCKETS as u64)
        );
        assert_eq!(t.quantile(0.5), Duration::from_micros(51));
    }

    /// Step k is due at k h / f after the start: before it the rest is waited, after it the
    /// step is an overrun.
    #[test]
    fn pacing_waits_until_each_steps_due_time() {
        let p = Pacing::new(2.0).unwrap();
        // 10 steps of 0.1 s at twice real time are due at 0.5 s
        assert_eq!(
            p.wait(10, 0.1, Duration::from_millis(200)),
            Some(Duration::from_millis(300))
        );
        assert_eq!(
            p.wait(10, 0.1, Duration::from_millis(500)),
            Some(Duration::ZERO)
        );
        assert_eq!(p.wait(10, 0.1, Duration::from_millis(501)), None);
        assert!(Pacing::new(0.0).is_err());
    }
}
