#!/usr/bin/python3
"""Thesis Table 4.1 -> the A (and xi/d) the 2D thesis cell needs.

The 2D version of run.py: each of the nine shear-band widths lambda
(P = 10, 25, 50 kPa; d_L/d_S = 1.25, 1.5, 2.0, d_S = 2 mm, d = (d_S + d_L)/2)
is taken as the profile v_theta = Omega R_in exp(-(r - R_in)/lambda)
(thesis Eq. 4.1, Omega = 2 rad/s, the bottom plate's speed) on 100 points
at the centres of 100 equal steps across the gap (the cylinders at rest are
left out: the model's speed is 0 there), and `granulo fit` (Type = profile,
ln v misfit, equal weights) finds the amplitude A for which the 2D
non-local model of the bottom-driven thesis cell (fit-thesis-cell-bottom.prm
= prm/thesis-cell.prm: rough bottom plate at Omega, rough cylinders and top
plate at rest, P on the top plate, gravity, 30 x 20 cells) comes closest
along the line one grain above the bottom plate (Fit/Profile = bottom,
z = min(d, H/2): the line of profile_bottom.csv). lambda - err and
lambda + err give the range.

--drive with-bottom turns the inner cylinder with the bottom plate, and
--line mid-height fits the line z = H/2 instead (other variants).

The first fit (P = 10 kPa, d_L/d_S = 1.5) starts from A = 0.48 (the
file's); every other fit starts from the A of the central lambda fit
before it (the order: d_L/d_S = 1.5, 1.25, 2.0 at 10, 25, 50 kPa) (a 2D solve at small A
costs 20-80 Newton iterations; the start does not decide the result, see
README). Fits are kept in OUTPUT/<case>/ and reused when their fit.json
exists (delete the folder to redo one).

    validation/thesis-table-4.1/run2d.py GRANULO [--output DIR] [--drive bottom|with-bottom]
                                         [--line bottom|mid-height] [--only-central]
"""
import argparse
import csv
import json
import os
import resource
import subprocess
import time

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
R_in, R_out, Omega, d_S = 0.06, 0.12, 2.0, 2e-3
table = {  # P [kPa]: {d_L/d_S: (lambda, error) [mm]}
    10: {1.25: (8.2, 0.6), 1.5: (10.1, 0.8), 2.0: (13.4, 1.1)},
    25: {1.25: (6.5, 0.5), 1.5: (7.8, 0.6), 2.0: (9.9, 0.8)},
    50: {1.25: (5.1, 0.4), 1.5: (5.9, 0.5), 2.0: (7.2, 0.6)},
}

ap = argparse.ArgumentParser()
ap.add_argument("granulo")
ap.add_argument("--output", default=os.path.join(repo, "output", "thesis-table-4.1-2d"))
ap.add_argument("--drive", choices=("bottom", "with-bottom"), default="bottom")
ap.add_argument("--line", choices=("bottom", "mid-height"), default="bottom")
ap.add_argument("--only-central", action="store_true", help="lambda only, not lambda -+ err")
ap.add_argument("--cases", default="", help="only these, e.g. 10:1.5,25:1.5 (P kPa:d_L/d_S)")
ap.add_argument("--start", type=float, default=None,
                help="every fit from this A (default: the first from 0.48, the others from "
                     "the central fit before them)")
ap.add_argument("--set", action="append", default=[], help="passed on to granulo fit")
ap.add_argument("--tables-only", action="store_true",
                help="run no fit: the tables and plots from the fits kept in OUTPUT")
args = ap.parse_args()
granulo = os.path.abspath(args.granulo)
variant = "%s-%s" % (args.drive, args.line)
suffix = "" if variant == "bottom-bottom" else "-" + variant
prm = os.path.join(here, "fit-thesis-cell-bottom.prm")


def fit(case, P, d, lam, start, run_allowed=True):
    folder = os.path.join(args.output, variant, case)
    out = os.path.join(folder, "fit")
    # a case outside --cases is only tabulated (before, one that had failed
    # was run again)
    if not os.path.exists(os.path.join(out, "fit.json")) and (args.tables_only or
                                                            not run_allowed):
        if not os.path.exists(os.path.join(folder, "run.json")):
            return None, {"message": "not run", "cpu_s": float("nan"), "wall_s": float("nan"),
                          "load_start": float("nan")}, []
        with open(os.path.join(folder, "run.json")) as f:
            return None, json.load(f), []
    if not os.path.exists(os.path.join(out, "fit.json")):
        os.makedirs(folder, exist_ok=True)
        r = R_in + (np.arange(100) + 0.5) * (R_out - R_in) / 100
        data = os.path.join(folder, "band.csv")
        with open(data, "w") as f:
            f.write("r,v_theta\n")
            for x in r:
                f.write("%.10g,%.10g\n" % (x, Omega * R_in * np.exp(-(x - R_in) / lam)))
        cmd = [granulo, "fit", prm, "--set", "Fit/Data file=" + data,
               "--set", "Fit/Profile=" + args.line,
               "--set", "Material/Grain diameter=%r" % d,
               "--set", "Material/Grain density=2500",
               "--set", "Loading/Confining pressure=%r" % (P * 1e3),
               "--set", "Rheology/Nonlocal amplitude=%r" % start,
               "--set", "Output/Directory=" + out]
        for extra in args.set:
            cmd += ["--set", extra]
        if args.drive == "with-bottom":
            cmd += ["--set", "Boundary conditions/Inner wall angular velocity=%r" % Omega]
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0, load0 = time.time(), os.getloadavg()[0]
        # the fit's progress log (stderr: one line per forward solve) goes to
        # fit.log as it runs (tail -f it)
        log = os.path.join(folder, "fit.log")
        with open(log, "w") as err:
            p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=err, text=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        with open(log) as err:
            lines = err.read().strip().splitlines()
        run = {"cpu_s": after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime,
               "wall_s": time.time() - t0, "load_start": load0,
               "load_end": os.getloadavg()[0], "exit_code": p.returncode,
               "message": lines[-1] if lines and p.returncode != 0 else "",
               "forward_solves": sum(1 for q in lines if q.startswith("granulo fit: evaluation")),
               "newton_iterations": sum(int(q.split(" Newton iterations")[0].rsplit(" ", 1)[1])
                                        for q in lines if q.startswith("granulo fit: evaluation")
                                        and " Newton iterations" in q),
               "start_A": start, "command": cmd}
        with open(os.path.join(folder, "run.json"), "w") as f:
            json.dump(run, f, indent=1)
        if p.returncode != 0:
            return None, run, []
    with open(os.path.join(folder, "run.json")) as f:
        run = json.load(f)
    with open(os.path.join(out, "fit.json")) as f:
        j = json.load(f)
    with open(os.path.join(out, "fit.csv")) as f:
        pts = list(csv.DictReader(f))
    return j, run, pts


def mesh(run):
    """The fit's cells (r x z): the file's unless run2d.py's --set changed them."""
    n = {"Number of cells": 30, "Number of cells along z": 20}  # fit-thesis-cell-bottom.prm
    cmd = run.get("command", [])
    if not cmd:  # not run
        return ""
    for a, b in zip(cmd, cmd[1:]):
        if a == "--set" and b.startswith("Discretization/Number of cells"):
            key, value = b.split("/", 1)[1].split("=", 1)
            n[key.strip()] = int(value)
    return "%d x %d" % (n["Number of cells"], n["Number of cells along z"])


def best_in_log(case):
    """The best A of a fit that stopped, from its progress log: (A, misfit) or None."""
    log = os.path.join(args.output, variant, case, "fit.log")
    best = None
    if os.path.exists(log):
        for q in open(log):
            if q.startswith("granulo fit: evaluation") and "(best so far)" in q:
                best = (float(q.split("Nonlocal amplitude = ")[1].split(";")[0]),
                        float(q.split("misfit ")[1].split(" ")[0]))
    return best


rows = []
start = 0.48 if args.start is None else args.start
chosen = [tuple(float(v) for v in c.split(":")) for c in args.cases.split(",") if c]
fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharey=True)
for k, P in enumerate(sorted(table)):
    for ratio in (1.5, 1.25, 2.0):  # the middle column first: its A starts the others
        lam, err = table[P][ratio]
        if chosen and (P, ratio) not in chosen and not os.path.exists(
                os.path.join(args.output, variant, "P%d-ratio%g-mid" % (P, ratio), "run.json")):
            continue
        d = 0.5 * d_S * (1 + ratio)
        res = {}
        tags = (("mid", lam),) if args.only_central else (("mid", lam), ("lo", lam - err),
                                                            ("hi", lam + err))
        for tag, l in tags:
            case = "P%d-ratio%g-%s" % (P, ratio, tag)
            j, run, pts = fit(case, P, d, l * 1e-3, start,
                              run_allowed=not chosen or (P, ratio) in chosen)
            if j is None:
                msg = run["message"]
                if run.get("exit_code", 0) < 0 or not msg:
                    msg = "stopped by hand after %.0f s of CPU, unfinished" % run["cpu_s"]
                    best = best_in_log(case)
                    if best:
                        msg += " (%d forward solves, best A %.4f, misfit %.6g)" % (
                            run.get("forward_solves", 0), best[0], best[1])
                elif "Fit: " in msg:
                    msg = msg.split("Fit: ", 1)[1]
                    best = best_in_log(case)
                    if best:
                        msg += " (best A %.4f, misfit %.6g)" % best
                res[tag] = dict(failed=msg, run=run, solves=run.get("forward_solves", ""),
                                newton=run.get("newton_iterations", ""))
                continue
            resid = [float(q["residual"]) for q in pts if int(q["used"])]
            res[tag] = dict(A=j["parameters"]["Nonlocal amplitude"]["value"],
                            ci=j["parameters"]["Nonlocal amplitude"]["ci95"],
                            xi=j["xi_over_d_at_1.1_mu_s"]["value"],
                            xi_ci=j["xi_over_d_at_1.1_mu_s"]["ci95"],
                            rms=float(np.sqrt(np.mean(np.square(resid)))),
                            solves=j["forward_solves"],
                            newton=j["forward_solve_statistics"]["newton_iterations"], run=run)
            if tag == "mid":
                if args.start is None:
                    start = res[tag]["A"]
                x = [float(q["x"]) for q in pts]
                line, = axes[k].semilogy(x, [float(q["data"]) for q in pts], "--", lw=1)
                axes[k].semilogy(x, [abs(float(q["model"])) for q in pts], "-",
                                 color=line.get_color(), lw=1.3,
                                 label="d_L/d_S = %g: lambda = %g mm, A = %.3f" %
                                 (ratio, lam, res["mid"]["A"]))
        ok = [res[t] for t in res if "A" in res[t]]
        xi = [t["xi"] for t in ok]
        row = dict(P_kPa=P, size_ratio=ratio, d_mm=d * 1e3, lambda_mm=lam, lambda_err_mm=err,
                   cells=mesh(res["mid"]["run"]) if "run" in res.get("mid", {}) else "")
        for tag in ("mid", "lo", "hi"):
            t = res.get(tag, {})
            pre = "" if tag == "mid" else tag + "_"
            row[pre + "A"] = t.get("A", float("nan"))
            row[pre + "xi_over_d"] = t.get("xi", float("nan"))
            row[pre + "rms_ln_misfit"] = t.get("rms", float("nan"))
            row[pre + "forward_solves"] = t.get("solves", "")
            row[pre + "newton_iterations"] = t.get("newton", "")
            row[pre + "cpu_s"] = round(t["run"]["cpu_s"], 1) if "run" in t else ""
            row[pre + "wall_s"] = round(t["run"]["wall_s"], 1) if "run" in t else ""
            row[pre + "load"] = round(t["run"]["load_start"], 1) if "run" in t else ""
            row[pre + "failed"] = t.get("failed", "")
        row["A_ci95_low"], row["A_ci95_high"] = res.get("mid", {}).get("ci", (float("nan"),) * 2)
        row["xi_over_d_ci95_low"], row["xi_over_d_ci95_high"] = res.get("mid", {}).get(
            "xi_ci", (float("nan"),) * 2)
        row["xi_over_d_low"] = min(xi) if xi else float("nan")
        row["xi_over_d_high"] = max(xi) if xi else float("nan")
        # consistent: the fits' xi/d (lambda -+ err where run) or the central
        # fit's 95 % interval reach into 3.2 +- 0.4
        lo = min(xi + [t["xi_ci"][0] for t in ok]) if xi else float("nan")
        hi = max(xi + [t["xi_ci"][1] for t in ok]) if xi else float("nan")
        row["consistent_with_3p2"] = bool(xi) and lo <= 3.6 and hi >= 2.8
        rows.append(row)
    axes[k].set_title("P = %d kPa (dashed: Eq. 4.1, solid: 2D NGF fit, %s line)" %
                      (P, args.line), fontsize=8)
    axes[k].set_xlabel("r [m]")
    axes[k].legend(fontsize=7)
    axes[k].grid(alpha=0.3, which="both")
axes[0].set_ylabel("v_theta [m/s]")
fig.tight_layout()
fig.savefig(os.path.join(here, "profiles-2d%s.png" % suffix), dpi=120)

rows.sort(key=lambda r: (r["P_kPa"], r["size_ratio"]))
with open(os.path.join(here, "results-2d%s.csv" % suffix), "w") as f:
    w = csv.DictWriter(f, list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)


def g(v, fmt):
    return "-" if v != v else fmt % v


with open(os.path.join(here, "results-2d%s.md" % suffix), "w") as f:
    f.write("| P [kPa] | d_L/d_S | d [mm] | lambda [mm] | A (95 % of the fit) | A at lambda -+ err "
            "| xi/d at 1.1 mu_s (95 % of the fit) [range of lambda -+ err] | rms ln misfit | cells (r x z) | forward solves, Newton its, CPU [s] (wall [s], load) "
            "| xi/d = 3.2 +- 0.4 overlaps |\n|---|---|---|---|---|---|---|---|---|---|---|\n")
    for r in rows:
        fails = "; ".join(("%s not run" if r[("" if t == "mid" else t + "_") + "failed"] == "not run"
                           else "%s failed: %s") % ((t,) if r[("" if t == "mid" else t + "_") +
                                                           "failed"] == "not run" else
                                                    (t, r[("" if t == "mid" else t + "_") + "failed"]))
                          for t in ("mid", "lo", "hi")
                          if r[("" if t == "mid" else t + "_") + "failed"])
        f.write("| %d | %g | %.2f | %.1f +- %.1f | %s (%s .. %s) | %s, %s | %s (%s .. %s) [%s .. %s] | %s | %s | "
                "%s, %s, %s (%s, %s) | %s |\n" % (
                    r["P_kPa"], r["size_ratio"], r["d_mm"], r["lambda_mm"], r["lambda_err_mm"],
                    g(r["A"], "%.3f"), g(r.get("A_ci95_low", float("nan")), "%.3f"),
                    g(r.get("A_ci95_high", float("nan")), "%.3f"),
                    g(r["lo_A"], "%.3f"), g(r["hi_A"], "%.3f"),
                    g(r["xi_over_d"], "%.2f"), g(r["xi_over_d_ci95_low"], "%.2f"),
                    g(r["xi_over_d_ci95_high"], "%.2f"),
                    g(r["xi_over_d_low"] if r["lo_A"] == r["lo_A"] or r["hi_A"] == r["hi_A"]
                      else float("nan"), "%.2f"),
                    g(r["xi_over_d_high"] if r["lo_A"] == r["lo_A"] or r["hi_A"] == r["hi_A"]
                      else float("nan"), "%.2f"), g(r["rms_ln_misfit"], "%.2f"), r["cells"] or "-",
                    r["forward_solves"], r["newton_iterations"], r["cpu_s"], r["wall_s"], r["load"],
                    ("yes" if r["consistent_with_3p2"] else "no" if r["A"] == r["A"] else "-") +
                    ("; " + fails if fails else "")))
print(open(os.path.join(here, "results-2d%s.md" % suffix)).read())


# the 1D table (run.py's results.csv) and the 2D ones side by side
def read(name):
    path = os.path.join(here, name)
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {(int(r["P_kPa"]), float(r["size_ratio"])): r for r in csv.DictReader(f)}


one_d, two_d, two_d_wb = (read("results.csv"), read("results-2d.csv"),
                          read("results-2d-with-bottom-mid-height.csv"))


def cell(r, lo="A_low", hi="A_high"):
    if not r or r["A"] in ("", "nan"):
        if not r or r.get("failed", "") == "not run":
            return "not run"
        return "failed: " + r.get("failed", "") + (" (%s cells)" % r["cells"]
                                                   if r.get("cells") else "")
    a = "%.3f" % float(r["A"])
    if r.get(lo, "") not in ("", "nan") and r.get(hi, "") not in ("", "nan"):
        a += " (%.3f .. %.3f)" % (float(r[lo]), float(r[hi]))
    elif r.get("A_ci95_low", "") not in ("", "nan"):
        a += " (95 %%: %.3f .. %.3f)" % (float(r["A_ci95_low"]), float(r["A_ci95_high"]))
    a += ", xi/d %.2f" % float(r["xi_over_d"])
    if "rms_ln_misfit" in r:
        a += ", rms %.2f" % float(r["rms_ln_misfit"])
    if r.get("cells"):
        a += ", %s cells" % r["cells"]
    return a


with open(os.path.join(here, "results-side-by-side.md"), "w") as f:
    f.write("| P [kPa] | d_L/d_S | lambda [mm] | 1D Couette cell, inner wall at Omega: A (lambda -+ err), "
            "xi/d, rms ln misfit | 2D thesis cell, bottom drive, bottom line: A (lambda -+ err) | "
            "2D thesis cell, inner cylinder with the bottom, mid-height: A (lambda -+ err) |\n"
            "|---|---|---|---|---|---|\n")
    for P in sorted(table):
        for ratio in sorted(table[P]):
            k = (P, ratio)
            f.write("| %d | %g | %.1f +- %.1f | %s | %s | %s |\n" % (
                P, ratio, table[P][ratio][0], table[P][ratio][1], cell(one_d.get(k)),
                cell(two_d.get(k), "lo_A", "hi_A"), cell(two_d_wb.get(k), "lo_A", "hi_A")))
