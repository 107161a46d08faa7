"""RigidFlexibleArm.fmu in fmpy 0.3.32: schema and model-structure validation, a CS simulation
with a torque input table, and an FMU state serialized in one process and restored in another."""
import json
import pathlib
import subprocess
import sys

import numpy as np
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

HERE = pathlib.Path(__file__).resolve().parent


def test_validate_fmu_reports_nothing(arm_fmu):
    assert validate_fmu(arm_fmu) == []


def test_simulate_fmu_10s_at_2ms_with_a_torque_table(arm_fmu):
    # a 0.2 s pulse on both joints (repeated time points make a step)
    signals = np.array(
        [(0.0, 0.1, 0.05), (0.2, 0.1, 0.05), (0.2, 0.0, 0.0), (10.0, 0.0, 0.0)],
        dtype=[("time", np.float64), ("u1", np.float64), ("u2", np.float64)],
    )
    result = simulate_fmu(arm_fmu, start_time=0.0, stop_time=10.0, output_interval=0.002,
                          input=signals,
                          output=["theta1", "theta2", "w_tip", "energy", "work_input",
                                  "energy_dissipated", "validity_warning"])
    t = result["time"]
    assert abs(t[-1] - 10.0) < 1e-9
    assert len(t) == 5001
    assert np.allclose(np.diff(t), 0.002)
    # the pulse moved the arm, the tip vibrated and decayed (structural damping 2 %)
    assert result["theta1"][-1] > 0.01
    w = np.abs(result["w_tip"])
    assert w.max() > 1e-4
    assert w[t > 9.0].max() < 0.5 * w.max()
    # energy balance through the FMU's own bookkeeping outputs: H = W - D (H0 = 0)
    balance = result["energy"] - (result["work_input"] - result["energy_dissipated"])
    assert np.abs(balance).max() < 1e-9 * result["work_input"].max()
    assert not result["validity_warning"].any()


def test_state_serialized_in_one_process_continues_bit_for_bit_in_another(arm_fmu, tmp_path):
    state = tmp_path / "state.bin"
    original = tmp_path / "original.json"
    resumed = tmp_path / "resumed.json"
    script = str(HERE / "arm_session.py")
    subprocess.run([sys.executable, script, "save", arm_fmu, str(state), str(original)],
                   check=True, timeout=120)
    subprocess.run([sys.executable, script, "resume", arm_fmu, str(state), str(resumed)],
                   check=True, timeout=120)
    a = json.loads(original.read_text())
    b = json.loads(resumed.read_text())
    assert a.keys() == b.keys() and "theta1" in a
    assert a == b, {k: (a[k], b[k]) for k in a if a[k] != b[k]}
    assert float.fromhex(a["theta1"]) != 0.3  # it moved
