#!/usr/bin/env bash
# The engine on FMUs it did not make: builds modelica/Reference-FMUs from the source tree named
# by REFERENCE_FMUS_SRC (the repository does not vendor it; v0.0.41 was used) for FMI 2.0 and
# FMI 3.0 with cmake into target/reference-fmus/, then runs every Co-Simulation FMU through
# `flexarm-cosim simulate X.fmu` and through fmpy's simulate_fmu at the same start, stop and
# step, and prints the table of docs/reference-fmus.md (compare.py). Needs cmake and a C
# compiler; run from anywhere:
#
#   REFERENCE_FMUS_SRC=/path/to/Reference-FMUs bash interop/reference-fmus/run.sh
#
# cosim/tests/reference_fmus.rs runs compare.py from the test command when REFERENCE_FMUS_SRC is
# set and this script has built the FMUs; without it, that test says it is skipped.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
src="${REFERENCE_FMUS_SRC:?set REFERENCE_FMUS_SRC to a modelica/Reference-FMUs source tree}"
command -v cmake >/dev/null || { echo "cmake is missing (apt-get install cmake)" >&2; exit 1; }
out="$root/target/reference-fmus"
for v in 2 3; do
    # the sources build with -Werror; GCC 12 warns on a strncpy bound in Resource/model.c
    cmake -S "$src" -B "$out/build$v" -DFMI_VERSION=$v -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_C_FLAGS="-Wno-error=stringop-truncation" > "$out-cmake$v.log" 2>&1
    cmake --build "$out/build$v" -j 2 >> "$out-cmake$v.log" 2>&1
done
(cd "$root" && cargo build --locked --release -q -p flexarm-cosim)
"$root/.venv/bin/python" "$root/interop/reference-fmus/compare.py" \
    "$out/build2/fmus" "$out/build3/fmus" "$root/target/release/flexarm-cosim"
