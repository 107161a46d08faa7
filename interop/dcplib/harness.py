"""The rig link against DCPLib, the public C++ implementation of DCP 1.0, in both directions.

Run by interop/dcplib/run.sh, which builds the peers (peers/*.cpp against a DCPLib source tree
named by DCPLIB_SRC) and the project's release binaries first. Each case prints one row of a
table: the case, what DCPLib did, what the project did, and the result (pass / FAIL / seen).
"seen" rows measure a behaviour that is not a requirement (a risk the project documents).
The table also goes to out/dcplib/interop.md. Exit status 1 if any case failed.

Every peer runs on loopback with a bounded lifetime; every wait here has a timeout.
"""
import contextlib
import math
import random
import select
import threading
import os
import pathlib
import re
import socket
import subprocess
import sys
import time

import numpy as np
from fmpy import extract, read_model_description
from ctypes import byref
from fmpy import calloc, free
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
PEERS = pathlib.Path(os.environ.get("DCPLIB_PEERS", ROOT / "target" / "dcplib"))
OUT = ROOT / "out" / "dcplib"
PROXY = ROOT / "target" / "fmu" / "RigProxy.fmu"
PLANT = ROOT / "target" / "fmu" / "RigidFlexibleArm.fmu"
EMULATOR = ROOT / "target" / "release" / "rig-emulator"
COSIM = ROOT / "target" / "release" / "flexarm-cosim"
C_EXAMPLE = ROOT / "target" / "tmp" / "c_example"
H = 0.002
UUID = "1f7c9a52-3b8e-4d21-9c6a-5e0f2b7d8a43"

rows = []
LOGS = []  # what each proxy run logged


def row(case, dcplib, project, result):
    rows.append((case, dcplib, project, result))
    print(f"| {case} | {dcplib} | {project} | {result} |", flush=True)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rig_dcpx(path, port, data_ports, heartbeat_ms=20, tunable=False):
    """The DCPLib rig's description: torques and disturbances in, joint angles and rates out,
    written in the form the project's writer uses (initialization="false"). One tick is the
    2 ms step: DCPLib's reader ignores Output/@defaultSteps (every output reads 1), so a
    slave that reads its description refuses CFG_steps other than 1 (INVALID_STEPS)."""
    data = "\n".join(f'        <AvailablePort port="{a}"/>' if a == b else
                     f'        <AvailablePortRange from="{a}" to="{b}"/>' for a, b in data_ports)
    var = []
    for vr, name in enumerate(["u1", "u2", "d1", "d2"]):
        var.append(f'''    <Variable name="{name}" valueReference="{vr}" variability="continuous">
      <Input><Float64 start="0.0"/></Input>
    </Variable>''')
    for vr, name in zip(range(10, 14), ["theta1", "theta2", "dtheta1", "dtheta2"]):
        var.append(f'''    <Variable name="{name}" valueReference="{vr}" variability="continuous">
      <Output defaultSteps="1" fixedSteps="true" initialization="false"><Float64/></Output>
    </Variable>''')
    param_xml = ""
    if tunable:
        # the plant's output-redefinition parameter, tunable, received on the control port
        var.append('''    <Variable name="alpha" valueReference="20" variability="tunable">
      <Parameter><Float64 start="0.7"/></Parameter>
    </Variable>''')
        param_xml = (f'\n      <DAT_parameter host="127.0.0.1">\n        <AvailablePort port="{port}"/>'
                     '\n      </DAT_parameter>')
    vars_xml = "\n".join(var)
    path.write_text(f'''<?xml version="1.0" encoding="UTF-8"?>
<dcpSlaveDescription dcpMajorVersion="1" dcpMinorVersion="0" dcpSlaveName="DcplibRig" uuid="{UUID}" variableNamingConvention="flat">
  <OpMode>
    <SoftRealTime/>
    <NonRealTime defaultSteps="1" fixedSteps="true"/>
  </OpMode>
  <TimeRes>
    <Resolution numerator="1" denominator="500" fixed="true"/>
  </TimeRes>
  <Heartbeat>
    <MaximumPeriodicInterval numerator="{heartbeat_ms}" denominator="1000"/>
  </Heartbeat>
  <TransportProtocols>
    <UDP_IPv4 maxPduSize="65507">
      <Control host="127.0.0.1" port="{port}"/>
      <DAT_input_output host="127.0.0.1">
{data}
      </DAT_input_output>{param_xml}
    </UDP_IPv4>
  </TransportProtocols>
  <CapabilityFlags canAcceptConfigPdus="true" canHandleReset="true" canHandleVariableSteps="false" canMonitorHeartbeat="true" canProvideLogOnRequest="false" canProvideLogOnNotification="false"/>
  <Variables>
{vars_xml}
  </Variables>
</dcpSlaveDescription>
''')
    return path


@contextlib.contextmanager
def process(args, first_line_prefix, seconds=120):
    p = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True)
    try:
        first = p.stdout.readline()
        if not first.startswith(first_line_prefix):
            raise RuntimeError(f"{args[0]} did not start: {first}{p.stdout.read()}")
        yield p
    finally:
        p.kill()
        p.wait(timeout=10)


def dcplib_slave(dcpx, port, trace=None, seconds=120):
    args = [PEERS / "dcplib_rig_slave", "--dcpx", dcpx, "--port", port, "--max-seconds", seconds]
    if trace:
        args += ["--trace", trace]
    return process(args, "listening on")


def recompute(u1, u2):
    """The DCPLib rig's dynamics, the same float operations as peers/rig_slave.cpp."""
    th, dth = [0.0, 0.0], [0.0, 0.0]
    out = []
    for a in zip(u1, u2):
        for i in range(2):
            dth[i] = dth[i] + H * a[i]
            th[i] = th[i] + H * dth[i]
        out.append((th[0], th[1], dth[0], dth[1]))
    return np.array(out)


def torque(k):
    return 0.3 * math.sin(0.013 * k), -0.2 * math.cos(0.007 * k)


def proxy_instance():
    """RigProxy.fmu instantiated under fmpy, its messages kept: (slave, value references, log)."""
    md = read_model_description(PROXY)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    log = []

    def logger(_component, _name, _status, _category, message):
        log.append(message.decode(errors="replace"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    addLoggerProxy(byref(callbacks))
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(PROXY),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="proxy")
    s.instantiate(callbacks=callbacks, loggingOn=False)
    return s, vr, log


def proxy_run(dcpx, port, n, mode=2, pauses=(), extra=None, hooks=None, alpha=None):
    """RigProxy.fmu under fmpy, stepped n times at 2 ms with `torque`; returns the inputs set,
    the outputs after each step and the proxy's log. `alpha`: {k: value} sets the tunable
    parameter alpha before doStep k (0-based)."""
    s, vr, log = proxy_instance()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setString([vr["rig_description"]], [str(dcpx)])
    s.setInteger([vr["rig_port"], vr["rig_mode"]], [port, mode])
    for name, value in (extra or {}).items():
        if isinstance(value, bool):
            s.setBoolean([vr[name]], [value])
        else:
            s.setReal([vr[name]], [value])
    us, ys = [], []
    error = None
    try:
        s.exitInitializationMode()
        t = 0.0
        for k in range(n):
            u = torque(k)
            s.setReal([vr["u1"], vr["u2"]], list(u))
            if k in pauses:
                time.sleep(pauses[k])
            if hooks and k in hooks:
                hooks[k]()
            if alpha and k in alpha:
                s.setReal([vr["alpha"]], [alpha[k]])
            s.doStep(t, H)
            t = (k + 1) * H
            us.append(u)
            ys.append(s.getReal([vr[x] for x in ("theta1", "theta2", "dtheta1", "dtheta2")]))
        s.terminate()
    except Exception as e:  # the FMU's error, with what it logged
        error = " ".join([str(e)] + [m for m in log if "rig" in m][-2:])
    with contextlib.suppress(Exception):
        s.freeInstance()
    LOGS.append(log)
    return np.array(us), np.array(ys), error


def compare(us, ys):
    if len(ys) == 0:
        return None
    want = recompute(us[:, 0], us[:, 1])
    wrong = np.nonzero(np.any(want != ys, axis=1))[0]
    return wrong


def case_nrt(label, slug, data_ports_of, n=2500, runs=3):
    results = []
    for r in range(runs):
        port = free_port()
        dcpx = rig_dcpx(OUT / f"rig-{slug}.dcpx", port, data_ports_of(port))
        with dcplib_slave(dcpx, port):
            us, ys, error = proxy_run(dcpx, port, n)
        if error:
            results.append(f"error: {error}")
            continue
        wrong = compare(us, ys)
        results.append(len(wrong) if len(wrong) == 0 else f"{len(wrong)} wrong from step {wrong[0] + 1}")
    ok = all(x == 0 for x in results)
    row(f"NRT, proxy (fmpy) -> DCPLib slave, inputs offered as {label}, {runs} runs of {n} steps",
        "steps on the inputs it has when STC_do_step arrives",
        "inputs on the control port, then STC_do_step",
        f"{'pass' if ok else 'FAIL'}: wrong steps per run {results}")


def case_separate_port(n=2500, runs=3):
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-separate.dcpx", port, [(port + 1, port + 50)])
    with dcplib_slave(dcpx, port):
        _, ys, error = proxy_run(dcpx, port, 5)
    refused = error is not None and len(ys) == 0
    row("NRT, description offers inputs only on other ports than Control",
        "would take inputs on a second socket (no order with the control socket)",
        "refused at connection" if refused else "connected",
        "pass" if refused else "FAIL: not refused")
    counts = []
    for _ in range(runs):
        port = free_port()
        dcpx = rig_dcpx(OUT / "rig-separate.dcpx", port, [(port + 1, port + 50)])
        with dcplib_slave(dcpx, port):
            us, ys, error = proxy_run(dcpx, port, n, extra={"rig_allow_separate_data_port": True})
        counts.append(f"error: {error}" if error else len(compare(us, ys)))
    row("the same with rig_allow_separate_data_port = true (the risk accepted)",
        "some steps run on the previous step's inputs, no error",
        "no way to know: DCP 1.0 acknowledges no input",
        f"seen: wrong steps per run of {n}: {counts}")


def case_heartbeat_pauses():
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-heartbeat.dcpx", port, [(1024, 65535)], heartbeat_ms=20)
    pauses = {100: 1.5, 200: 3.0, 300: 0.5}
    with dcplib_slave(dcpx, port):
        us, ys, error = proxy_run(dcpx, port, 400, pauses=pauses)
    wrong = None if error else compare(us, ys)
    ok = error is None and len(wrong) == 0
    row("heartbeat 20 ms, the importer pausing 1.5 s, 3 s and 0.5 s between doSteps",
        "monitors INF_state only",
        "INF_state at its period (10 ms) while stepping and while paused",
        "pass" if ok else f"FAIL: {error or f'{len(wrong)} wrong steps'}")


def case_srt(n=2500):
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-srt.dcpx", port, [(1024, 65535)], heartbeat_ms=50)
    with dcplib_slave(dcpx, port):
        t0 = time.monotonic()
        us, ys, error = proxy_run(dcpx, port, n, mode=1)
        wall = time.monotonic() - t0
    report = next((m for m in LOGS[-1] if m.startswith("rig link")), "")
    srt = re.search(r"SRT: (.*)", report)
    fresh = 0 if len(ys) == 0 else int(np.count_nonzero(np.any(np.diff(ys, axis=0) != 0, axis=1)) + 1)
    # wall-clock rates: a loaded machine delays either side; half the steps fresh is the bound
    ok = error is None and fresh >= 0.5 * n and wall >= n * H
    row(f"SRT, {n} steps of 2 ms paced to wall time",
        "steps on its own clock, sends outputs every 2 ms",
        f"{wall:.2f} s wall; steps with new outputs {fresh} of {n}; {srt.group(1) if srt else report}",
        "pass" if ok else f"FAIL: {error}")


def case_slave_restart():
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-restart.dcpx", port, [(port, port)], heartbeat_ms=200)
    slaves = [subprocess.Popen([str(PEERS / "dcplib_rig_slave"), "--dcpx", str(dcpx), "--port", str(port),
                                "--max-seconds", "60"], stdout=subprocess.DEVNULL)]
    time.sleep(0.3)

    def restart():
        slaves[0].kill()
        slaves[0].wait(timeout=10)
        slaves.append(subprocess.Popen([str(PEERS / "dcplib_rig_slave"), "--dcpx", str(dcpx), "--port",
                                        str(port), "--max-seconds", "60"], stdout=subprocess.DEVNULL))
        time.sleep(0.3)

    try:
        us, ys, error = proxy_run(dcpx, port, 600, hooks={300: restart})
    finally:
        for p in slaves:
            p.kill()
            p.wait(timeout=10)
    kept = len(ys)
    exact = kept > 0 and len(compare(us[:kept], ys)) == 0
    ok = error is not None and kept == 300 and exact
    row("the DCPLib slave restarted (killed and started again on its port) after 300 of 600 steps",
        "a new slave in ALIVE refuses the run's requests",
        f"doStep 301 fails ({'error' if error else 'no error'}); the 300 steps before it kept and exact: {exact}",
        "pass" if ok else "FAIL")


class Relay:
    """A faulty network between the proxy and a DCPLib slave: the proxy talks to `port`, the
    relay to the slave's control port. CFG_target_network_information is rewritten to point
    at the relay, so the slave's outputs come through it as well (the proxy takes datagrams
    from the slave's address only), and CFG_source_network_information and
    CFG_param_network_information to the slave's own port (the one the relay sends to). Each datagram, either way, may be lost, duplicated or
    held back behind the next one (seeded); the relay stops with the case (bounded)."""

    def __init__(self, slave_port, loss=0.0, duplicate=0.0, reorder=0.0, seed=1):
        self.front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.front.bind(("127.0.0.1", 0))
        self.back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.back.bind(("127.0.0.1", 0))
        self.outs = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.outs.bind(("127.0.0.1", 0))
        self.port = self.front.getsockname()[1]
        self.slave = ("127.0.0.1", slave_port)
        self.rng = random.Random(seed)
        self.loss, self.duplicate, self.reorder = loss, duplicate, reorder
        self.held = {}
        self.proxy = None
        self.counts = {"lost": 0, "duplicated": 0, "reordered": 0}
        self.stop = False
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def send(self, sock, data, to, direction):
        r = self.rng.random
        if r() < self.loss:
            self.counts["lost"] += 1
            return
        if direction not in self.held and r() < self.reorder:
            self.held[direction] = (sock, data, to)
            self.counts["reordered"] += 1
            return
        sock.sendto(data, to)
        if r() < self.duplicate:
            self.counts["duplicated"] += 1
            sock.sendto(data, to)
        if direction in self.held:
            hs, hd, ht = self.held.pop(direction)
            hs.sendto(hd, ht)

    def run(self):
        end = time.monotonic() + 120
        while not self.stop and time.monotonic() < end:
            ready, _, _ = select.select([self.front, self.back, self.outs], [], [], 0.05)
            for sock in ready:
                data, addr = sock.recvfrom(70000)
                if sock is self.front:
                    self.proxy = addr
                    # CFG_target_network_information: the outputs to the relay; CFG_source_ and
                    # CFG_param_network_information: inputs and tunable parameters to the slave's
                    # own port, through the relay
                    if data[:1] in (b"\x25", b"\x26", b"\x29") and len(data) == 13:
                        to = self.outs.getsockname()[1] if data[0] == 0x25 else self.slave[1]
                        data = data[:7] + to.to_bytes(2, "little") + (0x7F000001).to_bytes(4, "little")
                    self.send(self.back, data, self.slave, "down")
                elif self.proxy is not None:
                    self.send(self.front, data, self.proxy, "up")

    def close(self):
        self.stop = True
        self.thread.join(timeout=5)
        for s_ in (self.front, self.back, self.outs):
            s_.close()


def case_faults(n=1500):
    results = []
    for label, faults in [("10 % duplicated", dict(duplicate=0.1)),
                          ("2 % lost", dict(loss=0.02)),
                          ("5 % held back behind the next datagram", dict(reorder=0.05))]:
        port = free_port()
        dcpx = rig_dcpx(OUT / "rig-faults.dcpx", port, [(port, port)], heartbeat_ms=500)
        with dcplib_slave(dcpx, port):
            relay = Relay(port, seed=7, **faults)
            try:
                dcpx_relay = rig_dcpx(OUT / "rig-faults-relay.dcpx", relay.port, [(relay.port, relay.port)],
                                      heartbeat_ms=500)
                us, ys, error = proxy_run(dcpx_relay, relay.port, n)
            finally:
                relay.close()
        wrong = compare(us[: len(ys)], ys) if len(ys) else []
        # a stale step puts the rig's state off for good: the first wrong step is what counts
        first = f"first wrong step {wrong[0] + 1}" if len(wrong) else "none wrong"
        what = f"{len(ys)} of {n} steps done, {first}" + (f"; then {error[:150]}" if error else "")
        results.append((label, what, relay.counts))
        ok = label.startswith("10 % dup") and not error and len(wrong) == 0
        row(f"NRT through a faulty network to a DCPLib slave: {label} (each direction)",
            {"10 % duplicated": "takes a duplicated input again, answers a duplicated request with 0x2013",
             "2 % lost": "does not resend outputs; a lost input leaves it on the previous inputs",
             "5 % held back behind the next datagram": "steps on the inputs it has"}[label],
            f"{what} ({relay.counts})",
            ("pass" if ok else "FAIL") if label.startswith("10 % dup") else "seen")


def proxy_fault_then_reset(dcpx, port, fault_at, fault, first=None, n_after=300):
    """RigProxy.fmu under fmpy: steps with `torque` until a doStep fails (calling fault() before
    step fault_at; at most 3000 steps), then fmi2Reset on the same instance, the parameters set
    again (without `first`, the settings that made the fault) and another run of n_after steps
    from t = 0. Returns the failing step, its error, the seconds from the reset to a connected
    instance, and the second run's inputs, outputs and error."""
    s, vr, log = proxy_instance()

    def setup(params):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.setString([vr["rig_description"]], [str(dcpx)])
        s.setInteger([vr["rig_port"]], [port])
        for name, value in (params or {}).items():
            s.setReal([vr[name]], [value])
        s.exitInitializationMode()

    failed_at, error = None, None
    setup(first)
    for k in range(3000):
        if k == fault_at:
            fault()
        s.setReal([vr["u1"], vr["u2"]], list(torque(k)))
        try:
            s.doStep(k * H, H)
        except Exception as e:
            failed_at, error = k, " ".join([str(e)] + [m for m in log if "rig at" in m][-1:])
            break
    began = time.monotonic()
    us, ys, error2 = [], [], None
    try:
        s.reset()
        setup(None)
        reconnect = time.monotonic() - began
        for k in range(n_after):
            u = torque(k)
            s.setReal([vr["u1"], vr["u2"]], list(u))
            s.doStep(k * H, H)
            us.append(u)
            ys.append(s.getReal([vr[x] for x in ("theta1", "theta2", "dtheta1", "dtheta2")]))
        s.terminate()
    except Exception as e:
        reconnect = time.monotonic() - began
        error2 = " ".join([str(e)] + [m for m in log if "rig" in m][-2:])
    with contextlib.suppress(Exception):
        s.freeInstance()
    LOGS.append(log)
    return failed_at, error, reconnect, np.array(us), np.array(ys), error2


def case_reset_after_a_fault():
    """A DCPLib slave that faulted, and an importer that resets the same proxy instance and runs
    again: the second run connects at once and is exact."""
    # the slave restarted (killed and started again on its port) before step 300
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-reset-restart.dcpx", port, [(port, port)], heartbeat_ms=200)
    start = lambda: subprocess.Popen([str(PEERS / "dcplib_rig_slave"), "--dcpx", str(dcpx), "--port",
                                      str(port), "--max-seconds", "60"], stdout=subprocess.DEVNULL)
    slaves = [start()]
    time.sleep(0.3)

    def restart():
        slaves[0].kill()
        slaves[0].wait(timeout=10)
        slaves.append(start())
        time.sleep(0.3)

    cases = []
    try:
        cases.append(("restarted before step 300", "a new slave in ALIVE refuses the run's requests",
                      proxy_fault_then_reset(dcpx, port, 300, restart)))
    finally:
        for p in slaves:
            p.kill()
            p.wait(timeout=10)
    # its heartbeat monitor (200 ms) tripped: the first run sends INF_state every second
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-reset-heartbeat.dcpx", port, [(port, port)], heartbeat_ms=200)
    with dcplib_slave(dcpx, port, seconds=60):
        cases.append(("its heartbeat monitor tripped", "ERROR_HANDLING, then ERROR_RESOLVED",
                      proxy_fault_then_reset(dcpx, port, -1, lambda: None,
                                             first={"rig_heartbeat_period": 1.0})))
    for label, dcplib, (at, error, reconnect, us, ys, error2) in cases:
        exact = len(ys) == 300 and len(compare(us, ys)) == 0
        ok = error is not None and error2 is None and exact and reconnect < 3.0
        row(f"fmi2Reset of the proxy after the DCPLib slave faulted ({label}), and a second run",
            dcplib,
            f"doStep {at} fails ({(error or 'no error')[:120]}); reset to connected in {reconnect:.2f} s; "
            f"second run {len(ys)} of 300 steps, exact: {exact}" + (f"; {error2[:150]}" if error2 else ""),
            "pass" if ok else "FAIL")


def case_dcplib_master_again(n=100):
    """A DCPLib master recovers the emulator from its fault (the standard recovery), and a second
    DCPLib master runs on it at once; a DCPLib master killed in its run (no deregistration)
    leaves the emulator held: the next one is refused (0x1003) until the emulator forgets the
    silent master (--forget-after-ms 1500), then runs."""
    with emulator("--forget-after-ms", 1500, runs=4) as (port, dcpx, emu):
        first = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta1", "--n", 100,
                              "--heartbeat-ms", 40, "--case", "silence", "--silence-ms", 500)
        began = time.monotonic()
        out = OUT / "dcplib-master-again.csv"
        second = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta1,theta2", "--n", n,
                               "--heartbeat-ms", 40, "--out", out)
        took = time.monotonic() - began
        want = plant_reference(n)
        got = np.loadtxt(out, delimiter=",")[:, 1:] if second.returncode == 0 else np.zeros((0, 2))
        exact = got.shape == (n, 2) and bool(np.all(got == want[:, :2]))
        row("a DCPLib master recovers the faulted emulator (INF_error, STC_reset, STC_deregister); a second DCPLib master runs",
            f"first: {'recovered' if first.returncode == 0 else first.stdout.strip()[-120:]}; second: "
            + ("ran" if second.returncode == 0 else second.stdout.strip()[-160:]),
            f"the second registered at once and ran {n} steps in {took:.2f} s, equal to the plant FMU: {exact}",
            "pass" if first.returncode == 0 and second.returncode == 0 and exact else "FAIL")
        mport = free_port()
        crashed = subprocess.Popen([str(PEERS / "dcplib_master"), "--dcpx", str(dcpx), "--port", str(port),
                                    "--master-port", str(mport), "--inputs", "u1,u2", "--outputs", "theta1",
                                    "--n", "100000", "--heartbeat-ms", "40"], stdout=subprocess.DEVNULL)
        time.sleep(0.5)
        crashed.kill()
        crashed.wait(timeout=10)
        refused = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta1", "--n", 10,
                                "--timeout-ms", 300)
        time.sleep(1.6)
        after = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta1", "--n", 10,
                              "--heartbeat-ms", 40)
    ok = refused.returncode != 0 and after.returncode == 0
    row("a DCPLib master killed in its run; another at once, and again after the emulator's forget time (1.5 s)",
        f"at once: {refused.stdout.strip().splitlines()[-1][:140] if refused.stdout.strip() else refused.returncode}; "
        f"after 1.6 s: {'ran' if after.returncode == 0 else after.stdout.strip()[-140:]}",
        "the held emulator refuses the stranger's STC_register (0x1003) instead of ignoring it; it takes a master again once the silent one is forgotten",
        "pass" if ok else "FAIL")


def case_master_system():
    """RigProxy.fmu in the project's master: the rig system with the controller."""
    port = free_port()
    dcpx = rig_dcpx(OUT / "rig-master.dcpx", port, [(port, port)])
    trace = OUT / "master-trace.csv"
    csv = OUT / "master-run.csv"
    with dcplib_slave(dcpx, port, trace=trace):
        run = subprocess.run([str(COSIM), "simulate", str(ROOT / "target" / "ssp" / "rig-ifntsmc2-proxy.ssp"),
                              "--stop", "2", "--set", f"plant.rig_port={port}",
                              "--set", f"plant.rig_description={dcpx}",
                              "--variables", "plant.u1,plant.u2,plant.theta1,plant.theta2",
                              "--out", str(csv)], capture_output=True, text=True, timeout=300)
    if run.returncode != 0:
        row("NRT, RigProxy.fmu in flexarm-cosim (rig-ifntsmc2-proxy, 2 s)", "", run.stderr.strip()[-300:], "FAIL")
        return
    data = np.genfromtxt(csv, delimiter=",", names=True)
    tr = np.loadtxt(trace, delimiter=",", ndmin=2)
    # the slave's k-th step used the inputs of the master's row k-1 (recorded before the step)
    u_sent = np.column_stack([data["plantu1"], data["plantu2"]])[: len(tr)]
    used = tr[:, 1:3]
    stale = int(np.count_nonzero(np.any(used != u_sent, axis=1)))
    want = recompute(u_sent[:, 0], u_sent[:, 1])[:, :2]
    got = np.column_stack([data["planttheta1"], data["planttheta2"]])[1: len(tr) + 1]
    wrong = int(np.count_nonzero(np.any(want[: len(got)] != got, axis=1)))
    ok = stale == 0 and wrong == 0 and len(tr) >= 999
    row("NRT, RigProxy.fmu in flexarm-cosim (rig-ifntsmc2-proxy with the controller, 2 s)",
        f"{len(tr)} steps, inputs used as sent: {len(tr) - stale}",
        f"recorded angles equal the recomputation: {len(got) - wrong} of {len(got)}",
        "pass" if ok else "FAIL")


def load_descriptions():
    files = [ROOT / "fmus" / "rig-proxy" / "resources" / "RigidFlexibleArmRig.dcpx"]
    emu = OUT / "emulator-range.dcpx"
    subprocess.run([str(EMULATOR), "--write-dcpx", str(emu), "--port", "9000", "--data-ports", "9000-9100",
                    "--max-missed-pdus", "3", "--heartbeat-ms", "20"], check=True, timeout=30)
    files.append(emu)
    motor = C_EXAMPLE / "motor.dcpx"
    if motor.exists():
        files.append(motor)
    r = subprocess.run([str(PEERS / "dcplib_load_dcpx")] + [str(f) for f in files],
                       capture_output=True, text=True, timeout=60)
    ok = r.returncode == 0
    names = ", ".join(f.name for f in files)
    row(f"the project's descriptions in DCPLib's reader ({names})",
        r.stdout.strip().replace("\n", "; ").replace(str(ROOT) + "/", ""),
        "initialization=\"false\" on every output",
        "pass" if ok else "FAIL")


def dcplib_master(dcpx, port, *extra):
    mport = free_port()
    args = [str(PEERS / "dcplib_master"), "--dcpx", str(dcpx), "--port", str(port),
            "--master-port", str(mport)] + [str(a) for a in extra]
    return subprocess.run(args, capture_output=True, text=True, timeout=300)


@contextlib.contextmanager
def emulator(*extra, heartbeat_ms=100, runs=1):
    port = free_port()
    dcpx = OUT / f"emulator-{port}.dcpx"
    subprocess.run([str(EMULATOR), "--write-dcpx", str(dcpx), "--port", str(port),
                    "--heartbeat-ms", str(heartbeat_ms)] + [str(a) for a in extra], check=True, timeout=30)
    with process([EMULATOR, "--port", port, "--heartbeat-ms", heartbeat_ms, "--max-runs", runs,
                  "--max-seconds", 120] + list(extra), "listening on") as p:
        yield port, dcpx, p


def plant_reference(n, outputs=("theta1", "theta2", "w_tip"), alpha=None):
    """The plant FMU stepped as the emulator steps it (2 ms, inputs of dcplib_master);
    `alpha` = (k, value) sets the tunable alpha before step k (1-based), as dcplib_master
    --tunable alpha --tunable-at k --tunable-value value does."""
    md = read_model_description(PLANT)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(PLANT),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="plant")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    ys, t = [], 0.0
    for k in range(1, n + 1):
        if alpha and k == alpha[0]:
            s.setReal([vr["alpha"]], [alpha[1]])
        s.setReal([vr["u1"], vr["u2"]], [0.1 * math.sin(0.01 * k), 0.2 * math.sin(0.01 * k)])
        s.doStep(t, H)
        t = k * H
        ys.append(s.getReal([vr[x] for x in outputs]))
    s.terminate()
    s.freeInstance()
    return np.array(ys)


def case_dcplib_master_nrt(n=1000):
    with emulator() as (port, dcpx, emu):
        out = OUT / "dcplib-master-nrt.csv"
        r = dcplib_master(dcpx, port, "--id", 7, "--inputs", "u1,u2", "--outputs", "theta1,theta2,w_tip",
                          "--n", n, "--heartbeat-ms", 40, "--out", out)
    if r.returncode != 0:
        row(f"NRT, DCPLib master (slave id 7) -> rig-emulator, {n} steps", r.stdout.strip()[-200:], "", "FAIL")
        return
    got = np.loadtxt(out, delimiter=",")[:, 1:]
    want = plant_reference(n)
    equal = int(np.count_nonzero(np.all(got == want, axis=1)))
    row(f"NRT, DCPLib master (slave id 7, heartbeat 40 ms) -> rig-emulator, {n} steps",
        "registers with receiver 7, checks every answer's sender",
        f"answers as 7; outputs equal the plant FMU stepped directly: {equal} of {n}",
        "pass" if equal == n else "FAIL")


def case_tunable_to_dcplib_slave(n=1000, runs=3):
    """The proxy's tunable alpha, changed during the run, reaches DCPLib's slave: its trace
    holds alpha as each step found it."""
    changes = {100: 0.2, 101: -0.3, 600: 0.9}
    expected, a = [], 0.7
    for k in range(n):
        a = changes.get(k, a)
        expected.append(a)
    results = []
    for r in range(runs):
        port = free_port()
        dcpx = rig_dcpx(OUT / "rig-tunable.dcpx", port, [(port, port)], tunable=True)
        trace = OUT / f"tunable-trace-{r}.csv"
        with dcplib_slave(dcpx, port, trace=trace):
            us, ys, error = proxy_run(dcpx, port, n, alpha=changes)
        if error:
            results.append(f"error: {error}")
            continue
        tr = np.loadtxt(trace, delimiter=",", ndmin=2)
        wrong = int(np.count_nonzero(tr[:, 5] != np.array(expected[: len(tr)])))
        stale = compare(us, ys)
        results.append(wrong if len(tr) == n and len(stale) == 0 else f"{wrong} ({len(tr)} steps traced)")
    ok = all(x == 0 for x in results)
    row(f"NRT, proxy (fmpy) changes its tunable alpha 3 times during the run -> DCPLib slave, {runs} runs of {n} steps",
        "takes CFG_tunable_parameter, CFG_param_network_information and DAT_parameter",
        "DAT_parameter before the step's inputs, on the control port",
        f"{'pass' if ok else 'FAIL'}: steps on another alpha than the one set before them, per run {results}")


def case_dcplib_master_tunable(n=600, at=200, value=-0.4):
    with emulator() as (port, dcpx, emu):
        out = OUT / "dcplib-master-tunable.csv"
        r = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta2,w_tip,y2", "--n", n,
                          "--heartbeat-ms", 40, "--tunable", "alpha", "--tunable-at", at,
                          "--tunable-value", value, "--out", out)
    label = f"NRT, DCPLib master sets the emulator's tunable alpha to {value} at step {at} of {n}"
    if r.returncode != 0:
        row(label, r.stdout.strip()[-200:], "", "FAIL")
        return
    got = np.loadtxt(out, delimiter=",")[:, 1:]
    want = plant_reference(n, outputs=("theta2", "w_tip", "y2"), alpha=(at, value))
    equal = int(np.count_nonzero(np.all(got == want, axis=1)))
    unchanged = plant_reference(n, outputs=("theta2", "w_tip", "y2"))
    moved = int(np.count_nonzero(got[:, 2] != unchanged[:, 2]))
    row(label, "CFG_tunable_parameter, CFG_param_network_information, one DAT_parameter",
        f"outputs (theta2, w_tip, y2) equal the plant FMU with the same change: {equal} of {n}; "
        f"y2 differs from the unchanged run on {moved} steps",
        "pass" if equal == n and moved == n - at + 1 else "FAIL")


def emulator_report(emu):
    emu.wait(timeout=30)
    return emu.stdout.read()


def case_dcplib_master_pauses(n=3000):
    with emulator() as (port, dcpx, emu):
        r = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta1", "--n", n,
                          "--heartbeat-ms", 40, "--pause-every", 1000, "--pause-ms", 1000)
        report = emulator_report(emu)
    ok = r.returncode == 0 and "OK" in r.stdout and " faults 0 " in report
    held = re.search(r"held-early (\d+)", report)
    row(f"DCPLib master with its heartbeat thread (40 ms), {n} steps, pausing 1 s twice",
        "INF_state from its own thread, on the same sequence ids as its requests",
        f"heartbeat 100 ms held; requests that came one id early, held and served in order: {held.group(1) if held else '?'}",
        "pass" if ok else f"FAIL: {r.stdout.strip()[-200:]} {report[-200:]}")


def case_dcplib_master_silence():
    with emulator() as (port, dcpx, emu):
        r = dcplib_master(dcpx, port, "--inputs", "u1,u2", "--outputs", "theta1", "--n", 100,
                          "--heartbeat-ms", 40, "--case", "silence", "--silence-ms", 500)
        emu.kill()
        log = emu.stdout.read()
    reaction = re.search(r"watchdog reaction: ([0-9.]+) ms", log)
    lines = [l for l in r.stdout.splitlines() if l.startswith(("after", "INF_error", "STC_"))]
    ok = r.returncode == 0 and "INF_error: 0x1002" in r.stdout
    row("master silence (heartbeat 100 ms), then INF_state, INF_error, STC_reset, STC_deregister",
        "; ".join(lines) or r.stdout.strip()[-200:],
        f"error state {reaction.group(1) if reaction else '?'} ms after the last INF_state (the slave library reads the inputs as zero there), master kept registered",
        "pass" if ok else "FAIL")


def case_dcplib_master_srt():
    with emulator() as (port, dcpx, emu):
        r = dcplib_master(dcpx, port, "--mode", "srt", "--inputs", "u1,u2", "--outputs", "theta1",
                          "--heartbeat-ms", 40, "--srt-seconds", 3)
    m = re.search(r"srt steps (\d+) outputs (\d+)", r.stdout)
    ok = r.returncode == 0 and m and int(m.group(2)) >= 0.9 * 1500
    row("SRT, DCPLib master -> rig-emulator, 3 s",
        f"sent {m.group(1) if m else '?'} input PDUs" if m else r.stdout.strip()[-200:],
        f"output PDUs received: {m.group(2) if m else '?'} (1500 expected)",
        "pass" if ok else "FAIL")


def case_dcplib_master_motor_rig(n=500):
    exe, dcpx = C_EXAMPLE / "motor_rig", C_EXAMPLE / "motor.dcpx"
    if not exe.exists() or not dcpx.exists():
        row("DCPLib master -> the C example on the slave library", "",
            f"{exe} missing (cargo test -p rig-slave --test c_example builds it)", "FAIL")
        return
    p = subprocess.Popen([str(exe), str(dcpx), "60"], stdout=subprocess.PIPE, text=True)
    try:
        port = int(p.stdout.readline().split()[1])
        out = OUT / "dcplib-master-motor.csv"
        r = dcplib_master(dcpx, port, "--inputs", "tau", "--outputs", "angle,omega", "--n", n,
                          "--out", out)
    finally:
        p.kill()
        p.wait(timeout=10)
    if r.returncode != 0:
        row(f"NRT, DCPLib master -> the C example (motor_rig.c on librig_slave), {n} steps",
            r.stdout.strip()[-200:], "", "FAIL")
        return
    got = np.loadtxt(out, delimiter=",")[:, 1:]
    angle = omega = 0.0
    want = []
    for k in range(1, n + 1):
        tau = 0.1 * math.sin(0.01 * k)
        omega += tau / 1.0 * H
        angle += omega * H
        want.append((angle, omega))
    equal = int(np.count_nonzero(np.all(got == np.array(want), axis=1)))
    row(f"NRT, DCPLib master -> the C example (motor_rig.c on librig_slave), {n} steps",
        "register, configure, steps, stop, deregister",
        f"angle and rate equal the recomputation: {equal} of {n}",
        "pass" if equal == n else "FAIL")


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    for need in [PEERS / "dcplib_rig_slave", PEERS / "dcplib_master", PEERS / "dcplib_load_dcpx",
                 PROXY, PLANT, EMULATOR, COSIM]:
        if not need.exists():
            sys.exit(f"harness: {need} is missing: run interop/dcplib/run.sh")
    print("| case | DCPLib | the project | result |\n|---|---|---|---|", flush=True)
    load_descriptions()
    case_nrt("one port (the Control port)", "one-port", lambda p: [(p, p)])
    case_nrt("a port range (1024-65535)", "port-range", lambda p: [(1024, 65535)])
    case_separate_port()
    case_heartbeat_pauses()
    case_srt()
    case_slave_restart()
    case_reset_after_a_fault()
    case_faults()
    case_master_system()
    case_dcplib_master_nrt()
    case_dcplib_master_pauses()
    case_dcplib_master_silence()
    case_dcplib_master_again()
    case_dcplib_master_srt()
    case_dcplib_master_motor_rig()
    case_tunable_to_dcplib_slave()
    case_dcplib_master_tunable()
    table = ["| case | DCPLib | the project | result |", "|---|---|---|---|"]
    table += [f"| {c} | {d} | {p} | {r} |" for c, d, p, r in rows]
    (OUT / "interop.md").write_text("\n".join(table) + "\n")
    failed = [c for c, _, _, r in rows if r.startswith("FAIL")]
    seen = [c for c, _, _, r in rows if r.startswith("seen")]
    print(f"\n{len(rows) - len(failed) - len(seen)} passed, {len(failed)} failed, {len(seen)} seen")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
