#!/usr/bin/python3
"""ctest study.fem_eta_max_small: Fig. 3 at reduced size - the reference
column (l_c/H0 = 0.1) at finest level 4 to t = 5 for eta_max = 10, 100 and
1000, through the study driver (fem_eta_max_small.prm).

What the physics says, and the tolerances (rho = g = H0 = 1):
- eta = min(..., eta_max): where the material would be rigid it is a fluid
  of viscosity eta_max under a load of at most ~rho g H0, so it creeps at a
  strain rate <= rho g H0 / eta_max, i.e. velocities <= rho g H0^2 / eta_max
  (0.1 for eta_max = 10, 1e-3 for 1000). Once the collapse has stopped
  (t ~ 3.5), the granular max |u| is that creep: it must be below the bound
  and scale as 1/eta_max. Measured at t = 5: 9.9e-3, 1.02e-3 and 1.02e-4;
  the test allows the eta_max ratios (100 and 10) within a factor 2 (the
  creeping region and its load differ slightly between the runs).
- The front's final velocity (fig3's fit over t = 4-5) is that creep too,
  with no numerical floor: it must fall with eta_max at least as fast as
  1/eta_max allows within a factor 2 (measured 2.3e-3, 7.4e-5, 2.1e-6 at
  this level; 5.3e-4, 5.1e-5, 5.1e-6 for 100, 1000, 1e4 at level 5). A floor
  from the interface capturing (a reinitialisation that moves the contour
  moved this front by ~1e-3 every 20 steps, whatever eta_max) fails this.
- The low cap creeps further: the front of eta_max = 10 must be ahead of
  that of 1000 at t = 5 (measured +0.011), by less than the creep bound
  integrated over the run, (1/10 - 1/1000) * 5 = 0.5.
- eta_max >= 100 is the paper's converged range (Lagree et al. 2011: the
  deposit does not depend on eta_max above 100): the fronts of 100 and 1000
  must agree within 0.005 (0.25 % of R0 = 2; measured 2.7e-4), which is
  also the creep bound for eta_max = 100 integrated over the 0.5 time units
  of slow flow before the stop, 0.5 * rho g H0^2 / 100.
"""
import json
import os
import sys

from study_check import check, read_csv, run_study

rows = run_study("fem_eta_max_small", sys.argv[1], jobs=2)
by_eta = {float(r["Material model/mu(I)/Maximum viscosity"]): r for r in rows}
check(set(by_eta) == {10.0, 100.0, 1000.0},
      f"runs for eta_max = {sorted(by_eta)}")


def end_velocity(r):
    ts = read_csv(os.path.join(r["case_dir"], "time_series.csv"))
    return float(ts[-1]["granular_max_velocity"]), float(ts[-1]["time"])


v = {}
for eta, r in sorted(by_eta.items()):
    v[eta], t = end_velocity(r)
    check(abs(t - 5) < 1e-6, f"eta_max = {eta:g}: ran to t = {t:.3f}")
    check(v[eta] < 1.0 / eta, f"eta_max = {eta:g}: granular max |u| at "
          f"t = 5 {v[eta]:.3g} below the creep bound rho g H0^2/eta_max = "
          f"{1 / eta:.3g}")
for lo, hi in ((10.0, 1000.0), (100.0, 1000.0)):
    ratio, expected = v[lo] / v[hi], hi / lo
    check(expected / 2 <= ratio <= 2 * expected,
          f"creep velocity ratio {ratio:.1f} (eta_max {lo:g} / {hi:g}) = "
          f"{expected:g} (the eta_max ratio) within a factor 2")
x = {eta: float(r["runout_final"]) for eta, r in by_eta.items()}
check(0. < x[10.0] - x[1000.0] < 0.5, f"eta_max = 10 creeps further: front "
      f"{x[10.0]:.4f} vs {x[1000.0]:.4f} (lead {x[10.0] - x[1000.0]:.4f} "
      "in (0, 0.5))")
check(abs(x[1000.0] - x[100.0]) < 0.005, f"eta_max = 1000: front "
      f"{x[1000.0]:.5f} = that of 100, {x[100.0]:.5f}, within 0.005")
creep = {c["eta_max"]: c["creep_velocity"] for c in
         json.load(open("fem_eta_max_small/fig3_creep.json"))}
for lo, hi in ((10.0, 1000.0), (100.0, 1000.0)):
    fall = creep[lo] / max(creep[hi], 1e-300)
    check(fall >= (hi / lo) / 2, f"fig3 final front velocity "
          f"{creep[lo]:.3g} (eta_max = {lo:g}) / {creep[hi]:.3g} ({hi:g}) = "
          f"{fall:.3g} >= half the eta_max ratio {hi / lo:g}")
check(os.path.exists("fem_eta_max_small/fig3_runout_eta_max.png"),
      "fig3 written")
