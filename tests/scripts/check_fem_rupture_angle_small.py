#!/usr/bin/python3
"""ctest study.fem_rupture_angle_small: Fig. 5 at reduced size - the
rupture angle of the dry column (no cohesion) at finest level 4 for
mu_s = 0.2 and 0.6, through the study driver (fem_rupture_angle_small.prm).

What the solver does, and the tolerances:
- Eq. 5, alpha = 45 deg + phi/2 with tan(phi) = mu_s, gives 50.65 and
  60.48 deg. The measured dry angles lie below it by a nearly constant
  offset: at level 5 (the full study, doc/report.md) by 19.4, 18.5, 17.4,
  16.7, 16.6, 17.3 deg for mu_s = 0.2 ... 0.7; at level 4 by 19.6, 17.9,
  16.7, 15.2, 15.7, 16.9 deg (31.0 and 44.7 deg at mu_s = 0.2 and 0.6).
  The rupture line is the edge of the lattice region whose speed ever
  exceeded 1e-2 sqrt(g R0) by t = 2; in the dry column the corner does not
  slide as a rigid block (doc/column.md: sheared by 0.84-0.87 of its size),
  and that edge, the boundary of the heap left at rest on the axis, lies
  well below the Coulomb wedge. The test's band is that measured offset,
  15.2-19.6 deg, widened by 3 deg each side, i.e. Eq. 5 - 22.6 <= alpha <=
  Eq. 5 - 12.2: 3 deg is twice the largest level-4 to level-5 change of an
  angle in the study (1.5 deg at mu_s = 0.5). An angle near Eq. 5 (as the
  paper finds without cohesion) would fail it: that would be a change of
  the solver to be looked at, and the band then revised.
- The angle increases with mu_s: from mu_s = 0.2 to 0.6 Eq. 5 gives +9.8
  deg, the solver +13.7 (level 4) and +12.6 (level 5). The test asks for
  an increase between 0.5 and 2 times Eq. 5's: an angle that does not
  follow the friction (or follows it twice as steeply) fails.
"""
import math
import os
import sys

from study_check import check, run_study

rows = run_study("fem_rupture_angle_small", sys.argv[1], jobs=2)
angle, eq5 = {}, {}
for r in rows:
    mu = float(r["Material model/mu(I)/Static friction"])
    check(float(r["cohesive_length_over_H0"]) == 0 and r["stable"] == "False",
          f"mu_s = {mu}: the dry column collapses")
    check(r["rupture_angle_deg"] not in ("", None),
          f"mu_s = {mu}: a rupture line was measured")
    angle[mu] = float(r["rupture_angle_deg"])
    eq5[mu] = float(r["rupture_angle_eq5_deg"])
    check(abs(eq5[mu] - (45 + math.degrees(math.atan(mu)) / 2)) < 1e-6,
          f"mu_s = {mu}: Eq. 5 angle {eq5[mu]:.2f} deg")
    offset = eq5[mu] - angle[mu]
    check(12.2 <= offset <= 22.6, f"mu_s = {mu}: rupture angle "
          f"{angle[mu]:.2f} deg = Eq. 5 - {offset:.2f} (band 12.2-22.6)")
check(set(angle) == {0.2, 0.6}, f"runs for mu_s = {sorted(angle)}")
rise, rise_eq5 = angle[0.6] - angle[0.2], eq5[0.6] - eq5[0.2]
check(0.5 * rise_eq5 <= rise <= 2 * rise_eq5, f"the angle increases with "
      f"mu_s by {rise:.2f} deg (Eq. 5: {rise_eq5:.2f}; allowed 0.5-2 times)")
check(os.path.exists("fem_rupture_angle_small/fig5_rupture_angle.png"),
      "fig5 written")
