#!/usr/bin/python3
"""Run the two-run continuum study and check its verdicts and figure."""
import csv
import os
import shutil
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
build = sys.argv[1]
shutil.rmtree("fem_study_small", ignore_errors=True)
r = subprocess.run([sys.executable, os.path.join(here, "..", "..", "scripts",
                                                 "slump_study.py"),
                    os.path.join(here, "fem_study_small.prm"), "--build-dir",
                    build, "--jobs", "2"], capture_output=True, text=True)
print(r.stdout, r.stderr)
assert r.returncode == 0, "study failed"
rows = {float(x["Material model/mu(I)/Cohesive length over H0"]): x
        for x in csv.DictReader(open("fem_study_small/results.csv"))}
assert set(rows) == {0.05, 0.3}, rows.keys()
assert rows[0.3]["stable"] == "True", rows[0.3]
assert rows[0.05]["stable"] == "False", rows[0.05]
assert os.path.exists("fem_study_small/fig6_continuum_stability_map.png")
print("continuum study: verdicts and figure as expected")
