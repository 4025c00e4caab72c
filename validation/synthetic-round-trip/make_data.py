#!/usr/bin/python3
"""Synthetic Couette profiles: `granulo solve` at a known A, 200 points
uniform in r (interpolated in ln v from the solver's profile.csv), speeds
multiplied by exp(N(0, noise)) with a fixed seed, err = noise |v|; points
below 1e-8 of the wall speed are not written.

    make_data.py GRANULO A NOISE SEED OUT.csv [N_POINTS]
"""
import csv
import os
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))


def solver_profile(granulo, A):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "solve")
        subprocess.run([granulo, "solve", os.path.join(repo, "prm", "couette-1d-nonlocal.prm"),
                        "--set", "Rheology/Nonlocal amplitude=%r" % A,
                        "--set", "Nonlinear solver/Verbose=false",
                        "--set", "Output/Directory=" + out],
                       check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "profile.csv")) as f:
            rows = list(csv.DictReader(f))
    r = np.array([float(q["r"]) for q in rows])
    v = np.array([float(q["v_theta"]) for q in rows])
    return r, v


def main():
    granulo, A, noise, seed, path = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), \
        int(sys.argv[4]), sys.argv[5]
    n = int(sys.argv[6]) if len(sys.argv) > 6 else 200
    r, v = solver_profile(granulo, A)
    keep = v > 0
    rr = np.linspace(r[0], r[-1], n + 1)[:-1]
    vv = np.exp(np.interp(rr, r[keep], np.log(v[keep]), right=-np.inf))
    rng = np.random.default_rng(seed)
    noisy = vv * np.exp(noise * rng.standard_normal(n))
    with open(path, "w") as f:
        f.write("# granulo solve prm/couette-1d-nonlocal.prm with Nonlocal amplitude = %g,\n" % A)
        f.write("# %d points, multiplicative noise exp(N(0, %g)), seed %d (make_data.py)\n"
                % (n, noise, seed))
        f.write("r,v_theta,v_theta_err\n")
        for x, y, t in zip(rr, noisy, vv):
            if t < 1e-8 * v[0]:
                break
            f.write("%.10g,%.10g,%.6g\n" % (x, y, noise * y))


main()
