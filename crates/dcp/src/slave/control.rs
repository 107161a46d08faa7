//! The control sequence: a datagram's sender and decoding, the data PDUs handed to `data`,
//! the request header's checks (registration, receiver, state id, sequence id exactly last + 1,
//! the resend cache of the last answer, a request one id early held for `REORDER_HOLD`), then
//! `config::execute` and `after`.

use super::*;

impl Slave {
    /// The request held because it came one sequence id early, once its turn has come.
    pub(super) fn serve_early(
        &mut self,
        now: Instant,
        out: &mut Outbox,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Option<Event> {
        if self.early.as_ref().is_some_and(|e| e.0 == self.next_seq) {
            let (_, bytes, from, _) = self.early.take()?;
            return self.handle_one(&bytes, from, now, out, bind);
        }
        None
    }

    /// One datagram from `from`: a stranger's dropped (another master's STC_register refused),
    /// an undecodable one counted (and refused if its sequence id is readable), a data PDU
    /// handed to `on_data`, a request to `request`.
    pub(super) fn handle_one(
        &mut self,
        bytes: &[u8],
        from: SocketAddrV4,
        now: Instant,
        out: &mut Outbox,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Option<Event> {
        if let Some(m) = self.master
            && from != m
        {
            self.stranger(bytes, from, out);
            return None;
        }
        let pdu = match Pdu::decode(bytes) {
            Ok(p) => p,
            Err(e) => {
                self.undecodable(bytes, e.code, out);
                return None;
            }
        };
        let data = match &pdu {
            Pdu::DatInputOutput {
                pdu_seq_id,
                data_id,
                payload,
            } => Some((Data::Inputs, *pdu_seq_id, *data_id, payload)),
            Pdu::DatParameter {
                pdu_seq_id,
                param_id,
                payload,
            } => Some((Data::Tunables, *pdu_seq_id, *param_id, payload)),
            _ => None,
        };
        if let Some((kind, seq, id, payload)) = data {
            if self.master.is_none() {
                self.counters.foreign += 1;
                return None;
            }
            self.last_contact = now;
            return self.on_data(kind, seq, id, payload, out);
        }
        let Some(header) = pdu.request_header() else {
            self.counters.malformed += 1;
            return None;
        };
        self.request(&pdu, header, bytes, from, now, out, bind)
    }

    /// A datagram from another address than the registered master's: counted and dropped.
    /// Another master's STC_register is refused (0x1003: the slave is not ALIVE), so that it
    /// learns the slave is taken instead of timing out; nothing else from a stranger is
    /// answered. The answer is sent as the receiver it asked for.
    fn stranger(&mut self, bytes: &[u8], from: SocketAddrV4, out: &mut Outbox) {
        self.counters.foreign += 1;
        if let Ok(Pdu::StcRegister {
            pdu_seq_id,
            receiver,
            ..
        }) = Pdu::decode(bytes)
        {
            let code = ErrorCode::ProtocolErrorPduNotAllowedInThisState;
            out.push(from, &nack(receiver, pdu_seq_id, 0, code));
        }
    }

    /// A datagram that does not decode: counted; a request whose sequence id is readable gets
    /// the error code, unless its receiver byte is there and names another slave.
    fn undecodable(&mut self, bytes: &[u8], code: ErrorCode, out: &mut Outbox) {
        self.counters.malformed += 1;
        let to_us = bytes.get(3).is_none_or(|&r| r == self.id);
        if let (Some(m), true) = (self.master, bytes.len() >= 3 && bytes[0] < 0xB0 && to_us) {
            let seq = u16::from_le_bytes([bytes[1], bytes[2]]);
            self.counters.refused += 1;
            out.push(m, &nack(self.id, seq, self.next_seq, code));
        }
    }

    /// A request: from an unregistered master only STC_register is executed; then the
    /// receiver, the sequence id (with the resend cache and the hold) and the state id are
    /// checked before `execute`, and its outcome answered (`answer`).
    #[allow(clippy::too_many_arguments)]
    fn request(
        &mut self,
        pdu: &Pdu,
        header: RequestHeader,
        bytes: &[u8],
        from: SocketAddrV4,
        now: Instant,
        out: &mut Outbox,
        bind: &mut dyn FnMut(u16) -> bool,
    ) -> Option<Event> {
        let RequestHeader {
            pdu_seq_id: seq,
            receiver,
            state_id,
        } = header;
        let Some(master) = self.master.or(match pdu {
            Pdu::StcRegister { .. } => Some(from),
            _ => None,
        }) else {
            self.unregistered(pdu, seq, receiver, from, out);
            return None;
        };
        let is_register = matches!(pdu, Pdu::StcRegister { .. }) && self.master.is_none();
        if !is_register && receiver != self.id {
            // for another slave behind the same master address: not ours to answer
            self.counters.misaddressed += 1;
            return None;
        }
        if !is_register {
            self.last_contact = now;
            if matches!(pdu, Pdu::InfState { .. }) {
                // the heartbeat: any INF_state of the registered master proves it alive
                self.last_beat = now;
            }
        }
        let r = Request {
            pdu,
            seq,
            me: if is_register { receiver } else { self.id },
            is_register,
            bytes,
            from,
            master,
            now,
        };
        if !is_register && self.alt_seq == Some(seq) {
            // the master counted on from the reset (or clear): so be it from here on
            self.next_seq = seq;
        }
        if !is_register && seq != self.next_seq {
            self.out_of_sequence(&r, out);
            return None;
        }
        if let Some(sid) = state_id
            && sid != self.state as u8
        {
            self.counters.refused += 1;
            let answer = nack(r.me, seq, seq.wrapping_add(1), ErrorCode::InvalidStateId);
            if !is_register {
                self.next_seq = seq.wrapping_add(1);
                self.last_request = Some((seq, bytes.to_vec()));
                self.last_replies = vec![(master, answer.encode())];
            }
            out.push(master, &answer);
            return None;
        }
        if is_register {
            // the id the answers carry from here on (a refused registration keeps none)
            self.id = receiver;
        }
        let result = self.execute(pdu, bind);
        self.answer(&r, result, out)
    }

    /// Not registered: only STC_register is executed. INF_state is answered and any other
    /// request refused with 0x1003, so that a master whose slave restarted learns it at once
    /// instead of timing out; the answer carries the request's receiver as its sender (the
    /// slave has no id yet), as DCPLib's does.
    fn unregistered(
        &mut self,
        pdu: &Pdu,
        seq: u16,
        receiver: u8,
        from: SocketAddrV4,
        out: &mut Outbox,
    ) {
        self.counters.refused += 1;
        let answer = match pdu {
            Pdu::InfState { .. } => Pdu::RspStateAck {
                resp_seq_id: seq,
                sender: receiver,
                state_id: self.state as u8,
            },
            _ => nack(
                receiver,
                seq,
                0,
                ErrorCode::ProtocolErrorPduNotAllowedInThisState,
            ),
        };
        out.push(from, &answer);
    }

    /// A request whose sequence id is not the next one. A resent copy of the last request (its
    /// answer was lost) gets the same answer again, and a resent STC_send_outputs the same
    /// output PDUs (same data sequence ids); nothing is executed twice. DCPLib answers
    /// INVALID_SEQUENCE_ID instead, which the master here also understands (docs/dcp.md). One
    /// id ahead is held; anything else is refused with the id expected.
    fn out_of_sequence(&mut self, r: &Request, out: &mut Outbox) {
        if self
            .last_request
            .as_ref()
            .is_some_and(|(s, b)| *s == r.seq && b == r.bytes)
        {
            self.counters.refused += 1;
            for d in &self.last_replies {
                out.datagrams.push(d.clone());
            }
            return;
        }
        if r.seq == self.next_seq.wrapping_add(1) && self.early.is_none() {
            // One ahead: a master that sends from two threads (DCPLib's heartbeat thread
            // beside its requests) can put two requests on the wire in the other order.
            // Held for REORDER_HOLD: served in order if the missing one comes, refused
            // as a gap if not.
            self.counters.held += 1;
            self.early = Some((r.seq, r.bytes.to_vec(), r.from, r.now));
            return;
        }
        self.counters.refused += 1;
        out.push(
            r.master,
            &nack(r.me, r.seq, self.next_seq, ErrorCode::InvalidSequenceId),
        );
    }

    /// The answer to an executed request: RSP_nack with the code (a refused registration
    /// leaves the slave unregistered), or the response and what the request does after it
    /// (`after`); either is kept for a resent copy.
    fn answer(
        &mut self,
        r: &Request,
        result: Result<Pdu, ErrorCode>,
        out: &mut Outbox,
    ) -> Option<Event> {
        let (seq, master) = (r.seq, r.master);
        match result {
            Err(code) => {
                self.counters.refused += 1;
                if r.is_register {
                    self.id = 0;
                } else {
                    self.next_seq = seq.wrapping_add(1);
                }
                let answer = nack(r.me, seq, self.next_seq, code);
                out.push(master, &answer);
                if !r.is_register {
                    self.last_request = Some((seq, r.bytes.to_vec()));
                    self.last_replies = vec![(master, answer.encode())];
                }
                None
            }
            Ok(reply) => {
                if r.is_register {
                    self.master = Some(r.from);
                    self.register_seq = seq;
                    self.last_contact = r.now;
                    self.last_beat = r.now;
                }
                self.next_seq = seq.wrapping_add(1);
                self.alt_seq = None;
                if matches!(r.pdu, Pdu::CfgClear { .. } | Pdu::StcReset { .. }) {
                    // after CFG_clear and STC_reset the slave expects the STC_register's
                    // id + 1 again (DCPLib's slave), or this request's id + 1 (DCPLib's master)
                    self.alt_seq = Some(self.next_seq);
                    self.next_seq = self.register_seq.wrapping_add(1);
                }
                let first = out.datagrams.len();
                out.push(master, &reply);
                let event = self.after(r.pdu, out);
                self.last_request = Some((seq, r.bytes.to_vec()));
                // the answer and any output PDUs, for a resent copy (not the notifications)
                self.last_replies = out.datagrams[first..]
                    .iter()
                    .filter(|d| d.1.first() != Some(&type_id::NTF_STATE_CHANGED))
                    .cloned()
                    .collect();
                event
            }
        }
    }
}

/// A request being answered: what the checks after its header need.
struct Request<'a> {
    pdu: &'a Pdu,
    seq: u16,
    /// The id the answer carries as its sender (the register's receiver, or the slave's id).
    me: u8,
    /// An STC_register from a master not yet registered.
    is_register: bool,
    bytes: &'a [u8],
    from: SocketAddrV4,
    master: SocketAddrV4,
    now: Instant,
}
