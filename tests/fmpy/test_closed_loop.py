"""IFNTSMC.fmu in fmpy 0.3.32: validation, and the closed loop RigidFlexibleArm.fmu + IFNTSMC.fmu
coupled with two FMU2Slave instances at 2 ms, controller outputs propagated before the plant
steps, equal to the in-process Rust loop (`flexarm-cosim loop`) bit for bit."""
import csv
import shutil
import subprocess

import numpy as np
from conftest import FMU_DIR
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

H = 0.002
DURATION = 5.0
PLANT_OUTPUTS = ["theta1", "theta2", "dtheta1", "dtheta2", "q1", "q2", "dq1", "dq2"]


def test_validate_controller_fmu_reports_nothing(controller_fmu):
    assert validate_fmu(controller_fmu) == []


class Slave:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(path)
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def fmu_loop(plant_path, controller_path, method, reals=None):
    plant = Slave(plant_path, "plant")
    ctl = Slave(controller_path, "controller")
    for s in (plant, ctl):
        s.fmu.instantiate()
        s.fmu.setupExperiment(startTime=0.0)
    ctl.fmu.setInteger([ctl.vr["method"]], [method])
    for name, value in (reals or {}).items():
        ctl.fmu.setReal([ctl.vr[name]], [value])
    for s in (plant, ctl):
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()
    p_out = [plant.vr[n] for n in PLANT_OUTPUTS]
    c_in = [ctl.vr[n] for n in PLANT_OUTPUTS]
    rows = []
    steps = int(round(DURATION / H))
    for k in range(steps + 1):
        t = k * H
        # Gauss-Seidel: plant outputs -> controller inputs -> controller outputs -> plant inputs
        ctl.fmu.setReal(c_in, plant.fmu.getReal(p_out))
        u = ctl.fmu.getReal([ctl.vr["u1"], ctl.vr["u2"]])
        theta = plant.fmu.getReal([plant.vr["theta1"], plant.vr["theta2"], plant.vr["w_tip"]])
        rows.append([t, theta[0], theta[1], u[0], u[1], theta[2]])
        if k == steps:
            break
        plant.fmu.setReal([plant.vr["u1"], plant.vr["u2"]], u)
        ctl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
        plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
    plant.close()
    ctl.close()
    return np.array(rows)


def rust_loop(binary, method_name, tmp_path, extra=()):
    out = tmp_path / f"{method_name}.csv"
    subprocess.run([binary, "loop", "--method", method_name, "--duration", str(DURATION),
                    "--step", str(H), "--out", str(out), *extra], check=True, timeout=300)
    with open(out) as f:
        reader = csv.DictReader(f)
        return np.array([[float(r[c]) for c in ("time", "theta1", "theta2", "u1", "u2", "w_tip")]
                         for r in reader])


# The FMU pair and the in-process loop run the same code on the same numbers, so they agree
# bit for bit (the CSV carries shortest round-trip floats): at the defaults and away from them.
CASES = [
    (1, "SMC", {}, ()),
    (2, "NTSMC", {}, ()),
    (3, "FNTSMC", {}, ()),
    (4, "IFNTSMC", {}, ()),
    (1, "SMC", {"c1": 2.5, "c2": 2.5}, ("--c", "2.5")),
    (4, "IFNTSMC", {"kqd21": 0.5, "fz_Y": 0.3}, ("--kqd21", "0.5", "--fuzzy-y", "0.3")),
]


def test_exact_fmu_with_the_controller_in_fmpy_equals_the_in_process_exact_loop_bit_for_bit(
        controller_fmu, cosim_binary, tmp_path):
    """ExactArm.fmu at its defaults under the IFNTSMC FMU in fmpy, against the in-process loop on
    the exact model (`flexarm-cosim loop --plant exact`): the controller reads the plant's
    projections q_i, dq_i through the FMI and in process alike."""
    exact_fmu = str(FMU_DIR / "ExactArm.fmu")
    fmu = fmu_loop(exact_fmu, controller_fmu, 4)
    ref = rust_loop(cosim_binary, "IFNTSMC", tmp_path, ("--plant", "exact"))
    assert fmu.shape == ref.shape
    diff = np.abs(fmu - ref)
    worst = np.unravel_index(np.argmax(diff), diff.shape)
    assert (fmu == ref).all(), f"largest deviation {diff[worst]} at row {worst[0]} column {worst[1]}"
    assert abs(fmu[-1, 2] - 0.5) < 5e-3


@pytest.mark.parametrize("method,name,reals,extra", CASES)
def test_fmu_pair_in_fmpy_equals_the_in_process_loop_bit_for_bit(arm_fmu, controller_fmu, cosim_binary,
                                                                 tmp_path, method, name, reals, extra):
    fmu = fmu_loop(arm_fmu, controller_fmu, method, reals)
    ref = rust_loop(cosim_binary, name, tmp_path, extra)
    assert fmu.shape == ref.shape
    diff = np.abs(fmu - ref)
    worst = np.unravel_index(np.argmax(diff), diff.shape)
    assert (fmu == ref).all(), f"{name} {reals}: largest deviation {diff[worst]} at row {worst[0]} column {worst[1]}"
    # the step converged in this run
    assert abs(fmu[-1, 1] - 0.5) < 5e-3 and abs(fmu[-1, 2] - 0.5) < 5e-3
