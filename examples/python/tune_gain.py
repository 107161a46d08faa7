"""A scipy optimiser tuning one controller gain through cosim_engine.simulate: the IFNTSMC's
joint-2 switching gain ks2 chosen in [10, 120] to minimise the RMS tip deflection of link 2
plus a penalty on the joint-2 tracking error, over 2 s of the paper's step (system ifntsmc2).
Each evaluation opens the system with its ks2 and runs it (the GIL released); a gain whose
closed loop the controller itself refuses at initialisation (beyond about 150 at this step)
scores 1e3. Run from the
repository root after scripts/setup.sh and fmu-pack:

    .venv/bin/python examples/python/tune_gain.py

tests/fmpy/test_python_package.py runs it and checks that the optimum beats both ends of the
interval. docs/python.md shows it.
"""
import json
import sys

import numpy as np
from scipy.optimize import minimize_scalar

import cosim_engine as ce

TARGET = 0.5  # rad, the paper's step on joint 2


def cost(ks2):
    system = ce.System.open("target/ssp/ifntsmc2.ssp", parameters={"controller.ks2": float(ks2)})
    try:
        r = ce.simulate(system, stop=2.0, outputs=["plant.theta2", "plant.w_tip"])
    except ce.FmuError:
        return 1e3
    rms_w = float(np.sqrt(np.mean(r["plant.w_tip"] ** 2)))
    late = r.time >= 1.0
    tracking = float(np.sqrt(np.mean((r["plant.theta2"][late] - TARGET) ** 2)))
    return rms_w + 10.0 * tracking


best = minimize_scalar(cost, bounds=(10.0, 120.0), method="bounded",
                       options={"xatol": 1.0, "maxiter": 25})
ends = {"10": cost(10.0), "120": cost(120.0)}
print(json.dumps({"ks2": best.x, "cost": best.fun, "evaluations": best.nfev, "cost at the ends": ends}))
sys.exit(0 if best.success else 1)
