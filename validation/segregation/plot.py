#!/usr/bin/python3
"""Plot results.csv of run.py: w_L against gamma_dot d_S (d_L/d_S - 1)."""
import csv, os
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
rows = list(csv.DictReader(open(os.path.join(here, "results.csv"))))
x = [float(r["scale"]) * 1e3 for r in rows]
y = [float(r["w_large"]) * 1e3 for r in rows]
e = [float(r["w_large_err"]) * 1e3 for r in rows]
fig, ax = plt.subplots(figsize=(4.5, 3.5))
ax.errorbar(x, y, yerr=e, fmt="o", capsize=3, label="granulo DEM")
for xi, yi, r in zip(x, y, rows):
    ax.annotate("%.2f" % float(r["R"]), (xi, yi), textcoords="offset points", xytext=(5, -12))
ax.axhline(0, color="0.7", lw=0.8)
ax.set_xlabel(r"$\dot\gamma\, d_S\, (d_L/d_S - 1)$ [mm/s]")
ax.set_ylabel(r"$w_L$ [mm/s] (up: +)")
ax.legend(frameon=False)
fig.tight_layout()
fig.savefig(os.path.join(here, "segregation.png"), dpi=150)
