#!/usr/bin/env bash
# Runs every test of the project on a fresh machine: set-up, format and lint checks, the FMU
# packer, the Rust tests (physics, FMI behaviour through the C ABI, fmi-crate import, valgrind
# leak check, controller laws and closed loops) and the fmpy tests (validation, CS runs,
# cross-process FMU state, the plant + controller pair against the in-process loop).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
# pyo3 (crates/cosim-engine-py) builds against the venv's Python, as the wheel does
export PYO3_PYTHON="$PWD/.venv/bin/python"
cargo fmt --all -- --check
cargo clippy --locked --workspace --all-targets -- -D warnings
cargo run --locked --release -p fmu-pack
cargo build --locked --release -p flexarm-cosim -p rig-emulator -p rig-slave
cargo test --locked --workspace
# the engine's examples, each a program of its own that checks what it prints
for example in step_by_hand paper_in_code multirate sensor_filter; do
    cargo run --locked --release -q -p cosim-engine --example "$example"
done
.venv/bin/python -m pytest -q tests/fmpy
