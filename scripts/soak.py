#!/usr/bin/env python3
"""The rig link's soak: RigProxy.fmu driven by the project's co-simulation engine (the
`cosim_engine` package, one communication step of 2 ms at a time) for `--seconds`, through a
relay on loopback that loses, duplicates, reorders and delays datagrams at set rates, against
rig-emulator or a DCPLib slave, which the soak restarts every `--restart-every` seconds. When a
doStep fails (a restart, a fault), the soak resets the execution and initialises again: the
proxy reconnects, and the count of recoveries goes up.

What it reports (a Markdown table, on stdout and appended to `--out`; the figures also as JSON
with `--json`):
- steps done, connections, recoveries (a reconnect after a failed doStep), errors by kind;
- steps on wrong inputs, from the slave's trace (one line per step it computed: its number in
  its run and the torques it used): a step on torques the master never sent, or (NRT) on any
  but the next step's torques, or (SRT) on torques older than the previous step's, is wrong;
- NRT: the outputs after every step recomputed from the torques sent (emulator: the plant FMU
  stepped in the same execution; DCPLib: its double integrator): a step whose outputs differ
  in one bit is wrong;
- wrong steps not reported as an error (the number that must be 0), sequence-id wraps (the
  input data id wraps every 65 536 steps of a connection), SRT steps without new outputs;
- the soak process's memory (VmRSS) and open descriptors, and the slave's, sampled over time:
  the first sample after the warm-up (the first minute, and the check's window of the last
  10 000 steps sent full) against the last, and the largest.

usage: .venv/bin/python scripts/soak.py [--mode nrt|srt] [--slave emulator|dcplib]
           [--seconds S] [--loss P] [--duplicate P] [--reorder P] [--delay-probability P]
           [--delay-ms MS] [--restart-every S] [--reply-timeout S] [--sample-every S]
           [--seed N] [--keep] [--out FILE] [--json FILE]

Needs the release build and the packed FMUs (bash scripts/setup.sh, cargo run --release -p
fmu-pack, cargo build --release -p rig-emulator), and for --slave dcplib the DCPLib peers that
interop/dcplib/run.sh builds (target/dcplib/dcplib_rig_slave). Every wait is bounded; the
relay and the slaves end with the soak.
"""
import argparse
import collections
import contextlib
import heapq
import json
import math
import multiprocessing as mp
import os
import pathlib
import queue
import random
import re
import select
import signal
import socket
import subprocess
import shutil
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
PROXY = ROOT / "target" / "fmu" / "RigProxy.fmu"
PLANT = ROOT / "target" / "fmu" / "RigidFlexibleArm.fmu"
EMULATOR = ROOT / "target" / "release" / "rig-emulator"
DCPLIB_SLAVE = pathlib.Path(os.environ.get("DCPLIB_PEERS", ROOT / "target" / "dcplib")) / "dcplib_rig_slave"
H = 0.002
OUTPUTS = ("theta1", "theta2", "dtheta1", "dtheta2")
# one STC_register after a failed step may meet a slave that is not listening yet
MAX_CONNECT_ATTEMPTS = 200


def torque(k):
    """The torques of the k-th step of the whole soak: never the same pair twice in 10^8
    steps, so that a slave's trace names the step whose inputs it ran on."""
    return 0.3 * math.sin(0.013 * k + 0.1), -0.2 * math.cos(0.007 * k + 0.2)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# ---------------------------------------------------------------------------------------------
# The relay: a faulty network between the proxy and the slave, in a process of its own.

CAPTURE = 96  # datagrams the relay remembers, for a capture at an error (--capture)


def pdu_summary(data):
    """A datagram in a few words for a capture (DCP 1.0 section 3.3.7): a request's or data
    PDU's sequence id, a response's answered id, a notification's state."""
    if not data:
        return "empty"
    t = data[0]
    word = int.from_bytes(data[1:3], "little") if len(data) >= 3 else None
    if t == 0xE0 and len(data) >= 3:
        return f"0x{t:02X} NTF_state_changed state {data[2]}"
    if 0xB0 <= t <= 0xBF and word is not None:
        return f"0x{t:02X} answers {word}" + (f" code 0x{int.from_bytes(data[6:8], 'little'):04X}"
                                               if t == 0xB1 and len(data) >= 8 else "")
    if word is not None:
        return f"0x{t:02X} seq {word} len {len(data)}"
    return f"0x{t:02X} len {len(data)}"


def relay_main(front_port, slave_port, faults, seed, stop, ready, counts_out, until, dumps=None,
               dumped=None):
    """Forwards datagrams between the proxy (whoever sends to `front_port`) and the slave's
    control port. CFG_target_network_information is rewritten to the relay's own output socket
    and CFG_source_network_information and CFG_param_network_information to the slave's
    control port, so that every datagram passes through here. Each datagram, either way, may be
    lost, sent twice, held back behind the next one of its direction, or delayed by `delay_ms`. With `dumps` (a queue of paths),
    the last CAPTURE datagrams (time, direction, what became of each) go to each path asked
    for, and `dumped` gets the path back."""
    front = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    front.bind(("127.0.0.1", front_port))
    back = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    back.bind(("127.0.0.1", 0))
    outs = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    outs.bind(("127.0.0.1", 0))
    slave = ("127.0.0.1", slave_port)
    ready.set()
    rng = random.Random(seed)
    counts = {"forwarded": 0, "lost": 0, "duplicated": 0, "reordered": 0, "delayed": 0}
    held = {}
    late = []  # (due, n, sock, data, to)
    n = 0
    proxy = None
    recent = collections.deque(maxlen=CAPTURE)

    def note(direction, data, fate):
        if dumps is not None:
            recent.append((round(time.monotonic(), 6), direction, fate, pdu_summary(data)))

    def send(sock, data, to, direction):
        nonlocal n
        counts["forwarded"] += 1
        r = rng.random
        if r() < faults["loss"]:
            counts["lost"] += 1
            note(direction, data, "lost")
            return
        if r() < faults["delay_probability"]:
            counts["delayed"] += 1
            n += 1
            heapq.heappush(late, (time.monotonic() + faults["delay_ms"] / 1e3, n, sock, data, to))
            note(direction, data, "delayed")
            return
        if direction not in held and r() < faults["reorder"]:
            counts["reordered"] += 1
            held[direction] = (sock, data, to)
            note(direction, data, "held")
            return
        sock.sendto(data, to)
        note(direction, data, "sent")
        if r() < faults["duplicate"]:
            counts["duplicated"] += 1
            sock.sendto(data, to)
            note(direction, data, "sent again")
        if direction in held:
            hs, hd, ht = held.pop(direction)
            hs.sendto(hd, ht)
            note(direction, hd, "sent (held)")

    while not stop.is_set() and time.monotonic() < until:
        while dumps is not None and not dumps.empty():
            path = dumps.get()
            with open(path, "w") as f:
                json.dump(list(recent), f, indent=0)
            dumped.put(path)
        wait = 0.01
        if late:
            wait = max(0.0, min(wait, late[0][0] - time.monotonic()))
        ready, _, _ = select.select([front, back, outs], [], [], wait)
        for sock in ready:
            try:
                data, addr = sock.recvfrom(70000)
            except OSError:
                continue
            if sock is front:
                proxy = addr
                if data[:1] in (b"\x25", b"\x26", b"\x29") and len(data) == 13:
                    to = outs.getsockname()[1] if data[0] == 0x25 else slave_port
                    data = data[:7] + to.to_bytes(2, "little") + (0x7F000001).to_bytes(4, "little")
                send(back, data, slave, "down")
            elif proxy is not None:
                send(front, data, proxy, "up")
        now = time.monotonic()
        while late and late[0][0] <= now:
            _, _, sock, data, to = heapq.heappop(late)
            try:
                sock.sendto(data, to)
                note("down" if sock is back else "up", data, "sent (delayed)")
            except OSError:
                pass
    counts_out.put(counts)


# ---------------------------------------------------------------------------------------------
# The slaves.

class Slave:
    """The slave process, started again by `restart` on the same port; each process writes its
    own trace file."""

    def __init__(self, kind, port, relay_port, work, seconds):
        self.kind, self.port, self.work = kind, port, work
        self.seconds = seconds
        self.traces = []
        self.proc = None
        self.restarts = 0
        if kind == "emulator":
            self.dcpx = work / "soak-emulator.dcpx"
            subprocess.run([str(EMULATOR), "--write-dcpx", str(self.dcpx), "--port", str(relay_port),
                            "--heartbeat-ms", "500"], check=True, timeout=30)
        else:
            sys.path.insert(0, str(ROOT / "interop" / "dcplib"))
            import harness  # the DCPLib rig's description, as the interop harness writes it
            # the proxy's view (the relay's port) and the slave's own (its port: DCPLib checks
            # the network information against it)
            self.dcpx = harness.rig_dcpx(work / "soak-dcplib.dcpx", relay_port,
                                         [(relay_port, relay_port)], heartbeat_ms=500)
            self.own_dcpx = harness.rig_dcpx(work / "soak-dcplib-slave.dcpx", port,
                                             [(port, port)], heartbeat_ms=500)
        self.start()

    def start(self):
        trace = self.work / f"trace-{len(self.traces)}.csv"
        self.traces.append(trace)
        if self.kind == "emulator":
            args = [EMULATOR, "--port", self.port, "--heartbeat-ms", 500, "--trace", trace,
                    "--max-seconds", self.seconds + 120]
        else:
            args = [DCPLIB_SLAVE, "--dcpx", self.own_dcpx, "--port", self.port, "--trace", trace,
                    "--max-seconds", int(self.seconds + 120)]
        self.started = time.monotonic()
        self.proc = subprocess.Popen([str(a) for a in args], stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)
        first = self.proc.stdout.readline()
        if not first.startswith("listening on"):
            raise RuntimeError(f"the {self.kind} slave did not start: {first}")
        # the rest of its output is not read: keep the pipe from filling
        self.proc.stdout.close()

    def restart(self):
        self.stop()
        self.restarts += 1
        self.start()

    def stop(self):
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait(timeout=10)
            self.proc = None


def proc_sample(pid):
    """(VmRSS in kB, open descriptors) of a process, or None when it is gone."""
    try:
        status = pathlib.Path(f"/proc/{pid}/status").read_text()
        rss = int(re.search(r"VmRSS:\s+(\d+) kB", status).group(1))
        fds = len(os.listdir(f"/proc/{pid}/fd"))
        return rss, fds
    except (OSError, AttributeError):
        return None


# ---------------------------------------------------------------------------------------------
# The check of what the slave ran on.

class TraceCheck:
    """Follows the slave's trace while the soak runs (bounded memory, whatever the duration):
    for every step the slave computed, the soak step whose torques it used, looked up among the
    last WINDOW (10 000) steps sent. Counts steps on torques never sent (or sent more than WINDOW steps
    ago), steps on the wrong step's torques (NRT: any but the step after the previous one;
    SRT: older than the previous step's), and SRT ticks on held inputs (the previous step's
    again: not wrong in SRT, whose slave samples what it has)."""

    WINDOW = 10_000

    def __init__(self, mode):
        self.mode = mode
        self.recent = {}
        self.order = collections.deque()
        self.file = None
        self.partial = ""
        self.prev = None
        self.traced = self.never = self.wrong = self.held = 0

    def sent(self, k, u):
        self.recent[u] = k
        self.order.append((k, u))
        while len(self.order) > self.WINDOW:
            k0, u0 = self.order.popleft()
            if self.recent.get(u0) == k0:
                del self.recent[u0]

    def follow(self, path):
        """Reads what the current trace file has now; a new path (a restarted slave) starts a
        new file, after the rest of the old one."""
        if self.file is not None and self.file.name != str(path):
            self.poll()
            self.file.close()
            self.file = None
        if self.file is None:
            if not pathlib.Path(path).exists():
                return
            self.file = open(path)
            self.partial = ""
            self.prev = None
        self.poll()

    def poll(self):
        if self.file is None:
            return
        chunk = self.file.read(1 << 20)
        while chunk:
            text = self.partial + chunk
            lines = text.split("\n")
            self.partial = lines.pop()
            for line in lines:
                self.line(line)
            chunk = self.file.read(1 << 20)

    def line(self, line):
        fields = line.strip().split(",")
        try:
            k, u = int(fields[0]), (float(fields[1]), float(fields[2]))
        except (ValueError, IndexError):
            return  # a line cut by the kill
        self.traced += 1
        if k == 1:
            self.prev = None  # a new run of the slave
        g = self.recent.get(u)
        if g is None:
            if not (u == (0.0, 0.0) and self.mode == "srt"):
                self.never += 1  # (SRT: a tick before the first input of a run reads zero)
            return
        if self.prev is not None:
            if self.mode == "nrt" and g != self.prev + 1:
                self.wrong += 1
            elif self.mode == "srt" and g < self.prev:
                self.wrong += 1
            elif self.mode == "srt" and g == self.prev:
                self.held += 1
        self.prev = g


def recompute_dcplib(th, dth, u):
    """One step of the DCPLib rig's dynamics, the float operations of its peer program."""
    for i in range(2):
        dth[i] = dth[i] + H * u[i]
        th[i] = th[i] + H * dth[i]
    return (th[0], th[1], dth[0], dth[1])


def error_kind(text):
    for kind, pattern in [
        ("slave restarted (ALIVE)", "ALIVE"),
        ("slave in its error state", "error state"),
        ("slave taken by another master", "registered to another master"),
        ("no answer", "no answer"),
        ("refused", "refused"),
    ]:
        if pattern in text:
            return kind
    return "other: " + text[:80]


# ---------------------------------------------------------------------------------------------

def soak(a):
    import cosim_engine as ce

    # the run's own folder (descriptions, the slave's traces): two soaks at once never share
    # one, and it goes at the end unless --keep
    base = ROOT / "target" / "soak"
    base.mkdir(parents=True, exist_ok=True)
    work = pathlib.Path(tempfile.mkdtemp(prefix=f"{a.slave}-{a.mode}-", dir=base))
    relay_port, slave_port = free_port(), free_port()
    ctx = mp.get_context("spawn")
    stop, ready, counts_q = ctx.Event(), ctx.Event(), ctx.Queue()
    dumps, dumped = (ctx.Queue(), ctx.Queue()) if a.capture else (None, None)
    faults = {"loss": a.loss, "duplicate": a.duplicate, "reorder": a.reorder,
              "delay_probability": a.delay_probability, "delay_ms": a.delay_ms}
    relay = ctx.Process(target=relay_main, args=(relay_port, slave_port, faults, a.seed, stop, ready,
                                                 counts_q, time.monotonic() + a.seconds + 600, dumps,
                                                 dumped), daemon=True)
    relay.start()
    if not ready.wait(timeout=60):
        raise SystemExit("soak: the relay did not start within 60 s")
    slave = Slave(a.slave, slave_port, relay_port, work, a.seconds)

    b = ce.SystemBuilder("soak")
    b.add_fmu("proxy", str(PROXY))
    recompute_plant = a.mode == "nrt" and a.slave == "emulator"
    if recompute_plant:
        b.add_fmu("plant", str(PLANT))
    b.set_parameter("proxy.rig_description", str(slave.dcpx))
    b.set_parameter("proxy.rig_port", relay_port)
    b.set_parameter("proxy.rig_mode", 2 if a.mode == "nrt" else 1)
    b.set_parameter("proxy.rig_reply_timeout", a.reply_timeout)
    b.step_size(H)
    b.stop_time(1e9)
    system = b.build()
    ex = ce.Execution(system)
    proxy_out = [system.var(f"proxy.{n}") for n in OUTPUTS]
    plant_out = [system.var(f"plant.{n}") for n in OUTPUTS] if recompute_plant else []
    inputs = [system.var("proxy.u1"), system.var("proxy.u2")]
    if recompute_plant:
        inputs += [system.var("plant.u1"), system.var("plant.u2")]

    check = TraceCheck(a.mode)
    k = 0  # steps of the whole soak
    steps = connections = recoveries = connect_retries = 0
    wrong_outputs = 0
    wraps = 0
    errors = {}
    window_full = math.inf  # when the check's window of sent torques was full
    error_log = []
    samples = []
    stale_steps = 0
    began = time.monotonic()
    end = began + a.seconds
    next_restart = began + a.restart_every if a.restart_every > 0 else math.inf
    next_sample = began
    failed_before = False
    pid = os.getpid()

    def sample():
        me, it = proc_sample(pid), proc_sample(slave.proc.pid) if slave.proc else None
        samples.append((time.monotonic() - began, me, it))

    while time.monotonic() < end:
        for _ in range(MAX_CONNECT_ATTEMPTS):
            try:
                ex.initialize()
                break
            except ce.Error as e:
                connect_retries += 1
                why = [m[3] for m in ex.messages() if m[0] == "proxy" and m[1].lower() == "error"]
                kind = "connecting: " + error_kind(why[-1] if why else str(e))
                errors[kind] = errors.get(kind, 0) + 1
                if len(error_log) < 200:
                    error_log.append((round(time.monotonic() - began, 3),
                                      round(time.monotonic() - slave.started, 3),
                                      "connecting: " + (why[-1] if why else str(e))[:300]))
                ex.reset()
                time.sleep(0.05)
        else:
            why = [m[3] for m in ex.messages() if m[0] == "proxy" and m[1].lower() == "error"]
            raise SystemExit(f"soak: no connection after {MAX_CONNECT_ATTEMPTS} attempts; the last "
                             f"error: {why[-1] if why else '?'}; errors so far: {errors}")
        connections += 1
        if failed_before:
            recoveries += 1
        failed_before = False
        seg_steps = 0
        th, dth = [0.0, 0.0], [0.0, 0.0]
        seg_wrong = False
        last_outputs = None
        while True:
            now = time.monotonic()
            if now >= end:
                break
            if now >= next_sample:
                sample()
                next_sample = now + a.sample_every
            if now >= next_restart:
                slave.restart()
                next_restart = now + a.restart_every
            if k % 1000 == 0:
                check.follow(slave.traces[-1])
            k += 1
            u = torque(k)
            check.sent(k, u)
            if k == TraceCheck.WINDOW:
                window_full = time.monotonic() - began
            for v, x in zip(inputs, u + u):
                ex.set(v, x)
            try:
                ex.step()
            except ce.Error as e:
                # the FMU's own message names the cause; the engine's error names the call
                why = [m[3] for m in ex.messages() if m[0] == "proxy" and m[1].lower() == "error"]
                kind = error_kind(why[-1] if why else str(e))
                errors[kind] = errors.get(kind, 0) + 1
                if len(error_log) < 200:
                    # when, and how long after the slave's last (re)start: an error long after
                    # it was not provoked by the restart
                    error_log.append((round(time.monotonic() - began, 3),
                                      round(time.monotonic() - slave.started, 3),
                                      (why[-1] if why else str(e))[:300]))
                    if dumps is not None:
                        # what the relay saw last: which datagram went unanswered, and where
                        path = work / f"capture-{len(error_log)}.json"
                        dumps.put(str(path))
                        with contextlib.suppress(queue.Empty):
                            dumped.get(timeout=5)
                        error_log[-1] += (str(path),)
                failed_before = True
                break
            steps += 1
            seg_steps += 1
            got = tuple(ex.get(v) for v in proxy_out)
            if a.mode == "srt":
                stale_steps += got == last_outputs
                last_outputs = got
            elif not seg_wrong:
                if recompute_plant:
                    want = tuple(ex.get(v) for v in plant_out)
                else:
                    want = recompute_dcplib(th, dth, u)
                if got != want:
                    # the first wrong step of a connection; the ones after it follow from it
                    wrong_outputs += 1
                    seg_wrong = True
        wraps += seg_steps // 65536
        if time.monotonic() < end:
            ex.reset()
    try:
        ex.terminate()
    except ce.Error:
        pass
    sample()
    slave.stop()
    check.follow(slave.traces[-1])
    stop.set()
    relay.join(timeout=10)
    counts = counts_q.get(timeout=10) if not counts_q.empty() else {}
    traced, never, wrong_inputs, held = check.traced, check.never, check.wrong, check.held
    if check.file is not None:
        check.file.close()
    if a.keep:
        print(f"soak: the descriptions and the slave's traces are in {work}", file=sys.stderr)
    else:
        shutil.rmtree(work, ignore_errors=True)
    wall = time.monotonic() - began

    # memory and descriptors after the warm-up: the first minute (half of a shorter run), and
    # the check's own window of sent torques full (it grows until then, by design)
    warm = [s for s in samples if s[0] >= max(min(60.0, a.seconds / 2), window_full)] or samples[-1:]
    def growth(i, j):
        xs = [s[i][j] for s in warm if s[i] is not None]
        if not xs:
            return "n/a"
        return f"{xs[0]} -> {xs[-1]} (max {max(xs)}, {xs[-1] - xs[0]:+d})"

    unreported = wrong_inputs + never + wrong_outputs
    figures = {
        "mode": a.mode, "slave": a.slave, "seconds": round(wall, 1), "steps": steps,
        "connections": connections, "recoveries": recoveries, "connect_retries": connect_retries,
        "slave_restarts": slave.restarts, "errors": errors, "relay": counts,
        "error_log": error_log,
        # (seconds, (soak VmRSS kB, fds), (slave VmRSS kB, fds)), the first 1000
        "samples": samples[:1000],
        "traced_steps": traced, "steps_on_inputs_never_sent": never,
        "steps_on_wrong_inputs": wrong_inputs, "srt_steps_on_held_inputs": held,
        "nrt_steps_with_wrong_outputs": wrong_outputs, "wrong_steps_not_reported": unreported,
        "input_sequence_wraps": wraps, "srt_steps_without_new_outputs": stale_steps,
        "soak_rss_kb": growth(1, 0), "soak_fds": growth(1, 1),
        "slave_rss_kb": growth(2, 0), "slave_fds": growth(2, 1),
        "faults": {"loss": a.loss, "duplicate": a.duplicate, "reorder": a.reorder,
                   "delay_probability": a.delay_probability, "delay_ms": a.delay_ms,
                   "restart_every_s": a.restart_every, "seed": a.seed},
    }
    return figures


def table(f):
    fl = f["faults"]
    rows = [
        ("slave, mode", f"{f['slave']}, {f['mode'].upper()}"),
        ("wall time", f"{f['seconds']} s"),
        ("faults injected (each direction)",
         f"loss {fl['loss']}, duplication {fl['duplicate']}, reordering {fl['reorder']}, "
         f"delay {fl['delay_ms']} ms with p {fl['delay_probability']}; slave restarted every "
         f"{fl['restart_every_s']} s; seed {fl['seed']}"),
        ("relay", ", ".join(f"{k} {v}" for k, v in f["relay"].items())),
        ("steps done", f["steps"]),
        ("connections; recoveries after a failed step; connection attempts refused",
         f"{f['connections']}; {f['recoveries']}; {f['connect_retries']}"),
        ("slave restarts", f["slave_restarts"]),
        ("errors by kind", ", ".join(f"{k} {v}" for k, v in f["errors"].items()) or "none"),
        ("steps the slave traced", f["traced_steps"]),
        ("steps on torques never sent", f["steps_on_inputs_never_sent"]),
        ("steps on the wrong step's torques", f["steps_on_wrong_inputs"]),
        ("NRT: steps whose outputs differ from the recomputation (the first of each connection)",
         f["nrt_steps_with_wrong_outputs"]),
        ("**wrong steps not reported as an error**", f"**{f['wrong_steps_not_reported']}**"),
        ("SRT: ticks on held inputs; steps whose outputs did not change",
         f"{f['srt_steps_on_held_inputs']}; {f['srt_steps_without_new_outputs']}"),
        ("input sequence-id wraps (65 536 steps of one connection)", f["input_sequence_wraps"]),
        ("soak process VmRSS (kB), after warm-up", f["soak_rss_kb"]),
        ("soak process open descriptors", f["soak_fds"]),
        ("slave VmRSS (kB), after warm-up (per slave process)", f["slave_rss_kb"]),
        ("slave open descriptors", f["slave_fds"]),
    ]
    return "\n".join(["| soak | |", "|---|---|"] + [f"| {k} | {v} |" for k, v in rows]) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--mode", choices=["nrt", "srt"], default="nrt")
    p.add_argument("--slave", choices=["emulator", "dcplib"], default="emulator")
    p.add_argument("--seconds", type=float, default=30.0)
    p.add_argument("--loss", type=float, default=0.01)
    p.add_argument("--duplicate", type=float, default=0.01)
    p.add_argument("--reorder", type=float, default=0.01)
    p.add_argument("--delay-probability", type=float, default=0.001)
    p.add_argument("--delay-ms", type=float, default=20.0)
    p.add_argument("--restart-every", type=float, default=60.0, help="seconds; 0: never")
    p.add_argument("--sample-every", type=float, default=10.0, help="seconds between samples")
    p.add_argument("--reply-timeout", type=float, default=0.005,
                   help="the proxy's rig_reply_timeout (s): loopback answers in well under 1 ms")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--keep", action="store_true",
                   help="keep the run's folder under target/soak/ (the slave's traces)")
    p.add_argument("--capture", action="store_true",
                   help="at each error in a step, write the relay's last datagrams to capture-N.json "
                        "in the run's folder (use with --keep)")
    p.add_argument("--out", type=pathlib.Path)
    p.add_argument("--json", type=pathlib.Path)
    a = p.parse_args()
    for name in ("loss", "duplicate", "reorder", "delay_probability"):
        x = getattr(a, name)
        if not 0.0 <= x <= 0.5:
            p.error(f"--{name.replace('_', '-')} {x}: a probability in [0, 0.5]")
    if not 1.0 <= a.seconds <= 86400.0:
        p.error(f"--seconds {a.seconds}: 1 to 86400")
    if not 0.0 <= a.delay_ms <= 5000.0:
        p.error(f"--delay-ms {a.delay_ms}: 0 to 5000")
    if not 0.0001 <= a.reply_timeout <= 10.0:
        p.error(f"--reply-timeout {a.reply_timeout}: 0.0001 to 10 (rig_reply_timeout's range)")
    if not 0.1 <= a.sample_every <= 3600.0:
        p.error(f"--sample-every {a.sample_every}: 0.1 to 3600")
    needs = [PROXY, EMULATOR] + ([PLANT] if a.slave == "emulator" else [DCPLIB_SLAVE])
    for need in needs:
        if not need.exists():
            sys.exit(f"soak: {need} is missing (see the usage: {__file__})")
    f = soak(a)
    text = table(f)
    print(text)
    if a.out:
        with open(a.out, "a") as out:
            out.write(text + "\n")
    if a.json:
        a.json.write_text(json.dumps(f, indent=1) + "\n")
    sys.exit(1 if f["wrong_steps_not_reported"] else 0)


if __name__ == "__main__":
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))
    main()
