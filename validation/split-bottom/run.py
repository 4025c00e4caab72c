#!/usr/bin/python3
"""Split-bottom cell (Fenistein-van Hecke): surface profiles and their scaling.

For every fill height H = 10, 20, 30, 40, 50 mm, `granulo solve
prm/split-bottom.prm --set Geometry/Height=H` (the bundled set-up, mesh
included: two adaptive cycles from 40 x 30) gives omega(r) on the free
surface; omega/Omega is fitted with the error function 1/2 (1 + erf((r -
R_c)/W)). The same case is solved with one more adaptive cycle (REFINED
below) and the largest change of
omega/Omega at the radii of the bundled mesh is reported: the profile's
mesh convergence. Then power laws W = a H^alpha and
(R_s - R_c)/R_s = c (H/R_s)^beta are fitted (least squares in logs) and
compared with the published scalings (README).

    validation/split-bottom/run.py build/bin/granulo      # solves (CPU-heavy), fits, plots
    validation/split-bottom/run.py --plot-only           # fits and plots from data/

Solves run under `nice -n 10`, one at a time. Results: data/profile_H*.csv
(surface profiles, bundled mesh), data/profile_H*_refined.csv (one more
refinement), data/runs.csv (unknowns, Newton iterations, times, mesh
change), results.csv (R_c, W per H), power_laws.json, profiles.png,
scaling.png.
"""
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import matplotlib
import matplotlib.ticker
import numpy as np
from scipy.optimize import curve_fit
from scipy.special import erf

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
prm = os.path.join(repo, "prm", "split-bottom.prm")
heights_mm = [10, 20, 30, 40, 50]
R_in, R_s, R_out, Omega = 0.065, 0.085, 0.105, 0.16
# "one more refinement" of the bundled set-up: every cell of its mesh split
# once (an adaptive cycle that refines all cells and coarsens none; the
# solution is carried over to the refined mesh, then Newton converges there)
# one more adaptive cycle than the bundled set-up's two
REFINED = ["--set", "Mesh refinement/Refinement cycles=3"]
# heights whose refined run is made (all by default; run.py GRANULO H ...)
refine_heights = heights_mm
# largest omega/Omega of the fitted erf at the inner cylinder for a height to
# enter the power-law fits (a band clear of the wall)
WALL = 1e-2


def prm_entry(section, entry):
    """Value of `set entry` inside `subsection section` of the bundled prm."""
    current = []
    with open(prm) as f:
        for line in f:
            words = line.split("#")[0].strip()
            if words.startswith("subsection "):
                current.append(words[len("subsection "):].strip())
            elif words == "end":
                current.pop()
            elif words.startswith("set ") and current and current[-1] == section:
                name, value = words[4:].split("=", 1)
                if name.strip() == entry:
                    return value.strip()
    return None


def read_profile(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    r = np.array([float(x["r"]) for x in rows])
    omega = np.array([float(x["omega"]) for x in rows])
    return r, omega


def solve(granulo, H_mm, extra, name):
    """The case's output folder, summary.json and the load average when its
    solve started (None if a finished run in output/ is reused)."""
    out = os.path.join(here, "output", name)
    if os.path.exists(os.path.join(out, "summary.json")) and "--rerun" not in sys.argv:
        print("reusing " + out, flush=True)  # a finished run of this case
        with open(os.path.join(out, "summary.json")) as f:
            return out, json.load(f), None
    cmd = ["nice", "-n", "10", granulo, "solve", prm,
           "--set", "Geometry/Height=%g" % (H_mm * 1e-3),
           "--set", "Output/Directory=" + out] + extra
    print(" ".join(cmd), flush=True)
    load = " ".join(open("/proc/loadavg").read().split()[:3])
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    return out, summary, load


def mesh_change(coarse, fine):
    """max |omega_fine - omega_coarse| / Omega at the coarse radii (the
    refined mesh holds every radius of the coarse one; elsewhere linear
    interpolation of the fine profile)."""
    r_c, w_c = coarse
    r_f, w_f = fine
    return float(np.max(np.abs(np.interp(r_c, r_f, w_f) - w_c)) / Omega)


def run_cases(granulo):
    os.makedirs(os.path.join(here, "data"), exist_ok=True)
    path = os.path.join(here, "data", "runs.csv")
    runs = []
    if os.path.exists(path):
        with open(path) as f:
            runs = list(csv.DictReader(f))
    for H in heights_mm:
        old = [r for r in runs if int(r["H_mm"]) == H]
        row = dict(old[0]) if old else {"H_mm": H}
        cases = [("", [])] + ([("_refined", REFINED)] if H in refine_heights else [])
        for tag, extra in cases:
            out, s, load = solve(granulo, H, extra, "H%d%s" % (H, tag))
            shutil.copy(os.path.join(out, "profile.csv"),
                        os.path.join(here, "data", "profile_H%d%s.csv" % (H, tag)))
            row["n_dofs" + tag] = s["n_dofs"]
            row["newton_iterations" + tag] = s["newton_iterations"]
            row["wall_time_s" + tag] = round(s["wall_time_s"], 2)
            if load:  # a run made now; a reused run keeps the load it was measured at
                row["load_average" + tag] = load
        if H in refine_heights:
            row["max_change_over_Omega"] = "%.3g" % mesh_change(
                read_profile(os.path.join(here, "data", "profile_H%d.csv" % H)),
                read_profile(os.path.join(here, "data", "profile_H%d_refined.csv" % H)))
        runs = [r for r in runs if int(r["H_mm"]) != H] + [row]
        print(row, flush=True)
        runs.sort(key=lambda r: int(r["H_mm"]))
        keys = []
        for r in runs:
            keys += [k for k in r if k not in keys]
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=keys)
            w.writeheader()
            w.writerows(runs)


def erf_profile(r, R_c, W):
    return 0.5 * (1 + erf((r - R_c) / W))


def power_law(x, y):
    """ln y = ln c + beta ln x: (c, beta, standard error of beta)."""
    X = np.vstack([np.ones_like(x), np.log(x)]).T
    coef, res, *_ = np.linalg.lstsq(X, np.log(y), rcond=None)
    n = len(x)
    resid = np.log(y) - X @ coef
    s2 = float(resid @ resid) / max(n - 2, 1)
    cov = s2 * np.linalg.inv(X.T @ X)
    return math.exp(coef[0]), coef[1], math.sqrt(cov[1, 1])


def analyse():
    results = []
    profiles = {}
    for H in heights_mm:
        path = os.path.join(here, "data", "profile_H%d.csv" % H)
        if not os.path.exists(path):
            print("H = %d mm: no data" % H)
            continue
        r, omega = read_profile(path)
        y = omega / Omega
        (R_c, W), cov = curve_fit(erf_profile, r, y, p0=(R_s, 3e-3))
        err = np.sqrt(np.diag(cov))
        rms = float(np.sqrt(np.mean((erf_profile(r, R_c, W) - y) ** 2)))
        profiles[H] = (r, y, R_c, W)
        # the fitted erf at the inner cylinder: a band clear of the wall
        # (below WALL there) is an error function; one that reaches the
        # wall is cut by it (omega = 0 there) and left out of the power laws
        at_wall = float(erf_profile(R_in, R_c, W))
        results.append({"H_mm": H, "R_c_mm": R_c * 1e3, "R_c_err_mm": err[0] * 1e3,
                        "W_mm": W * 1e3, "W_err_mm": err[1] * 1e3,
                        "R_s_minus_R_c_over_R_s": (R_s - R_c) / R_s,
                        "rms_erf_misfit": rms, "erf_at_inner_wall": at_wall,
                        "in_power_laws": "yes" if at_wall < WALL else "no"})
    with open(os.path.join(here, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        for row in results:
            w.writerow({k: ("%.4g" % v if isinstance(v, float) else v) for k, v in row.items()})

    all_H = np.array([x["H_mm"] for x in results]) * 1e-3
    all_W = np.array([x["W_mm"] for x in results]) * 1e-3
    all_shift = np.array([x["R_s_minus_R_c_over_R_s"] for x in results])
    used = np.array([x["in_power_laws"] == "yes" for x in results])
    H, W, shift = all_H[used], all_W[used], all_shift[used]
    a, alpha, alpha_err = power_law(H, W)
    ok = shift > 0
    c, beta, beta_err = power_law(H[ok] / R_s, shift[ok])
    laws = {"W": {"law": "W = a H^alpha (SI)", "a": a, "alpha": alpha,
                  "alpha_stderr": alpha_err, "published_alpha": 2. / 3.},
            "R_c": {"law": "(R_s - R_c)/R_s = c (H/R_s)^beta", "c": c, "beta": beta,
                    "beta_stderr": beta_err, "published_beta": 2.5,
                    "published_c": 1.0,
                    "heights_used_mm": [int(round(h * 1e3)) for h, k in zip(H, ok) if k]},
            "heights_left_out_mm": [x["H_mm"] for x in results if x["in_power_laws"] == "no"],
            "left_out_because": "the fitted erf exceeds %g at the inner cylinder: the band reaches the wall" % WALL}
    with open(os.path.join(here, "power_laws.json"), "w") as f:
        json.dump(laws, f, indent=2)
    print(json.dumps(laws, indent=2))
    for row in results:
        print("H = %2d mm: R_c = %.3f mm, W = %.3f mm, rms erf misfit %.3g"
              % (row["H_mm"], row["R_c_mm"], row["W_mm"], row["rms_erf_misfit"]))

    # profiles
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for Hm, (r, y, R_c, W_) in profiles.items():
        line, = ax[0].plot(r * 1e3, y, ".", ms=2.5, label="H = %d mm" % Hm)
        rr = np.linspace(R_in, R_out, 400)
        ax[0].plot(rr * 1e3, erf_profile(rr, R_c, W_), "-", lw=0.8, color=line.get_color())
        ax[1].plot((r - R_c) / W_, y, ".", ms=2.5, color=line.get_color(), label="H = %d mm" % Hm)
    x = np.linspace(-3, 3, 200)
    ax[1].plot(x, 0.5 * (1 + erf(x)), "k-", lw=1, label="1/2 (1 + erf(x))")
    ax[0].axvline(R_s * 1e3, color="grey", lw=0.5, ls="--")
    ax[0].set_xlabel("r [mm]")
    ax[0].set_ylabel("omega / Omega on the surface")
    ax[0].set_title("granulo (dots) and erf fits (lines)")
    ax[0].legend(fontsize=8)
    ax[1].set_xlim(-4, 4)
    ax[1].set_xlabel("(r - R_c) / W")
    ax[1].set_ylabel("omega / Omega")
    ax[1].set_title("rescaled")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "profiles.png"), dpi=130)

    # scaling
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    hh = np.linspace(all_H.min() * 0.9, all_H.max() * 1.1, 100)
    ax[0].loglog(H * 1e3, W * 1e3, "o", label="granulo (erf fit)")
    if (~used).any():
        ax[0].loglog(all_H[~used] * 1e3, all_W[~used] * 1e3, "o", mfc="none", color="C0",
                     label="band at the inner cylinder (not fitted)")
        ax[1].loglog(all_H[~used] / R_s, all_shift[~used], "o", mfc="none", color="C0",
                     label="band at the inner cylinder (not fitted)")
    ax[0].loglog(hh * 1e3, a * hh ** alpha * 1e3, "-",
                 label="fit: W ~ H^%.2f +- %.2f" % (alpha, alpha_err))
    ax[0].loglog(hh * 1e3, W[len(W) // 2] * (hh / H[len(H) // 2]) ** (2. / 3.) * 1e3, "--",
                 label="W ~ H^(2/3) (through the middle point)")
    ax[0].set_xlabel("H [mm]")
    ax[0].set_ylabel("W [mm]")
    ax[0].legend(fontsize=8)
    ax[1].loglog(H[ok] / R_s, shift[ok], "o", label="granulo (erf fit)")
    xx = hh / R_s
    ax[1].loglog(xx, c * xx ** beta, "-", label="fit: %.2f (H/R_s)^%.2f +- %.2f" % (c, beta, beta_err))
    ax[1].loglog(xx, xx ** 2.5, "--", label="(H/R_s)^(5/2) (Fenistein et al. 2004)")
    ax[1].set_xlabel("H / R_s")
    ax[1].set_ylabel("(R_s - R_c) / R_s")
    ax[1].legend(fontsize=8)
    plain = matplotlib.ticker.FuncFormatter(lambda v, _: "%g" % v)
    for axis in (ax[0].xaxis, ax[0].yaxis, ax[1].xaxis, ax[1].yaxis):
        axis.set_major_formatter(plain)
    for axis in (ax[0].xaxis, ax[0].yaxis, ax[1].xaxis):  # less than a decade
        axis.set_minor_formatter(plain)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "scaling.png"), dpi=130)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if sys.argv[1] != "--plot-only":
        # optional: the heights to run (default all), "refine=H,H" for the
        # heights whose refined run is made (default all)
        args = [a for a in sys.argv[2:] if a != "--rerun"]
        for a in args:
            if a.startswith("refine="):
                refine_heights = [int(x) for x in a[7:].split(",") if x]
        hs = [int(a) for a in args if not a.startswith("refine=")]
        if hs:
            heights_mm[:] = hs
        run_cases(os.path.abspath(sys.argv[1]))
        heights_mm[:] = [10, 20, 30, 40, 50]
    analyse()
