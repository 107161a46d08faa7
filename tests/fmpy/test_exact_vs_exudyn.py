"""ExactArm.fmu (link 2 geometrically exact) against Exudyn, an independent geometrically exact
multibody code (PyPI exudyn; exudyn_arm.py builds the arm from cable elements), on a
large-deflection run of the paper: the joint torques of the SMC-2 run of the comparison
(tests/fixtures/smc2-torques.csv, peak |w_tip| 0.113 m = 0.23 L2), replayed open loop, undamped,
each held over its 2 ms step. The exact plant at its default resolution must agree with Exudyn's
converged solution within 0.1 % of peak w_tip; the assumed-modes plant (the paper's 2 modes) is
off by percent on the same run. docs/exact-model.md, "Against Exudyn", has the figures."""
import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from conftest import FMU_DIR

exudyn_arm = pytest.importorskip("exudyn_arm")
pytest.importorskip("exudyn")

TORQUES = pathlib.Path(__file__).resolve().parents[1] / "fixtures" / "smc2-torques.csv"
DT = 0.002
UNDAMPED = {"zeta1": 0.0, "zeta2": 0.0, "zeta3": 0.0, "zeta4": 0.0, "zeta5": 0.0, "zeta6": 0.0,
            "mu1": 0.0, "mu2": 0.0}


def replay_fmu(path, torques, integers=None, reals=None):
    """Steps the plant FMU through the torque series; w_tip, x_tip, y_tip, theta1, theta2 at
    the end of every step."""
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                  modelIdentifier=md.coSimulation.modelIdentifier, instanceName="plant")
    s.instantiate(loggingOn=False)
    s.setupExperiment(startTime=0.0)
    s.setReal([vr[k] for k in UNDAMPED], list(UNDAMPED.values()))
    for k, v in (integers or {}).items():
        s.setInteger([vr[k]], [v])
    for k, v in (reals or {}).items():
        s.setReal([vr[k]], [v])
    s.enterInitializationMode()
    s.exitInitializationMode()
    names = ["w_tip", "x_tip", "y_tip", "theta1", "theta2"]
    out = []
    for k, (u1, u2) in enumerate(torques):
        s.setReal([vr["u1"], vr["u2"]], [u1, u2])
        s.doStep(k * DT, DT)
        out.append(s.getReal([vr[n] for n in names]))
    s.terminate()
    s.freeInstance()
    out = np.array(out)
    return {n: out[:, i] for i, n in enumerate(names)}


@pytest.fixture(scope="module")
def torques():
    return np.loadtxt(TORQUES, delimiter=",", skiprows=2)


@pytest.fixture(scope="module")
def reference(torques):
    # converged in elements and step (16 / 62.5 us against 32 / 31.25 us: 2e-6 of the peak)
    return exudyn_arm.replay(torques, elements=16, h=62.5e-6)


def test_the_exact_plant_agrees_with_exudyn_within_a_thousandth_of_the_peak_deflection(torques, reference):
    assert torques.shape == (2500, 2)
    exact = replay_fmu(str(FMU_DIR / "ExactArm.fmu"), torques)
    plant = replay_fmu(str(FMU_DIR / "RigidFlexibleArm.fmu"), torques)
    peak = np.abs(reference["w_tip"]).max()
    assert 0.10 < peak < 0.12, peak
    error = np.abs(exact["w_tip"] - reference["w_tip"]).max() / peak
    paper = np.abs(plant["w_tip"] - reference["w_tip"]).max() / peak
    tip = np.hypot(exact["x_tip"] - reference["x_tip"], exact["y_tip"] - reference["y_tip"]).max()
    paper_tip = np.hypot(plant["x_tip"] - reference["x_tip"], plant["y_tip"] - reference["y_tip"]).max()
    angles = max(np.abs(exact[k] - reference[k]).max() for k in ("theta1", "theta2"))
    print(f"peak w {peak:.4f} m; w_tip error: exact plant {100 * error:.4f} %, 2-mode plant "
          f"{100 * paper:.2f} % of the peak; tip position {1e3 * tip:.4f} mm / {1e3 * paper_tip:.2f} mm; "
          f"angles {angles:.1e} rad")
    assert error < 1e-3
    assert tip < 1e-4
    assert angles < 1e-4
    # the geometry the exact plant adds is what the paper's model misses
    assert paper > 0.05 and paper_tip > 0.01
