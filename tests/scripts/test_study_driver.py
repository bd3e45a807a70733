#!/usr/bin/python3
"""Unit test of the study driver on the stand-in solver (boundary H0/d =
0.45 Bond): a grid study runs every case once and a rerun reuses them all;
a bisection brackets the known threshold to its tolerance (and its dry run
prints the first round); derived entries
and study variables are computed per case; a case needing two cores never
shares the two cores of this machine with another; the Fig. 10 boundary
fit recovers a known slope."""
import csv
import json
import os
import random
import sys

from fake_study import GRID, Work, check, run, runs

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..",
                                "scripts"))
import slump_figures  # noqa: E402


def rows_of(out):
    return list(csv.DictReader(open(os.path.join(out, "results.csv"))))


with Work("slump_study_test_") as w:
    grid = GRID.replace("end\nsubsection Grid",
                        "  set Figures = fig9, fig10, fig12\nend\n"
                        "subsection Grid")
    r = run(w.study(grid, "grid"), "--jobs", "2")
    check(r.returncode == 0, "grid study ran\n" + r.stdout + r.stderr)
    out = w.out("grid")
    check(len(rows_of(out)) == 16, "16 rows in results.csv")
    check(sum(k == "start" for k, *_ in runs(out)) == 16, "16 runs")
    check(os.path.exists(f"{out}/fig10_stability_map.png"), "Fig. 10 written")
    # The fitted slope separates the known boundary 0.45: the tightest data
    # are 20/40 = 0.5 (unstable) and 30/80 = 0.375 (stable): k in (0.375,
    # 0.5), with no run misclassified.
    fit = json.load(open(f"{out}/fig10_boundary.json"))
    check(0.375 < fit["slope"] < 0.5 and fit["misclassified"] == 0,
          f"boundary slope {fit['slope']:.3f} in (0.375, 0.5)")
    # Every case keeps its expanded input and the executable's identity.
    for row in rows_of(out):
        record = json.load(open(os.path.join(row["case_dir"], "case.json")))
        inp = record["input"]
        check(record["status"] == "finished" and
              inp["Column/Height over diameter"] ==
              row["Column/Height over diameter"] and
              record["executable"]["version"] == "fake-solver 1.0" and
              os.path.exists(os.path.join(row["case_dir"], "input.prm")),
              f"{os.path.basename(row['case_dir'])}: case.json records the "
              "input and the executable")
        break
    # Resume: a second run reuses every case.
    r = run(w.study(grid, "grid"), "--jobs", "2")
    reused = sum(line.startswith("[grid] reused:")
                 for line in r.stdout.splitlines())
    check(r.returncode == 0 and reused == 16, f"rerun reused {reused} of 16")
    check(sum(k == "start" for k, *_ in runs(out)) == 16, "and ran none")

    # Bisection on the height at Bond 100: threshold 45 to 1 %.
    bis = """
subsection Study
  set Executable = FAKE
  set Base parameter file = BASE
  set Output directory = OUT
  set Mode = bisection
end
subsection Fixed
  set Cohesion/Bond number = 100
end
subsection Bisection
  set Parameter = Column/Height over diameter
  set Stable bound = 5
  set Unstable bound = 200
  set Relative tolerance = 0.01
end
"""
    # --dry-run prints the first round, the bracket cut in 3: H = 70, 135.
    r = run(w.study(bis, "bisection"), "--jobs", "2", "--dry-run")
    heights = [line.split("=")[1].strip() for line in r.stdout.splitlines()
               if "set Height over diameter" in line]
    check(r.returncode == 0 and [float(h) for h in heights] == [70., 135.],
          f"dry run of the bisection: first round {heights}\n" + r.stderr)
    check(not os.path.exists(os.path.join(w.out("bisection"),
                                          "results.csv")),
          "and runs nothing")
    r = run(w.study(bis, "bisection"), "--jobs", "2")
    check(r.returncode == 0, "bisection ran\n" + r.stdout + r.stderr)
    t = list(csv.DictReader(open(f"{w.out('bisection')}/thresholds.csv")))[0]
    lo, hi = float(t["stable_bound"]), float(t["unstable_bound"])
    check(lo < 45 <= hi and (hi - lo) <= 0.01 * hi,
          f"bracket [{lo:.3f}, {hi:.3f}] holds 45 within 1 %")
    # 2 points a round cut the bracket 3 times: 195 -> 0.45 needs 6 rounds.
    check(len(rows_of(w.out("bisection"))) == 12, "in 6 rounds of 2 runs")

    def with_bond(line, name):
        """The grid with its Bond line replaced; exit code and rows."""
        r = run(w.study(GRID.replace(
            "set Cohesion/Bond number = 0, 40, 80, 120", line), name),
            "--jobs", "2")
        return r, rows_of(w.out(name))

    # A derived entry: Bond = H/0.4, so every case is stable (H < 1.125 H).
    r, rows = with_bond("set Cohesion/Bond number = = {Column/Height over "
                        "diameter} / 0.4", "derived")
    check(r.returncode == 0 and len(rows) == 4 and
          all(x["stable"] == "True" for x in rows), "derived Bond: 4 stable")
    check(all(abs(float(x["Cohesion/Bond number"]) -
                  2.5 * float(x["Column/Height over diameter"])) < 1e-9
              for x in rows), "derived Bond = 2.5 H0/d")

    # A study variable ($B) is swept and recorded but not written to the
    # case file.
    r, rows = with_bond("set $B = 30, 60\n  set Cohesion/Bond number = "
                        "= {$B} * 2", "variable")
    check(r.returncode == 0 and len(rows) == 8 and
          {x["$B"] for x in rows} == {"30", "60"}, "study variable swept")
    check(all(float(x["bond"]) == 2 * float(x["$B"]) for x in rows) and
          all("$B" not in open(os.path.join(x["case_dir"], "case.prm")).read()
              for x in rows), "and not written into the case files")

    # Cores per case = 2 on this machine's cores: never two cases at once.
    two = GRID.replace("end\nsubsection Grid",
                       "  set Cores per case = 2\nend\nsubsection Grid"
                       ).replace("0, 40, 80, 120", "0, 40") \
        .replace("10, 20, 30, 40", "10, 20") + \
        "subsection Fixed\n  set Fake/Run time = 0.3\nend\n"
    r = run(w.study(two, "two_cores"))
    check(r.returncode == 0, "a study of 2-core cases ran\n" + r.stdout +
          r.stderr)
    spans, begun = [], {}
    for kind, h, b, extra in runs(w.out("two_cores")):
        if kind == "start":
            begun[(h, b)] = float(extra["t"])
        elif kind == "end":
            spans.append((begun[(h, b)], float(extra["t"])))
    spans.sort()
    check(len(spans) == 4 and all(a[1] <= b[0] for a, b in zip(spans,
                                                                spans[1:])),
          "the four 2-core cases ran one after the other")

    # Bad study files fail with a message naming the entry.
    r = run(w.study(grid.replace("set Figures", "set Figurez"), "bad"))
    check(r.returncode == 2 and "Figurez" in r.stderr and
          "bad.prm:" in r.stderr, "unknown entry named with file:line")

# The fit on scattered data with a known boundary 0.45.
rng = random.Random(3)
pts = []
for _ in range(200):
    b, h = rng.uniform(10, 250), rng.uniform(5, 120)
    pts.append((b, h, h < 0.45 * b))
f = slump_figures.fit_boundary_slope(pts)
check(abs(f["slope"] - 0.45) < 0.02 and f["misclassified"] == 0 and
      0 < f["uncertainty"] < 0.02, f"fit on 200 points: {f['slope']:.4f}")
print("study driver: all checks passed")
