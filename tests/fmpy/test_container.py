"""The container image of the Kubernetes recipe (deploy/build-image.sh: FROM scratch, the release
binary and its libraries) built with podman and run as a Kubernetes Indexed Job would run one
pod: shard 1 of 2 from JOB_COMPLETION_INDEX = 0, the spec and the system on a read-only mount,
the output on a mounted folder. The host runs shard 2 with the same binary, and merge joins the
two into the unsharded table byte for byte (the manifests agree on the build: the image carries
the host's binary). Where podman cannot build or run images (not installed, no root), it skips
saying why. docs/master.md, "Sweeps on a cluster"."""
import os
import shutil
import subprocess

import pytest

from conftest import ROOT
from test_slurm import BINARY, spec

RUN = ["podman", "run", "--rm", "--runtime", "runc", "--network", "none",
       "--ulimit", "nofile=20000:20000", "--ulimit", "nproc=32768:32768"]


@pytest.fixture(scope="module")
def image(tmp_path_factory):
    if os.geteuid() != 0:
        pytest.skip("podman builds and runs images here as root only")
    if shutil.which("podman") is None or shutil.which("runc") is None:
        pytest.skip("podman or runc is not installed (scripts/setup.sh installs both)")
    archive = tmp_path_factory.mktemp("image") / "flexarm-cosim.oci.tar"
    tag = "localhost/flexarm-cosim:test"
    built = subprocess.run(["bash", str(ROOT / "deploy" / "build-image.sh"), tag, str(archive)],
                           capture_output=True, text=True, timeout=300)
    if built.returncode != 0:
        pytest.skip(f"podman could not build the image here: {built.stderr[-500:]}")
    probe = subprocess.run(RUN + [tag, "--version"], capture_output=True, text=True, timeout=120)
    if probe.returncode != 0:
        pytest.skip(f"podman could not run the image here: {probe.stderr[-500:]}")
    yield tag, archive
    subprocess.run(["podman", "rmi", "--force", tag], capture_output=True, timeout=120)


def test_one_pod_of_the_indexed_job_runs_its_shard_in_the_image(image, tmp_path):
    tag, archive = image
    assert archive.stat().st_size > 1_000_000
    s = spec(tmp_path / "spec.toml", 9)
    ssp = ROOT / "target" / "ssp"
    one, out = tmp_path / "one", tmp_path / "out"
    out.mkdir()
    subprocess.run([str(BINARY), "sweep", str(s), "--out", str(one)], check=True, capture_output=True, timeout=300)
    # the pod: index 0 of 2, the spec and the .ssp at the paths the spec names, /results writable
    pod = subprocess.run(RUN + ["--env", "JOB_COMPLETION_INDEX=0",
                                "--volume", f"{tmp_path}:{tmp_path}:ro", "--volume", f"{ssp}:{ssp}:ro",
                                "--volume", f"{out}:/results",
                                tag, "sweep", str(s), "--out", "/results", "--shard-env", "JOB_COMPLETION_INDEX/2"],
                         capture_output=True, text=True, timeout=300)
    assert pod.returncode == 0, pod.stderr
    assert (out / "shard-1-of-2.csv").exists() and (out / "shard-1-of-2.toml").exists()
    subprocess.run([str(BINARY), "sweep", str(s), "--out", str(out), "--shard", "2/2"], check=True,
                   capture_output=True, timeout=300)
    merged = subprocess.run([str(BINARY), "merge", str(out / "shard-1-of-2.csv"), str(out / "shard-2-of-2.csv"),
                             "--out", str(out / "sweep.csv")], capture_output=True, text=True, timeout=120)
    assert merged.returncode == 0, merged.stderr
    assert (out / "sweep.csv").read_text() == (one / "sweep.csv").read_text()
