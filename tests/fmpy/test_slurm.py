"""The sweep recipe (deploy/sweep-slurm.sh, deploy/sweep-merge-slurm.sh) on a real Slurm: Debian's
slurm-wlm and munge (scripts/setup.sh installs them), one node on loopback with a configuration
of this test's own (single node, proctrack/linuxproc, task/none, select/cons_tres, no accounting,
state, spool, logs and the munge socket in a scratch folder). A 4-task array and a chained merge
give the unsharded table byte for byte; a cancelled task makes the chained merge fail at once
(--kill-on-invalid-dep) and merge refuse the three shards; a foreign shard is refused by name.
The daemons are started by the test and stopped by their pids. Without root, or where the
daemons cannot start, it skips saying why. docs/master.md, "Sweeps on a cluster"."""
import os
import shutil
import socket
import subprocess
import time

import pytest

from conftest import ROOT

DAEMONS = ["munged", "slurmctld", "slurmd"]
CLIENTS = ["sbatch", "sinfo", "scancel", "scontrol"]
BINARY = ROOT / "target" / "release" / "flexarm-cosim"
# the daemons live in /usr/sbin, which a non-login shell's PATH may lack
SEARCH_PATH = os.environ.get("PATH", "") + ":/usr/sbin:/sbin"
DEPLOY = ROOT / "deploy"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, predicate, seconds):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    raise AssertionError(f"{what} within {seconds} s")


class Slurm:
    """munged, slurmctld and slurmd of this test, and the environment its commands run in."""

    def __init__(self, d):
        self.dir = d
        self.procs = []
        self.env = dict(os.environ, SLURM_CONF=str(d / "slurm.conf"), FLEXARM_COSIM=str(BINARY),
                        PATH=SEARCH_PATH)

    def start(self):
        d = self.dir
        for sub in ("state", "spool", "munge"):
            (d / sub).mkdir(mode=0o700)
        key = d / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        sock = d / "munge" / "munge.socket"
        self.procs.append(subprocess.Popen(
            [shutil.which("munged", path=SEARCH_PATH), "--foreground", "--force", f"--key-file={key}", f"--socket={sock}",
             f"--pid-file={d / 'munge' / 'munged.pid'}", f"--log-file={d / 'munge' / 'munged.log'}",
             f"--seed-file={d / 'munge' / 'munged.seed'}"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE))
        wait_for("the munge socket", sock.exists, 20)
        (d / "slurm.conf").write_text(f"""ClusterName=flexarmtest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort={free_port()}
SlurmdPort={free_port()}
AuthType=auth/munge
AuthInfo=socket={sock}
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation={d / 'state'}
SlurmdSpoolDir={d / 'spool'}
SlurmctldPidFile={d / 'slurmctld.pid'}
SlurmdPidFile={d / 'slurmd.pid'}
SlurmctldLogFile={d / 'slurmctld.log'}
SlurmdLogFile={d / 'slurmd.log'}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=localhost NodeAddr=127.0.0.1 CPUs={os.cpu_count()} State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
""")
        for cmd in (["slurmctld", "-D", "-i"], ["slurmd", "-D", "-N", "localhost"]):
            cmd[0] = shutil.which(cmd[0], path=SEARCH_PATH)
            self.procs.append(subprocess.Popen(cmd, env=self.env, stdout=subprocess.DEVNULL,
                                               stderr=subprocess.PIPE))
        try:
            wait_for("the node idle", lambda: self.run(["sinfo", "-h", "-N", "-o", "%T"], check=False)
                     .stdout.strip() == "idle", 60)
        except AssertionError as e:
            logs = {n: (d / f"{n}.log").read_text()[-800:] for n in ("slurmctld", "slurmd")
                    if (d / f"{n}.log").exists()}
            raise AssertionError(f"{e}: {logs}") from None

    def run(self, cmd, check=True, timeout=120, **kw):
        return subprocess.run(cmd, env=self.env, capture_output=True, text=True, check=check,
                              timeout=timeout, **kw)

    def job_state(self, job):
        out = self.run(["scontrol", "show", "job", str(job)], check=False).stdout
        states = [w.split("=", 1)[1] for w in out.split() if w.startswith("JobState=")]
        return states

    def stop(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for p in self.procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=20)


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    if os.geteuid() != 0:
        pytest.skip("a single-node Slurm needs root (munged, slurmctld and slurmd run as root here)")
    missing = [c for c in DAEMONS + CLIENTS if shutil.which(c, path=SEARCH_PATH) is None]
    if missing:
        pytest.skip(f"not installed: {', '.join(missing)} (scripts/setup.sh installs slurm-wlm and munge)")
    assert BINARY.exists(), f"{BINARY} is missing: cargo build --release -p flexarm-cosim"
    s = Slurm(tmp_path_factory.mktemp("slurm"))
    try:
        s.start()
    except AssertionError as e:
        s.stop()
        pytest.skip(f"Slurm's daemons did not start here: {e}")
    yield s
    s.stop()


def spec(path, seed):
    path.write_text(f"""system = "{ROOT / 'target' / 'ssp' / 'smc2.ssp'}"
stop = 0.2
samples = 2
seed = {seed}
[[grid]]
name = "controller.ks1"
values = [60.0, 80.0, 100.0, 120.0, 140.0]
""")
    return path


def test_the_recipe_on_a_real_slurm_gives_the_unsharded_table_and_merge_refuses_what_is_not_whole(slurm, tmp_path):
    s = spec(tmp_path / "spec.toml", 5)
    one = tmp_path / "one"
    slurm.run([str(BINARY), "sweep", str(s), "--out", str(one)])
    table = (one / "sweep.csv").read_text()
    assert len(table.splitlines()) == 11

    # a 4-task array (ids 0-3: any range works) and the chained merge
    out = tmp_path / "array"
    job = slurm.run(["sbatch", "--parsable", "--array=0-3", str(DEPLOY / "sweep-slurm.sh"), str(s), str(out)],
                    cwd=tmp_path).stdout.strip()
    merge = slurm.run(["sbatch", "--parsable", "--wait", f"--dependency=afterok:{job}", "--kill-on-invalid-dep=yes",
                       str(DEPLOY / "sweep-merge-slurm.sh"), str(out)], cwd=tmp_path, check=False)
    logs = sorted(p.name for p in out.glob("*.log"))
    assert merge.returncode == 0, (merge.stderr, [(out / n).read_text() for n in logs])
    assert (out / "sweep.csv").read_text() == table
    assert (out / "sweep.parquet").read_bytes() == (one / "sweep.parquet").read_bytes()
    assert (out / "sweep.svg").exists()
    assert logs == [f"flexarm-merge-{merge.stdout.strip()}.log"] + [f"flexarm-sweep-{job}_{i}.log" for i in range(4)]
    assert not list(tmp_path.glob("slurm-*.out")), "no log in the submit folder"

    # a cancelled task: the chained merge fails at once, and merge refuses the other shards
    out = tmp_path / "cancelled"
    job = slurm.run(["sbatch", "--parsable", "--hold", "--array=1-4", str(DEPLOY / "sweep-slurm.sh"), str(s), str(out)],
                    cwd=tmp_path).stdout.strip()
    # (no --kill-on-invalid-dep here: the merge script's own #SBATCH line sets it)
    merge = slurm.run(["sbatch", "--parsable", f"--dependency=afterok:{job}",
                       str(DEPLOY / "sweep-merge-slurm.sh"), str(out)], cwd=tmp_path).stdout.strip()
    slurm.run(["scancel", f"{job}_2"])
    slurm.run(["scontrol", "release", job])
    wait_for("the array's end", lambda: all(st in ("COMPLETED", "CANCELLED", "FAILED")
                                           for st in slurm.job_state(job)), 120)
    wait_for("the merge cancelled for its dependency", lambda: slurm.job_state(merge) == ["CANCELLED"], 60)
    assert not (out / "sweep.csv").exists()
    shards = sorted(str(p) for p in out.glob("shard-*-of-4.csv"))
    assert [p.rsplit("/", 1)[1] for p in shards] == ["shard-1-of-4.csv", "shard-3-of-4.csv", "shard-4-of-4.csv"]
    refused = slurm.run([str(BINARY), "merge", *shards, "--out", str(out / "sweep.csv")], check=False)
    assert refused.returncode != 0 and "shard(s) 2 of 4 missing" in refused.stderr, refused.stderr
    assert not (out / "sweep.csv").exists()

    # a shard of another sweep (seed 6) among seed 5's
    other = tmp_path / "other"
    slurm.run([str(BINARY), "sweep", str(spec(tmp_path / "other.toml", 6)), "--out", str(other), "--shard", "2/4"])
    mixed = [shards[0], str(other / "shard-2-of-4.csv"), *shards[1:]]
    refused = slurm.run([str(BINARY), "merge", *mixed, "--out", str(out / "sweep.csv")], check=False)
    assert refused.returncode != 0 and "other/shard-2-of-4.csv is a shard of another sweep" in refused.stderr, \
        refused.stderr
    assert not (out / "sweep.csv").exists()
