#!/usr/bin/env bash
# The rig link against DCPLib (the public C++ implementation of DCP 1.0), both directions, on
# loopback: builds the peer programs of interop/dcplib/peers against the DCPLib source tree
# named by DCPLIB_SRC (DCPLib is header-only; it needs asio and xerces-c, installed here if
# missing), builds and packs the project, and runs interop/dcplib/harness.py, which prints a
# table of every case and its result (also out/dcplib/interop.md). About 2 minutes on 2 cores,
# most of it compiling the peers.
#
#   git clone https://github.com/modelica/DCPLib /tmp/DCPLib     # tested at commit 39e16f0
#   DCPLIB_SRC=/tmp/DCPLib bash interop/dcplib/run.sh
#
# Then `DCPLIB_SRC=/tmp/DCPLib cargo test -p rig-emulator --test dcplib` runs the same cases
# from the Rust test suite (it skips, saying so, when DCPLIB_SRC is unset).
set -euo pipefail
cd "$(dirname "$0")/../.."
src="${DCPLIB_SRC:-}"
if [ -z "$src" ] || [ ! -f "$src/include/slave/dcp/logic/DcpManagerSlave.hpp" ]; then
  echo "interop/dcplib/run.sh: set DCPLIB_SRC to a DCPLib source tree (git clone https://github.com/modelica/DCPLib; tested at commit 39e16f0); DCPLIB_SRC='${src}' has no include/slave/dcp/logic/DcpManagerSlave.hpp" >&2
  exit 2
fi
bash scripts/setup.sh
need=()
[ -e /usr/include/asio.hpp ] || need+=(libasio-dev)
[ -e /usr/include/xercesc/util/PlatformUtils.hpp ] || need+=(libxerces-c-dev)
command -v g++ >/dev/null 2>&1 || need+=(g++)
if [ ${#need[@]} -gt 0 ]; then
  echo "dcplib: installing ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  timeout 600 apt-get update -qq
  timeout 900 apt-get install -y -qq "${need[@]}" >/dev/null
fi
echo "dcplib: building the project (release) and packing the FMUs"
cargo run --locked --release -q -p fmu-pack -- --quiet
cargo build --locked --release -q -p flexarm-cosim -p rig-emulator -p rig-slave
# the C example on the rig slave library, and the description it serves
cargo test --locked -q -p rig-slave --test c_example >/dev/null
out=target/dcplib
mkdir -p "$out"
inc="$src/include"
# -DDEBUG as DCPLib's own CMake build defines it
flags=(-std=c++17 -O2 -DDEBUG -DASIO_STANDALONE -I"$inc/core" -I"$inc/xml" -I"$inc/ethernet")
echo "dcplib: building the peers against $src ($(git -C "$src" rev-parse --short HEAD 2>/dev/null || echo 'not a git tree'))"
g++ "${flags[@]}" -I"$inc/slave" interop/dcplib/peers/rig_slave.cpp -o "$out/dcplib_rig_slave" -lxerces-c -lpthread
g++ "${flags[@]}" -I"$inc/master" interop/dcplib/peers/master.cpp -o "$out/dcplib_master" -lxerces-c -lpthread
g++ "${flags[@]}" interop/dcplib/peers/load_dcpx.cpp -o "$out/dcplib_load_dcpx" -lxerces-c
exec .venv/bin/python interop/dcplib/harness.py
