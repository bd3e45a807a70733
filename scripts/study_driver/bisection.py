"""Parallel bisection (k-section) of a stability threshold: the bracket
[stable bound, unstable bound] is cut at k interior points per round, all
run at once; the bracket moves to the first change of verdict along the
points, and the rounds go on until its width is within the relative
tolerance of its larger end."""
import math

from . import prm


class Bisection:
    """The threshold of one grid case.

    points() gives the values of the next round (none once the bracket is
    narrow enough, or after a failed case), record() takes the rows of a
    round in the order of its points, result() is the row of
    thresholds.csv."""

    def __init__(self, base_case, settings, k):
        self.base_case, self.settings, self.k = base_case, settings, k
        self.lo, self.hi = settings["stable"], settings["unstable"]
        self.rounds = 0
        self.error = None

    def narrow_enough(self):
        tol = self.settings["tolerance"]
        return abs(self.hi - self.lo) <= tol * max(abs(self.lo),
                                                   abs(self.hi))

    def points(self):
        if self.error or self.narrow_enough():
            return []
        lo, hi, k = self.lo, self.hi, self.k
        return [lo + (hi - lo) * (i + 1) / (k + 1) for i in range(k)]

    def case(self, point):
        return dict(self.base_case,
                    **{self.settings["parameter"]: prm.format_value(point)})

    def record(self, points, rows):
        self.rounds += 1
        for r in rows:
            if "stable" not in r:
                self.error = (f"case {r.get('case_dir')} {r.get('status')}: "
                              f"{r.get('error', '')}")
                return
        new_lo, new_hi = self.lo, self.hi
        for p, r in zip(points, rows):
            if r["stable"] is True or str(r["stable"]).lower() == "true":
                new_lo = p
            else:
                new_hi = p
                break
        self.lo, self.hi = new_lo, new_hi

    def rounds_left(self):
        """Rounds still needed (each cuts the bracket k + 1 times)."""
        if self.error or self.narrow_enough():
            return 0
        target = self.settings["tolerance"] * max(abs(self.lo), abs(self.hi))
        return max(1, math.ceil(math.log(abs(self.hi - self.lo) / target)
                                / math.log(self.k + 1)))

    def result(self):
        row = dict(self.base_case)
        row.update(parameter=self.settings["parameter"], stable_bound=self.lo,
                   unstable_bound=self.hi, threshold=0.5 * (self.lo + self.hi),
                   uncertainty=0.5 * abs(self.hi - self.lo))
        if self.error:
            row.update(status="failed", error=self.error)
        return row
