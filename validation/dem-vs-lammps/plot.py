#!/usr/bin/python3
"""Plot results.csv (run.py): mu(I) and phi(I), LAMMPS against granulo."""
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
rows = list(csv.DictReader(open(os.path.join(here, "results.csv"))))
fig, (a, b) = plt.subplots(1, 2, figsize=(9, 3.8))
for code, style in (("lammps", dict(fmt="o", mfc="none", ms=8, label="LAMMPS (constant volume)")),
                    ("granulo", dict(fmt="s", ms=4, label="granulo (P and $\\dot\\gamma$ of LAMMPS)"))):
    r = [x for x in rows if x["code"] == code]
    I = [float(x["I"]) for x in r]
    Ie = [float(x["I_err"]) for x in r]
    a.errorbar(I, [float(x["mu"]) for x in r], xerr=Ie, yerr=[float(x["mu_err"]) for x in r],
               capsize=3, **style)
    b.errorbar(I, [float(x["phi"]) for x in r], xerr=Ie, yerr=[float(x["phi_err"]) for x in r],
               capsize=3, **style)
a.set_xlabel("$I$")
a.set_ylabel("$\\mu = |\\sigma_{xy}| / P$,  $P = -\\mathrm{tr}\\,\\sigma/3$")
b.set_xlabel("$I$")
b.set_ylabel("$\\phi$")
a.legend(fontsize=8)
fig.suptitle("thesis material (d = 2/3 mm, $\\mu_p$ = 0.5, e = 0.7, $k_n$ = 1e5 N/m), 2,000 spheres", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "mu_phi_of_I.png"), dpi=120)
