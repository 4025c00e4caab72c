#!/usr/bin/python3
"""Synthetic round trip of `granulo fit` (Type = profile): profiles made by
`granulo solve` at a known A (0.1, 0.48, 2; also the ends 0.05 and 5 of the
range the fit must cover), 200 points with 2 % multiplicative noise (fixed
seeds), fitted for A from the default start A = 0.48. Writes results.csv,
results.md and round_trip.png here.

    validation/synthetic-round-trip/run.py GRANULO
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
granulo = os.path.abspath(sys.argv[1])
cases = [(0.05, 101), (0.1, 102), (0.48, 103), (2.0, 104), (5.0, 105)]
noise = 0.02

rows = []
with tempfile.TemporaryDirectory() as tmp:
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.3))
    for A, seed in cases:
        data = os.path.join(tmp, "A-%g.csv" % A)
        subprocess.run(["/usr/bin/python3", os.path.join(here, "make_data.py"), granulo,
                        str(A), str(noise), str(seed), data], check=True)
        out = os.path.join(tmp, "fit-%g" % A)
        subprocess.run([granulo, "fit", os.path.join(repo, "prm", "fit-couette-xi.prm"),
                        "--set", "Fit/Data file=" + data, "--set", "Fit/Plot=false",
                        "--set", "Output/Directory=" + out], check=True,
                       stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "fit.json")) as f:
            j = json.load(f)
        p = j["parameters"]["Nonlocal amplitude"]
        lo, hi = p["ci95"]
        rows.append(dict(A_true=A, seed=seed, n_points=j["n_points"], A_fit=p["value"],
                         ci95_low=lo, ci95_high=hi, inside=lo <= A <= hi,
                         rel_error=p["value"] / A - 1, reduced_chi2=j["reduced_chi2"],
                         forward_solves=j["forward_solves"],
                         xi_over_d=j["xi_over_d_at_1.1_mu_s"]["value"],
                         wall_time_s=j["wall_time_s"]))
        with open(os.path.join(out, "fit.csv")) as f:
            pts = list(csv.DictReader(f))
        x = [float(q["x"]) for q in pts]
        line, = ax.semilogy(x, [float(q["data"]) for q in pts], "o", ms=2, alpha=0.6)
        ax.semilogy(x, [float(q["model"]) for q in pts], "-", color=line.get_color(), lw=1,
                    label="A = %g: fit %.4f" % (A, p["value"]))
        bx.errorbar([A], [p["value"] / A], yerr=[[(p["value"] - lo) / A], [(hi - p["value"]) / A]],
                    fmt="o", color=line.get_color(), capsize=3)
    ax.set_xlabel("r [m]")
    ax.set_ylabel("v_theta [m/s]")
    ax.legend(fontsize=7)
    ax.set_title("data (2 % noise) and fitted profiles", fontsize=9)
    bx.axhline(1, color="k", lw=0.7)
    bx.set_xscale("log")
    bx.set_xlabel("A used to make the data")
    bx.set_ylabel("A fitted / A  (95 % interval)")
    bx.set_title("start A = 0.48 for every case", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "round_trip.png"), dpi=120)

keys = list(rows[0].keys())
with open(os.path.join(here, "results.csv"), "w") as f:
    w = csv.DictWriter(f, keys)
    w.writeheader()
    w.writerows(rows)
with open(os.path.join(here, "results.md"), "w") as f:
    f.write("| A | points | A fitted | 95 % interval | inside | rel. error | reduced chi2 "
            "| forward solves | xi/d at 1.1 mu_s |\n|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write("| %g | %d | %.5f | [%.5f, %.5f] | %s | %+.1e | %.2f | %d | %.3f |\n"
                % (r["A_true"], r["n_points"], r["A_fit"], r["ci95_low"], r["ci95_high"],
                   "yes" if r["inside"] else "no", r["rel_error"], r["reduced_chi2"],
                   r["forward_solves"], r["xi_over_d"]))
print(open(os.path.join(here, "results.md")).read())
