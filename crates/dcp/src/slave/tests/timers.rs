//! Unit tests of the watchdogs, the SRT tick and when the slave is due.

use super::*;

#[test]
fn a_slave_with_nothing_to_watch_is_never_due_in_the_past() {
    // no master, a minute after the last contact: due IDLE_WAKE from now, not a minute ago
    // (a deadline in the past made the socket loop spin at 100 % of a core)
    let t0 = Instant::now();
    let s = Slave::new(SlaveSettings::new(desc(), 9), t0);
    let later = t0 + Duration::from_secs(60);
    assert_eq!(s.next_deadline(later), later + IDLE_WAKE);
    // a registered master with neither heartbeat nor silence limit: the same
    let mut settings = SlaveSettings::new(desc(), 9);
    settings.heartbeat_timeout = None;
    settings.silence_timeout = None;
    let (s, _) = registered_with_settings(settings, t0, OpMode::Nrt);
    assert_eq!(s.master(), Some(MASTER));
    assert_eq!(s.next_deadline(later), later + IDLE_WAKE);
}

#[test]
fn the_watchdog_measures_the_silence_and_fail_enters_the_error_state() {
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    assert_eq!(
        s.poll(t0 + Duration::from_millis(100), &mut out),
        None,
        "not yet"
    );
    let ev = s.poll(t0 + Duration::from_millis(130), &mut out);
    assert!(matches!(
        ev,
        Some(Event::Fault {
            code: ErrorCode::ProtocolErrorHeartbeatMissed,
            ..
        })
    ));
    assert_eq!(s.last_silence(), Some(Duration::from_millis(130)));
    assert_eq!(s.state(), State::ErrorResolved);

    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    s.fail(ErrorCode::InvalidPayload, &mut out);
    assert_eq!(s.state(), State::ErrorResolved);
    let inf = Pdu::InfError {
        pdu_seq_id: 1,
        receiver: 0,
    };
    out.datagrams.clear();
    s.handle(&inf.encode(), MASTER, t0, &mut out);
    let reply = Pdu::decode(&out.datagrams[0].1).unwrap();
    assert_eq!(
        reply,
        Pdu::RspErrorAck {
            resp_seq_id: 1,
            sender: 0,
            error_code: ErrorCode::InvalidPayload as u16
        }
    );
}

#[test]
fn srt_ticks_on_the_slaves_clock_and_counts_missed_deadlines() {
    use crate::pdu::Ipv4Endpoint;
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Srt);
    let mut seq = 1u16;
    let mut send = |s: &mut Slave, out: &mut Outbox, p: &dyn Fn(u16, u8) -> Pdu, at: Instant| {
        out.datagrams.clear();
        let ev = s.handle(&p(seq, s.state() as u8).encode(), MASTER, at, out);
        let reply = Pdu::decode(&out.datagrams[0].1).unwrap();
        assert_eq!(
            reply,
            Pdu::RspAck {
                resp_seq_id: seq,
                sender: 0
            },
            "request {seq}"
        );
        seq += 1;
        ev
    };
    let target = Ipv4Endpoint::new(0, MASTER);
    send(
        &mut s,
        &mut out,
        &|q, _| Pdu::CfgTimeRes {
            pdu_seq_id: q,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        },
        t0,
    );
    send(
        &mut s,
        &mut out,
        &|q, _| Pdu::CfgOutput {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 1,
            pos: 0,
            source_vr: 2,
        },
        t0,
    );
    send(
        &mut s,
        &mut out,
        &|q, _| Pdu::CfgSteps {
            pdu_seq_id: q,
            receiver: 0,
            steps: 2,
            data_id: 1,
        },
        t0,
    );
    send(
        &mut s,
        &mut out,
        &|q, _| Pdu::CfgScope {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 1,
            scope: 0,
        },
        t0,
    );
    send(
        &mut s,
        &mut out,
        &|q, _| Pdu::CfgTargetNetworkInformation {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 1,
            endpoint: target,
        },
        t0,
    );
    send(
        &mut s,
        &mut out,
        &|q, st| Pdu::StcPrepare {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        },
        t0,
    );
    assert_eq!(s.state(), State::Prepared);
    let ev = send(
        &mut s,
        &mut out,
        &|q, st| Pdu::StcConfigure {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        },
        t0,
    );
    assert_eq!(ev, Some(Event::Configure));
    send(
        &mut s,
        &mut out,
        &|q, st| Pdu::StcRun {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
            time: 0,
        },
        t0,
    );
    assert_eq!(s.state(), State::Synchronized);
    let ev = send(
        &mut s,
        &mut out,
        &|q, st| Pdu::StcRun {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
            time: 0,
        },
        t0,
    );
    assert_eq!((ev, s.state()), (Some(Event::Running), State::Running));
    // ticks of 1 ms, 2 per step: the first step is due 2 ms after STC_run
    let ms = |x: u64| t0 + Duration::from_micros(x);
    assert_eq!(
        s.next_deadline(t0),
        ms(2_000),
        "the next tick, before the watchdog"
    );
    assert_eq!(s.poll(ms(1_900), &mut out), None);
    assert_eq!(s.poll(ms(2_000), &mut out), Some(Event::Step { steps: 2 }));
    // the application answers: in SRT the outputs leave at once, to the configured target
    out.datagrams.clear();
    s.set_output(2, 0.25);
    s.step_done(&mut out);
    assert_eq!(out.datagrams.len(), 1);
    assert_eq!(out.datagrams[0].0, MASTER);
    assert!(matches!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::DatInputOutput { data_id: 1, .. }
    ));
    // served late, at 9 ms: the steps due at 4, 6 and 8 ms are one step of 6 ticks, and
    // two deadlines count as missed; the next is at 10 ms
    let ev = s.poll(ms(9_000), &mut out);
    assert_eq!(ev, Some(Event::Step { steps: 6 }));
    assert_eq!(s.counters().missed_ticks, 2);
    assert_eq!(s.next_deadline(ms(9_000)), ms(10_000));
}

#[test]
fn only_inf_state_holds_the_heartbeat_and_a_fault_keeps_the_master_registered() {
    let (mut s, mut out) = registered(Instant::now(), OpMode::Nrt);
    let t0 = s.last_beat;
    // desc(): heartbeat 1/10 s. Requests other than INF_state keep coming: the monitor
    // trips all the same at 100 ms
    let mut seq = 1u16;
    for k in 1..=9u64 {
        let t = t0 + Duration::from_millis(10 * k);
        let bad = Pdu::CfgSteps {
            pdu_seq_id: seq,
            receiver: 0,
            steps: 2,
            data_id: 1,
        };
        s.handle(&bad.encode(), MASTER, t, &mut out);
        seq += 1;
        assert_eq!(s.poll(t, &mut out), None);
    }
    let ev = s.poll(t0 + Duration::from_millis(101), &mut out);
    assert!(
        matches!(
            ev,
            Some(Event::Fault {
                code: ErrorCode::ProtocolErrorHeartbeatMissed,
                ..
            })
        ),
        "{ev:?}"
    );
    assert_eq!(s.last_silence(), Some(Duration::from_millis(101)));
    assert_eq!(s.state(), State::ErrorResolved);
    // registered still: INF_error says why, long after the heartbeat limit
    let later = t0 + Duration::from_secs(30);
    assert_eq!(s.poll(later, &mut out), None);
    out.datagrams.clear();
    let q = Pdu::InfError {
        pdu_seq_id: seq,
        receiver: 0,
    };
    s.handle(&q.encode(), MASTER, later, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspErrorAck {
            resp_seq_id: seq,
            sender: 0,
            error_code: ErrorCode::ProtocolErrorHeartbeatMissed as u16
        }
    );
    // silent for forget_after from then on: forgotten
    assert_eq!(s.poll(later + FORGET_AFTER, &mut out), None);
    assert_eq!(
        s.poll(later + FORGET_AFTER + Duration::from_millis(1), &mut out),
        Some(Event::Reset)
    );
    assert_eq!((s.state(), s.master()), (State::Alive, None));
    // with INF_state every 60 ms the monitor holds
    let (mut s, mut out) = registered(Instant::now(), OpMode::Nrt);
    let t0 = s.last_beat;
    for k in 1..=20u16 {
        let t = t0 + Duration::from_millis(60 * u64::from(k));
        let beat = Pdu::InfState {
            pdu_seq_id: k,
            receiver: 0,
        };
        assert_eq!(s.poll(t, &mut out), None);
        s.handle(&beat.encode(), MASTER, t, &mut out);
    }
    assert_eq!(s.state(), State::Configuration);
}

#[test]
fn a_poll_after_a_long_stall_serves_at_most_a_million_ticks_at_once() {
    let mut r = Session::new(OpMode::Srt);
    // (no heartbeat monitor: this master sends data only)
    r.s.settings.heartbeat_timeout = None;
    r.configure();
    r.run();
    // the application stalled for 2000 s (2 million ticks of 1 ms) while the master kept
    // sending: the catch-up loop is bounded, the rest of the ticks wait for the next poll
    let late = r.t + Duration::from_secs(2000);
    let data = Pdu::DatInputOutput {
        pdu_seq_id: 0,
        data_id: 3,
        payload: 1.0f64.to_le_bytes().to_vec(),
    };
    r.s.handle(&data.encode(), MASTER, late, &mut r.out);
    assert_eq!(
        r.s.poll(late, &mut r.out),
        Some(Event::Step { steps: 1_000_000 })
    );
    assert_eq!(r.s.counters().missed_ticks, 999_999);
    assert_eq!(
        r.s.next_deadline(late),
        r.t + Duration::from_millis(1_000_001),
        "the next tick is the first not served"
    );
}

#[test]
fn once_stopped_an_srt_slave_is_due_only_at_its_watchdog() {
    let mut r = Session::new(OpMode::Srt);
    r.configure();
    r.run();
    assert_eq!(r.s.state(), State::Running);
    assert_eq!(
        r.s.next_deadline(r.t),
        r.t + Duration::from_millis(1),
        "a tick"
    );
    r.ack(|q, st| Pdu::StcStop {
        pdu_seq_id: q,
        receiver: 0,
        state_id: st,
    });
    assert_eq!(r.s.state(), State::Stopped);
    // the tick is no deadline any more (it would be in the past, and a poll loop waiting
    // for it would spin)
    assert_eq!(r.s.next_deadline(r.t), r.t + Duration::from_millis(100));
}

#[test]
fn a_running_nrt_slave_is_due_only_at_its_watchdog_between_steps() {
    let mut r = Session::new(OpMode::Nrt);
    r.configure();
    r.run();
    assert_eq!(r.s.state(), State::Running);
    // no clock of its own in NRT: a second after STC_run (no step since) the slave is due at
    // its heartbeat limit, not at a tick a second in the past (a socket loop waiting for that
    // spun at 100 % of a core while the master paused between steps)
    let later = r.t + Duration::from_millis(50);
    assert_eq!(r.s.next_deadline(later), r.t + Duration::from_millis(100));
    assert_eq!(r.s.poll(later, &mut r.out), None);
}

#[test]
fn the_silence_watchdog_trips_once_the_master_said_nothing_for_longer_than_its_limit() {
    // the extension beside the heartbeat monitor: any PDU of the master is contact
    let t0 = Instant::now();
    let ms = |n: u64| t0 + Duration::from_millis(n);
    let mut settings = SlaveSettings::new(desc(), 9);
    settings.heartbeat_timeout = None;
    settings.silence_timeout = Some(Duration::from_millis(50));
    let (mut s, mut out) = registered_with_settings(settings, t0, OpMode::Nrt);
    let res = Pdu::CfgTimeRes {
        pdu_seq_id: 1,
        receiver: 0,
        numerator: 1,
        denominator: 1000,
    };
    s.handle(&res.encode(), MASTER, ms(30), &mut out);
    assert_eq!(
        s.next_deadline(ms(30)),
        ms(80),
        "50 ms after the last contact"
    );
    assert_eq!(s.poll(ms(40), &mut out), None, "10 ms of silence");
    assert_eq!(s.poll(ms(80), &mut out), None, "exactly the limit: not yet");
    let Some(Event::Fault { code, cause }) = s.poll(ms(81), &mut out) else {
        panic!("the watchdog did not trip")
    };
    assert_eq!(code, ErrorCode::ProtocolErrorHeartbeatMissed);
    assert_eq!(
        cause,
        "master silent for 51.0 ms (limit 50.0 ms): safe state"
    );
    assert_eq!(s.state(), State::ErrorResolved);
    assert_eq!(s.last_silence(), Some(Duration::from_millis(51)));
}
