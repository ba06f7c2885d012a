"""parallel: GNU parallel over the job ids, on this machine or (--sshloginfile) on several hosts.

Multi-host runs need the sweep folder, the cache and the swicp binaries at the same paths on every
host (a shared file system), because each worker writes its results into the sweep folder.
"""
import os
import shlex
import shutil
import subprocess

from .. import tools
from ..errors import SweepError
from ..fileio import write_text_atomic


def run(sweep, job_ids, options):
    if shutil.which("parallel") is None:
        raise SweepError("GNU parallel not found on PATH (Debian package 'parallel')")
    ids_file = os.path.join(sweep, "parallel", "pending.txt")
    write_text_atomic(ids_file, "".join(i + "\n" for i in job_ids))
    worker = " ".join(shlex.quote(word) for word in tools.self_command() + ["run-job", sweep]) + " {}"
    command = ["parallel", "--will-cite", "--jobs", str(options.jobs),
               "--joblog", os.path.join(sweep, "parallel", "joblog.tsv")]
    if options.sshloginfile:
        command += ["--sshloginfile", options.sshloginfile]
    command += [worker, "::::", ids_file]
    # parallel's exit code counts failed jobs; the markers say which, so it is not an error here.
    subprocess.run(command, stdout=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
