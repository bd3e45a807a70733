#!/usr/bin/env python3
"""After restarts of slump-dem in one output directory, some from a
checkpoint older than the series: steps.csv holds every step from FIRST to
LAST once, in order (the rows written after the checkpoint by the earlier
run were cut before the restart appended its own), and the PVD indexes list
only files that exist in the directory.

usage: check_restart_series.py OUTPUT_DIR FIRST LAST"""
import csv
import os
import re
import sys

out, first, last = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
with open(os.path.join(out, "steps.csv")) as f:
    steps = [int(float(r["step"])) for r in csv.DictReader(f)]
expected = list(range(first, last + 1))
if steps != expected:
    duplicated = len(steps) - len(set(steps))
    sys.exit(f"FAIL: steps.csv has {len(steps)} rows ({duplicated} duplicated)"
             f", expected the steps {first}..{last} once each")
for pvd in ("particles.pvd", "contacts.pvd"):
    with open(os.path.join(out, pvd)) as f:
        files = re.findall(r'file="([^"]+)"', f.read())
    missing = [n for n in files if not os.path.exists(os.path.join(out, n))]
    if not files or missing:
        sys.exit(f"FAIL: {pvd} lists {len(files)} files, missing {missing}")
print(f"steps {first}..{last} once each; the PVD files exist")
