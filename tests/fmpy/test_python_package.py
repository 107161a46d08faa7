"""The Python package cosim_engine (crates/cosim-engine-py, installed into .venv by
scripts/setup.sh): `simulate` of every shipped system equal bit for bit to the command line's
CSV (the rig systems against the rig emulator), a hand-stepped Execution equal to `simulate`,
the paper's loop equal to fmpy's FMU2Slave loop of the same FMUs (bit for bit, as the command
line is), every FMI 3.0 type of the test FMU Types through `get` / `set`, bad input raising
the engine's error of its kind with what was recorded kept, and two executions on two Python
threads at once."""
import csv
import pathlib
import subprocess
import threading

import numpy as np
import pytest

import cosim_engine as ce
from conftest import FMU_DIR
from test_closed_loop import DURATION, fmu_loop

ROOT = pathlib.Path(__file__).resolve().parents[2]
SSP = ROOT / "target" / "ssp"
TYPES = ROOT / "target" / "test-fmu3" / "Types.fmu"


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    return {h: np.array([float(r[i]) for r in data]) for i, h in enumerate(header)}


def shipped():
    return sorted(p.stem for p in SSP.glob("*.ssp"))


class Emulator:
    """The rig emulator for one run, on a port of its own choosing."""

    def __init__(self, binary):
        self.p = subprocess.Popen([binary, "--port", "0", "--max-runs", "1", "--max-seconds", "120"],
                                  stdout=subprocess.PIPE, text=True)
        self.port = int(self.p.stdout.readline().strip().rsplit(":", 1)[1])

    def close(self):
        return self.p.communicate(timeout=60)[0]


def test_every_shipped_system_equals_the_command_line_bit_for_bit(cosim_binary, emulator_binary,
                                                                  tmp_path):
    names = shipped()
    assert len(names) >= 25, names
    for name in names:
        path = SSP / f"{name}.ssp"
        proxy = name.endswith("-proxy")
        sets, params = [], {}
        if proxy:
            emu = Emulator(emulator_binary)
            sets, params = ["--set", f"plant.rig_port={emu.port}"], {"plant.rig_port": emu.port}
        out = tmp_path / f"{name}.csv"
        subprocess.run([cosim_binary, "simulate", str(path), "--out", str(out)] + sets, check=True,
                       timeout=600, capture_output=True)
        if proxy:
            emu.close()
            emu = Emulator(emulator_binary)
            params = {"plant.rig_port": emu.port}
        r = ce.simulate(path, parameters=params)
        if proxy:
            assert "runs 1 steps " in emu.close()
        cli = read_csv(out)
        assert r.names == list(cli), name
        for k, col in cli.items():
            got = r[k]
            assert got.dtype == np.float64 and got.shape == col.shape, (name, k)
            assert (got.view(np.uint64) == col.view(np.uint64)).all(), (name, k)
        assert r.steps == len(cli["time"]) - 1, name


def test_a_hand_stepped_execution_equals_simulate():
    path = SSP / "ifntsmc2.ssp"
    r = ce.simulate(path, stop=1.0)
    system = ce.System.open(path)
    x = ce.Execution(system, 0.002)
    handles = [system.var(n) for n in ("plant.theta2", "plant.w_tip", "controller.u2")]
    assert [h.type for h in handles] == ["Real"] * 3
    x.initialize()
    got = [[x.get(h) for h in handles]]
    for _ in range(500):
        x.step()
        got.append([x.get(h) for h in handles])
    x.terminate()
    want = np.stack([r[h.name] for h in handles], axis=1)
    assert (np.array(got) == want).all()
    assert x.steps == 500 and abs(x.time - 1.0) < 1e-12


def test_the_papers_loop_equals_fmpys_fmu2slave_loop(arm_fmu, controller_fmu):
    r = ce.simulate(SSP / "ifntsmc2.ssp", stop=DURATION)
    mine = np.stack([r[c] for c in ("time", "plant.theta1", "plant.theta2", "controller.u1",
                                    "controller.u2", "plant.w_tip")], axis=1)
    reference = fmu_loop(arm_fmu, controller_fmu, 4)
    assert mine.shape == reference.shape
    assert (mine == reference).all(), np.abs(mine - reference).max()


def test_every_fmi3_type_through_get_and_set():
    system = ce.System.open(TYPES)
    x = ce.Execution(system)
    for name, value in [("Float32_input", 0.1), ("Int8_input", 127), ("UInt64_input", 2**64 - 1),
                        ("Boolean_input", True), ("String_input", "é, \"quoted\""),
                        ("Binary_input", b"\x00\xff"), ("Enumeration_input", 3),
                        ("Float64_array_input[2]", -4.5)]:
        x.set(f"Types.{name}", value)
    x.initialize()
    x.step()
    get = lambda n: x.get(f"Types.{n}")  # noqa: E731
    assert get("Float32_output") == float(np.float32(0.1) + np.float32(1.0))
    assert get("Int8_output") == -128 and get("UInt64_output") == 0
    assert get("Boolean_output") is False
    assert get("String_output") == "p:é, \"quoted\"#1"
    assert get("Binary_output") == b"\x00\xff\x01"
    assert get("Enumeration_output") == 1
    assert get("Float64_array_output[2]") == -8.0
    assert get("resource_text") == "Hello from the resources folder"
    handle = system.var("Types.UInt32_output")
    assert handle.type == "UInt32" and x.get(handle) == 4_000_000_001
    for name, value, says in [("Int8_input", 128, "is a Int8 variable"),
                              ("UInt64_input", -1, "is a UInt64 variable"),
                              ("Boolean_input", 1, "is a Boolean variable"),
                              ("Float64_input", "abc", "is a Real variable")]:
        with pytest.raises(ce.VariableError, match=says):
            x.set(f"Types.{name}", value)
    r = ce.simulate(TYPES)
    assert "Types.String_output" not in r and "Types.UInt64_output" in r
    assert r["Types.Int32_matrix_output[2,3]"][-1] == 23 + 10


def test_bad_input_raises_the_engines_error_of_its_kind():
    with pytest.raises(ce.SystemError, match="system not found: .*nope.ssp") as e:
        ce.simulate(ROOT / "nope.ssp")
    assert e.value.kind == "system"
    with pytest.raises(ce.VariableError, match="plant has no variable nope"):
        ce.simulate(SSP / "ifntsmc2.ssp", outputs=["plant.nope"])
    with pytest.raises(ce.VariableError, match="is a Real variable"):
        ce.simulate(SSP / "ifntsmc2.ssp", parameters={"plant.m_tip": "heavy"})
    with pytest.raises(ce.LimitError, match="must be finite and > 0, got 0"):
        ce.simulate(SSP / "ifntsmc2.ssp", step=0.0)
    with pytest.raises(ce.LimitError):
        ce.simulate(SSP / "ifntsmc2.ssp", step=-0.002)
    with pytest.raises(ce.FmuError, match="n_modes") as e:
        ce.simulate(SSP / "ifntsmc2.ssp", parameters={"plant.n_modes": 99})
    assert e.value.kind == "fmu"
    with pytest.raises(ce.StateError, match="built its system"):
        b = ce.SystemBuilder("s")
        b.add_fmu("t", TYPES)
        b.build()
        b.build()


def test_a_run_that_fails_keeps_what_it_recorded():
    fmu = FMU_DIR / "RigidFlexibleArm.fmu"
    with pytest.raises(ce.FmuError) as e:
        ce.simulate(fmu, stop=5.0, step=0.002, parameters={"RigidFlexibleArm.d2": 1e5})
    r = e.value.result
    rows = len(r.time)
    assert 10 < rows < 2501, rows
    assert all(np.isfinite(r[n]).all() for n in r.names)
    assert r.steps == rows - 1


def test_two_executions_on_two_threads_at_once():
    path = SSP / "ifntsmc2.ssp"
    want = ce.simulate(path, stop=2.0)
    got, errors = [None, None], []

    def run(k):
        try:
            got[k] = ce.simulate(path, stop=2.0)
        except Exception as e:  # noqa: BLE001 (reported below)
            errors.append(e)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=300)
    assert not errors, errors
    for r in got:
        for n in want.names:
            assert (r[n] == want[n]).all(), n


def test_a_python_observer_sees_every_point_and_its_error_fails_the_run():
    path = SSP / "ifntsmc2.ssp"
    r = ce.simulate(path, stop=0.5)
    system = ce.System.open(path)
    x = ce.Execution(system, 0.002)
    seen = []
    k = x.add_observer(lambda t, v: seen.append((t,) + v), ["plant.theta2", system.var("plant.w_tip")])
    x.simulate_until(0.5)
    seen = np.array(seen)
    assert (seen[:, 0] == r.time).all()
    assert (seen[:, 1] == r["plant.theta2"]).all() and (seen[:, 2] == r["plant.w_tip"]).all()
    assert x.remove_observer(k) and not x.remove_observer(k)

    def broken(t, v):
        if t > 0.1:
            raise RuntimeError("the observer's own fault")

    y = ce.Execution(system, 0.002)
    y.add_observer(broken)
    with pytest.raises(ce.ObserverError, match="the Python observer raised RuntimeError: the observer's own fault"):
        y.simulate_until(0.5)
    with pytest.raises(TypeError, match="callable"):
        y.add_observer(42)


def test_a_sweep_equals_the_command_lines_table(cosim_binary, tmp_path):
    spec = {"system": str(SSP / "smc2.ssp"), "stop": 0.2, "samples": 2, "seed": 3,
            "grid": [{"name": "controller.ks1", "values": [60.0, 100.0]}],
            "random": [{"name": "controller.eps", "min": 0.005, "max": 0.02}]}
    table = ce.sweep(spec, jobs=2)
    text = ce._spec_text(spec)
    (tmp_path / "spec.toml").write_text(text)
    subprocess.run([cosim_binary, "sweep", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "out")],
                   check=True, timeout=600, capture_output=True)
    with open(tmp_path / "out" / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(table) == list(rows[0]) and len(rows) == 4
    assert table["case"].tolist() == [0, 1, 2, 3]
    for name, col in table.items():
        if name == "error":
            assert col == [r["error"] for r in rows]
        elif name != "case":
            assert (col.view(np.uint64) == np.array([float(r[name]) for r in rows]).view(np.uint64)).all(), name
    assert ce.sweep(tmp_path / "spec.toml")["rms_w"].tolist() == table["rms_w"].tolist()
    with pytest.raises(ValueError, match="unknown keys"):
        ce.sweep({"systen": "x"})
    with pytest.raises(ce.Error, match="samples must be at least 1"):
        ce.sweep(dict(spec, samples=0))


def test_the_scipy_tuning_example_finds_a_gain_better_than_both_ends():
    import json
    import sys
    r = subprocess.run([sys.executable, str(ROOT / "examples" / "python" / "tune_gain.py")], cwd=ROOT,
                       capture_output=True, text=True, timeout=600, check=True)
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert 10.0 < out["ks2"] < 120.0, out
    assert out["cost"] < min(out["cost at the ends"].values()), out
    assert out["evaluations"] <= 26, out


def test_the_stubs_declare_what_the_module_has():
    import ast
    import inspect
    stubs = ROOT / "crates" / "cosim-engine-py" / "python" / "cosim_engine" / "_cosim_engine.pyi"
    tree = ast.parse(stubs.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    from cosim_engine import _cosim_engine as m
    public = {n for n in dir(m) if not n.startswith("_")}
    assert public == declared, (public ^ declared)
    methods = {n.name: {f.name for f in n.body if isinstance(f, ast.FunctionDef)}
               for n in tree.body if isinstance(n, ast.ClassDef)}
    for cls, names in methods.items():
        have = {n for n, _ in inspect.getmembers(getattr(m, cls)) if not n.startswith("_")}
        assert {n for n in names if not n.startswith("_")} <= have, (cls, names - have)
        assert have - {"args", "with_traceback", "add_note", "kind", "result"} <= names, (cls, have - names)
