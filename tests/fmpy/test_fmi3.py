"""The FMI 3.0 Co-Simulation archives (target/fmu3/) in fmpy 0.3.32: each validates, carries the
FMI 2.0 archive's library under the FMI 3.0 platform tuple, and gives the FMI 2.0 results bit
for bit: alone through fmpy's simulate_fmu, coupled at 2 ms with FMU3Slave instances (FMI 3.0
pairs and mixed pairs), and RigProxy against the rig emulator as the plant."""
import shutil
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import ROOT
from test_rig_proxy import start_emulator

FMU3_DIR = ROOT / "target" / "fmu3"
NAMES = ["RigidFlexibleArm", "ExactArm", "IFNTSMC", "RigProxy"]
H = 0.002
PLANT_OUTPUTS = ["theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2"]


def fmu3(name):
    path = FMU3_DIR / f"{name}.fmu"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p fmu-pack` first"
    return str(path)


def fmu2(name):
    return str(ROOT / "target" / "fmu" / f"{name}.fmu")


@pytest.mark.parametrize("name", NAMES)
def test_validate_fmu_reports_nothing(name):
    assert validate_fmu(fmu3(name)) == []
    md = read_model_description(fmu3(name), validate=True)
    assert md.fmiVersion == "3.0"
    assert md.coSimulation is not None and md.modelExchange is None


@pytest.mark.parametrize("name", NAMES)
def test_the_archive_carries_the_fmi2_library_under_the_fmi3_platform_tuple(name):
    with zipfile.ZipFile(fmu3(name)) as z3, zipfile.ZipFile(fmu2(name)) as z2:
        names3 = set(z3.namelist())
        assert f"binaries/x86_64-linux/{name}.so" in names3
        assert not any(n.startswith("binaries/linux64/") for n in names3)
        assert (z3.read(f"binaries/x86_64-linux/{name}.so")
                == z2.read(f"binaries/linux64/{name}.so"))
        # everything else of the FMI 2.0 archive is there too (documentation, resources)
        others = {n for n in z2.namelist() if not n.startswith("binaries/")}
        assert others <= names3, others - names3


PLANT_START = {"theta1_0": 0.3, "q1_0": 0.002, "n_modes": 2}
PLANT_INPUT = np.array([(0.0, 0.2, -0.1), (0.5, -0.3, 0.15), (1.0, -0.3, 0.15)],
                       dtype=[("time", np.float64), ("u1", np.float64), ("u2", np.float64)])


@pytest.mark.parametrize("plant", ["RigidFlexibleArm", "ExactArm"])
def test_the_plant_alone_gives_the_fmi2_results_bit_for_bit(plant):
    runs = [simulate_fmu(path, stop_time=1.0, output_interval=H, step_size=H,
                         start_values=PLANT_START, input=PLANT_INPUT)
            for path in (fmu2(plant), fmu3(plant))]
    two, three = runs
    assert two.dtype.names == three.dtype.names
    for n in two.dtype.names:
        assert np.array_equal(two[n], three[n]), n
    assert len(two) == 501 and np.ptp(two["theta1"]) > 1e-3


def test_the_controller_alone_gives_the_fmi2_results_bit_for_bit():
    t = np.linspace(0.0, 1.0, 11)
    signals = np.zeros(len(t), dtype=[("time", np.float64)] + [(n, np.float64) for n in PLANT_OUTPUTS])
    signals["time"] = t
    signals["theta1"] = 0.2 * np.sin(3 * t)
    signals["theta2"] = -0.1 * t
    signals["q1"] = 1e-3 * np.cos(7 * t)
    runs = [simulate_fmu(path, stop_time=1.0, output_interval=H, step_size=H, input=signals,
                         start_values={"method": 3})
            for path in (fmu2("IFNTSMC"), fmu3("IFNTSMC"))]
    two, three = runs
    for n in two.dtype.names:
        assert np.array_equal(two[n], three[n]), n
    assert np.ptp(two["u1"]) > 0


class Slave:
    """One instance of an FMI 2.0 or 3.0 archive behind one small interface."""

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(path)
        self.three = self.md.fmiVersion.startswith("3")
        cls = FMU3Slave if self.three else FMU2Slave
        self.fmu = cls(guid=self.md.guid, unzipDirectory=self.dir,
                       modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        if not self.three:
            self.fmu.setupExperiment(startTime=0.0)

    def initialize(self):
        if self.three:
            self.fmu.enterInitializationMode(startTime=0.0)
        else:
            self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def get(self, names):
        vrs = [self.vr[n] for n in names]
        return self.fmu.getFloat64(vrs) if self.three else self.fmu.getReal(vrs)

    def set(self, names, values):
        vrs = [self.vr[n] for n in names]
        (self.fmu.setFloat64 if self.three else self.fmu.setReal)(vrs, values)

    def set_int(self, name, value):
        (self.fmu.setInt32 if self.three else self.fmu.setInteger)([self.vr[name]], [value])

    def step(self, t):
        if self.three:
            event, terminate, early, last = self.fmu.doStep(currentCommunicationPoint=t,
                                                            communicationStepSize=H)
            assert (event, terminate, early) == (False, False, False)
            assert last == t + H
        else:
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def coupled(plant_path, controller_path, duration=2.0):
    """The closed loop of test_closed_loop.py (Gauss-Seidel at 2 ms, controller first), recording
    the plant's outputs and the torques at every communication point."""
    plant, ctl = Slave(plant_path, "plant"), Slave(controller_path, "controller")
    ctl.set_int("method", 3)
    plant.initialize()
    ctl.initialize()
    rows = []
    steps = int(round(duration / H))
    for k in range(steps + 1):
        t = k * H
        y = plant.get(PLANT_OUTPUTS + ["w_tip", "strain1"])
        ctl.set(PLANT_OUTPUTS, y[:len(PLANT_OUTPUTS)])
        u = ctl.get(["u1", "u2"])
        rows.append([t, *y, *u])
        if k == steps:
            break
        plant.set(["u1", "u2"], u)
        ctl.step(t)
        plant.step(t)
    plant.close()
    ctl.close()
    return np.array(rows)


def test_coupled_at_2_ms_fmi3_and_mixed_pairs_give_the_fmi2_results_bit_for_bit():
    reference = coupled(fmu2("RigidFlexibleArm"), fmu2("IFNTSMC"))
    assert np.ptp(reference[:, 1]) > 0.1, "the arm must move for the comparison to mean something"
    for plant, ctl in [(fmu3("RigidFlexibleArm"), fmu3("IFNTSMC")),
                       (fmu3("RigidFlexibleArm"), fmu2("IFNTSMC")),
                       (fmu2("RigidFlexibleArm"), fmu3("IFNTSMC"))]:
        run = coupled(plant, ctl)
        assert run.shape == reference.shape
        assert np.array_equal(run, reference), (plant, ctl)


def test_against_the_emulator_the_fmi3_proxy_gives_the_fmi3_plants_results(emulator_binary):
    outputs = ["theta1", "theta2", "q1", "q2", "w_tip", "strain1", "validity_warning"]
    plant = simulate_fmu(fmu3("RigidFlexibleArm"), stop_time=1.0, output_interval=H,
                         step_size=H, start_values=PLANT_START, input=PLANT_INPUT,
                         output=outputs)
    emu, port = start_emulator(emulator_binary)
    try:
        proxy = simulate_fmu(fmu3("RigProxy"), stop_time=1.0, output_interval=H, step_size=H,
                             start_values={**PLANT_START, "rig_port": port}, input=PLANT_INPUT,
                             output=outputs)
    finally:
        report = emu.communicate(timeout=30)[0]
    assert "runs 1 steps 500 " in report, report
    # as for the FMI 2.0 proxy (test_rig_proxy.py): fmpy's step varies by an ulp, the rig's
    # step is whole ticks, hence agreement to rounding
    for name in outputs:
        assert np.allclose(plant[name], proxy[name], rtol=0, atol=1e-12), name
    assert np.array_equal(plant["theta1"][:20], proxy["theta1"][:20])


def test_a_refused_start_value_is_an_error_naming_the_fmi3_value_reference():
    md = read_model_description(fmu3("RigidFlexibleArm"))
    n_modes = next(v for v in md.modelVariables if v.name == "n_modes")
    assert n_modes.type == "Int32" and n_modes.valueReference >= 10000
    messages = []

    def log(_env, status, category, message):
        messages.append((status, category.decode(), message.decode()))

    # (fmpy's freeInstance also unloads the library: one FMU3Slave, one instance)
    unzipped = extract(fmu3("RigidFlexibleArm"))
    fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="RigidFlexibleArm",
                    instanceName="bad")
    fmu.instantiate(logMessage=log)
    with pytest.raises(Exception):
        fmu.setInt32([n_modes.valueReference], [99])
    assert any(f"value reference {n_modes.valueReference} (n_modes)" in m and c == "logStatusError"
               for _, c, m in messages), messages
    fmu.freeInstance()
    shutil.rmtree(unzipped, ignore_errors=True)
