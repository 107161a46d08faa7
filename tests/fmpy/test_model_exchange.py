"""The plant through FMI 2.0 Model Exchange in fmpy 0.3.32: fmpy's own solver (CVode, BDF with
error control) integrates the plant's 18 continuous states with the right-hand side the
Co-Simulation integrator (RK6, 1 ms sub-steps) uses, and the two runs agree to what CVode's
tolerance allows; the validity monitor, evaluated at the completed integrator steps fmpy reports,
sees the same crossing as Co-Simulation's per-sub-step watch.

Tolerances (measured on this model, docs/fmi.md "Model Exchange"): the Co-Simulation run is
within 2e-11 of one with 8x finer sub-steps in every state, far below CVode's error, so the
difference ME - CS is CVode's, and it falls in proportion to CVode's relative tolerance (abstol =
rtol x nominal, the nominals 1)."""
import json
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import FMU_DIR

STOP = 2.0
H = 0.002
STATES = (["theta1", "theta2"] + [f"q{k}" for k in range(1, 7)]
          + ["dtheta1", "dtheta2"] + [f"dq{k}" for k in range(1, 7)]
          + ["work_input", "energy_dissipated"])
# A run that moves every state: torques on both joints, link 2 displaced and mode 1 excited.
START = {"u1": 0.2, "u2": 0.05, "theta2_0": 0.3, "q1_0": 0.002}


def run(fmu, fmi_type, start=START, outputs=STATES, stop=STOP, rtol=None):
    kwargs = {} if rtol is None else {"relative_tolerance": rtol, "solver": "CVode"}
    return simulate_fmu(fmu, fmi_type=fmi_type, stop_time=stop, output_interval=H,
                        start_values=dict(start), output=outputs, **kwargs)


def max_abs_difference(a, b, names):
    assert len(a) == len(b) and np.array_equal(a["time"], b["time"])
    return {n: float(np.max(np.abs(a[n] - b[n]))) for n in names}


def test_the_plant_archive_declares_model_exchange_with_its_18_states(arm_fmu):
    assert validate_fmu(arm_fmu) == []
    md = read_model_description(arm_fmu, validate=True)
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier
    assert md.numberOfContinuousStates == 18 and md.numberOfEventIndicators == 0
    # the states in the order of the derivatives, each der(x) naming x
    assert [d.variable.derivative.name for d in md.derivatives] == STATES
    assert [d.variable.name for d in md.derivatives] == [f"der({s})" for s in STATES]
    # the existing variables kept their value references (the Co-Simulation interface)
    by_name = {v.name: v for v in md.modelVariables}
    assert (by_name["u1"].valueReference, by_name["theta1"].valueReference,
            by_name["energy_dissipated"].valueReference) == (0, 10, 27)


@pytest.mark.parametrize("name", ["IFNTSMC.fmu", "RigProxy.fmu"])
def test_the_controller_and_the_proxy_stay_co_simulation_only(name):
    md = read_model_description(str(FMU_DIR / name))
    assert md.modelExchange is None and md.coSimulation is not None


def test_cvode_converges_to_the_co_simulation_run(arm_fmu):
    cs = run(arm_fmu, "CoSimulation")
    fine = run(arm_fmu, "CoSimulation", start={**START, "max_internal_step": 1.25e-4})
    cs_error = max_abs_difference(cs, fine, STATES)
    assert max(cs_error.values()) < 1e-10, cs_error
    loose = max_abs_difference(run(arm_fmu, "ModelExchange", rtol=1e-10), cs, STATES)
    tight = max_abs_difference(run(arm_fmu, "ModelExchange", rtol=1e-12), cs, STATES)
    for name in STATES:
        if name in ("q3", "q4", "q5", "q6", "dq3", "dq4", "dq5", "dq6"):
            # modes beyond n_modes = 2: held at 0 by both interfaces
            assert loose[name] == tight[name] == 0.0, name
            continue
        # CVode's error is what is left: 100x tighter tolerance, at least 10x closer
        assert tight[name] < loose[name] / 10, (name, loose[name], tight[name])
    # at rtol 1e-12 (measured: theta 3.1e-12 rad, q 4.8e-11 m, dq2 4.9e-9 m/s, energies 9e-13 J)
    bounds = {"theta": 1e-10, "dtheta": 1e-9, "q": 1e-9, "dq": 1e-7}
    for name in STATES[:16]:
        kind = name.rstrip("0123456789")
        assert tight[name] < bounds[kind], (name, tight[name])
    assert tight["work_input"] < 1e-10 and tight["energy_dissipated"] < 1e-10, tight


def test_six_modes_with_stiffening_agree_too(arm_fmu):
    start = {**START, "n_modes": 6, "geometric_stiffening": True, "dtheta2_0": 1.0}
    me = run(arm_fmu, "ModelExchange", start=start, rtol=1e-12)
    cs = run(arm_fmu, "CoSimulation", start=start)
    d = max_abs_difference(me, cs, STATES)
    # measured: angles 4e-13 rad, q6 6e-13 m, dq6 1.2e-9 m/s
    assert max(d[n] for n in ["theta1", "theta2", "dtheta1", "dtheta2"]) < 1e-10, d
    assert max(d[f"q{k}"] for k in range(1, 7)) < 1e-10, d
    assert max(d[f"dq{k}"] for k in range(1, 7)) < 1e-7, d
    assert np.max(np.abs(cs["q6"])) > 1e-9  # the sixth mode is in the run


# fmpy 0.3.32 keeps the Python logger of an FMI 2.0 simulate_fmu(..., logger=f) in one global of
# its native logging proxy, which outlives the call: a later FMU in the same process that logs
# through fmpy's default logger then calls a freed ctypes thunk and crashes (seen here as a
# segfault in RigProxy's fmi2ExitInitializationMode in a later test). The run that captures
# messages therefore goes in a process of its own.
VALIDITY_RUN = """
import json, sys
import numpy as np
from fmpy import simulate_fmu
fmu, fmi_type, start = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
messages = []
def logger(component, environment, status, category, message):
    messages.append((status, category.decode(), message.decode()))
kwargs = {"relative_tolerance": 1e-10, "solver": "CVode"} if fmi_type == "ModelExchange" else {}
r = simulate_fmu(fmu, fmi_type=fmi_type, stop_time=1.0, output_interval=0.002, start_values=start,
                 output=["validity_warning", "deflection_exceeded", "deflection_ratio"], logger=logger,
                 **kwargs)
print(json.dumps({"time": r["time"].tolist(), "warning": r["validity_warning"].tolist(),
                  "exceeded": r["deflection_exceeded"].tolist(),
                  "ratio": r["deflection_ratio"].tolist(), "messages": messages}))
"""


def test_the_validity_monitor_sees_the_crossing_at_the_same_point(arm_fmu):
    # a small-deflection bound of 0.9 % of L2, which the excited first mode crosses at 0.162 s
    start = {**START, "deflection_limit": 0.009}
    seen = {}
    for fmi_type in ["ModelExchange", "CoSimulation"]:
        out = subprocess.run([sys.executable, "-c", VALIDITY_RUN, arm_fmu, fmi_type, json.dumps(start)],
                             capture_output=True, text=True, timeout=120)
        assert out.returncode == 0, out.stderr
        r = json.loads(out.stdout.strip().splitlines()[-1])
        warning = np.array(r["warning"], dtype=bool)
        first = int(np.argmax(warning))
        assert warning[first] and not warning[:first].any()
        assert r["exceeded"][-1]
        assert r["ratio"][first] >= 1.0 > r["ratio"][first - 1]
        warnings = [m for s, c, m in r["messages"] if c == "logValidity" and s == 1]
        assert len(warnings) == 1 and "small-deflection bound" in warnings[0], r["messages"]
        seen[fmi_type] = (r["time"][first], warnings[0].split(":")[0])
    # the same output point, and the message names it: ME at the completed step fmpy reports
    # (each output point), CS at the 1 ms sub-step, here the same instant
    assert seen["ModelExchange"] == seen["CoSimulation"], seen
    assert seen["ModelExchange"] == (pytest.approx(0.162), "t = 0.162000 s")
