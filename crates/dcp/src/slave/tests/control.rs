//! Unit tests of the control sequence: registration, receivers, sequence ids, held requests, counted drops.

use super::*;

#[test]
fn registration_names_the_master_and_arms_the_watchdog() {
    let t0 = Instant::now();
    let (s, out) = registered(t0, OpMode::Nrt);
    assert_eq!(s.master(), Some(MASTER));
    // RSP_ack, then NTF(CONFIGURATION), both to the master
    assert_eq!(out.datagrams.len(), 2);
    assert!(out.datagrams.iter().all(|d| d.0 == MASTER));
    assert_eq!(s.next_deadline(t0), t0 + Duration::from_millis(100));
    assert_eq!(s.last_silence(), None);
}

#[test]
fn malformed_and_stray_datagrams_are_counted_and_a_readable_request_is_answered() {
    let t0 = Instant::now();
    // before registration: data from anyone is foreign
    let mut s = Slave::new(SlaveSettings::new(desc(), 9), t0);
    let mut out = Outbox::default();
    let dat = Pdu::DatInputOutput {
        pdu_seq_id: 0,
        data_id: 0,
        payload: vec![],
    };
    s.handle(&dat.encode(), MASTER, t0, &mut out);
    assert_eq!(s.counters().foreign, 1);
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    // a truncated STC_prepare (type, sequence id 1, no state): INVALID_LENGTH to the master
    out.datagrams.clear();
    s.handle(&[0x03, 0x01, 0x00], MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspNack {
            resp_seq_id: 1,
            sender: 0,
            exp_seq_id: 1,
            error_code: ErrorCode::InvalidLength as u16
        }
    );
    // two bytes: no readable sequence id, nothing answered
    out.datagrams.clear();
    s.handle(&[0x03, 0x01], MASTER, t0, &mut out);
    assert!(out.datagrams.is_empty());
    // a broken response sent to a slave: not a request, nothing answered
    s.handle(&[0xB0, 0x01, 0x00], MASTER, t0, &mut out);
    assert!(out.datagrams.is_empty());
    // a well-formed notification is no request either
    let ntf = Pdu::NtfStateChanged {
        sender: 0,
        state_id: 0,
    };
    s.handle(&ntf.encode(), MASTER, t0, &mut out);
    assert!(out.datagrams.is_empty());
    let c = s.counters();
    assert_eq!((c.malformed, c.refused, c.foreign), (4, 1, 0), "{c:?}");
}

#[test]
fn every_dropped_datagram_and_refused_request_is_counted_by_its_reason() {
    let t0 = Instant::now();
    let mut s = Slave::new(SlaveSettings::new(desc_io(), 9), t0);
    let mut out = Outbox::default();
    let count = |s: &Slave| {
        let c = s.counters();
        (c.foreign, c.malformed, c.stale_data, c.refused)
    };
    // Before registration INF_state is answered with the state, and refused
    let inf = Pdu::InfState {
        pdu_seq_id: 7,
        receiver: 0,
    };
    s.handle(&inf.encode(), MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspStateAck {
            resp_seq_id: 7,
            sender: 0,
            state_id: State::Alive as u8
        }
    );
    // any other request gets 0x1003, to whoever sent it
    let other = SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 6000);
    out.datagrams.clear();
    let res = Pdu::CfgTimeRes {
        pdu_seq_id: 8,
        receiver: 0,
        numerator: 1,
        denominator: 1000,
    };
    s.handle(&res.encode(), other, t0, &mut out);
    assert_eq!(out.datagrams[0].0, other);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(0, 8, 0, ErrorCode::ProtocolErrorPduNotAllowedInThisState)
    );
    assert_eq!(count(&s), (0, 0, 0, 2));
    // a refused STC_register (another slave's uuid) is answered to its sender, counted,
    // and leaves the slave unregistered, expecting any sequence id
    let reg = |seq, uuid: &[u8; 16]| Pdu::StcRegister {
        pdu_seq_id: seq,
        receiver: 0,
        state_id: 0,
        slave_uuid: *uuid,
        op_mode: OpMode::Nrt as u8,
        major_version: 1,
        minor_version: 0,
    };
    out.datagrams.clear();
    s.handle(&reg(40, b"another-slave!!!").encode(), other, t0, &mut out);
    assert_eq!(
        (
            out.datagrams[0].0,
            Pdu::decode(&out.datagrams[0].1).unwrap()
        ),
        (other, nack(0, 40, 0, ErrorCode::InvalidUuid))
    );
    assert_eq!((s.master(), s.state()), (None, State::Alive));
    assert_eq!(count(&s), (0, 0, 0, 3));
    out.datagrams.clear();
    s.handle(&reg(41, b"unit-test-slave!").encode(), MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspAck {
            resp_seq_id: 41,
            sender: 0
        }
    );
    assert_eq!(s.master(), Some(MASTER));
    // registered: a datagram from elsewhere is foreign, whatever it holds; unanswered,
    // but for another master's STC_register, refused (0x1003) so it learns the slave is
    // taken, with the receiver it asked for as sender; the slave stays this master's
    out.datagrams.clear();
    s.handle(&inf.encode(), other, t0, &mut out);
    assert_eq!(count(&s), (1, 0, 0, 3));
    assert!(out.datagrams.is_empty());
    s.handle(&reg(7, b"unit-test-slave!").encode(), other, t0, &mut out);
    assert_eq!(count(&s), (2, 0, 0, 3));
    assert_eq!(
        (
            out.datagrams[0].0,
            Pdu::decode(&out.datagrams[0].1).unwrap()
        ),
        (
            other,
            nack(0, 7, 0, ErrorCode::ProtocolErrorPduNotAllowedInThisState)
        )
    );
    assert_eq!(
        (s.master(), s.state(), out.datagrams.len()),
        (Some(MASTER), State::Configuration, 1)
    );
    // a request out of sequence: INVALID_SEQUENCE_ID with the expected id
    out.datagrams.clear();
    let inf_at = |seq| Pdu::InfState {
        pdu_seq_id: seq,
        receiver: 0,
    };
    s.handle(&inf_at(50).encode(), MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(0, 50, 42, ErrorCode::InvalidSequenceId)
    );
    assert_eq!(count(&s), (2, 0, 0, 4));
    // a state id that is not the slave's: INVALID_STATE_ID, and the sequence moves on
    out.datagrams.clear();
    let prepare = |seq, st: State| Pdu::StcPrepare {
        pdu_seq_id: seq,
        receiver: 0,
        state_id: st as u8,
    };
    s.handle(&prepare(42, State::Running).encode(), MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(0, 42, 43, ErrorCode::InvalidStateId)
    );
    assert_eq!(count(&s), (2, 0, 0, 5));
    // a request the slave cannot carry out: its error code, and the sequence moves on
    out.datagrams.clear();
    s.handle(
        &prepare(43, State::Configuration).encode(),
        MASTER,
        t0,
        &mut out,
    );
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(0, 43, 44, ErrorCode::IncompleteConfigTimeResolution)
    );
    assert_eq!(count(&s), (2, 0, 0, 6));
    out.datagrams.clear();
    s.handle(&inf_at(44).encode(), MASTER, t0, &mut out);
    assert!(matches!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspStateAck {
            resp_seq_id: 44,
            ..
        }
    ));
    assert_eq!(count(&s), (2, 0, 0, 6), "an answered request is no refusal");
    // the same sequence id again with other bytes is no copy of the last request: not
    // its answer again, but INVALID_SEQUENCE_ID
    out.datagrams.clear();
    let other_request = Pdu::InfError {
        pdu_seq_id: 44,
        receiver: 0,
    };
    s.handle(&other_request.encode(), MASTER, t0, &mut out);
    assert_eq!(out.datagrams.len(), 1);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(0, 44, 45, ErrorCode::InvalidSequenceId)
    );
    assert_eq!(count(&s), (2, 0, 0, 7));
}

#[test]
fn the_slave_answers_as_the_id_its_master_gave_it_and_ignores_other_receivers() {
    let t = Instant::now();
    let mut s = Slave::new(SlaveSettings::new(desc(), 9), t);
    let mut out = Outbox::default();
    let reg = Pdu::StcRegister {
        pdu_seq_id: 7,
        receiver: 4,
        state_id: State::Alive as u8,
        slave_uuid: desc().uuid,
        op_mode: OpMode::Nrt as u8,
        major_version: 1,
        minor_version: 0,
    };
    s.handle(&reg.encode(), MASTER, t, &mut out);
    assert_eq!(s.id(), 4);
    let sent: Vec<Pdu> = out
        .datagrams
        .iter()
        .map(|d| Pdu::decode(&d.1).unwrap())
        .collect();
    assert_eq!(
        sent,
        [
            Pdu::RspAck {
                resp_seq_id: 7,
                sender: 4
            },
            Pdu::NtfStateChanged {
                sender: 4,
                state_id: State::Configuration as u8
            }
        ]
    );
    // to receiver 3: dropped, counted, no answer, the sequence id not used up
    out.datagrams.clear();
    let inf = |receiver| Pdu::InfState {
        pdu_seq_id: 8,
        receiver,
    };
    s.handle(&inf(3).encode(), MASTER, t, &mut out);
    assert!(out.datagrams.is_empty());
    assert_eq!(s.counters().misaddressed, 1);
    s.handle(&inf(4).encode(), MASTER, t, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspStateAck {
            resp_seq_id: 8,
            sender: 4,
            state_id: State::Configuration as u8
        }
    );
    // a refusal carries the id too
    out.datagrams.clear();
    let bad = Pdu::CfgTimeRes {
        pdu_seq_id: 9,
        receiver: 4,
        numerator: 1,
        denominator: 7,
    };
    s.handle(&bad.encode(), MASTER, t, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        nack(4, 9, 10, ErrorCode::InvalidTimeResolution)
    );
    // deregistered, the slave has no id: an answer carries the request's receiver
    out.datagrams.clear();
    let dereg = Pdu::StcDeregister {
        pdu_seq_id: 10,
        receiver: 4,
        state_id: State::Configuration as u8,
    };
    s.handle(&dereg.encode(), MASTER, t, &mut out);
    assert_eq!((s.state(), s.id()), (State::Alive, 0));
    out.datagrams.clear();
    s.handle(&inf(9).encode(), MASTER, t, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspStateAck {
            resp_seq_id: 8,
            sender: 9,
            state_id: State::Alive as u8
        }
    );
}

#[test]
fn a_request_one_id_early_waits_for_its_predecessor_and_a_real_gap_is_refused() {
    let (mut s, mut out) = registered(Instant::now(), OpMode::Nrt);
    let t = s.last_beat;
    let inf = |q: u16| Pdu::InfState {
        pdu_seq_id: q,
        receiver: 0,
    };
    let answers = |out: &mut Outbox| -> Vec<Pdu> {
        out.datagrams
            .drain(..)
            .map(|d| Pdu::decode(&d.1).unwrap())
            .collect()
    };
    out.datagrams.clear();
    // 2 before 1 (two threads of one master): 2 is held, then both served in order
    s.handle(&inf(2).encode(), MASTER, t, &mut out);
    assert!(out.datagrams.is_empty());
    s.handle(&inf(1).encode(), MASTER, t, &mut out);
    let ack = |q| Pdu::RspStateAck {
        resp_seq_id: q,
        sender: 0,
        state_id: State::Configuration as u8,
    };
    assert_eq!(answers(&mut out), [ack(1), ack(2)]);
    assert_eq!((s.counters().held, s.counters().refused), (1, 0));
    // 4 without 3: held for REORDER_HOLD, then refused with the id expected
    s.handle(&inf(4).encode(), MASTER, t, &mut out);
    assert_eq!(s.next_deadline(t), t + REORDER_HOLD);
    assert_eq!(
        s.poll(t + REORDER_HOLD - Duration::from_micros(1), &mut out),
        None
    );
    assert!(out.datagrams.is_empty());
    s.poll(t + REORDER_HOLD, &mut out);
    assert_eq!(
        answers(&mut out),
        [nack(0, 4, 3, ErrorCode::InvalidSequenceId)]
    );
    assert_eq!(s.counters().refused, 1);
    // two ahead is refused at once
    s.handle(&inf(5).encode(), MASTER, t, &mut out);
    assert_eq!(
        answers(&mut out),
        [nack(0, 5, 3, ErrorCode::InvalidSequenceId)]
    );
}

#[test]
fn after_stc_reset_either_masters_count_is_taken() {
    // DCPLib's slave expects STC_register's id + 1 after STC_reset, DCPLib's master sends
    // the reset's id + 1: the slave takes either, once
    for after_register in [true, false] {
        let mut r = Session::new(OpMode::Nrt);
        r.configure();
        r.ack(|q, st| Pdu::StcStop {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        assert_eq!(r.s.state(), State::Stopped);
        let reset_seq = r.seq;
        r.ack(|q, st| Pdu::StcReset {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        assert_eq!(r.s.state(), State::Configuration);
        r.seq = if after_register { 1 } else { reset_seq + 1 };
        r.ack(|q, st| Pdu::StcDeregister {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        assert_eq!(r.s.state(), State::Alive, "after_register {after_register}");
    }
}

#[test]
fn a_log_request_is_refused_as_not_supported() {
    // this slave keeps no log: INF_log is refused with the error code DCP 1.0 has for that,
    // NOT_SUPPORTED_LOG_ON_REQUEST, not a state error a master would take for a state problem
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    out.datagrams.clear();
    let log = Pdu::InfLog {
        pdu_seq_id: 1,
        receiver: 0,
        log_category: 0,
        log_max_num: 4,
    };
    s.handle(&log.encode(), MASTER, t0, &mut out);
    assert_eq!(
        Pdu::decode(&out.datagrams[0].1).unwrap(),
        Pdu::RspNack {
            resp_seq_id: 1,
            sender: 0,
            exp_seq_id: 2,
            error_code: ErrorCode::NotSupportedLogOnRequest as u16
        }
    );
    assert_eq!(s.state(), State::Configuration, "nothing else changed");
}

#[test]
fn an_undecodable_request_is_answered_only_when_it_names_this_slave() {
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    let res = |receiver| {
        let mut b = Pdu::CfgTimeRes {
            pdu_seq_id: 1,
            receiver,
            numerator: 1,
            denominator: 1000,
        }
        .encode();
        b.pop(); // one byte short
        b
    };
    // to this slave (its id is 0): refused with the decoder's code and the id expected
    out.datagrams.clear();
    s.handle(&res(0), MASTER, t0, &mut out);
    assert_eq!(
        out.datagrams
            .iter()
            .map(|d| Pdu::decode(&d.1).unwrap())
            .collect::<Vec<_>>(),
        [nack(0, 1, 1, ErrorCode::InvalidLength)]
    );
    // to another slave behind the same socket: counted, not answered
    out.datagrams.clear();
    s.handle(&res(5), MASTER, t0, &mut out);
    assert!(out.datagrams.is_empty());
    assert_eq!(s.counters().malformed, 2);
    assert_eq!(s.counters().refused, 1);
}

#[test]
fn a_resent_request_gets_its_answer_again_and_is_counted() {
    let t0 = Instant::now();
    let (mut s, mut out) = registered(t0, OpMode::Nrt);
    let res = Pdu::CfgTimeRes {
        pdu_seq_id: 1,
        receiver: 0,
        numerator: 1,
        denominator: 1000,
    }
    .encode();
    out.datagrams.clear();
    s.handle(&res, MASTER, t0, &mut out);
    let first = std::mem::take(&mut out.datagrams);
    assert_eq!(
        Pdu::decode(&first[0].1).unwrap(),
        Pdu::RspAck {
            resp_seq_id: 1,
            sender: 0
        }
    );
    let before = s.counters().refused;
    for k in 1..=2 {
        s.handle(&res, MASTER, t0, &mut out);
        assert_eq!(
            std::mem::take(&mut out.datagrams),
            first,
            "copy {k}: the same answer"
        );
        assert_eq!(s.counters().refused, before + k, "copy {k} counted");
    }
}
