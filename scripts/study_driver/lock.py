"""One invocation of a study at a time: <Output directory>/study.lock is
held (flock) for the whole run; a second invocation of the same study is
refused with the first one's process, host and start time. The lock goes
with the process that holds it, so a killed driver leaves none behind."""
import fcntl
import json
import os
import socket
import time

from .errors import StudyError


class StudyLock:
    def __init__(self, output):
        self.path = os.path.join(output, "study.lock")
        self.fd = None

    def __enter__(self):
        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            try:
                holder = json.loads(os.pread(fd, 4096, 0).decode() or "{}")
            except ValueError:
                holder = {}
            os.close(fd)
            raise StudyError(
                f"this study is already running (process {holder.get('pid')} "
                f"on {holder.get('host')}, since {holder.get('since')}): "
                f"{self.path} is locked; wait for it to end or stop it "
                "(Ctrl-C) before running the study again")
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(dict(
            pid=os.getpid(), host=socket.gethostname(),
            since=time.strftime("%Y-%m-%d %H:%M:%S"))).encode(), 0)
        self.fd = fd
        return self

    def __exit__(self, *exc):
        os.close(self.fd)
        self.fd = None
