#!/usr/bin/python3
"""slump-report: assemble every study's results into Markdown pages.

    slump_report.py [--runs DIR] [--out doc/report.md] [--build-dir build]
                    [--page all|main|fidelity]

--page fidelity writes only the discrete fidelity page (report_fidelity.md
beside --out: the fidelity studies' tables, the tornado plot, Fig. 12 of the
46 d column, k with its whole uncertainty, the bridge from the runs' mean
adhesion); main only report.md; all (default) both.

Reads the study output directories under --runs (default runs/, written by
slump_study.py with the parameter_files/studies/study_*.prm files), computes the
bridge (Eq. 17, 21) and Rumpf-Richefeu (Eq. 20, 22) from the measured
discrete slope, phi and Z_c with `slump-theory --json`, draws Fig. 11 (both
models on one map), copies the figures next to the page and writes a table
of every number beside the paper's value. Studies that have not been run are
listed as such, never invented.
"""
import csv
import json
import math
import os
import shutil
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import slump_fidelity  # noqa: E402
import slump_figures  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# The discrete series of Table II, and the reduced series B (two seeds)
# that stands in for B when the full one has not been run.
DISCRETE = ("dem_series_A", "dem_series_B", "dem_series_C",
            "dem_series_B_small")
# The page of the discrete fidelity studies, beside report.md.
FIDELITY_PAGE = "report_fidelity.md"


def law_entry(row, entry):
    """The value of a mu(I) entry in a study's row: Material model/mu(I)/
    ENTRY, or Rheology/ENTRY for studies run with the column's old schema."""
    for key in ("Material model/mu(I)/" + entry, "Rheology/" + entry):
        if row.get(key) not in (None, ""):
            return row[key]
    return None


def read_csv(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return list(csv.DictReader(f))


def read_json(path):
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


class Report:
    def __init__(self, runs, out, build_dir,
                 title="slump: reproduced results against the paper"):
        self.runs, self.out, self.build = runs, out, build_dir
        self.title = title
        self.fig_dir = os.path.join(os.path.dirname(out), "figures")
        os.makedirs(self.fig_dir, exist_ok=True)
        self.rows = []      # (quantity, this work, paper, note)
        self.sections = []  # markdown text blocks
        self.missing = []

    def theory(self, **flags):
        exe = os.path.join(self.build, "common", "slump-theory")
        args = [exe, "--json"] + [f"--{k}={v}" for k, v in flags.items()]
        return json.loads(subprocess.check_output(args))

    def study(self, name):
        d = os.path.join(self.runs, name)
        if not os.path.isdir(d):
            self.missing.append(name)
            return None
        return d

    def figure(self, study_dir, name, caption):
        src = os.path.join(study_dir, name)
        if os.path.exists(src):
            dst = os.path.join(self.fig_dir, os.path.basename(study_dir) + "_"
                               + name)
            shutil.copyfile(src, dst)
            rel = os.path.relpath(dst, os.path.dirname(self.out))
            self.sections.append(f"![{caption}]({rel})\n\n*{caption}*\n")

    def add(self, quantity, value, paper, note=""):
        self.rows.append((quantity, value, paper, note))

    # ---------------------------------------------------------- continuum
    def continuum(self):
        mu = 0.38
        th = self.theory(mu_s=mu)
        hc_eq3, hc_inv = th["critical_height_over_lc"], \
            th["critical_height_over_lc_invariant"]
        for name, label, note in (
                ("fem_threshold_height",
                 "continuum H_c/l_c, vertical line (l_c/R0 = 0.1)",
                 "bisection on H0"),
                ("fem_threshold_height_fine",
                 "continuum H_c/l_c, vertical line, finest level 6",
                 "mesh convergence of the threshold")):
            d = self.study(name)
            if not d:
                continue
            t = read_csv(os.path.join(d, "thresholds.csv"))
            if t:
                h, u = float(t[0]["threshold"]), float(t[0]["uncertainty"])
                self.add(label, f"{h / 0.2:.3f} +- {u / 0.2:.3f}",
                         f"Eq. 3: {hc_eq3:.3f}; 2-D invariant: {hc_inv:.3f}",
                         note)
            if name == "fem_threshold_height":
                self.figure(d, "fig6_continuum_stability_map.png",
                            "Fig. 6, vertical line: bisection runs")
        d = self.study("fem_threshold_cohesion")
        if d:
            t = read_csv(os.path.join(d, "thresholds.csv"))
            if t:
                x, u = float(t[0]["threshold"]), float(t[0]["uncertainty"])
                self.add("continuum H_c/l_c, horizontal line (H0 = 1)",
                         f"{1 / x:.3f} +- {u / x ** 2:.3f}",
                         f"Eq. 3: {hc_eq3:.3f}; 2-D invariant: {hc_inv:.3f}",
                         "bisection on l_c/H0")
        d = self.study("fem_threshold_friction")
        if d:
            for t in read_csv(os.path.join(d, "thresholds.csv")) or []:
                m = float(law_entry(t, "Static friction"))
                x, u = float(t["threshold"]), float(t["uncertainty"])
                thm = self.theory(mu_s=m)
                self.add(f"continuum H_c/l_c at mu_s = {m}",
                         f"{1 / x:.3f} +- {u / x ** 2:.3f}",
                         f"Eq. 3: {thm['critical_height_over_lc']:.3f}; "
                         f"invariant: "
                         f"{thm['critical_height_over_lc_invariant']:.3f}")
        d = self.study("fem_map")
        if d:
            self.figure(d, "fig6_continuum_stability_map.png",
                        "Fig. 6: continuum stability map")
        d = self.study("fem_eta_max")
        if d:
            creep = read_json(os.path.join(d, "fig3_creep.json")) or []
            for c in creep:
                self.add(f"final front velocity, eta_max = {c['eta_max']:g}",
                         f"{c['creep_velocity']:.2e}",
                         "changes by < ~1e-5 R0 for eta_max >= 100")
            self.figure(d, "fig3_runout_eta_max.png",
                        "Fig. 3: runout against time for several eta_max")
        for name, when in (("fem_rupture_angle", "moved over the run"),
                           ("fem_rupture_angle_early",
                            "moved by t = 0.25 sqrt(H0/g)")):
            d = self.study(name)
            if not d:
                continue
            for r in read_csv(os.path.join(d, "results.csv")) or []:
                if r.get("rupture_angle_deg") not in (None, "", "None"):
                    m = float(law_entry(r, "Static friction"))
                    lc = law_entry(r, "Cohesive length over H0")
                    self.add(f"rupture angle, mu_s = {m}, l_c/H0 = {lc} "
                             f"({when})",
                             f"{float(r['rupture_angle_deg']):.1f} deg",
                             f"Eq. 5: {math.degrees(math.atan(m)) / 2 + 45:.1f}"
                             " deg")
            self.figure(d, "fig5_rupture_angle.png",
                        f"Fig. 5: rupture angle against mu_s ({when})")
        d = self.study("fem_rupture_sensitivity")
        if d and os.path.exists(os.path.join(d, "rupture_sensitivity.md")):
            self.figure(d, "rupture_sensitivity.png",
                        "Rupture angle against mu_s for each detection "
                        "window, threshold and eta_max")
            self.sections.append(
                "**Rupture angle sensitivity** (level 5; angles in deg per "
                "threshold factor of 1e-2 sqrt(g R0) and detection window)"
                "\n\n" + open(os.path.join(d, "rupture_sensitivity.md")).read())
        for name, table, title in (
                ("fem_mesh", "mesh_table.md",
                 "**Mesh study** (reference case, t = 5)"),
                ("fem_adaptive_mesh", "adaptive_mesh.md",
                 "**Adaptive mesh** (reference case, level 5, t = 5)"),
                ("fem_adaptive_mesh_threshold", "adaptive_mesh_threshold.md",
                 "**Adaptive mesh: the threshold** (vertical line, level 5)")):
            d = self.study(name)
            if d and os.path.exists(os.path.join(d, table)):
                self.sections.append(title + "\n\n"
                                     + open(os.path.join(d, table)).read())

    def threshold_convergence(self):
        """The threshold against the mesh on every line of the map that has
        been bisected per level (the study_fem_threshold_levels*.prm
        studies): a row per line with its finest level and first-order
        limit, the table of every level and one figure of all lines."""
        summaries = []
        for name, label in (
                ("fem_threshold_levels", "vertical, mu_s = 0.38"),
                ("fem_threshold_levels_mu030", "vertical, mu_s = 0.3"),
                ("fem_threshold_levels_mu050", "vertical, mu_s = 0.5"),
                ("fem_threshold_levels_cohesion", "horizontal, mu_s = 0.38")):
            d = self.study(name)
            s = read_json(os.path.join(d, "threshold_levels.json")) if d \
                else None
            if not s or not s.get("levels"):
                continue
            summaries.append((label, s))
            finest = s["levels"][-1]
            note = f"finest level {finest['level']}"
            if s.get("extrapolated_first_order") is not None:
                note += (f"; first order to h = 0: "
                         f"{s['extrapolated_first_order']:.2f} +- "
                         f"{s['extrapolated_uncertainty']:.2f}")
            self.add(f"continuum H_c/l_c against the mesh, {label}",
                     f"{finest['H_c_over_l_c']:.3f} +- "
                     f"{finest['uncertainty']:.3f}",
                     f"Eq. 3: {s['H_c_over_l_c']:.3f}; invariant log spiral: "
                     f"{s['H_c_spiral_invariant_over_l_c']:.3f}; invariant "
                     f"wedge: {s['H_c_invariant_over_l_c']:.3f}", note)
        if not summaries:
            return
        path, table = slump_figures.threshold_convergence(summaries,
                                                          self.fig_dir)
        rel = os.path.relpath(path, os.path.dirname(self.out))
        self.sections.append(
            "**The threshold against the mesh** (H_c/l_c per finest level)\n\n"
            + table + f"\n![threshold against the mesh, every line]({rel})\n")

    # ----------------------------------------------------------- discrete
    def discrete(self):
        all_rows = []
        for name in DISCRETE:
            d = self.study(name)
            if not d:
                continue
            rows = [r for r in read_csv(os.path.join(d, "results.csv")) or []
                    if r.get("stable") not in (None, "")]
            all_rows += rows
            own = slump_figures.fit_boundary_slope(
                slump_figures.boundary_points(rows))
            if own:
                self.add(f"k, {name} alone",
                         f"{own['slope']:.3f} +- {own['uncertainty']:.3f}",
                         "0.45", f"{own['n_runs']} cohesive runs, "
                         f"{own['misclassified']} misclassified")
            for fig, cap in (("fig9_dY_vs_dX.png", f"Fig. 9 ({name})"),
                             ("fig10_stability_map.png", f"Fig. 10 ({name})"),
                             ("fig12_cohesive_contacts.png",
                              f"Fig. 12 ({name})")):
                self.figure(d, fig, cap)
        if not all_rows:
            return None
        fit = slump_figures.fit_boundary_slope(
            slump_figures.boundary_points(all_rows))
        if not fit:
            return None
        self.add("discrete boundary slope k (H_c/d = k Bond)",
                 f"{fit['slope']:.3f} +- {fit['uncertainty']:.3f}", "0.45",
                 f"{fit['n_runs']} cohesive runs, {fit['misclassified']} "
                 "misclassified; " + fit["method"])
        # The bridge (Eqs. 15-17, 21) and Rumpf-Richefeu (Eqs. 18-22) read
        # Bond as F_adh / (m_p g) with one mean grain mass m_p (Eq. 14); the
        # runs' F_adh is Bond a m_p g with a the mean the runs state
        # (summary.json adhesion_per_bond: about 1/4 for Eq. 11's pair
        # mass). So the bridge takes k/a, the slope per unit mean adhesion.
        a, stated = slump_fidelity.adhesion_per_bond(all_rows)
        k_eff = fit["slope"] / a
        self.add("mean adhesion per Bond number, a = <F_adh>/(Bond m_p g)",
                 f"{a:.4f}", "1 if Bond = F_adh/(m_p g) (Eq. 14)",
                 "from the runs' summary.json (adhesion_per_bond)" if stated
                 else "assumed: Eq. 11 over random pairs, d in [4, 6] mm")
        self.add("k per unit mean adhesion, k/a (H_c/d per F_adh/(m_p g))",
                 f"{k_eff:.3f} +- {fit['uncertainty'] / a:.3f}",
                 "0.45 (if the paper's Bond is per m_p g)")
        # Bridge, Eq. 17 and 21 with the mean force: l_c/d = k (sqrt(mu^2+1)
        # - mu)/4 per Bond, whatever the normalisation (it is Eq. 3 read
        # backwards), so its uncertainty is the slope's times that factor;
        # n = L/d depends on the normalisation through k/a.
        for mu, paper_n in ((0.3, "9 (9.38 from k = 0.45)"),
                            (0.5, "11 (11.30)")):
            j = self.theory(k=k_eff, bridge_mu=mu)
            fac = (math.sqrt(mu * mu + 1) - mu) / 4
            self.add(f"L = n d, n (mu_s = {mu}, Eq. 17, mean F_adh)",
                     f"{j['n']:.2f}", paper_n,
                     f"{j['n'] / a:.2f} with the runs' Bond read as "
                     "F_adh/(m_p g)")
            self.add(f"l_c/d per Bond (mu_s = {mu}, Eq. 21)",
                     f"{j['lc_over_d_per_bond'] * a:.4f} +- "
                     f"{fit['uncertainty'] * fac:.4f}",
                     "0.087 +- 0.005" if mu == 0.3 else "",
                     f"per unit F_adh/(m_p g): "
                     f"{j['lc_over_d_per_bond']:.4f}")
        # Rumpf-Richefeu from the measured phi and Z_c at each Bond, over
        # the columns that stand (Eq. 18 is the strength of a packing at
        # rest; a slumped deposit has lost most of its cohesive bonds).
        by_bond = {}
        for r in all_rows:
            if not slump_figures.is_stable(r):
                continue
            try:
                b, phi, zc = float(r["bond"]), float(r["phi"]), float(r["Zc"])
            except (KeyError, ValueError):
                continue
            if b > 0:
                by_bond.setdefault(b, []).append((phi, zc))
        # Eq. 18 with the mean contact force a Bond m_p g: the prediction
        # per Bond number of the runs is the theory's per unit F/(m_p g)
        # times a.
        for b in sorted(by_bond):
            phi = sum(p for p, _ in by_bond[b]) / len(by_bond[b])
            zc = sum(z for _, z in by_bond[b]) / len(by_bond[b])
            j = self.theory(bridge_mu=0.3, phi=phi, Zc=zc, bond=b * a)
            self.add(f"Rumpf-Richefeu at Bond {b:g} (standing columns): phi,"
                     " Z_c -> H_c/d per Bond (mu 0.3, Eq. 20, mean F_adh);"
                     " l_c/d per Bond (Eq. 22)",
                     f"phi {phi:.3f}, Z_c {zc:.2f} -> "
                     f"{j['rumpf_Hc_over_d_per_bond'] * a:.3f}; "
                     f"{j['rumpf_lc_over_d_per_bond'] * a:.4f}",
                     "0.426 (phi 0.82, Z_c 1.3); 0.08 +- 0.01",
                     f"fitted boundary: {fit['slope']:.3f}; with Bond read "
                     "as F_adh/(m_p g): "
                     f"{j['rumpf_Hc_over_d_per_bond']:.3f}")
        return fit

    # ------------------------------------------------------------ fidelity
    def fidelity(self):
        """The fidelity studies: a table per choice, the tornado plot, Fig.
        12 for the 46 d column and k with its whole uncertainty."""
        loaded = slump_fidelity.load_all(self.runs)
        text = ["Reduced series B (H0 = R0 = 10, 16, 22 d), one choice "
                "varied at a time from the reference (range model, cohesion "
                "range 1 % of d, pair mass of Eq. 11, frictional rain, flat "
                "bonded floor, h = 2e-4 s, Quad 1.666e-4). a = mean F_adh / "
                "(Bond m_p g) of the runs (summary.json); k/a and l_c/d per "
                "unit F_adh/(m_p g) are the slope and Eq. 21 with Bond read "
                "as the paper's bridge reads it (Eq. 14). Z and Z_c at "
                "the release (the prepared cohesive column, walls in "
                "place) and at the end of the standing columns; score: the "
                "root mean square distance of phi_prepared and Z at the "
                "release from the paper's 0.85 +- 0.03 and 3-3.5, in units "
                "of the paper's spread (Z_c(Bond) is held against the "
                "paper's on the 46 d column of Fig. 12, below). The "
                "reference runs (seeds 1 and 2) are those of the "
                "realisation study, the same runs bit for bit as the other "
                "studies would make.", ""]
        reference = None
        for (study, choice, _), settings in loaded:
            if not settings:
                self.missing.append(study)
                continue
            text += [f"**{choice}** (`parameter_files/studies/study_{study}"
                     ".prm`)", "", slump_fidelity.study_table(settings), ""]
            if study == "dem_fidelity_seeds":
                reference = settings[0]
        bars = slump_fidelity.tornado_bars(loaded, reference.a) \
            if reference else []
        if reference and reference.k and bars:
            wedge = math.sqrt(1.09) - 0.3
            path = slump_fidelity.draw_tornado(
                bars, reference.k, reference.k / reference.a * wedge / 4,
                os.path.join(self.fig_dir, "dem_fidelity_tornado.png"))
            text += ["![tornado](figures/" + os.path.basename(path) + ")",
                     "", "*How far each unstated choice moves k (left, in "
                     "the Bond number of Eq. 11's pair mass: k / a times "
                     "the reference's a, so that the normalisation shows "
                     "only what it changes beyond its factor on Bond) and "
                     "l_c/d per unit mean adhesion F_adh/(m_p g) (right, "
                     "Eq. 21 with mu_s = 0.3), from the reference (black "
                     "line); bars span the settings of each study, labelled "
                     "at their ends; the paper's values dashed.*", ""]
            self.add_k_uncertainty(reference, loaded)
            self.add_bridge(reference, "reference choices")
        groups = slump_fidelity.fig12_groups(
            slump_fidelity.fig12_rows(self.runs))
        if groups:
            path = slump_fidelity.draw_fig12(
                groups, os.path.join(self.fig_dir, "dem_fidelity_fig12.png"))
            text += ["**Fig. 12: the 46 d column of series B** "
                     "(`parameter_files/studies/study_dem_fidelity_fig12.prm`"
                     ")", "", slump_fidelity.fig12_table(groups), "",
                     "![Fig. 12](figures/" + os.path.basename(path) + ")",
                     ""]
        else:
            self.missing.append("dem_fidelity_fig12")
        self.sections.append("\n".join(text))

    def add_bridge(self, setting, name):
        """The bridge (Eqs. 15-17, 21) and Rumpf-Richefeu (Eqs. 18-22) of a
        setting from the mean adhesion its runs used: the bridge reads Bond
        as F_adh / (m_p g), the runs' mean force is a Bond m_p g, so the
        slope per unit of the bridge's Bond is k/a; Rumpf-Richefeu from the
        phi and Z_c of its standing columns at each Bond number, as H_c/d
        per Bond of the runs (the theory's per unit F_adh/(m_p g) times
        a)."""
        a, k = setting.a, setting.k
        self.add(f"{name}: a = <F_adh>/(Bond m_p g)", f"{a:.4f}",
                 "1 (Bond read as F_adh/(m_p g), Eq. 14)",
                 "summary.json adhesion_per_bond" if setting.a_stated
                 else "assumed (runs without adhesion_per_bond)")
        for mu, paper_n in ((0.3, "9"), (0.5, "11")):
            j = self.theory(k=k / a, bridge_mu=mu)
            self.add(f"{name}: L = n d (mu_s = {mu}, Eq. 17, from k/a = "
                     f"{k / a:.3f})", f"n = {j['n']:.2f}", paper_n,
                     f"n = {j['n'] / a:.1f} if the runs' Bond were "
                     "F_adh/(m_p g)")
            self.add(f"{name}: l_c/d per Bond (mu_s = {mu}, Eq. 21)",
                     f"{j['lc_over_d_per_bond'] * a:.4f} +- "
                     f"{setting.fit['uncertainty'] * (math.sqrt(mu * mu + 1) - mu) / 4:.4f}",
                     "0.087 +- 0.005" if mu == 0.3 else "",
                     f"{j['lc_over_d_per_bond']:.4f} per unit F_adh/(m_p g)")
        phi = setting.phi_standing[0]
        for b in sorted(setting.zc_by_bond):
            zc = statistics.mean(setting.zc_by_bond[b])
            if b < 20 or phi is None:
                continue
            j = self.theory(bridge_mu=0.3, phi=phi, Zc=zc, bond=b * a)
            self.add(f"{name}: Rumpf-Richefeu at Bond {b:g} (standing, "
                     "end; mu 0.3, Eq. 20)",
                     f"phi {phi:.3f}, Z_c {zc:.2f} -> H_c/d = "
                     f"{j['rumpf_Hc_over_d_per_bond'] * a:.3f} Bond",
                     "0.426 Bond (phi 0.82, Z_c 1.3, Bond per m_p g)",
                     f"fitted k = {k:.3f}")

    def add_k_uncertainty(self, reference, loaded):
        """k of the reference choices with its parts: the bootstrap over the
        runs (grid and verdicts), the realisation (spread of the one-seed
        fits over the square root of their number), the numerics (time step
        and tolerance: the largest change), and the spread over the
        physical choices the paper leaves open."""
        ks = list(reference.per_seed.values())
        real = statistics.stdev(ks) / math.sqrt(len(ks)) if len(ks) > 1 \
            else 0.
        boot = reference.fit["uncertainty"]
        numerics, physical = 0., []
        for (study, choice, _), settings in loaded:
            for st in settings:
                if not st.k or slump_fidelity.is_reference(st) \
                        or study == "dem_fidelity_seeds":
                    continue
                # k in the reference's Bond (Eq. 11): a normalisation
                # counts for what it changes beyond its factor on Bond.
                k = st.k / st.a * reference.a
                if study in ("dem_fidelity_time_step",
                             "dem_fidelity_tolerance"):
                    numerics = max(numerics, abs(k - reference.k))
                else:
                    physical.append((k, f"{choice}: "
                                     + slump_fidelity.setting_label(st)))
        total = math.sqrt(boot ** 2 + real ** 2 + numerics ** 2)
        note = (f"bootstrap {boot:.3f}, realisation {real:.3f} "
                f"({len(ks)} seeds), numerics {numerics:.3f}")
        if physical:
            lo, hi = min(physical), max(physical)
            note += (f"; the choices the paper leaves open move it from "
                     f"{lo[0]:.3f} ({lo[1]}) to {hi[0]:.3f} ({hi[1]})")
        self.add("k, reference choices, whole uncertainty (Bond of Eq. "
                 "11's pair mass)",
                 f"{reference.k:.3f} +- {total:.3f}", "0.45", note)
        a = reference.a
        self.add("k per unit mean adhesion F_adh/(m_p g) (Bond read as in "
                 "Eq. 14, the bridge's reading)",
                 f"{reference.k / a:.3f} +- {total / a:.3f}", "0.45",
                 f"k / a, a = {a:.4f}: the paper's Bond convention alone "
                 "moves the comparison by a factor 1/a")

    # ------------------------------------------------------------- Fig. 11
    def fig11(self, fit):
        """Continuum and discrete points on one map, H0/d against Bond: a
        continuum run of cohesive length l_c and height H0 with the
        rheology's grain size d = R0/30 sits at H0/d and Bond =
        (l_c/d) / (pi/(4 n)) (Eq. 21 with the measured n)."""
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(5.5, 4.5))
        n = self.theory(k=fit["slope"], bridge_mu=0.3)["n"]
        cal = math.pi / (4 * n)
        d = 2.0 / 30.0
        for name in DISCRETE:
            for r in read_csv(os.path.join(self.runs, name, "results.csv")) \
                    or []:
                if r.get("stable") in (None, ""):
                    continue
                s = slump_figures.is_stable(r)
                ax.scatter(float(r["bond"]), float(r["H0_over_d"]),
                           facecolors="none",
                           edgecolors="tab:blue" if s else "tab:red",
                           marker="s" if s else "D", s=16)
        for name in ("fem_map", "fem_threshold_height",
                     "fem_threshold_cohesion"):
            for r in read_csv(os.path.join(self.runs, name, "results.csv")) \
                    or []:
                p = slump_figures._column_point(r)
                if p:
                    lc, h, s = p
                    ax.scatter((lc / d) / cal, h / d,
                               c="tab:blue" if s else "tab:red",
                               marker="s" if s else "D", s=16)
        bmax = max(ax.get_xlim()[1], 50)
        ax.plot([0, bmax], [0, 4 * cal * bmax / (math.sqrt(0.3 ** 2 + 1) -
                                                  0.3)], "--", color="gray",
                label=f"Eq. 3 with l_c/d = {cal:.4f} Bond")
        ax.set_xlabel(r"$B_{ond}$")
        ax.set_ylabel(r"$H_0/d$")
        ax.set_title("filled: continuum, open: discrete", fontsize=9)
        ax.legend(fontsize=8)
        path = os.path.join(self.fig_dir, "fig11_combined_map.png")
        fig.tight_layout()
        fig.savefig(path, dpi=120)
        self.sections.append(f"![Fig. 11](figures/fig11_combined_map.png)\n\n"
                             "*Fig. 11: continuum (filled) and discrete (open) "
                             "runs on one map*\n")

    def write(self):
        lines = [f"# {self.title}", "",
                 "Generated by `scripts/slump_report.py` from the study "
                 "outputs in `runs/` (see README for the commands).", "",
                 "| quantity | this work | paper / theory | note |",
                 "|---|---|---|---|"]
        for q, v, p, n in self.rows:
            lines.append(f"| {q} | {v} | {p} | {n} |")
        if self.missing:
            lines += ["", "Studies not run yet (no numbers reported for them):"
                      " " + ", ".join(sorted(self.missing)) + "."]
        lines += [""] + self.sections
        with open(self.out + ".tmp", "w") as f:
            f.write("\n".join(lines) + "\n")
        os.replace(self.out + ".tmp", self.out)
        return self.out


def main(argv):
    if "-h" in argv or "--help" in argv:
        print(__doc__)
        return 0
    opts = dict(runs=os.path.join(ROOT, "runs"),
                out=os.path.join(ROOT, "doc", "report.md"),
                build_dir=os.path.join(ROOT, "build"), page="all")
    i = 0
    while i < len(argv):
        key = argv[i].lstrip("-").replace("-", "_")
        if key not in opts or i + 1 >= len(argv):
            print(f"slump-report: error: bad option {argv[i]} (see --help)",
                  file=sys.stderr)
            return 2
        opts[key] = argv[i + 1] if key == "page" \
            else os.path.abspath(argv[i + 1])
        i += 2
    if opts["page"] not in ("all", "main", "fidelity"):
        print(f"slump-report: error: --page {opts['page']}: must be all, "
              "main or fidelity", file=sys.stderr)
        return 2
    fidelity_out = os.path.join(os.path.dirname(opts["out"]),
                                FIDELITY_PAGE)
    if opts["page"] in ("all", "main"):
        r = Report(opts["runs"], opts["out"], opts["build_dir"])
        r.continuum()
        r.threshold_convergence()
        fit = r.discrete()
        if fit:
            r.fig11(fit)
        r.sections.append(f"The discrete fidelity studies (the choices the "
                          f"paper leaves open, the tornado plot, Fig. 12 of "
                          f"the 46 d column, k with its whole uncertainty): "
                          f"[{FIDELITY_PAGE}]({FIDELITY_PAGE}).\n")
        print(r.write())
    if opts["page"] in ("all", "fidelity"):
        f = Report(opts["runs"], fidelity_out, opts["build_dir"],
                   title="slump: discrete fidelity, the choices the paper "
                   "leaves open")
        f.fidelity()
        print(f.write())
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
