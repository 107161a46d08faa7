"""The project's test FMUs (Tiny, Counter: FMI 2.0 and 3.0; Types: FMI 3.0 only) through
`flexarm-cosim simulate X.fmu` against fmpy's simulate_fmu, by the Reference-FMUs harness's own
comparison (interop/reference-fmus/compare.py): the same start, stop and step, every scalar input
set to the same value of its type in both, the same time column and every output both record
equal (Types: every FMI 3.0 numeric type, the Enumeration, the arrays element by element);
Counter ends the simulation at t = 9 in both."""
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_the_test_fmus_run_in_the_engine_as_in_fmpy(cosim_binary):
    fmi2, fmi3 = ROOT / "target" / "test-fmu", ROOT / "target" / "test-fmu3"
    assert (fmi2 / "Counter.fmu").exists(), "run `cargo run --release -p fmu-pack` first"
    r = subprocess.run([sys.executable, str(ROOT / "interop" / "reference-fmus" / "compare.py"),
                        str(fmi2), str(fmi3), cosim_binary], capture_output=True, text=True,
                       timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    rows = [l for l in r.stdout.splitlines() if l.startswith(("| Counter", "| Tiny", "| Types"))]
    assert len(rows) == 5, r.stdout
    for row in rows:
        assert row.endswith("| agrees |"), row
    counter = [l for l in rows if l.startswith("| Counter")]
    assert all("| 46 |" in l for l in counter), counter  # 45 steps of 0.2 s and the start: t = 9
    types = [l for l in rows if l.startswith("| Types | 3.0")]
    assert len(types) == 1 and "14 outputs" in types[0] and "12 inputs set" in types[0], rows
    assert "5 of 5 agree on every output" in r.stdout
