//! Real-time details std does not offer, through libc (Linux):
//! - `Ticker`: a periodic clock on CLOCK_MONOTONIC that sleeps to absolute deadlines
//!   (clock_nanosleep with TIMER_ABSTIME), so that the period does not drift by the time the
//!   work takes, and counts the deadlines it missed;
//! - `try_realtime`: mlockall (no page faults in the loop) and SCHED_FIFO, each attempted and
//!   reported; without the privilege (CAP_IPC_LOCK, CAP_SYS_NICE or an rtprio limit) the
//!   report says why, and the program runs on as an ordinary process.

use std::time::Duration;

const NANOS: i64 = 1_000_000_000;

fn now() -> libc::timespec {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec to a valid pointer; CLOCK_MONOTONIC exists on
    // every Linux.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts
}

// tv_nsec is a c_long: i64 here, i32 on 32-bit targets, hence the casts
#[allow(clippy::unnecessary_cast)]
fn add(ts: libc::timespec, d: Duration) -> libc::timespec {
    let total = ts.tv_nsec as i64 + d.subsec_nanos() as i64;
    libc::timespec {
        tv_sec: ts.tv_sec + d.as_secs() as libc::time_t + (total / NANOS) as libc::time_t,
        tv_nsec: (total % NANOS) as _,
    }
}

fn later(a: &libc::timespec, b: &libc::timespec) -> bool {
    (a.tv_sec, a.tv_nsec) > (b.tv_sec, b.tv_nsec)
}

/// A periodic clock with absolute deadlines.
pub struct Ticker {
    period: Duration,
    next: libc::timespec,
    missed: u64,
}

impl Ticker {
    /// The first deadline is one period from now.
    pub fn new(period: Duration) -> Ticker {
        Ticker {
            period,
            next: add(now(), period),
            missed: 0,
        }
    }

    /// Sleeps until the next deadline (returns at once if it has passed: a missed deadline,
    /// counted; the following deadlines keep the original phase). Interruptions by signals
    /// sleep again toward the same deadline, so the wait is bounded by it.
    pub fn wait(&mut self) {
        let deadline = self.next;
        if later(&now(), &deadline) {
            self.missed += 1;
        } else {
            loop {
                // SAFETY: `deadline` is a valid timespec; the remaining-time pointer may be
                // NULL with TIMER_ABSTIME.
                let rc = unsafe {
                    libc::clock_nanosleep(
                        libc::CLOCK_MONOTONIC,
                        libc::TIMER_ABSTIME,
                        &deadline,
                        std::ptr::null_mut(),
                    )
                };
                if rc != libc::EINTR {
                    break;
                }
            }
        }
        self.next = add(deadline, self.period);
        // after a long stall, skip whole periods instead of racing to catch up
        let t = now();
        while later(&t, &self.next) {
            self.next = add(self.next, self.period);
            self.missed += 1;
        }
    }

    pub fn missed(&self) -> u64 {
        self.missed
    }
}

/// What `try_realtime` achieved.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RealtimeReport {
    pub memory_locked: Result<(), String>,
    pub fifo_priority: Result<i32, String>,
}

impl std::fmt::Display for RealtimeReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.memory_locked {
            Ok(()) => write!(f, "memory locked (mlockall)")?,
            Err(e) => write!(f, "memory not locked: {e}")?,
        }
        match &self.fifo_priority {
            Ok(p) => write!(f, "; SCHED_FIFO priority {p}"),
            Err(e) => write!(f, "; not SCHED_FIFO: {e}"),
        }
    }
}

fn errno_text() -> String {
    std::io::Error::last_os_error().to_string()
}

/// Locks the process's memory and asks for SCHED_FIFO at `priority` (1..=99), reporting
/// each result.
pub fn try_realtime(priority: i32) -> RealtimeReport {
    // SAFETY: mlockall takes flags only.
    let locked = if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
        Ok(())
    } else {
        Err(errno_text())
    };
    let param = libc::sched_param {
        sched_priority: priority,
    };
    // SAFETY: pid 0 is the calling thread's process; `param` is a valid sched_param.
    let fifo = if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
        Ok(priority)
    } else {
        Err(errno_text())
    };
    RealtimeReport {
        memory_locked: locked,
        fifo_priority: fifo,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    #[test]
    fn the_ticker_keeps_its_phase_and_counts_missed_deadlines() {
        let mut t = Ticker::new(Duration::from_millis(2));
        let t0 = Instant::now();
        for _ in 0..10 {
            t.wait();
        }
        // ten periods of 2 ms from the start, not ten sleeps of 2 ms after work
        assert!(
            t0.elapsed() >= Duration::from_millis(19),
            "{:?}",
            t0.elapsed()
        );
        let before = t.missed();
        std::thread::sleep(Duration::from_millis(10));
        t.wait();
        assert!(
            t.missed() >= before + 4,
            "a 10 ms stall misses 4+ deadlines of 2 ms"
        );
    }

    #[test]
    fn realtime_is_attempted_and_reported() {
        let r = try_realtime(10);
        // either outcome is fine; the report must say which
        let text = r.to_string();
        assert!(
            text.contains("mlockall") || text.contains("not locked"),
            "{text}"
        );
        assert!(text.contains("SCHED_FIFO"), "{text}");
    }
}
