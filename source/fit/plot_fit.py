# Plots of `granulo fit` and `granulo compare`. granulo runs this script
# with /usr/bin/python3 (numpy + matplotlib) as `python3 - FOLDER`; FOLDER
# holds .plot.json (what to draw) and the CSV files it names.
import csv
import json
import math
import os
import textwrap
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def col(rows, name, cast=float):
    return [cast(r[name]) for r in rows]


def fit_plot(folder, spec):
    rows = read_csv(os.path.join(folder, "fit.csv"))
    curve = read_csv(os.path.join(folder, "fit_curve.csv"))
    panels = spec["panels"]
    fig, axes = plt.subplots(2, len(panels), figsize=(5.5 * len(panels), 6.5),
                             sharex="col", squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.3]})
    for k, p in enumerate(panels):
        q = p["quantity"]
        pts = [r for r in rows if r["quantity"] == q]
        cur = [r for r in curve if r["quantity"] == q]
        ax, rax = axes[0][k], axes[1][k]
        for used, style in ((1, dict(fmt="o", color="C0", ms=3.5, label="data")),
                            (0, dict(fmt="o", color="0.6", mfc="none", ms=3.5,
                                     label="data, not fitted"))):
            sel = [r for r in pts if int(r["used"]) == used]
            if not sel:
                continue
            x = col(sel, "x")
            y = col(sel, "data")
            e = col(sel, "error")
            if p.get("logy"):
                # error bars of positive data only, clipped at the axis
                y = [abs(v) for v in y]
                e = [min(ei, 0.999 * yi) for ei, yi in zip(e, y)]
            ax.errorbar(x, y, yerr=e if any(v > 0 for v in e) else None, lw=0.8,
                        capsize=1.5, **style)
            if used:
                rax.plot(x, col(sel, "residual"), "o", color="C0", ms=3)
        if cur:
            xc = col(cur, "x")
            yc = col(cur, "model")
            if p.get("logy"):
                yc = [abs(v) if v != 0 else float("nan") for v in yc]
            ax.plot(xc, yc, "-", color="C3", lw=1.3, zorder=5,
                    label=p.get("model_label", "fit"))
        if p.get("logy"):
            ax.set_yscale("log")
        if p.get("logx"):
            ax.set_xscale("log")
            rax.set_xscale("log")
        ax.set_ylabel(p.get("ylabel", q))
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, which="both")
        rax.axhline(0, color="k", lw=0.7)
        rax.set_xlabel(p.get("xlabel", "x"))
        rax.set_ylabel(p.get("residual_label", "residual"))
        rax.grid(alpha=0.3)
    fig.suptitle(textwrap.fill(spec.get("title", ""), 60 * len(panels)), fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, spec.get("output", "fit.png")), dpi=130)


def compare_panel(ax, rows, spec, data):
    x = col(rows, spec["x"])
    if data:
        e = data.get("error") or None
        ax.errorbar(data["x"], [abs(t) for t in data["v"]], yerr=e, fmt="o",
                    color="0.45", ms=2.5, lw=0.6, capsize=1, label="data", zorder=1)
    rigid = col(rows, "local_rigid", int)
    vn = [abs(t) if abs(t) > 0 else float("nan") for t in col(rows, "v_nonlocal")]
    vl = [abs(t) if abs(t) > 0 else float("nan") for t in col(rows, "v_local")]
    ax.plot(x, vn, "-", color="C3", lw=1.5, label="non-local", zorder=3)
    flowing = [v if not r else float("nan") for v, r in zip(vl, rigid)]
    creep = [v if r else float("nan") for v, r in zip(vl, rigid)]
    ax.plot(x, flowing, "-", color="C0", lw=1.5, label="local", zorder=3)
    if any(rigid):
        ax.plot(x, creep, ":", color="C0", lw=1.2, zorder=3,
                label="local, rigid (regularisation creep)")
    floor = spec.get("floor")
    if floor:
        ax.set_ylim(bottom=floor)
    ax.set_yscale("log")
    ax.set_xlabel(spec.get("xlabel", "x"))
    ax.set_ylabel(spec.get("ylabel", "v"))
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)


def compare_plot(folder, spec):
    rows = read_csv(os.path.join(folder, "compare.csv"))
    lines = spec.get("lines")
    if lines is None:  # 1D: one profile
        fig, ax = plt.subplots(figsize=(6.5, 4.6))
        compare_panel(ax, rows, spec, spec.get("data"))
        ax.set_title(textwrap.fill(spec.get("title", ""), 70), fontsize=8)
    else:  # 2D: one panel per radial line that is not at rest
        fig, axes = plt.subplots(1, max(len(lines), 1), figsize=(5.2 * max(len(lines), 1), 4.6),
                                 squeeze=False)
        for ax, line in zip(axes[0], lines):
            compare_panel(ax, [r for r in rows if r["line"] == line["line"]], spec,
                          line.get("data"))
            ax.set_title("%s line, z = %.4g m" % (line["line"], line["z"]), fontsize=9)
        fig.suptitle(textwrap.fill(spec.get("title", ""), 70 * max(len(lines), 1)), fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, spec.get("output", "compare.png")), dpi=130)


def main():
    folder = sys.argv[1]
    with open(os.path.join(folder, ".plot.json")) as f:
        spec = json.load(f)
    if spec["mode"] == "fit":
        fit_plot(folder, spec)
    else:
        compare_plot(folder, spec)


main()
