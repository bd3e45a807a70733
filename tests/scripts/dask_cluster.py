"""A real Dask cluster on this machine for the study driver's tests: one
dask-scheduler and dask-worker processes, every port on 127.0.0.1, each
process in its own session so the test can stop them. Bounded in time:
every wait has a timeout, the workers leave when the scheduler has been
gone for 60 s, the scheduler when it has been idle for 15 min, and the
context manager stops them all (SIGTERM, then SIGKILL) at the end."""
import json
import os
import signal
import subprocess
import sys
import time

START_TIMEOUT_S = 120


class DaskCluster:
    """with DaskCluster(root, cores=[1, 1]) as c: c.scheduler_file ..."""

    def __init__(self, root, cores=(1, 1)):
        self.root = root
        self.cores = list(cores)
        self.scheduler_file = os.path.join(root, "scheduler.json")
        self.procs = []

    def _start(self, name, args):
        log = open(os.path.join(self.root, name + ".log"), "w")
        p = subprocess.Popen([sys.executable, "-m", *args], stdout=log,
                             stderr=subprocess.STDOUT, start_new_session=True,
                             cwd=self.root)
        self.procs.append(p)
        return p

    def __enter__(self):
        os.makedirs(self.root, exist_ok=True)
        try:
            self._start("scheduler", [
                "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                "--port", "0", "--no-dashboard", "--idle-timeout", "900",
                "--scheduler-file", self.scheduler_file])
            deadline = time.time() + START_TIMEOUT_S
            while not os.path.exists(self.scheduler_file):
                if time.time() > deadline or self.procs[0].poll() is not None:
                    raise RuntimeError("dask-scheduler did not start")
                time.sleep(0.2)
            for i, n in enumerate(self.cores):
                self._start(f"worker{i}", [
                    "distributed.cli.dask_worker", "--scheduler-file",
                    self.scheduler_file, "--host", "127.0.0.1", "--nthreads",
                    str(n), "--resources", f"cores={n}", "--name",
                    f"worker{i}", "--no-dashboard", "--death-timeout", "60",
                    "--local-directory", os.path.join(self.root, f"w{i}")])
            self.wait_for_workers(len(self.cores))
        except BaseException:
            self.__exit__()
            raise
        print(f"dask cluster: scheduler {self.address()}, "
              f"{len(self.cores)} workers with {self.cores} cores", flush=True)
        return self

    def address(self):
        with open(self.scheduler_file) as f:
            return json.load(f)["address"]

    def client(self):
        from distributed import Client
        return Client(scheduler_file=self.scheduler_file, timeout=30,
                      set_as_default=False)

    def wait_for_workers(self, n):
        with self.client() as c:
            c.wait_for_workers(n, timeout=START_TIMEOUT_S)

    def n_tasks(self):
        """Tasks the scheduler still holds (none once a study is over)."""
        with self.client() as c:
            return c.run_on_scheduler(lambda dask_scheduler:
                                      len(dask_scheduler.tasks))

    def __exit__(self, *exc):
        for p in reversed(self.procs):
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        deadline = time.time() + 20
        for p in self.procs:
            try:
                p.wait(timeout=max(0.1, deadline - time.time()))
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        self.procs = []
