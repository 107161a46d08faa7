#!/usr/bin/env bash
# The rig variant of the paper's step, end to end on loopback: builds and packs everything,
# starts the rig emulator, runs systems/rig-ifntsmc2-sensors-proxy (RigProxy.fmu in place of
# the plant, over DCP/UDP; the controller on encoder angles and strains only) and
# systems/rig-ifntsmc2-sensors (its simulation variant), stops the emulator, and prints the
# same figures table for both, whether the two agree bit for bit, and the link's report
# (round trip, jitter, resends). SYSTEM=rig-ifntsmc2 runs the full-state pair instead.
#
#   bash scripts/rig.sh            NRT: lock-step, deterministic (equal to the simulation)
#   bash scripts/rig.sh srt        SRT: the emulator on its own 2 ms clock, the proxy paced
#                                  to wall time (takes the run's duration in real time)
#   DURATION=30 bash scripts/rig.sh srt     a longer run (default 5 s)
# Extra arguments after the mode go to the emulator (for example --loss 0.1 --seed 3).
set -euo pipefail
cd "$(dirname "$0")/.."
mode="${1:-nrt}"
[ $# -gt 0 ] && shift
case "$mode" in
  nrt) mode_id=2 ;;
  srt) mode_id=1 ;;
  *) echo "rig.sh: mode must be nrt or srt, not $mode" >&2; exit 2 ;;
esac
duration="${DURATION:-5}"
system="${SYSTEM:-rig-ifntsmc2-sensors}"
bash scripts/setup.sh
echo "rig: building the FMUs, the master and the emulator (release)"
cargo run --locked --release -q -p fmu-pack -- --quiet
cargo build --locked --release -q -p flexarm-cosim -p rig-emulator
out=out/rig
mkdir -p "$out"
vars=plant.theta1,plant.theta2,plant.w_tip,controller.u1,controller.u2,controller.yd1,controller.yd2,plant.L2,plant.validity_warning
emu_log="$out/emulator-$mode.txt"
target/release/rig-emulator --port 0 --max-runs 1 --max-seconds "$(( ${duration%.*} + 60 ))" "$@" >"$emu_log" &
emu=$!
trap 'kill $emu 2>/dev/null || true' EXIT
port=""
for _ in $(seq 1 100); do
  port=$(sed -n 's/^listening on .*:\([0-9]*\)$/\1/p' "$emu_log")
  [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { echo "rig.sh: the emulator did not start:" >&2; cat "$emu_log" >&2; exit 1; }
echo "rig: emulator on 127.0.0.1:$port"
target/release/flexarm-cosim simulate "target/ssp/$system.ssp" --stop "$duration" \
  --variables "$vars" --out "$out/simulation.csv" >/dev/null
status=0
target/release/flexarm-cosim simulate "target/ssp/$system-proxy.ssp" --stop "$duration" \
  --variables "$vars" --set "plant.rig_port=$port" --set "plant.rig_mode=$mode_id" \
  --out "$out/rig-$mode.csv" || status=$?
wait $emu || true
trap - EXIT
echo
target/release/flexarm-cosim table "$out/simulation.csv" "$out/rig-$mode.csv"
echo
if cmp -s "$out/simulation.csv" "$out/rig-$mode.csv"; then
  echo "rig-$mode equals the simulation bit for bit"
else
  echo "rig-$mode differs from the simulation (expected in SRT: the slave runs on its own clock)"
fi
grep -h "rig link" "$out/rig-$mode.log" | sed 's/^\[INFO plant\] /proxy: /' || true
sed 's/^/emulator: /' "$emu_log"
exit $status
