#!/usr/bin/python3
"""Unit test: a study reuses a finished case only if the fully expanded
input it would run, and the executable, are those its result came from.

A grid of 4 cases on the stand-in solver is run, then run again after:
- a comment added to the base file (the input is the same): 4 reused;
- an entry of a file the base includes changed: 4 run again, the message
  naming the entry and both values;
- the base file changed back: 4 run again (the results of the changed
  input are not taken for the original one);
- the executable changed (a copy with one more line): 4 run again;
- a summary.json edited after its run: not taken (its SHA-256 is not the
  one recorded).
(That a rerun does not resume another input's checkpoint is checked by
test_study_interrupt.py.)"""
import json
import os
import shutil

from fake_study import FAKE, GRID, Work, check, run, runs


def starts(out):
    return sum(k == "start" for k, *_ in runs(out))


with Work("slump_study_reuse_") as w:
    # A base that includes a second file (found next to it).
    base = os.path.join(w.root, "base.prm")
    common = os.path.join(w.root, "common.prm")
    with open(common, "w") as f:
        f.write("subsection Fake\n  set Run time = 0\nend\n")
    with open(base, "w") as f:
        f.write("include common.prm\nsubsection Output\n  set Output "
                "directory = out\nend\n")
    fake = os.path.join(w.root, "solver.py")
    shutil.copy(FAKE, fake)
    grid = GRID.replace("10, 20, 30, 40", "10, 40").replace(
        "0, 40, 80, 120", "0, 80")
    study = w.study(grid, "reuse", fake=fake, base=base)
    out = w.out("reuse")

    r = run(study, "--jobs", "2")
    check(r.returncode == 0 and starts(out) == 4, "first run: 4 cases ran")

    with open(base, "a") as f:
        f.write("# a comment changes nothing that runs\n")
    r = run(study, "--jobs", "2")
    check(r.returncode == 0 and starts(out) == 4 and
          r.stdout.count("reused:") == 4, "comment in the base: 4 reused")

    with open(common, "w") as f:
        f.write("subsection Fake\n  set Run time = 0.1\nend\n")
    r = run(study, "--jobs", "2")
    check(r.returncode == 0 and starts(out) == 8,
          "included entry changed: 4 cases ran again")
    check("4 cases run again: the input changed (Fake/Run time: 0 -> 0.1)"
          in r.stdout, "and the driver said which entry changed")

    with open(common, "w") as f:
        f.write("subsection Fake\n  set Run time = 0\nend\n")
    r = run(study, "--jobs", "2")
    check(r.returncode == 0 and starts(out) == 12,
          "changed back: 4 ran again (no result of another input reused)")

    with open(fake, "a") as f:
        f.write("# another build of the solver\n")
    r = run(study, "--jobs", "2")
    check(r.returncode == 0 and starts(out) == 16 and
          "the executable changed" in r.stdout,
          "executable changed: 4 ran again")

    # A summary that is not the one recorded is not a result.
    case = sorted(d for d in os.listdir(os.path.join(out, "cases")))[0]
    summary = os.path.join(out, "cases", case, "summary.json")
    data = json.load(open(summary))
    data["stable"] = not data["stable"]
    json.dump(data, open(summary, "w"))
    r = run(study, "--jobs", "2")
    check(r.returncode == 0 and starts(out) == 17 and
          r.stdout.count("reused:") == 3,
          "a summary.json edited after its run is not reused (1 rerun)")
print("study reuse: all checks passed")
