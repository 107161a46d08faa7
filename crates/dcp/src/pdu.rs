//! Every PDU of DCP 1.0 section 3.3.7 and its wire format: the type_id at byte 0, then the
//! fields at the positions of the standard's tables, little endian throughout (section
//! 3.1.11). IPv4 addresses of the UDP network-information PDUs are a little-endian uint32 like
//! every other integer (127.0.0.1 is `01 00 00 7f` on the wire, as DCPLib sends it).
//!
//! `Pdu::decode` checks the length against the type (a fixed-size PDU of another length is
//! INVALID_LENGTH, an unknown type_id NOT_SUPPORTED_PDU, anything above `MAX_PDU_SIZE`
//! NOT_SUPPORTED_PDU_SIZE) and never panics. Field values (a state id, a data type) are kept
//! as raw numbers: judging them is the state machine's job, which answers with its own codes.

use crate::ids::ErrorCode;

/// The largest PDU accepted: the largest UDP/IPv4 payload.
pub const MAX_PDU_SIZE: usize = 65_507;

/// A PDU that cannot be read, with the error code a DCP slave reports for it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DecodeError {
    /// The error code a slave answers with.
    pub code: ErrorCode,
    /// What is wrong with the PDU.
    pub message: String,
}

impl std::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:?} (0x{:04X}): {}",
            self.code, self.code as u16, self.message
        )
    }
}

impl std::error::Error for DecodeError {}

/// Transport-specific part of the network-information PDUs for the IPv4 protocols.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ipv4Endpoint {
    /// The transport_protocol field (table 12).
    pub transport_protocol: u8,
    /// The UDP port.
    pub port: u16,
    /// The address as the uint32 of the wire (little endian): 127.0.0.1 is 0x7f00_0001.
    pub ip_address: u32,
}

impl Ipv4Endpoint {
    /// The endpoint of `addr` for `transport_protocol`.
    pub fn new(transport_protocol: u8, addr: std::net::SocketAddrV4) -> Self {
        Ipv4Endpoint {
            transport_protocol,
            port: addr.port(),
            ip_address: u32::from(*addr.ip()),
        }
    }

    /// The socket address the endpoint names.
    pub fn socket_addr(&self) -> std::net::SocketAddrV4 {
        std::net::SocketAddrV4::new(self.ip_address.into(), self.port)
    }
}

/// A field of a PDU as it travels: its size on the wire and its little-endian form.
trait Wire: Sized {
    const SIZE: usize;
    fn put(&self, out: &mut Vec<u8>);
    /// Reads the field; the caller has checked that `SIZE` bytes are there.
    fn get(r: &mut Reader) -> Self;
}

macro_rules! wire_int {
    ($($t:ty),*) => {$(
        impl Wire for $t {
            const SIZE: usize = std::mem::size_of::<$t>();
            fn put(&self, out: &mut Vec<u8>) {
                out.extend_from_slice(&self.to_le_bytes());
            }
            fn get(r: &mut Reader) -> Self {
                <$t>::from_le_bytes(r.array())
            }
        }
    )*};
}
wire_int!(u8, u16, u32, u64, i64);

impl Wire for [u8; 16] {
    const SIZE: usize = 16;
    fn put(&self, out: &mut Vec<u8>) {
        out.extend_from_slice(self);
    }
    fn get(r: &mut Reader) -> Self {
        r.array()
    }
}

impl Wire for Ipv4Endpoint {
    const SIZE: usize = 7;
    fn put(&self, out: &mut Vec<u8>) {
        self.transport_protocol.put(out);
        self.port.put(out);
        self.ip_address.put(out);
    }
    fn get(r: &mut Reader) -> Self {
        Ipv4Endpoint {
            transport_protocol: Wire::get(r),
            port: Wire::get(r),
            ip_address: Wire::get(r),
        }
    }
}

/// What every request PDU (STC_, CFG_, INF_) begins with (section 3.3.7): the control
/// sequence id, the receiver and, for an STC_ PDU, the state id the master expects the slave
/// in. Read from the `pdus!` table by [`Pdu::request_header`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RequestHeader {
    /// The control sequence id.
    pub pdu_seq_id: u16,
    /// The slave the request is for.
    pub receiver: u8,
    /// The state id of an STC_ request; None for CFG_ and INF_.
    pub state_id: Option<u8>,
}

/// The one table of the PDUs: each line gives the variant, its type_id constant and value,
/// the standard's name, and the fields in wire order after the type_id (`; tail` names a
/// variable-length byte tail that runs to the end of the datagram). The enum, `type_id`, the
/// encoder, the length check and the decoder are all generated from it, so a field is written
/// once.
macro_rules! pdus {
    ($(
        $(#[$doc:meta])*
        $variant:ident = $id:ident($code:literal, $name:literal) {
            $($field:ident: $ty:ty),* $(; $tail:ident)?
        }
    )*) => {
        /// The PDUs of DCP 1.0 (section 3.3.7), named as in the standard; each field is the
        /// standard's field of that name, in its table's order.
        #[derive(Clone, Debug, PartialEq)]
        #[allow(missing_docs)] // the fields are the standard's, named as in its tables
        pub enum Pdu {
            $(
                $(#[$doc])*
                $variant { $($field: $ty,)* $($tail: Vec<u8>,)? },
            )*
        }

        /// type_ids (section 3.3.5).
        pub mod type_id {
            $(
                #[doc = concat!("The type_id of ", $name, ".")]
                pub const $id: u8 = $code;
            )*
        }

        impl Pdu {
            /// The type_id of this PDU.
            pub fn type_id(&self) -> u8 {
                match self {
                    $(Pdu::$variant { .. } => type_id::$id,)*
                }
            }

            /// The standard's name of this PDU (`STC_register`, ...).
            pub fn name(&self) -> &'static str {
                match self {
                    $(Pdu::$variant { .. } => $name,)*
                }
            }

            /// Appends the wire form to `out`.
            pub fn encode_into(&self, out: &mut Vec<u8>) {
                out.push(self.type_id());
                match self {
                    $(
                        Pdu::$variant { $($field,)* $($tail,)? } => {
                            $(Wire::put($field, out);)*
                            $(out.extend_from_slice($tail);)?
                        }
                    )*
                }
            }

            /// The control sequence id, the receiver and (for an STC_ PDU) the state id of a
            /// request PDU (every STC_, CFG_ and INF_ PDU: the ones whose fields begin
            /// `pdu_seq_id, receiver`); None for a response or a data PDU.
            pub fn request_header(&self) -> Option<RequestHeader> {
                $(
                    if let Pdu::$variant { .. } = self {
                        return pdus!(@header self $variant [$($field)*]);
                    }
                )*
                None
            }

            /// The name of the PDU with this type_id, its length (with a variable tail: the
            /// least) and whether it has a variable tail; None for a type_id DCP 1.0 lacks.
            fn layout(id: u8) -> Option<(&'static str, usize, bool)> {
                match id {
                    $(type_id::$id => Some((
                        $name,
                        1 $(+ <$ty as Wire>::SIZE)*,
                        pdus!(@has_tail $($tail)?),
                    )),)*
                    _ => None,
                }
            }

            /// The fields after the type_id `id`, whose length `layout` has checked (struct
            /// fields are evaluated in the order written, which is the wire order).
            fn decode_fields(id: u8, r: &mut Reader) -> Option<Pdu> {
                match id {
                    $(type_id::$id => Some(Pdu::$variant {
                        $($field: Wire::get(r),)*
                        $($tail: r.rest(),)?
                    }),)*
                    _ => None,
                }
            }
        }
    };
    (@header $pdu:ident $variant:ident [pdu_seq_id receiver state_id $($rest:ident)*]) => {
        match $pdu {
            Pdu::$variant { pdu_seq_id, receiver, state_id, .. } => Some(RequestHeader {
                pdu_seq_id: *pdu_seq_id,
                receiver: *receiver,
                state_id: Some(*state_id),
            }),
            _ => None,
        }
    };
    (@header $pdu:ident $variant:ident [pdu_seq_id receiver $($rest:ident)*]) => {
        match $pdu {
            Pdu::$variant { pdu_seq_id, receiver, .. } => Some(RequestHeader {
                pdu_seq_id: *pdu_seq_id,
                receiver: *receiver,
                state_id: None,
            }),
            _ => None,
        }
    };
    (@header $pdu:ident $variant:ident [$($other:ident)*]) => { None };
    (@has_tail) => { false };
    (@has_tail $tail:ident) => { true };
}

pdus! {
    /// Registers the slave with the master.
    StcRegister = STC_REGISTER(0x01, "STC_register") {
        pdu_seq_id: u16, receiver: u8, state_id: u8, slave_uuid: [u8; 16], op_mode: u8,
        major_version: u8, minor_version: u8
    }
    /// Releases the slave.
    StcDeregister = STC_DEREGISTER(0x02, "STC_deregister") {
        pdu_seq_id: u16, receiver: u8, state_id: u8
    }
    /// Configuration done: the slave prepares.
    StcPrepare = STC_PREPARE(0x03, "STC_prepare") { pdu_seq_id: u16, receiver: u8, state_id: u8 }
    /// The slave applies its configuration.
    StcConfigure = STC_CONFIGURE(0x04, "STC_configure") {
        pdu_seq_id: u16, receiver: u8, state_id: u8
    }
    /// The slave initialises its model.
    StcInitialize = STC_INITIALIZE(0x05, "STC_initialize") {
        pdu_seq_id: u16, receiver: u8, state_id: u8
    }
    /// Synchronise, then run; `time` is the start time (negative: INVALID_START_TIME).
    StcRun = STC_RUN(0x06, "STC_run") { pdu_seq_id: u16, receiver: u8, state_id: u8, time: i64 }
    /// NRT: compute `steps` steps.
    StcDoStep = STC_DO_STEP(0x07, "STC_do_step") {
        pdu_seq_id: u16, receiver: u8, state_id: u8, steps: u32
    }
    /// Send the outputs (from Initialized; in NRT also after a step).
    StcSendOutputs = STC_SEND_OUTPUTS(0x08, "STC_send_outputs") {
        pdu_seq_id: u16, receiver: u8, state_id: u8
    }
    /// Stop the simulation.
    StcStop = STC_STOP(0x09, "STC_stop") { pdu_seq_id: u16, receiver: u8, state_id: u8 }
    /// From Stopped or ErrorResolved back to Configuration.
    StcReset = STC_RESET(0x0A, "STC_reset") { pdu_seq_id: u16, receiver: u8, state_id: u8 }
    /// Asks for the slave's state (also the heartbeat).
    InfState = INF_STATE(0x80, "INF_state") { pdu_seq_id: u16, receiver: u8 }
    /// Asks for the slave's last error.
    InfError = INF_ERROR(0x81, "INF_error") { pdu_seq_id: u16, receiver: u8 }
    /// Asks for up to `log_max_num` log entries of `log_category`.
    InfLog = INF_LOG(0x82, "INF_log") {
        pdu_seq_id: u16, receiver: u8, log_category: u8, log_max_num: u8
    }
    /// The time resolution: one step is `numerator / denominator` seconds.
    CfgTimeRes = CFG_TIME_RES(0x20, "CFG_time_res") {
        pdu_seq_id: u16, receiver: u8, numerator: u32, denominator: u32
    }
    /// The steps between two outputs of the data id.
    CfgSteps = CFG_STEPS(0x21, "CFG_steps") {
        pdu_seq_id: u16, receiver: u8, steps: u32, data_id: u16
    }
    /// An input at `pos` of the data id's payload, carried as `source_data_type`.
    CfgInput = CFG_INPUT(0x22, "CFG_input") {
        pdu_seq_id: u16, receiver: u8, data_id: u16, pos: u16, target_vr: u64,
        source_data_type: u8
    }
    /// An output at `pos` of the data id's payload.
    CfgOutput = CFG_OUTPUT(0x23, "CFG_output") {
        pdu_seq_id: u16, receiver: u8, data_id: u16, pos: u16, source_vr: u64
    }
    /// Forget the configuration.
    CfgClear = CFG_CLEAR(0x24, "CFG_clear") { pdu_seq_id: u16, receiver: u8 }
    /// Where the slave sends the data id's outputs.
    CfgTargetNetworkInformation = CFG_TARGET_NETWORK_INFORMATION(0x25, "CFG_target_network_information") {
        pdu_seq_id: u16, receiver: u8, data_id: u16, endpoint: Ipv4Endpoint
    }
    /// Where the slave receives the data id's inputs.
    CfgSourceNetworkInformation = CFG_SOURCE_NETWORK_INFORMATION(0x26, "CFG_source_network_information") {
        pdu_seq_id: u16, receiver: u8, data_id: u16, endpoint: Ipv4Endpoint
    }
    /// A parameter value, carried as `source_data_type` in `payload`.
    CfgParameter = CFG_PARAMETER(0x27, "CFG_parameter") {
        pdu_seq_id: u16, receiver: u8, parameter_vr: u64, source_data_type: u8; payload
    }
    /// A tunable parameter at `pos` of the param id's DAT_parameter payload.
    CfgTunableParameter = CFG_TUNABLE_PARAMETER(0x28, "CFG_tunable_parameter") {
        pdu_seq_id: u16, receiver: u8, param_id: u16, pos: u16, parameter_vr: u64,
        source_data_type: u8
    }
    /// Where the slave receives the param id's DAT_parameter.
    CfgParamNetworkInformation = CFG_PARAM_NETWORK_INFORMATION(0x29, "CFG_param_network_information") {
        pdu_seq_id: u16, receiver: u8, param_id: u16, endpoint: Ipv4Endpoint
    }
    /// Which log entries the slave keeps or notifies.
    CfgLogging = CFG_LOGGING(0x2A, "CFG_logging") {
        pdu_seq_id: u16, receiver: u8, log_category: u8, log_level: u8, log_mode: u8
    }
    /// In which states the data id's outputs are sent.
    CfgScope = CFG_SCOPE(0x2B, "CFG_scope") { pdu_seq_id: u16, receiver: u8, data_id: u16, scope: u8 }
    /// A request accepted.
    RspAck = RSP_ACK(0xB0, "RSP_ack") { resp_seq_id: u16, sender: u8 }
    /// A request refused, with the sequence id expected and the reason.
    RspNack = RSP_NACK(0xB1, "RSP_nack") {
        resp_seq_id: u16, sender: u8, exp_seq_id: u16, error_code: u16
    }
    /// The answer to INF_state.
    RspStateAck = RSP_STATE_ACK(0xB2, "RSP_state_ack") { resp_seq_id: u16, sender: u8, state_id: u8 }
    /// The answer to INF_error.
    RspErrorAck = RSP_ERROR_ACK(0xB3, "RSP_error_ack") {
        resp_seq_id: u16, sender: u8, error_code: u16
    }
    /// The answer to INF_log, its entries as sent.
    RspLogAck = RSP_LOG_ACK(0xB4, "RSP_log_ack") { resp_seq_id: u16, sender: u8; log_entries }
    /// The slave entered a state.
    NtfStateChanged = NTF_STATE_CHANGED(0xE0, "NTF_state_changed") { sender: u8, state_id: u8 }
    /// A log entry: its template and its arguments as sent.
    NtfLog = NTF_LOG(0xE1, "NTF_log") { sender: u8, time: i64, log_template_id: u8; log_arg_val }
    /// Inputs or outputs of a data id.
    DatInputOutput = DAT_INPUT_OUTPUT(0xF0, "DAT_input_output") {
        pdu_seq_id: u16, data_id: u16; payload
    }
    /// Tunable parameters of a param id.
    DatParameter = DAT_PARAMETER(0xF1, "DAT_parameter") { pdu_seq_id: u16, param_id: u16; payload }
}

/// Little-endian reader over a PDU whose length has been checked.
struct Reader<'a>(&'a [u8], usize);

impl Reader<'_> {
    fn array<const N: usize>(&mut self) -> [u8; N] {
        let mut a = [0u8; N];
        a.copy_from_slice(&self.0[self.1..self.1 + N]);
        self.1 += N;
        a
    }
    fn rest(&mut self) -> Vec<u8> {
        let r = self.0[self.1..].to_vec();
        self.1 = self.0.len();
        r
    }
}

fn invalid_length(name: &str, len: usize, expected: &str) -> DecodeError {
    DecodeError {
        code: ErrorCode::InvalidLength,
        message: format!("{name} of {len} bytes, expected {expected}"),
    }
}

impl Pdu {
    /// The control sequence id a response (RSP_*) answers; None for any other PDU.
    pub fn response_seq_id(&self) -> Option<u16> {
        use Pdu::*;
        match self {
            RspAck { resp_seq_id, .. }
            | RspNack { resp_seq_id, .. }
            | RspStateAck { resp_seq_id, .. }
            | RspErrorAck { resp_seq_id, .. }
            | RspLogAck { resp_seq_id, .. } => Some(*resp_seq_id),
            _ => None,
        }
    }

    /// The `sender` (the slave's DCP id) of a response or notification, if it is one.
    pub fn sender(&self) -> Option<u8> {
        use Pdu::*;
        match self {
            RspAck { sender, .. }
            | RspNack { sender, .. }
            | RspStateAck { sender, .. }
            | RspErrorAck { sender, .. }
            | RspLogAck { sender, .. }
            | NtfStateChanged { sender, .. }
            | NtfLog { sender, .. } => Some(*sender),
            _ => None,
        }
    }

    /// The wire form.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(32);
        self.encode_into(&mut out);
        out
    }

    /// Reads one PDU (one UDP datagram). Never panics.
    pub fn decode(bytes: &[u8]) -> Result<Pdu, DecodeError> {
        let len = bytes.len();
        if len > MAX_PDU_SIZE {
            return Err(DecodeError {
                code: ErrorCode::NotSupportedPduSize,
                message: format!("a PDU of {len} bytes exceeds the maximum of {MAX_PDU_SIZE}"),
            });
        }
        let Some(&id) = bytes.first() else {
            return Err(invalid_length("an empty PDU", 0, "at least 1"));
        };
        let not_supported = || DecodeError {
            code: ErrorCode::NotSupportedPdu,
            message: format!("type_id 0x{id:02X} is not a PDU of DCP 1.0"),
        };
        let (name, need, variable) = Pdu::layout(id).ok_or_else(not_supported)?;
        if (variable && len < need) || (!variable && len != need) {
            let expected = if variable {
                format!("at least {need}")
            } else {
                need.to_string()
            };
            return Err(invalid_length(name, len, &expected));
        }
        Pdu::decode_fields(id, &mut Reader(bytes, 1)).ok_or_else(not_supported)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every request carries its control sequence id and receiver, an STC_ one its state id;
    /// responses and data PDUs have no request header.
    #[test]
    fn request_headers_come_from_the_table() {
        let stc = Pdu::StcDoStep {
            pdu_seq_id: 7,
            receiver: 3,
            state_id: 9,
            steps: 1,
        };
        assert_eq!(
            stc.request_header(),
            Some(RequestHeader {
                pdu_seq_id: 7,
                receiver: 3,
                state_id: Some(9)
            })
        );
        let cfg = Pdu::CfgClear {
            pdu_seq_id: 65_535,
            receiver: 1,
        };
        assert_eq!(
            cfg.request_header(),
            Some(RequestHeader {
                pdu_seq_id: 65_535,
                receiver: 1,
                state_id: None
            })
        );
        let inf = Pdu::InfLog {
            pdu_seq_id: 2,
            receiver: 4,
            log_category: 0,
            log_max_num: 1,
        };
        assert_eq!(inf.request_header().map(|h| h.receiver), Some(4));
        let ack = Pdu::RspAck {
            resp_seq_id: 7,
            sender: 3,
        };
        assert_eq!(ack.request_header(), None);
        let data = Pdu::DatInputOutput {
            data_id: 1,
            pdu_seq_id: 0,
            payload: vec![],
        };
        assert_eq!(data.request_header(), None);
    }

    /// The lengths the table gives each PDU are those of the standard's tables (section
    /// 3.3.7; with a variable tail, the least).
    #[test]
    fn the_table_gives_each_pdu_the_standards_length() {
        use type_id::*;
        let standard = [
            (STC_REGISTER, 24, false),
            (STC_DEREGISTER, 5, false),
            (STC_PREPARE, 5, false),
            (STC_CONFIGURE, 5, false),
            (STC_INITIALIZE, 5, false),
            (STC_RUN, 13, false),
            (STC_DO_STEP, 9, false),
            (STC_SEND_OUTPUTS, 5, false),
            (STC_STOP, 5, false),
            (STC_RESET, 5, false),
            (INF_STATE, 4, false),
            (INF_ERROR, 4, false),
            (INF_LOG, 6, false),
            (CFG_TIME_RES, 12, false),
            (CFG_STEPS, 10, false),
            (CFG_INPUT, 17, false),
            (CFG_OUTPUT, 16, false),
            (CFG_CLEAR, 4, false),
            (CFG_TARGET_NETWORK_INFORMATION, 13, false),
            (CFG_SOURCE_NETWORK_INFORMATION, 13, false),
            (CFG_PARAMETER, 13, true),
            (CFG_TUNABLE_PARAMETER, 17, false),
            (CFG_PARAM_NETWORK_INFORMATION, 13, false),
            (CFG_LOGGING, 7, false),
            (CFG_SCOPE, 7, false),
            (RSP_ACK, 4, false),
            (RSP_NACK, 8, false),
            (RSP_STATE_ACK, 5, false),
            (RSP_ERROR_ACK, 6, false),
            (RSP_LOG_ACK, 4, true),
            (NTF_STATE_CHANGED, 3, false),
            (NTF_LOG, 11, true),
            (DAT_INPUT_OUTPUT, 5, true),
            (DAT_PARAMETER, 5, true),
        ];
        for (id, len, tail) in standard {
            let (name, need, variable) = Pdu::layout(id).unwrap();
            assert_eq!((need, variable), (len, tail), "{name}");
        }
        let known = (0..=255u8).filter(|&id| Pdu::layout(id).is_some()).count();
        assert_eq!(known, standard.len());
    }
}
