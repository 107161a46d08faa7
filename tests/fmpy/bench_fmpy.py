"""Times the paper's 5 s case (plant + IFNTSMC at 2 ms, Gauss-Seidel) as an fmpy FMU2Slave loop,
the same loop test_closed_loop.py checks against the Rust master; prints one JSON line.
Used by scripts/bench.sh, not a test."""
import json
import sys
import time

from conftest import FMU_DIR
from test_closed_loop import fmu_loop

runs = int(sys.argv[1]) if len(sys.argv) > 1 else 3
times = []
for _ in range(runs):
    started = time.perf_counter()
    fmu_loop(str(FMU_DIR / "RigidFlexibleArm.fmu"), str(FMU_DIR / "IFNTSMC.fmu"), 4)
    times.append(time.perf_counter() - started)
times.sort()
print(json.dumps({"fmpy 5 s paper case (FMU2Slave loop)": times[len(times) // 2]}))
