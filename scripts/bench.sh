#!/usr/bin/env bash
# The benchmarks, one command (not part of the test command): criterion benches of the models
# (plant step per n_modes, exact arm step per resolution, controller evaluation per method), the plant FMU's doStep through its
# C ABI and its fmi2GetReal of every output (the cost per value), the master (runs of 0.2 s
# and 2.2 s recording time only, every output to CSV and every output to Parquet; opening the
# .ssp alone; the paper's 5 s case end to end from .ssp to CSV and to Parquet), a bare
# hand-written loop over the two FMUs' C entry points (the floor for any master), the same 5 s
# case as an fmpy FMU2Slave loop, the step loop's time for 5 s and 50 s, sweeps of 100 and 1000
# cases on one and two processes, and the master's peak memory, printed side by side. Extra
# arguments go to criterion (e.g. a filter).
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
# the Python package against fmpy: a Python loop over step(), an observer, simulate (about 5 s)
(cd tests/fmpy && ../../.venv/bin/python bench_python.py 5 2>/dev/null | grep -v "^\[" | head -5)
# the exact plant's accuracy-cost curve and its speed against Exudyn (about 40 s)
(cd tests/fmpy && ../../.venv/bin/python -W ignore bench_exact.py)
.venv/bin/python - "$fmpy_json" <<'PY'
import json, pathlib, re, sys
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
b0 = est.get("bare loop/run of 0.2 s of plant + IFNTSMC over the C ABI")
b1 = est.get("bare loop/run of 2.2 s of plant + IFNTSMC over the C ABI")
bare = None if b0 is None or b1 is None else (b1 - b0) / 1000
def per_step(label):
    a, b = est.get(f"master/run of 0.2 s, recording {label}"), est.get(f"master/run of 2.2 s, recording {label}")
    return None if a is None or b is None else (b - a) / 1000
m0, m1, m2 = per_step("time only"), per_step("every output"), per_step("every output to Parquet")
e2e = est.get("master/5 s paper case end to end, .ssp to CSV")
e2e_pq = est.get("master/5 s paper case end to end, .ssp to Parquet")
load = est.get("master/open and load the .ssp (unpack, parse, dlopen)")
f = fmpy["fmpy 5 s paper case (FMU2Slave loop)"]
print()
get_all = [(k, v) for k, v in est.items() if k.startswith("fmu/plant fmi2GetReal of all ")]
for name, t in get_all:
    n = int(re.search(r"of all (\d+) Real", name).group(1))
    print(f"plant fmi2GetReal, per value:       {t / n * 1e9:10.1f} ns  ({n} outputs in one call, {us(t).strip()})")
for name, t in [(k, v) for k, v in est.items() if k.startswith("fmu/plant fmi3GetFloat64 of all ")]:
    n = int(re.search(r"of all (\d+) Real", name).group(1))
    print(f"plant fmi3GetFloat64, per value:    {t / n * 1e9:10.1f} ns  ({n} outputs in one call, {us(t).strip()})")
for n in (2, 6):
    rhs, step = est.get(f"fmu/plant Model Exchange right-hand side n_modes={n}"), est.get(f"fmu/plant doStep 2 ms n_modes={n}")
    if rhs and step:
        print(f"plant ME right-hand side, n_modes={n}: {us(rhs)}  (set 18 states, get 18 derivatives; one CS doStep of 2 ms: {us(step).strip()})")
if bare and m0 and m1 and m2:
    print(f"master step, recording time only:   {us(m0)}  = {m0 / bare:.2f} x the bare loop ({us(bare).strip()});"
          f" stepping the 5 s case at a real-time factor of {0.002 / m0:,.0f}")
    print(f"master step, every output to CSV:   {us(m1)}  (+{(m1 - m0) * 1e6:.2f} us per step for the recording)")
    print(f"master step, every output to Parquet:{us(m2)}  (+{(m2 - m0) * 1e6:.2f} us per step for the recording)")
if load:
    print(f"open and load the .ssp:             {load * 1e3:10.2f} ms")
if e2e:
    print(f"5 s case end to end (.ssp to CSV):  {e2e * 1e3:10.2f} ms  real-time factor {5.0 / e2e:,.0f}")
if e2e_pq:
    print(f"5 s case end to end (.ssp to Parquet):{e2e_pq * 1e3:8.2f} ms  real-time factor {5.0 / e2e_pq:,.0f}")
print(f"5 s case as an fmpy loop:           {f * 1e3:10.2f} ms  real-time factor {5.0 / f:,.0f}")
if e2e:
    print(f"fmpy / master (CSV):                {f / e2e:10.2f} x")
if e2e_pq:
    print(f"fmpy / master (Parquet):            {f / e2e_pq:10.2f} x")
# Run time against duration: the master's own step-loop wall time for 5 s and 50 s.
import re, subprocess, tempfile, time
def loop_wall(stop, out):
    r = subprocess.run(["target/release/flexarm-cosim", "simulate", "target/ssp/ifntsmc2.ssp",
                        "--stop", str(stop), "--out", out], check=True, capture_output=True, text=True)
    m = re.search(r"rows, ([0-9.]+) s wall", r.stdout + r.stderr)
    return float(m.group(1)) if m else float("nan")
with tempfile.TemporaryDirectory() as d:
    w5 = min(loop_wall(5, f"{d}/a.parquet") for _ in range(3))
    w50 = min(loop_wall(50, f"{d}/b.parquet") for _ in range(3))
print(f"step loop, every output to Parquet: 5 s {w5 * 1e3:.1f} ms, 50 s {w50 * 1e3:.1f} ms ({w50 / w5:.1f} x for 10 x the duration)")
# Sweeps of the 5 s case: 1000 cases on one and on two processes, and 100 cases (growth with
# the number of cases).
def sweep(cases, jobs):
    with tempfile.TemporaryDirectory() as d:
        spec = pathlib.Path(d) / "spec.toml"
        spec.write_text(f'system = "{pathlib.Path("target/ssp/ifntsmc2.ssp").resolve()}"\n'
                        f'samples = {cases}\nseed = 7\n[[random]]\nname = "controller.fz_Y"\nmin = 1.0\nmax = 5.0\n')
        started = time.perf_counter()
        subprocess.run(["target/release/flexarm-cosim", "sweep", str(spec), "--out", f"{d}/out",
                        "--jobs", str(jobs)], check=True, capture_output=True)
        return time.perf_counter() - started
s100, s1, s2 = sweep(100, 1), sweep(1000, 1), sweep(1000, 2)
print(f"sweep, 5 s case: 100 cases on 1 core {s100:.2f} s; 1000 cases on 1 core {s1:.2f} s"
      f" ({s1 / 1000 * 1e3:.1f} ms per case), on 2 cores {s2:.2f} s ({s1 / s2:.2f} x)")
# Peak resident memory of the master for the 5 s case (a child process, so the figure is its own).
import resource
with tempfile.TemporaryDirectory() as d:
    subprocess.run(["target/release/flexarm-cosim", "simulate", "target/ssp/ifntsmc2.ssp",
                    "--out", f"{d}/run.csv"], check=True, capture_output=True)
    peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(f"master peak resident memory, 5 s case: {peak_kb / 1024:8.1f} MiB")
# Per extra FMU instance: the same system with 8 more (unconnected) plant components, each an
# instance of its own unpacked copy as the master loads every component; runs in increasing
# size, so the children's peak is the last run's.
import zipfile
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
