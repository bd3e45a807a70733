#!/usr/bin/python3
"""Unit test of the study driver's refusals and failure reports, on the
stand-in solver:
- a case that fails the solver's --validate refuses the whole study before
  anything runs (exit 2, naming the case and the solver's file:line
  message), and the results of the previous invocation stay as they were;
- a second invocation of a running study is refused (exit 2, naming the
  lock and the first invocation's process), and the first one finishes;
- an unknown Executable is named with its file:line, without a traceback;
- a case that diverges (exit 3) is reported with its exit code and message
  in results.csv, the other cases finish, and the study exits 1;
- without Dask the driver says what to install (exit 2);
- --help runs and its examples name study files that exist."""
import csv
import os
import re
import subprocess
import sys
import time

from fake_study import (DRIVER, GRID, Work, check, run, runs, start,
                        wait_for)

with Work("slump_study_safety_") as w:
    small = GRID.replace("10, 20, 30, 40", "10, 40").replace(
        "0, 40, 80, 120", "0, 80")
    path = w.study(small, "safe")
    out = w.out("safe")
    r = run(path, "--jobs", "2")
    check(r.returncode == 0, "a 4-case study ran")
    before = open(os.path.join(out, "results.csv")).read()

    # --validate refuses a bad case; nothing runs, nothing is lost.
    bad = small.replace("10, 40", "10, -1, 40")
    r = run(w.study(bad, "safe"), "--jobs", "2")
    check(r.returncode == 2 and "2 cases (of 2 to run) fail" in r.stderr and
          "Height over diameter = -1 must be > 0" in r.stderr and
          "case.prm:" in r.stderr and "Traceback" not in r.stderr,
          "a case failing --validate refuses the study:\n" + r.stderr)
    check(sum(k == "start" for k, *_ in runs(out)) == 4 and
          open(os.path.join(out, "results.csv")).read() == before and
          not os.path.exists(os.path.join(out, ".validate")),
          "nothing ran and results.csv is unchanged")

    # A second invocation while the first runs.
    slow = small + "subsection Fixed\n  set Fake/Run time = 2\nend\n"
    path = w.study(slow, "locked")
    first = start(path, "--jobs", "2")
    wait_for(lambda: runs(w.out("locked")), 120, "the first invocation ran a "
             "case")
    r = run(path, "--jobs", "2")
    check(r.returncode == 2 and "already running" in r.stderr and
          f"process {first.pid}" in r.stderr and "study.lock" in r.stderr,
          "a second invocation is refused: " + r.stderr.strip())
    check(first.wait(timeout=300) == 0 and
          sum(k == "end" for k, *_ in runs(w.out("locked"))) == 4,
          "the first invocation finished its 4 cases, each once")

    # An unknown executable.
    r = run(w.study(small.replace("FAKE", "slump-dme"), "unknown"))
    check(r.returncode == 2 and re.search(
        r"unknown\.prm:3: Study/Executable = slump-dme: not one of slump's "
        r"executables", r.stderr) and "Traceback" not in r.stderr,
        "unknown Executable: " + r.stderr.strip())

    # A diverging case among others.
    failing = small.replace("0, 80", "0, 80\n  set Fake/Exit code = 0, 3")
    r = run(w.study(failing, "failing"), "--jobs", "2")
    rows = list(csv.DictReader(open(os.path.join(w.out("failing"),
                                                 "results.csv"))))
    bad = [x for x in rows if x["status"] == "failed"]
    check(r.returncode == 1 and len(rows) == 8 and len(bad) == 4 and
          all(x["exit_code"] == "3" and "divergence at step 3" in x["error"]
              for x in bad) and
          all("stable" in x and x["stable"] for x in rows
              if x["status"] == "ran"),
          "4 diverging cases reported with exit 3 and the message, the "
          "other 4 finished, exit 1")
    check("failed: " in r.stdout and "(exit 3): fake-solver: error: "
          "divergence at step 3" in r.stdout, "and printed as they failed")

    # No Dask: a module that cannot be imported stands in for it.
    fake_site = os.path.join(w.root, "no_dask")
    os.makedirs(os.path.join(fake_site, "distributed"))
    with open(os.path.join(fake_site, "distributed", "__init__.py"), "w") as f:
        f.write("raise ImportError('No module named distributed')\n")
    env = dict(os.environ, PYTHONPATH=fake_site)
    r = subprocess.run([sys.executable, DRIVER, w.study(small, "nodask")],
                       capture_output=True, text=True, env=env, timeout=120)
    check(r.returncode == 2 and "needs Dask (python3-distributed)" in r.stderr
          and "apt-get install python3-distributed" in r.stderr,
          "without Dask: " + r.stderr.strip())

# --help and its examples.
t0 = time.time()
r = subprocess.run([sys.executable, DRIVER, "--help"], capture_output=True,
                   text=True, timeout=60)
repo = os.path.join(os.path.dirname(DRIVER), "..")
named = re.findall(r"scripts/slump_study\.py (\S+\.prm)", r.stdout)
check(r.returncode == 0 and named and
      all(os.path.isfile(os.path.join(repo, p)) for p in named),
      f"--help runs and its examples name existing files: "
      f"{sorted(set(named))}")
print("study safety: all checks passed")
