#!/usr/bin/python3
"""Thesis Table 4.1 -> the xi/d the non-local model needs.

Each of the nine shear-band widths lambda (P = 10, 25, 50 kPa; d_L/d_S =
1.25, 1.5, 2.0, d_S = 2 mm) is taken as the profile
v_theta = Omega R_in exp(-(r - R_in)/lambda) (thesis Eq. 4.1) on 100 points
across the gap, and `granulo fit` (Type = profile, ln v misfit, equal
weights) finds the amplitude A for which the 1D non-local model of the
annular Couette cell (R_in = 60 mm, R_out = 120 mm, inner wall at
Omega = 1 rad/s, outer wall at rest, uniform P; Henann-Kamrin glass-bead
local law mu_s = 0.3819, b = 0.9377, nu = 0.5, rho_s = 2500 kg/m^3,
d = mean of d_S and d_L) comes closest. NOTE: the thesis drives its cell by
the bottom plate; this is the 1D Couette cell with the inner wall at Omega,
until the 2D solver can run the bottom-driven cell. lambda - err and
lambda + err give the range. Reported: A, xi/d at mu = 1.1 mu_s, the rms of
ln(v_model/v_exponential), and whether xi/d = 3.2 +- 0.4 is within range.

Both ways as intervals: (1) the xi/d range that reproduces lambda - err ..
lambda + err (and the wider range of those two fits' own 95 % intervals)
against 2.8 .. 3.6; (2) the lambda that the model with xi/d = 2.8, 3.2 and
3.6 reproduces (the lambda whose fit gives that A, by a secant search in
ln lambda: 4-6 fits each) against lambda - err .. lambda + err. Written:
results.csv, results.md, xi_over_d.png (both), profiles.png.

    validation/thesis-table-4.1/run.py GRANULO
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
granulo = os.path.abspath(sys.argv[1])
R_in, R_out, Omega, d_S = 0.06, 0.12, 1.0, 2e-3
table = {  # P [kPa]: {d_L/d_S: (lambda, error) [mm]}
    10: {1.25: (8.2, 0.6), 1.5: (10.1, 0.8), 2.0: (13.4, 1.1)},
    25: {1.25: (6.5, 0.5), 1.5: (7.8, 0.6), 2.0: (9.9, 0.8)},
    50: {1.25: (5.1, 0.4), 1.5: (5.9, 0.5), 2.0: (7.2, 0.6)},
}


mu_s, nu = 0.3819, 0.5
xi_per_A = (0.1 * mu_s) ** -nu  # xi/d = A |mu - mu_s|^-nu at mu = 1.1 mu_s
xi_thesis = (2.8, 3.2, 3.6)  # xi/d = 3.2 +- 0.4


def fit(tmp, P, d, lam):
    r = np.linspace(R_in, R_out, 101)[:-1]
    data = os.path.join(tmp, "band.csv")
    with open(data, "w") as f:
        f.write("r,v_theta\n")
        for x in r:
            f.write("%.10g,%.10g\n" % (x, Omega * R_in * np.exp(-(x - R_in) / lam)))
    out = os.path.join(tmp, "fit")
    run = subprocess.run([granulo, "fit", os.path.join(repo, "prm", "fit-couette-xi.prm"),
                          "--set", "Fit/Data file=" + data, "--set", "Fit/Plot=false",
                          "--set", "Material/Grain diameter=%r" % d,
                          "--set", "Material/Grain density=2500",
                          "--set", "Loading/Confining pressure=%r" % (P * 1e3),
                          "--set", "Output/Directory=" + out],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:  # the progress log (stderr) only when the fit failed
        sys.exit("run.py: the fit of lambda = %g mm failed:\n%s" % (lam * 1e3, run.stderr))
    with open(os.path.join(out, "fit.json")) as f:
        j = json.load(f)
    with open(os.path.join(out, "fit.csv")) as f:
        pts = list(csv.DictReader(f))
    rms = float(np.sqrt(np.mean([float(q["residual"]) ** 2 for q in pts])))
    return j, rms, pts


def lambda_for(tmp, P, d, A_target, lam0, A0):
    """The lambda (m) whose fit gives A = A_target: a secant search in
    (ln lambda, ln A) from (lam0, A0) (ln A rises with ln lambda at a slope
    of about 1.4 in this cell), to |ln A - ln A_target| < 1e-3."""
    x0, y0 = math.log(lam0), math.log(A0) - math.log(A_target)
    x1 = x0 - y0 / 1.4
    for _ in range(12):
        j, _, _ = fit(tmp, P, d, math.exp(x1))
        y1 = math.log(j["parameters"]["Nonlocal amplitude"]["value"]) - math.log(A_target)
        if abs(y1) < 1e-3:
            return math.exp(x1)
        x0, y0, x1 = x1, y1, x1 - y1 * (x1 - x0) / (y1 - y0)
    sys.exit("run.py: no lambda gives A = %g at P = %g kPa, d = %g mm" % (A_target, P, d * 1e3))


rows = []
with tempfile.TemporaryDirectory() as tmp:
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
    for k, P in enumerate(sorted(table)):
        for ratio, (lam, err) in sorted(table[P].items()):
            d = 0.5 * d_S * (1 + ratio)
            res = {}
            for tag, l in (("lo", lam - err), ("mid", lam), ("hi", lam + err)):
                j, rms, pts = fit(tmp, P, d, l * 1e-3)
                res[tag] = (j["parameters"]["Nonlocal amplitude"]["value"],
                            j["xi_over_d_at_1.1_mu_s"]["value"], rms, j["forward_solves"],
                            j["xi_over_d_at_1.1_mu_s"]["ci95"])
                if tag == "mid":
                    x = [float(q["x"]) for q in pts]
                    line, = axes[k].semilogy(x, [float(q["data"]) for q in pts], "--", lw=1)
                    axes[k].semilogy(x, [float(q["model"]) for q in pts], "-",
                                     color=line.get_color(), lw=1.3,
                                     label="d_L/d_S = %g: lambda = %g mm, A = %.2f" %
                                     (ratio, lam, res["mid"][0]))
            xi = [res[t][1] for t in ("lo", "mid", "hi")]
            ci = [c for t in ("lo", "mid", "hi") for c in res[t][4]]
            lam_3p2 = [1e3 * lambda_for(tmp, P, d, x / xi_per_A, lam * 1e-3, res["mid"][0])
                       for x in xi_thesis]
            rows.append(dict(P_kPa=P, size_ratio=ratio, d_mm=d * 1e3, lambda_mm=lam,
                             lambda_err_mm=err, A=res["mid"][0], A_low=res["lo"][0],
                             A_high=res["hi"][0], xi_over_d=xi[1], xi_over_d_low=min(xi),
                             xi_over_d_high=max(xi), xi_over_d_ci95_low=min(ci),
                             xi_over_d_ci95_high=max(ci),
                             lambda_at_xi_2p8_mm=lam_3p2[0], lambda_at_xi_3p2_mm=lam_3p2[1],
                             lambda_at_xi_3p6_mm=lam_3p2[2], rms_ln_misfit=res["mid"][2],
                             forward_solves=res["mid"][3],
                             consistent_with_3p2=(min(xi) <= 3.6 and max(xi) >= 2.8),
                             consistent_within_ci95=(min(ci) <= 3.6 and max(ci) >= 2.8)))
        axes[k].set_title("P = %d kPa (dashed: Eq. 4.1, solid: NGF fit)" % P, fontsize=9)
        axes[k].set_xlabel("r [m]")
        axes[k].legend(fontsize=7)
        axes[k].grid(alpha=0.3, which="both")
    axes[0].set_ylabel("v_theta [m/s]")
    fig.tight_layout()
    fig.savefig(os.path.join(here, "profiles.png"), dpi=120)

with open(os.path.join(here, "results.csv"), "w") as f:
    w = csv.DictWriter(f, list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.3))
for k, (ratio, m) in enumerate(((1.25, "o"), (1.5, "s"), (2.0, "^"))):
    sel = [r for r in rows if r["size_ratio"] == ratio]
    P = np.array([r["P_kPa"] for r in sel], dtype=float) * (1 + 0.03 * (k - 1))
    e = ax.errorbar(P, [r["xi_over_d"] for r in sel],
                    yerr=[[r["xi_over_d"] - r["xi_over_d_low"] for r in sel],
                          [r["xi_over_d_high"] - r["xi_over_d"] for r in sel]],
                    fmt=m + "-", capsize=3, label="d_L/d_S = %g (lambda -+ err)" % ratio)
    ax.vlines(P, [r["xi_over_d_ci95_low"] for r in sel], [r["xi_over_d_ci95_high"] for r in sel],
              color=e[0].get_color(), lw=5, alpha=0.25)
    bx.errorbar(P, [r["lambda_mm"] for r in sel], yerr=[r["lambda_err_mm"] for r in sel],
                fmt=m, capsize=3, color=e[0].get_color(),
                label="thesis Table 4.1, d_L/d_S = %g" % ratio)
    bx.fill_between(P, [r["lambda_at_xi_2p8_mm"] for r in sel],
                    [r["lambda_at_xi_3p6_mm"] for r in sel], color=e[0].get_color(), alpha=0.3,
                    label="NGF, xi/d = 3.2 +- 0.4, d_L/d_S = %g" % ratio)
    bx.plot(P, [r["lambda_at_xi_3p2_mm"] for r in sel], "-", color=e[0].get_color(), lw=1)
ax.axhspan(2.8, 3.6, color="0.85", label="thesis xi/d = 3.2 +- 0.4")
ax.set_xlabel("P [kPa]")
ax.set_ylabel("xi/d at mu = 1.1 mu_s")
ax.set_ylim(bottom=0)
ax.legend(fontsize=7)
ax.set_title("xi/d the NGF model needs for lambda -+ err (bars; shaded: the\n"
             "two fits' 95 % intervals), 1D Couette cell", fontsize=9)
bx.set_xlabel("P [kPa]")
bx.set_ylabel("lambda [mm]")
bx.set_ylim(bottom=0)
bx.legend(fontsize=7)
bx.set_title("lambda: thesis Table 4.1 against the NGF model with xi/d = 3.2 +- 0.4\n"
             "(bands), same cell", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "xi_over_d.png"), dpi=120)
with open(os.path.join(here, "results.md"), "w") as f:
    f.write("| P [kPa] | d_L/d_S | d [mm] | lambda [mm] | A (lambda -+ err) | xi/d at 1.1 mu_s "
            "(lambda -+ err) | xi/d, 95 % of those fits | lambda [mm] at xi/d = 3.2 (2.8 .. 3.6) "
            "| rms ln misfit | 3.2 +- 0.4 overlaps: lambda -+ err, 95 % |\n"
            "|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write("| %d | %g | %.2f | %.1f +- %.1f | %.3f (%.3f .. %.3f) | %.2f (%.2f .. %.2f) | "
                "%.2f .. %.2f | %.2f (%.2f .. %.2f) | %.2f | %s, %s |\n"
                % (r["P_kPa"], r["size_ratio"], r["d_mm"], r["lambda_mm"],
                   r["lambda_err_mm"], r["A"], r["A_low"], r["A_high"],
                   r["xi_over_d"], r["xi_over_d_low"], r["xi_over_d_high"],
                   r["xi_over_d_ci95_low"], r["xi_over_d_ci95_high"],
                   r["lambda_at_xi_3p2_mm"], r["lambda_at_xi_2p8_mm"], r["lambda_at_xi_3p6_mm"],
                   r["rms_ln_misfit"], "yes" if r["consistent_with_3p2"] else "no",
                   "yes" if r["consistent_within_ci95"] else "no"))
print(open(os.path.join(here, "results.md")).read())
