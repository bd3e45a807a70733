#!/usr/bin/python3
"""Unit test: scripts/slump_study.py --help shows a study file whose
entries are real and commands that run.

    test_study_help.py BUILD_DIR

- every entry the example study file sets or sweeps (Grid, Fixed, the
  bisected Parameter, the Output entry) is a parameter of slump-dem
  (--print-parameters), the executable it names;
- the example, with its base file (parameter_files/dem_column.prm), runs
  with --dry-run: 3 heights x 3 Bond numbers = 9 cases;
- every example command with --dry-run runs as written from the
  repository root (and names a study file that exists)."""
import glob
import os
import re
import subprocess
import sys
import tempfile

from fake_study import DRIVER, SCRIPTS, check

sys.path.insert(0, SCRIPTS)
from study_driver import prm  # noqa: E402

build = os.path.abspath(sys.argv[1])
repo = os.path.abspath(os.path.join(SCRIPTS, ".."))
r = subprocess.run([sys.executable, DRIVER, "--help"], capture_output=True,
                   text=True, timeout=60)
check(r.returncode == 0, "--help runs")
text = r.stdout
start = text.index("    subsection Study")
block = text[start:text.index("\n\n", start)]
example = "\n".join(line[4:] for line in block.splitlines())

with tempfile.TemporaryDirectory() as tmp:
    params = os.path.join(tmp, "slump-dem.prm")
    with open(params, "w") as f:
        f.write(subprocess.run([os.path.join(build, "dem", "slump-dem"),
                                "--print-parameters", "prm"],
                               capture_output=True, text=True,
                               timeout=60).stdout)
    known = set(prm.read_entries(params))
    study = os.path.join(tmp, "example.prm")
    base = sorted(glob.glob(os.path.join(repo, "parameter_files", "**",
                                         "dem_column.prm"), recursive=True))[0]
    with open(study, "w") as f:
        f.write(example.replace("= dem_column.prm", f"= {base}"))
    entries = prm.read_entries(study)
    named = [k.split("/", 1)[1] for k in entries
             if k.startswith(("Grid/", "Fixed/")) and "$" not in k]
    named += [entries["Bisection/Parameter"][0],
              entries["Study/Output entry"][0]]
    missing = [k for k in named if k not in known]
    check(not missing and len(named) >= 5,
          f"the example's entries {named} are slump-dem parameters" +
          (f"; not: {missing}" if missing else ""))
    r = subprocess.run([sys.executable, DRIVER, study, "--dry-run",
                        "--build-dir", build], capture_output=True,
                       text=True, cwd=tmp, timeout=120)
    check(r.returncode == 0 and r.stdout.count("include ") == 9,
          "the example runs with --dry-run: 9 cases\n" + r.stderr)

commands = re.findall(r"^  (scripts/slump_study\.py \S+\.prm --dry-run)$",
                      text, re.M)
check(commands, f"--help shows dry-run examples: {commands}")
for c in commands:
    r = subprocess.run([sys.executable, *c.split(), "--build-dir", build],
                       capture_output=True, text=True, cwd=repo, timeout=120)
    check(r.returncode == 0 and "include " in r.stdout,
          f"`{c}` runs from the repository root\n" + r.stderr)
print("study help: all checks passed")
