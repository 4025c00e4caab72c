#!/usr/bin/python3
"""Split-bottom benchmark (issue 8): time and Newton iterations to a
mesh-converged surface profile at H = 30 mm.

Every case is `granulo solve prm/split-bottom.prm` with the --set of its
row in CASES (run under `nice -n 10`, one at a time, optionally under
`mpirun --allow-run-as-root -np 2`). For each run: unknowns, Newton
iterations (all meshes), solve time (summary.json wall_time_s) and process
wall time, and the error of the surface profile, max |omega - omega_ref| /
Omega at the run's own profile radii, against the reference run REFERENCE
(the finest mesh; linear interpolation between its radii, which hold every
radius of the coarser nested meshes). The change under one more refinement
is the error difference between neighbours of a sequence (README).

    bench/split-bottom/run.py build/bin/granulo [CASE ...]   # run (all or the named cases), then table
    bench/split-bottom/run.py --table                        # table from data/ only

Writes data/CASE.csv (surface profile), data/runs.csv (one row per case) and
prints the Markdown table of the README.
"""
import csv
import json
import os
import re
import shutil
import subprocess
import sys
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))
prm = os.path.join(repo, "prm", "split-bottom.prm")
Omega = 0.16


def mesh(n_r, n_z):
    return ["--set", "Discretization/Number of cells=%d" % n_r,
            "--set", "Discretization/Number of cells along z=%d" % n_z]


def fixed(n_r, n_z):
    return mesh(n_r, n_z) + ["--set", "Mesh refinement/Type=fixed"]


def adaptive(n_r, n_z, cycles, fraction=0.3, weight=1.0, coarsening=0.02, budget=20000, degree=None,
             height=None):
    deg = [] if degree is None else ["--set", "Discretization/Degree=%d" % degree]
    if height is not None:
        deg += ["--set", "Geometry/Height=%g" % height]
    return mesh(n_r, n_z) + deg + [
        "--set", "Mesh refinement/Type=adaptive",
        "--set", "Mesh refinement/Refinement cycles=%d" % cycles,
        "--set", "Mesh refinement/Refinement fraction=%g" % fraction,
        "--set", "Mesh refinement/Coarsening fraction=%g" % coarsening,
        "--set", "Mesh refinement/Fluidity weight=%g" % weight,
        "--set", "Mesh refinement/Maximum number of cells=%d" % budget]


def uniform_cycles(n_r, n_z, cycles, budget=80000):
    """uniform refinement by adaptive cycles that refine every cell (the
    solution carried over from mesh to mesh)"""
    return adaptive(n_r, n_z, cycles, fraction=1.0, coarsening=0.0, budget=budget)


GRADED = ["--set", "Discretization/Mesh grading=5", "--set", "Discretization/Mesh grading along z=3"]
DISTRIBUTED = ["--set", "Parallel/Distributed mesh=always"]
GMRES_ILU = DISTRIBUTED + ["--set", "Parallel/Linear solver=gmres",
                           "--set", "Parallel/Preconditioner=ilu"]
GMRES_AMG = DISTRIBUTED + ["--set", "Parallel/Linear solver=gmres",
                           "--set", "Parallel/Preconditioner=amg"]

# name: (--set list, MPI ranks or 0 for a plain serial run)
# The reference is the bundled 40 x 30 mesh refined uniformly three times
# (320 x 240 cells), each mesh started from the one before. Since the cell
# stress ratio (2026-12-25) 20 x 15 and 10 x 8 converge too; adaptive runs
# from any start are the names that case() spells.
CASES = {}
for n_r, n_z in ((20, 15), (40, 30), (80, 60), (40, 60), (80, 30), (56, 42), (64, 48), (96, 72)):
    CASES["fixed-%dx%d" % (n_r, n_z)] = (fixed(n_r, n_z), 0)
# uniform meshes between those of the 20 x 15 family (the uniform error curve)
for n_r, n_z in ((56, 42), (64, 48), (96, 72)):
    CASES["uniform-%dx%d-c1" % (n_r, n_z)] = (uniform_cycles(n_r, n_z, 1), 0)
CASES["graded-60x30"] = (fixed(60, 30) + GRADED, 0)
for c in range(1, 3):
    CASES["uniform-40x30-c%d" % c] = (uniform_cycles(40, 30, c), 0)
for c in range(1, 7):
    CASES["adaptive-40x30-c%d" % c] = (adaptive(40, 30, c), 0)
for w in (0.0, 0.1):
    for c in range(2, 6):
        CASES["adaptive-w%g-40x30-c%d" % (w, c)] = (adaptive(40, 30, c, weight=w), 0)
for f in (0.15, 0.5):
    for c in range(2, 6):
        CASES["adaptive-w0-f%g-40x30-c%d" % (f, c)] = (adaptive(40, 30, c, fraction=f, weight=0.0), 0)
# degree 3: the uniform sequence from 20 x 15 (20 x 15, 40 x 30, 80 x 60, 160 x 120)
P3 = ["--set", "Discretization/Degree=3"]
CASES["fixed-p3-20x15"] = (fixed(20, 15) + P3, 0)
for c in range(1, 4):
    CASES["uniform-p3-20x15-c%d" % c] = (uniform_cycles(20, 15, c, budget=200000) + P3, 0)
CASES["graded-60x30-c1"] = (uniform_cycles(60, 30, 1) + GRADED, 0)
# the bundled set-up (two adaptive cycles from 40 x 30, omega indicator)
CASES["bundled"] = ([], 0)
CASES["bundled-np2-mumps"] = ([], 2)
CASES["bundled-np2-gmres-amg"] = (GMRES_AMG, 2)
REFERENCE = "uniform-40x30-c3"
CASES[REFERENCE] = (uniform_cycles(40, 30, 3, budget=200000), 0)
# the bundled set-up on 2 ranks, direct (MUMPS) and iterative
CASES["fixed-40x30-np2-mumps"] = (fixed(40, 30), 2)
CASES["fixed-40x30-np2-gmres-amg"] = (fixed(40, 30) + GMRES_AMG, 2)
CASES["fixed-40x30-np1-gmres-amg"] = (fixed(40, 30) + GMRES_AMG, 1)


PATTERN = re.compile(r"adaptive-w(?P<w>[0-9.]+)(-f(?P<f>[0-9.]+))?(-k(?P<k>[0-9.]+))?"
                     r"(-b(?P<b>[0-9]+))?(-p(?P<p>[0-9]))?(-H(?P<H>[0-9]+))?-(?P<nr>[0-9]+)x(?P<nz>[0-9]+)-c(?P<c>[0-9]+)$")


def case(name):
    """the entry of CASES, or, for a name adaptive-wW[-fF][-kK][-bB][-pP][-HMM]-NRxNZ-cC
    not in CASES, the adaptive run it spells: Fluidity weight W, Refinement
    fraction F (0.3), Coarsening fraction K (0.02), cell budget B (20000),
    degree P (the file's), fill height MM in mm (the file's 30), starting
    mesh NR x NZ, C cycles (errors against the H = 30 mm reference mean
    something only at H = 30 mm)"""
    if name in CASES:
        return CASES[name]
    m = PATTERN.match(name)
    if not m:
        sys.exit("unknown case " + name)
    g = m.groupdict()
    return (adaptive(int(g["nr"]), int(g["nz"]), int(g["c"]),
                     fraction=float(g["f"] or 0.3), weight=float(g["w"]),
                     coarsening=float(g["k"] or 0.02), budget=int(g["b"] or 20000),
                     degree=int(g["p"]) if g["p"] else None,
                     height=int(g["H"]) * 1e-3 if g["H"] else None), 0)


def read_profile(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return (np.array([float(x["r"]) for x in rows]),
            np.array([float(x["omega"]) for x in rows]))


def run(granulo, name, sets, ranks, extra):
    out = os.path.join(here, "output", name)
    cmd = ["nice", "-n", "10", granulo, "solve", prm, "--set", "Output/Directory=" + out]
    cmd += sets + extra
    if ranks:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    print(" ".join(cmd), flush=True)
    load = open("/proc/loadavg").read().split()[:3]
    t0 = time.time()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.time() - t0
    if done.returncode != 0:
        # a failed run is a row of the table too
        message = [l for l in done.stderr.splitlines() if l.startswith("granulo")]
        print(message[0] if message else done.stderr[-500:], flush=True)
        return {"case": name, "ranks": ranks or 1, "n_dofs": "", "n_cells": "",
                "newton_iterations": "failed (exit %d)" % done.returncode,
                "iterations_per_mesh": "", "solve_s": "", "process_s": round(wall, 2),
                "load_average": " ".join(load), "sets": " ".join(sets + extra)}
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    os.makedirs(os.path.join(here, "data"), exist_ok=True)
    shutil.copy(os.path.join(out, "profile.csv"), os.path.join(here, "data", name + ".csv"))
    cycles = s.get("mesh", {}).get("cycles", [])
    return {"case": name, "ranks": ranks or 1, "n_dofs": s["n_dofs"],
            "n_cells": cycles[-1]["n_cells"] if cycles else "",
            "newton_iterations": s["newton_iterations"],
            "iterations_per_mesh": "+".join(str(c["newton_iterations"]) for c in cycles),
            "solve_s": round(s["wall_time_s"], 2), "process_s": round(wall, 2),
            "load_average": " ".join(load), "sets": " ".join(sets + extra)}


def table():
    with open(os.path.join(here, "data", "runs.csv")) as f:
        runs = list(csv.DictReader(f))
    ref = read_profile(os.path.join(here, "data", REFERENCE + ".csv"))
    print("| case | ranks | unknowns | Newton its (per mesh) | solve [s] | process [s] | load | max error / Omega |")
    print("|---|---|---|---|---|---|---|---|")
    for row in runs:
        if row["newton_iterations"].startswith("failed"):
            print("| %s | %s | | %s | | %s | %s | |" % (row["case"], row["ranks"], row["newton_iterations"],
                                                     row["process_s"], row["load_average"]))
            continue
        r, w = read_profile(os.path.join(here, "data", row["case"] + ".csv"))
        err = np.max(np.abs(w - np.interp(r, *ref))) / Omega
        row["max_error_over_Omega"] = "%.2g" % err
        print("| %s | %s | %s | %s (%s) | %s | %s | %s | %s |" % (
            row["case"], row["ranks"], row["n_dofs"], row["newton_iterations"],
            row["iterations_per_mesh"], row["solve_s"], row["process_s"],
            row["load_average"], "reference" if row["case"] == REFERENCE else row["max_error_over_Omega"]))
    with open(os.path.join(here, "data", "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(runs[0].keys()))
        w.writeheader()
        w.writerows(runs)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    if sys.argv[1] != "--table":
        granulo = os.path.abspath(sys.argv[1])
        names = sys.argv[2:] or list(CASES)
        path = os.path.join(here, "data", "runs.csv")
        old = []
        if os.path.exists(path):
            with open(path) as f:
                old = [r for r in csv.DictReader(f) if r["case"] not in names]
        rows = old
        for n in names:
            sets, ranks = case(n)
            rows.append(run(granulo, n, sets, ranks, []))
            with open(path, "w", newline="") as f:
                keys = []
                for r in rows:
                    keys += [k for k in r if k not in keys]
                w = csv.DictWriter(f, fieldnames=keys)
                w.writeheader()
                w.writerows(rows)
    table()
