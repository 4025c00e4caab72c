#!/usr/bin/python3
"""lambda against P and d_L/d_S over the variants run so far, beside
thesis Table 4.1 (variant.py).

Reads, per variant with a data/VARIANT/summary.json: expfit.csv (the
free-amplitude exponential of every layer), results-VARIANT.csv (Eq. 4.1 on
the bottom and mid-height layers), summary.json (window, steadiness,
mean diameter) and time.txt (CPU, wall). Writes
  runs.csv          one row per run: parameters, window, steadiness, CPU
  trends.csv        one row per run and layer: lambda (free amplitude and,
                    bottom / mid-height, Eq. 4.1) beside the thesis value
  trends-with-bottom.png  free-amplitude lambda of every layer, inner
                    cylinder with the bottom, against P (d_L/d_S = 1.5)
                    and against d_L/d_S (10 kPa), thesis Table 4.1 in black
  trends.png        the same for stationary cylinders (ring play 0.5 d_S;
                    trends-free-rings.png: free rings): Eq. 4.1 lambda of
                    the bottom layer (the only layer where it was fitted
                    to bins that all moved), when such runs exist

usage: trends.py"""
import csv
import glob
import json
import os
import re

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import variant as variants

here = os.path.dirname(os.path.abspath(__file__))


def read_time(path):
    out = {}
    if not os.path.exists(path):
        return out
    for line in open(path):
        k, _, val = line.strip().partition(": ")
        if k == "User time (seconds)":
            out["user"] = float(val)
        elif k == "System time (seconds)":
            out["sys"] = float(val)
        elif k.startswith("Elapsed (wall clock) time"):
            parts = [float(p) for p in val.split(":")]
            wall = 0.0
            for p in parts:
                wall = 60 * wall + p
            out["wall"] = wall
    return out


names = []
for path in sorted(glob.glob(os.path.join(here, "data", "**", "summary.json"), recursive=True)):
    name = os.path.relpath(os.path.dirname(path), os.path.join(here, "data"))
    names.append("" if name == "." else name)

runs, layers = [], []
for name in names:
    # data/free-rings/VARIANT: the runs before Annular/Top ring play (the
    # rings moved freely), kept beside the runs with the play
    free_rings = name.startswith("free-rings/")
    short = name.split("/", 1)[1] if free_rings else name
    v = variants.parse("" if short == "base" else short)
    d = os.path.join(here, "data", name)
    s = json.load(open(os.path.join(d, "summary.json")))
    t = read_time(os.path.join(d, "time.txt"))
    win = s.get("window", {})
    n_total = s["n_steps"]  # preparation included
    free_rings = free_rings or (v["play"] is not None and v["play"] >= 50)
    plate = "one-piece" if v["one_plate"] else ("6 free rings" if free_rings else "6 rings")
    run = dict(variant=name or "(base)", drive="with-bottom" if v["with_bottom"] else "stationary",
               plate=plate, p_kPa=v["p_kpa"],
               ratio=v["ratio"], r_out_mm=1e3 * v["r_out"], seed=v["seed"] or 1,
               n_particles=s["n_particles"], mean_diameter_mm=1e3 * s["mean_diameter"],
               steps_per_contact=round(s["steps_per_contact"], 2),
               window_from_step=s["averaging_from_step"], steps=n_total,
               window_s=(n_total - s["averaging_from_step"]) * s["time_step"],
               steady=win.get("steady"))
    for q in ("phi", "P", "mu"):
        run["%s_drift" % q] = win.get(q, {}).get("drift")
        run["%s_drift_err" % q] = win.get(q, {}).get("error")
        run["%s_mean" % q] = win.get(q, {}).get("mean")
    run["cpu_s"] = round(t["user"] + t["sys"], 1) if "user" in t else None
    run["wall_s"] = t.get("wall")
    runs.append(run)
    eq41 = {}
    res = (os.path.join(d, "results.csv") if name.startswith("free-rings/") else
           os.path.join(here, "results%s.csv" % ("-" + name if name else "")))
    if os.path.exists(res):
        for r in csv.DictReader(open(res)):
            eq41[r["layer"]] = r
    ef = os.path.join(d, "expfit.csv")
    rows = list(csv.DictReader(open(ef))) if os.path.exists(ef) else []
    for k, r in enumerate(rows):
        which = "bottom" if k == 0 else ("mid" if k == len(rows) // 2 else "")
        e = eq41.get(which, {})
        layers.append(dict(variant=run["variant"], drive=run["drive"], plate=run["plate"],
                           p_kPa=v["p_kpa"], ratio=v["ratio"], r_out_mm=run["r_out_mm"],
                           seed=run["seed"], layer=k + 1, z_mm=r["z_mm"],
                           lambda_free_mm=r["lambda_mm"], lambda_free_err_mm=r["lambda_err_mm"],
                           v0=r["v0"], reduced_chi2_free=r["reduced_chi2"],
                           bins=r["bins"], min_displacement=r["min_displacement"],
                           eq41_layer=which, eq41_lambda_mm=e.get("lambda_mm", ""),
                           eq41_ci_low=e.get("ci_low", ""), eq41_ci_high=e.get("ci_high", ""),
                           eq41_points_holding=e.get("points_holding", ""),
                           eq41_reduced_chi2=e.get("reduced_chi2", ""),
                           thesis_lambda_mm=v["thesis"][0] if v["thesis"] else "",
                           thesis_err_mm=v["thesis"][1] if v["thesis"] else ""))

for fname, table in (("runs.csv", runs), ("trends.csv", layers)):
    with open(os.path.join(here, fname), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]), lineterminator="\n")
        w.writeheader()
        for r in table:
            w.writerow({k: ("%.6g" % x if isinstance(x, float) else x) for k, x in r.items()})


def num(x):
    try:
        return float(x)
    except (TypeError, ValueError):
        return float("nan")


def panels(drive, fname, pick, plate="6 rings"):
    """pick(row) -> (value, err_low, err_high) or None; one series per layer."""
    rows = [r for r in layers if r["drive"] == drive and r["plate"] == plate]
    if not rows:
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, (xkey, fixed_key, fixed, xlabel) in zip(
            axes, (("p_kPa", "ratio", 1.5, "confining pressure P [kPa] ($d_L/d_S$ = 1.5)"),
                   ("ratio", "p_kPa", 10.0, "$d_L/d_S$ (P = 10 kPa)"))):
        sel = [r for r in rows if abs(r[fixed_key] - fixed) < 1e-9]
        nl = max([r["layer"] for r in sel] + [0])
        for layer in range(1, nl + 1):
            for wide in (False, True):
                pts = [r for r in sel if r["layer"] == layer and (r["r_out_mm"] > 35.01) == wide]
                got = [(r[xkey], pick(r)) for r in pts]
                got = [(x, p) for x, p in got if p is not None]
                if not got:
                    continue
                xs = [x * (1 + 0.012 * (layer - 2.5)) for x, _ in got]
                ys = [p[0] for _, p in got]
                yerr = [[p[1] for _, p in got], [p[2] for _, p in got]]
                ax.errorbar(xs, ys, yerr=yerr, fmt="o" if not wide else "s", ms=4, capsize=2,
                            color="C%d" % (layer - 1), mfc="none" if wide else None,
                            label=("layer %d (z ~ %s mm)" % (layer, pts[0]["z_mm"]) if not wide
                                   else "layer %d, R_out = %.1f mm" % (layer, pts[0]["r_out_mm"])))
        tx = sorted({k[0] if xkey == "p_kPa" else k[1] for k in variants.THESIS
                     if abs((k[1] if xkey == "p_kPa" else k[0]) - fixed) < 1e-9})
        ty = [variants.THESIS[(x, fixed) if xkey == "p_kPa" else (fixed, x)] for x in tx]
        ax.errorbar(tx, [y[0] for y in ty], yerr=[y[1] for y in ty], fmt="ks-", ms=5, capsize=3,
                    label="thesis Table 4.1")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("$\\lambda$ [mm]")
        ax.set_yscale("log")
        ax.legend(fontsize=6)
    what = ("free-amplitude exponential per layer, inner cylinder with the bottom"
            if drive == "with-bottom" else "Eq. 4.1 on the bottom layer, stationary cylinders")
    what += ", ring play 0.5 $d_S$" if plate == "6 rings" else ", free rings"
    fig.suptitle("reduced bottom-driven cell (R_in = 20 mm, 10 rad/s, 6 rings): %s" % what,
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(here, fname), dpi=120)


def free(r):
    lam, err = num(r["lambda_free_mm"]), num(r["lambda_free_err_mm"])
    return None if lam != lam else (lam, err, err)


def eq41_bottom(r):
    if r["eq41_layer"] != "bottom":
        return None
    lam = num(r["eq41_lambda_mm"])
    return None if lam != lam else (lam, lam - num(r["eq41_ci_low"]), num(r["eq41_ci_high"]) - lam)


panels("with-bottom", "trends-with-bottom.png", free)
panels("stationary", "trends.png", eq41_bottom)
panels("stationary", "trends-free-rings.png", eq41_bottom, plate="6 free rings")
for r in runs:
    print(r["variant"], r["p_kPa"], r["ratio"], r["r_out_mm"], r["window_from_step"],
          r["steady"], r["cpu_s"])
