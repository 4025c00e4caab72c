#!/usr/bin/python3
"""Plot of the dem-to-xi chain (made by run.py): left, the annular DEM
profile (bins that moved >= 1 d filled) with the fitted NGF profile; right,
xi/d per well-conditioned bin from the DEM fields against |mu - mu_s|/mu_s,
with the power law fitted to them and the thesis's xi/d = 3.2 +- 0.4.

    plot.py OUTPUT_FOLDER   (writes dem-to-xi.png next to this script)
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "output")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


res = json.load(open(os.path.join(out, "results.json")))
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
profile = os.path.join(out, "profile")
if os.path.exists(os.path.join(profile, "fit.csv")):
    pts = rows(os.path.join(profile, "fit.csv"))
    for used, style, label in ((True, "o", "DEM bins, moved >= 1 d (fitted)"),
                               (False, "s", "DEM bins, moved < 1 d (left out)")):
        sel = [p for p in pts if (p["used"] == "1") == used]
        if sel:
            ax.errorbar([1e3 * float(p["x"]) for p in sel], [float(p["data"]) for p in sel],
                        yerr=[float(p["error"]) for p in sel], fmt=style,
                        mfc="C0" if used else "none", color="C0", label=label)
    curve = rows(os.path.join(profile, "fit_curve.csv"))
    A = res["profile_fit"]["A"]
    ax.plot([1e3 * float(c["x"]) for c in curve], [float(c["model"]) for c in curve], "C1-",
            label="NGF, fitted A = %.3g [%.3g, %.3g]" % tuple(A))
ax.set_yscale("log")
ax.set_xlabel("r [mm]")
ax.set_ylabel("v_theta [m/s]")
ax.set_title("annular DEM run and the 1D NGF fit")
ax.legend(fontsize=8)

fields = os.path.join(out, "dem-fields")
if os.path.exists(os.path.join(fields, "fit.csv")):
    pts = [p for p in rows(os.path.join(fields, "fit.csv"))]
    # fit.csv of dem fields: x = |mu - mu_s|/mu_s, data = xi/d
    bx.errorbar([float(p["x"]) for p in pts], [float(p["data"]) for p in pts],
                yerr=[float(p["error"]) for p in pts], fmt="o", label="DEM bins (well conditioned)")
    curve = rows(os.path.join(fields, "fit_curve.csv"))
    bx.plot([float(c["x"]) for c in curve], [float(c["model"]) for c in curve], "C1-",
            label="power law fitted to the bins")
bx.axhspan(2.8, 3.6, color="0.85", label="thesis xi/d = 3.2 +- 0.4")
bx.set_xscale("log")
bx.set_yscale("log")
bx.set_xlabel("|mu - mu_s| / mu_s")
bx.set_ylabel("xi / d")
bx.set_title("xi from the DEM fields")
bx.legend(fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(here, "dem-to-xi.png"), dpi=110)
print("wrote", os.path.join(here, "dem-to-xi.png"))
