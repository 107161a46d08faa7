#!/usr/bin/env bash
# Mutation testing (cargo-mutants, from crates.io): breaks the code on purpose, one mutant at a
# time, and reports the mutants no test catches. Not part of the test command (a full sweep
# takes hours on 2 cores); run it after changing a file and read docs/mutants.md for the
# mutants listed as equivalent.
#
#   bash scripts/mutants.sh                      # the default set of files below
#   bash scripts/mutants.sh src/control/law.rs   # one or more files
#   MUTANTS_ARGS=--iterate bash scripts/mutants.sh fmus/rig-proxy/src/link.rs
#                                                # the rig leg's and the engine's files: only
#                                                # what the last sweep did not catch (extra
#                                                # cargo-mutants options)
#   MUTANTS_TIMEOUT=60 bash scripts/mutants.sh rig/slave/src/rt.rs
#                                                # seconds per mutant there (default 240)
#
# How long (this 2-core machine, docs/mutants.md): 5 to 30 s per mutant; the rig leg's files
# adapter.rs about 16 min (138 mutants), emulator.rs 25 min for 45 of its 75 (timeouts wait 240 s),
# rt.rs 14 min (33, with MUTANTS_TIMEOUT=30), ffi.rs 5 min, description.rs 4 min; the default
# set, every file, a few hours.
#
# Each file is mutated against the tests of the crate that owns it (the FMI layer's files also
# against both FMUs' conformance suites; the master's files in place in a scratch worktree of
# HEAD with the packed FMUs, see below). Results: mutants.out/<file>/mutants.out/
# (outcomes.json, missed.txt, caught.txt, unviable.txt, timeout.txt).
set -euo pipefail
cd "$(dirname "$0")/.."
VERSION=27.1.0
if ! cargo mutants --version 2>/dev/null | grep -q "$VERSION"; then
  echo "mutants: installing cargo-mutants $VERSION"
  cargo install --locked cargo-mutants --version "$VERSION"
fi
files=("$@")
if [ ${#files[@]} -eq 0 ]; then
  files=(src/control/surface.rs src/control/law.rs src/control/fuzzy.rs cosim/src/tuning/mod.rs
         src/arm/dynamics.rs src/arm/simulator.rs src/arm/validity.rs
         crates/fmi-slave/src/fmi2/state_table.rs crates/fmi-slave/src/core/instance.rs
         crates/fmi-slave/src/dispatch/mod.rs crates/fmi-slave/src/dispatch/lifecycle.rs
         crates/fmi-slave/src/fmi2/entry.rs
         crates/fmi-slave/src/core/value_type.rs crates/fmi-slave/src/fmi3/mod.rs
         crates/fmi-slave/src/fmi3/entry.rs crates/fmi-slave/src/core/continuous_time.rs
         crates/fmi-slave/src/fmi2/model_exchange.rs crates/cosim-engine/src/slave.rs
         crates/cosim-engine/src/execution.rs crates/cosim-engine/src/algorithm.rs
         crates/cosim-engine/src/recorder.rs crates/cosim-engine/src/observer.rs
         crates/dcp/src/master/link.rs crates/dcp/src/master/configure.rs
         crates/dcp/src/master/request.rs crates/dcp/src/master/operations.rs
         crates/dcp/src/master/session.rs crates/dcp/src/master/wire.rs
         crates/dcp/src/master/socket.rs crates/dcp/src/slave/mod.rs crates/dcp/src/slave/config.rs
         crates/dcp/src/slave/control.rs crates/dcp/src/slave/data.rs crates/dcp/src/slave/timers.rs
         fmus/rig-proxy/src/link.rs fmus/rig-proxy/src/ports.rs fmus/rig-proxy/src/adapter.rs
         rig/slave/src/rig.rs rig/slave/src/ffi.rs rig/slave/src/rt.rs
         rig/emulator/src/emulator.rs rig/emulator/src/description.rs)
fi
for f in "${files[@]}"; do
  tests=()
  case "$f" in
    src/*) pkgs=(-p flexarm) ;;
    # the layer's own tests, both FMUs' conformance suites and counter-fmu's (the layer's test
    # FMU that ends a run: fmi2Discard, fmi2Terminated, FMI 3.0 terminateSimulation)
    crates/fmi-slave/*) pkgs=(-p fmi-slave -p rigid-flexible-arm-fmu -p ifntsmc-fmu -p counter-fmu) ;;
    cosim/src/tuning/*|cosim/src/scenario.rs) pkgs=(-p flexarm-cosim)
      tests=(--lib --test tuning) ;;
    cosim/*) pkgs=(-p flexarm-cosim) ;;
    # The engine: its own tests and the master's, which run the packed systems (copied into
    # the scratch worktree, as for the master's files).
    crates/cosim-engine/*) pkgs=(-p cosim-engine -p flexarm-cosim)
      tests=(--lib --test execution --test fmi3_import --test master_runs --test master_errors
             --test recording --test sweep --test compare_runs) ;;
    fmus/rigid-flexible-arm/*) pkgs=(-p rigid-flexible-arm-fmu) ;;
    fmus/ifntsmc/*) pkgs=(-p ifntsmc-fmu) ;;
    # The rig leg: the proxy runs in-process in rig-emulator's tests (its conformance suite and
    # its link against emulator processes), and the emulator binary those tests start is built
    # from the mutated tree, so a mutant of the slave library or the emulator reaches them too.
    # rig_system.rs (the packed FMUs and release master), c_example.rs (the release static
    # library) and dcplib.rs (DCPLib) are left out.
    fmus/rig-proxy/*) pkgs=(-p rig-proxy-fmu -p rig-emulator)
      tests=(--lib --test interface --test proxy_conformance --test proxy_link) ;;
    rig/slave/*) pkgs=(-p rig-slave -p rig-emulator)
      tests=(--lib --test rig_rules --test safety --test proxy_conformance --test proxy_link) ;;
    rig/emulator/*) pkgs=(-p rig-emulator)
      tests=(--lib --test safety --test proxy_conformance --test proxy_link) ;;
    crates/dcp/*) pkgs=(-p dcp) ;;
    *) echo "mutants: no test set for $f" >&2; exit 2 ;;
  esac
  out="mutants.out/${f//\//_}"
  mkdir -p "$out"
  echo "mutants: $f (tests of ${pkgs[*]})"
  # The first package owns the file and is the one mutated (without --package, cargo-mutants
  # mutates only the root package and finds nothing in the others' files); all of them test.
  args=(--package "${pkgs[1]}")
  for p in "${pkgs[@]}"; do [ "$p" = -p ] || args+=(--test-package "$p"); done
  case "$f" in
    cosim/src/tuning/*|cosim/src/scenario.rs)
      cargo mutants --file "$f" "${args[@]}" --output "$out" --timeout-multiplier 3 --jobs 1 \
        -- "${tests[@]}" || true
      ;;
    cosim/src/robust.rs)
      # the robustness study runs in process (no packed FMUs): a copy of the tree will do
      cargo mutants --file "$f" "${args[@]}" --output "$out" --timeout-multiplier 3 --jobs 1 \
        -- --lib --test robust_study || true
      ;;
    cosim/*)
      # The master's tests run the packed FMUs and systems (target/fmu, target/ssp), which a
      # copy of the tree would lack: mutate in place in a scratch worktree of HEAD that gets
      # them (commit first; the working tree's uncommitted changes are not in it). The slow
      # studies (truth_study, robust_study) are left out: they test the studies, not the
      # stepping.
      cargo run --locked --release -q -p fmu-pack
      tree="$PWD/mutants.out/tree"
      git worktree remove --force "$tree" 2>/dev/null || rm -rf "$tree"
      git worktree add -q --detach "$tree" HEAD
      mkdir -p "$tree/target"
      cp -r target/fmu target/ssp target/fmu3 target/ssp3 target/test-fmu target/test-fmu3 "$tree/target/"
      (cd "$tree" && cargo mutants --in-place --file "$f" "${args[@]}" --output "$OLDPWD/$out" \
        --timeout-multiplier 3 -- --lib --test master_runs --test master_errors \
        --test recording --test sweep --test compare_runs --test fmi_crate_import) || true
      git worktree remove --force "$tree"
      ;;
    fmus/rig-proxy/*|rig/*|crates/cosim-engine/*)
      # cargo-mutants runs its baseline on the mutated package alone, where the named test
      # files of the other package do not exist: the script runs those tests unmutated itself
      # (the baseline; a failure stops the sweep) and skips cargo-mutants' own. Like the
      # master's files, the sweep mutates a scratch worktree of HEAD in place, with a target
      # directory of its own that stays warm between sweeps (target/mutants); in place means one
      # mutant at a time, which the link tests (heartbeats against a 200 ms monitor) want anyway.
      tree="$PWD/mutants.out/tree"
      git worktree remove --force "$tree" 2>/dev/null || rm -rf "$tree"
      git worktree add -q --detach "$tree" HEAD
      case "$f" in
        crates/cosim-engine/*)
          cargo run --locked --release -q -p fmu-pack
          mkdir -p "$tree/target"
          cp -r target/fmu target/ssp target/fmu3 target/ssp3 target/test-fmu target/test-fmu3 "$tree/target/"
          ;;
      esac
      export CARGO_TARGET_DIR="$PWD/target/mutants"
      (cd "$tree" && cargo test -q "${pkgs[@]}" "${tests[@]}" >/dev/null) ||
        { echo "mutants: the unmutated tests of $f fail; fix them first" >&2; exit 1; }
      # shellcheck disable=SC2086 # MUTANTS_ARGS is a list of options (e.g. --iterate)
      # MUTANTS_TIMEOUT: seconds per mutant (rt.rs's clock mutants make waits run long: 60)
      (cd "$tree" && cargo mutants --in-place --baseline skip --timeout "${MUTANTS_TIMEOUT:-240}" --file "$f" \
        "${args[@]}" ${MUTANTS_ARGS:-} --output "$OLDPWD/$out" -- "${tests[@]}") || true
      unset CARGO_TARGET_DIR
      git worktree remove --force "$tree"
      ;;
    *) cargo mutants --file "$f" "${args[@]}" --output "$out" --timeout-multiplier 3 --jobs 1 || true ;;
  esac
  for k in caught missed unviable timeout; do
    [ -f "$out/mutants.out/$k.txt" ] && printf '  %s: %s\n' "$k" "$(wc -l < "$out/mutants.out/$k.txt")"
  done
done
