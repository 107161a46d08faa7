"""ExactArm.fmu (the geometrically exact plant, docs/exact-model.md) in fmpy 0.3.32: schema and
model-structure validation, a CS simulation with a torque table whose energy ledger closes
through the FMU's own outputs, the plant's interface in the archive, an FMU state serialized in
one process and restored in another, and Model Exchange with CVode against the CS run."""
import json
import pathlib
import subprocess
import sys

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR

HERE = pathlib.Path(__file__).resolve().parent
EXACT = str(FMU_DIR / "ExactArm.fmu")
PLANT = str(FMU_DIR / "RigidFlexibleArm.fmu")


def test_validate_fmu_reports_nothing():
    assert validate_fmu(EXACT) == []
    md = read_model_description(EXACT, validate=True)
    assert md.coSimulation.modelIdentifier == md.modelExchange.modelIdentifier == "ExactArm"


def test_the_archive_has_the_plants_inputs_and_outputs():
    def ports(path):
        return {(v.name, v.valueReference, v.causality, v.type, v.unit)
                for v in read_model_description(path).modelVariables
                if v.causality in ("input", "output")}
    assert ports(PLANT) == ports(EXACT)


def test_simulate_fmu_with_a_torque_table_closes_the_energy_ledger_and_stays_near_the_plant():
    signals = np.array([(0.0, 0.1, 0.05), (0.2, 0.1, 0.05), (0.2, 0.0, 0.0), (3.0, 0.0, 0.0)],
                       dtype=[("time", np.float64), ("u1", np.float64), ("u2", np.float64)])
    outputs = ["theta1", "theta2", "w_tip", "x_tip", "energy", "work_input", "energy_dissipated",
               "validity_warning", "q1"]
    exact = simulate_fmu(EXACT, stop_time=3.0, output_interval=0.002, input=signals, output=outputs)
    plant = simulate_fmu(PLANT, stop_time=3.0, output_interval=0.002, input=signals, output=outputs,
                         start_values={"n_modes": 3})
    assert len(exact) == 1501
    balance = exact["energy"] - (exact["work_input"] - exact["energy_dissipated"])
    assert np.abs(balance).max() < 1e-9 * exact["work_input"].max()
    assert exact["energy_dissipated"][-1] > 0 and not exact["validity_warning"].any()
    # a small motion (peak w 2.3 mm, 5e-3 L2): the exact plant is the assumed-modes one to the
    # geometric terms, of order (w / L2)^2
    peak = np.abs(plant["w_tip"]).max()
    assert 1e-3 < peak < 5e-3, peak
    assert np.abs(exact["w_tip"] - plant["w_tip"]).max() < 1e-3 * peak
    assert np.abs(exact["q1"] - plant["q1"]).max() < 1e-3 * np.abs(plant["q1"]).max()


def test_state_serialized_in_one_process_continues_bit_for_bit_in_another(tmp_path):
    state, original, resumed = tmp_path / "state.bin", tmp_path / "a.json", tmp_path / "b.json"
    script = str(HERE / "arm_session.py")
    subprocess.run([sys.executable, script, "save", EXACT, str(state), str(original)], check=True, timeout=120)
    subprocess.run([sys.executable, script, "resume", EXACT, str(state), str(resumed)], check=True, timeout=120)
    a, b = json.loads(original.read_text()), json.loads(resumed.read_text())
    assert a.keys() == b.keys() and "w_tip" in a
    assert a == b, {k: (a[k], b[k]) for k in a if a[k] != b[k]}
    assert float.fromhex(a["theta1"]) != 0.3


EXACT_STATES = (["theta1", "theta2"] + [f"a{k}" for k in range(1, 7)]
                + ["dtheta1", "dtheta2"] + [f"da{k}" for k in range(1, 7)]
                + ["work_input", "energy_dissipated"])


def test_model_exchange_with_cvode_converges_to_the_co_simulation_run():
    """fmpy's CVode integrates the 18 states (the a_k in place of the plant's q_k) with the
    right-hand side of the Co-Simulation RK6; at a large deflection (peak w_tip 0.08 L2) the
    difference falls with CVode's tolerance, so it is CVode's error."""
    md = read_model_description(EXACT, validate=True)
    assert md.modelExchange is not None and md.numberOfContinuousStates == 18
    assert [d.variable.derivative.name for d in md.derivatives] == EXACT_STATES
    start = {"u1": 2.0, "u2": 0.5, "theta2_0": 0.3, "q1_0": 0.01}
    outputs = EXACT_STATES + ["w_tip", "q1"]

    def run(fmi_type, rtol=None):
        kwargs = {} if rtol is None else {"relative_tolerance": rtol, "solver": "CVode"}
        return simulate_fmu(EXACT, fmi_type=fmi_type, stop_time=1.0, output_interval=0.002,
                            start_values=start, output=outputs, **kwargs)

    cs = run("CoSimulation")
    assert np.abs(cs["w_tip"]).max() > 0.03
    errors = {}
    for rtol in (1e-8, 1e-10):
        me = run("ModelExchange", rtol)
        errors[rtol] = {n: float(np.abs(me[n] - cs[n]).max()) for n in ("theta1", "a1", "da1", "w_tip", "q1")}
    for n in errors[1e-8]:
        assert errors[1e-10][n] < 0.1 * errors[1e-8][n], (n, errors)
    assert errors[1e-10]["w_tip"] < 1e-6 and errors[1e-10]["theta1"] < 1e-7
    # the coefficients beyond n_modes (3) stay 0
    me = run("ModelExchange", 1e-8)
    for k in range(4, 7):
        assert not me[f"a{k}"].any() and not me[f"da{k}"].any()
