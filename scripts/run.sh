#!/usr/bin/env bash
# The main job, end to end on a fresh machine: build and pack the FMUs and the SSP systems, then
# run the paper's comparison through the co-simulation master (Table 4 form, every run's
# figures, sensitivity, torque-limited case, rig geometry) and print the table and where the
# plots are (out/compare/). Extra arguments go to `flexarm-cosim compare` (see --help).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo run --locked --release -p fmu-pack
cargo run --locked --release -q -p flexarm-cosim -- compare "$@"
