#!/usr/bin/python3
"""ctest study.fem_eta_max_small: Fig. 3 at reduced size - the reference
column (l_c/H0 = 0.1) at finest level 4 to t = 5 for eta_max = 10 and 1000,
through the study driver (fem_eta_max_small.prm).

What the physics says, and the tolerances (rho = g = H0 = 1):
- eta = min(..., eta_max): where the material would be rigid it is a fluid
  of viscosity eta_max under a load of at most ~rho g H0, so it creeps at a
  strain rate <= rho g H0 / eta_max, i.e. velocities <= rho g H0^2 / eta_max
  (0.1 for eta_max = 10, 1e-3 for 1000). Once the collapse has stopped
  (t ~ 3.5), the granular max |u| is that creep: it must be below the bound
  and scale as 1/eta_max. Measured at t = 5: 9.5e-3 and 9.9e-5, a ratio of
  96 against 100; the test allows a ratio of 100 within a factor 2 (the
  creeping region and its load differ slightly between the two runs).
- The low cap creeps further: the front of eta_max = 10 must be ahead at
  t = 5 (measured 2.4921 against 2.4553, +0.037; +0.018 at level 5), and
  its final front velocity (fig3's fit over t = 4-5) larger (measured
  1.5e-2 against 1.4e-3). The lead must stay below the creep bound
  integrated over the run, (1/10 - 1/1000) * 5 = 0.5, and above 0.01, half
  the lead gained after the flow has stopped (t = 3.45-5: 0.020, the creep
  at ~1e-2 for 1.5 time units).
- eta_max = 1000 is in the paper's converged range (eta_max >= 100): its
  front must equal the eta_max = 100 level-4 value of the mesh table
  (doc/column.md: 2.4554) within 0.005 (level 5 measured 2.4122 against
  2.4136 for 1000 and 100: 1.4e-3; 0.005 is an eighth of the level 4-5 mesh
  difference, 0.042).
"""
import json
import os
import sys

from study_check import check, read_csv, run_study

rows = run_study("fem_eta_max_small", sys.argv[1], jobs=2)
by_eta = {float(r["Material model/mu(I)/Maximum viscosity"]): r for r in rows}
check(set(by_eta) == {10.0, 1000.0}, f"runs for eta_max = {sorted(by_eta)}")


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
ratio = v[10.0] / v[1000.0]
check(50 <= ratio <= 200, f"creep velocity ratio {ratio:.1f} = 100 (the "
      "eta_max ratio) within a factor 2")
x10 = float(by_eta[10.0]["runout_final"])
x1000 = float(by_eta[1000.0]["runout_final"])
check(0.01 < x10 - x1000 < 0.5, f"eta_max = 10 creeps further: front "
      f"{x10:.4f} vs {x1000:.4f} (lead {x10 - x1000:.4f} in (0.01, 0.5))")
check(abs(x1000 - 2.4554) < 0.005, f"eta_max = 1000: front {x1000:.4f} = "
      "the eta_max = 100 level-4 value 2.4554 within 0.005")
creep = {c["eta_max"]: c["creep_velocity"] for c in
         json.load(open("fem_eta_max_small/fig3_creep.json"))}
check(creep[10.0] > creep[1000.0], f"fig3 final front velocity "
      f"{creep[10.0]:.3g} (eta_max = 10) > {creep[1000.0]:.3g} (1000)")
check(os.path.exists("fem_eta_max_small/fig3_runout_eta_max.png"),
      "fig3 written")
