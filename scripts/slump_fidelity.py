#!/usr/bin/python3
"""Discrete fidelity: how far each choice the paper leaves unstated moves the
discrete boundary slope k and the micro-structure (phi, Z, Z_c).

The fidelity studies (parameter_files/studies/study_dem_fidelity_*.prm) run
the reduced series B under one choice each; this module groups their runs by
setting, fits k per setting and per seed, summarises phi, Z and Z_c beside
the paper's values, scores each setting's micro-structure against the
paper's, draws the tornado plot (how far each choice moves k and l_c/d per
unit mean adhesion) and Fig. 12 for the 46 d column. slump_report.py calls
it; run alone it prints the tables:

    slump_fidelity.py [--runs DIR]
"""
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slump_figures  # noqa: E402

# The paper's micro-structure (Sec. III B and IV C, Fig. 12).
PAPER = dict(phi_prepared=(0.85, 0.03),      # "phi = 0.85 +- 0.03"
             Z=(3.25, 0.25),                 # "between 3 and 3.5"
             phi_bond=((100, 0.78), (125, 0.82)),
             zc_bond=((50, 0.75), (125, 1.3)),
             k=0.45)
# Eq. 11's pair mass over independent pairs of grains with d uniform in
# [4, 6] mm: the mean F_adh / (Bond m_p g) for runs whose summary.json
# predates adhesion_per_bond (doc/dem.md).
PAIR_MASS_RANDOM_PAIRS = 0.24677

# The reference choices, as summary.json and the study grids name them.
REFERENCE = {"bond_model": "range", "cohesion_range": 5e-5,
             "bond_normalisation": "pair mass",
             "preparation_friction": "frictional", "floor": "flat",
             "floor_bonds": True, "Time/Time step": 2e-4,
             "Solver/Tolerance": 1.666e-4}

# (study, the choice it varies, the keys of a setting, label of a setting)
STUDIES = (
    ("dem_fidelity_seeds", "realisation (4 seeds)", ()),
    ("dem_fidelity_range", "cohesion range (range model)",
     ("cohesion_range",)),
    ("dem_fidelity_bond_model", "bond model (and formation range)",
     ("bond_model", "cohesion_range")),
    ("dem_fidelity_normalisation", "Bond normalisation",
     ("bond_normalisation",)),
    ("dem_fidelity_preparation", "preparation (rain friction)",
     ("preparation_friction",)),
    ("dem_fidelity_floor", "rough floor (glued grains; bonds)",
     ("floor", "floor_bonds")),
    ("dem_fidelity_floor_bonds", "floor bonds (flat floor)",
     ("floor", "floor_bonds")),
    ("dem_fidelity_time_step", "time step", ("Time/Time step",)),
    ("dem_fidelity_tolerance", "NSGS tolerance", ("Solver/Tolerance",)),
)
# The 46 d column of series B for Fig. 12 (one study per candidate choice).
FIG12_STUDIES = ("dem_fidelity_fig12",)


# A row's numeric field, None when absent or not finite.
num = slump_figures._num


def value(row, key):
    """A setting's value in a row: summary field or grid column, else the
    reference (entries a study did not sweep)."""
    v = row.get(key)
    if v in (None, ""):
        return REFERENCE.get(key)
    if isinstance(REFERENCE.get(key), bool):
        return str(v).lower() == "true"
    if isinstance(REFERENCE.get(key), float):
        return float(v)
    return v


def label(key, v):
    if key == "cohesion_range":
        return f"range {v:g} m ({100 * v / 0.005:.2g} % of d)"
    if key == "bond_model":
        return f"{v} bonds"
    if key == "floor_bonds":
        return "floor bonds" if v else "no floor bonds"
    if key == "Time/Time step":
        return f"h = {v:g} s"
    if key == "Solver/Tolerance":
        return f"Quad {v:g}"
    return str(v)


def adhesion_per_bond(rows):
    """Mean F_adh / (Bond m_p g) over the cohesive runs (summary.json's
    adhesion_per_bond), and whether it was stated by the runs."""
    a = [num(r, "adhesion_per_bond") for r in rows
         if (num(r, "bond") or 0) > 0]
    a = [x for x in a if x is not None]
    if a:
        return statistics.mean(a), True
    norm = {r.get("bond_normalisation") for r in rows}
    if norm <= {"mean grain mass"}:
        return 1.0, False
    return PAIR_MASS_RANDOM_PAIRS, False


def paper_line(pairs, bond):
    (b0, v0), (b1, v1) = pairs
    return v0 + (v1 - v0) * (bond - b0) / (b1 - b0)


def mean_sd(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None, None
    return statistics.mean(xs), (statistics.stdev(xs) if len(xs) > 1
                                 else 0.)


class Setting:
    """The runs of one setting of one study, and their figures."""

    def __init__(self, study, name, rows):
        self.study, self.name = study, name
        self.rows = [r for r in rows if r.get("stable") not in (None, "")]
        pts = slump_figures.boundary_points(self.rows)
        self.fit = slump_figures.fit_boundary_slope(pts)
        seeds = sorted({r.get("Solver/Seed") for r in self.rows})
        self.per_seed = {}
        for s in seeds:
            f = slump_figures.fit_boundary_slope(slump_figures.boundary_points(
                [r for r in self.rows if r.get("Solver/Seed") == s]))
            if f:
                self.per_seed[s] = f["slope"]
        self.a, self.a_stated = adhesion_per_bond(self.rows)
        # One prepared column per size and seed: phi_prepared and Z at the
        # release do not depend on Bond; Z_c at the release does.
        self.phi_prepared = mean_sd(num(r, "phi_prepared") for r in self.rows)
        self.z_release = mean_sd(num(r, "Z_release") for r in self.rows
                                 if (num(r, "bond") or 0) > 0)
        standing = [r for r in self.rows if slump_figures.is_stable(r)
                    and (num(r, "bond") or 0) > 0]
        self.z_standing = mean_sd(num(r, "Z") for r in standing)
        self.phi_standing = mean_sd(num(r, "phi") for r in standing)
        self.zc_by_bond, self.zc_release_by_bond = {}, {}
        for r in standing:
            self.zc_by_bond.setdefault(num(r, "bond"), []).append(num(r, "Zc"))
        for r in self.rows:
            if (num(r, "bond") or 0) > 0 and num(r, "Zc_release") is not None:
                self.zc_release_by_bond.setdefault(num(r, "bond"), []).append(
                    num(r, "Zc_release"))
        self.slump_time = mean_sd(num(r, "wall_time_s") for r in self.rows)

    @property
    def k(self):
        return self.fit["slope"] if self.fit else None

    def seed_spread(self):
        ks = list(self.per_seed.values())
        return statistics.stdev(ks) if len(ks) > 1 else None

    def score(self):
        """Distance of the prepared packing from the paper's, in units of
        the paper's stated spread: phi_prepared against 0.85 +- 0.03 and Z
        at the release against 3-3.5 (3.25 +- 0.25); root mean square of
        the two. Z_c(Bond) is held against the paper's on the 46 d column
        of Fig. 12 itself (fig12_table): the paper's values at Bond 50-100
        are those of a column that slumped, which the reduced series cannot
        stand in for."""
        terms = []
        if self.phi_prepared[0] is not None:
            terms.append((self.phi_prepared[0] - PAPER["phi_prepared"][0])
                         / PAPER["phi_prepared"][1])
        if self.z_release[0] is not None:
            terms.append((self.z_release[0] - PAPER["Z"][0]) / PAPER["Z"][1])
        return math.sqrt(sum(t * t for t in terms) / len(terms)) if terms \
            else None


def read_rows(runs, study):
    import csv
    path = os.path.join(runs, study, "results.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return list(csv.DictReader(f))


def read_study(runs, study, keys, reference_rows=None):
    """The settings of a study; reference_rows (the reference runs of the
    seeds study, which the other studies do not re-run) become its first
    setting."""
    rows = read_rows(runs, study)
    if rows is None:
        return None
    if reference_rows:
        rows = reference_rows + rows
    groups = {}
    for r in rows:
        name = tuple((k, value(r, k)) for k in keys)
        groups.setdefault(name, []).append(r)
    return [Setting(study, name, g) for name, g in groups.items()]


def is_reference(setting):
    return all(REFERENCE.get(k) == v for k, v in setting.name)


def setting_label(setting):
    if not setting.name:
        return "reference"
    return ", ".join(label(k, v) for k, v in setting.name)


# ---------------------------------------------------------------- tables
def fmt(v, f=".3f"):
    return "-" if v is None else format(v, f)


def fmt_pm(pair, f=".3f"):
    m, s = pair
    return "-" if m is None else f"{m:{f}} +- {s:{f}}"


def study_table(settings, mu=0.3):
    """Markdown table: one line per setting."""
    wedge = math.sqrt(mu * mu + 1) - mu
    lines = ["| setting | k (bootstrap) | k per seed | misclassified | "
             "a = F_adh/(Bond m_p g) | k/a | l_c/d per unit F_adh/(m_p g) "
             "(Eq. 21, mu_s 0.3) | phi_prepared | Z at release | "
             "Z_c at release, Bond 20/50/80 | Z, phi (standing, end) | "
             "Z_c (standing, end), Bond 20/50/80 | score |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in settings:
        k = s.k
        seeds = ", ".join(f"{v:.3f}" for v in s.per_seed.values())
        def by_bond(d):
            bonds = sorted(d)
            if not bonds:
                return "-"
            # the reference grid's 20, 50, 80, or the study's own lowest,
            # middle and highest Bond
            pick = (20., 50., 80.) if {20., 50., 80.} <= set(bonds) else \
                (bonds[0], bonds[len(bonds) // 2], bonds[-1])
            return "/".join(fmt(statistics.mean(d[b]), ".2f") if d.get(b)
                            else "-" for b in pick)
        lines.append(
            f"| {setting_label(s)} | "
            + (f"{k:.3f} +- {s.fit['uncertainty']:.3f}" if k else "no fit")
            + f" | {seeds or '-'} | "
            + (str(s.fit["misclassified"]) if s.fit else "-")
            + f" | {s.a:.4f}{'' if s.a_stated else ' (assumed)'} | "
            + (f"{k / s.a:.2f}" if k else "-") + " | "
            + (f"{k / s.a * wedge / 4:.3f}" if k else "-") + " | "
            + f"{fmt_pm(s.phi_prepared)} | {fmt_pm(s.z_release, '.2f')} | "
            + f"{by_bond(s.zc_release_by_bond)} | "
            + f"{fmt(s.z_standing[0], '.2f')}, {fmt(s.phi_standing[0])} | "
            + f"{by_bond(s.zc_by_bond)} | {fmt(s.score(), '.1f')} |")
    return "\n".join(lines)


# ---------------------------------------------------------------- tornado
def tornado_bars(all_settings, a_ref, mu=0.3):
    """One bar per choice: (choice, k_lo, k_hi, labels of the extremes,
    lc_lo, lc_hi). k is expressed in the reference's Bond number (Eq. 11's
    pair mass: k / a * a_ref), so that a normalisation shows what it
    changes beyond the factor its convention puts on Bond; l_c/d is per
    unit F_adh/(m_p g), free of the convention. The realisation bar is the
    range of the per-seed fits."""
    wedge = math.sqrt(mu * mu + 1) - mu
    bars = []
    for (study, choice, _), settings in all_settings:
        if not settings:
            continue
        if study == "dem_fidelity_seeds":
            ks = settings[0].per_seed
            if len(ks) < 2:
                continue
            items = [(f"seed {s}", k, settings[0].a) for s, k in ks.items()]
        else:
            items = [(setting_label(s), s.k, s.a) for s in settings if s.k]
        if len(items) < 2:
            continue
        items = [(name, k / a * a_ref, a) for name, k, a in items]
        lo = min(items, key=lambda t: t[1])
        hi = max(items, key=lambda t: t[1])
        lcs = [k / a_ref * wedge / 4 for _, k, _ in items]
        bars.append(dict(choice=choice, k_lo=lo[1], k_hi=hi[1],
                         lo_label=lo[0], hi_label=hi[0],
                         lc_lo=min(lcs), lc_hi=max(lcs)))
    return sorted(bars, key=lambda b: b["k_hi"] - b["k_lo"])


def draw_tornado(bars, k_ref, lc_ref, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(13, 0.55 * len(bars) + 1.8),
                             sharey=True,
                             gridspec_kw=dict(width_ratios=(1.6, 1)))
    for ax, lo, hi, ref, paper, xlabel in (
            (axes[0], "k_lo", "k_hi", k_ref, PAPER["k"],
             "boundary slope k ($H_c/d = k\\,B_{ond}$, $B_{ond}$ of Eq. 11)"),
            (axes[1], "lc_lo", "lc_hi", lc_ref,
             PAPER["k"] * (math.sqrt(1.09) - 0.3) / 4,
             "$\\ell_c/d$ per unit $F_{adh}/(m_p g)$ (Eq. 21, $\\mu_s$ 0.3)")):
        for i, b in enumerate(bars):
            ax.barh(i, b[hi] - b[lo], left=b[lo], color="tab:blue",
                    alpha=0.6)
            if ax is axes[0]:
                ax.text(b[lo], i, b["lo_label"] + " ", ha="right",
                        va="center", fontsize=6)
                ax.text(b[hi], i, " " + b["hi_label"], ha="left",
                        va="center", fontsize=6)
        ax.axvline(ref, color="k", lw=1, label="reference choices")
        ax.axvline(paper, color="tab:red", ls="--", lw=1,
                   label="paper (k = 0.45; Eq. 21: 0.087 per Bond)")
        ax.set_xlabel(xlabel, fontsize=8)
        # log: the choices move k by factors (the range by 4)
        ax.set_xscale("log")
        if ax is axes[0]:  # room for the labels at the bars' ends
            ax.set_xlim(min(b[lo] for b in bars) / 3.5,
                        max(b[hi] for b in bars) * 3.5)
    axes[0].set_yticks(range(len(bars)))
    axes[0].set_yticklabels([b["choice"] for b in bars], fontsize=8)
    axes[1].legend(fontsize=7, loc="lower right")
    return save(fig, "Reduced series B (10, 16, 22 d): how far each "
                "unstated choice moves the boundary", path)


def save(fig, title, path):
    import matplotlib.pyplot as plt
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


# ---------------------------------------------------------------- Fig. 12
def fig12_rows(runs):
    return [r for study in FIG12_STUDIES for r in read_rows(runs, study) or []
            if r.get("stable") not in (None, "")]


def fig12_groups(rows):
    groups = {}
    keys = ("bond_model", "cohesion_range", "preparation_friction", "floor",
            "floor_bonds")
    for r in rows:
        name = tuple((k, value(r, k)) for k in keys)
        groups.setdefault(name, []).append(r)
    return groups


def fig12_table(groups):
    lines = ["| choices | Bond | verdict (dY) | phi | Z | Z_c | Z_c at the "
             "release | paper Z_c, phi |", "|---|---|---|---|---|---|---|---|"]
    for name, rows in groups.items():
        lab = ", ".join(label(k, v) for k, v in name
                        if REFERENCE.get(k) != v) or "reference"
        for r in sorted(rows, key=lambda r: num(r, "bond")):
            b = num(r, "bond")
            pz = paper_line(PAPER["zc_bond"], b) if 50 <= b <= 125 else None
            pp = paper_line(PAPER["phi_bond"], b) if 100 <= b <= 125 else None
            verdict = "stands" if slump_figures.is_stable(r) else "slumps"
            lines.append(
                f"| {lab} | {b:g} | {verdict} ({fmt(num(r, 'dY'))}) | "
                f"{fmt(num(r, 'phi'))} | {fmt(num(r, 'Z'), '.2f')} | "
                f"{fmt(num(r, 'Zc'), '.2f')} | "
                f"{fmt(num(r, 'Zc_release'), '.2f')} | "
                f"{fmt(pz, '.2f')}, {fmt(pp, '.2f')} |")
    return "\n".join(lines)


def draw_fig12(groups, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.8))
    for n, (name, rows) in enumerate(groups.items()):
        lab = ", ".join(label(k, v) for k, v in name
                        if REFERENCE.get(k) != v) or "reference choices"
        rows = sorted(rows, key=lambda r: num(r, "bond"))
        b = [num(r, "bond") for r in rows]
        for ax, key in ((a1, "Zc"), (a2, "phi")):
            ax.plot(b, [num(r, key) for r in rows], "o-", ms=4,
                    color=f"C{n}", label=lab)
            for x, r in zip(b, rows):
                if slump_figures.is_stable(r):
                    ax.plot(x, num(r, key), "s", mfc="none", ms=9,
                            color=f"C{n}")
    a1.plot(*zip(*PAPER["zc_bond"]), "k*--", ms=11, lw=0.8,
            label="paper (Fig. 12: 0.75 -> 1.3)")
    a2.plot(*zip(*PAPER["phi_bond"]), "k*--", ms=11, lw=0.8,
            label="paper (Sec. IV C: 0.78 -> 0.82)")
    a1.set_ylabel("$Z_c$ (tensile cohesive contacts per grain, at the end)")
    a2.set_ylabel("$\\phi$ (final deposit)")
    for ax in (a1, a2):
        ax.set_xlabel("$B_{ond}$")
        ax.legend(fontsize=6)
    return save(fig, "Fig. 12: the 46 d column of series B (squares: "
                "columns that stand)", path)


def load_all(runs):
    """[(study entry, [Setting])]: each study but the seeds study gets the
    reference runs of the seeds study with its own seeds (1 and 2): the same
    preparations and entries, so the same runs bit for bit."""
    seeds = read_rows(runs, "dem_fidelity_seeds") or []
    out = []
    for entry in STUDIES:
        study, _, keys = entry
        if study == "dem_fidelity_seeds":
            out.append((entry, read_study(runs, study, keys) or []))
            continue
        own = read_rows(runs, study)
        own_seeds = {r.get("Solver/Seed") for r in own or []}
        ref = [r for r in seeds if r.get("Solver/Seed") in own_seeds]
        out.append((entry, read_study(runs, study, keys, ref) or []))
    return out


def main(argv):
    runs = "runs"
    if len(argv) == 2 and argv[0] == "--runs":
        runs = argv[1]
    elif argv:
        print(__doc__)
        return 0 if argv[0] in ("-h", "--help") else 2
    for (study, choice, _), settings in load_all(runs):
        if settings:
            print(f"\n{study}: {choice}\n")
            print(study_table(settings))
    g = fig12_groups(fig12_rows(runs))
    if g:
        print("\nFig. 12\n")
        print(fig12_table(g))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
