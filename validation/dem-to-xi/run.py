#!/usr/bin/python3
"""The dem-to-xi chain on granulo's own DEM data (issue 10):

1. mu(I), phi(I): `granulo fit` (Type = local rheology, Jop) of the
   Lees-Edwards sweep in data/mu-of-I/ (point-K/summary.json);
2. the annular DEM run in data/annular/ (profile.csv, summary.json) taken as
   the 1D Couette cell: R_in, R_out = the wall surfaces, P = the run's mean
   pressure, the inner wall at the speed of the grains touching it (they slip
   on the rough wall), bins whose centres lie inside the walls' sphere
   layers left out;
3. its profile fitted for A (Type = profile, ln v weighted by the block
   errors, only bins whose grains moved at least one mean diameter over the
   window) with the mu(I) of step 1;
4. xi from the DEM fields of the same run (Type = dem fields) with the mu_s
   of step 1, and the shear-band width (Type = shear band);
5. results.json, results.md (the table of the README) and the plot.

    validation/dem-to-xi/run.py build/bin/granulo [--data DIR]

The DEM runs themselves (long) are made by make_data.sh.
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))


def fit(granulo, prm, out, sets, may_fail=False):
    cmd = [granulo, "fit", prm, "--set", "Output/Directory=" + out, "--set", "Fit/Plot=false"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        if may_fail:
            return {"failed": r.stderr.strip()}
        sys.exit("run.py: %s failed: %s" % (" ".join(cmd), r.stderr.strip()))
    with open(os.path.join(out, "fit.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("granulo")
    ap.add_argument("--data", default=os.path.join(here, "data"))
    ap.add_argument("--output", default=os.path.join(here, "output"))
    a = ap.parse_args()
    granulo = os.path.realpath(a.granulo)
    data, out = a.data, a.output
    os.makedirs(out, exist_ok=True)

    # 1. local rheology
    mu_of_I = fit(granulo, os.path.join(here, "fit-mu-of-I.prm"), os.path.join(out, "mu-of-I"),
                  ["Fit/Data file=" + os.path.join(data, "mu-of-I")])
    law = {k: mu_of_I["parameters"][k]["value"] for k in ("mu_s", "mu_2", "I_0")}

    # 2. the annular run as a 1D cell
    with open(os.path.join(data, "annular", "summary.json")) as f:
        summary = json.load(f)
    walls = {w["name"]: w for w in summary["walls"]}
    R_in = walls["inner"]["surface"]["mean"]
    R_out = walls["outer"]["surface"]["mean"]
    v_in = walls["inner"]["grain_velocity"]["mean"]
    P = summary["steady"]["P"]["mean"]
    d = summary["mean_diameter"]
    with open(os.path.join(data, "annular", "profile.csv")) as f:
        rows = list(csv.DictReader(f))
    inside = [q for q in rows if R_in < float(q["r"]) < R_out]
    profile = os.path.join(out, "annular-profile-inside-walls.csv")
    with open(profile, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(inside)
    window_steps = summary["n_steps"] - summary["averaging_from_step"]
    scene = ["Geometry/Inner radius=%r" % R_in, "Geometry/Outer radius=%r" % R_out,
             "Material/Grain diameter=%r" % d, "Loading/Confining pressure=%r" % P,
             "Boundary conditions/Inner wall angular velocity=%r" % (v_in / R_in),
             "Rheology/mu_s=%r" % law["mu_s"], "Rheology/mu_2=%r" % law["mu_2"],
             "Rheology/I_0=%r" % law["I_0"], "Fit/Data file=" + profile]
    prm = os.path.join(here, "fit-annular.prm")

    # 3. A from the profile, bins that moved >= 1 d
    moved = [q for q in inside if float(q["displacement"]) >= 1]
    A_fit = fit(granulo, prm, os.path.join(out, "profile"), scene + ["Fit/Minimum displacement=1"],
                may_fail=True)
    A_all = fit(granulo, prm, os.path.join(out, "profile-all-bins"),
                scene + ["Fit/Minimum displacement=0"], may_fail=True)
    # 4. xi from the fields, shear band
    fields = fit(granulo, prm, os.path.join(out, "dem-fields"),
                 scene + ["Fit/Type=dem fields", "Fit/Parameters=", "Fit/Minimum displacement=1"],
                 may_fail=True)
    band = fit(granulo, prm, os.path.join(out, "shear-band"),
               scene + ["Fit/Type=shear band", "Fit/Parameters=", "Fit/Minimum displacement=1"],
               may_fail=True)

    def value(j, name):
        if "failed" in j:
            return None
        p = j["parameters"][name]
        return [p["value"]] + p["ci95"]

    res = {
        "mu_of_I": {k: value(mu_of_I, k) for k in ("mu_s", "mu_2", "I_0")},
        "mu_of_I_points": mu_of_I["n_points"],
        "annular": {"R_in": R_in, "R_out": R_out, "gap_over_d": (R_out - R_in) / d, "P": P,
                    "inner_grain_speed": v_in, "inner_wall_speed": walls["inner"]["wall_velocity"]["mean"],
                    "d": d, "n_steps": summary["n_steps"], "preparation_steps": summary["preparation_steps"],
                    "window_steps": window_steps, "time_step": summary["time_step"],
                    "wall_time_s": summary["wall_time_s"], "bins": len(rows), "bins_inside": len(inside),
                    "bins_moved_1d": len(moved), "window_steady": summary["window"]["steady"]},
        "profile_fit": {"A": value(A_fit, "Nonlocal amplitude"),
                        "xi_over_d_1.1_mu_s": None if "failed" in A_fit else
                        [A_fit["xi_over_d_at_1.1_mu_s"]["value"]] + A_fit["xi_over_d_at_1.1_mu_s"]["ci95"],
                        "reduced_chi2": A_fit.get("reduced_chi2"), "n_points": A_fit.get("n_points"),
                        "failed": A_fit.get("failed")},
        "profile_fit_all_bins": {"A": value(A_all, "Nonlocal amplitude"),
                                 "reduced_chi2": A_all.get("reduced_chi2"), "n_points": A_all.get("n_points"),
                                 "failed": A_all.get("failed")},
        "dem_fields": fields if "failed" in fields else
        {"A": value(fields, "Nonlocal amplitude"), "nu": value(fields, "Cooperativity exponent"),
         "n_points": fields["n_points"],
         "extra": {k: v for k, v in fields.items() if k not in ("parameters",)}},
        "shear_band": band if "failed" in band else
        {"lambda": value(band, "Shear band width"), "lambda_over_d": band.get("lambda_over_d")},
    }
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(res, f, indent=1)
    print(json.dumps(res, indent=1))
    subprocess.run(["/usr/bin/python3", os.path.join(here, "plot.py"), out], check=False)


if __name__ == "__main__":
    main()
