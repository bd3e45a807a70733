#!/usr/bin/python3
"""ctest study.fem_threshold_small: the continuum stability threshold on
the vertical line of Fig. 6 (l_c = 0.2 = 0.1 R0, H0 bisected) at finest
level 4, by one round of parallel bisection (2 runs), through the study
driver (fem_threshold_small.prm).

What the physics says, and the tolerances:
- The regularised cohesive mu(I) law is written with the 2-D stress
  invariants, i.e. Mohr-Coulomb with sin(phi) = mu_s; its wedge predicts
  H_c = 4 l_c / (1 - mu_s) = 6.452 l_c = 1.2903 (mu_s = 0.38). Eq. 3
  (tan(phi) = mu_s) predicts 5.799 l_c = 1.1598. The full study (level 5)
  measured 6.389 +- 0.056 l_c; a level-4 bisection to 0.3 % measured
  H_c = 1.2778 +- 0.0037 (6.389 +- 0.019 l_c): the level-4 threshold equals
  the level-5 one to within 0.3 %. RESOLUTION = 1 % of H_c (three times that)
  is the allowance for the level-4 mesh.
- The bisection's bracket [1.2467, 1.3333] (its relative tolerance 0.07,
  i.e. +-3.4 % about its middle) must contain the invariant wedge's H_c
  within RESOLUTION, and Eq. 3's H_c must lie below the bracket by more than
  RESOLUTION (the column stands 7 % above Eq. 3's height): a solver that
  followed Eq. 3, or whose threshold moved by more than ~4 %, fails.
"""
import os
import sys

from study_check import check, read_csv, run_study

L_C = 0.2
MU_S = 0.38
H_WEDGE = 4 * L_C / (1 - MU_S)                        # 1.2903
H_EQ3 = 4 * L_C / ((MU_S ** 2 + 1) ** 0.5 - MU_S)     # 1.1598
RESOLUTION = 0.01                                     # relative, see above

rows = run_study("fem_threshold_small", sys.argv[1], jobs=2)
check(len(rows) == 2, f"one bisection round of 2 runs ({len(rows)} runs)")
for r in rows:
    h = float(r["height_initial"])
    lc = float(r["cohesive_length_over_H0"]) * h
    check(abs(lc - L_C) < 1e-9, f"H0 = {h:.4f}: l_c = {lc:.6f} "
          "(the derived 'l_c/H0 = 0.2 / H0' entry)")
    if r["stable"] == "True":
        # the early stop: a stable verdict is certain well before t = 5
        check(r["stop_reason"] == "stable verdict" and float(r["t_end"]) < 2,
              f"H0 = {h:.4f}: stable, stopped early ({r['stop_reason']}, "
              f"t = {float(r['t_end']):.2f})")
    else:
        print(f"H0 = {h:.4f}: collapsed ({r['stop_reason']}, t = "
              f"{float(r['t_end']):.2f}, front {float(r['runout_final']):.4f})")
t = read_csv("fem_threshold_small/thresholds.csv")[0]
lo, hi = float(t["stable_bound"]), float(t["unstable_bound"])
print(f"bracket H_c in [{lo:.4f}, {hi:.4f}] = [{lo / L_C:.3f}, {hi / L_C:.3f}]"
      f" l_c; invariant wedge {H_WEDGE / L_C:.3f} l_c, Eq. 3 "
      f"{H_EQ3 / L_C:.3f} l_c")
check(abs(lo - 1.24667) < 1e-4 and abs(hi - 1.33333) < 1e-4,
      "the lower run stands and the upper one collapses")
check((hi - lo) / hi <= 0.07, "bracket within the bisection tolerance 0.07")
check(lo * (1 - RESOLUTION) <= H_WEDGE <= hi * (1 + RESOLUTION),
      f"invariant wedge H_c = {H_WEDGE:.4f} in the bracket within the "
      f"level-4 allowance {RESOLUTION:.0%}")
check(H_EQ3 < lo * (1 - RESOLUTION),
      f"Eq. 3 H_c = {H_EQ3:.4f} below the bracket by more than "
      f"{RESOLUTION:.0%} ({(lo / H_EQ3 - 1):.1%})")
check(os.path.exists("fem_threshold_small/fig6_continuum_stability_map.png"),
      "fig6 written")
