#!/usr/bin/python3
"""Plot v_theta(r) of every layer of the bottom-driven run (data/layers.csv),
the Eq. 4.1 fits of the bottom and mid-height layers (output/fit-*/), and
Eq. 4.1 with the thesis Table 4.1 lambda of the variant's P and d_L/d_S
(10.1 mm at 10 kPa, 1.5); writes profiles.png and results.csv (lambda per
layer beside the thesis value).

usage: plot.py [VARIANT]   (VARIANT = with-bottom: data/with-bottom/,
                            output/fit-with-bottom-*/, profiles-with-bottom.png,
                            results-with-bottom.csv; the same for seed2 (the
                            second seed), one-plate (the one-piece top plate)
                            and one-plate-with-bottom (both); every name of
                            variant.py, e.g. with-bottom-p25)"""
import csv
import json
import math
import os

import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import variant as variants

here = os.path.dirname(os.path.abspath(__file__))
variant = sys.argv[1] if len(sys.argv) > 1 else ""
suffix = "-" + variant if variant else ""
rows = list(csv.DictReader(open(os.path.join(here, "data", variant, "layers.csv"))))
zs = sorted({float(r["z"]) for r in rows})
omega, r_in = 10.0, 0.021
var = variants.parse(variant)
r_surface_out = var["r_out"] - 0.5 * variants.D_S
thesis = var["thesis"]
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
for k, z in enumerate(zs):
    layer = [r for r in rows if float(r["z"]) == z]
    r = [float(x["r"]) * 1e3 for x in layer]
    v = [float(x["v_theta"]) for x in layer]
    e = [float(x["v_theta_err"]) for x in layer]
    for ax in (a, b):
        ax.errorbar(r, v, yerr=e, fmt="o-", ms=3, capsize=2, label="z = %.1f mm" % (z * 1e3))
results = []
for name in ("bottom", "mid"):
    path = os.path.join(here, "output", "fit%s-%s" % (suffix, name))
    if not os.path.exists(os.path.join(path, "fit.json")):
        results.append(dict(layer=name, lambda_mm=float("nan"), ci_low=float("nan"),
                            ci_high=float("nan"), holds_to_mm=float("nan"), points_holding=float("nan"),
                            reduced_chi2=float("nan")))
        continue
    fj = json.load(open(os.path.join(path, "fit.json")))
    p = fj["parameters"]["Shear band width"]
    results.append(dict(layer=name, lambda_mm=p["value"] * 1e3, ci_low=p["ci95"][0] * 1e3,
                        ci_high=p["ci95"][1] * 1e3,
                        holds_to_mm=(fj["fit_holds"]["to"] or float("nan")) * 1e3,
                        points_holding=fj["fit_holds"].get("points", float("nan")),
                        reduced_chi2=fj.get("reduced_chi2", float("nan"))))
    curve = list(csv.DictReader(open(os.path.join(path, "fit_curve.csv"))))
    x = [float(c["x"]) * 1e3 for c in curve]
    y = [float(c["model"]) for c in curve]
    for ax in (a, b):
        ax.plot(x, y, "--", label="Eq. 4.1 fit, %s: $\\lambda$ = %.1f mm" % (name, p["value"] * 1e3))
x = [r_in * 1e3 + 1e3 * (r_surface_out - r_in) * k / 100 for k in range(101)]
for ax in (a, b):
    if thesis:
        ax.plot(x, [omega * r_in * math.exp(-(xx * 1e-3 - r_in) / (1e-3 * thesis[0])) for xx in x],
                "k:", label="Eq. 4.1, thesis $\\lambda$ = %.1f mm" % thesis[0])
    ax.set_xlabel("r [mm]")
    ax.set_ylabel("$v_\\theta$ [m/s]")
b.set_yscale("log")
a.legend(fontsize=7)
plate = "one-piece top plate" if var["one_plate"] else "6 top rings"
fig.suptitle("bottom-driven annulus (bottom%s at 10 rad/s, %s, %s)"
             % (" and inner cylinder" if var["with_bottom"] else "", plate, variants.describe(var)),
             fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "profiles%s.png" % suffix), dpi=120)
with open(os.path.join(here, "results%s.csv" % suffix), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(results[0]) + ["thesis_lambda_mm"], lineterminator="\n")
    w.writeheader()
    for r in results:
        w.writerow(dict(r, thesis_lambda_mm="%.1f +- %.1f" % thesis if thesis else ""))
for r in results:
    print(r)
