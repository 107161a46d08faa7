#!/usr/bin/env bash
# The main job, end to end on a fresh machine: build and pack the FMUs, then simulate the arm
# FMU's response to a joint-torque pulse and write out/pulse.csv. Extra arguments go to
# `flexarm-cosim pulse` (see --help).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --locked --release -p fmu-pack
cargo run --locked --release -q -p flexarm-cosim -- pulse "$@"
