#!/usr/bin/env bash
# The main job, end to end on a fresh machine: build and pack the FMUs and the SSP systems, then
# run the paper's comparison through the co-simulation master (Table 4 form, every run's
# figures, sensitivity, torque-limited case, rig geometry) and print the tables and where the
# files are (out/compare/), then the truth-model study (docs/truth-model.md; out/truth/) and the
# robustness study (docs/robustness.md; out/robust/, about 1 minute on 2 cores). Extra
# arguments go to `flexarm-cosim compare` (see --help).
# Builds run quietly (compiler errors still show); `bash scripts/test.sh` is the verbose path.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
echo "run: building the FMUs and the master (release; a few minutes on a fresh machine)"
cargo run --locked --release -q -p fmu-pack -- --quiet
cargo run --locked --release -q -p flexarm-cosim -- compare "$@"
cargo run --locked --release -q -p flexarm-cosim -- truth
cargo run --locked --release -q -p flexarm-cosim -- robust
