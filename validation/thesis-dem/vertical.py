#!/usr/bin/python3
"""The vertical decay of v_theta in a bottom-driven run: at every radius
of layers.csv, v_theta(z) = v_b exp(-z/lambda_z) fitted as a straight line
in ln v_theta over the layers whose bin there moved at least MIN_D grain
diameters over the averaging window, weighted by the errors of ln v
(v_theta_err / v_theta); errors scaled by sqrt(reduced chi^2) when that
exceeds 1. Prints CSV: r_mm, lambda_z_mm, lambda_z_err_mm, reduced_chi2,
layers (used), z_top_mm (highest layer used).

usage: vertical.py layers.csv [MIN_D]   (MIN_D default 1)"""
import csv
import sys

import numpy as np

rows = list(csv.DictReader(open(sys.argv[1])))
min_d = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
rs = sorted({float(r["r"]) for r in rows})
w = csv.writer(sys.stdout, lineterminator="\n")
w.writerow(["r_mm", "lambda_z_mm", "lambda_z_err_mm", "reduced_chi2", "layers", "z_top_mm"])
for rad in rs:
    col = [r for r in rows if float(r["r"]) == rad and float(r["displacement"]) >= min_d
           and float(r["v_theta"]) > 0]
    if len(col) < 2:
        w.writerow(["%.2f" % (1e3 * rad), "nan", "nan", "nan", len(col), "nan"])
        continue
    z = np.array([float(r["z"]) for r in col])
    v = np.array([float(r["v_theta"]) for r in col])
    s = np.array([float(r["v_theta_err"]) for r in col]) / v
    a = np.vstack([np.ones_like(z), z]).T / s[:, None]
    b = np.log(v) / s
    coef = np.linalg.lstsq(a, b, rcond=None)[0]
    cov = np.linalg.inv(a.T @ a)
    dof = len(col) - 2
    chi2 = float(np.sum((a @ coef - b) ** 2)) / dof if dof > 0 else float("nan")
    scale = max(1.0, chi2) if dof > 0 else 1.0
    slope, slope_err = coef[1], np.sqrt(cov[1, 1] * scale)
    w.writerow(["%.2f" % (1e3 * rad), "%.3f" % (-1e3 / slope), "%.3f" % (1e3 * slope_err / slope ** 2),
                "%.2f" % chi2, len(col), "%.2f" % (1e3 * z.max())])
