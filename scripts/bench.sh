#!/usr/bin/env bash
# The benchmarks, one command (not part of the test command): criterion benches of the models
# (plant step per n_modes, controller evaluation per method), the plant FMU's doStep through its
# C ABI, the master (a 1 s run recording time only and every output, the paper's 5 s case end
# to end from .ssp to CSV), a bare hand-written loop over the two FMUs' C entry points (the
# floor for any master), and the same 5 s case as an fmpy FMU2Slave loop, printed side by side.
# Extra arguments go to criterion (e.g. a filter).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --locked --release -q -p fmu-pack -- --quiet >/dev/null
cargo build --locked --release -q -p flexarm-cosim
cargo bench --locked -q -p flexarm -p rigid-flexible-arm-fmu -p flexarm-cosim \
  --bench models --bench do_step --bench master -- \
  --warm-up-time 1 --measurement-time 3 "$@" >target/bench.log 2>&1 \
  || { tail -40 target/bench.log; exit 1; }
fmpy_json=$(cd tests/fmpy && ../../.venv/bin/python bench_fmpy.py 3 2>/dev/null | tail -1)
.venv/bin/python - "$fmpy_json" <<'PY'
import json, pathlib, sys
root = pathlib.Path("target/criterion")
est = {}
for f in root.glob("**/new/estimates.json"):
    bench = json.loads((f.parent / "benchmark.json").read_text())
    est[bench["full_id"]] = json.loads(f.read_text())["median"]["point_estimate"] * 1e-9
fmpy = json.loads(sys.argv[1])
def us(x): return f"{x * 1e6:10.2f} us"
print(f"{'benchmark (median)':68} {'time':>13}")
for name in sorted(est):
    print(f"{name:68} {us(est[name])}")
bare = est.get("bare loop/one 2 ms step of plant + IFNTSMC over the C ABI")
def per_step(label):
    a, b = est.get(f"master/run of 0.2 s, recording {label}"), est.get(f"master/run of 2.2 s, recording {label}")
    return None if a is None or b is None else (b - a) / 1000
m0, m1 = per_step("time only"), per_step("every output")
e2e = est.get("master/5 s paper case end to end, .ssp to CSV")
f = fmpy["fmpy 5 s paper case (FMU2Slave loop)"]
print()
if bare and m0 and m1:
    print(f"master step, recording time only:   {us(m0)}  = {m0 / bare:.2f} x the bare loop ({us(bare).strip()})")
    print(f"master step, recording every output:{us(m1)}  (+{(m1 - m0) * 1e6:.2f} us for the CSV)")
if e2e:
    print(f"5 s case end to end (.ssp to CSV):  {e2e * 1e3:10.2f} ms  real-time factor {5.0 / e2e:,.0f}")
print(f"5 s case as an fmpy loop:           {f * 1e3:10.2f} ms  real-time factor {5.0 / f:,.0f}")
if e2e:
    print(f"fmpy / master:                      {f / e2e:10.2f} x")
# Peak resident memory of the master for the 5 s case (a child process, so the figure is its own).
import resource, subprocess, tempfile
with tempfile.TemporaryDirectory() as d:
    subprocess.run(["target/release/flexarm-cosim", "simulate", "target/ssp/ifntsmc2.ssp",
                    "--out", f"{d}/run.csv"], check=True, capture_output=True)
    peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(f"master peak resident memory, 5 s case: {peak_kb / 1024:8.1f} MiB")
# Per extra FMU instance: the same system with 8 more (unconnected) plant components, each an
# instance of its own unpacked copy as the master loads every component; runs in increasing
# size, so the children's peak is the last run's.
import re, shutil, zipfile
with tempfile.TemporaryDirectory() as d:
    zipfile.ZipFile("target/ssp/ifntsmc2.ssp").extractall(d)
    ssd = pathlib.Path(d) / "SystemStructure.ssd"
    text = ssd.read_text()
    extra = "".join(
        f'<ssd:Component name="extra{i}" type="application/x-fmu-sharedlibrary" source="resources/RigidFlexibleArm.fmu"/>'
        for i in range(8))
    ssd.write_text(text.replace("</ssd:Elements>", extra + "</ssd:Elements>", 1))
    subprocess.run(["target/release/flexarm-cosim", "simulate", d, "--out", f"{d}/run8.csv"],
                   check=True, capture_output=True)
    peak8_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(f"master peak resident memory, 5 s case + 8 plant instances: {peak8_kb / 1024:8.1f} MiB"
      f" ({(peak8_kb - peak_kb) / 8 / 1024:.2f} MiB per extra instance)")
PY
