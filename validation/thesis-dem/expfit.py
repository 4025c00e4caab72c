#!/usr/bin/python3
"""Free-amplitude exponential per layer of a bottom-driven run:
v_theta(r) = v_0 exp(-(r - R_in)/lambda), R_in = 21 mm (the inner
cylinder's surface), fitted as a straight line in ln v_theta, weighted by
the bins' errors of ln v (v_theta_err / v_theta), over the bins of the
layer that moved at least MIN_D grain diameters over the averaging window
(column displacement) and have v_theta > 0. Unlike Eq. 4.1 (granulo fit,
Type = shear band) the amplitude v_0 = v(R_in) is free, so a slip at the
inner cylinder does not bias lambda. Errors: the fit's standard errors
scaled by sqrt(reduced chi^2) when that exceeds 1. Prints CSV: z_mm,
lambda_mm, lambda_err_mm, v0, v0_err, reduced_chi2, bins, bins_total,
min_displacement (of the layer), max_displacement, and lambda_unweighted_mm
(the same bins, equal weights: the README's earlier numbers).

usage: expfit.py layers.csv [MIN_D]   (MIN_D default 1)"""
import csv
import sys

import numpy as np

R_IN = 0.021
rows = list(csv.DictReader(open(sys.argv[1])))
min_d = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
zs = sorted({float(r["z"]) for r in rows})
w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(["z_mm", "lambda_mm", "lambda_err_mm", "v0", "v0_err", "reduced_chi2", "bins",
            "bins_total", "min_displacement", "max_displacement", "lambda_unweighted_mm"])
for z in zs:
    layer = [r for r in rows if float(r["z"]) == z]
    disp = [float(r["displacement"]) for r in layer]
    use = [r for r in layer if float(r["displacement"]) >= min_d and float(r["v_theta"]) > 0]
    out = ["%.2f" % (1e3 * z)]
    if len(use) < 3:
        w.writerow(out + ["nan"] * 5 + [len(use), len(layer), "%.3f" % min(disp), "%.3f" % max(disp), "nan"])
        continue
    x = np.array([float(r["r"]) - R_IN for r in use])
    v = np.array([float(r["v_theta"]) for r in use])
    s = np.array([float(r["v_theta_err"]) for r in use]) / v
    a = np.vstack([np.ones_like(x), x]).T / s[:, None]
    b = np.log(v) / s
    coef, res, _, _ = np.linalg.lstsq(a, b, rcond=None)
    cov = np.linalg.inv(a.T @ a)
    dof = len(use) - 2
    chi2 = float(np.sum((a @ coef - b) ** 2)) / dof if dof > 0 else float("nan")
    scale = max(1.0, chi2) if dof > 0 else 1.0
    err = np.sqrt(np.diag(cov) * scale)
    slope, slope_err = coef[1], err[1]
    lam = -1.0 / slope
    lam_err = slope_err / slope ** 2
    v0 = np.exp(coef[0])
    w.writerow(out + ["%.3f" % (1e3 * lam), "%.3f" % (1e3 * lam_err), "%.4f" % v0,
                      "%.4f" % (v0 * err[0]), "%.2f" % chi2, len(use), len(layer),
                      "%.3f" % min(disp), "%.3f" % max(disp),
                      "%.3f" % (-1e3 / np.polyfit(x, np.log(v), 1)[0])])
