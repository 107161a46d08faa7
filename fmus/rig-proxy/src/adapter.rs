//! The proxy as an FMI model: the plant's variables held as values, exchanged with the DCP
//! slave through `link`. The rig is configured at the first moment the slave's values are
//! needed: an output read during initialisation, or fmi2ExitInitializationMode. From then on
//! the parameters are the slave's and cannot change (an error naming the parameter), but for
//! the tunable ones the slave also declares tunable: in step mode a change goes to the rig
//! with the next doStep (DAT_parameter, before the step's inputs).
#![forbid(unsafe_code)]

use crate::description::{self as md, DESCRIPTION};
use crate::link::{Link, LinkSettings};
use crate::ports::{Port, Ports, match_ports};
use dcp::{OpMode, SlaveDescription};
use fmi_slave::TIME_TOLERANCE;
use fmi_slave::description::{Causality, Fmi2Type, Variability};
use fmi_slave::{FmuModel, Logger, ModelResult, StepOutcome};
use md::vr::{boolean as b, integer as i, real as r, string as s};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::time::Duration;

const CATEGORY_RIG: &str = "logRig";

/// The live connection; never cloned or serialised (the FMU cannot get or set its state).
#[derive(Default)]
struct LinkSlot(Option<Box<(Link, Ports)>>);

impl Clone for LinkSlot {
    fn clone(&self) -> Self {
        LinkSlot(None)
    }
}

/// The proxy as an FMI model (module documentation).
#[derive(Clone, Serialize, Deserialize)]
pub struct RigProxy {
    reals: BTreeMap<u32, f64>,
    integers: BTreeMap<u32, i32>,
    booleans: BTreeMap<u32, bool>,
    strings: BTreeMap<u32, String>,
    start_time: f64,
    initializing: bool,
    /// Messages from a connection made where no logger is at hand (a getter), logged at
    /// fmi2ExitInitializationMode.
    pending_log: Vec<String>,
    /// Why the connection failed, if it did: every later call that needs the rig returns
    /// this at once instead of waiting the reply timeouts again (an importer reading 40
    /// outputs of a dead rig would wait 40 times); fmi2Reset clears it.
    #[serde(skip)]
    connect_error: Option<String>,
    #[serde(skip)]
    link: LinkSlot,
}

impl RigProxy {
    fn real(&self, vr: u32) -> f64 {
        self.reals.get(&vr).copied().unwrap_or(0.0)
    }

    fn value_of(&self, p: &Port) -> f64 {
        match p.ty {
            Fmi2Type::Real => self.real(p.fmi_vr),
            Fmi2Type::Integer => f64::from(self.integers.get(&p.fmi_vr).copied().unwrap_or(0)),
            Fmi2Type::Boolean => f64::from(u8::from(
                self.booleans.get(&p.fmi_vr).copied().unwrap_or(false),
            )),
            Fmi2Type::String => 0.0,
        }
    }

    fn store(&mut self, p: &Port, x: f64) {
        match p.ty {
            Fmi2Type::Real => {
                self.reals.insert(p.fmi_vr, x);
            }
            Fmi2Type::Integer => {
                self.integers.insert(p.fmi_vr, x as i32);
            }
            Fmi2Type::Boolean => {
                self.booleans.insert(p.fmi_vr, x != 0.0);
            }
            Fmi2Type::String => {}
        }
    }

    fn slave_description(&self) -> ModelResult<SlaveDescription> {
        let path = self
            .strings
            .get(&s::RIG_DESCRIPTION)
            .cloned()
            .unwrap_or_default();
        let (text, from) = if path.is_empty() {
            (
                crate::BUILT_IN_DCPX.to_string(),
                "the built-in rig description".to_string(),
            )
        } else {
            let len = std::fs::metadata(&path)
                .map_err(|e| format!("rig_description {path}: {e}"))?
                .len();
            if len > dcp::dcpx::MAX_DCPX_BYTES as u64 {
                return Err(format!("rig_description {path}: {len} bytes is too large"));
            }
            let t = std::fs::read_to_string(&path)
                .map_err(|e| format!("rig_description {path}: {e}"))?;
            (t, format!("rig_description {path}"))
        };
        SlaveDescription::parse(&text).map_err(|e| format!("{from}: {e}"))
    }

    fn settings(&self, desc: &SlaveDescription) -> ModelResult<LinkSettings> {
        let host_text = self.strings.get(&s::RIG_HOST).cloned().unwrap_or_default();
        let host = host_text
            .parse()
            .map_err(|_| format!("rig_host \"{host_text}\" is not an IPv4 address"))?;
        let port = match self.integers.get(&i::RIG_PORT).copied().unwrap_or(0) {
            0 => desc
                .udp
                .as_ref()
                .and_then(|u| u.control_port)
                .ok_or("rig_port is 0 and the slave description names no Control port")?,
            p => u16::try_from(p).map_err(|_| format!("rig_port {p} is not a UDP port"))?,
        };
        let mode_id = self.integers.get(&i::RIG_MODE).copied().unwrap_or(2);
        let mode = u8::try_from(mode_id)
            .ok()
            .and_then(OpMode::from_repr)
            .filter(|m| *m != OpMode::Hrt)
            .ok_or(format!("rig_mode {mode_id}: 2 (NRT) or 1 (SRT)"))?;
        let hb = match self.real(r::RIG_HEARTBEAT_PERIOD) {
            x if x > 0.0 => x,
            _ => desc.heartbeat_seconds().map_or(0.25, |t| t / 2.0),
        };
        let key_text = self.strings.get(&s::RIG_KEY).cloned().unwrap_or_default();
        let key = if key_text.is_empty() {
            None
        } else {
            Some(dcp::auth::key_from_hex(&key_text).map_err(|e| format!("rig_key: {e}"))?)
        };
        Ok(LinkSettings {
            key,
            host,
            port,
            mode,
            reply_timeout: Duration::from_secs_f64(self.real(r::RIG_REPLY_TIMEOUT)),
            retries: self
                .integers
                .get(&i::RIG_RETRIES)
                .copied()
                .unwrap_or(10)
                .max(0) as u32,
            heartbeat: Duration::from_secs_f64(hb),
            slave_id: {
                let id = self.integers.get(&i::RIG_SLAVE_ID).copied().unwrap_or(1);
                u8::try_from(id).map_err(|_| format!("rig_slave_id {id}: 0 to 255"))?
            },
            allow_separate_data_port: self
                .booleans
                .get(&b::RIG_ALLOW_SEPARATE_DATA_PORT)
                .copied()
                .unwrap_or(false),
        })
    }

    /// Registers with and configures the slave (once), and takes the initial outputs.
    fn connect(&mut self) -> ModelResult<()> {
        if self.link.0.is_some() {
            return Ok(());
        }
        if let Some(e) = &self.connect_error {
            return Err(format!(
                "{e} (the connection failed before: set a parameter or fmi2Reset to try again)"
            ));
        }
        let r = self.try_connect();
        if let Err(e) = &r {
            self.connect_error = Some(e.clone());
        }
        r
    }

    fn try_connect(&mut self) -> ModelResult<()> {
        let desc = self.slave_description()?;
        let settings = self.settings(&desc)?;
        let ports = match_ports(&DESCRIPTION, &desc)?;
        let binding = ports.binding(|p| self.value_of(p));
        let inputs: Vec<f64> = ports.inputs.iter().map(|p| self.value_of(p)).collect();
        let (link, outputs) = Link::open(&settings, &desc, &binding, &inputs).map_err(|e| {
            format!(
                "the rig {} at {}:{}: {e}",
                desc.name, settings.host, settings.port
            )
        })?;
        for (p, x) in ports.outputs.iter().zip(outputs) {
            self.store(p, x);
        }
        self.pending_log.push(format!(
            "connected to {} at {}:{} ({:?}, {} s per tick): {} inputs, {} outputs, {} parameters exchanged ({} of them tunable during the run)",
            desc.name,
            settings.host,
            settings.port,
            settings.mode,
            link.resolution,
            ports.inputs.len(),
            ports.outputs.len(),
            ports.parameters.len(),
            ports.tunables.len()
        ));
        if !ports.missing.is_empty() {
            self.pending_log.push(format!(
                "not offered by the slave (kept at their start values): {}",
                ports.missing.join(", ")
            ));
        }
        self.link = LinkSlot(Some(Box::new((link, ports))));
        Ok(())
    }

    fn flush_log(&mut self, log: &Logger) {
        for m in self.pending_log.drain(..) {
            log.info(CATEGORY_RIG, &m);
        }
    }

    /// A parameter may not change once the slave has it, but for a tunable one the slave
    /// takes as tunable, in step mode (the next doStep sends it). A parameter set before then
    /// may fix what made a connection fail: the next attempt is made afresh.
    fn settable(&mut self, ty: Fmi2Type, vr: u32) -> ModelResult<()> {
        let var = DESCRIPTION.variable(ty, vr);
        let is_param = var.is_some_and(|v| v.causality == Causality::Parameter);
        if is_param && let Some(slot) = self.link.0.as_deref() {
            let sent_when_changed = slot.1.tunables.iter().any(|p| p.ty == ty && p.fmi_vr == vr);
            if sent_when_changed && !self.initializing {
                return Ok(());
            }
            let name = var.map_or("?", |v| v.name);
            let why = if sent_when_changed {
                "during initialisation once the rig is configured (its initial outputs are in); set it before the first output is read, or after fmi2ExitInitializationMode"
            } else if var.is_some_and(|v| v.variability == Variability::Tunable) {
                "the rig is configured with its value, and its description does not declare it tunable"
            } else {
                "the rig is already configured with its value"
            };
            return Err(format!("parameter {name} cannot change: {why}"));
        }
        if is_param {
            self.connect_error = None;
        }
        Ok(())
    }

    fn output_read(&mut self, ty: Fmi2Type, vr: u32) -> ModelResult<()> {
        let is_out = DESCRIPTION.variable(ty, vr).is_some_and(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            )
        });
        if is_out && self.initializing {
            self.connect()?;
        }
        Ok(())
    }
}

impl FmuModel for RigProxy {
    const DESCRIPTION: fmi_slave::ModelDescription = md::DESCRIPTION;

    fn new() -> Self {
        let mut m = RigProxy {
            reals: BTreeMap::new(),
            integers: BTreeMap::new(),
            booleans: BTreeMap::new(),
            strings: BTreeMap::new(),
            start_time: 0.0,
            initializing: false,
            pending_log: Vec::new(),
            connect_error: None,
            link: LinkSlot::default(),
        };
        for v in DESCRIPTION.variables {
            match v.ty {
                Fmi2Type::Real => {
                    m.reals.insert(v.vr, 0.0);
                }
                Fmi2Type::Integer => {
                    m.integers.insert(v.vr, 0);
                }
                Fmi2Type::Boolean => {
                    m.booleans.insert(v.vr, false);
                }
                Fmi2Type::String => {
                    m.strings.insert(v.vr, String::new());
                }
            }
        }
        m
    }

    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        self.output_read(Fmi2Type::Real, vr)?;
        self.reals
            .get(&vr)
            .copied()
            .ok_or_else(|| format!("no Real variable with value reference {vr}"))
    }

    fn set_real(&mut self, vr: u32, x: f64) -> ModelResult<()> {
        self.settable(Fmi2Type::Real, vr)?;
        self.reals.insert(vr, x);
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        self.output_read(Fmi2Type::Integer, vr)?;
        self.integers
            .get(&vr)
            .copied()
            .ok_or_else(|| format!("no Integer variable with value reference {vr}"))
    }

    fn set_integer(&mut self, vr: u32, x: i32) -> ModelResult<()> {
        self.settable(Fmi2Type::Integer, vr)?;
        self.integers.insert(vr, x);
        Ok(())
    }

    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        self.output_read(Fmi2Type::Boolean, vr)?;
        self.booleans
            .get(&vr)
            .copied()
            .ok_or_else(|| format!("no Boolean variable with value reference {vr}"))
    }

    fn set_boolean(&mut self, vr: u32, x: bool) -> ModelResult<()> {
        self.settable(Fmi2Type::Boolean, vr)?;
        self.booleans.insert(vr, x);
        Ok(())
    }

    fn get_string(&mut self, vr: u32) -> ModelResult<String> {
        self.strings
            .get(&vr)
            .cloned()
            .ok_or_else(|| format!("no String variable with value reference {vr}"))
    }

    fn set_string(&mut self, vr: u32, x: &str) -> ModelResult<()> {
        self.settable(Fmi2Type::String, vr)?;
        self.strings.insert(vr, x.to_string());
        Ok(())
    }

    fn enter_initialization(&mut self, start_time: f64, _log: &Logger) -> ModelResult<()> {
        self.start_time = start_time;
        self.initializing = true;
        Ok(())
    }

    fn exit_initialization(&mut self, log: &Logger) -> ModelResult<()> {
        let r = self.connect();
        self.flush_log(log);
        r?;
        self.initializing = false;
        let slot = self
            .link
            .0
            .as_deref_mut()
            .ok_or("the rig is not connected")?;
        slot.0.start().map_err(|e| format!("the rig: {e}"))
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &Logger) -> ModelResult<StepOutcome> {
        let start_time = self.start_time;
        let slot = self.link.0.take().ok_or("the rig is not connected")?;
        let (mut link, ports) = *slot;
        let res = link.resolution;
        let steps = (h / res).round();
        // the master's rounding is tolerated as the layer tolerates it in communication points
        // (TIME_TOLERANCE relative to the time, at least 1 s): the rig advances whole ticks
        let tolerance = TIME_TOLERANCE * (t + h).abs().max(1.0);
        let result = if !(steps >= 1.0 && (steps * res - h).abs() <= tolerance) {
            Err(format!(
                "communication step {h} s is not a whole number of the slave's ticks ({res} s)"
            ))
        } else {
            let inputs: Vec<f64> = ports.inputs.iter().map(|p| self.value_of(p)).collect();
            let tunables: Vec<f64> = ports.tunables.iter().map(|p| self.value_of(p)).collect();
            link.set_tunables(&tunables)
                .and_then(|()| link.step(&inputs, steps as u32, t + h - start_time))
                .map_err(|e| format!("the rig at t = {t} s: {e}"))
        };
        // the link is kept either way, for fmi2Terminate's report
        match result {
            Ok(values) => {
                for (p, x) in ports.outputs.iter().zip(values) {
                    self.store(p, x);
                }
                self.link = LinkSlot(Some(Box::new((link, ports))));
                Ok(StepOutcome::Ok)
            }
            Err(e) => {
                self.link = LinkSlot(Some(Box::new((link, ports))));
                Err(e)
            }
        }
    }

    fn terminate(&mut self, log: &Logger) -> ModelResult<()> {
        self.flush_log(log);
        let Some(slot) = self.link.0.take() else {
            return Ok(());
        };
        let (mut link, _) = *slot;
        let problems = link.close();
        let c = link.counters();
        let st = &link.stats;
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let times = |t: &crate::link::StepTimes| {
            format!(
                "median {:.3} ms, p99 {:.3} ms, max {:.3} ms",
                ms(t.quantile(0.5)),
                ms(t.quantile(0.99)),
                ms(t.max)
            )
        };
        let mut text = format!(
            "rig link: {} steps, step time mean {:.3} ms, {}; resends {}, input resends {}, state polls {}, heartbeats {} ({} while paused), foreign datagrams dropped {}, misaddressed {}, DAT_parameter sent {}",
            st.step_times.count,
            ms(st.step_times.mean()),
            times(&st.step_times),
            c.resends,
            c.input_resends,
            c.state_polls,
            c.heartbeats,
            st.heartbeats,
            c.foreign,
            c.misaddressed,
            c.parameter_pdus,
        );
        if st.deadline_offsets.count > 0 {
            text.push_str(&format!(
                "; SRT: return after the deadline {}, late steps {}, steps without new outputs {}",
                times(&st.deadline_offsets),
                st.late_steps,
                st.stale_steps
            ));
        }
        log.info(CATEGORY_RIG, &text);
        for p in problems {
            log.warning(CATEGORY_RIG, &format!("closing the rig link: {p}"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A proxy as an importer gets it: the XML's start values applied.
    fn proxy() -> RigProxy {
        fmi_slave::fresh_model().unwrap()
    }

    #[test]
    fn the_heartbeat_period_parameter_overrides_half_the_slaves_monitor_interval() {
        let mut m = proxy();
        let desc = m.slave_description().unwrap();
        let monitor = desc.heartbeat_seconds().expect("the built-in rig monitors");
        let derived = m.settings(&desc).unwrap().heartbeat;
        assert_eq!(derived, Duration::from_secs_f64(monitor / 2.0));
        m.set_real(r::RIG_HEARTBEAT_PERIOD, 0.01).unwrap();
        assert_eq!(
            m.settings(&desc).unwrap().heartbeat,
            Duration::from_millis(10)
        );
        // zero or negative: the slave's interval decides again
        m.set_real(r::RIG_HEARTBEAT_PERIOD, -1.0).unwrap();
        assert_eq!(m.settings(&desc).unwrap().heartbeat, derived);
    }

    #[test]
    fn a_rig_description_is_read_up_to_the_dcpx_size_limit_and_refused_beyond() {
        let dir = std::env::temp_dir().join(format!("rig-proxy-limit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut m = proxy();
        for (name, len) in [
            ("at.dcpx", dcp::dcpx::MAX_DCPX_BYTES),
            ("over.dcpx", dcp::dcpx::MAX_DCPX_BYTES + 1),
        ] {
            let path = dir.join(name);
            std::fs::write(&path, " ".repeat(len)).unwrap();
            m.set_string(s::RIG_DESCRIPTION, path.to_str().unwrap())
                .unwrap();
            let e = m.slave_description().err().unwrap();
            let too_large = format!("{len} bytes is too large");
            // at the limit the file is read and refused by the XML parser, not by its size
            assert_eq!(
                e.contains(&too_large),
                len > dcp::dcpx::MAX_DCPX_BYTES,
                "{e}"
            );
            assert!(
                e.starts_with(&format!("rig_description {}", path.display())),
                "{e}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn outputs_read_before_initialisation_give_start_values_without_contacting_the_rig() {
        let mut m = proxy();
        // a host that cannot be parsed: any attempt to connect fails at once
        m.set_string(s::RIG_HOST, "no host").unwrap();
        assert_eq!(m.get_real(r::THETA1), Ok(0.0));
        assert_eq!(m.get_boolean(b::VALIDITY_WARNING), Ok(false));
        assert!(m.connect_error.is_none() && m.link.0.is_none());
        // during initialisation an output needs the rig, and the failure names the host
        let log = Logger::to_sink(&[CATEGORY_RIG], true, std::sync::Arc::new(|_, _, _| {}));
        m.enter_initialization(0.0, &log).unwrap();
        let e = m.get_real(r::THETA1).unwrap_err();
        assert!(e.contains("rig_host \"no host\""), "{e}");
    }

    #[test]
    fn a_slave_output_carried_as_uint8_is_a_boolean_true_when_not_zero() {
        let mut m = proxy();
        let port = |ty, fmi_vr| Port {
            ty,
            fmi_vr,
            dcp_vr: 0,
            data_type: dcp::DataType::Uint8,
        };
        let flag = port(Fmi2Type::Boolean, b::VALIDITY_WARNING);
        for (x, want) in [(1.0, true), (0.0, false), (255.0, true)] {
            m.store(&flag, x);
            assert_eq!(m.get_boolean(b::VALIDITY_WARNING), Ok(want), "{x}");
            assert_eq!(m.value_of(&flag), f64::from(u8::from(want)));
        }
        let count = port(Fmi2Type::Integer, i::N_MODES);
        m.store(&count, 3.0);
        assert_eq!(m.get_integer(i::N_MODES), Ok(3));
    }
}
