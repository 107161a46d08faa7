"""The rig link's soak (scripts/soak.py), the short version the test command runs: 15 s of NRT
and 15 s of SRT, RigProxy driven by the project's engine through a faulty relay against
rig-emulator restarted every 5 s. The one-hour figures are in docs/soak.md."""
import json
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SOAK = ROOT / "scripts" / "soak.py"


def soak(tmp_path, *args):
    out = tmp_path / "soak.json"
    r = subprocess.run([sys.executable, str(SOAK), "--json", str(out), *args],
                       capture_output=True, text=True, timeout=180)
    assert out.exists(), r.stdout + r.stderr
    return r, json.loads(out.read_text())


@pytest.mark.parametrize("mode", ["nrt", "srt"])
def test_a_short_soak_with_faults_and_restarts_has_no_wrong_step_unreported(tmp_path, proxy_fmu, mode):
    r, f = soak(tmp_path, "--mode", mode, "--seconds", "15", "--restart-every", "5",
                "--sample-every", "1", "--loss", "0.01", "--duplicate", "0.01", "--reorder", "0.01",
                "--delay-probability", "0.002", "--delay-ms", "20")
    assert r.returncode == 0, r.stdout + r.stderr
    assert f["wrong_steps_not_reported"] == 0, f
    # the faults were injected and the restarts recovered from, at once
    relay = f["relay"]
    assert min(relay["lost"], relay["duplicated"], relay["reordered"], relay["delayed"]) > 0, relay
    assert f["slave_restarts"] == 2 and f["recoveries"] == 2, f
    assert f["connections"] == f["recoveries"] + 1, f
    # every step the master completed was computed by the slave, on its own torques (the slave
    # may have computed the step whose answer a restart swallowed)
    assert f["traced_steps"] >= f["steps"] if mode == "nrt" else f["traced_steps"] > 0, f
    assert f["steps"] > 1000, f
    assert "| **wrong steps not reported as an error** | **0** |" in r.stdout


def test_the_soak_names_a_bad_argument(tmp_path):
    r = subprocess.run([sys.executable, str(SOAK), "--loss", "0.9"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 2 and "--loss 0.9: a probability in [0, 0.5]" in r.stderr, r.stderr
