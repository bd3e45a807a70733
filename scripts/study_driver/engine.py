"""The distributed engine a study runs its cases on: Dask.

By default the driver starts a LocalCluster of single-threaded worker
processes, one per `Cores per case` cores of this machine (one per core for
serial cases); with --scheduler ADDRESS or --scheduler-file FILE it joins an
existing Dask scheduler, whose workers declare their cores as the resource
`cores` (dask-worker --resources cores=N). Every case is one task that asks
for `Cores per case` of that resource, so a worker never runs more ranks
than it has cores.

The engine submits at most `Jobs` cases at a time (all of them when Jobs is
0), reports each case when it starts (a worker event) and when it ends, and
stops the study on request: queued cases are cancelled, running ones are
told to stop (a Dask Event: their solver checkpoints and exits 4) and
awaited. A worker that dies has its case re-run by the scheduler on
another worker (up to distributed.scheduler.allowed-failures times)."""
import collections
import os
import queue
import signal
import tempfile
import time
import uuid

from .errors import StudyError

HEARTBEAT_S = 60.0        # a progress line at least this often
WORKER_WAIT_S = 300.0     # how long to wait for an external cluster's workers


def import_dask():
    try:
        import distributed  # noqa: F401
        return distributed
    except ImportError as e:
        raise StudyError(
            "the study driver needs Dask (python3-distributed) to run its "
            f"cases ({e}): install it with `apt-get install "
            "python3-distributed python3-dask` (bash scripts/setup.sh build "
            "does)")


def local_cores():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


class Engine:
    """A Dask client (and the LocalCluster it started, if any) running one
    study's cases."""

    def __init__(self, study, progress, scheduler=None, scheduler_file=None,
                 wait_for_workers=WORKER_WAIT_S):
        self.distributed = import_dask()
        self.study, self.progress = study, progress
        self.cores = study.cores_per_case
        self.cluster = None
        self.client = self._connect(scheduler, scheduler_file)
        try:
            self.capacity = self._check_workers(wait_for_workers)
            self._register_task_code()
            tag = uuid.uuid4().hex[:12]
            self.topic = f"slump-study-{tag}"
            self.stop_event_name = f"slump-study-stop-{tag}"
            self.stop_event = self.distributed.Event(self.stop_event_name,
                                                     client=self.client)
            self.started = queue.SimpleQueue()
            self.client.subscribe_topic(self.topic, self._on_event)
        except BaseException:
            self.close()
            raise
        self.limit = study.jobs or None
        self.pending = collections.deque()   # (tag, spec) not yet submitted
        self.inflight = {}                   # future -> (tag, spec)
        self.ended = queue.SimpleQueue()     # futures, as they end
        self.last_line = time.time()

    # ------------------------------------------------------------ set-up
    def _connect(self, scheduler, scheduler_file):
        d = self.distributed
        if scheduler or scheduler_file:
            where = scheduler or f"the scheduler file {scheduler_file}"
            if scheduler_file and not os.path.exists(scheduler_file):
                raise StudyError(f"--scheduler-file {scheduler_file}: no such "
                                 "file (start dask-scheduler --scheduler-file "
                                 "FILE first)")
            try:
                client = d.Client(scheduler, scheduler_file=scheduler_file,
                                  timeout=30)
            except (OSError, TimeoutError) as e:
                raise StudyError(f"cannot reach the Dask scheduler at "
                                 f"{where}: {e}")
            self.description = f"the scheduler at {client.scheduler.address}"
            return client
        n = self.study.jobs or max(1, local_cores() // self.cores)
        import dask
        import logging
        # The workers ignore SIGINT (they inherit it): a Ctrl-C at the
        # terminal reaches the driver, which stops the cases in order.
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
        try:
            with dask.config.set({"temporary-directory":
                                  tempfile.gettempdir()}):
                self.cluster = d.LocalCluster(
                    n_workers=n, threads_per_worker=1, processes=True,
                    resources={"cores": self.cores}, host="127.0.0.1",
                    dashboard_address=None, memory_limit=0,
                    silence_logs=logging.ERROR)
            client = d.Client(self.cluster)
        finally:
            signal.signal(signal.SIGINT, old)
        self.description = (f"a local cluster of {n} worker"
                            f"{'s' if n > 1 else ''} x {self.cores} core"
                            f"{'s' if self.cores > 1 else ''}")
        return client

    def _check_workers(self, wait_s):
        """The number of cases the workers can run at once."""
        if self.cluster is None and not self.workers():
            self.progress.say(f"waiting up to {wait_s:g} s for workers to "
                              f"join {self.description}")
            try:
                self.client.wait_for_workers(1, timeout=wait_s)
            except (TimeoutError, self.distributed.TimeoutError):
                raise StudyError(f"no worker joined {self.description} "
                                 f"within {wait_s:g} s")
        workers = self.client.scheduler_info()["workers"]
        capacity, declared = 0, []
        for w in workers.values():
            cores = w.get("resources", {}).get("cores", 0)
            declared.append(f"{cores:g}")
            capacity += min(w.get("nthreads", 1), int(cores // self.cores))
        if capacity == 0:
            raise StudyError(
                f"no worker of {self.description} declares {self.cores} "
                f"core{'s' if self.cores > 1 else ''} (the resource 'cores' "
                f"of its {len(workers)} workers: {', '.join(declared)}): "
                "start the workers with dask-worker --nthreads N --resources "
                f"cores=N (N >= Study/Cores per case = {self.cores})")
        return capacity

    def _register_task_code(self):
        """Ship the task's code with it, so a worker needs Dask and the
        solver but not this repository on its Python path."""
        import cloudpickle
        from . import case_record, case_task
        for module in (case_task, case_record):
            cloudpickle.register_pickle_by_value(module)

    # ------------------------------------------------------------ running
    def _on_event(self, event):
        _, message = event
        self.started.put(message.get("case"))

    def drain_events(self):
        """Pass the cases that started to the progress counters."""
        while True:
            try:
                name = self.started.get_nowait()
            except queue.Empty:
                return
            self.progress.started(name)

    def submit(self, tag, spec):
        """Queue one case (spec from launch.case_spec, without the engine's
        event names: they are filled in here)."""
        spec = dict(spec, stop_event=self.stop_event_name, topic=self.topic)
        self.pending.append((tag, spec))
        self.progress.queue()
        self._top_up()

    def _top_up(self):
        from . import case_task
        while self.pending and (self.limit is None
                                or len(self.inflight) < self.limit):
            tag, spec = self.pending.popleft()
            future = self.client.submit(
                case_task.run_case, spec, key=f"case-{spec['name']}-"
                f"{spec['fingerprint'][:8]}-{self.topic[-12:]}",
                resources={"cores": self.cores}, pure=False)
            self.inflight[future] = (tag, spec)
            future.add_done_callback(self.ended.put)

    def map_checks(self, specs):
        """case_task.check_case of every spec on the workers (one core
        each); their answers in order."""
        from . import case_task
        futures = [self.client.submit(case_task.check_case, s, pure=False,
                                      resources={"cores": 1}) for s in specs]
        try:
            return self.client.gather(futures)
        finally:
            self.client.cancel(futures)

    def outstanding(self):
        return len(self.inflight) + len(self.pending)

    def _row(self, future, spec):
        try:
            return future.result()
        except Exception as e:  # the task raised, or its workers died
            row = dict(spec["overrides"])
            row.update(status="failed", exit_code="",
                       error=f"{type(e).__name__}: {e}",
                       case_dir=spec["directory"])
            return row

    def next_result(self, deadline=None):
        """Block until a case ends; return (tag, row), or None when no case
        is left (or the deadline, a time.time(), has passed)."""
        while self.inflight and (deadline is None or time.time() < deadline):
            self.drain_events()
            try:
                future = self.ended.get(timeout=1.0)
            except queue.Empty:
                if deadline is not None and not self.workers():
                    return None     # stopping, and no worker is left
                if time.time() - self.last_line > HEARTBEAT_S:
                    self.print_line()
                continue
            if future not in self.inflight:
                continue            # cancelled
            tag, spec = self.inflight.pop(future)
            row = self._row(future, spec)
            self.drain_events()
            self.progress.finished(spec["name"], row)
            self._top_up()
            return tag, row
        return None

    def status_line(self):
        self.drain_events()
        self.last_line = time.time()
        return self.progress.line()

    def workers(self):
        try:
            return self.client.scheduler_info()["workers"]
        except Exception:  # the scheduler is gone too
            return {}

    def print_line(self):
        self.progress.say(self.status_line())

    def stop(self, grace_s):
        """Stop the study: no queued case starts, the running ones
        checkpoint and end. Return the (tag, row) of the cases that ended
        meanwhile."""
        self.stop_event.set()
        never = len(self.pending)
        self.pending.clear()
        self.drain_events()
        running = set(self.progress.running)
        queued = [f for f, (_, spec) in self.inflight.items()
                  if spec["name"] not in running]
        if queued:
            self.client.cancel(queued)
            for f in queued:
                del self.inflight[f]
        self.progress.queued = 0
        self.progress.future = 0
        never += len(queued)
        self.progress.say(f"stopping: {never} queued case"
                          f"{'s' if never != 1 else ''} cancelled, "
                          f"waiting for {len(self.inflight)} running to "
                          "checkpoint")
        ended = []
        deadline = time.time() + grace_s
        while True:
            r = self.next_result(deadline)
            if r is None:
                return ended
            ended.append(r)

    def close(self):
        try:
            self.client.close()
        finally:
            if self.cluster is not None:
                self.cluster.close()
