#!/usr/bin/python3
"""Unit test: Ctrl-C stops a whole study (on the default local cluster),
and a rerun resumes it.

Six cases of 3 s on two workers; once two have started, SIGINT goes to the
driver's whole process group, as a Ctrl-C at the terminal does. Then:
- the driver exits 4 within 60 s, and no process of its group is left
  15 s later;
- the two running cases got SIGTERM, wrote their checkpoint and exited 4;
- the four queued cases never started;
- results.csv lists the two interrupted cases;
- a rerun resumes the two from their checkpoints, runs the other four, and
  every case ends once with the verdict of the known boundary.
Last, a study interrupted the same way and then edited (another run time)
runs all its cases from the start: no case resumes a checkpoint of another
input (the stand-in would refuse it with exit 2)."""
import csv
import os
import time

from fake_study import (GRID, Work, alive, check, group_alive, interrupt,
                        run, runs, start, wait_for)

STUDY = GRID.replace("10, 20, 30, 40", "10, 40").replace(
    "0, 40, 80, 120", "0, 40, 80") + \
    "subsection Fixed\n  set Fake/Run time = RUN\nend\n"


def interrupted_run(w, name):
    path = w.study(STUDY.replace("RUN", "3"), name)
    out = w.out(name)
    proc = start(path, "--jobs", "2")
    wait_for(lambda: sum(k == "start" for k, *_ in runs(out)) >= 2, 120,
             "two cases started")
    time.sleep(0.5)
    t0 = time.time()
    interrupt(proc)
    rc = proc.wait(timeout=60)
    print(open(path + ".log").read())
    check(rc == 4, f"the driver exited {rc} (4: interrupted) "
          f"{time.time() - t0:.1f} s after Ctrl-C")
    # The local cluster's processes end with the driver (they watch it).
    deadline = time.time() + 15
    while group_alive(proc.pid) and time.time() < deadline:
        time.sleep(0.2)
    left = [open(f"/proc/{p}/cmdline").read().replace("\0", " ")
            for p in group_alive(proc.pid)]
    check(not left, f"no process of the driver's group is left {left}")
    return path, out


with Work("slump_study_interrupt_") as w:
    path, out = interrupted_run(w, "stop")
    log = runs(out)
    started = [(h, b) for k, h, b, _ in log if k == "start"]
    stopped = {(h, b): int(x["at"]) for k, h, b, x in log
               if k == "interrupted"}
    check(len(started) == 2 and set(stopped) == set(started) and
          all(s > 0 for s in stopped.values()),
          f"the 2 running cases checkpointed at steps {list(stopped.values())}"
          " and exited, the 4 queued ones never started")
    check(not any(alive(int(x["pid"])) for k, _, _, x in log),
          "no solver is left running")
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    check(sorted(r["status"] for r in rows) == ["interrupted"] * 2,
          "results.csv lists the 2 interrupted cases")

    r = run(path, "--jobs", "2")
    log = runs(out)
    resumed = {(h, b): int(x["from"]) for k, h, b, x in log[len(started) * 2:]
               if k == "start" and (h, b) in stopped}
    check(r.returncode == 0 and resumed == stopped,
          f"the rerun resumed both from their checkpoints {resumed}")
    ends = [(h, b) for k, h, b, _ in log if k == "end"]
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    check(len(ends) == 6 == len(set(ends)) and len(rows) == 6 and
          all((r["stable"] == "True") ==
              (float(r["H0_over_d"]) < 0.45 * float(r["bond"])) for r in rows),
          "every case ended once, with the known boundary's verdict")

    path, out = interrupted_run(w, "edited")
    with open(path) as f:
        text = f.read().replace("Run time = 3", "Run time = 0.2")
    with open(path, "w") as f:
        f.write(text)
    n = len(runs(out))
    r = run(path, "--jobs", "2")
    new = [x for k, _, _, x in runs(out)[n:] if k == "start"]
    check(r.returncode == 0 and len(new) == 6 and
          all(x["from"] == "0" for x in new),
          "after an edit, the 6 cases ran from the start")
print("study interrupt: all checks passed")
