"""Check every case before any runs: when the solver has a check-only mode
(`--validate FILE.prm` in its --help: parse, check every entry and the
geometry, exit 0 or 2 without writing output), each case file is checked
with it, and the study is refused (exit 2) if one fails, naming the case and
the solver's message.

A case is checked as it will run, with two differences that keep earlier
results intact: its output directory is a fresh one under
<Output directory>/.validate/, and so is the directory it is checked from
(at the depth of the case directories, so that relative paths in the input
mean the same)."""
import concurrent.futures
import os
import shutil
import subprocess

from . import engine
from .errors import StudyError

TIMEOUT_S = 120.0


def _check(study, case, root):
    where = os.path.join(root, "cases", case.name)
    os.makedirs(where, exist_ok=True)
    path = os.path.join(where, "case.prm")
    with open(path, "w") as f:
        f.write(case.case_text(os.path.join(where, "output")))
    try:
        r = subprocess.run([study.executable.path, "--validate", path],
                           cwd=where, capture_output=True, text=True,
                           timeout=TIMEOUT_S, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return f"--validate took more than {TIMEOUT_S:g} s"
    if r.returncode == 0:
        return None
    lines = [t for t in (r.stderr + r.stdout).splitlines() if t.strip()]
    # Name the case file where it will be, not the one checked here.
    message = (lines[-1] if lines else "").replace(path, os.path.join(
        case.directory, "case.prm"))
    return f"exit {r.returncode}: {message}"


def validate(study, cases, say):
    """Refuse the study if a case does not pass the solver's --validate."""
    if not cases or not study.executable.supports("--validate"):
        return
    root = os.path.join(study.output, ".validate")
    shutil.rmtree(root, ignore_errors=True)
    try:
        with concurrent.futures.ThreadPoolExecutor(
                engine.local_cores()) as pool:
            problems = [(c, p) for c, p in zip(cases, pool.map(
                lambda c: _check(study, c, root), cases)) if p]
    finally:
        shutil.rmtree(root, ignore_errors=True)
    say(f"{len(cases)} case{'s' if len(cases) != 1 else ''} checked with "
        f"{os.path.basename(study.executable.path)} --validate"
        + (f": {len(problems)} refused" if problems else ""))
    if problems:
        shown = "\n".join(f"  case {c.name} ({c.label()}): {p}"
                          for c, p in problems[:10])
        more = (f"\n  and {len(problems) - 10} more" if len(problems) > 10
                else "")
        raise StudyError(f"{study.path}: {len(problems)} case"
                         f"{'s' if len(problems) > 1 else ''} (of "
                         f"{len(cases)} to run) fail {study.executable.path} "
                         f"--validate; nothing was run:\n{shown}{more}")
