"""A one-node Slurm (munged, slurmctld, slurmd) on localhost under a temporary folder, for the tests.

Everything lives in that folder (config, key, state, logs, pid files) and uses its own ports, so it
neither needs nor touches /etc/slurm or /etc/munge. The daemons are stopped by their pids.
"""
import os
import shutil
import signal
import socket
import subprocess
import time

BINARIES = ("munged", "slurmctld", "slurmd", "sbatch", "sinfo")


def why_not_startable():
    """A reason the cluster cannot be started here, or None."""
    if os.geteuid() != 0:
        return "not root (slurmd and munged as the munge user need root)"
    missing = [b for b in BINARIES if shutil.which(b) is None and not os.path.exists(f"/usr/sbin/{b}")]
    if missing:
        return f"{', '.join(missing)} not installed (apt-get install slurm-wlm munge)"
    try:
        subprocess.run(["id", "munge"], check=True, capture_output=True)
    except subprocess.CalledProcessError:
        return "no 'munge' user (the munge package creates it)"
    return None


def _binary(name):
    return shutil.which(name) or f"/usr/sbin/{name}"


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class SlurmCluster:
    def __init__(self, folder):
        self.folder = folder
        self.host = socket.gethostname().split(".")[0]
        self.munge_dir = os.path.join(folder, "munge")
        self.conf = os.path.join(folder, "slurm.conf")
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        self.pid_files = [os.path.join(folder, "slurmd.pid"), os.path.join(folder, "slurmctld.pid"),
                          os.path.join(self.munge_dir, "munged.pid")]

    def start(self, timeout=40):
        self._start_munge()
        self._write_conf()
        for daemon in ("slurmctld", "slurmd"):
            subprocess.run([_binary(daemon), "-f", self.conf], env=self.env, check=True, capture_output=True)
        deadline = time.time() + timeout
        while time.time() < deadline:
            state = subprocess.run(["sinfo", "-h", "-o", "%t"], env=self.env, capture_output=True, text=True)
            if state.stdout.strip() == "idle":
                return
            time.sleep(0.5)
        raise RuntimeError(f"node not idle after {timeout} s; logs: {self.log_tail()}")

    def _start_munge(self):
        os.makedirs(self.munge_dir)
        os.chmod(self.munge_dir, 0o755)  # munged: the socket folder must be searchable by all
        key = os.path.join(self.munge_dir, "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o400)
        subprocess.run(["chown", "-R", "munge:munge", self.munge_dir], check=True)
        os.chmod(self.folder, 0o755)  # munged refuses a socket folder reachable through a writable parent
        subprocess.run(["runuser", "-u", "munge", "--", _binary("munged"), f"--key-file={key}",
                        f"--socket={self.socket}", f"--pid-file={self.pid_files[2]}",
                        f"--log-file={os.path.join(self.munge_dir, 'munged.log')}",
                        f"--seed-file={os.path.join(self.munge_dir, 'munged.seed')}"], check=True,
                       capture_output=True)

    @property
    def socket(self):
        return os.path.join(self.munge_dir, "munge.socket")

    def _write_conf(self):
        for sub in ("state", "spool"):
            os.makedirs(os.path.join(self.folder, sub))
        memory_mb = int(open("/proc/meminfo").read().split()[1]) // 1024 // 2
        lines = [
            "ClusterName=swicptest", f"SlurmctldHost={self.host}(127.0.0.1)", "SlurmUser=root",
            "AuthType=auth/munge", f"AuthInfo=socket={self.socket}",
            f"SlurmctldPort={_free_port()}", f"SlurmdPort={_free_port()}",
            "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
            "SelectType=select/cons_tres", "SelectTypeParameters=CR_Core",
            "AccountingStorageType=accounting_storage/none", "JobAcctGatherType=jobacct_gather/none",
            "ReturnToService=2", "MpiDefault=none", "SchedulerType=sched/backfill",
            f"StateSaveLocation={self.folder}/state", f"SlurmdSpoolDir={self.folder}/spool",
            f"SlurmctldPidFile={self.pid_files[1]}", f"SlurmdPidFile={self.pid_files[0]}",
            f"SlurmctldLogFile={self.folder}/slurmctld.log", f"SlurmdLogFile={self.folder}/slurmd.log",
            f"NodeName={self.host} NodeAddr=127.0.0.1 CPUs={os.cpu_count()} RealMemory={memory_mb} State=UNKNOWN",
            f"PartitionName=test Nodes={self.host} Default=YES MaxTime=INFINITE State=UP",
        ]
        with open(self.conf, "w") as f:
            f.write("\n".join(lines) + "\n")

    def log_tail(self):
        text = []
        for log in ("slurmctld.log", "slurmd.log", "munge/munged.log"):
            path = os.path.join(self.folder, log)
            if os.path.isfile(path):
                text.append(f"{log}: " + " | ".join(open(path).read().splitlines()[-3:]))
        return "; ".join(text) or "no logs"

    def stop(self):
        """Stops every daemon that wrote a pid file, slurmd first; waits until each has exited."""
        for pid_file in self.pid_files:
            try:
                pid = int(open(pid_file).read().split()[0])
            except (OSError, ValueError, IndexError):
                continue
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                continue
            for _ in range(100):
                try:
                    os.kill(pid, 0)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
            else:
                os.kill(pid, signal.SIGKILL)
