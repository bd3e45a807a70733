#!/usr/bin/python3
"""Figures of slump's studies (the paper's Figs. 3, 5, 6, 9, 10, 11, 12).

Each figure function takes the study's output directory and its rows (one
dict per run: the swept parameters and the run's summary.json) and writes a
PNG (and, where a number is fitted, a JSON beside it). `make(name, ...)`
dispatches by name; `fit_boundary_slope` is the boundary fit of Fig. 10,
used by the report too.
"""
import csv
import io
import json
import math
import os
import random
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STABLE = dict(marker="s", color="tab:blue", label="stable")
COLLAPSED = dict(marker="D", color="tab:red", label="collapsed")


def _num(row, key):
    try:
        v = float(row[key])
        return v if math.isfinite(v) else None
    except (KeyError, TypeError, ValueError):
        return None


def is_stable(row):
    v = row.get("stable")
    return v is True or str(v).lower() == "true"


def _done(rows):
    return [r for r in rows if "stable" in r]


def boundary_points(rows):
    """(bond, H0/d, stable) of the finished discrete runs among rows, the
    input of fit_boundary_slope()."""
    pts = [(_num(r, "bond"), _num(r, "H0_over_d"), is_stable(r))
           for r in _done(rows)]
    return [p for p in pts if p[0] is not None and p[1] is not None]


# -------------------------------------------------------------------------
def fit_boundary_slope(points, n_bootstrap=400, seed=1):
    """Fit k of the boundary H0/d = k Bond through the origin.

    points: list of (bond, height_over_d, stable). A column is predicted
    stable when H0/d < k Bond, i.e. when r = H0/(d Bond) < k. The fit is the
    maximum-margin separator in log r: among the values of k with the fewest
    misclassified runs, the geometric middle of the widest such interval.
    Its uncertainty is the standard deviation of the same fit over bootstrap
    resamples of the runs. Cohesionless runs (Bond = 0) carry no information
    on k (every column of finite height is predicted unstable) and are
    counted only as a check.
    """
    data = [(h / b, s) for b, h, s in points if b > 0 and h > 0]
    if not data or all(s for _, s in data) or not any(s for _, s in data):
        return None

    def fit(sample):
        rs = sorted(set(r for r, _ in sample))
        # candidate thresholds: between consecutive distinct ratios
        cands = [rs[0] * 0.5] + [math.sqrt(a * b) for a, b in zip(rs, rs[1:])] \
            + [rs[-1] * 2.]
        errs = [sum((r < k) != s for r, s in sample) for k in cands]
        best = min(errs)
        # widest run of consecutive optimal candidates, in log r
        i, best_span, best_k = 0, -1., cands[0]
        while i < len(cands):
            if errs[i] == best:
                j = i
                while j + 1 < len(cands) and errs[j + 1] == best:
                    j += 1
                lo = rs[i - 1] if i > 0 else cands[i]
                hi = rs[j] if j < len(rs) else cands[j]
                span = math.log(hi / lo)
                if span > best_span:
                    best_span, best_k = span, math.sqrt(lo * hi)
                i = j + 1
            else:
                i += 1
        return best_k, best

    k, misclassified = fit(data)
    rng = random.Random(seed)
    boot = []
    for _ in range(n_bootstrap):
        sample = [data[rng.randrange(len(data))] for _ in data]
        if any(s for _, s in sample) and not all(s for _, s in sample):
            boot.append(fit(sample)[0])
    mean = sum(boot) / len(boot)
    std = math.sqrt(sum((b - mean) ** 2 for b in boot) / max(len(boot) - 1, 1))
    return dict(slope=k, uncertainty=std, misclassified=misclassified,
                n_runs=len(data), method="maximum-margin in log(H0/(d Bond)), "
                "bootstrap standard deviation")


# -------------------------------------------------------------------------
def fig9(out, rows, thresholds=None):
    """dY against dX, log-log, stable and slumping marked (Fig. 9)."""
    fig, ax = plt.subplots(figsize=(5, 4))
    for style, keep in ((STABLE, True), (COLLAPSED, False)):
        pts = [(_num(r, "dX"), _num(r, "dY")) for r in _done(rows)
               if is_stable(r) == keep]
        pts = [(max(x, 1e-6), max(y, 1e-6)) for x, y in pts
               if x is not None and y is not None]
        if pts:
            ax.scatter(*zip(*pts), facecolors="none", edgecolors=style["color"],
                       marker=style["marker"], label=style["label"])
    ax.axhline(0.1, ls="--", color="gray", label="dY = 0.1")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Delta X$")
    ax.set_ylabel(r"$\Delta Y$")
    ax.legend()
    return _save(fig, out, "fig9_dY_vs_dX.png")


def fig10(out, rows, thresholds=None):
    """H0/d against Bond with the fitted boundary (Fig. 10), and Eq. 20."""
    pts = boundary_points(rows)
    fit = fit_boundary_slope(pts)
    fig, ax = plt.subplots(figsize=(5, 4))
    for style, keep in ((STABLE, True), (COLLAPSED, False)):
        sel = [(b, h) for b, h, s in pts if s == keep]
        if sel:
            ax.scatter(*zip(*sel), facecolors="none", edgecolors=style["color"],
                       marker=style["marker"], label=style["label"])
    bmax = max([b for b, _, _ in pts] + [1.])
    ax.plot([0, bmax], [0, 0.45 * bmax], "k-", lw=0.8,
            label="paper: $H_0/d = 0.45\\,B_{ond}$")
    if fit:
        ax.plot([0, bmax], [0, fit["slope"] * bmax], "g--",
                label=f"fit: $k = {fit['slope']:.3f} \\pm "
                      f"{fit['uncertainty']:.3f}$")
        with open(os.path.join(out, "fig10_boundary.json"), "w") as f:
            json.dump(fit, f, indent=2)
    ax.set_xlabel(r"$B_{ond}$")
    ax.set_ylabel(r"$H_0/d$")
    ax.legend(fontsize=8)
    return _save(fig, out, "fig10_stability_map.png")


def fig12(out, rows, thresholds=None):
    """Z_c (and phi) against Bond (Fig. 12)."""
    pts = sorted((_num(r, "bond"), _num(r, "Zc"), _num(r, "phi"))
                 for r in _done(rows) if _num(r, "bond") is not None
                 and _num(r, "Zc") is not None)
    fig, ax = plt.subplots(figsize=(5, 4))
    if pts:
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o",
                label="$Z_c$ (this work)")
    ax.plot([50, 125], [0.75, 1.3], "k*", ms=10, label="paper (Fig. 12)")
    ax.set_xlabel(r"$B_{ond}$")
    ax.set_ylabel(r"$Z_c$")
    if pts and all(p[2] is not None for p in pts):
        ax2 = ax.twinx()
        ax2.plot([p[0] for p in pts], [p[2] for p in pts], "g^", alpha=0.6)
        ax2.set_ylabel(r"$\phi$", color="g")
    ax.legend(fontsize=8)
    return _save(fig, out, "fig12_cohesive_contacts.png")


# slump-theory, the single source of every theory line drawn here (the
# formulas live in common/, never in this script): a caller that knows the
# build directory sets THEORY, else $SLUMP_THEORY, else the repository's
# build/.
THEORY = None


def theory_csv(mode, **flags):
    """Rows (dicts of floats) of `slump-theory --table` or `--map` for the
    given flags; None, with a warning, when slump-theory is not built."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    exe = (THEORY or os.environ.get("SLUMP_THEORY")
           or os.path.join(root, "build", "common", "slump-theory"))
    if not os.access(exe, os.X_OK):
        print(f"slump_figures: {exe} not found (build slump or set "
              "SLUMP_THEORY): the theory lines are left out", file=sys.stderr)
        return None
    text = subprocess.check_output(
        [exe, f"--{mode}"] + [f"--{k}={v}" for k, v in flags.items()],
        text=True)
    # No mechanism fits (+infinity): no point, rather than an axis to inf.
    return [{k: (float(v) if math.isfinite(float(v)) else math.nan)
             for k, v in r.items()}
            for r in csv.DictReader(io.StringIO(text))]


def _plot_theory(ax, rows, x, lines):
    """Plot columns of theory rows against column x; lines: (column,
    matplotlib format, label)."""
    for key, fmt, label in lines if rows else []:
        ax.plot([r[x] for r in rows], [r[key] for r in rows], fmt,
                label=label, lw=1)


def _static_friction(row):
    """mu_s of a run: a swept entry of its row or, when the study fixes it
    (subsection Fixed, not in the row), the input its case record holds;
    0.38 (the default of the parameter files) only when neither says."""
    keys = ("Material model/mu(I)/Static friction", "Rheology/Static friction",
            "static_friction")
    for key in keys:
        if _num(row, key) is not None:
            return _num(row, key)
    record = os.path.join(row.get("case_dir", ""), "case.json")
    if os.path.exists(record):
        with open(record) as f:
            entries = json.load(f).get("input", {})
        for key in keys:
            if _num(entries, key) is not None:
                return _num(entries, key)
    return 0.38


def _column_point(row):
    """(l_c, H0, stable) of a continuum run (non-dimensional, R0 = 2)."""
    h = _num(row, "height_initial")
    ratio = _num(row, "cohesive_length_over_H0")
    if h is None or ratio is None:
        return None
    return ratio * h, h, is_stable(row)


def _time_series(row):
    path = os.path.join(row.get("case_dir", ""), "time_series.csv")
    if not os.path.exists(path):
        return None
    import csv
    with open(path) as f:
        data = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in data] for k in data[0]} if data else None


def fig6(out, rows, thresholds=None):
    """Continuum stability map: H0 against l_c (Fig. 6), with the theory
    lines of slump-theory --map for the solved half column (half width R0,
    symmetry plane): Eq. 3 (the plane law's wedge, which is also Davis's
    non-dilatant wedge of the 2-D invariant law), the invariant law's wedge
    and log spiral (upper bounds of the associated material), and the plane
    law's log spiral (Davis's spiral of the invariant law)."""
    pts = [p for p in map(_column_point, _done(rows)) if p]
    fig, ax = plt.subplots(figsize=(5, 4))
    for style, keep in ((STABLE, True), (COLLAPSED, False)):
        sel = [(lc, h) for lc, h, s in pts if s == keep]
        if sel:
            ax.scatter(*zip(*sel), marker=style["marker"], c=style["color"],
                       label=style["label"], s=18)
    mu = _static_friction(rows[0]) if rows else 0.38
    r0 = (_num(rows[0], "runout_initial") if rows else None) or 2.
    lmax = max([p[0] for p in pts] + [0.3]) * 1.1
    _plot_theory(ax, theory_csv("map", mu_s=mu, width=r0,
                                far_side="symmetry plane", map_max=lmax,
                                map_rows=12), "l_c", [
        ("H_c", "k--", f"Eq. 3 = Davis wedge ($\\mu_s$ = {mu})"),
        ("H_c_invariant", ":", "2-D invariant wedge"),
        ("H_c_spiral_invariant", "-", "2-D invariant log spiral"),
        ("H_c_spiral", "-.", "log spiral of Eq. 3 = Davis spiral")])
    ax.set_xlabel(rf"$\ell_c$  (same unit as $H_0$; $R_0 = {r0:g}$)")
    ax.set_ylabel(r"$H_0$")
    ax.set_xlim(0, lmax)
    ax.legend(fontsize=8)
    return _save(fig, out, "fig6_continuum_stability_map.png")


def fig3(out, rows, thresholds=None):
    """Runout against time for several eta_max, and the final creep velocity
    of the front against eta_max (Fig. 3 and its inset)."""
    fig, (ax, inset) = plt.subplots(1, 2, figsize=(9, 4))
    creep = []
    def _eta_max(r):
        # The key of the study's parameter (the old schema's for studies
        # run before the mu(I) law had one schema).
        for key in ("Material model/mu(I)/Maximum viscosity",
                    "Rheology/Maximum viscosity"):
            if _num(r, key) is not None:
                return _num(r, key)
        return None
    for r in sorted(_done(rows), key=lambda r: _eta_max(r) or 0):
        eta = _eta_max(r)
        ts = _time_series(r)
        if ts is None or eta is None:
            continue
        ax.plot(ts["time"], ts["runout"], label=f"$\\eta_{{max}}$ = {eta:g}")
        # creep velocity: slope of the runout over the last 20 % of the run
        t, x = ts["time"], ts["runout"]
        t0 = t[-1] - 0.2 * (t[-1] - t[0])
        sel = [(a, b) for a, b in zip(t, x) if a >= t0]
        if len(sel) > 2:
            v = (sel[-1][1] - sel[0][1]) / (sel[-1][0] - sel[0][0])
            creep.append((eta, abs(v)))
    ax.set_xlabel(r"$t / \sqrt{R_0/g}$")
    ax.set_ylabel("runout")
    ax.legend(fontsize=8)
    if creep:
        inset.loglog(*zip(*creep), "o-", label="measured")
        # The regularised law's creep: a plug of viscosity eta_max under a
        # load of order rho g H0 moves at ~ stress / eta_max, so v eta_max
        # is a constant; its geometric mean over the runs and the fitted
        # exponent of v against eta_max (-1 for that law).
        positive = [(e, v) for e, v in creep if v > 0. and e > 0.]
        if len(positive) >= 2:
            logs = [(math.log(e), math.log(v)) for e, v in positive]
            mx = sum(a for a, _ in logs) / len(logs)
            my = sum(b for _, b in logs) / len(logs)
            slope = (sum((a - mx) * (b - my) for a, b in logs)
                     / sum((a - mx) ** 2 for a, _ in logs))
            c = math.exp(my + mx)
            etas = [e for e, _ in positive]
            inset.loglog(etas, [c / e for e in etas], "k--",
                         label=f"{c:.2g} / $\\eta_{{max}}$ (fitted "
                               f"exponent {slope:.2f})")
            inset.legend(fontsize=7)
        with open(os.path.join(out, "fig3_creep.json"), "w") as f:
            json.dump([dict(eta_max=e, creep_velocity=v) for e, v in creep],
                      f, indent=2)
    inset.set_xlabel(r"$\eta_{max}$")
    inset.set_ylabel("final front velocity")
    return _save(fig, out, "fig3_runout_eta_max.png")


def fig5(out, rows, thresholds=None):
    """Rupture angle against mu_s, dry and cohesive (Fig. 5), with the
    lines of slump-theory --table: Coulomb (Eq. 5 for the plane law), the
    velocity characteristics of a non-dilatant material (Roscoe, 45 deg),
    Arthur's intermediate angle, and the chord of the critical log
    spiral."""
    fig, ax = plt.subplots(figsize=(5, 4))
    groups = {}
    for r in _done(rows):
        a = _num(r, "rupture_angle_deg")
        if a is None:
            continue
        lc = _num(r, "cohesive_length_over_H0") or 0.
        groups.setdefault(lc, []).append((_static_friction(r), a))
    for lc, pts in sorted(groups.items()):
        pts.sort()
        ax.plot(*zip(*pts), "s" if lc == 0 else "D",
                label="no cohesion" if lc == 0 else f"$\\ell_c/H_0$ = {lc:g}")
    _plot_theory(ax, theory_csv("table", table_min=0, table_max=0.8,
                                table_rows=9), "mu_s", [
        ("alpha_deg", "r--", "Eq. 5 (Coulomb, plane law)"),
        ("alpha_invariant_deg", "r:", "Coulomb, 2-D invariant law"),
        ("alpha_arthur_deg", "b-.", "Arthur, plane law"),
        ("alpha_arthur_invariant_deg", "b:", "Arthur, invariant law"),
        ("alpha_roscoe_deg", "k-", r"Roscoe ($\psi$ = 0): 45$^\circ$"),
        ("alpha_spiral_chord_invariant_deg", "g-",
         "log-spiral chord, invariant law")])
    ax.set_xlabel(r"$\mu_s$")
    ax.set_ylabel(r"rupture angle $\alpha$ (deg)")
    ax.legend(fontsize=8)
    return _save(fig, out, "fig5_rupture_angle.png")


def mesh_table(out, rows, thresholds=None):
    """Markdown table of the mesh study (runout, the deposit's front,
    height, rupture angle and cost against the finest cell), and the
    Richardson estimate of the deposit's front: the largest x of the
    contour bounding the largest connected granular region
    (runout_connected_final), which leaves out the sub-cell lenses of
    grains the level set can leave detached ahead of the toe; the largest
    x of the whole contour (runout_final) jumps onto them. Runs written
    before that measure existed fall back to runout_final."""
    def front(r):
        v = _num(r, "runout_connected_final")
        return v if v is not None else _num(r, "runout_final")

    lines = ["| max level | finest cell | runout (whole contour) | "
             "front of the deposit | height | rupture angle (deg) | "
             "area drift | steps | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(_done(rows), key=lambda r: _num(
            r, "Mesh refinement/Maximum level") or 0):
        def f(k, fmt):
            v = _num(r, k)
            return format(v, fmt) if v is not None else "-"
        lines.append(f"| {r.get('Mesh refinement/Maximum level')} | "
                     f"{f('finest_cell', '.4g')} | {f('runout_final', '.4f')} |"
                     f" {f('runout_connected_final', '.4f')} |"
                     f" {f('height_final', '.4f')} | "
                     f"{f('rupture_angle_deg', '.1f')} | "
                     f"{f('area_drift', '.2e')} | {r.get('n_steps')} | "
                     f"{f('wall_time_s', '.1f')} |")
    levels = sorted((_num(r, "finest_cell"), front(r))
                    for r in _done(rows)
                    if _num(r, "finest_cell") and front(r))
    estimate = richardson_estimate(levels[::-1])
    if estimate:
        lines += ["", _richardson_sentence(estimate)]
        with open(os.path.join(out, "mesh_convergence.json"), "w") as fh:
            json.dump(estimate, fh, indent=2)
    elif len(levels) >= 3:
        values = ", ".join(f"{v:.4f}" for _, v in levels[::-1][-3:])
        lines += ["", f"No Richardson estimate: the deposit's front on the "
                  f"three finest levels ({values}) is not in the asymptotic "
                  f"range (the differences change sign or do not shrink)."]
    path = os.path.join(out, "mesh_table.md")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


def richardson_estimate(levels):
    """Richardson extrapolation of a quantity f(h) to h = 0 from its values
    on the three finest of @p levels, a list of (h, f) ordered from the
    coarsest to the finest cell with h halved each time. For
    f(h) = f_0 + C h^p the observed order is p = log2(d_c / d_f) with
    d_c = f(4h) - f(2h), d_f = f(2h) - f(h), and f_0 = f(h) - d_f / (2^p - 1).
    Returns None unless the differences have one sign and shrink (the
    asymptotic range); otherwise a dict with the order, the extrapolated
    value, its error estimate |f_0 - f(h)| (the distance the finest mesh
    is from the limit if the order holds) and the grid convergence index
    of Roache (1994), 1.25 |d_f| / (2^p - 1), the conventional uncertainty
    of the finest value."""
    if len(levels) < 3:
        return None
    (h2, f2), (h1, f1), (h0, f0) = levels[-3:]
    if not (abs(h2 / h1 - 2.) < 1e-6 and abs(h1 / h0 - 2.) < 1e-6):
        return None
    d_coarse, d_fine = f2 - f1, f1 - f0
    if d_coarse * d_fine <= 0. or abs(d_fine) >= abs(d_coarse):
        return None
    order = math.log2(d_coarse / d_fine)
    extrapolated = f0 - d_fine / (2. ** order - 1.)
    return dict(finest_cells=[h2, h1, h0], values=[f2, f1, f0],
                observed_order=order, extrapolated=extrapolated,
                error_of_finest=abs(extrapolated - f0),
                grid_convergence_index=1.25 * abs(d_fine) / (2. ** order - 1.),
                first_order_extrapolated=f0 - d_fine)


def _richardson_sentence(e, formal_order=2.):
    """The estimate in words; an observed order above @p formal_order (the
    smeared interface, of a width proportional to h, makes the front at
    best second order) means the coarsest level is not yet asymptotic, and
    the first-order estimate then bounds the limit from the other side."""
    text = (f"Richardson from the three finest levels (cells "
            f"{e['finest_cells'][0]:.4g}, {e['finest_cells'][1]:.4g}, "
            f"{e['finest_cells'][2]:.4g}): observed order "
            f"{e['observed_order']:.2f}, runout at h -> 0 "
            f"{e['extrapolated']:.4f}, the finest mesh "
            f"{e['error_of_finest']:.1e} from it (grid convergence index "
            f"{e['grid_convergence_index']:.1e}).")
    if e["observed_order"] > formal_order:
        low, high = sorted((e["extrapolated"], e["first_order_extrapolated"]))
        text += (f" The order exceeds {formal_order:g}, so the coarsest of "
                 f"the three is not in the asymptotic range: with order 1 "
                 f"the limit is {e['first_order_extrapolated']:.4f}, and "
                 f"the runout at h -> 0 is {(low + high) / 2:.4f} +- "
                 f"{(high - low) / 2:.4f}.")
    return text


def adaptive_mesh(out, rows, thresholds=None):
    """Markdown table of the adaptive-mesh study, one row per bulk criterion
    (Mesh refinement/Static bulk level: 0 = the whole granular phase at the
    finest level). A grid study (the reference collapse) gives cells, wall
    time, front at t = 5, rupture angle and area drift, and the changes of
    front and angle from the whole-phase run; a bisection (the threshold)
    gives H_c/l_c with its bracket, the runs and the mean wall time and final
    cells of its stable runs. Writes adaptive_mesh.md (or adaptive_mesh_threshold.md
    for a bisection)."""
    key = "Mesh refinement/Static bulk level"

    def label(level):
        return "whole phase" if not level else f"static bulk at level {level:g}"

    lines = []
    if thresholds:
        lc = next((p[0] for p in map(_column_point, _done(rows)) if p), None)
        lines += ["| bulk criterion | H_c/l_c | runs | stable runs: mean wall (s) "
                  "| mean final cells |", "|---|---|---|---|---|"]
        for t in sorted(thresholds, key=lambda t: _num(t, key) or 0):
            level = _num(t, key)
            mine = [r for r in _done(rows) if _num(r, key) == level]
            stable = [r for r in mine if is_stable(r)]

            def mean(k):
                return (sum(_num(r, k) or 0 for r in stable) / len(stable)
                        if stable else None)
            wall, cells = mean("wall_time_s"), mean("final_cells")
            value = (f"{float(t['threshold']) / lc:.3f} +- "
                     f"{float(t['uncertainty']) / lc:.3f}"
                     if lc and "error" not in t else "-")
            lines.append(f"| {label(level)} | {value} | {len(mine)} | "
                         + (f"{wall:.1f}" if wall is not None else "-")
                         + " | " + (f"{cells:.0f}" if cells is not None else "-")
                         + " |")
        name = "adaptive_mesh_threshold.md"
    else:
        done = sorted(_done(rows), key=lambda r: _num(r, key) or 0)
        whole = next((r for r in done if not _num(r, key)), None)

        def change(r, k, fmt):
            if whole is None or _num(r, k) is None or _num(whole, k) is None:
                return "-"
            return format(_num(r, k) - _num(whole, k), fmt)
        lines += ["| bulk criterion | max cells | final cells | steps | wall (s) "
                  "| front at t = 5 | change | rupture angle (deg) | change "
                  "| area drift | unconverged steps |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in done:
            lines.append(
                f"| {label(_num(r, key))} | {r.get('max_cells')} | "
                f"{r.get('final_cells')} | {r.get('n_steps')} | "
                f"{_num(r, 'wall_time_s'):.1f} | "
                f"{_num(r, 'runout_final'):.5f} | "
                f"{change(r, 'runout_final', '+.1e')} | "
                f"{_num(r, 'rupture_angle_deg'):.2f} | "
                f"{change(r, 'rupture_angle_deg', '+.2f')} | "
                f"{_num(r, 'area_drift'):.2e} | "
                f"{r.get('steps_not_converged')} |")
        name = "adaptive_mesh.md"
    path = os.path.join(out, name)
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return path


def _bisects_cohesion(threshold):
    return threshold.get("parameter", "").endswith("Cohesive length over H0")


def _threshold_ratio(threshold, fixed):
    """(H_c/l_c, its uncertainty, l_c at the threshold) of one bisection's
    threshold, `fixed` being what the line holds fixed: on the vertical
    line of Fig. 6 (H0 bisected) the cohesive length l_c, H_c/l_c =
    threshold / l_c; on the horizontal line (l_c/H0 bisected) the height
    H0, H_c/l_c = 1 / threshold, with the uncertainty u / threshold^2."""
    x, u = float(threshold["threshold"]), float(threshold["uncertainty"])
    if _bisects_cohesion(threshold):
        return 1. / x, u / x ** 2, x * fixed
    return x / fixed, u / fixed, fixed


def threshold_levels(out, rows, thresholds=None):
    """The threshold H_c/l_c of a bisection per finest mesh level against
    the finest cell h, on either line of Fig. 6 (_threshold_ratio), with the
    theory lines of slump-theory --map at the study's l_c (Eq. 3 = Davis's
    wedge, the invariant law's wedge and log spiral), and its extrapolation
    to h = 0: first order from the two finest levels (x_0 = 2 x_h - x_2h for
    halved cells), and, with three levels, the observed order and limit of
    richardson_estimate. Writes threshold_levels.json."""
    cell = {}
    for r in _done(rows):
        level, h = _num(r, "Mesh refinement/Maximum level"), _num(r, "finest_cell")
        if level is not None and h:
            cell[int(level)] = h
    points = [p for p in map(_column_point, _done(rows)) if p]
    vertical = not any(map(_bisects_cohesion, thresholds or []))
    # What the line holds fixed: l_c on the vertical line, H0 on the other.
    fixed = (points[0][0] if vertical else points[0][1]) if points else None
    pts, lc = [], None
    for t in thresholds or []:
        level = _num(t, "Mesh refinement/Maximum level")
        if level is None or "error" in t or int(level) not in cell or not fixed:
            continue
        value, uncertainty, lc = _threshold_ratio(t, fixed)
        pts.append((int(level), cell[int(level)], value, uncertainty))
    pts.sort()
    summary = dict(line="vertical (H0 bisected)" if vertical
                   else "horizontal (l_c bisected)",
                   l_c=lc, levels=[dict(level=l, finest_cell=h, H_c_over_l_c=v,
                                        uncertainty=u)
                                   for l, h, v, u in pts])
    fig, ax = plt.subplots(figsize=(5, 4))
    if pts:
        ax.errorbar([p[1] for p in pts], [p[2] for p in pts],
                    yerr=[p[3] for p in pts], fmt="o", capsize=3,
                    label="continuum (bisection)")
    if len(pts) >= 2:
        (_, h1, x1, u1), (_, h0, x0, u0) = pts[-2], pts[-1]
        first = x0 + (x0 - x1) * h0 / (h1 - h0)
        summary["extrapolated_first_order"] = first
        summary["extrapolated_uncertainty"] = abs(first - x0) + u0 + u1
        ax.plot([0, h0, h1], [first, x0, x1], "C0:", lw=1,
                label=f"first order to h = 0: {first:.2f}")
    estimate = richardson_estimate([(p[1], p[2]) for p in pts])
    if estimate:
        # The observed order of differences no larger than the bisection's
        # brackets is noise: it is kept only when each difference exceeds
        # twice the sum of the two uncertainties it is made of.
        u = [p[3] for p in pts[-3:]]
        d = [pts[-3][2] - pts[-2][2], pts[-2][2] - pts[-1][2]]
        resolved = (abs(d[0]) > 2. * (u[0] + u[1])
                    and abs(d[1]) > 2. * (u[1] + u[2]))
        summary["observed_order"] = estimate["observed_order"]
        summary["observed_order_resolved"] = resolved
        if resolved:
            summary["extrapolated_observed_order"] = estimate["extrapolated"]
    mu = _static_friction(rows[0]) if rows else 0.38
    summary["mu_s"] = mu
    r0 = (_num(rows[0], "runout_initial") if rows else None) or 2.
    theory = theory_csv("map", mu_s=mu, width=r0, far_side="symmetry plane",
                        map_max=lc or 0.2, map_rows=2) if lc else None
    if theory:
        top = theory[-1]
        for key, color, style, label in (
                ("H_c", "k", "--", "Eq. 3 = Davis wedge"),
                ("H_c_invariant", "C1", ":", "2-D invariant wedge"),
                ("H_c_spiral_invariant", "C2", "-",
                 "2-D invariant log spiral")):
            ax.axhline(top[key] / lc, ls=style, color=color, lw=1,
                       label=f"{label}: {top[key] / lc:.2f}")
            summary[key + "_over_l_c"] = top[key] / lc
    ax.set_xlabel("finest cell h (same unit as $H_0$)")
    ax.set_ylabel(r"$H_c / \ell_c$")
    ax.set_xlim(left=0)
    ax.legend(fontsize=7)
    with open(os.path.join(out, "threshold_levels.json"), "w") as f:
        json.dump(summary, f, indent=2)
    return _save(fig, out, "threshold_levels.png")


def threshold_convergence(summaries, out):
    """Every line of the map on one plot: H_c/l_c per finest level divided
    by Eq. 3 at its mu_s, from the threshold_levels.json of each study
    (summaries: [(label, summary)]), with the invariant law's log spiral
    and planar wedge of each mu_s as marks at h = 0 and the first-order
    extrapolations dotted. Writes threshold_convergence.png; returns its
    path and the Markdown table of every value."""
    fig, ax = plt.subplots(figsize=(6, 4.5))
    table = ["| line | mu_s | " + " | ".join(
        f"level {l}" for l in (4, 5, 6, 7)) + " | first order to h = 0 | "
        "Eq. 3 | invariant log spiral | invariant wedge |",
        "|---|---|" + "---|" * 8]
    for k, (label, s) in enumerate(summaries):
        eq3 = s.get("H_c_over_l_c")
        levels = s.get("levels", [])
        if not eq3 or not levels:
            continue
        color = f"C{k}"
        h = [l["finest_cell"] for l in levels]
        ax.errorbar(h, [l["H_c_over_l_c"] / eq3 for l in levels],
                    yerr=[l["uncertainty"] / eq3 for l in levels], fmt="o-",
                    color=color, capsize=3, label=label)
        first = s.get("extrapolated_first_order")
        if first is not None and len(levels) >= 2:
            ax.plot([0, h[-1]], [first / eq3, levels[-1]["H_c_over_l_c"] / eq3],
                    ":", color=color, lw=1)
        for key, marker in (("H_c_spiral_invariant_over_l_c", "_"),
                            ("H_c_invariant_over_l_c", "x")):
            if s.get(key):
                ax.plot([-0.004 * (k + 1)], [s[key] / eq3], marker,
                        color=color, ms=9, mew=2)
        by_level = {l["level"]: l for l in levels}
        cells = [f"{by_level[l]['H_c_over_l_c']:.3f} +- "
                 f"{by_level[l]['uncertainty']:.3f}" if l in by_level else "-"
                 for l in (4, 5, 6, 7)]
        extra = (f"{first:.2f} +- {s['extrapolated_uncertainty']:.2f}"
                 if first is not None and len(levels) >= 2 else "-")
        table.append(f"| {label} | {s.get('mu_s', '')} | " + " | ".join(cells)
                     + f" | {extra} | {eq3:.3f} | "
                     f"{s.get('H_c_spiral_invariant_over_l_c', 0):.3f} | "
                     f"{s.get('H_c_invariant_over_l_c', 0):.3f} |")
    ax.axhline(1., ls="--", color="k", lw=1, label="Eq. 3 (= Davis wedge)")
    ax.set_xlabel("finest cell h (same unit as $H_0$); marks at h < 0: "
                  "invariant log spiral (-), wedge (x)", fontsize=8)
    ax.set_ylabel(r"$H_c / H_c^{\mathrm{Eq.\,3}}$")
    ax.legend(fontsize=7)
    return _save(fig, out, "threshold_convergence.png"), "\n".join(table) + "\n"


def _rupture_key(threshold, window):
    """summary.json key of the rupture angle for a threshold factor and a
    detection window (0 or None: the whole run), as slump-fem writes it."""
    w = "run" if not window else f"{window:g}"
    return f"rupture_angle_deg_thr{threshold:g}_win{w}"


def rupture_sensitivity(out, rows, thresholds=None, reference=(1., 0.25),
                        eta_reference=100.):
    """The rupture angle against mu_s, as a function of what it is measured
    with: the detection window (threshold 1e-2 sqrt(g R0)), the threshold
    (window t <= 0.25) and eta_max (both at those), dry (top) and cohesive
    (bottom), against Eq. 5 (Coulomb), Arthur's angle and the velocity
    characteristics of a non-dilatant material (45 deg). Writes
    rupture_sensitivity.md, the table of every angle."""
    eta_key = "Material model/mu(I)/Maximum viscosity"
    done = [r for r in _done(rows) if _num(r, eta_key) is not None]
    lcs = sorted({_num(r, "cohesive_length_over_H0") or 0. for r in done})
    etas = sorted({_num(r, eta_key) for r in done})
    thresholds_f = sorted({float(k.split("_thr")[1].split("_win")[0])
                           for r in done for k in r
                           if k.startswith("rupture_angle_deg_thr")})
    windows = sorted({(0. if k.endswith("_winrun")
                       else float(k.split("_win")[1]))
                      for r in done for k in r
                      if k.startswith("rupture_angle_deg_thr")},
                     key=lambda w: w if w > 0 else math.inf)
    theory = theory_csv("table", table_min=0.15, table_max=0.75, table_rows=13)
    fig, axes = plt.subplots(len(lcs), 3, figsize=(13, 3.6 * len(lcs)),
                             squeeze=False, sharey=True)

    def curve(ax, lc, eta, threshold, window, label, style):
        pts = sorted((_static_friction(r), _num(r, _rupture_key(threshold,
                                                                window)))
                     for r in done
                     if (_num(r, "cohesive_length_over_H0") or 0.) == lc
                     and _num(r, eta_key) == eta)
        pts = [p for p in pts if p[1] is not None]
        if pts:
            ax.plot(*zip(*pts), style, label=label, ms=4)

    t_ref, w_ref = reference
    for i, lc in enumerate(lcs):
        kind = "dry" if lc == 0 else f"$\\ell_c/H_0$ = {lc:g}"
        for j, (title, series) in enumerate([
                (f"{kind}: window (threshold {t_ref:g}e-2)",
                 [(eta_reference, t_ref, w,
                   "whole run" if not w else f"t <= {w:g}") for w in windows]),
                (f"{kind}: threshold (t <= {w_ref:g})",
                 [(eta_reference, t, w_ref, f"{t:g}e-2 $\\sqrt{{gR_0}}$")
                  for t in thresholds_f]),
                (f"{kind}: $\\eta_{{max}}$ (threshold {t_ref:g}e-2, "
                 f"t <= {w_ref:g})",
                 [(e, t_ref, w_ref, f"$\\eta_{{max}}$ = {e:g}")
                  for e in etas])]):
            ax = axes[i][j]
            for k, (eta, t, w, label) in enumerate(series):
                curve(ax, lc, eta, t, w, label, "o-" if k % 2 else "s-")
            _plot_theory(ax, theory, "mu_s", [
                ("alpha_deg", "r--", "Eq. 5 (Coulomb)"),
                ("alpha_arthur_deg", "b-.", "Arthur"),
                ("alpha_roscoe_deg", "k-", r"Roscoe ($\psi$ = 0)")])
            ax.set_title(title, fontsize=9)
            ax.set_xlabel(r"$\mu_s$")
            if j == 0:
                ax.set_ylabel(r"rupture angle $\alpha$ (deg)")
            ax.legend(fontsize=7)
    lines = ["| l_c/H0 | eta_max | mu_s | Eq. 5 | "
             + " | ".join(f"{t:g}x, {'run' if not w else w}"
                          for t in thresholds_f for w in windows) + " |",
             "|" + "---|" * (4 + len(thresholds_f) * len(windows))]
    for r in sorted(done, key=lambda r: (_num(r, "cohesive_length_over_H0")
                                         or 0., _num(r, eta_key),
                                         _static_friction(r))):
        def f(v):
            return "-" if v is None else f"{v:.1f}"
        lines.append(
            f"| {_num(r, 'cohesive_length_over_H0') or 0:g} | "
            f"{_num(r, eta_key):g} | {_static_friction(r):g} | "
            f"{f(_num(r, 'rupture_angle_eq5_deg'))} | "
            + " | ".join(f(_num(r, _rupture_key(t, w)))
                         for t in thresholds_f for w in windows) + " |")
    with open(os.path.join(out, "rupture_sensitivity.md"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    return _save(fig, out, "rupture_sensitivity.png")


FIGURES = dict(fig3=fig3, fig5=fig5, fig6=fig6, fig9=fig9, fig10=fig10,
               fig12=fig12, mesh_table=mesh_table, adaptive_mesh=adaptive_mesh,
               threshold_levels=threshold_levels,
               rupture_sensitivity=rupture_sensitivity)


def make(name, out, rows, thresholds=None):
    if name not in FIGURES:
        raise KeyError(f"unknown figure '{name}' (known: "
                       f"{', '.join(sorted(FIGURES))})")
    return FIGURES[name](out, rows, thresholds)


def _save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
