"""The assembled systems (target/ssp/*.ssp) in fmpy 0.3.32: every one schema-validated by read_ssd
and run by simulate_ssp with its parameter bindings applied (simulate_ssp ignores the bindings
itself; they are passed as its parameter_set), and the Rust master's result for plant + IFNTSMC
against the FMU2Slave loop of test_closed_loop.py (same Gauss-Seidel ordering), bit for bit."""
import csv
import subprocess

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from fmpy import read_model_description

from conftest import FMU_DIR
from test_closed_loop import DURATION, fmu_loop


def _starts(fmu, prefix):
    return {f"{prefix}.{v.name}": v.start for v in read_model_description(str(FMU_DIR / fmu)).modelVariables
            if v.causality == "parameter" and v.start is not None}


DEFAULT_CONTROLLER = _starts("IFNTSMC.fmu", "controller")
DEFAULT_PLANTS = {fmu: _starts(fmu, "plant") for fmu in ("RigidFlexibleArm.fmu", "ExactArm.fmu")}

SYSTEMS = ["smc2", "ntsmc2", "fntsmc2", "ifntsmc2", "ifntsmc1", "smc2-limited", "ntsmc2-limited",
           "fntsmc2-limited", "ifntsmc2-limited", "rig-ifntsmc2", "rig-ifntsmc2-sensors",
           "smc2-truth", "ntsmc2-truth", "fntsmc2-truth", "ifntsmc2-truth", "ifntsmc1-truth",
           "rig-ifntsmc2-sensors-truth", "smc2-exact", "ntsmc2-exact", "fntsmc2-exact",
           "ifntsmc2-exact", "ifntsmc1-exact", "rig-ifntsmc2-sensors-exact"]
# rig variants: RigProxy.fmu in place of the plant, run against the rig emulator
RIG_SYSTEMS = {"rig-ifntsmc2-proxy": "rig-ifntsmc2", "rig-ifntsmc2-sensors-proxy": "rig-ifntsmc2-sensors"}


def _number(x):
    """A parameter or start value as a float; SSV and XML spell Booleans true / false."""
    if str(x).lower() in ("true", "false"):
        return float(str(x).lower() == "true")
    return float(x)


class _Parameter:
    def __init__(self, name, value):
        self.name, self.value = name, value


class _ParameterSet:
    """What simulate_ssp's parameter_set expects: parameters named component.variable."""
    def __init__(self, ssd):
        self.parameters = []
        for c in ssd.system.elements:
            for binding in c.parameterBindings:
                for ps in binding.parameterValues:
                    self.parameters += [_Parameter(f"{c.name}.{p.name}", p.value) for p in ps.parameters]


def test_every_system_source_is_shipped(ssp_dir):
    import pathlib
    sources = {p.name for p in (pathlib.Path(__file__).parents[2] / "systems").iterdir()
               if (p / "SystemStructure.ssd").exists()}
    assert sources == set(SYSTEMS) | set(RIG_SYSTEMS)
    assert {p.stem for p in ssp_dir.glob("*.ssp")} == sources


@pytest.mark.parametrize("name", SYSTEMS)
def test_system_validates_and_runs_in_fmpy_simulate_ssp_with_its_parameters(ssp_dir, name):
    path = str(ssp_dir / f"{name}.ssp")
    ssd = read_ssd(path)  # validates SystemStructure.ssd and the .ssv files against the SSP schemas
    assert {c.name for c in ssd.system.elements} == {"plant", "controller"}
    params = _ParameterSet(ssd)
    controller = {p.name: p.value for p in params.parameters if p.name.startswith("controller.")}
    bound = simulate_ssp(path, stop_time=1.0, step_size=0.002, parameter_set=params)
    defaults = simulate_ssp(path, stop_time=1.0, step_size=0.002)
    assert len(bound) == 500
    theta = bound["plant.theta2"]
    assert np.isfinite(theta).all()
    # every system's controller is the default IFNTSMC-2 except where its .ssv says otherwise:
    # the bindings must change the run exactly when they change a controller parameter
    changes = {k: v for k, v in controller.items() if k not in DEFAULT_CONTROLLER or
               _number(DEFAULT_CONTROLLER[k]) != _number(v)}
    # (the plant's alpha only changes its output y2, which no system connects or records)
    # the plant's defaults are its own FMU's (RigidFlexibleArm or ExactArm); a later binding wins
    plant_fmu = [c for c in ssd.system.elements if c.name == "plant"][0].source.rsplit("/", 1)[-1]
    default_plant = DEFAULT_PLANTS[plant_fmu]
    final = {p.name: p.value for p in params.parameters if p.name.startswith("plant.")}
    plant_changes = [k for k, v in final.items() if k != "plant.alpha" and
                     _number(v) != _number(default_plant.get(k, v))]
    same = np.array_equal(bound["plant.theta2"], defaults["plant.theta2"])
    assert same == (not changes and not plant_changes), (name, changes, plant_changes)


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
    assert (master == reference).all(), np.abs(master - reference).max()


@pytest.mark.parametrize("name", sorted(RIG_SYSTEMS))
def test_rig_variant_validates_and_runs_against_the_emulator_like_its_simulation(ssp_dir, name,
                                                                               emulator_binary):
    import subprocess
    path = str(ssp_dir / f"{name}.ssp")
    ssd = read_ssd(path)
    plant = [c for c in ssd.system.elements if c.name == "plant"][0]
    assert plant.source.endswith("RigProxy.fmu")
    sim_path = str(ssp_dir / f"{RIG_SYSTEMS[name]}.ssp")
    sim = simulate_ssp(sim_path, stop_time=1.0, step_size=0.002, parameter_set=_ParameterSet(read_ssd(sim_path)))
    emu = subprocess.Popen([emulator_binary, "--port", "0", "--max-runs", "1", "--max-seconds", "60"],
                           stdout=subprocess.PIPE, text=True)
    try:
        port = int(emu.stdout.readline().strip().rsplit(":", 1)[1])
        params = _ParameterSet(ssd)
        params.parameters.append(_Parameter("plant.rig_port", port))
        rig = simulate_ssp(path, stop_time=1.0, step_size=0.002, parameter_set=params)
    finally:
        report = emu.communicate(timeout=30)[0]
    assert "runs 1 steps 500 " in report, report
    # equal to rounding: fmpy's step sizes vary by an ulp, the proxy's are whole ticks
    for k in ["plant.theta1", "plant.theta2", "plant.w_tip"]:
        assert np.allclose(rig[k], sim[k], rtol=0, atol=1e-12), k
