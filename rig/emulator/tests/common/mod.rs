//! Helpers of the tests that run RigProxy in-process against emulator processes.
#![allow(dead_code)] // each test file uses its own part

use fmi_conformance::{Instance, OK};
use rig_proxy::description::{DESCRIPTION, vr};
use std::ffi::CString;
use std::io::{BufRead, BufReader, Read};
use std::process::{Child, ChildStdout, Command, Stdio};

/// One rig-emulator process (this crate's binary) on a free loopback port, killed on drop.
pub struct Emulator {
    child: Child,
    pub port: u16,
    // kept open: the emulator reports on stdout and must not see a closed pipe
    stdout: BufReader<ChildStdout>,
}

impl Emulator {
    /// Starts the emulator with `args` besides `--port 0` and a bound on its life.
    pub fn start(args: &[&str]) -> Emulator {
        let mut child = Command::new(env!("CARGO_BIN_EXE_rig-emulator"))
            .args(["--port", "0", "--max-seconds", "900"])
            .args(args)
            .stdout(Stdio::piped())
            .spawn()
            .expect("start the rig emulator");
        let mut out = BufReader::new(child.stdout.take().unwrap());
        let mut first = String::new();
        out.read_line(&mut first).unwrap();
        let port = first
            .trim()
            .rsplit(':')
            .next()
            .and_then(|p| p.parse().ok())
            .unwrap_or_else(|| panic!("the emulator said {first:?}"));
        Emulator {
            child,
            port,
            stdout: out,
        }
    }

    /// Waits for the emulator to end (it was started with `--max-runs`) and returns its report.
    pub fn report(mut self) -> String {
        let mut text = String::new();
        let _ = self.stdout.read_to_string(&mut text);
        let _ = self.child.wait();
        text
    }

    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

impl Drop for Emulator {
    fn drop(&mut self) {
        self.kill();
    }
}

/// Writes the emulator's description for `args` to `path` (`--write-dcpx`).
pub fn write_description(path: &std::path::Path, args: &[&str]) {
    let st = Command::new(env!("CARGO_BIN_EXE_rig-emulator"))
        .args(args)
        .arg("--write-dcpx")
        .arg(path)
        .status()
        .unwrap();
    assert!(st.success(), "rig-emulator --write-dcpx {}", path.display());
}

/// A RigProxy instance of this test binary (logging on, so its logRig messages are kept)
/// pointed at `port` through the description in `dcpx`; not initialised yet.
pub fn proxy_instance(port: u16, dcpx: &std::path::Path) -> Instance {
    let (s, log) = Instance::try_new(
        fmi_conformance::fmi2_api!(rig_proxy),
        "proxy",
        DESCRIPTION.guid,
        true,
    );
    let s = s.unwrap_or_else(|| panic!("{}", log.dump()));
    assert_eq!(s.set_integer(vr::integer::RIG_PORT, i32::from(port)), OK);
    set_string(&s, vr::string::RIG_DESCRIPTION, dcpx.to_str().unwrap());
    s
}

/// fmi2SetString of one variable, asserted OK.
pub fn set_string(s: &Instance, vr: u32, text: &str) {
    let text = CString::new(text).unwrap();
    let (refs, values) = ([vr], [text.as_ptr()]);
    // SAFETY: s.c is a live instance; one value reference and one NUL-terminated string.
    let st = unsafe { (s.api.set_string)(s.c, refs.as_ptr(), 1, values.as_ptr()) };
    assert_eq!(st, OK, "{}", s.log.dump());
}
