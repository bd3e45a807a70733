#!/usr/bin/python3
"""Dispatch overhead of the study driver (scripts/slump_study.py on Dask).

    benchmarks/study_dispatch.py table2 [--build-dir build] [--series A,B,C]
                                        [--out DIR] [--reference DRIVER]
    benchmarks/study_dispatch.py synthetic [--tasks 200] [--seconds 0.2]

table2 runs the discrete Table II studies (series A, B, C: 140 cases each
from scratch, preparations included) twice: on the driver's default local
cluster (one worker per core), and through a dask-scheduler with two
dask-worker processes on this machine (127.0.0.1, one core each); it
prints the wall time of each side by side. The overhead of each is the wall
time over the time the same cases take back to back on the same workers:
for every study, the busiest worker's summed solver time (from the attempts
each case records in case.json), summed over the studies. Target: within
3 %.

synthetic runs --tasks cases of the stand-in solver (tests/scripts/
fake_solver.py, --seconds each) through the driver on the local cluster and
through the two-worker scheduler, and the same case files back to back in
one subprocess lane per worker without Dask; it prints the fixed cost
(cluster start, validation) and the cost per case of each engine.

Every timing is printed with the load average beside it (uptime); compare
the two engines of one invocation, not invocations made under other
loads."""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DRIVER = os.path.join(REPO, "scripts", "slump_study.py")
sys.path.insert(0, os.path.join(REPO, "tests", "scripts"))
from dask_cluster import DaskCluster  # noqa: E402


def load():
    return open("/proc/loadavg").read().split()[0]


def find_study(name):
    found = glob.glob(os.path.join(REPO, "parameter_files", "**", name),
                      recursive=True)
    if not found:
        sys.exit(f"study file {name} not found under parameter_files/")
    return found[0]


def run_driver(study, cwd, args, driver=DRIVER):
    t0 = time.time()
    r = subprocess.run([sys.executable, driver, study, *args], cwd=cwd,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    wall = time.time() - t0
    with open(os.path.join(cwd, os.path.basename(study) + ".log"), "a") as f:
        f.write(r.stdout)
    if r.returncode != 0:
        print(r.stdout[-3000:])
        sys.exit(f"{os.path.basename(study)} exited {r.returncode}")
    return wall


def busiest_worker(output):
    """The largest summed solver time of one worker over a study's cases,
    and the number of cases."""
    busy, n = {}, 0
    for path in glob.glob(os.path.join(output, "cases", "*", "case.json")):
        record = json.load(open(path))
        n += 1
        for a in record.get("attempts", []):
            if "end" in a:
                key = (a["host"], a["pid"])
                busy[key] = busy.get(key, 0.) + a["end"] - a["start"]
    return max(busy.values(), default=0.), n


def study_output(study, cwd):
    for line in open(study):
        if "Output directory" in line and "set" in line:
            return os.path.join(cwd, line.split("=", 1)[1].split("#")[0]
                                .strip())
    sys.exit(f"{study}: no Output directory")


def table2(args):
    studies = [find_study(f"study_dem_series_{s.strip()}.prm")
               for s in args.series.split(",")]
    out = os.path.abspath(args.out)
    build = ["--build-dir", os.path.abspath(args.build_dir)]
    results = {}
    engines = ["local", "scheduler"] + (["reference"] if args.reference
                                        else [])
    for engine in engines:
        cwd = os.path.join(out, engine)
        shutil.rmtree(cwd, ignore_errors=True)
        os.makedirs(cwd)
        cluster = DaskCluster(os.path.join(cwd, "dask")) \
            if engine == "scheduler" else None
        where = []
        if cluster:
            cluster.__enter__()
            where = ["--scheduler-file", cluster.scheduler_file]
        try:
            walls, spans, busy, n, loads = 0., 0., 0., 0, [load()]
            for s in studies:
                if engine == "reference":
                    walls += run_driver(s, cwd, build, args.reference)
                    loads.append(load())
                    continue
                walls += run_driver(s, cwd, build + where)
                output = study_output(s, cwd)
                b, k = busiest_worker(output)
                with open(os.path.join(output, "study.json")) as f:
                    spans += json.load(f)["timings"]["cases_s"]
                busy, n = busy + b, n + k
                loads.append(load())
        finally:
            if cluster:
                cluster.__exit__()
        results[engine] = (walls, spans, busy, n, loads)
    names = "+".join(os.path.basename(s)[len("study_dem_series_"):-4]
                     for s in studies)
    print(f"\nTable II series {names}, from scratch "
          f"(load average before/after each study in brackets)")
    print(f"{'engine':<32} {'cases':>5} {'wall s':>8} {'cases s':>8} "
          f"{'back to back s':>15} {'overhead':>9} {'dispatch':>9}")
    label = {"local": "local cluster (default)",
             "scheduler": "dask-scheduler + 2 dask-workers",
             "reference": "--reference driver"}
    for engine, (wall, span, busy, n, loads) in results.items():
        if engine == "reference":
            print(f"{label[engine]:<32} {'':>5} {wall:>8.1f} {'':>8} {'':>15} "
                  f"{'':>9} {'':>9}  [{' '.join(loads)}]")
            continue
        print(f"{label[engine]:<32} {n:>5} {wall:>8.1f} {span:>8.1f} "
              f"{busy:>15.1f} {100 * (wall / busy - 1):>8.2f}% "
              f"{100 * (span / busy - 1):>8.2f}%  [{' '.join(loads)}]")
    print("(wall: the commands; cases: first case submitted to last ended; "
          "back to back: the busiest worker's summed solver time; overhead: "
          "wall over back to back; dispatch: cases over back to back, i.e. "
          "without the start (Dask, cluster, validation) and the end "
          "(results, figures))")


def synthetic(args):
    fake = os.path.join(REPO, "tests", "scripts", "fake_solver.py")
    base = os.path.join(REPO, "tests", "scripts", "base.prm")
    root = tempfile.mkdtemp(prefix="slump_dispatch_")
    heights = ", ".join(str(10 + i) for i in range(args.tasks))
    text = f"""subsection Study
  set Executable = {fake}
  set Base parameter file = {base}
  set Output directory = OUT
end
subsection Grid
  set Column/Height over diameter = {heights}
end
subsection Fixed
  set Fake/Run time = {args.seconds}
end
"""
    rows = []
    try:
        for engine in ("local", "scheduler", "local", "scheduler"):
            name = f"{engine}{len(rows)}"
            study = os.path.join(root, name + ".prm")
            with open(study, "w") as f:
                f.write(text.replace("OUT", os.path.join(root, name)))
            cluster, where = None, []
            if engine == "scheduler":
                cluster = DaskCluster(os.path.join(root, name + "_dask"))
                cluster.__enter__()
                where = ["--scheduler-file", cluster.scheduler_file]
            try:
                l0 = load()
                wall = run_driver(study, root, where)
            finally:
                if cluster:
                    cluster.__exit__()
            timings = json.load(open(os.path.join(root, name,
                                                  "study.json")))["timings"]
            rows.append((engine, wall, l0, timings))
        # The same case files back to back, one lane per worker, no Dask.
        cases = sorted(glob.glob(os.path.join(root, "local0", "cases", "*",
                                              "case.prm")))
        for c in cases:
            os.remove(os.path.join(os.path.dirname(c), "summary.json"))
        l0 = load()
        t0 = time.time()
        lanes = [cases[i::2] for i in range(2)]
        script = "\n".join(f"{fake} {c} > /dev/null" for c in lanes[0])
        other = "\n".join(f"{fake} {c} > /dev/null" for c in lanes[1])
        p = [subprocess.Popen(["bash", "-c", s]) for s in (script, other)]
        for q in p:
            q.wait()
        plain = time.time() - t0
    finally:
        shutil.rmtree(root, ignore_errors=True)
    print(f"\n{args.tasks} cases of {args.seconds} s of the stand-in solver "
          "on 2 workers (load average at the start in brackets)")
    print(f"{'engine':<30} {'wall s':>7} {'start s':>8} {'valid. s':>9} "
          f"{'cases s':>8} {'per case ms':>12}")
    print(f"{'plain subprocesses, 2 lanes':<30} {'':>7} {'':>8} {'':>9} "
          f"{plain:>8.2f} {0:>12.1f}  [{l0}]")
    for engine, wall, l, t in rows:
        per_case = 1000 * (t["cases_s"] - plain) * 2 / args.tasks
        print(f"{engine:<30} {wall:>7.2f} {t['engine_start_s']:>8.2f} "
              f"{t['validation_s']:>9.2f} {t['cases_s']:>8.2f} "
              f"{per_case:>12.1f}  [{l}]")
    print("(wall: the whole command; start: importing Dask and starting or "
          "joining the cluster; valid.: --validate of every case; cases: "
          "first case submitted to last ended; per case: the cases' time "
          "over the plain lanes', per case and worker)")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="mode", required=True)
    t = sub.add_parser("table2")
    t.add_argument("--build-dir", default=os.path.join(REPO, "build"))
    t.add_argument("--series", default="A,B,C")
    t.add_argument("--out", default="study_dispatch_runs")
    t.add_argument("--reference", metavar="DRIVER",
                   help="also time another study driver script on the same "
                   "studies (e.g. an earlier slump_study.py), wall time only")
    s = sub.add_parser("synthetic")
    s.add_argument("--tasks", type=int, default=200)
    s.add_argument("--seconds", type=float, default=0.2)
    args = p.parse_args()
    (table2 if args.mode == "table2" else synthetic)(args)


if __name__ == "__main__":
    main()
