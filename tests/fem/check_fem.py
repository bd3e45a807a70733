#!/usr/bin/env python3
"""Checks of the continuum solver's verification runs against exact
solutions computed here, independently of the solver and of the exact
expressions in the .prm files (Poiseuille, Bingham and Bagnold flows of
the mu(I) law, GDR MiDi 2004; Jop et al. 2006).

usage: check_fem.py CASE OUTPUT_DIR [more output dirs / options]

Each check prints the numbers it compares and exits non-zero when one is
out of its tolerance. The tolerances are justified next to each check.
"""
import csv
import json
import math
import os
import sys

FAILURES = []


def check(ok, text):
    print(("ok    " if ok else "FAIL  ") + text)
    if not ok:
        FAILURES.append(text)


def summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def rows(d, name):
    with open(os.path.join(d, name)) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


# The paper's rheology (its Table I).
MU_S, DMU, I0, D = 0.38, 0.26, 0.279, 1.0 / 30.0


def bagnold_velocity(y, theta_deg, h=1.0, g=1.0):
    """Bagnold profile u(y) of a mu(I) layer (GDR MiDi 2004)."""
    t = math.tan(math.radians(theta_deg))
    i_theta = I0 * (t - MU_S) / (MU_S + DMU - t)
    return (2.0 / 3.0) * (i_theta / D) * math.sqrt(
        g * math.cos(math.radians(theta_deg))) * (h ** 1.5 - (h - y) ** 1.5)


def poiseuille(d):
    # Q2 contains the quadratic profile: only round-off and the solver's
    # tolerance (1e-12 relative) remain. 1e-9 of the velocity norm leaves
    # room for the conditioning of the saddle-point system.
    s = summary(d)
    rel = s["velocity_L2_error"] / s["velocity_L2_norm"]
    check(rel < 1e-9, f"Poiseuille: relative velocity L2 error {rel:.2e} < 1e-9")
    check(s["pressure_L2_error"] < 1e-9,
          f"Poiseuille: pressure L2 error {s['pressure_L2_error']:.2e} < 1e-9")
    prof = rows(d, "profile.csv")
    err = max(abs(r["u_x"] - 0.5 * (0.25 - r["y"] ** 2)) for r in prof)
    check(err < 1e-10, f"Poiseuille: max profile error {err:.2e} < 1e-10")


def manufactured(d):
    # Taylor-Hood Q2-Q1 with a smooth solution: velocity L2 O(h^3),
    # velocity H1 O(h^2), pressure L2 O(h^2). The rates are measured between
    # the last two meshes (asymptotic range); 0.2 below the theory allows
    # for the pre-asymptotic pressure seen on coarse meshes (2.25 -> 2.01).
    c = rows(d, "convergence.csv")
    check(len(c) >= 3, f"manufactured: {len(c)} meshes (>= 3)")
    for key, order in (("velocity_L2", 3), ("velocity_H1", 2),
                       ("pressure_L2", 2)):
        rates = [math.log(c[i - 1][key] / c[i][key]) /
                 math.log(c[i - 1]["h"] / c[i]["h"]) for i in range(1, len(c))]
        print(f"      {key}: errors " +
              " ".join(f"{r[key]:.3e}" for r in c) +
              "  rates " + " ".join(f"{r:.2f}" for r in rates))
        check(rates[-1] > order - 0.2,
              f"manufactured: {key} rate {rates[-1]:.2f} > {order - 0.2}")
    # Absolute level on the finest mesh (h = sqrt(2)/32): a wrong forcing or
    # viscosity would show as an O(1) error that does not converge.
    check(c[-1]["velocity_L2"] < 1e-4,
          f"manufactured: finest velocity L2 error {c[-1]['velocity_L2']:.2e} < 1e-4")
    check(c[-1]["pressure_L2"] < 2e-3,
          f"manufactured: finest pressure L2 error {c[-1]['pressure_L2']:.2e} < 2e-3")


def bagnold(d, theta, expected_surface):
    # The exact profile is evaluated here. Discretisation: 16 Q2 cells over
    # the depth; du/dy ~ sqrt(h - y) is not smooth at the free surface, so
    # the error concentrates there (measured ~2e-4 relative). The floor
    # eta_min = sqrt(d^3) acts only within ~2e-4 of the surface. 1e-3 of the
    # surface velocity bounds both with a margin of ~5.
    prof = rows(d, "profile.csv")
    if "z" in prof[0]:  # 3-D: z is the vertical coordinate
        for r in prof:
            r["y"] = r["z"]
    us = bagnold_velocity(1.0, theta)
    check(abs(us - expected_surface) < 5e-4,
          f"Bagnold {theta} deg: exact surface velocity {us:.4f} = "
          f"the exact {expected_surface} (3 digits)")
    top = max(prof, key=lambda r: r["y"])
    check(abs(top["u_x"] - us) < 1e-3 * us,
          f"Bagnold {theta} deg: surface velocity {top['u_x']:.5f} vs exact "
          f"{us:.5f} (rel. {abs(top['u_x'] - us) / us:.1e} < 1e-3)")
    err = max(abs(r["u_x"] - bagnold_velocity(r["y"], theta)) for r in prof)
    check(err < 1e-3 * us,
          f"Bagnold {theta} deg: max profile error {err:.2e} < 1e-3 u_s")
    # mu(I) = tan(theta) in the bulk: the inertial number is uniform.
    t = math.tan(math.radians(theta))
    i_theta = I0 * (t - MU_S) / (MU_S + DMU - t)
    bulk = [r for r in prof if 0.1 < r["y"] < 0.9]
    ierr = max(abs(r["inertial_number"] - i_theta) for r in bulk) / i_theta
    check(ierr < 2e-2,
          f"Bagnold {theta} deg: inertial number within {ierr:.1e} of "
          f"I_theta = {i_theta:.4f} in the bulk (< 2e-2: I ~ du/dy is one "
          "order less accurate than u)")
    # Hydrostatic pressure p = rho g cos(theta) (h - y).
    perr = max(abs(r["p"] - math.cos(math.radians(theta)) * (1 - r["y"]))
               for r in prof)
    check(perr < 1e-6, f"Bagnold {theta} deg: hydrostatic pressure error {perr:.1e}")
    s = summary(d)
    check(s["nonlinear_converged"], "Bagnold: Newton converged")
    print(f"      nonlinear iterations {s['nonlinear_iterations']}")


def compare(d1, d2, label):
    # Serial and parallel runs solve the same discrete problem; they differ
    # by the solver tolerance only (nonlinear relative tolerance 1e-9, a
    # direct solver): 1e-8 of the surface velocity.
    p1, p2 = rows(d1, "profile.csv"), rows(d2, "profile.csv")
    check(len(p1) == len(p2), f"{label}: same profile points")
    scale = max(abs(r["u_x"]) for r in p1)
    diff = max(abs(a["u_x"] - b["u_x"]) for a, b in zip(p1, p2))
    check(diff < 1e-8 * scale,
          f"{label}: max velocity difference {diff:.1e} < 1e-8 max|u|")
    s1, s2 = summary(d1), summary(d2)
    check(s2["mpi_ranks"] > s1["mpi_ranks"] or s1["mpi_ranks"] > s2["mpi_ranks"],
          f"{label}: ranks {s1['mpi_ranks']} vs {s2['mpi_ranks']}")


def creep(d, theta=15.0, eta_max=100.0):
    # Below atan(mu_s) no steady flow exists: from the 22-degree profile
    # the layer must stop. What remains is the creep of the regularised law,
    # exactly the Newtonian flow with eta = eta_max (tan(theta) < mu_s makes
    # eta_plastic > eta_max everywhere): u = g sin(theta)/eta_max (h y -
    # y^2/2). The discrete creep solution is quadratic, exact in Q2; 1e-3
    # allows for the layer's last relaxation (time scale h^2 rho / eta_max
    # = 0.01, long past at t = 8) and the nonlinear tolerance.
    ts = rows(d, "time_series.csv")
    prof = rows(d, "profile.csv")
    st = math.sin(math.radians(theta))
    u_creep = st / eta_max * 0.5
    check(ts[0]["max_velocity"] > 0.5,
          f"creep: started flowing (max |u| {ts[0]['max_velocity']:.3f} > 0.5)")
    top = max(prof, key=lambda r: r["y"])
    check(abs(top["u_x"] - u_creep) < 1e-3 * u_creep,
          f"creep: surface velocity {top['u_x']:.6e} vs creep {u_creep:.6e} "
          "(rel. < 1e-3)")
    err = max(abs(r["u_x"] - st / eta_max * (r["y"] - r["y"] ** 2 / 2))
              for r in prof)
    check(err < 1e-3 * u_creep, f"creep: profile error {err:.1e} < 1e-3 u_creep")
    # When the layer stopped: after that the velocity stays at the creep.
    stop = next(r["time"] for r in ts if r["max_velocity"] < 10 * u_creep)
    print(f"      stopped (max |u| < 10 u_creep) at t = {stop:.2f}")
    # Sliding-block estimates with the deceleration g (mu_s cos - sin) =
    # 0.108 (the mu(I) excess friction only adds to it): from the initial
    # mean velocity 0.6 * 0.547, t = 3.0; from the surface velocity, 5.1.
    # The layer must stop in between-ish, well before the end (t = 8), and
    # not instantly (inertia): 1 < t_stop < 6.
    check(1.0 < stop < 6.0, f"creep: stopping time {stop:.2f} in (1, 6)")
    check(summary(d)["stable"], "creep: summary says stable")


def bagnold_yield(d, theta=25.0, tau_c=0.02, h=1.0, eta_max=100.0):
    # Plug depth and sheared profile (Bagnold with a yield stress), integrated
    # here with the midpoint rule on 20000 intervals (error < 1e-8).
    ct, t = math.cos(math.radians(theta)), math.tan(math.radians(theta))
    y_p = h - tau_c / (ct * (t - MU_S))

    def dudy(y):
        p = ct * (h - y)
        m = t - tau_c / p
        if m <= MU_S:
            return 0.0
        return math.sqrt(ct * (h - y)) / D * I0 * (m - MU_S) / (MU_S + DMU - m)

    n = 20000
    grid = [y_p * i / n for i in range(n + 1)]
    u = [0.0]
    for a, b in zip(grid[:-1], grid[1:]):
        u.append(u[-1] + (b - a) * dudy(0.5 * (a + b)))

    def exact(y):
        if y >= y_p:
            return u[-1]
        k = min(int(y / y_p * n), n - 1)
        w = (y - grid[k]) / (grid[k + 1] - grid[k])
        return (1 - w) * u[k] + w * u[k + 1]

    prof = rows(d, "profile.csv")
    u_plug = u[-1]
    top = max(prof, key=lambda r: r["y"])
    print(f"      predicted plug base y_p = {y_p:.4f}, plug velocity {u_plug:.5f}")
    # Velocity: same discretisation argument as for Bagnold, here without
    # the surface singularity (du/dy -> 0 at y_p linearly): 1e-3.
    check(abs(top["u_x"] - u_plug) < 1e-3 * u_plug,
          f"yield: plug velocity {top['u_x']:.5f} vs {u_plug:.5f}")
    err = max(abs(r["u_x"] - exact(r["y"])) for r in prof)
    check(err < 1e-3 * u_plug, f"yield: max profile error {err:.1e} < 1e-3 u_plug")
    # The plug: the region where the viscosity is capped at eta_max. In the
    # regularised solution it starts where du/dy ~ 5.2 (y_p - y) falls below
    # (tau_c + mu_s p) / eta_max ~ 1.1e-3, i.e. 2e-4 below y_p. The FE
    # strain rate is piecewise linear and discontinuous between cells: its
    # kink at y_p is smeared over the cell that contains it, so the first
    # capped sample lies within one cell (h = 1/32 here) of y_p.
    capped = [r["y"] for r in prof if r["viscosity"] >= eta_max * (1 - 1e-9)]
    base = min(y for y in capped if y > 0.5)
    check(all(y >= base for y in capped) and
          all(r["viscosity"] >= eta_max * (1 - 1e-9) for r in prof
              if r["y"] >= base),
          f"yield: one rigid plug from y = {base:.4f} to the surface")
    check(abs(base - y_p) < 1.0 / 32,
          f"yield: plug base {base:.4f} vs predicted {y_p:.4f} "
          f"(|diff| {abs(base - y_p):.4f} < one cell 1/32)")


def bingham(dirs):
    # Bi-viscous regularisation of the Bingham fluid (mu = 1, tau_y = 0.2,
    # G = 1, H = 0.5): eta(g) = 1 / (1 / (tau_y / g + mu) + 1 / eta_max).
    # Its exact 1-D solution follows from the stress G |y| = eta(g) g,
    # a quadratic in g, integrated here; the FE solution must match it to
    # discretisation error, and its distance to the Bingham solution (the
    # regularisation error) must fall as eta_max grows.
    G, H, mu, tau = 1.0, 0.5, 1.0, 0.2
    y0 = tau / G
    u_bingham_plug = G * (H - y0) ** 2 / (2 * mu)
    check(abs(u_bingham_plug - 0.045) < 1e-12,
          f"Bingham: exact plug velocity {u_bingham_plug} = 0.045")

    def u_bingham(y):
        y = abs(y)
        if y <= y0:
            return u_bingham_plug
        return G / (2 * mu) * (H * H - y * y) - tau / mu * (H - y)

    def regularised(eta_max, n=20000):
        def rate(s):
            a = eta_max * mu
            b = eta_max * (tau - s) - s * mu
            c = -s * tau
            return (-b + math.sqrt(b * b - 4 * a * c)) / (2 * a)
        ys = [H * i / n for i in range(n + 1)]
        us = [0.0] * (n + 1)
        for i in range(n - 1, -1, -1):
            ym = 0.5 * (ys[i] + ys[i + 1])
            us[i] = us[i + 1] + (ys[i + 1] - ys[i]) * rate(G * ym)
        return ys, us

    def interp(ys, us, y):
        y = abs(y)
        k = min(int(y / H * (len(ys) - 1)), len(ys) - 2)
        w = (y - ys[k]) / (ys[k + 1] - ys[k])
        return (1 - w) * us[k] + w * us[k + 1]

    previous = None
    for d in dirs:
        s = summary(d)
        eta_max = s["eta_max"] if "eta_max" in s else None
        name = os.path.basename(d.rstrip("/"))
        eta_max = float(name.split("_")[-1])
        prof = rows(d, "profile.csv")
        ys, us = regularised(eta_max)
        fe_reg = max(abs(r["u_x"] - interp(ys, us, r["y"])) for r in prof)
        reg_err = max(abs(interp(ys, us, r["y"]) - u_bingham(r["y"]))
                      for r in prof)
        fe_err = max(abs(r["u_x"] - u_bingham(r["y"])) for r in prof)
        plug = max(r["u_x"] for r in prof)
        print(f"      eta_max {eta_max:g}: plug velocity {plug:.5f}, "
              f"FE vs regularised {fe_reg:.1e}, regularised vs Bingham "
              f"{reg_err:.1e}, FE vs Bingham {fe_err:.1e}")
        # Discretisation: 64 Q2 cells across the channel; the regularised
        # solution has a kink of width ~tau/eta_max at the yield surface,
        # unresolved for eta_max >= 1e3, where Q2 is only O(h^2) locally:
        # h^2 / 8 * |jump of u''| (= 1) ~ 3e-5 (measured 4e-7 .. 4e-6).
        check(fe_reg < 3e-5,
              f"Bingham eta_max {eta_max:g}: FE vs regularised exact "
              f"{fe_reg:.1e} < 3e-5")
        # The plug velocity to the regularisation error plus discretisation.
        check(abs(plug - u_bingham_plug) < reg_err + 3e-5,
              f"Bingham eta_max {eta_max:g}: plug velocity {plug:.5f} vs "
              f"0.045 within {reg_err + 3e-5:.1e}")
        # The plug width: where the shear rate is below 1% of the wall's
        # (G H - tau_y)/mu = 0.3; for the Bingham solution y0 + 0.01 * 0.3.
        gd_c = 0.01 * (G * H - tau) / mu
        y_edge = min(abs(r["y"]) for r in prof if r["strain_rate"] > gd_c)
        edge_b = y0 + mu * gd_c / G
        # The regularised solution's edge: stress at which its rate = gd_c.
        s_c = gd_c * (tau + mu * gd_c) * eta_max / (eta_max * gd_c + tau + mu * gd_c)
        edge_r = s_c / G
        print(f"      plug half-width (rate < {gd_c:g}): FE {y_edge:.4f}, "
              f"regularised {edge_r:.4f}, Bingham {edge_b:.4f}")
        # Profile spacing 1/256, the FE rate resolved to ~h = 1/64 near the
        # kink: 1/64 tolerance against the regularised edge.
        check(abs(y_edge - edge_r) < 1.0 / 64,
              f"Bingham eta_max {eta_max:g}: plug half-width {y_edge:.4f} vs "
              f"{edge_r:.4f} (< 1/64)")
        if eta_max >= 1e4:
            # At eta_max = 1e4 the regularised plug is within 1e-3 of the
            # Bingham one (y0 + mu gd_c / G): the plug width converges.
            check(abs(y_edge - edge_b) < 1.0 / 64,
                  f"Bingham eta_max {eta_max:g}: plug half-width {y_edge:.4f} "
                  f"vs Bingham {edge_b:.4f} (< 1/64)")
        if previous is not None:
            check(fe_err < 0.5 * previous,
                  f"Bingham: error vs Bingham falls with eta_max "
                  f"({previous:.1e} -> {fe_err:.1e}, at least by 2 per decade)")
        previous = fe_err


def main(argv):
    case, args = argv[0], argv[1:]
    if case == "poiseuille":
        poiseuille(args[0])
    elif case == "manufactured":
        manufactured(args[0])
    elif case == "bagnold":
        bagnold(args[0], float(args[1]), float(args[2]))
    elif case == "compare":
        compare(args[0], args[1], args[2] if len(args) > 2 else "serial vs parallel")
    elif case == "creep":
        creep(args[0])
    elif case == "bagnold_yield":
        bagnold_yield(args[0])
    elif case == "bingham":
        bingham(args)
    else:
        sys.exit(f"check_fem.py: unknown case {case}")
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main(sys.argv[1:])
