#!/usr/bin/python3
"""A real single-node SLURM cluster on this machine, from Debian's packages, for tests.

Starts, each with its own state, spool, socket and log files under one temporary folder:
MariaDB (the accounting database, TCP on 127.0.0.1 only), munged (with a key made for this
cluster), slurmdbd (so that `sacct` shows the jobs), slurmctld and slurmd (root, the
machine's real CPUs and memory as `slurmd -C` reports them). Nothing in /etc is touched;
clients find the cluster through SLURM_CONF in `LocalSlurm.env`.

Stops only the processes it started, by their pid, in reverse order; jobs still queued are
cancelled first so that no slurmstepd outlives the cluster. `stop()` is also registered
with atexit, so a test that fails or a Ctrl-C still tears the cluster down.

Command line (for trying the SLURM profile by hand):
    /usr/bin/python3 tests/slurm/localcluster.py [--keep] -- COMMAND ...
runs COMMAND with the cluster's environment and stops the cluster afterwards.
"""

from __future__ import annotations

import atexit
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

CLUSTER = "chutewave"  # slurmdbd lower-cases cluster names; keep it lower-case
ACCOUNT = "chutewave"
PARTITION = "debug"


class ClusterError(RuntimeError):
    """The local cluster could not be started; the message says which daemon and why."""


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(what: str, predicate, timeout: float, log: Path | None = None) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.2)
    tail = ""
    if log is not None and log.exists():
        tail = "\n--- " + str(log) + " ---\n" + "\n".join(log.read_text(errors="replace").splitlines()[-30:])
    raise ClusterError(f"{what} not ready after {timeout:.0f} s{tail}")


def _port_open(port: int) -> bool:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.settimeout(0.5)
        return s.connect_ex(("127.0.0.1", port)) == 0


def node_hardware() -> dict[str, str]:
    """The node line `slurmd -C` prints for this machine, as a dict (CPUs, RealMemory, ...)."""
    out = subprocess.run(["slurmd", "-C"], check=True, capture_output=True, text=True).stdout
    first = out.splitlines()[0]
    return dict(item.split("=", 1) for item in first.split())


class LocalSlurm:
    """Context manager: `with LocalSlurm() as c: subprocess.run([...], env=c.env)`."""

    def __init__(self, root: str | Path | None = None, keep: bool = False):
        self.root = Path(root) if root else Path(tempfile.mkdtemp(prefix="cw-slurm-"))
        self.keep = keep
        self.procs: list[tuple[str, subprocess.Popen]] = []
        self.hostname = socket.gethostname().split(".")[0]
        self.hw = node_hardware()
        self.ports = {k: _free_port() for k in ("mysql", "dbd", "ctld", "slurmd")}
        self.conf = self.root / "etc" / "slurm.conf"
        self.munge_socket = self.root / "munge" / "munge.socket"
        self.env = dict(os.environ)
        self.env.update(SLURM_CONF=str(self.conf), USER=self.env.get("USER") or "root")
        self._stopped = False

    # ---- start -------------------------------------------------------------------------

    def __enter__(self) -> "LocalSlurm":
        atexit.register(self.stop)
        try:
            self.start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.stop()

    def _spawn(self, name: str, argv: list[str]) -> subprocess.Popen:
        out = open(self.root / "log" / f"{name}.stdout", "wb")
        # Own session: a Ctrl-C to the test does not reach the daemons before stop() runs.
        p = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=self.env,
                             start_new_session=True)
        self.procs.append((name, p))
        return p

    def _alive(self, name: str) -> bool:
        for n, p in self.procs:
            if n == name and p.poll() is not None:
                raise ClusterError(f"{name} exited with status {p.returncode}; see "
                                   f"{self.root / 'log'} ({name}.log, {name}.stdout):\n"
                                   + self._tail(name))
        return True

    def _tail(self, name: str) -> str:
        text = []
        for f in (self.root / "log" / f"{name}.log", self.root / "log" / f"{name}.stdout"):
            if f.exists():
                text += f.read_text(errors="replace").splitlines()[-20:]
        return "\n".join(text)

    def start(self) -> None:
        for sub in ("etc", "log", "run", "munge", "mysql", "state", "spool"):
            (self.root / sub).mkdir(parents=True, exist_ok=True)
        self._start_mariadb()
        self._start_munge()
        self._write_configs()
        self._start_slurmdbd()
        self._start_slurmctld()
        self._start_slurmd()
        self._register_account()

    def _start_mariadb(self) -> None:
        data = self.root / "mysql" / "data"
        r = subprocess.run(
            ["mariadb-install-db", "--no-defaults", f"--datadir={data}", "--user=root",
             "--auth-root-authentication-method=normal", "--skip-test-db"],
            capture_output=True, text=True)
        if r.returncode != 0:
            raise ClusterError(f"mariadb-install-db failed ({r.returncode}):\n{r.stdout}\n{r.stderr}")
        # TCP on loopback only, small buffers: the accounting of a few dozen test jobs.
        self._spawn("mariadb", [
            "mariadbd", "--no-defaults", f"--datadir={data}", "--user=root",
            f"--socket={self.root / 'mysql' / 'mysql.sock'}", f"--port={self.ports['mysql']}",
            "--bind-address=127.0.0.1", f"--pid-file={self.root / 'run' / 'mariadb.pid'}",
            f"--log-error={self.root / 'log' / 'mariadb.log'}", "--innodb-buffer-pool-size=64M",
            "--innodb-log-file-size=64M", "--innodb-lock-wait-timeout=900", "--skip-name-resolve"])
        _wait_for("mariadb", lambda: self._alive("mariadb") and _port_open(self.ports["mysql"]),
                  60, self.root / "log" / "mariadb.log")

    def _start_munge(self) -> None:
        key = self.root / "munge" / "munge.key"
        subprocess.run(["mungekey", "--create", f"--keyfile={key}"], check=True, capture_output=True)
        key.chmod(0o600)
        (self.root / "munge").chmod(0o700)
        self._spawn("munged", [
            "munged", "--foreground", "--force", f"--key-file={key}",
            f"--socket={self.munge_socket}", f"--pid-file={self.root / 'run' / 'munged.pid'}",
            f"--log-file={self.root / 'log' / 'munged.log'}",
            f"--seed-file={self.root / 'munge' / 'munged.seed'}"])
        _wait_for("munged", lambda: self._alive("munged") and self.munge_socket.exists(), 30,
                  self.root / "log" / "munged.log")

    def _write_configs(self) -> None:
        r, hw, p = self.root, self.hw, self.ports
        auth = f"AuthType=auth/munge\nAuthInfo=socket={self.munge_socket}\n"
        node = " ".join(f"{k}={hw[k]}" for k in
                        ("CPUs", "Boards", "SocketsPerBoard", "CoresPerSocket", "ThreadsPerCore",
                         "RealMemory") if k in hw)
        self.conf.write_text(f"""# generated by tests/slurm/localcluster.py for a throwaway single-node cluster
ClusterName={CLUSTER}
SlurmctldHost={self.hostname}(127.0.0.1)
SlurmctldPort={p['ctld']}
SlurmdPort={p['slurmd']}
SlurmUser=root
SlurmdUser=root
{auth}CredType=cred/munge
StateSaveLocation={r / 'state'}
SlurmdSpoolDir={r / 'spool'}/slurmd-%n
SlurmctldPidFile={r / 'run'}/slurmctld.pid
SlurmdPidFile={r / 'run'}/slurmd-%n.pid
SlurmctldLogFile={r / 'log'}/slurmctld.log
SlurmdLogFile={r / 'log'}/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# no cgroups: a container may not delegate them; linuxproc still tracks every job process
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=2
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=5
AccountingStorageType=accounting_storage/slurmdbd
AccountingStorageHost=127.0.0.1
AccountingStoragePort={p['dbd']}
# for slurmdbd connections Slurm takes the munge socket from here, not from AuthInfo
AccountingStoragePass={self.munge_socket}
JobCompType=jobcomp/none
MailProg=/bin/true
ReturnToService=2
SlurmctldTimeout=60
SlurmdTimeout=60
InactiveLimit=0
MinJobAge=600
KillWait=10
Waittime=0
NodeName={self.hostname} NodeAddr=127.0.0.1 {node} State=UNKNOWN
PartitionName={PARTITION} Nodes={self.hostname} Default=YES MaxTime=INFINITE State=UP
""")
        dbd = r / "etc" / "slurmdbd.conf"
        dbd.write_text(f"""# generated by tests/slurm/localcluster.py
{auth}DbdHost=localhost
DbdAddr=127.0.0.1
DbdPort={p['dbd']}
SlurmUser=root
PidFile={r / 'run'}/slurmdbd.pid
LogFile={r / 'log'}/slurmdbd.log
DebugLevel=info
StorageType=accounting_storage/mysql
StorageHost=127.0.0.1
StoragePort={p['mysql']}
StorageUser=root
StorageLoc=slurm_acct_db
""")
        dbd.chmod(0o600)  # slurmdbd refuses a world-readable config (it may hold a password)

    def _start_slurmdbd(self) -> None:
        self._spawn("slurmdbd", ["slurmdbd", "-D"])
        _wait_for("slurmdbd", lambda: self._alive("slurmdbd") and _port_open(self.ports["dbd"]), 60,
                  self.root / "log" / "slurmdbd.log")

    def _start_slurmctld(self) -> None:
        self._spawn("slurmctld", ["slurmctld", "-D", "-i", "-f", str(self.conf)])
        _wait_for("slurmctld", lambda: self._alive("slurmctld") and self._ok(["scontrol", "ping"], "UP"),
                  60, self.root / "log" / "slurmctld.log")

    def _start_slurmd(self) -> None:
        self._spawn("slurmd", ["slurmd", "-D", "-f", str(self.conf), "-N", self.hostname])

        def idle() -> bool:
            self._alive("slurmd")
            r = subprocess.run(["sinfo", "-h", "-N", "-o", "%T"], capture_output=True, text=True,
                               env=self.env)
            return r.returncode == 0 and r.stdout.strip().rstrip("*") == "idle"

        _wait_for("slurmd (node idle)", idle, 60, self.root / "log" / "slurmd.log")

    def _register_account(self) -> None:
        # slurmctld registers the cluster itself; give root an account on it, as a site would.
        def registered() -> bool:
            return self._ok(["sacctmgr", "-n", "-P", "list", "cluster", "format=cluster"], CLUSTER)

        _wait_for("cluster registration in slurmdbd", registered, 60, self.root / "log" / "slurmdbd.log")
        for cmd in (["sacctmgr", "-i", "add", "account", ACCOUNT, f"cluster={CLUSTER}",
                     "description=chutewave tests", "organization=chutewave"],
                    ["sacctmgr", "-i", "add", "user", self.env["USER"], f"account={ACCOUNT}",
                     f"cluster={CLUSTER}"]):
            r = subprocess.run(cmd, capture_output=True, text=True, env=self.env)
            if r.returncode != 0 and "Nothing new added" not in r.stdout + r.stderr:
                raise ClusterError(f"{' '.join(cmd)} failed: {r.stdout}{r.stderr}")

    def _ok(self, cmd: list[str], needle: str) -> bool:
        r = subprocess.run(cmd, capture_output=True, text=True, env=self.env)
        return r.returncode == 0 and needle in r.stdout

    # ---- use ---------------------------------------------------------------------------

    def sacct(self, *args: str) -> str:
        """`sacct` against this cluster's database; raises with its message if it fails."""
        r = subprocess.run(["sacct", *args], capture_output=True, text=True, env=self.env)
        if r.returncode != 0:
            raise ClusterError(f"sacct {' '.join(args)} failed: {r.stderr}")
        return r.stdout

    def wait_accounted(self, timeout: float = 60, job_ids: set[int] | None = None) -> None:
        """Wait until the queue is empty and slurmdbd has every job's final state (it is
        written asynchronously, a moment after the controller knows). job_ids: jobs that must
        be in the accounting too; slurmdbd may not have recorded the last one at all yet when
        the queue is already empty."""
        busy = {"PENDING", "RUNNING", "COMPLETING", "CONFIGURING", "SUSPENDED", "RESIZING"}

        def settled() -> bool:
            q = subprocess.run(["squeue", "-h", "-o", "%i"], capture_output=True, text=True, env=self.env)
            rows = [line.split("|") for line in self.sacct("-X", "-n", "-P", "-o", "JobIDRaw,State").splitlines()
                    if line]
            states = {r[1].split()[0] for r in rows if len(r) == 2 and r[1]}
            known = {int(r[0]) for r in rows if r[0].isdigit()}
            return (q.returncode == 0 and not q.stdout.strip() and not (states & busy)
                    and (job_ids is None or job_ids <= known))

        _wait_for("final job states in slurmdbd", settled, timeout, self.root / "log" / "slurmdbd.log")

    # ---- stop --------------------------------------------------------------------------

    def stop(self) -> None:
        if self._stopped:
            return
        self._stopped = True
        running = {n for n, p in self.procs if p.poll() is None}
        if {"slurmctld", "slurmd"} <= running:
            subprocess.run(["scancel", "--full", "--user", self.env["USER"]], env=self.env,
                           capture_output=True)
            # Wait for the jobs to leave so their slurmstepd processes end with them.
            deadline = time.monotonic() + 30
            while time.monotonic() < deadline:
                r = subprocess.run(["squeue", "-h", "-o", "%i"], capture_output=True, text=True,
                                   env=self.env)
                if r.returncode != 0 or not r.stdout.strip():
                    break
                time.sleep(0.5)
        for name, p in reversed(self.procs):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait(timeout=10)
        if not self.keep:
            shutil.rmtree(self.root, ignore_errors=True)


def main(argv: list[str]) -> int:
    keep = False
    if argv and argv[0] == "--keep":
        keep, argv = True, argv[1:]
    if argv and argv[0] == "--":
        argv = argv[1:]
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    with LocalSlurm(keep=keep) as cluster:
        print(f"localcluster: SLURM_CONF={cluster.conf}", file=sys.stderr)
        return subprocess.call(argv, env=cluster.env)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
