#!/usr/bin/python3
"""ctest study.richardson_estimate: the Richardson extrapolation that the
mesh study (slump_figures.mesh_table) applies to the runout.

For f(h) = f_0 + C h^p sampled at h, h/2, h/4 the estimate is exact: the
observed order is p and the extrapolated value f_0, to round-off (checked
to 1e-9 for p = 1, 1.5, 2 and both signs of C). Differences of changing
sign, or growing under refinement (not in the asymptotic range), give no
estimate; neither do cells that are not halved from one level to the next.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                "..", "..", "scripts"))
from slump_figures import richardson_estimate  # noqa: E402

failures = 0


def check(condition, message):
    global failures
    print(("PASS " if condition else "FAIL ") + message)
    failures += 0 if condition else 1


for order in (1., 1.5, 2.):
    for c in (0.3, -0.7):
        hs = [0.156, 0.078, 0.039]
        e = richardson_estimate([(h, 2.4 + c * h ** order) for h in hs])
        check(e is not None and abs(e["observed_order"] - order) < 1e-9
              and abs(e["extrapolated"] - 2.4) < 1e-9,
              f"f = 2.4 + {c} h^{order}: order "
              f"{e and e['observed_order']:.12g}, limit "
              f"{e and e['extrapolated']:.12g}")
        check(abs(e["error_of_finest"] - abs(c) * hs[-1] ** order) < 1e-9,
              "error of the finest level = |C| h^p")
        # First order: f(h) - (f(2h) - f(h)), exact for p = 1.
        check(order != 1. or abs(e["first_order_extrapolated"] - 2.4) < 1e-9,
              "first-order estimate exact for p = 1")
check(richardson_estimate([(0.156, 2.5), (0.078, 2.4), (0.039, 2.45)])
      is None, "differences of changing sign: no estimate")
check(richardson_estimate([(0.156, 2.5), (0.078, 2.49), (0.039, 2.40)])
      is None, "differences growing under refinement: no estimate")
check(richardson_estimate([(0.3, 2.5), (0.078, 2.43), (0.039, 2.42)])
      is None, "cells not halved: no estimate")
check(richardson_estimate([(0.078, 2.43), (0.039, 2.42)]) is None,
      "two levels: no estimate")
sys.exit(1 if failures else 0)
