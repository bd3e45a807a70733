"""Shared by the study driver's tests: studies of the stand-in solver
(fake_solver.py, boundary H0/d = 0.45 Bond) written into a temporary
directory, run through scripts/slump_study.py, and the solver's runs.log
read back."""
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = os.path.join(HERE, "..", "..", "scripts")
DRIVER = os.path.join(SCRIPTS, "slump_study.py")
FAKE = os.path.join(HERE, "fake_solver.py")
BASE = os.path.join(HERE, "base.prm")

GRID = """
subsection Study
  set Executable = FAKE
  set Base parameter file = BASE
  set Output directory = OUT
end
subsection Grid
  set Column/Height over diameter = 10, 20, 30, 40
  set Cohesion/Bond number = 0, 40, 80, 120
end
"""


def check(condition, message):
    """Assert with a message, and print what was checked."""
    if not condition:
        print(f"FAILED: {message}", flush=True)
        sys.exit(1)
    print(f"ok: {message}", flush=True)


class Work:
    """A temporary directory of studies, removed at the end."""

    def __init__(self, prefix):
        self.root = tempfile.mkdtemp(prefix=prefix)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        shutil.rmtree(self.root, ignore_errors=True)

    def out(self, name):
        return os.path.join(self.root, name)

    def study(self, text, name, fake=FAKE, base=BASE):
        """Write study <name>.prm (BASE, FAKE, OUT substituted)."""
        path = os.path.join(self.root, name + ".prm")
        with open(path, "w") as f:
            f.write(text.replace("BASE", base).replace("FAKE", fake)
                    .replace("OUT", self.out(name)))
        return path


def run(path, *args, timeout=300):
    r = subprocess.run([sys.executable, DRIVER, path, *args],
                       capture_output=True, text=True, timeout=timeout)
    print(f"$ slump_study.py {os.path.basename(path)} {' '.join(args)}: "
          f"exit {r.returncode}", flush=True)
    return r


def start(path, *args):
    """Start the driver in its own process group (as a terminal's
    foreground job), its output to <path>.log."""
    log = open(path + ".log", "w")
    return subprocess.Popen([sys.executable, DRIVER, path, *args],
                            stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


def interrupt(proc):
    """Ctrl-C at the terminal: SIGINT to the whole foreground group."""
    os.killpg(proc.pid, signal.SIGINT)


def runs(out):
    """The lines of the fake solver's runs.log as (kind, H0/d, Bond, {key:
    value})."""
    path = os.path.join(out, "runs.log")
    if not os.path.exists(path):
        return []
    lines = []
    for line in open(path).read().splitlines():
        kind, h, b, *rest = line.split()
        lines.append((kind, float(h), float(b),
                      dict(x.split("=", 1) for x in rest)))
    return lines


def wait_for(condition, timeout, what):
    deadline = time.time() + timeout
    while time.time() < deadline:
        if condition():
            return
        time.sleep(0.1)
    check(False, f"{what} within {timeout} s")


def alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:   # a zombie is not alive
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except OSError:
        return False


def group_alive(pgid):
    """The live (not zombie) processes of a process group."""
    pids = []
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat") as f:
                fields = f.read().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[2]) == pgid and fields[0] != "Z":
            pids.append(int(name))
    return pids
