#!/usr/bin/python3
"""Unit test of the study driver on a real Dask cluster (dask-scheduler and
two dask-worker processes on 127.0.0.1, one core each), with the stand-in
solver:
- a worker killed (SIGKILL) while it runs a case: the scheduler re-runs
  that case once on a worker, which resumes it from the checkpoint its
  solver wrote when the worker died; the study ends with every case once in
  results.csv and in the solver's log;
- Ctrl-C of the driver: the queued cases are cancelled (they never start,
  and the scheduler holds no task of the study afterwards), the running
  ones checkpoint and exit 4, the driver exits 4, the cluster stays up;
- a study whose cases need 2 cores, on workers that have 1 each, is
  refused with a message naming the resource."""
import collections
import csv
import json
import os
import signal
import time

from dask_cluster import DaskCluster
from fake_study import (GRID, Work, alive, check, interrupt, run, runs, start,
                        wait_for)

STUDY = GRID.replace("10, 20, 30, 40", "10, 40").replace(
    "0, 40, 80, 120", "CASES") + \
    "subsection Fixed\n  set Fake/Run time = 3\nend\n"


def starts(out):
    return [(h, b) for k, h, b, _ in runs(out) if k == "start"]


with Work("slump_study_cluster_faults_") as w, \
        DaskCluster(os.path.join(w.root, "cluster")) as cluster:
    where = ["--scheduler-file", cluster.scheduler_file]

    # A worker dies while it runs a case.
    path = w.study(STUDY.replace("CASES", "0, 80"), "killed")
    out = w.out("killed")
    proc = start(path, *where)
    wait_for(lambda: len(starts(out)) >= 2, 120, "two cases started")
    victim = starts(out)[0]
    row_dir = [d for d in os.listdir(os.path.join(out, "cases"))
               if d.startswith(f"Heightoverdiameter={victim[0]:g}_"
                               f"Bondnumber={victim[1]:g}_")][0]
    record = json.load(open(os.path.join(out, "cases", row_dir, "case.json")))
    worker_pid = record["attempts"][-1]["pid"]
    time.sleep(0.5)
    os.kill(worker_pid, signal.SIGKILL)
    print(f"killed worker process {worker_pid} running case {victim}")
    rc = proc.wait(timeout=180)
    print(open(path + ".log").read())
    check(rc == 0, "the study finished (exit 0) despite the dead worker")
    count = collections.Counter(starts(out))
    ends = collections.Counter((h, b) for k, h, b, _ in runs(out)
                               if k == "end")
    check(count[victim] == 2 and all(n == 1 for c, n in count.items()
                                     if c != victim) and len(count) == 4,
          f"the dead worker's case ran twice, the 3 others once: {count}")
    resumed = [int(x["from"]) for k, h, b, x in runs(out)
               if k == "start" and (h, b) == victim]
    check(resumed[0] == 0 and resumed[1] > 0,
          f"the second attempt resumed from step {resumed[1]}")
    check(len(ends) == 4 and all(n == 1 for n in ends.values()),
          "every case ended once")
    record = json.load(open(os.path.join(out, "cases", row_dir, "case.json")))
    check(len(record["attempts"]) == 2 and record["status"] == "finished" and
          record["attempts"][0]["worker"] != record["attempts"][1]["worker"],
          "case.json records the two attempts on two workers")
    rows = list(csv.DictReader(open(os.path.join(out, "results.csv"))))
    check(len(rows) == 4 and len({r["case_dir"] for r in rows}) == 4 and
          all(r["status"] == "ran" for r in rows), "results.csv: 4 rows")
    cluster.wait_for_workers(2)        # the nanny restarted the worker

    # Ctrl-C with cases queued on the scheduler.
    path = w.study(STUDY.replace("CASES", "0, 40, 80"), "stopped")
    out = w.out("stopped")
    proc = start(path, *where)
    wait_for(lambda: len(starts(out)) >= 2, 120, "two cases started")
    time.sleep(0.5)
    interrupt(proc)
    rc = proc.wait(timeout=60)
    print(open(path + ".log").read())
    check(rc == 4, f"the driver exited {rc} (4: interrupted)")
    check("4 queued cases cancelled" in open(path + ".log").read(),
          "it cancelled the 4 queued cases")
    time.sleep(2)
    log = runs(out)
    check(len(starts(out)) == 2 and
          sum(k == "interrupted" for k, *_ in log) == 2 and
          not any(alive(int(x["pid"])) for *_, x in log),
          "only the 2 running cases started; both checkpointed and exited")
    wait_for(lambda: cluster.n_tasks() == 0, 30,
             "the scheduler holds no task of the study")
    cluster.wait_for_workers(2)

    # Cases of 2 cores on workers of 1.
    two = STUDY.replace("CASES", "0").replace(
        "end\nsubsection Grid", "  set Cores per case = 2\nend\n"
        "subsection Grid")
    r = run(w.study(two, "two_cores"), *where)
    check(r.returncode == 2 and "declares 2 cores" in r.stderr and
          "--resources cores=N" in r.stderr,
          "2-core cases on 1-core workers refused: " + r.stderr.strip())
print("study cluster faults: all checks passed")
