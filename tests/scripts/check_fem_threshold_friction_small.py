#!/usr/bin/python3
"""ctest study.fem_threshold_friction_small: the continuum threshold on the
horizontal line of Fig. 6 (H0 = 1, l_c bisected) for mu_s = 0.3, 0.38, 0.5
at finest level 4, one bisection round (2 runs) per mu_s, through the study
driver (fem_threshold_friction_small.prm; bisection on q, the cohesive
length in units of the 2-D invariant wedge's threshold).

What the physics says, and the tolerances:
- The 2-D invariant wedge (Mohr-Coulomb with sin(phi) = mu_s, the yield
  law the solver implements) stands for l_c/H0 > (1 - mu_s)/4 = 0.175,
  0.155, 0.125; Eq. 3 (tan(phi) = mu_s) for l_c/H0 > (sqrt(mu_s^2 + 1) -
  mu_s)/4 = 0.1860, 0.1724, 0.1545, i.e. q = 1.063, 1.112, 1.236.
- Measured thresholds: q = 0.989, 1.006, 1.0625 at level 5 (the full
  study), 0.991, 1.009, 1.057 +- 0.002 at level 4: level 4 agrees with
  level 5 to 0.5 %, and the invariant wedge holds to 1 % for mu_s <= 0.38
  and 6 % for 0.5 (where the continuum stands below the wedge).
- Each mu_s must give the bracket [0.95, 1.10]: the column with 5 % less
  cohesion than the invariant wedge needs collapses and the one with 10 %
  more stands. That brackets the wedge's threshold (q = 1), and for
  mu_s = 0.38 and 0.5 puts Eq. 3's threshold above a column that stands
  (by 1.1 % and 12 %; the stable runs stand by 9 % and 4 % above the
  measured threshold, far more than the level-4 resolution of 0.5 %). For
  mu_s = 0.3 the two laws differ by 6 %, inside the bracket; only the
  bracket is checked there.
"""
import math
import sys

from study_check import check, read_csv, run_study

rows = run_study("fem_threshold_friction_small", sys.argv[1], jobs=2)
check(len(rows) == 6, f"one bisection round of 2 runs per mu_s "
      f"({len(rows)} runs)")
for r in rows:
    mu, q = float(r["Material model/mu(I)/Static friction"]), float(r["$q"])
    lc = float(r["cohesive_length_over_H0"])
    check(abs(lc - q * (1 - mu) / 4) < 1e-9 and float(r["height_initial"])
          == 1, f"mu_s = {mu}, q = {q:.4f}: l_c/H0 = {lc:.5f}, H0 = 1")
    if r["stable"] == "True":
        check(r["stop_reason"] == "stable verdict" and float(r["t_end"]) < 2,
              f"mu_s = {mu}, q = {q:.4f}: stable, stopped early at "
              f"t = {float(r['t_end']):.2f}")
thresholds = {float(t["Material model/mu(I)/Static friction"]): t for t in
              read_csv("fem_threshold_friction_small/thresholds.csv")}
check(set(thresholds) == {0.3, 0.38, 0.5}, "a threshold for each mu_s")
for mu, t in sorted(thresholds.items()):
    lo, hi = float(t["unstable_bound"]), float(t["stable_bound"])
    wedge = (1 - mu) / 4
    eq3 = (math.sqrt(mu * mu + 1) - mu) / 4
    print(f"mu_s = {mu}: l_c/H0 threshold in [{lo * wedge:.4f}, "
          f"{hi * wedge:.4f}]; invariant wedge {wedge:.4f}, Eq. 3 {eq3:.4f}")
    check(abs(lo - 0.95) < 1e-9 and abs(hi - 1.10) < 1e-9,
          f"mu_s = {mu}: q = 0.95 collapses, q = 1.10 stands (the invariant "
          "wedge's threshold q = 1 in the bracket)")
    if mu >= 0.38:
        check(eq3 > hi * wedge, f"mu_s = {mu}: Eq. 3's l_c/H0 {eq3:.4f} "
              f"above a column that stands ({hi * wedge:.4f}, "
              f"{eq3 / (hi * wedge) - 1:.1%})")
