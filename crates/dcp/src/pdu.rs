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
    pub code: ErrorCode,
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
    pub transport_protocol: u8,
    pub port: u16,
    /// The address as the uint32 of the wire (little endian): 127.0.0.1 is 0x7f00_0001.
    pub ip_address: u32,
}

impl Ipv4Endpoint {
    pub fn new(transport_protocol: u8, addr: std::net::SocketAddrV4) -> Self {
        Ipv4Endpoint {
            transport_protocol,
            port: addr.port(),
            ip_address: u32::from(*addr.ip()),
        }
    }

    pub fn socket_addr(&self) -> std::net::SocketAddrV4 {
        std::net::SocketAddrV4::new(self.ip_address.into(), self.port)
    }
}

/// The PDUs of DCP 1.0 (section 3.3.7), named as in the standard.
#[derive(Clone, Debug, PartialEq)]
pub enum Pdu {
    StcRegister {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
        slave_uuid: [u8; 16],
        op_mode: u8,
        major_version: u8,
        minor_version: u8,
    },
    StcDeregister {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    StcPrepare {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    StcConfigure {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    StcInitialize {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    StcRun {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
        time: i64,
    },
    StcDoStep {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
        steps: u32,
    },
    StcSendOutputs {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    StcStop {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    StcReset {
        pdu_seq_id: u16,
        receiver: u8,
        state_id: u8,
    },
    InfState {
        pdu_seq_id: u16,
        receiver: u8,
    },
    InfError {
        pdu_seq_id: u16,
        receiver: u8,
    },
    InfLog {
        pdu_seq_id: u16,
        receiver: u8,
        log_category: u8,
        log_max_num: u8,
    },
    CfgTimeRes {
        pdu_seq_id: u16,
        receiver: u8,
        numerator: u32,
        denominator: u32,
    },
    CfgSteps {
        pdu_seq_id: u16,
        receiver: u8,
        steps: u32,
        data_id: u16,
    },
    CfgInput {
        pdu_seq_id: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        target_vr: u64,
        source_data_type: u8,
    },
    CfgOutput {
        pdu_seq_id: u16,
        receiver: u8,
        data_id: u16,
        pos: u16,
        source_vr: u64,
    },
    CfgClear {
        pdu_seq_id: u16,
        receiver: u8,
    },
    CfgTargetNetworkInformation {
        pdu_seq_id: u16,
        receiver: u8,
        data_id: u16,
        endpoint: Ipv4Endpoint,
    },
    CfgSourceNetworkInformation {
        pdu_seq_id: u16,
        receiver: u8,
        data_id: u16,
        endpoint: Ipv4Endpoint,
    },
    CfgParameter {
        pdu_seq_id: u16,
        receiver: u8,
        parameter_vr: u64,
        source_data_type: u8,
        payload: Vec<u8>,
    },
    CfgTunableParameter {
        pdu_seq_id: u16,
        receiver: u8,
        param_id: u16,
        pos: u16,
        parameter_vr: u64,
        source_data_type: u8,
    },
    CfgParamNetworkInformation {
        pdu_seq_id: u16,
        receiver: u8,
        param_id: u16,
        endpoint: Ipv4Endpoint,
    },
    CfgLogging {
        pdu_seq_id: u16,
        receiver: u8,
        log_category: u8,
        log_level: u8,
        log_mode: u8,
    },
    CfgScope {
        pdu_seq_id: u16,
        receiver: u8,
        data_id: u16,
        scope: u8,
    },
    RspAck {
        resp_seq_id: u16,
        sender: u8,
    },
    RspNack {
        resp_seq_id: u16,
        sender: u8,
        exp_seq_id: u16,
        error_code: u16,
    },
    RspStateAck {
        resp_seq_id: u16,
        sender: u8,
        state_id: u8,
    },
    RspErrorAck {
        resp_seq_id: u16,
        sender: u8,
        error_code: u16,
    },
    RspLogAck {
        resp_seq_id: u16,
        sender: u8,
        log_entries: Vec<u8>,
    },
    NtfStateChanged {
        sender: u8,
        state_id: u8,
    },
    NtfLog {
        sender: u8,
        time: i64,
        log_template_id: u8,
        log_arg_val: Vec<u8>,
    },
    DatInputOutput {
        pdu_seq_id: u16,
        data_id: u16,
        payload: Vec<u8>,
    },
    DatParameter {
        pdu_seq_id: u16,
        param_id: u16,
        payload: Vec<u8>,
    },
}

/// type_ids (section 3.3.5).
pub mod type_id {
    pub const STC_REGISTER: u8 = 0x01;
    pub const STC_DEREGISTER: u8 = 0x02;
    pub const STC_PREPARE: u8 = 0x03;
    pub const STC_CONFIGURE: u8 = 0x04;
    pub const STC_INITIALIZE: u8 = 0x05;
    pub const STC_RUN: u8 = 0x06;
    pub const STC_DO_STEP: u8 = 0x07;
    pub const STC_SEND_OUTPUTS: u8 = 0x08;
    pub const STC_STOP: u8 = 0x09;
    pub const STC_RESET: u8 = 0x0A;
    pub const CFG_TIME_RES: u8 = 0x20;
    pub const CFG_STEPS: u8 = 0x21;
    pub const CFG_INPUT: u8 = 0x22;
    pub const CFG_OUTPUT: u8 = 0x23;
    pub const CFG_CLEAR: u8 = 0x24;
    pub const CFG_TARGET_NETWORK_INFORMATION: u8 = 0x25;
    pub const CFG_SOURCE_NETWORK_INFORMATION: u8 = 0x26;
    pub const CFG_PARAMETER: u8 = 0x27;
    pub const CFG_TUNABLE_PARAMETER: u8 = 0x28;
    pub const CFG_PARAM_NETWORK_INFORMATION: u8 = 0x29;
    pub const CFG_LOGGING: u8 = 0x2A;
    pub const CFG_SCOPE: u8 = 0x2B;
    pub const INF_STATE: u8 = 0x80;
    pub const INF_ERROR: u8 = 0x81;
    pub const INF_LOG: u8 = 0x82;
    pub const RSP_ACK: u8 = 0xB0;
    pub const RSP_NACK: u8 = 0xB1;
    pub const RSP_STATE_ACK: u8 = 0xB2;
    pub const RSP_ERROR_ACK: u8 = 0xB3;
    pub const RSP_LOG_ACK: u8 = 0xB4;
    pub const NTF_STATE_CHANGED: u8 = 0xE0;
    pub const NTF_LOG: u8 = 0xE1;
    pub const DAT_INPUT_OUTPUT: u8 = 0xF0;
    pub const DAT_PARAMETER: u8 = 0xF1;
}

/// Little-endian reader over a PDU whose length has been checked.
struct Reader<'a>(&'a [u8], usize);

impl Reader<'_> {
    fn u8(&mut self) -> u8 {
        let x = self.0[self.1];
        self.1 += 1;
        x
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.array())
    }
    fn u64(&mut self) -> u64 {
        u64::from_le_bytes(self.array())
    }
    fn i64(&mut self) -> i64 {
        i64::from_le_bytes(self.array())
    }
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
    fn endpoint(&mut self) -> Ipv4Endpoint {
        Ipv4Endpoint {
            transport_protocol: self.u8(),
            port: self.u16(),
            ip_address: self.u32(),
        }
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

    /// The type_id of this PDU.
    pub fn type_id(&self) -> u8 {
        use Pdu::*;
        use type_id::*;
        match self {
            StcRegister { .. } => STC_REGISTER,
            StcDeregister { .. } => STC_DEREGISTER,
            StcPrepare { .. } => STC_PREPARE,
            StcConfigure { .. } => STC_CONFIGURE,
            StcInitialize { .. } => STC_INITIALIZE,
            StcRun { .. } => STC_RUN,
            StcDoStep { .. } => STC_DO_STEP,
            StcSendOutputs { .. } => STC_SEND_OUTPUTS,
            StcStop { .. } => STC_STOP,
            StcReset { .. } => STC_RESET,
            InfState { .. } => INF_STATE,
            InfError { .. } => INF_ERROR,
            InfLog { .. } => INF_LOG,
            CfgTimeRes { .. } => CFG_TIME_RES,
            CfgSteps { .. } => CFG_STEPS,
            CfgInput { .. } => CFG_INPUT,
            CfgOutput { .. } => CFG_OUTPUT,
            CfgClear { .. } => CFG_CLEAR,
            CfgTargetNetworkInformation { .. } => CFG_TARGET_NETWORK_INFORMATION,
            CfgSourceNetworkInformation { .. } => CFG_SOURCE_NETWORK_INFORMATION,
            CfgParameter { .. } => CFG_PARAMETER,
            CfgTunableParameter { .. } => CFG_TUNABLE_PARAMETER,
            CfgParamNetworkInformation { .. } => CFG_PARAM_NETWORK_INFORMATION,
            CfgLogging { .. } => CFG_LOGGING,
            CfgScope { .. } => CFG_SCOPE,
            RspAck { .. } => RSP_ACK,
            RspNack { .. } => RSP_NACK,
            RspStateAck { .. } => RSP_STATE_ACK,
            RspErrorAck { .. } => RSP_ERROR_ACK,
            RspLogAck { .. } => RSP_LOG_ACK,
            NtfStateChanged { .. } => NTF_STATE_CHANGED,
            NtfLog { .. } => NTF_LOG,
            DatInputOutput { .. } => DAT_INPUT_OUTPUT,
            DatParameter { .. } => DAT_PARAMETER,
        }
    }

    /// Appends the wire form to `out`.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        use Pdu::*;
        out.push(self.type_id());
        let ep = |out: &mut Vec<u8>, e: &Ipv4Endpoint| {
            out.push(e.transport_protocol);
            out.extend_from_slice(&e.port.to_le_bytes());
            out.extend_from_slice(&e.ip_address.to_le_bytes());
        };
        match self {
            StcRegister {
                pdu_seq_id,
                receiver,
                state_id,
                slave_uuid,
                op_mode,
                major_version,
                minor_version,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&[*receiver, *state_id]);
                out.extend_from_slice(slave_uuid);
                out.extend_from_slice(&[*op_mode, *major_version, *minor_version]);
            }
            StcDeregister {
                pdu_seq_id,
                receiver,
                state_id,
            }
            | StcPrepare {
                pdu_seq_id,
                receiver,
                state_id,
            }
            | StcConfigure {
                pdu_seq_id,
                receiver,
                state_id,
            }
            | StcInitialize {
                pdu_seq_id,
                receiver,
                state_id,
            }
            | StcSendOutputs {
                pdu_seq_id,
                receiver,
                state_id,
            }
            | StcStop {
                pdu_seq_id,
                receiver,
                state_id,
            }
            | StcReset {
                pdu_seq_id,
                receiver,
                state_id,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&[*receiver, *state_id]);
            }
            StcRun {
                pdu_seq_id,
                receiver,
                state_id,
                time,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&[*receiver, *state_id]);
                out.extend_from_slice(&time.to_le_bytes());
            }
            StcDoStep {
                pdu_seq_id,
                receiver,
                state_id,
                steps,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&[*receiver, *state_id]);
                out.extend_from_slice(&steps.to_le_bytes());
            }
            InfState {
                pdu_seq_id,
                receiver,
            }
            | InfError {
                pdu_seq_id,
                receiver,
            }
            | CfgClear {
                pdu_seq_id,
                receiver,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
            }
            InfLog {
                pdu_seq_id,
                receiver,
                log_category,
                log_max_num,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&[*receiver, *log_category, *log_max_num]);
            }
            CfgTimeRes {
                pdu_seq_id,
                receiver,
                numerator,
                denominator,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&numerator.to_le_bytes());
                out.extend_from_slice(&denominator.to_le_bytes());
            }
            CfgSteps {
                pdu_seq_id,
                receiver,
                steps,
                data_id,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&steps.to_le_bytes());
                out.extend_from_slice(&data_id.to_le_bytes());
            }
            CfgInput {
                pdu_seq_id,
                receiver,
                data_id,
                pos,
                target_vr,
                source_data_type,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.extend_from_slice(&pos.to_le_bytes());
                out.extend_from_slice(&target_vr.to_le_bytes());
                out.push(*source_data_type);
            }
            CfgOutput {
                pdu_seq_id,
                receiver,
                data_id,
                pos,
                source_vr,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.extend_from_slice(&pos.to_le_bytes());
                out.extend_from_slice(&source_vr.to_le_bytes());
            }
            CfgTargetNetworkInformation {
                pdu_seq_id,
                receiver,
                data_id,
                endpoint,
            }
            | CfgSourceNetworkInformation {
                pdu_seq_id,
                receiver,
                data_id,
                endpoint,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                ep(out, endpoint);
            }
            CfgParameter {
                pdu_seq_id,
                receiver,
                parameter_vr,
                source_data_type,
                payload,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&parameter_vr.to_le_bytes());
                out.push(*source_data_type);
                out.extend_from_slice(payload);
            }
            CfgTunableParameter {
                pdu_seq_id,
                receiver,
                param_id,
                pos,
                parameter_vr,
                source_data_type,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&param_id.to_le_bytes());
                out.extend_from_slice(&pos.to_le_bytes());
                out.extend_from_slice(&parameter_vr.to_le_bytes());
                out.push(*source_data_type);
            }
            CfgParamNetworkInformation {
                pdu_seq_id,
                receiver,
                param_id,
                endpoint,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&param_id.to_le_bytes());
                ep(out, endpoint);
            }
            CfgLogging {
                pdu_seq_id,
                receiver,
                log_category,
                log_level,
                log_mode,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&[*receiver, *log_category, *log_level, *log_mode]);
            }
            CfgScope {
                pdu_seq_id,
                receiver,
                data_id,
                scope,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.push(*receiver);
                out.extend_from_slice(&data_id.to_le_bytes());
                out.push(*scope);
            }
            RspAck {
                resp_seq_id,
                sender,
            } => {
                out.extend_from_slice(&resp_seq_id.to_le_bytes());
                out.push(*sender);
            }
            RspNack {
                resp_seq_id,
                sender,
                exp_seq_id,
                error_code,
            } => {
                out.extend_from_slice(&resp_seq_id.to_le_bytes());
                out.push(*sender);
                out.extend_from_slice(&exp_seq_id.to_le_bytes());
                out.extend_from_slice(&error_code.to_le_bytes());
            }
            RspStateAck {
                resp_seq_id,
                sender,
                state_id,
            } => {
                out.extend_from_slice(&resp_seq_id.to_le_bytes());
                out.extend_from_slice(&[*sender, *state_id]);
            }
            RspErrorAck {
                resp_seq_id,
                sender,
                error_code,
            } => {
                out.extend_from_slice(&resp_seq_id.to_le_bytes());
                out.push(*sender);
                out.extend_from_slice(&error_code.to_le_bytes());
            }
            RspLogAck {
                resp_seq_id,
                sender,
                log_entries,
            } => {
                out.extend_from_slice(&resp_seq_id.to_le_bytes());
                out.push(*sender);
                out.extend_from_slice(log_entries);
            }
            NtfStateChanged { sender, state_id } => out.extend_from_slice(&[*sender, *state_id]),
            NtfLog {
                sender,
                time,
                log_template_id,
                log_arg_val,
            } => {
                out.push(*sender);
                out.extend_from_slice(&time.to_le_bytes());
                out.push(*log_template_id);
                out.extend_from_slice(log_arg_val);
            }
            DatInputOutput {
                pdu_seq_id,
                data_id,
                payload,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&data_id.to_le_bytes());
                out.extend_from_slice(payload);
            }
            DatParameter {
                pdu_seq_id,
                param_id,
                payload,
            } => {
                out.extend_from_slice(&pdu_seq_id.to_le_bytes());
                out.extend_from_slice(&param_id.to_le_bytes());
                out.extend_from_slice(payload);
            }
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
        use Pdu::*;
        use type_id::*;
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
        // (name, fixed length or minimum length of a PDU with a variable tail)
        let (name, need, variable): (&str, usize, bool) = match id {
            STC_REGISTER => ("STC_register", 24, false),
            STC_DEREGISTER => ("STC_deregister", 5, false),
            STC_PREPARE => ("STC_prepare", 5, false),
            STC_CONFIGURE => ("STC_configure", 5, false),
            STC_INITIALIZE => ("STC_initialize", 5, false),
            STC_RUN => ("STC_run", 13, false),
            STC_DO_STEP => ("STC_do_step", 9, false),
            STC_SEND_OUTPUTS => ("STC_send_outputs", 5, false),
            STC_STOP => ("STC_stop", 5, false),
            STC_RESET => ("STC_reset", 5, false),
            INF_STATE => ("INF_state", 4, false),
            INF_ERROR => ("INF_error", 4, false),
            INF_LOG => ("INF_log", 6, false),
            CFG_TIME_RES => ("CFG_time_res", 12, false),
            CFG_STEPS => ("CFG_steps", 10, false),
            CFG_INPUT => ("CFG_input", 17, false),
            CFG_OUTPUT => ("CFG_output", 16, false),
            CFG_CLEAR => ("CFG_clear", 4, false),
            CFG_TARGET_NETWORK_INFORMATION => ("CFG_target_network_information", 13, false),
            CFG_SOURCE_NETWORK_INFORMATION => ("CFG_source_network_information", 13, false),
            CFG_PARAMETER => ("CFG_parameter", 13, true),
            CFG_TUNABLE_PARAMETER => ("CFG_tunable_parameter", 17, false),
            CFG_PARAM_NETWORK_INFORMATION => ("CFG_param_network_information", 13, false),
            CFG_LOGGING => ("CFG_logging", 7, false),
            CFG_SCOPE => ("CFG_scope", 7, false),
            RSP_ACK => ("RSP_ack", 4, false),
            RSP_NACK => ("RSP_nack", 8, false),
            RSP_STATE_ACK => ("RSP_state_ack", 5, false),
            RSP_ERROR_ACK => ("RSP_error_ack", 6, false),
            RSP_LOG_ACK => ("RSP_log_ack", 4, true),
            NTF_STATE_CHANGED => ("NTF_state_changed", 3, false),
            NTF_LOG => ("NTF_log", 11, true),
            DAT_INPUT_OUTPUT => ("DAT_input_output", 5, true),
            DAT_PARAMETER => ("DAT_parameter", 5, true),
            other => {
                return Err(DecodeError {
                    code: ErrorCode::NotSupportedPdu,
                    message: format!("type_id 0x{other:02X} is not a PDU of DCP 1.0"),
                });
            }
        };
        if (variable && len < need) || (!variable && len != need) {
            let expected = if variable {
                format!("at least {need}")
            } else {
                need.to_string()
            };
            return Err(invalid_length(name, len, &expected));
        }
        let mut r = Reader(bytes, 1);
        let stc = |r: &mut Reader| (r.u16(), r.u8(), r.u8());
        Ok(match id {
            STC_REGISTER => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcRegister {
                    pdu_seq_id,
                    receiver,
                    state_id,
                    slave_uuid: r.array(),
                    op_mode: r.u8(),
                    major_version: r.u8(),
                    minor_version: r.u8(),
                }
            }
            STC_DEREGISTER => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcDeregister {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            STC_PREPARE => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcPrepare {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            STC_CONFIGURE => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcConfigure {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            STC_INITIALIZE => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcInitialize {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            STC_RUN => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcRun {
                    pdu_seq_id,
                    receiver,
                    state_id,
                    time: r.i64(),
                }
            }
            STC_DO_STEP => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcDoStep {
                    pdu_seq_id,
                    receiver,
                    state_id,
                    steps: r.u32(),
                }
            }
            STC_SEND_OUTPUTS => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcSendOutputs {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            STC_STOP => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcStop {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            STC_RESET => {
                let (pdu_seq_id, receiver, state_id) = stc(&mut r);
                StcReset {
                    pdu_seq_id,
                    receiver,
                    state_id,
                }
            }
            INF_STATE => InfState {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
            },
            INF_ERROR => InfError {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
            },
            INF_LOG => InfLog {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                log_category: r.u8(),
                log_max_num: r.u8(),
            },
            CFG_TIME_RES => CfgTimeRes {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                numerator: r.u32(),
                denominator: r.u32(),
            },
            CFG_STEPS => CfgSteps {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                steps: r.u32(),
                data_id: r.u16(),
            },
            CFG_INPUT => CfgInput {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                pos: r.u16(),
                target_vr: r.u64(),
                source_data_type: r.u8(),
            },
            CFG_OUTPUT => CfgOutput {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                pos: r.u16(),
                source_vr: r.u64(),
            },
            CFG_CLEAR => CfgClear {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
            },
            CFG_TARGET_NETWORK_INFORMATION => CfgTargetNetworkInformation {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                endpoint: r.endpoint(),
            },
            CFG_SOURCE_NETWORK_INFORMATION => CfgSourceNetworkInformation {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                endpoint: r.endpoint(),
            },
            CFG_PARAMETER => CfgParameter {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                parameter_vr: r.u64(),
                source_data_type: r.u8(),
                payload: r.rest(),
            },
            CFG_TUNABLE_PARAMETER => CfgTunableParameter {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                param_id: r.u16(),
                pos: r.u16(),
                parameter_vr: r.u64(),
                source_data_type: r.u8(),
            },
            CFG_PARAM_NETWORK_INFORMATION => CfgParamNetworkInformation {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                param_id: r.u16(),
                endpoint: r.endpoint(),
            },
            CFG_LOGGING => CfgLogging {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                log_category: r.u8(),
                log_level: r.u8(),
                log_mode: r.u8(),
            },
            CFG_SCOPE => CfgScope {
                pdu_seq_id: r.u16(),
                receiver: r.u8(),
                data_id: r.u16(),
                scope: r.u8(),
            },
            RSP_ACK => RspAck {
                resp_seq_id: r.u16(),
                sender: r.u8(),
            },
            RSP_NACK => RspNack {
                resp_seq_id: r.u16(),
                sender: r.u8(),
                exp_seq_id: r.u16(),
                error_code: r.u16(),
            },
            RSP_STATE_ACK => RspStateAck {
                resp_seq_id: r.u16(),
                sender: r.u8(),
                state_id: r.u8(),
            },
            RSP_ERROR_ACK => RspErrorAck {
                resp_seq_id: r.u16(),
                sender: r.u8(),
                error_code: r.u16(),
            },
            RSP_LOG_ACK => RspLogAck {
                resp_seq_id: r.u16(),
                sender: r.u8(),
                log_entries: r.rest(),
            },
            NTF_STATE_CHANGED => NtfStateChanged {
                sender: r.u8(),
                state_id: r.u8(),
            },
            NTF_LOG => NtfLog {
                sender: r.u8(),
                time: r.i64(),
                log_template_id: r.u8(),
                log_arg_val: r.rest(),
            },
            DAT_INPUT_OUTPUT => DatInputOutput {
                pdu_seq_id: r.u16(),
                data_id: r.u16(),
                payload: r.rest(),
            },
            DAT_PARAMETER => DatParameter {
                pdu_seq_id: r.u16(),
                param_id: r.u16(),
                payload: r.rest(),
            },
            _ => unreachable!("every type_id accepted above is decoded here"),
        })
    }
}
