#!/usr/bin/python3
"""Residual history of Newton and Picard (bench/couette-1d/run.sh).

    python3 plot_convergence.py OUT.png CASE_DIR...

Each CASE_DIR is a granulo output directory whose name ends in
CASE-METHOD-START (e.g. creep-newton-shooting); its summary.json gives the
scaled residual of every iteration. One panel per case, residual against
the number of linear solves (the cost measure: Picard sweeps take two, the
shooting start counts its own solves before the first Newton iteration).
"""

import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    png, dirs = sys.argv[1], sys.argv[2:]
    runs = {}
    for d in dirs:
        case, method, start = os.path.basename(os.path.normpath(d)).rsplit("-", 2)
        with open(os.path.join(d, "summary.json")) as f:
            runs.setdefault(case, []).append((method, start, json.load(f)))
    fig, axes = plt.subplots(1, len(runs), figsize=(5.5 * len(runs), 4.2),
                             squeeze=False)
    style = {"newton": "-o", "picard": "-"}
    for ax, (case, entries) in zip(axes[0], sorted(runs.items())):
        for method, start, s in sorted(entries, key=lambda e: (e[0], e[1])):
            history = s["residual_history"]
            n = len(history)
            # linear solves spent before the first residual (the shooting),
            # then the same number per iteration
            per_iteration = 2 if method == "picard" else 1
            first = s["linear_solves"] - per_iteration * (n - 1)
            if method == "newton" and start == "plain":
                first = 0  # continuation stages: plot against iterations
                per_iteration = 1
            x = [max(first, 0) + per_iteration * k for k in range(n)]
            note = ", x = iterations" if method == "newton" and start == "plain" else ""
            ax.semilogy(x, history, style[method], markersize=3,
                        label=f"{method}, {start} start ({s['linear_solves']} solves{note})")
        ax.axhline(1e-10, color="grey", lw=0.8, ls=":")
        ax.set_title(case)
        ax.set_xlabel("linear solves")
        ax.set_ylabel("scaled residual")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print("wrote", png)


if __name__ == "__main__":
    main()
