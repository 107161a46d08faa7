//! The slave's unit tests, by concern, and the descriptions and registered slaves they share.

use super::*;
use crate::dcpx::{UdpEndpoints, Variable};

fn desc() -> SlaveDescription {
    SlaveDescription {
        name: "unit".into(),
        uuid: *b"unit-test-slave!",
        description: String::new(),
        op_modes: vec![OpMode::Nrt, OpMode::Srt],
        resolutions: vec![(1, 1000)],
        default_steps: 2,
        heartbeat: Some((1, 10)),
        udp: Some(UdpEndpoints {
            control_host: None,
            control_port: Some(9),
            data_ports: vec![],
            param_ports: vec![],
            max_pdu_size: 65_507,
        }),
        can_monitor_heartbeat: true,
        can_handle_reset: true,
        variables: vec![Variable::new("y", 2, Causality::Output, DataType::Float64)],
    }
}

const MASTER: SocketAddrV4 = SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 5000);

fn registered(now: Instant, mode: OpMode) -> (Slave, Outbox) {
    registered_with(desc(), now, mode)
}

fn registered_with(d: SlaveDescription, now: Instant, mode: OpMode) -> (Slave, Outbox) {
    registered_with_settings(SlaveSettings::new(d, 9), now, mode)
}

/// A slave of `settings` after the STC_register of `MASTER` at `now`, in CONFIGURATION.
fn registered_with_settings(
    settings: SlaveSettings,
    now: Instant,
    mode: OpMode,
) -> (Slave, Outbox) {
    let mut s = Slave::new(settings, now);
    let mut out = Outbox::default();
    let reg = Pdu::StcRegister {
        pdu_seq_id: 0,
        receiver: 0,
        state_id: 0,
        slave_uuid: *b"unit-test-slave!",
        op_mode: mode as u8,
        major_version: 1,
        minor_version: 0,
    };
    s.handle(&reg.encode(), MASTER, now, &mut out);
    assert_eq!(s.state(), State::Configuration);
    (s, out)
}

/// `desc()` with an input `u` (vr 1) and a second output `z` (vr 3).
fn desc_io() -> SlaveDescription {
    let mut d = desc();
    let var = |name: &str, vr, causality| Variable::new(name, vr, causality, DataType::Float64);
    d.variables.push(var("u", 1, Causality::Input));
    d.variables.push(var("z", 3, Causality::Output));
    d
}

/// A registered slave of `desc_io()` and the master's next sequence id.
struct Session {
    s: Slave,
    out: Outbox,
    seq: u16,
    t: Instant,
}

impl Session {
    fn new(mode: OpMode) -> Self {
        let t = Instant::now();
        let (s, out) = registered_with(desc_io(), t, mode);
        Session { s, out, seq: 1, t }
    }

    /// Sends the request `p(seq, state)`; returns the first datagram answered, decoded.
    fn req(&mut self, p: impl Fn(u16, u8) -> Pdu) -> Pdu {
        self.out.datagrams.clear();
        let pdu = p(self.seq, self.s.state() as u8);
        self.s.handle(&pdu.encode(), MASTER, self.t, &mut self.out);
        self.seq += 1;
        Pdu::decode(&self.out.datagrams[0].1).unwrap()
    }

    fn ack(&mut self, p: impl Fn(u16, u8) -> Pdu) {
        let seq = self.seq;
        assert_eq!(
            self.req(p),
            Pdu::RspAck {
                resp_seq_id: seq,
                sender: 0
            },
            "request {seq}"
        );
    }

    /// STC_send_outputs in the slave's current state.
    fn send_outputs(&mut self) {
        self.ack(|q, st| Pdu::StcSendOutputs {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
    }

    /// STC_run twice (CONFIGURED -> SYNCHRONIZED -> RUNNING).
    fn run(&mut self) {
        for _ in 0..2 {
            self.ack(|q, st| Pdu::StcRun {
                pdu_seq_id: q,
                receiver: 0,
                state_id: st,
                time: 0,
            });
        }
        assert_eq!(self.s.state(), State::Running);
    }

    /// The data ids of the output PDUs in the outbox, in order.
    fn sent_data_ids(&self) -> Vec<u16> {
        self.out
            .datagrams
            .iter()
            .filter_map(|d| match Pdu::decode(&d.1) {
                Ok(Pdu::DatInputOutput { data_id, .. }) => Some(data_id),
                _ => None,
            })
            .collect()
    }

    fn data(&mut self, pdu_seq_id: u16, data_id: u16, payload: Vec<u8>) {
        let p = Pdu::DatInputOutput {
            pdu_seq_id,
            data_id,
            payload,
        };
        self.s.handle(&p.encode(), MASTER, self.t, &mut self.out);
    }

    /// Input u on data id 3 (both scopes); output y on data id 1 (Initialization only),
    /// output z on data id 2 (Run only); then STC_prepare and STC_configure: CONFIGURED.
    fn configure(&mut self) {
        use crate::pdu::Ipv4Endpoint;
        let target = Ipv4Endpoint::new(0, MASTER);
        let source = Ipv4Endpoint::new(0, SocketAddrV4::new(std::net::Ipv4Addr::LOCALHOST, 9));
        self.ack(|q, _| Pdu::CfgTimeRes {
            pdu_seq_id: q,
            receiver: 0,
            numerator: 1,
            denominator: 1000,
        });
        self.ack(|q, _| Pdu::CfgInput {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 3,
            pos: 0,
            target_vr: 1,
            source_data_type: DataType::Float64 as u8,
        });
        self.ack(|q, _| Pdu::CfgSourceNetworkInformation {
            pdu_seq_id: q,
            receiver: 0,
            data_id: 3,
            endpoint: source,
        });
        for (id, vr, scope) in [
            (1, 2, Scope::Initialization),
            (2, 3, Scope::RunNonRealTime),
            (3, 0, Scope::InitializationRunNonRealTime),
        ] {
            if vr != 0 {
                self.ack(|q, _| Pdu::CfgOutput {
                    pdu_seq_id: q,
                    receiver: 0,
                    data_id: id,
                    pos: 0,
                    source_vr: vr,
                });
                self.ack(|q, _| Pdu::CfgSteps {
                    pdu_seq_id: q,
                    receiver: 0,
                    steps: 1,
                    data_id: id,
                });
                self.ack(|q, _| Pdu::CfgTargetNetworkInformation {
                    pdu_seq_id: q,
                    receiver: 0,
                    data_id: id,
                    endpoint: target,
                });
            }
            self.ack(|q, _| Pdu::CfgScope {
                pdu_seq_id: q,
                receiver: 0,
                data_id: id,
                scope: scope as u8,
            });
        }
        self.ack(|q, st| Pdu::StcPrepare {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        self.ack(|q, st| Pdu::StcConfigure {
            pdu_seq_id: q,
            receiver: 0,
            state_id: st,
        });
        assert_eq!(self.s.state(), State::Configured);
    }
}

/// `desc_io()` with a tunable parameter k (vr 20, start 1, at most 2 DAT_parameter PDUs
/// missing in a row), a fixed one f (vr 21), and DAT_parameter offered on ports 9 and 30.
fn desc_tunable() -> SlaveDescription {
    let mut d = desc_io();
    let param = |name: &str, vr, tunable: bool| Variable {
        start: Some(1.0),
        max_consec_missed_pdus: tunable.then_some(2),
        tunable,
        ..Variable::new(name, vr, Causality::Parameter, DataType::Float64)
    };
    d.variables.push(param("k", 20, true));
    d.variables.push(param("f", 21, false));
    if let Some(u) = d.udp.as_mut() {
        u.param_ports = vec![(9, 9), (30, 30)];
    }
    d
}

mod config;
mod control;
mod data;
mod timers;
