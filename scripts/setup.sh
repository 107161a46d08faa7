#!/usr/bin/env bash
# Installs what building and testing need on a fresh Debian machine (run as root, as CI does):
# libclang for bindgen, valgrind for the leak check, Slurm and munge for the sweep recipe's test,
# podman and runc for its container image, a Python venv (.venv) with fmpy, and the project's
# own Python package cosim_engine built and installed into it (scripts/python-package.sh).
# Idempotent: installs only what is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
[ -e /usr/lib/llvm-14/lib/libclang.so ] || ls /usr/lib/llvm-*/lib/libclang.so >/dev/null 2>&1 || need+=(libclang-dev)
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
command -v cc >/dev/null 2>&1 || need+=(gcc)
# a single-node Slurm for tests/fmpy/test_slurm.py (the sweep recipe on a real scheduler)
[ -x /usr/sbin/slurmctld ] || command -v slurmctld >/dev/null 2>&1 || need+=(slurm-wlm)
[ -x /usr/sbin/munged ] || command -v munged >/dev/null 2>&1 || need+=(munge)
# podman and runc for tests/fmpy/test_container.py (the Kubernetes recipe's image)
command -v podman >/dev/null 2>&1 || need+=(podman)
[ -x /usr/sbin/runc ] || command -v runc >/dev/null 2>&1 || need+=(runc)
if [ ${#need[@]} -gt 0 ]; then
  echo "setup: installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  timeout 600 apt-get update -qq
  timeout 900 apt-get install -y -qq "${need[@]}" >/dev/null
fi

if [ ! -x .venv/bin/python ]; then
  python3 -m venv .venv || { timeout 600 apt-get install -y -qq python3-venv >/dev/null && python3 -m venv .venv; }
fi
if ! .venv/bin/python -c "import fmpy, pytest, numpy, scipy, libcosimpy, xmlschema, pyarrow, exudyn" >/dev/null 2>&1 \
   || [ ! -x .venv/bin/maturin ] \
   || [ "$(.venv/bin/python -c 'import fmpy; print(fmpy.__version__)')" != "0.3.32" ]; then
  echo "setup: installing the Python test requirements into .venv"
  timeout 900 .venv/bin/pip install -q --disable-pip-version-check -r tests/fmpy/requirements.txt
fi

# the engine as the Python package cosim_engine (pyo3 wheel), into .venv
bash scripts/python-package.sh
