#!/usr/bin/python3
"""ctest study.fem_mesh_small: the mesh study at reduced size - the
reference column (Fig. 4, l_c/H0 = 0.1) to t = 5 at finest levels 3 and 4,
through the study driver (fem_mesh_small.prm).

The measured mesh table (doc/column.md, levels 4/5/6): front at t = 5
2.4554 / 2.4136 / 2.4056, differences 0.042 and 0.008 (ratio 5), monotone
from above; height 0.998 H0 at every level. Level 3 measured 2.5525 (a
difference of 0.096 to level 4, ratio 2.3 to the next one). The tolerances:
- level 4 reproduces its table value 2.4554 within 0.01 (a quarter of the
  level 4-5 difference: smaller changes of the solver are within what the
  mesh study resolves, larger ones change the table);
- the front converges from above: 0 < x_3 - x_4 <= 4 * 0.042 = 0.17, i.e.
  the level 3-4 difference is at most the level 4-5 one times the factor 4
  of second-order convergence (the table converges at ratio 5 between
  levels 4-6; a first-order part of the error, from the interface and the
  contact line, gives ratio 2 and a difference of ~0.08);
- the level 3-4 difference bounds the level-4 error: for differences that
  shrink by at least 2 per level, |x_4 - x_inf| <= sum over the finer
  differences <= x_3 - x_4; x_inf is taken as the level-6 value 2.4056
  (whose own error is ~0.002 at ratio 5);
- the top of the column on the axis stays at rest in the static region:
  height within 0.005 of 0.998 H0 at both levels (measured 0.9981, 0.9982).
"""
import os
import sys

from study_check import check, run_study

X4_TABLE, X6_TABLE, D45 = 2.4554, 2.4056, 0.042

rows = run_study("fem_mesh_small", sys.argv[1], jobs=2)
by_level = {int(r["Mesh refinement/Maximum level"]): r for r in rows}
check(set(by_level) == {3, 4}, f"runs at levels {sorted(by_level)}")
x = {}
for level, r in sorted(by_level.items()):
    check(abs(float(r["t_end"]) - 5) < 1e-6 and r["stable"] == "False",
          f"level {level}: the column collapses, run to t = 5")
    x[level] = float(r["runout_final"])
    h = float(r["height_final"])
    check(abs(h - 0.998) < 0.005, f"level {level}: height {h:.4f} = 0.998 "
          "within 0.005 (static top)")
check(abs(x[4] - X4_TABLE) < 0.01, f"level 4: front {x[4]:.4f} = the "
      f"table's {X4_TABLE} within 0.01")
d34 = x[3] - x[4]
check(0 < d34 <= 4 * D45, f"front converges from above: level 3 "
      f"{x[3]:.4f} - level 4 {x[4]:.4f} = {d34:.4f} in (0, {4 * D45:.3f}]")
check(abs(x[4] - X6_TABLE) <= d34, f"level-4 error against level 6, "
      f"{abs(x[4] - X6_TABLE):.4f}, bounded by the level 3-4 difference")
check(os.path.exists("fem_mesh_small/mesh_table.md"), "mesh table written")
