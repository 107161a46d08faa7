"""RigProxy.fmu in fmpy: it validates, its ports are the plant's, and against the rig emulator
(NRT, on loopback) it gives the plant's results exactly. The project's slave descriptions
validate against the DCP 1.0 schemas (XSD 1.1, with their assertions)."""
import pathlib
import re
import subprocess
import zipfile

import numpy as np
import pytest
import xmlschema
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT

SCHEMA_DIR = ROOT / "crates" / "dcp" / "schema"

# Two adjustments to the published schemas, for the validator, both documented in docs/dcp.md:
# 1. The assertion on the log flags reads, in its second branch,
#    "(@canProvideLogOnRequest eq false() and ./CapabilityFlags/@canProvideLogOnNotification)",
#    the attribute node itself as a boolean, which is true whenever it is present: no
#    description without log support can pass. Its evident intent, "eq false()", is used.
# 2. xmlschema (3.4 to 4.3 at least) gives xs:boolean attributes the typed value
#    bool(lexical form) inside assertions, so "false" compares equal to true(). Comparisons
#    "@a eq true()/false()" become comparisons of the lexical form, which is exact for the
#    canonical forms "true" and "false" that dcp::dcpx writes.
LOG_ASSERT_AS_PUBLISHED = ("./CapabilityFlags/@canProvideLogOnRequest eq false() and "
                           "./CapabilityFlags/@canProvideLogOnNotification)")
LOG_ASSERT_CORRECTED = ("./CapabilityFlags/@canProvideLogOnRequest eq false() and "
                        "./CapabilityFlags/@canProvideLogOnNotification eq false())")
BOOLEAN_COMPARISON = re.compile(r"((?:\./[A-Za-z]+/)?@[A-Za-z]+) eq (true|false)\(\)")


@pytest.fixture(scope="session")
def dcp_schema(tmp_path_factory):
    d = tmp_path_factory.mktemp("dcp-schema")
    for f in SCHEMA_DIR.glob("*.xsd"):
        text = f.read_text()
        if f.name == "dcpSlaveDescription.xsd":
            assert LOG_ASSERT_AS_PUBLISHED in text
            text = text.replace(LOG_ASSERT_AS_PUBLISHED, LOG_ASSERT_CORRECTED)
        text = BOOLEAN_COMPARISON.sub(r"string(\1) = '\2'", text)
        (d / f.name).write_text(text)
    return xmlschema.XMLSchema11(str(d / "dcpSlaveDescription.xsd"))


def test_validate_fmu_reports_nothing(proxy_fmu):
    assert validate_fmu(proxy_fmu) == []


def test_the_ports_are_the_plants(proxy_fmu, arm_fmu):
    # everything is the plant's, tunable parameters too (a change goes to the rig as DCP's
    # DAT_parameter), but for the plant's Model Exchange state derivatives (a rig cannot hand
    # its states to an importer's solver)
    def ports(path):
        md = read_model_description(path)
        return {(v.name, v.causality, v.variability, v.type, v.unit, v.start)
                for v in md.modelVariables
                if not v.name.startswith("rig_") and v.derivative is None}
    assert ports(proxy_fmu) == ports(arm_fmu)
    plant_tunable = {v.name for v in read_model_description(arm_fmu).modelVariables
                     if v.variability == "tunable"}
    assert plant_tunable == {"alpha"}
    proxy = read_model_description(proxy_fmu)
    assert not proxy.coSimulation.canGetAndSetFMUstate
    extra = sorted(v.name for v in proxy.modelVariables if v.name.startswith("rig_"))
    assert extra == ["rig_allow_separate_data_port", "rig_description", "rig_heartbeat_period",
                     "rig_host", "rig_key", "rig_mode", "rig_port", "rig_reply_timeout",
                     "rig_retries", "rig_slave_id"]


def test_the_shipped_slave_description_validates_against_the_dcp_schemas(proxy_fmu, tmp_path,
                                                                          emulator_binary,
                                                                          dcp_schema):
    schema = dcp_schema
    with zipfile.ZipFile(proxy_fmu) as z:
        shipped = z.read("resources/RigidFlexibleArmRig.dcpx").decode()
    schema.validate(shipped)
    # the emulator's description for other settings validates too
    out = tmp_path / "emu.dcpx"
    subprocess.run([emulator_binary, "--write-dcpx", str(out), "--port", "9000",
                    "--torque-limit", "5", "--heartbeat-ms", "20"], check=True, timeout=30)
    schema.validate(str(out))
    # and a broken one does not: the XSD 1.1 assertion that some operating mode is offered
    broken = re.sub(r"<OpMode>.*?</OpMode>", "<OpMode/>", shipped, flags=re.S)
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        schema.validate(broken)
    # and one through a rewritten boolean comparison: a heartbeat monitor without a heartbeat
    no_heartbeat = re.sub(r"<Heartbeat>.*?</Heartbeat>", "", shipped, flags=re.S)
    with pytest.raises(xmlschema.XMLSchemaValidationError):
        schema.validate(no_heartbeat)


def start_emulator(emulator_binary):
    emu = subprocess.Popen([emulator_binary, "--port", "0", "--max-runs", "1", "--max-seconds", "60"],
                           stdout=subprocess.PIPE, text=True)
    first = emu.stdout.readline()
    port = int(first.strip().rsplit(":", 1)[1])
    return emu, port


def test_against_the_emulator_the_proxy_gives_the_plants_results_exactly(proxy_fmu, arm_fmu,
                                                                         emulator_binary):
    start = {"theta1_0": 0.3, "q1_0": 0.002, "n_modes": 2}
    signals = np.array([(0.0, 0.2, -0.1), (1.0, 0.2, -0.1)],
                       dtype=[("time", np.float64), ("u1", np.float64), ("u2", np.float64)])
    outputs = ["theta1", "theta2", "q1", "q2", "w_tip", "strain1", "validity_warning"]
    plant = simulate_fmu(arm_fmu, stop_time=1.0, output_interval=0.002, step_size=0.002,
                         start_values=start, input=signals, output=outputs)
    emu, port = start_emulator(emulator_binary)
    try:
        proxy = simulate_fmu(proxy_fmu, stop_time=1.0, output_interval=0.002, step_size=0.002,
                             start_values={**start, "rig_port": port}, input=signals,
                             output=outputs)
    finally:
        report = emu.communicate(timeout=30)[0]
    assert "runs 1 steps 500 " in report, report
    # fmpy's step is next_point - time, which varies by an ulp from step to step; the proxy
    # carries a step as a whole number of the slave's ticks (DCP has no other way), i.e.
    # exactly 0.002 s. Hence agreement to rounding here, and bit for bit under the project's
    # master, whose step is constant (rig/emulator/tests/rig_system.rs).
    for name in outputs:
        assert np.allclose(plant[name], proxy[name], rtol=0, atol=1e-12), name
    assert np.array_equal(plant["theta1"][:20], proxy["theta1"][:20])


def stepped(fmu, reals, n, alpha, outputs):
    """`fmu` stepped n times by hand (FMU2Slave, a constant 2 ms step) with `reals` set in
    initialisation and the tunable alpha set to alpha[k] before doStep k; the outputs after
    each step."""
    from fmpy import extract
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="stepped")
    s.instantiate()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for name, x in reals.items():
        if isinstance(x, int):
            s.setInteger([vr[name]], [x])
        else:
            s.setReal([vr[name]], [x])
    s.exitInitializationMode()
    rows = []
    for k in range(n):
        if k in alpha:
            s.setReal([vr["alpha"]], [alpha[k]])
        s.setReal([vr["u1"], vr["u2"]], [0.3 * np.sin(0.02 * k), -0.2 * np.cos(0.015 * k)])
        s.doStep(k * 0.002, 0.002)
        rows.append(s.getReal([vr[x] for x in outputs]))
    s.terminate()
    s.freeInstance()
    return np.array(rows)


def test_alpha_tuned_during_the_run_reaches_the_rig_and_the_proxy_equals_the_plant(
        proxy_fmu, arm_fmu, emulator_binary):
    # alpha is tunable on the proxy as on the plant: a change in step mode goes to the rig as a
    # DAT_parameter before the next step's inputs, so the step after it uses it
    alpha = {150: 0.2, 151: -0.6, 400: 1.0}
    outputs = ["theta2", "w_tip", "y1", "y2"]
    start = {"theta1_0": 0.3, "q1_0": 0.002}
    n = 500
    plant = stepped(arm_fmu, start, n, alpha, outputs)
    emu, port = start_emulator(emulator_binary)
    try:
        proxy = stepped(proxy_fmu, {**start, "rig_port": port}, n, alpha, outputs)
    finally:
        report = emu.communicate(timeout=30)[0]
    assert f"runs 1 steps {n} " in report and " faults 0 " in report, report
    assert np.array_equal(plant, proxy), np.nonzero(np.any(plant != proxy, axis=1))[0][:5]
    # and alpha acted: the run without its changes differs in y2 from step 150 on, only there
    unchanged = stepped(arm_fmu, start, n, {}, outputs)
    moved = np.nonzero(unchanged[:, 3] != proxy[:, 3])[0]
    assert moved[0] == 150 and len(moved) == n - 150, moved[:5]
    assert np.array_equal(unchanged[:, :3], proxy[:, :3])


def test_no_rig_is_an_error_that_names_the_address(proxy_fmu):
    # In a child process: fmpy keeps a process-wide pointer to the last custom logger and does
    # not free an instance whose initialisation failed, so a failing simulate_fmu with a
    # logger would leave the next FMU of this process logging through a freed callback.
    import socket
    import sys
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))  # a port nobody answers on
    port = s.getsockname()[1]
    code = (
        "from fmpy import simulate_fmu\n"
        f"simulate_fmu({proxy_fmu!r}, stop_time=0.1, step_size=0.002, "
        f"start_values={{'rig_port': {port}, 'rig_retries': 1, 'rig_reply_timeout': 0.02}})\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    s.close()
    assert run.returncode != 0, "the run must fail"
    text = run.stdout + run.stderr
    assert f"127.0.0.1:{port}" in text and "STC_register: no answer" in text, text
    assert "fmi2ExitInitializationMode" in text, text


# A child process steps RigProxy.fmu by hand (FMU2Slave) with pauses, printing what the FMU
# logs and "step k ok" / "step k error" lines (a child, for fmpy's process-wide logger pointer;
# see test_no_rig_is_an_error_that_names_the_address).
PAUSING_IMPORTER = r'''
import sys, time
from ctypes import byref
from fmpy import calloc, free, extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                       fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
from fmpy.logging import addLoggerProxy
fmu, dcpx, port, plan = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
def logger(_c, _n, _s, _cat, message):
    print("log:", message.decode(errors="replace"), flush=True)
cb = fmi2CallbackFunctions()
cb.logger = fmi2CallbackLoggerTYPE(logger)
cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(cb))
md = read_model_description(fmu)
vr = {v.name: v.valueReference for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmu),
              modelIdentifier=md.coSimulation.modelIdentifier, instanceName="proxy")
s.instantiate(callbacks=cb)
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
s.setString([vr["rig_description"]], [dcpx])
s.setInteger([vr["rig_port"], vr["rig_retries"]], [port, 2])
s.setReal([vr["rig_reply_timeout"]], [0.02])
s.exitInitializationMode()
k, t = 0, 0.0
for item in plan.split(","):
    if item.startswith("pause"):
        time.sleep(float(item[5:]))
        continue
    if item == "kill":
        print("kill", flush=True)
        sys.stdin.readline()
        continue
    for _ in range(int(item)):
        s.setReal([vr["u1"]], [0.1])
        try:
            s.doStep(t, 0.002)
        except Exception as e:
            print(f"step {k} error", flush=True)
            sys.exit(0)
        k += 1
        t = k * 0.002
    print(f"step {k} ok", flush=True)
s.terminate()
s.freeInstance()
print("done", flush=True)
'''


def pausing_importer(proxy_fmu, emulator_binary, tmp_path, plan, heartbeat_ms=200):
    """Starts the emulator with a short heartbeat, and the child importer with `plan` (step
    counts, "pauseS", "kill": the emulator is killed there); returns (child output, emulator
    report)."""
    dcpx = tmp_path / "rig.dcpx"
    subprocess.run([emulator_binary, "--write-dcpx", str(dcpx), "--heartbeat-ms", str(heartbeat_ms)],
                   check=True, timeout=30)
    emu = subprocess.Popen([emulator_binary, "--port", "0", "--max-runs", "1", "--max-seconds", "60",
                            "--heartbeat-ms", str(heartbeat_ms)], stdout=subprocess.PIPE, text=True)
    port = int(emu.stdout.readline().strip().rsplit(":", 1)[1])
    import sys
    child = subprocess.Popen([sys.executable, "-c", PAUSING_IMPORTER, str(proxy_fmu), str(dcpx),
                              str(port), plan], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
    lines = []
    try:
        for line in child.stdout:
            lines.append(line)
            if line.strip() == "kill":
                emu.kill()
                child.stdin.write("\n")
                child.stdin.flush()
        child.wait(timeout=60)
    finally:
        child.kill()
        emu.kill()
    return "".join(lines), emu.communicate(timeout=30)[0]


def test_the_heartbeat_holds_a_monitoring_slave_while_the_importer_pauses(proxy_fmu, emulator_binary,
                                                                           tmp_path):
    # a 200 ms heartbeat: the slave trips at 200 ms without INF_state, whatever else comes;
    # the importer pauses 1 s and 0.5 s between doSteps
    out, report = pausing_importer(proxy_fmu, emulator_binary, tmp_path, "50,pause1.0,50,pause0.5,50")
    assert "step 150 ok" in out and "done" in out, out
    assert "error" not in out.replace("ERROR", ""), out
    assert "steps 150 " in report and "faults 0 " in report, report
    # the proxy's report: heartbeats sent, most of them while the importer paused
    beats = re.search(r"heartbeats (\d+) \((\d+) while paused\)", out)
    assert beats and int(beats.group(2)) >= 1.5 / 0.1 * 0.8 and int(beats.group(1)) >= int(beats.group(2)), out


def test_a_heartbeat_that_fails_in_a_pause_is_reported_at_the_next_do_step(proxy_fmu, emulator_binary,
                                                                           tmp_path):
    # the rig goes away while the importer pauses: the heartbeat thread finds out, and the
    # next doStep fails at once with its cause
    out, _ = pausing_importer(proxy_fmu, emulator_binary, tmp_path, "20,kill,pause0.5,20")
    assert "step 20 ok" in out and "step 20 error" in out, out
    assert "heartbeat: INF_state: no answer from the slave" in out, out
