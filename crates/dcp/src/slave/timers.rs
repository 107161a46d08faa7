//! The slave's clock: when it is next due (`next_deadline`) and what the passing of time does
//! (`poll`): the held early request, the forgetting of a silent master, the heartbeat and
//! silence watchdogs, and the SRT tick.

use super::*;

impl Slave {
    /// When the slave must next be polled even if nothing arrives, at `now`. With nothing to
    /// watch (no master, or a master without heartbeat or silence limit) that is `IDLE_WAKE`
    /// from now: never a time in the past that would make a poll loop spin (an idle slave
    /// used to burn a core once its last contact was a second old).
    pub fn next_deadline(&self, now: Instant) -> Instant {
        let idle = now + IDLE_WAKE;
        let watch = if self.master.is_none() {
            idle
        } else if self.in_error() {
            self.last_contact + self.settings.forget_after
        } else {
            let beat = self.settings.heartbeat_timeout.map(|t| self.last_beat + t);
            let silence = self.settings.silence_timeout.map(|t| self.last_contact + t);
            match (beat, silence) {
                (Some(a), Some(b)) => a.min(b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => idle,
            }
        };
        let watch = match &self.early {
            Some(e) => watch.min(e.3 + REORDER_HOLD),
            None => watch,
        };
        // the slave's own clock ticks in SRT and HRT only: an NRT step is the master's, and
        // the tick STC_run set would stay in the past (a poll loop spinning between steps)
        match self.next_tick {
            Some(t) if self.state == State::Running && self.op_mode != OpMode::Nrt => t.min(watch),
            _ => watch,
        }
    }

    /// The passing of time: the heartbeat monitor, the silence watchdog, forgetting a master
    /// that left, and, in SRT, the slave's clock.
    pub fn poll(&mut self, now: Instant, out: &mut Outbox) -> Option<Event> {
        if let Some(e) = self.serve_early(now, out, &mut |_| false) {
            return Some(e);
        }
        if let Some((seq, _, from, since)) = &self.early
            && now.saturating_duration_since(*since) >= REORDER_HOLD
        {
            // the request before it never came: the gap is refused as it would have been
            let answer = nack(self.id, *seq, self.next_seq, ErrorCode::InvalidSequenceId);
            self.counters.refused += 1;
            out.push(*from, &answer);
            self.early = None;
        }
        if self.master.is_some() {
            let silent = now.saturating_duration_since(self.last_contact);
            if self.in_error() {
                if silent > self.settings.forget_after {
                    // forgotten: a restarted master may register again
                    self.master = None;
                    self.id = 0;
                    self.state = State::Alive;
                    self.reset_run();
                    self.last_contact = now;
                    return Some(Event::Reset);
                }
            } else {
                let unbeaten = now.saturating_duration_since(self.last_beat);
                let fault = if let Some(limit) = self
                    .settings
                    .heartbeat_timeout
                    .filter(|&limit| unbeaten > limit)
                {
                    Some((
                        unbeaten,
                        format!(
                            "no heartbeat (INF_state) from the master for {:.1} ms (limit {:.1} ms): safe state",
                            unbeaten.as_secs_f64() * 1e3,
                            limit.as_secs_f64() * 1e3
                        ),
                    ))
                } else {
                    self.settings
                        .silence_timeout
                        .filter(|&limit| silent > limit)
                        .map(|limit| {
                            (
                                silent,
                                format!(
                                    "master silent for {:.1} ms (limit {:.1} ms): safe state",
                                    silent.as_secs_f64() * 1e3,
                                    limit.as_secs_f64() * 1e3
                                ),
                            )
                        })
                };
                if let Some((measured, cause)) = fault {
                    self.last_silence = Some(measured);
                    self.last_contact = now;
                    return self.trip(ErrorCode::ProtocolErrorHeartbeatMissed, cause, out);
                }
            }
        }
        if self.state == State::Running
            && self.op_mode != OpMode::Nrt
            && let (Some(tick), Some(period)) = (self.next_tick, self.tick_period())
            && now >= tick
        {
            // serve every tick that is due as one step of several ticks
            let mut steps = 0u32;
            let mut t = tick;
            while t <= now && steps < 1_000_000 {
                t += period;
                steps += 1;
            }
            self.counters.missed_ticks += u64::from(steps - 1);
            self.next_tick = Some(t);
            let base = self.run_steps();
            return Some(Event::Step {
                steps: base * steps,
            });
        }
        None
    }

    /// Ticks per run step (the smallest CFG_steps of the outputs).
    pub(super) fn run_steps(&self) -> u32 {
        self.config
            .steps
            .values()
            .copied()
            .min()
            .unwrap_or(1)
            .max(1)
    }

    pub(super) fn tick_period(&self) -> Option<Duration> {
        let (n, d) = self.config.time_res?;
        Some(Duration::from_secs_f64(
            f64::from(n) / f64::from(d) * f64::from(self.run_steps()),
        ))
    }
}
