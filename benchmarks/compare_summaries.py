#!/usr/bin/env python3
"""Compare the figures of two summary.json files (two builds, or 1 and 2
MPI ranks): per numeric key in both, the relative difference
|a - b| / max(|a|, |b|); timings, counts of ranks and of cells and DoFs left
out unless --all. Exit code 1 when a difference exceeds the tolerance.

usage: compare_summaries.py A/summary.json B/summary.json [--tolerance T] [--all]
"""
import json
import sys

TIMINGS = ("wall_time_s", "assembly_time_s", "solve_time_s", "mpi_ranks",
           "detection_time_s", "update_time_s", "contact_updates_per_s",
           "slump_compute_time_s", "slump_contact_updates_per_s")

args = sys.argv[1:]
tolerance = 1e-8
if "--tolerance" in args:
    i = args.index("--tolerance")
    tolerance = float(args[i + 1])
    del args[i:i + 2]
every = "--all" in args
args = [a for a in args if a != "--all"]
a, b = (json.load(open(p)) for p in args[:2])
worst, rows = 0.0, []
for key in a:
    if key not in b or (key in TIMINGS and not every):
        continue
    x, y = a[key], b[key]
    if isinstance(x, bool) or isinstance(y, bool) or not all(
            isinstance(v, (int, float)) for v in (x, y)):
        same = x == y
        rows.append((key, str(x), str(y), "same" if same else "DIFFERENT"))
        if not same:
            worst = float("inf")
        continue
    scale = max(abs(x), abs(y))
    d = abs(x - y) / scale if scale > 0 else 0.0
    worst = max(worst, d)
    rows.append((key, repr(x), repr(y), "%.1e" % d))
for r in rows:
    print("%-26s %-24s %-24s %s" % r)
only = sorted(set(a) ^ set(b))
if only:
    print("keys in one file only:", ", ".join(only))
print("largest relative difference %.2e (tolerance %g)" % (worst, tolerance))
sys.exit(0 if worst <= tolerance else 1)
