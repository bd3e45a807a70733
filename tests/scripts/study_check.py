"""Shared by the check_fem_*_small.py ctest scripts: run a small study
through scripts/slump_study.py (from scratch, in the cwd) and read its
results."""
import csv
import os
import shutil
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
driver = os.path.join(here, "..", "..", "scripts", "slump_study.py")


def run_study(name, build_dir, jobs):
    """Run tests/scripts/<name>.prm into ./<name> (removed first) and return
    its rows (results.csv as dicts)."""
    shutil.rmtree(name, ignore_errors=True)
    r = subprocess.run([sys.executable, driver,
                        os.path.join(here, name + ".prm"), "--build-dir",
                        build_dir, "--jobs", str(jobs)],
                       capture_output=True, text=True)
    print(r.stdout, r.stderr, flush=True)
    check(r.returncode == 0, f"study {name} ran (exit {r.returncode})")
    return read_csv(os.path.join(name, "results.csv"))


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def check(condition, message):
    """Assert with a message, and print what was checked."""
    if not condition:
        print(f"FAILED: {message}", flush=True)
        sys.exit(1)
    print(f"ok: {message}", flush=True)
