"""The shipped systems under libcosim (PyPI libcosimpy), an importer nobody here wrote: it loads
the .ssp with its parameter bindings, and the controller runs the method the system configures
(the selector is an Integer, since libcosim ignores Enumeration variables; fmu-pack merges a
component's several parameter files into one, since libcosim applies only the first). libcosim
steps every
FMU before it transfers values, i.e. Jacobi ordering, so its result is compared with the Rust
master's `--ordering jacobi` run of the same system."""
import csv
import subprocess

import numpy as np
import pytest

libcosimpy = pytest.importorskip("libcosimpy")
from libcosimpy.CosimEnums import CosimVariableType  # noqa: E402
from libcosimpy.CosimExecution import CosimExecution  # noqa: E402
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: E402
from libcosimpy.CosimObserver import CosimObserver  # noqa: E402

log_output_level(CosimLogLevel.WARNING)  # libcosim's default prints every FMI call

STOP = 1.0
STEP = 0.002
NS = 1_000_000_000  # libcosim counts time in integer nanoseconds
METHOD = {"smc2": 1, "ifntsmc2": 4, "ifntsmc2-exact": 4}


def variable(execution, slave, name):
    for v in execution.slave_variables(slave):
        if v.name.decode() == name:
            return v.reference
    raise AssertionError(f"{name} not found in slave {slave}")


@pytest.mark.parametrize("name", ["smc2", "ifntsmc2", "ifntsmc2-exact"])
def test_libcosim_runs_the_system_with_its_method_and_matches_the_jacobi_master(
        ssp_dir, cosim_binary, tmp_path, name):
    execution = CosimExecution.from_ssp_file(str(ssp_dir / f"{name}.ssp"), step_size=round(STEP * NS))
    plant = execution.slave_index_from_instance_name("plant")
    controller = execution.slave_index_from_instance_name("controller")
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    method = variable(execution, controller, "method")
    theta2 = variable(execution, plant, "theta2")
    assert execution.simulate_until(round(STOP * NS))
    assert observer.last_integer_values(controller, [method]) == [METHOD[name]]
    libcosim_theta2 = observer.last_real_values(plant, [theta2])[0]

    out = tmp_path / f"{name}.csv"
    subprocess.run([cosim_binary, "simulate", str(ssp_dir / f"{name}.ssp"), "--stop", str(STOP),
                    "--ordering", "jacobi", "--variables", "plant.theta2,controller.method",
                    "--out", str(out)], check=True, timeout=300, capture_output=True)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert int(float(rows[-1]["controller.method"])) == METHOD[name]
    master_theta2 = float(rows[-1]["plant.theta2"])
    assert np.isfinite(libcosim_theta2) and libcosim_theta2 > 0.1
    print(f"{name}: libcosim theta2(1 s) = {libcosim_theta2!r}, master (Jacobi) = {master_theta2!r}")
    assert abs(libcosim_theta2 - master_theta2) <= 1e-9 * (1 + abs(master_theta2)), \
        (libcosim_theta2, master_theta2)
