#!/usr/bin/env python3
"""Checks removed whole, the mutants cargo-mutants does not make (it mutates operators inside a
condition, not the condition): each entry below makes one `if` of the rig leg or the FMI layer
never true (`if false && ...`), runs the tests of the crates that own and use it, and restores
the file. Prints one markdown row per mutant (caught by which test, or SURVIVED) for
docs/mutants.md; exits 1 if any survived. Not part of the test command (about a minute per
mutant). Run from anywhere:

    .venv/bin/python scripts/hand-mutants.py            # every mutant
    .venv/bin/python scripts/hand-mutants.py receiver   # those whose label contains the word
"""
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
RIG = ["-p", "dcp", "-p", "rig-slave", "-p", "rig-emulator"]
FMI = ["-p", "fmi-slave", "-p", "tiny-fmu", "-p", "counter-fmu"]
# the one model of the project without FMU state is RigProxy, whose suites run in rig-emulator
FMI_PROXY = FMI + ["-p", "rig-emulator", "--test", "proxy_conformance"]

# (label, file, the condition's line as written, the crates whose tests run)
MUTANTS = [
    ("DCP slave: a request to another receiver", "crates/dcp/src/slave/control.rs",
     "        if !is_register && receiver != self.id {", RIG),
    ("DCP slave: the request's sequence id", "crates/dcp/src/slave/control.rs",
     "        if !is_register && seq != self.next_seq {", RIG),
    ("DCP slave: data before any master registered", "crates/dcp/src/slave/control.rs",
     "            if self.master.is_none() {", RIG),
    ("DCP slave: STC_register of another UUID", "crates/dcp/src/slave/config.rs",
     "                if *slave_uuid != desc.uuid {", RIG),
    ("DCP slave: STC_register of another major version", "crates/dcp/src/slave/config.rs",
     "                if *major_version != 1 {", RIG),
    ("DCP slave: a step on stale inputs", "crates/dcp/src/slave/config.rs",
     "                if stale {", RIG),
    ("DCP slave: STC_run at a negative time", "crates/dcp/src/slave/config.rs",
     "                if *time < 0 {", RIG),
    ("DCP master: the answering id", "crates/dcp/src/master/request.rs",
     "        if pdu.sender().is_some_and(|id| id != self.s.slave_id) {", RIG),
    ("DCP master: an unchanged tunable value sends nothing", "crates/dcp/src/master/link.rs",
     "        if same {", RIG),
    ("DCP master: a tunable change is sent PARAMETER_COPIES times", "crates/dcp/src/master/link.rs",
     "        if self.param_copies_left == 0 {", RIG),
    ("RigProxy: a tunable parameter set in step mode", "fmus/rig-proxy/src/adapter.rs",
     "            if sent_when_changed && !self.initializing {", RIG),
    ("rig slave: the count of clamped inputs", "rig/slave/src/rig.rs",
     "        if y != x {", RIG),
    ("rig slave: the size of a slave description", "rig/slave/src/ffi.rs",
     "    if meta.len() > dcp::dcpx::MAX_DCPX_BYTES as u64 {", RIG),
    ("FMI layer: the handle's magic", "crates/fmi-slave/src/dispatch/mod.rs",
     "    if unsafe { (c as *const u64).read_unaligned() } != I::MAGIC {", FMI),
    ("FMI layer: a handle of another model of the layer (its guid)", "crates/fmi-slave/src/dispatch/mod.rs",
     "    if guid != M::DESCRIPTION.guid {", FMI),
    ("FMI layer: a call after Fatal", "crates/fmi-slave/src/dispatch/mod.rs",
     "    if inst.machine == MachineState::Fatal {", FMI),
    ("FMI layer: a call its state does not allow", "crates/fmi-slave/src/dispatch/mod.rs",
     "        if !I::allowed(allowed, inst.machine) {", FMI),
    ("FMI layer: FMU-state calls of a model without them", "crates/fmi-slave/src/dispatch/mod.rs",
     "        if allowed == I::FMU_STATE && !M::CAN_GET_AND_SET_FMU_STATE {", FMI_PROXY),
    ("FMI layer: no logger callback", "crates/fmi-slave/src/fmi2/entry.rs",
     "        if functions.logger.is_none() {", FMI),
    ("FMI layer: an empty instance name", "crates/fmi-slave/src/fmi2/entry.rs",
     "        if name.is_empty() {", FMI),
]


def never(line):
    """The same `if` made never true: `if COND {` -> `if false && (COND) {`."""
    m = re.match(r"^(\s*)if (.*) \{$", line)
    assert m, line
    return f"{m.group(1)}if false && ({m.group(2)}) {{"


def run(label, rel, line, crates):
    path = ROOT / rel
    text = path.read_text()
    assert text.count(line + "\n") == 1, f"{rel}: {line.strip()!r} is not there exactly once"
    path.write_text(text.replace(line + "\n", never(line) + "\n"))
    try:
        r = subprocess.run(["cargo", "test", "--locked", "-q", *crates], cwd=ROOT,
                           capture_output=True, text=True, timeout=1800)
    finally:
        path.write_text(text)
    out = r.stdout + r.stderr
    if "error[" in out and "could not compile" in out:
        return f"| {label} | `{rel}` | does not compile (the check is needed by the types) |", True
    failed = sorted(set(re.findall(r"^    (\S+)$", out, re.M)) | set(re.findall(r"---- (\S+) stdout ----", out)))
    if r.returncode == 0:
        return f"| {label} | `{rel}` | **SURVIVED** |", False
    named = ", ".join(f"`{t}`" for t in failed[:3])
    if not named:
        named = "the test binary crashes (a signal)" if "signal" in out else "a test"
    return f"| {label} | `{rel}` | {named} |", True


def main():
    words = sys.argv[1:]
    chosen = [m for m in MUTANTS if all(w.lower() in m[0].lower() for w in words)]
    print("| check made never true | file | caught by |")
    print("|---|---|---|")
    survived = 0
    for m in chosen:
        row, caught = run(*m)
        survived += not caught
        print(row, flush=True)
    print(f"\n{len(chosen) - survived} of {len(chosen)} caught")
    sys.exit(1 if survived else 0)


if __name__ == "__main__":
    main()
