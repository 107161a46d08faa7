#!/usr/bin/env bash
# Builds the container image the Kubernetes recipe runs (deploy/sweep-k8s-job.yaml):
# FROM scratch with the release flexarm-cosim, the shared libraries it and the FMUs it loads
# need (ld-linux, libc, libm, libgcc_s, found by ldd) and a writable /tmp (the engine unpacks
# FMUs there); no shell (a shard takes its index with --shard-env). No base image is pulled.
#
#   bash deploy/build-image.sh [TAG] [ARCHIVE]
#
# TAG defaults to localhost/flexarm-cosim:<version>; with ARCHIVE the image is also saved there
# as an OCI archive (for `podman load` or a registry push elsewhere). Needs podman (Debian's
# podman and runc as root: `podman run --runtime runc --ulimit nofile=20000:20000 --ulimit
# nproc=32768:32768 ...`). docs/master.md, "Sweeps on a cluster".
set -euo pipefail
cd "$(dirname "$0")/.."
version=$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -1)
tag="${1:-localhost/flexarm-cosim:$version}"
archive="${2:-}"
command -v podman >/dev/null 2>&1 || { echo "build-image.sh: podman is not installed" >&2; exit 127; }
bin=target/release/flexarm-cosim
[ -x "$bin" ] || cargo build --locked --release -q -p flexarm-cosim
ctx=$(mktemp -d)
trap 'rm -rf "$ctx"' EXIT
mkdir -p "$ctx/root/usr/local/bin" "$ctx/root/tmp"
cp "$bin" "$ctx/root/usr/local/bin/flexarm-cosim"
# the loader and every library ldd names, at the paths the binary asks for
for lib in $(ldd "$bin" | grep -o '/[^ ]*'); do
  mkdir -p "$ctx/root$(dirname "$lib")"
  cp -L "$lib" "$ctx/root$lib"
done
cat >"$ctx/Containerfile" <<'CF'
FROM scratch
COPY root/ /
ENV PATH=/usr/local/bin TMPDIR=/tmp
ENTRYPOINT ["/usr/local/bin/flexarm-cosim"]
CF
podman build --quiet --tag "$tag" "$ctx" >/dev/null
echo "$tag"
if [ -n "$archive" ]; then
  podman save --quiet --format oci-archive --output "$archive" "$tag"
fi
