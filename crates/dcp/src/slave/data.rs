//! The data sequence: DAT_input_output and DAT_parameter taken or dropped by their sequence
//! ids (duplicates and older PDUs dropped, gaps counted against `maxConsecMissedPdus`), and the
//! outputs sent.

use super::*;

impl Slave {
    pub(super) fn send_outputs(&mut self, initialization: bool, out: &mut Outbox) {
        for (&id, positions) in &self.config.outputs {
            let scope = self.config.scopes.get(&id).copied();
            let wanted = match scope {
                Some(Scope::InitializationRunNonRealTime) | None => true,
                Some(Scope::Initialization) => initialization,
                Some(Scope::RunNonRealTime) => !initialization,
            };
            let Some(&to) = self.config.targets.get(&id) else {
                continue;
            };
            if !wanted {
                continue;
            }
            let desc = &self.settings.description;
            let mut payload_bytes = Vec::with_capacity(8 * positions.len());
            for &vr in positions.values() {
                let t = desc.by_vr(vr).map_or(DataType::Float64, |v| v.data_type);
                payload::put(
                    &mut payload_bytes,
                    t,
                    self.values.get(&vr).copied().unwrap_or(0.0),
                );
            }
            let seq = self.out_seq.entry(id).or_insert(0);
            let pdu = Pdu::DatInputOutput {
                pdu_seq_id: *seq,
                data_id: id,
                payload: payload_bytes,
            };
            *seq = seq.wrapping_add(1);
            out.push(to, &pdu);
        }
    }

    /// The most consecutive data PDUs carrying `positions` that may go missing: the smallest
    /// `maxConsecMissedPdus` of the variables configured there.
    pub(super) fn missed_limit(&self, positions: &BTreeMap<u16, (u64, DataType)>) -> Option<u32> {
        let desc = &self.settings.description;
        positions
            .values()
            .filter_map(|&(vr, _)| desc.by_vr(vr).and_then(|v| v.max_consec_missed_pdus))
            .min()
    }

    /// Whether data PDUs (inputs, tunable parameters) are taken in the current state: from
    /// CONFIGURED to COMPUTED, the states of a configured run.
    pub(super) fn receives_data(&self) -> bool {
        matches!(
            self.state,
            State::Configured
                | State::Initializing
                | State::Initialized
                | State::Synchronizing
                | State::Synchronized
                | State::Running
                | State::Computing
                | State::Computed
        )
    }

    /// A data PDU: DAT_input_output (`Data::Inputs`) or DAT_parameter (`Data::Tunables`),
    /// taken at once; the application reads the values with `value` at its next step. One set
    /// of sequence rules for both: a duplicate or older PDU is dropped and counted, never a
    /// fault; a gap is counted and limited by the smallest `maxConsecMissedPdus` of the
    /// variables the PDU carries. DCP 1.0 acknowledges no DAT PDU: a lost one is known to the
    /// slave only by the gap the next one shows (docs/dcp.md, "Tunable parameters").
    pub(super) fn on_data(
        &mut self,
        kind: Data,
        seq: u16,
        id: u16,
        payload_bytes: &[u8],
        out: &mut Outbox,
    ) -> Option<Event> {
        // (fields, not methods: the configuration stays borrowed while the counters change)
        let (table, last_seen) = match kind {
            Data::Inputs => (&self.config.inputs, &self.last_in_seq),
            Data::Tunables => (&self.config.tunables, &self.last_param_seq),
        };
        let Some(positions) = table.get(&id) else {
            self.counters.malformed += 1;
            return None;
        };
        if !self.receives_data() {
            self.counters.malformed += 1;
            return None;
        }
        let missed = match last_seen.get(&id) {
            Some(&last) if !newer(seq, last) => {
                self.counters.stale_data += 1;
                return None;
            }
            Some(&last) => u32::from(seq.wrapping_sub(last)) - 1,
            None => 0,
        };
        let types: Vec<DataType> = positions.values().map(|&(_, t)| t).collect();
        let limit = self.missed_limit(positions);
        let Ok(values) = payload::read(&types, payload_bytes) else {
            self.counters.malformed += 1;
            return None;
        };
        self.counters.missed_data += u64::from(missed);
        match kind {
            Data::Inputs => self.last_in_seq.insert(id, seq),
            Data::Tunables => self.last_param_seq.insert(id, seq),
        };
        if let Some(limit) = limit
            && missed > limit
        {
            let (pdus, of) = match kind {
                Data::Inputs => ("input", "data id"),
                Data::Tunables => ("DAT_parameter", "param id"),
            };
            return self.trip(
                ErrorCode::ProtocolErrorGeneric,
                format!(
                    "{missed} consecutive {pdus} PDUs of {of} {id} missing (maxConsecMissedPdus {limit}): safe state"
                ),
                out,
            );
        }
        let table = match kind {
            Data::Inputs => &self.config.inputs,
            Data::Tunables => &self.config.tunables,
        };
        for (&(vr, _), x) in table.get(&id)?.values().zip(values) {
            self.values.insert(vr, x);
        }
        if kind == Data::Inputs {
            self.fresh.insert(id, true);
        }
        None
    }
}
