#!/usr/bin/python3
"""Synthetic profiles: `granulo solve` at a known A, N_POINTS (200) points
uniform in r (interpolated in ln v from the solver's profile file), speeds
multiplied by exp(N(0, noise)) with a fixed seed, err = noise |v|. By
default the 1D Couette cell of prm/couette-1d-nonlocal.prm, whose points
below 1e-8 of the wall speed are not written. --prm takes another scene
(a 2D one: --profile profile.csv (top surface, default), profile_bottom.csv
or profile_mid_height.csv); points where the speed is 0 (a wall at rest)
or below 1e-8 of the largest speed are left out there.

    make_data.py GRANULO A NOISE SEED OUT.csv [N_POINTS] [--prm FILE.prm]
                 [--profile FILE.csv] [--set ENTRY=VALUE ...]
"""
import csv
import os
import subprocess
import sys
import tempfile

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.normpath(os.path.join(here, "..", ".."))


def solver_profile(granulo, A, prm, profile, sets):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "solve")
        extra = []
        for s in sets:
            extra += ["--set", s]
        subprocess.run([granulo, "solve", prm,
                        "--set", "Rheology/Nonlocal amplitude=%r" % A,
                        "--set", "Nonlinear solver/Verbose=false",
                        "--set", "Output/Directory=" + out] + extra,
                       check=True, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, profile)) as f:
            rows = list(csv.DictReader(f))
    r = np.array([float(q["r"]) for q in rows])
    v = np.array([float(q["v_theta"]) for q in rows])
    return r, v


def main():
    args = sys.argv[1:]
    options = {"--prm": [], "--profile": [], "--set": []}
    positional = []
    while args:
        a = args.pop(0)
        if a in options:
            options[a].append(args.pop(0))
        else:
            positional.append(a)
    granulo, A, noise, seed, path = positional[0], float(positional[1]), float(positional[2]), \
        int(positional[3]), positional[4]
    n = int(positional[5]) if len(positional) > 5 else 200
    couette = not options["--prm"]
    prm = os.path.join(repo, "prm", "couette-1d-nonlocal.prm") if couette else options["--prm"][0]
    profile = options["--profile"][0] if options["--profile"] else "profile.csv"
    r, v = solver_profile(granulo, A, prm, profile, options["--set"])
    keep = v > 0
    rr = np.linspace(r[0], r[-1], n + 1)[:-1]
    vv = np.exp(np.interp(rr, r[keep], np.log(v[keep]), left=-np.inf, right=-np.inf))
    rng = np.random.default_rng(seed)
    noisy = vv * np.exp(noise * rng.standard_normal(n))
    with open(path, "w") as f:
        if couette:
            f.write("# granulo solve prm/couette-1d-nonlocal.prm with Nonlocal amplitude = %g,\n" % A)
        else:
            name = os.path.relpath(os.path.abspath(prm), repo)
            f.write("# granulo solve %s with Nonlocal amplitude = %g%s, %s,\n"
                    % (name, A, "".join(", " + s for s in options["--set"]), profile))
        f.write("# %d points, multiplicative noise exp(N(0, %g)), seed %d (make_data.py)\n"
                % (n, noise, seed))
        f.write("r,v_theta,v_theta_err\n")
        for x, y, t in zip(rr, noisy, vv):
            if couette and t < 1e-8 * v[0]:
                break
            if not couette and not t > 1e-8 * v.max():
                continue
            f.write("%.10g,%.10g,%.6g\n" % (x, y, noise * y))


main()
