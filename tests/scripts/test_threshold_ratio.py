#!/usr/bin/python3
"""ctest study.threshold_ratio: H_c/l_c from a bisection on either line of
Fig. 6 (slump_figures._threshold_ratio, used by the threshold_levels
figure).

The same critical state read from the two lines must give the same ratio:
a vertical-line bisection of H0 at l_c = 0.2 that brackets H_c = 1.25
+- 0.004 is H_c/l_c = 6.25 +- 0.02; a horizontal-line bisection of l_c/H0
at H0 = 1 bracketing l_c/H0 = 0.16 +- 0.000512 (the same relative width,
0.32 %) is H_c/l_c = 1/0.16 = 6.25 with the uncertainty u/x^2 = 0.02 to
first order. Both to 1e-12.
"""
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "scripts"))
sys.path.insert(0, here)
from slump_figures import _threshold_ratio  # noqa: E402
from study_check import check  # noqa: E402

vertical = dict(parameter="Column/Column height", threshold="1.25",
                uncertainty="0.004")
ratio, uncertainty, lc = _threshold_ratio(vertical, 0.2)
check(abs(ratio - 6.25) < 1e-12 and abs(uncertainty - 0.02) < 1e-12
      and lc == 0.2, f"vertical line: {ratio} +- {uncertainty}, l_c {lc}")

horizontal = dict(parameter="Material model/mu(I)/Cohesive length over H0",
                  threshold="0.16", uncertainty="0.000512")
ratio, uncertainty, lc = _threshold_ratio(horizontal, 1.)
check(abs(ratio - 6.25) < 1e-12 and abs(uncertainty - 0.02) < 1e-12
      and abs(lc - 0.16) < 1e-15,
      f"horizontal line: {ratio} +- {uncertainty}, l_c {lc}")

# A column of H0 = 2 on the horizontal line: l_c = 0.32 at the threshold,
# the ratio unchanged (it is H0 / l_c).
ratio, _, lc = _threshold_ratio(horizontal, 2.)
check(abs(ratio - 6.25) < 1e-12 and abs(lc - 0.32) < 1e-15,
      f"horizontal line at H0 = 2: {ratio}, l_c {lc}")

