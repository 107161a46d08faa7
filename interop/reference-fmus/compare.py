"""Every Co-Simulation FMU of Reference-FMUs through `flexarm-cosim simulate X.fmu` and fmpy's
simulate_fmu, at the same start, stop and step: the time column and every output both record
must agree. Prints one table row per FMU and version and exits 1 if any row disagrees.

usage: compare.py FMI2_DIR FMI3_DIR FLEXARM_COSIM_BINARY

A row is "agrees" when every output fmpy records is recorded by the engine and equal,
"partial" when the engine leaves some out and the rest is equal, and fails or differs otherwise
(exit 1). An array output fmpy records as one column of shape (n, m, ...) is compared element by
element with the engine's columns `name[i,j,...]` (1-based, row-major). fmpy records no String
or Binary; the engine's columns of those are not compared.

The experiment is the FMU's DefaultExperiment with the stop time capped at STOP_CAP (Roberts
declares 1e8 s with a 1e-6 s internal solver step) and fmpy's step rule (the declared step,
else fixedInternalStepSize, doubled while the run takes more than 1000 steps, else
fmpy.simulation.auto_interval), passed explicitly to both. Agreement: every value within
RTOL of the largest |value| of its column (plus ATOL) of fmpy's. RTOL is not 0 for one reason: fmpy passes
(n + 1) h - n h as the communication step size, the engine h itself (the project's own
fmpy loops do the same), so an FMU that integrates its clock over many small internal steps
(Roberts: 1e-6 s) drifts apart by rounding, 4e-8 of y1 over 10 s.
"""
import csv
import pathlib
import subprocess
import sys
import tempfile

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.simulation import auto_interval

STOP_CAP = 10.0
RTOL, ATOL = 1e-6, 1e-12


def experiment(md):
    e = md.defaultExperiment
    start = float(e.startTime) if e is not None and e.startTime is not None else 0.0
    stop = float(e.stopTime) if e is not None and e.stopTime is not None else 1.0
    stop = min(stop, start + STOP_CAP)
    h = None
    cs = md.coSimulation
    if cs is not None and getattr(cs, "fixedInternalStepSize", None) is not None:
        h = float(cs.fixedInternalStepSize)
    elif e is not None and e.stepSize is not None:
        h = float(e.stepSize)
    if h is None:
        h = auto_interval(stop - start)
    else:
        while (stop - start) / h > 1000:
            h *= 2
    return start, stop, h


# The start value each scalar input is given, by type, in both runs, so that an FMU passing its
# inputs through (Feedthrough) is compared on values other than its zero defaults, near the
# ends of each type's range where that tells widths apart.
INPUTS = {
    "Real": 0.25, "Float64": 0.25, "Float32": 0.1, "Int8": -100, "UInt8": 200, "Int16": -30000,
    "UInt16": 60000, "Integer": -7, "Int32": -2000000000, "UInt32": 4000000000,
    "Int64": -9000000000000000000, "UInt64": 18000000000000000000, "Boolean": True,
}


def inputs(md):
    """{name: value} for every scalar input of a type in INPUTS (an Enumeration: its last item)."""
    out = {}
    for v in md.modelVariables:
        if v.causality != "input" or v.dimensions:
            continue
        if v.type == "Enumeration" and v.declaredType is not None and v.declaredType.items:
            out[v.name] = int(v.declaredType.items[-1].value)
        elif v.type in INPUTS:
            out[v.name] = INPUTS[v.type]
    return out


def engine(binary, fmu, start, stop, h, out, starts):
    sets = []
    for name, value in starts.items():
        text = ("true" if value else "false") if isinstance(value, bool) else repr(value)
        sets += ["--set", f"{fmu.stem}.{name}={text}"]
    r = subprocess.run([binary, "simulate", str(fmu), "--stop", repr(float(stop)), "--step", repr(float(h)),
                        "--out", str(out)] + sets, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        return None, (r.stderr.strip().splitlines() or ["exit %d" % r.returncode])[-1]
    with open(out) as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    # component.variable -> variable
    names = [h.split(".", 1)[1] if "." in h else h for h in header]
    cols = {}
    for i, n in enumerate(names):
        try:
            cols[n] = [row[i] for row in data]
            [float(x) for x in cols[n]]
        except ValueError:  # a String or Binary column: fmpy records none
            del cols[n]
    return cols, None


def as_type(texts, dtype):
    """The engine's CSV column read as fmpy's dtype: integers exactly, a Float32 as a float32
    (its shortest text, read back), the rest as doubles."""
    if dtype.kind in "iu":
        return np.array([int(x) for x in texts], dtype=dtype)
    if dtype == np.float32:
        return np.array([float(x) for x in texts], dtype=np.float32)
    return np.array([float(x) for x in texts])


def element_columns(name, shape):
    """The engine's column names of an array's elements, row-major: a[1], ... a[1,1], ..."""
    return [name + "[" + ",".join(str(k + 1) for k in idx) + "]" for idx in np.ndindex(*shape)]


def compare(binary, fmu, version):
    md = read_model_description(str(fmu))
    if md.coSimulation is None:
        return None
    start, stop, h = experiment(md)
    starts = inputs(md)
    with tempfile.TemporaryDirectory() as d:
        got, err = engine(binary, fmu, start, stop, h, pathlib.Path(d) / "out.csv", starts)
    try:
        ref = simulate_fmu(str(fmu), start_time=start, stop_time=stop, output_interval=h,
                           fmi_type="CoSimulation", start_values=starts)
    except Exception as e:  # fmpy refuses it too
        return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", "-", f"fmpy: {e}"[:120], "-")
    if got is None:
        return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", "-", f"engine: {err}"[:160],
                "FAILS")
    worst, compared, missing = 0.0, [], []
    for name in ref.dtype.names:
        if name == "time":
            continue
        column = np.asarray(ref[name])
        if column.ndim > 1:  # an array: one engine column per element
            elements = element_columns(name, column.shape[1:])
            if not all(e in got for e in elements):
                missing.append(name)
                continue
            a = np.stack([as_type(got[e], column.dtype) for e in elements], axis=1)
            b = column.reshape(column.shape[0], -1)
        elif name not in got:
            missing.append(name)
            continue
        else:
            a, b = as_type(got[name], column.dtype), column
        if b.dtype.kind in "iub":  # integers and Booleans: equal or not
            if a.shape == b.shape and not (a == b).all():
                return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", str(len(a)),
                        f"{name}: not equal", "DIFFERS")
        a, b = a.astype(float), b.astype(float)
        if a.shape != b.shape:
            return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", f"{len(a)} / {len(b)}",
                    f"{name}: {len(a)} rows against fmpy's {len(b)}", "DIFFERS")
        compared.append(name)
        d = np.abs(a - b)
        worst = max(worst, float(d.max()) if len(d) else 0.0)
        scale = float(np.abs(b).max()) if len(b) else 0.0
        if (d > RTOL * scale + ATOL).any():
            return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", str(len(a)),
                    f"{name}: largest difference {float(d.max()):.3g}", "DIFFERS")
    t = got.get("time")
    t = None if t is None else np.array([float(x) for x in t])
    if t is None or t.shape != ref["time"].shape or not np.allclose(t, ref["time"], rtol=1e-12,
                                                                      atol=1e-12):
        return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", "-",
                "time columns differ", "DIFFERS")
    note = f"{len(compared)} outputs, largest difference {worst:.3g}"
    if starts:
        note += f"; {len(starts)} inputs set"
    if missing:
        note += "; not recorded by the engine: " + ", ".join(missing)
    return (fmu.stem, version, f"{start:g}..{stop:g} step {h:g}", str(len(t)), note,
            "agrees" if not missing else "partial: agrees on what both record")


def main():
    fmi2, fmi3, binary = map(pathlib.Path, sys.argv[1:4])
    rows = []
    for version, d in (("2.0", fmi2), ("3.0", fmi3)):
        for fmu in sorted(d.glob("*.fmu")):
            r = compare(str(binary), fmu, version)
            if r is None:
                print(f"{fmu.stem} {version}: no Co-Simulation interface, left out", file=sys.stderr)
                continue
            rows.append(r)
    print("| FMU | FMI | experiment | rows | outcome | verdict |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    full = [r for r in rows if r[5] == "agrees"]
    partial = [r for r in rows if r[5].startswith("partial")]
    bad = [r for r in rows if r not in full and r not in partial]
    print(f"\n{len(full)} of {len(rows)} agree on every output; {len(partial)} more agree on what "
          f"both record; {len(bad)} fail or differ")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
