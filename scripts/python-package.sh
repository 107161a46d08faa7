#!/usr/bin/env bash
# Builds the Python package cosim_engine (crates/cosim-engine-py: pyo3, an abi3 wheel, with
# maturin from .venv) into target/wheels/ and installs it into .venv. Run by scripts/setup.sh;
# cargo makes the rebuild of an unchanged tree a matter of seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
rm -f target/wheels/cosim_engine-*.whl
timeout 1800 .venv/bin/maturin build --release --locked --quiet \
  -m crates/cosim-engine-py/Cargo.toml -i .venv/bin/python --out target/wheels
timeout 600 .venv/bin/pip install -q --disable-pip-version-check --force-reinstall --no-deps \
  target/wheels/cosim_engine-*.whl
.venv/bin/python -c "import cosim_engine" 
