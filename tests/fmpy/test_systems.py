"""The assembled systems (target/ssp/*.ssp) in fmpy 0.3.32 (schema-validated by read_ssd, run by
simulate_ssp), and the Rust master's result for plant + IFNTSMC against the FMU2Slave loop of
test_closed_loop.py (same Gauss-Seidel ordering) to 1e-9."""
import csv
import subprocess

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from test_closed_loop import DURATION, fmu_loop

SYSTEMS = ["smc2", "ntsmc2", "fntsmc2", "ifntsmc2", "ifntsmc1", "rig-ifntsmc2"]


@pytest.mark.parametrize("name", SYSTEMS)
def test_system_validates_and_runs_in_fmpy_simulate_ssp(ssp_dir, name):
    path = str(ssp_dir / f"{name}.ssp")
    ssd = read_ssd(path)  # validates SystemStructure.ssd and the .ssv files against the SSP schemas
    assert {c.name for c in ssd.system.elements} == {"plant", "controller"}
    result = simulate_ssp(path, stop_time=1.0, step_size=0.002)
    assert len(result) == 500
    theta = result["plant.theta2"]
    assert np.isfinite(theta).all() and theta[-1] > 0.1  # the arm moves towards the target


def test_master_equals_the_fmu2slave_loop(arm_fmu, controller_fmu, cosim_binary, ssp_dir, tmp_path):
    out = tmp_path / "ifntsmc2.csv"
    subprocess.run([cosim_binary, "simulate", str(ssp_dir / "ifntsmc2.ssp"), "--stop", str(DURATION),
                    "--out", str(out)], check=True, timeout=300)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    master = np.array([[float(r[c]) for c in ("time", "plant.theta1", "plant.theta2", "controller.u1",
                                              "controller.u2", "plant.w_tip")] for r in rows])
    reference = fmu_loop(arm_fmu, controller_fmu, 4)
    assert master.shape == reference.shape
    diff = np.abs(master - reference)
    assert (diff <= 1e-9 * (1.0 + np.abs(reference))).all(), diff.max()
