#!/usr/bin/python3
"""Plot results-*.csv (run.py): mu(I) and phi(I), LAMMPS against granulo."""
import csv
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

here = os.path.dirname(os.path.abspath(__file__))
fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
series = [
    ("granular-no-tension", "lammps-granular-no-tension", dict(fmt="o", mfc="none", ms=9, color="C0",
     label="LAMMPS granular + limit_damping (granulo's law)")),
    ("granular-no-tension", "granulo", dict(fmt="s", ms=4, color="C0", label="granulo at that P, $\\dot\\gamma$")),
    ("hooke-history", "lammps-hooke-history", dict(fmt="D", mfc="none", ms=8, color="C1",
     label="LAMMPS gran/hooke/history (tension)")),
    ("hooke-history", "granulo", dict(fmt="^", ms=4, color="C1", label="granulo at that P, $\\dot\\gamma$")),
]
for pairs, code, style in series:
    path = os.path.join(here, "results-%s.csv" % pairs)
    if not os.path.exists(path):
        continue
    r = [x for x in csv.DictReader(open(path)) if x["code"] == code]
    I = [float(x["I"]) for x in r]
    Ie = [float(x["I_err"]) for x in r]
    a.errorbar(I, [float(x["mu"]) for x in r], xerr=Ie, yerr=[float(x["mu_err"]) for x in r],
               capsize=3, ls="none", **style)
    b.errorbar(I, [float(x["phi"]) for x in r], xerr=Ie, yerr=[float(x["phi_err"]) for x in r],
               capsize=3, ls="none", **style)
a.set_xlabel("$I$")
a.set_ylabel("$\\mu = |\\sigma_{xy}| / P$,  $P = -\\mathrm{tr}\\,\\sigma/3$")
b.set_xlabel("$I$")
b.set_ylabel("$\\phi$")
a.legend(fontsize=7)
fig.suptitle("thesis material ($d$ = 2 and 3 mm, $\\mu_p$ = 0.5, e = 0.7, $k_n$ = 1e5 N/m), 2,000 spheres, P ≈ 10 kPa",
             fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(here, "mu_phi_of_I.png"), dpi=120)
