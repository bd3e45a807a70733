"""The tasks that check and run one case on a Dask worker.

check_case(spec) runs the solver's --validate on a case file written for
the check (validation.py says where), and returns None or the message.

run_case(spec) takes the case's lock, returns its result at once if the
directory already holds it (a worker that died after finishing, a second
attempt), clears a directory that holds another input's files, writes
case.prm, input.prm and case.json, runs the solver as a subprocess in the
case directory and records how it ended. The solver:
- runs in its own session, so a Ctrl-C at the terminal reaches the driver
  only, and the driver decides what stops;
- gets SIGTERM (SIGUSR1 under mpirun, which forwards only that) when the
  study is stopped (a Dask Event), when the case's Timeout passes, or when
  the worker process dies (PR_SET_PDEATHSIG): it then writes its
  checkpoint and exits 4, and the next attempt resumes;
- inherits the case's lock, so no other attempt enters the directory
  until it has exited, even if the worker that started it is gone.

The spec is a dict of plain values (see engine.case_spec); the result is
the row of results.csv: the case's swept values, its summary.json, and
status (ran, reused, failed, interrupted, not run), exit_code, error,
attempt, worker."""
import ctypes
import fcntl
import json
import os
import select
import shutil
import signal
import socket
import subprocess
import time

from . import case_record

POLL_S = 1.0            # how often a running case looks at the stop event
KILL_AFTER_S = 300.0    # SIGKILL a solver that has not exited by then
PR_SET_PDEATHSIG = 1


def _stop_signal(command):
    """The signal that makes the solver checkpoint and exit 4: SIGTERM, or
    SIGUSR1 under mpirun (Open MPI kills its ranks on SIGTERM, but forwards
    SIGUSR1 to them, and the solvers take it as SIGTERM)."""
    launcher = os.path.basename(command[0]) if command else ""
    return signal.SIGUSR1 if launcher in ("mpirun", "mpiexec") \
        else signal.SIGTERM


def _die_with_parent(parent_pid, stop_signal):
    """preexec_fn: the stop signal to the solver when the worker thread that
    started it dies (the worker process is killed), as if the study
    stopped."""
    libc = ctypes.CDLL(None, use_errno=True)

    def preexec():
        libc.prctl(PR_SET_PDEATHSIG, stop_signal)
        if os.getppid() != parent_pid:
            os._exit(4)
    return preexec


def _lock(directory, timeout):
    """Open and lock <directory>/.lock (exclusive), waiting up to timeout s
    for an earlier attempt's solver to exit."""
    fd = os.open(os.path.join(directory, case_record.LOCK),
                 os.O_RDWR | os.O_CREAT, 0o644)
    deadline = time.time() + timeout
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return fd
        except BlockingIOError:
            if time.time() > deadline:
                os.close(fd)
                return None
            time.sleep(0.2)


def _clear(directory):
    """Remove the files of another input's run (the lock file stays)."""
    for name in os.listdir(directory):
        if name == case_record.LOCK:
            continue
        path = os.path.join(directory, name)
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path)
        else:
            os.remove(path)


def _worker_name():
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return ""


def _stop_event(name):
    if not name:
        return None
    try:
        from distributed import Event
        return Event(name)
    except (ImportError, ValueError):
        return None


def _report(topic, message):
    """Tell the driver (which subscribes to topic) that a case started."""
    if not topic:
        return
    try:
        from distributed import get_worker
        get_worker().log_event(topic, message)
    except (ImportError, ValueError):
        pass


def _log_tail(path, lines=1):
    try:
        with open(path, errors="replace") as f:
            text = [t for t in f.read()[-4000:].splitlines() if t.strip()]
        return " | ".join(text[-lines:])
    except OSError:
        return ""


def _same_executable(identity):
    """The worker's file at the executable's path is the one identified
    (same size and modification time, checked by stat)."""
    try:
        st = os.stat(identity["path"])
    except OSError:
        return False
    return (st.st_size, st.st_mtime_ns) == (identity["size"],
                                           identity["mtime_ns"])


def _row(spec, status, summary=None, **values):
    """The case's row: its swept values, the summary, values, its status."""
    row = dict(spec["overrides"])
    row.update(summary or {})
    row.update(values)
    row.update(status=status, case_dir=spec["directory"])
    return row


def _prepare(spec, record):
    """Write case.prm, input.prm and a fresh or continued case.json; return
    the record."""
    directory = spec["directory"]
    if case_record.holds_other_input(directory, spec["fingerprint"]):
        _clear(directory)
        record = None
    # A summary.json here is not of the run about to start (an attempt that
    # ended before its record did): the one found after it will be.
    summary = os.path.join(directory, case_record.SUMMARY)
    if os.path.exists(summary):
        os.remove(summary)
    case_record.write_text(os.path.join(directory, "case.prm"), spec["text"])
    case_record.write_text(os.path.join(directory, "input.prm"),
                           spec["input_text"])
    if record is None or record.get("fingerprint") != spec["fingerprint"]:
        record = dict(format=case_record.FORMAT,
                      fingerprint=spec["fingerprint"], input=spec["input"],
                      executable=spec["executable"],
                      overrides=spec["overrides"], attempts=[])
    record.update(status="running", summary_sha256=None)
    return record


def _exit_watch(proc):
    """A function(timeout) -> bool that returns as soon as proc has exited
    (a pidfd: Popen.wait(timeout) would poll, up to 50 ms late)."""
    try:
        fd = os.pidfd_open(proc.pid)
    except (AttributeError, OSError):
        def exited(timeout):
            try:
                proc.wait(timeout=timeout)
                return True
            except subprocess.TimeoutExpired:
                return False
        return exited
    poller = select.poll()
    poller.register(fd, select.POLLIN)

    def exited(timeout):
        if poller.poll(timeout * 1000):
            os.close(fd)
            return True
        return False
    return exited


def _run_solver(spec, log_path, lock_fd, stop):
    """Run the solver to its end; return (exit code, why it was stopped or
    None, wall time)."""
    command = [a.replace("{prm}", "case.prm") for a in spec["command"]]
    env = dict(os.environ, **spec["environment"])
    t0 = time.time()
    stopped, deadline, killed_at = None, None, None
    if spec["timeout"]:
        deadline = t0 + spec["timeout"]
    with open(log_path, "a") as log:
        log.write(f"=== {time.strftime('%Y-%m-%d %H:%M:%S')} "
                  f"{' '.join(command)} (on {socket.gethostname()})\n")
        log.flush()
        proc = subprocess.Popen(command, cwd=spec["directory"], stdout=log,
                                stderr=subprocess.STDOUT, env=env,
                                stdin=subprocess.DEVNULL,
                                start_new_session=True, pass_fds=(lock_fd,),
                                preexec_fn=_die_with_parent(
                                    os.getpid(), _stop_signal(command)))
        exited = _exit_watch(proc)
        while True:
            if exited(POLL_S):
                rc = proc.wait()
                break
            now = time.time()
            if stopped is None:
                if deadline and now > deadline:
                    stopped = f"timeout after {spec['timeout']:g} s"
                elif stop is not None and stop.is_set():
                    stopped = "study stopped"
                if stopped:
                    proc.send_signal(_stop_signal(command))
                    killed_at = now + KILL_AFTER_S
            elif now > killed_at:
                proc.kill()
    return rc, stopped, time.time() - t0


def check_case(spec):
    """--validate one case: None if it passes, else 'exit N: message'."""
    os.makedirs(spec["directory"], exist_ok=True)
    path = os.path.join(spec["directory"], "case.prm")
    case_record.write_text(path, spec["text"])
    try:
        r = subprocess.run([spec["executable"], "--validate", path],
                           cwd=spec["directory"], capture_output=True,
                           text=True, timeout=spec["timeout"],
                           stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return f"--validate took more than {spec['timeout']:g} s"
    if r.returncode == 0:
        return None
    lines = [t for t in (r.stderr + r.stdout).splitlines() if t.strip()]
    # Name the case file where it will be, not the one checked here.
    message = (lines[-1] if lines else "").replace(path, spec["case_file"])
    return f"exit {r.returncode}: {message}"


def run_case(spec):
    """Run (or reuse) one case; return its row."""
    directory = spec["directory"]
    os.makedirs(directory, exist_ok=True)
    stop = _stop_event(spec["stop_event"])
    if stop is not None and stop.is_set():
        return _row(spec, "not run", error="study stopped before it started")
    lock_fd = _lock(directory, spec["lock_timeout"])
    if lock_fd is None:
        return _row(spec, "failed", exit_code="",
                    error=f"{directory} is locked by another process")
    try:
        summary = case_record.finished_summary(directory, spec["fingerprint"])
        if summary is not None:
            return _row(spec, "reused", summary)
        if not _same_executable(spec["executable"]):
            return _row(spec, "failed", exit_code="", error=(
                f"{spec['executable']['path']} on {socket.gethostname()} is "
                "not the executable the study identified (size or time "
                "differ)"))
        record = _prepare(spec, case_record.read(directory))
        attempt = dict(worker=_worker_name(), host=socket.gethostname(),
                       pid=os.getpid(), start=time.time())
        record["attempts"].append(attempt)
        case_record.write(directory, record)
        _report(spec["topic"], dict(case=spec["name"], state="started",
                                    worker=attempt["worker"]))
        log_path = os.path.join(directory, "log.txt")
        rc, stopped, wall = _run_solver(spec, log_path, lock_fd, stop)
        attempt.update(end=time.time(), exit_code=rc)
        summary_path = os.path.join(directory, case_record.SUMMARY)
        common = dict(exit_code=rc, attempt=len(record["attempts"]),
                      worker=attempt["worker"])
        if rc == 0 and os.path.exists(summary_path):
            try:
                with open(summary_path) as f:
                    summary = json.load(f)
            except ValueError as e:
                summary = None
                error = f"summary.json unreadable: {e}"
            if summary is not None:
                record.update(status="finished",
                              summary_sha256=case_record.file_sha256(
                                  summary_path))
                case_record.write(directory, record)
                return _row(spec, "ran", summary, **common)
        elif rc == 0:
            error = "exit 0 without summary.json"
        else:
            error = _log_tail(log_path)
        if stopped == "study stopped":
            record["status"] = "interrupted"
            case_record.write(directory, record)
            return _row(spec, "interrupted", wall_time_s=wall,
                        error=f"{stopped} (exit {rc}): {error}", **common)
        record["status"] = "failed"
        case_record.write(directory, record)
        return _row(spec, "failed", wall_time_s=wall,
                    error=f"{stopped}: {error}" if stopped else error,
                    **common)
    finally:
        os.close(lock_fd)
