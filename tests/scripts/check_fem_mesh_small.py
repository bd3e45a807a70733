#!/usr/bin/python3
"""ctest study.fem_mesh_small: the mesh study at reduced size - the
reference column (Fig. 4, l_c/H0 = 0.1) to t = 5 at finest levels 3 and 4,
through the study driver (fem_mesh_small.prm).

The measured mesh table (doc/column.md, levels 4/5/6, finest cells 0.156 /
0.078 / 0.039): front at t = 5 2.5070 / 2.4293 / 2.4226, from above; level 3
(cell 0.3125) 2.5336; height 0.998 H0 at every level. The coarse levels are
not in the asymptotic range (differences 0.027, 0.078, 0.0067: at levels 3-4
the thin nose of the front spans one or two cells), so the test asserts what
holds there, with the level-6 value as the best estimate of the converged
front (its own error ~ the level 5-6 difference, 0.007):
- the front converges from above: x_3 > x_4 > x_6;
- each coarse front lies within one finest cell h_l of it, |x_l - x_6| <= h_l
  (the nose, and so the front, is located to within a cell; measured 0.11 =
  0.36 h_3 and 0.084 = 0.54 h_4);
- the top of the column on the axis stays at rest in the static region:
  height within 0.005 of 0.998 H0 at both levels (measured 0.9980, 0.9982);
- the deposit's front (the contour bounding the largest connected granular
  region) is a part of the whole contour's, so it lies at or behind the
  runout, and within one finest cell of it (a detached lens is thinner
  than a cell and no farther than one from the toe).
"""
import os
import sys

from study_check import check, run_study

X6_TABLE = 2.4226
FINEST_CELL = {3: 10 / 32, 4: 10 / 64}  # L_D / (4 * 2^level), L_D = 10

rows = run_study("fem_mesh_small", sys.argv[1], jobs=2)
by_level = {int(r["Mesh refinement/Maximum level"]): r for r in rows}
check(set(by_level) == {3, 4}, f"runs at levels {sorted(by_level)}")
x = {}
for level, r in sorted(by_level.items()):
    check(abs(float(r["t_end"]) - 5) < 1e-6 and r["stable"] == "False",
          f"level {level}: the column collapses, run to t = 5")
    x[level] = float(r["runout_final"])
    h = float(r["height_final"])
    deposit, cell = float(r["runout_connected_final"]), FINEST_CELL[level]
    check(x[level] - cell <= deposit <= x[level] + 1e-12,
          f"level {level}: deposit's front {deposit:.4f} at or behind the "
          f"runout {x[level]:.4f}, within a finest cell")
    check(abs(h - 0.998) < 0.005, f"level {level}: height {h:.4f} = 0.998 "
          "within 0.005 (static top)")
check(x[3] > x[4] > X6_TABLE, f"front converges from above: level 3 "
      f"{x[3]:.4f} > level 4 {x[4]:.4f} > level 6 {X6_TABLE}")
for level in (3, 4):
    err, h = abs(x[level] - X6_TABLE), FINEST_CELL[level]
    check(err <= h, f"level {level}: front {x[level]:.4f} within one finest "
          f"cell ({h:.4f}) of the level-6 front: |diff| = {err:.4f}")
check(os.path.exists("fem_mesh_small/mesh_table.md"), "mesh table written")
