#!/usr/bin/python3
"""Plot the final shape of a column run over its initial shape.

    /usr/bin/python3 scripts/plot_column.py OUTPUT_DIRECTORY [--time-series]

Reads OUTPUT/initial_surface.csv and OUTPUT/free_surface.csv (the zero
contour of the level set, x,y), OUTPUT/moving_region.csv (the lattice of
the initial column with the flag 'moved faster than the rupture threshold')
and OUTPUT/summary.json (the fitted rupture line), and writes
OUTPUT/final_shape.png; with --time-series also OUTPUT/runout.png (front
and height against time from time_series.csv).
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_xy(path):
    xs, ys = [], []
    with open(path) as f:
        for row in csv.DictReader(f):
            xs.append(float(row["x"]))
            ys.append(float(row["y"]))
    return xs, ys


def closed(xs, ys):
    """The granular region's outline: the surface closed along the axis
    and the base (the surface runs from the axis to the base)."""
    if not xs:
        return xs, ys
    return [0.0] + xs + [xs[-1], 0.0, 0.0], [ys[0]] + ys + [0.0, 0.0, ys[0]]


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    summary = {}
    if os.path.exists(os.path.join(out, "summary.json")):
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    fig, ax = plt.subplots(figsize=(9, 3.2))
    moving = os.path.join(out, "moving_region.csv")
    if os.path.exists(moving):
        mx, my, sx, sy = [], [], [], []
        with open(moving) as f:
            for row in csv.DictReader(f):
                (mx if row["moved"] == "1" else sx).append(float(row["x0"]))
                (my if row["moved"] == "1" else sy).append(float(row["y0"]))
        ax.scatter(mx, my, s=2, c="tab:orange", label="moved > threshold")
        ax.scatter(sx, sy, s=2, c="tab:gray", label="static")
    xi, yi = read_xy(os.path.join(out, "initial_surface.csv"))
    ax.plot(*closed(xi, yi), "k--", lw=1, label="t = 0")
    xf, yf = read_xy(os.path.join(out, "free_surface.csv"))
    ax.fill(*closed(xf, yf), color="tab:red", alpha=0.35,
            label="t = %.3g" % summary.get("t_end", float("nan")))
    ax.plot(*closed(xf, yf), "tab:red", lw=1.2)
    if summary.get("rupture_angle_deg") is not None:
        x0 = summary["rupture_line_base_x"]
        H0 = summary.get("height_initial", 1.0)
        import math
        s = -1.0 / math.tan(math.radians(summary["rupture_angle_deg"]))
        ax.plot([x0, x0 + s * H0], [0, H0], "b:", lw=1.5,
                label="rupture line %.1f deg (Eq. 5: %.1f)"
                % (summary["rupture_angle_deg"],
                   summary.get("rupture_angle_eq5_deg", float("nan"))))
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_xlim(0, max(xf + xi + [1.0]) * 1.1)
    ax.set_ylim(0, max(yf + yi + [1.0]) * 1.15)
    ax.set_title("%s: runout %.3f (R0 %.3g), %s"
                 % (summary.get("case", out),
                    summary.get("runout_final", float("nan")),
                    summary.get("runout_initial", float("nan")),
                    summary.get("verdict", "")))
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "final_shape.png"), dpi=150)

    if "--time-series" in sys.argv:
        t, xf_t, h_t = [], [], []
        with open(os.path.join(out, "time_series.csv")) as f:
            for row in csv.DictReader(f):
                t.append(float(row["time"]))
                xf_t.append(float(row["runout"]))
                h_t.append(float(row["height"]))
        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.plot(t, xf_t, label="front x_f")
        ax.plot(t, h_t, label="height")
        ax.set_xlabel("t / sqrt(R0/g)")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(out, "runout.png"), dpi=150)
    return 0


if __name__ == "__main__":
    sys.exit(main())
