#!/usr/bin/python3
"""The thesis cell in 2D (r, z): v_theta(r) on the bottom plate and at
mid-height, local and non-local, and the shear-band width of thesis Eq. 4.1.

`granulo solve prm/thesis-cell.prm` (R_in = 60 mm, R_out = 120 mm, fill
height 20 mm, rough bottom plate at Omega = 2 rad/s, rough cylinders and top
plate at rest, top pressure P) for P = 10, 25, 50 kPa, Model = nonlocal and
local, with one grain diameter d (README: which and why), for two drives:

  bottom      the bundled cell: only the bottom plate turns;
  with-bottom the inner cylinder turns with the bottom plate (one --set),
              the drive under which Eq. 4.1 starts at Omega R_in at the
              inner cylinder.

The solver writes profile_bottom.csv (one grain diameter above the plate,
z = d) and profile_mid_height.csv (z = H/2). Each profile is fitted with
thesis Eq. 4.1, v = Omega R_in exp(-(r - R_in)/lambda), by `granulo fit`
(Type = shear band, fit-shear-band.prm: ln v, the amplitude fixed to the
inner cylinder's speed Omega R_in) where the inner cylinder turns, and,
for every profile, with a free-amplitude exponential v = v_0 exp(-(r -
r_0)/lambda) (least squares in ln v) on the range where it is exponential
(README: how that range is found).

    validation/thesis-cell/run.py build/bin/granulo    # 12 solves + fits + plot
    validation/thesis-cell/run.py --plot-only          # fits and plot from data/
    validation/thesis-cell/run.py build/bin/granulo --mesh-check   # non-local on 60 x 40 (6 solves), mesh_check.csv
"""
import csv
import json
import os
import shutil
import subprocess
import sys

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
prm = os.path.join(repo, "prm", "thesis-cell.prm")
R_in, R_out, H, Omega = 0.06, 0.12, 0.02, 2.0
d = 2.5e-3  # mean diameter of d_S = 2 mm and d_L = 3 mm (README)
pressures_kPa = [10, 25, 50]
models = os.environ.get("MODELS", "nonlocal,local").split(",")
drives = {"bottom": [],
          "with-bottom": ["--set", "Boundary conditions/Inner wall angular velocity=%g" % Omega]}
layers = {"bottom": "profile_bottom.csv", "mid": "profile_mid_height.csv"}
thesis = {10: (10.1, 0.8), 25: (7.8, 0.6), 50: (5.9, 0.5)}  # Table 4.1, d_L/d_S = 1.5 [mm]
thesis_all = {10: [(8.2, 0.6), (10.1, 0.8), (13.4, 1.1)],
              25: [(6.5, 0.5), (7.8, 0.6), (9.9, 0.8)],
              50: [(5.1, 0.4), (5.9, 0.5), (7.2, 0.6)]}
# mesh: the bundled one (30 x 20 cells, degree 2; README: mesh convergence)
MESH = []
# free-amplitude fits: points between these fractions of the profile's
# largest speed, on the decaying side (README)
UPPER, LOWER = 0.5, 1e-3
TOLERANCE = 0.1  # largest |ln(v_fit / v)| on the fitted range


def name(P, model, drive):
    return "P%d-%s-%s" % (P, model, drive)


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return np.array([float(x["r"]) for x in rows]), np.array([float(x["v_theta"]) for x in rows])


def solve_case(granulo, n, P, model, extra):
    """One solve (reused if output/n has a summary.json): its runs.csv row
    (None if reused) and the output folder."""
    out = os.path.join(here, "output", n)
    cmd = ["nice", "-n", "10", granulo, "solve", prm,
           "--set", "Loading/Confining pressure=%g" % (P * 1e3),
           "--set", "Rheology/Model=" + model,
           "--set", "Material/Grain diameter=%g" % d,
           "--set", "Output/Directory=" + out] + extra
    if os.path.exists(os.path.join(out, "summary.json")) and "--rerun" not in sys.argv:
        print("reusing " + out, flush=True)  # a finished run of this case
        return None, out
    print(" ".join(cmd), flush=True)
    load = " ".join(open("/proc/loadavg").read().split()[:3])  # when the solve starts
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    return {"case": n, "n_dofs": s["n_dofs"],
            "newton_iterations": s["newton_iterations"],
            "wall_time_s": round(s["wall_time_s"], 2),
            "torque_bottom": s["torques"].get("bottom"),
            "regularisation": json.dumps(s.get("regularisation", {})),
            "load_average": load}, out


def write_runs(new_rows):
    """data/runs.csv: the rows of this invocation's solves replace those of
    the same case; rows of reused runs are kept as they were measured."""
    path = os.path.join(here, "data", "runs.csv")
    rows = []
    if os.path.exists(path):
        with open(path) as f:
            rows = list(csv.DictReader(f))
    names = {r["case"] for r in new_rows}
    rows = [r for r in rows if r["case"] not in names] + new_rows
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def run_and_keep(granulo, n, P, model, args, new_rows):
    """Solve one case, add its row to runs.csv, keep its profiles in data/."""
    row, out = solve_case(granulo, n, P, model, args)
    if row:
        new_rows.append(row)
        write_runs(new_rows)
    for layer, f in layers.items():
        shutil.copy(os.path.join(out, f),
                    os.path.join(here, "data", "%s-%s.csv" % (n, layer)))


def run_cases(granulo):
    os.makedirs(os.path.join(here, "data"), exist_ok=True)
    new_rows = []
    for P in pressures_kPa:
        for model in models:
            for drive, extra in drives.items():
                run_and_keep(granulo, name(P, model, drive), P, model, MESH + extra, new_rows)


# mesh check of the non-local profiles: every cell count doubled (60 x 40;
# the z grading of 4 kept, so the meshes are not nested: the profiles are
# compared by linear interpolation at the bundled mesh's radii)
FINE = ["--set", "Discretization/Number of cells=60",
        "--set", "Discretization/Number of cells along z=40"]
FLOOR = 1e-3  # relative changes are taken where v/v_max >= FLOOR


def mesh_check(granulo):
    new_rows = []
    for P in pressures_kPa:
        for drive, extra in drives.items():
            run_and_keep(granulo, name(P, "nonlocal", drive) + "-60x40", P, "nonlocal",
                         FINE + extra, new_rows)


def mesh_check_table():
    """max |v_fine - v| / (Omega R_in) and the largest relative change where
    v >= FLOOR v_max, per profile (mesh_check.csv)."""
    rows = []
    for P in pressures_kPa:
        for drive in drives:
            for layer in layers:
                coarse = os.path.join(here, "data", "%s-%s.csv" % (name(P, "nonlocal", drive), layer))
                fine = os.path.join(here, "data", "%s-60x40-%s.csv" % (name(P, "nonlocal", drive), layer))
                if not (os.path.exists(coarse) and os.path.exists(fine)):
                    continue
                r, v = read(coarse)
                rf, vf = read(fine)
                vi = np.interp(r, rf, vf)
                keep = v >= FLOOR * v.max()
                rel = np.abs(vi[keep] - v[keep]) / v[keep]
                k = int(np.argmax(rel))
                rows.append({"P_kPa": P, "drive": drive, "layer": layer,
                             "max_change_over_Omega_R_in": "%.2g" % (np.max(np.abs(vi - v)) / (Omega * R_in)),
                             "max_relative_change": "%.2g" % rel[k],
                             "at_r_mm": "%.1f" % (r[keep][k] * 1e3)})
    if rows:
        with open(os.path.join(here, "mesh_check.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
        for row in rows:
            print(row)


def eq41_fit(granulo, data, P):
    """granulo fit, Type = shear band: lambda [mm], its 95 % interval, where it holds."""
    out = os.path.join(here, "output", "fit-" + os.path.basename(data)[:-4])
    subprocess.run([granulo, "fit", os.path.join(here, "fit-shear-band.prm"),
                    "--set", "Fit/Data file=" + data, "--set", "Fit/Plot=false",
                    "--set", "Material/Grain diameter=%g" % d,
                    "--set", "Loading/Confining pressure=%g" % (P * 1e3),
                    "--set", "Output/Directory=" + out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "fit.json")) as f:
        j = json.load(f)
    p = j["parameters"]["Shear band width"]
    return p["value"] * 1e3, [x * 1e3 for x in p["ci95"]], j["fit_holds"]


def exponential_range(r, v):
    """Indices of the decaying side of the profile between UPPER and LOWER of
    its largest speed (beyond its maximum)."""
    k = int(np.argmax(v))
    vmax = v[k]
    idx = [i for i in range(k, len(r)) if LOWER * vmax <= v[i] <= UPPER * vmax]
    # stop at the first point that rises again or leaves the band
    keep = []
    for i in idx:
        if keep and i != keep[-1] + 1:
            break
        keep.append(i)
    return np.array(keep, dtype=int)


def free_fit(r, v):
    """ln v = ln v0 - (r - r_0)/lambda on exponential_range: lambda [mm],
    its standard error, the range, the largest |ln misfit|."""
    idx = exponential_range(r, v)
    if len(idx) < 4:
        return None
    x, y = r[idx], np.log(v[idx])
    A = np.vstack([np.ones_like(x), x]).T
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    resid = y - A @ coef
    s2 = float(resid @ resid) / (len(x) - 2)
    cov = s2 * np.linalg.inv(A.T @ A)
    lam = -1 / coef[1]
    lam_err = np.sqrt(cov[1, 1]) / coef[1] ** 2
    worst = float(np.max(np.abs(resid)))
    return {"exponential": "yes" if worst <= TOLERANCE else "no",
            "lambda_mm": lam * 1e3, "lambda_err_mm": lam_err * 1e3,
            "r_from_mm": x[0] * 1e3, "r_to_mm": x[-1] * 1e3,
            "max_abs_ln_misfit": worst}


def analyse(granulo):
    results = []
    # without granulo (--plot-only) the Eq. 4.1 fits of the last full run are kept
    previous = {}
    if not granulo and os.path.exists(os.path.join(here, "results.csv")):
        with open(os.path.join(here, "results.csv")) as f:
            for row in csv.DictReader(f):
                previous[(row["P_kPa"], row["model"], row["drive"], row["layer"])] = {
                    k: v for k, v in row.items() if k.startswith("eq41") and v}
    for P in pressures_kPa:
        for model in models:
            for drive in drives:
                for layer in layers:
                    data = os.path.join(here, "data", "%s-%s.csv" % (name(P, model, drive), layer))
                    if not os.path.exists(data):
                        continue
                    r, v = read(data)
                    row = {"P_kPa": P, "model": model, "drive": drive, "layer": layer,
                           "v_max_m_s": float(v.max())}
                    ff = free_fit(r, v)
                    if ff:
                        row.update(ff)
                    row.update(previous.get((str(P), model, drive, layer), {}))
                    if drive == "with-bottom" and granulo:
                        lam, ci, holds = eq41_fit(granulo, data, P)
                        row.update({"eq41_lambda_mm": lam, "eq41_ci95_mm": "%.3g .. %.3g" % tuple(ci),
                                    "eq41_holds_to_mm": holds["to"] * 1e3})
                    row["thesis_lambda_mm"] = "%.1f +- %.1f" % thesis[P]
                    results.append(row)
    keys = []
    for row in results:
        keys += [k for k in row if k not in keys]
    with open(os.path.join(here, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for row in results:
            w.writerow({k: ("%.4g" % v if isinstance(v, float) else v) for k, v in row.items()})
    for row in results:
        print(row)

    fig, ax = plt.subplots(2, 2, figsize=(11, 8), sharex=True, sharey=True)
    colors = {10: "C0", 25: "C1", 50: "C2"}
    for j, drive in enumerate(drives):
        for i, layer in enumerate(layers):
            a = ax[i, j]
            for P in pressures_kPa:
                for model, style in (("nonlocal", "-"), ("local", ":")):
                    path = os.path.join(here, "data", "%s-%s.csv" % (name(P, model, drive), layer))
                    if not os.path.exists(path):
                        continue
                    r, v = read(path)
                    a.semilogy(r * 1e3, v / (Omega * R_in), style, color=colors[P],
                               label="%d kPa, %s" % (P, model))
                lam = thesis[P][0] * 1e-3
                rr = np.linspace(R_in, R_out, 50)
                a.semilogy(rr * 1e3, np.exp(-(rr - R_in) / lam), "--", color=colors[P], lw=0.6,
                           label="Eq. 4.1, thesis lambda (%d kPa)" % P if (i, j) == (0, 0) else None)
            a.set_title("%s drive, %s" % (drive, "z = d above the bottom" if layer == "bottom" else "mid-height z = H/2"))
            a.set_ylim(1e-8, 3)
            a.grid(True, which="major", lw=0.3)
            if i == 1:
                a.set_xlabel("r [mm]")
            if j == 0:
                a.set_ylabel("v_theta / (Omega R_in)")
    ax[0, 0].legend(fontsize=6.5, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "profiles.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    granulo = None if sys.argv[1] == "--plot-only" else os.path.abspath(sys.argv[1])
    if granulo and "--fits-only" not in sys.argv:
        if "--mesh-check" in sys.argv:
            mesh_check(granulo)
        else:
            run_cases(granulo)
    mesh_check_table()
    if "--mesh-check" not in sys.argv:
        analyse(granulo)
