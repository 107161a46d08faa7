"""The flexarm co-simulation engine from Python.

Run a system file (an .ssp, an .ssd, a folder holding SystemStructure.ssd, or a lone .fmu) as
the command line `flexarm-cosim simulate` runs it, and get the recorded variables back as
numpy arrays::

    import cosim_engine
    r = cosim_engine.simulate("target/ssp/ifntsmc2.ssp", stop=5.0)
    r.time, r["plant.theta2"]

Or drive an execution by hand (`System`, `Execution`, typed `Var` handles). The engine runs
with the GIL released. Errors are `cosim_engine.Error` (one subclass per kind of the engine's
errors) with the engine's message and `kind`. The package is the Rust engine of the
repository's crates/cosim-engine behind pyo3 (crates/cosim-engine-py); docs/python.md has the
reference.
"""
from ._cosim_engine import (
    Error,
    Execution,
    FmuError,
    LimitError,
    LoadError,
    ObserverError,
    Result,
    StateError,
    System,
    SystemBuilder,
    SystemError,
    Var,
    VariableError,
    simulate,
)
from ._cosim_engine import sweep as _sweep
import json as _json
import os as _os

__all__ = [
    "Error", "Execution", "FmuError", "LimitError", "LoadError", "ObserverError", "Result",
    "StateError", "System", "SystemBuilder", "SystemError", "Var", "VariableError", "simulate",
    "sweep",
]

_SPEC_KEYS = {"system", "stop", "samples", "seed", "grid", "random"}


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(float(v)) if isinstance(v, float) else str(v)
    if isinstance(v, _os.PathLike):
        v = _os.fspath(v)
    if isinstance(v, str):
        return _json.dumps(v)  # a JSON string is a TOML basic string
    raise TypeError(f"{v!r}: a sweep spec holds numbers, strings and lists of them")


def _spec_text(spec):
    """A spec given as a dict, as the TOML text `flexarm-cosim sweep` reads."""
    unknown = set(spec) - _SPEC_KEYS
    if unknown:
        raise ValueError(f"sweep spec: unknown keys {sorted(unknown)} (known: {sorted(_SPEC_KEYS)})")
    lines = [f"{k} = {_toml_value(spec[k])}" for k in ("system", "stop", "samples", "seed") if k in spec]
    for g in spec.get("grid", []):
        lines += ["[[grid]]", f"name = {_toml_value(g['name'])}",
                  "values = [" + ", ".join(_toml_value(float(x)) for x in g["values"]) + "]"]
    for r in spec.get("random", []):
        lines += ["[[random]]", f"name = {_toml_value(r['name'])}",
                  f"min = {_toml_value(float(r['min']))}", f"max = {_toml_value(float(r['max']))}"]
    return "\n".join(lines) + "\n"


def sweep(spec, jobs=1):
    """Every case of a sweep, as `flexarm-cosim sweep SPEC --jobs N` runs it, on `jobs`
    threads with the GIL released: `spec` is a TOML spec's path, its text, or a dict of the
    same keys (system, stop, samples, seed, grid: [{name, values}], random: [{name, min,
    max}]). Returns the table as {column: values}: `case` int64, the swept parameters and the
    figures float64 (NaN where a failed case has none), `error` a list of str (empty for a
    case that ran). docs/python.md; the spec's format: cosim/src/sweep.rs."""
    if isinstance(spec, dict):
        spec = _spec_text(spec)
    return _sweep(spec, jobs)
