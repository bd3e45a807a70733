#!/usr/bin/python3
"""Validation test: a small continuum and a small discrete study run
through a real Dask cluster (dask-scheduler and two dask-worker processes on
127.0.0.1, one core each) give the results of the same studies run on the
default local cluster.

    test_study_cluster.py BUILD_DIR LOCAL_FEM_STUDY_DIR LOCAL_DEM_STUDY_DIR

The local runs are those of the tests study.fem_small
(tests/scripts/fem_study_small.prm: two continuum columns at level 4) and
dem_study_tiny (tests/dem/column/study_tiny.prm: three 8 d columns sharing
one preparation). Both solvers are deterministic for a given input and
build (serial continuum runs; the discrete runs' colour orders come from
the seeded generator), so every figure of every summary must be equal, not
close: a difference means that the cluster ran another input or another
executable. Only what measures the machine differs (compute times, contact
updates per second) and what says where a case ran; those are left out.
Both workers must have run cases."""
import csv
import json
import os
import shutil
import sys

from dask_cluster import DaskCluster
from fake_study import DRIVER, HERE, check

import subprocess

build, local_fem, local_dem = (os.path.abspath(a) for a in sys.argv[1:4])
STUDIES = [(os.path.join(HERE, "fem_study_small.prm"), local_fem),
           (os.path.join(HERE, "..", "dem", "column", "study_tiny.prm"),
            local_dem)]
# What says where a case ran; and what measures the machine: the compute
# times (*_time_s: wall_time_s, solve_time_s, ...; the simulated times are
# t_*), the rates (*_per_s) and how the second NSGS thread was scheduled
# (nsgs_thread_*: it changes the time, never the result).
WHERE = {"case_dir", "status", "attempt", "worker", "exit_code", "error"}


def machine_dependent(key):
    return (key in WHERE or key.endswith(("_time_s", "_per_s"))
            or key.startswith("nsgs_thread_"))


def rows_by_case(directory):
    rows = list(csv.DictReader(open(os.path.join(directory, "results.csv"))))
    return {os.path.basename(r["case_dir"]): r for r in rows}


work = os.path.abspath("study_cluster")
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
with DaskCluster(os.path.join(work, "dask")) as cluster:
    for study, local in STUDIES:
        r = subprocess.run([sys.executable, DRIVER, study, "--build-dir",
                            build, "--scheduler-file",
                            cluster.scheduler_file], cwd=work,
                           capture_output=True, text=True, timeout=1200)
        print(r.stdout, r.stderr, flush=True)
        name = os.path.basename(local)
        check(r.returncode == 0, f"{name} ran through the scheduler")
        there = rows_by_case(os.path.join(work, name))
        here = rows_by_case(local)
        check(sorted(there) == sorted(here) and len(here) >= 2,
              f"{name}: the same {len(here)} cases as the local run")
        for case, row in here.items():
            keys = [k for k in row if not machine_dependent(k)]
            differ = [k for k in keys if row[k] != there[case].get(k)]
            check(not differ and len(keys) > 10,
                  f"{name}/{case}: {len(keys)} figures equal to the local "
                  f"run's" + (f"; differ: {differ}" if differ else ""))
        workers = set()
        for case in there:
            record = json.load(open(os.path.join(work, name, "cases", case,
                                                 "case.json")))
            workers |= {a["worker"] for a in record["attempts"]}
        check(len(workers) == 2, f"{name}: cases ran on both workers")
print("study cluster: all checks passed")
