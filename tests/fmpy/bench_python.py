"""The Python package cosim_engine against fmpy on the paper's 5 s case (plant + IFNTSMC at
2 ms): a Python loop over `Execution.step()` against fmpy's FMU2Slave loop over the same FMUs
(test_closed_loop.fmu_loop), per step; the same loop with a Python observer reading three
variables at every point; `simulate` against `flexarm-cosim simulate` in a process of its own.
Medians of RUNS runs, ratios in one run of this script. Used by scripts/bench.sh, not a test."""
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import cosim_engine as ce
from conftest import FMU_DIR
from test_closed_loop import fmu_loop

ROOT = pathlib.Path(__file__).resolve().parents[2]
SSP = ROOT / "target" / "ssp" / "ifntsmc2.ssp"
CLI = ROOT / "target" / "release" / "flexarm-cosim"
RUNS = int(sys.argv[1]) if len(sys.argv) > 1 else 5
STEPS = 2500


def median(f):
    times = []
    for _ in range(RUNS):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


system = ce.System.open(SSP)


def python_loop(observer=False):
    x = ce.Execution(system, 0.002)
    if observer:
        x.add_observer(lambda t, v: None, ["plant.theta1", "plant.theta2", "plant.w_tip"])
    x.initialize()
    for _ in range(STEPS):
        x.step()
    x.terminate()


def cli():
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([str(CLI), "simulate", str(SSP), "--out", f"{d}/o.csv"], check=True,
                       capture_output=True)


loop = median(python_loop)
observed = median(lambda: python_loop(True))
fmpy = median(lambda: fmu_loop(str(FMU_DIR / "RigidFlexibleArm.fmu"), str(FMU_DIR / "IFNTSMC.fmu"), 4))
sim = median(lambda: ce.simulate(SSP))
sim_system = median(lambda: ce.simulate(system))
cmd = median(cli)
us = lambda x: x / STEPS * 1e6  # noqa: E731
print(f"per step of the 5 s case (median of {RUNS}):")
print(f"  Python loop over Execution.step():      {us(loop):8.2f} us")
print(f"  the same with a Python observer:        {us(observed):8.2f} us  (+{us(observed - loop):.2f} us per point)")
print(f"  fmpy FMU2Slave loop, same FMUs:         {us(fmpy):8.2f} us  = {fmpy / loop:.1f} x the Python loop")
print(f"whole run: cosim_engine.simulate(path) {sim * 1e3:.1f} ms, of an opened System "
      f"{sim_system * 1e3:.1f} ms; flexarm-cosim simulate (a process, to CSV) {cmd * 1e3:.1f} ms: "
      f"ratio {sim / cmd:.2f}")
print(json.dumps({"python loop per step": loop / STEPS, "python observer per point": (observed - loop) / STEPS,
                  "fmpy loop per step": fmpy / STEPS, "simulate": sim, "simulate system": sim_system, "cli simulate": cmd}))
