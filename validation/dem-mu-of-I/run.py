#!/usr/bin/python3
"""mu(I) and phi(I) of the thesis material from Lees-Edwards simple shear.

Runs prm/dem-simple-shear.prm (2,000 bidisperse spheres, d_S = 2 mm,
d_L = 3 mm, mu_p = 0.5, e = 0.7, k_n = 1e5 N/m, P = 10 kPa) at several
inertial numbers, each prepared over 2 strain units and run for 8 more
(the window chosen by the steadiness test), and
writes mu_of_I.csv (I, mu, phi with block errors).

usage: validation/dem-mu-of-I/run.py [--build build-dem] [--strain 8]
"""
import argparse, json, math, os, subprocess, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build-dem"))
ap.add_argument("--strain", type=float, default=8.0)
ap.add_argument("--I", default="0.01,0.03,0.1,0.3")
args = ap.parse_args()

prm = os.path.join(root, "prm", "dem-simple-shear.prm")
work = tempfile.mkdtemp(prefix="granulo-muI-")
rows = []
for I in [float(x) for x in args.I.split(",")]:
    # gamma_dot = I sqrt(P/rho)/d_mean; d_mean of the mixture ~ 2.23 mm.
    rate = I * math.sqrt(1e4 / 2500) / 2.23e-3
    steps = int(args.strain / rate / 1e-6)
    out = os.path.join(work, "I%g" % I)
    subprocess.run([os.path.join(args.build, "bin", "granulo"), "dem", prm,
                    "--set", "Simple shear/Inertial number=%g" % I,
                    "--set", "Integration/Number of steps=%d" % steps,
                    "--set", "Output/Directory=" + out,
                    "--set", "Output/Sample interval=%d" % max(100, steps // 1000),
                    "--set", "Output/Time series interval=%d" % max(100, steps // 1000),
                    "--set", "Output/Snapshot interval=0", "--set", "Checkpoint/Interval=0",
                    "--set", "Output/Progress interval=0"], check=True, stdout=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, "summary.json")))["steady"]
    rows.append((s["I"]["mean"], s["I"]["error"], s["mu"]["mean"], s["mu"]["error"],
                 s["phi"]["mean"], s["phi"]["error"], s["P"]["mean"], steps))
    print("I = %.4f +- %.4f  mu = %.4f +- %.4f  phi = %.4f +- %.4f  P = %.0f Pa  (%d steps)" % rows[-1], flush=True)
with open(os.path.join(here, "mu_of_I.csv"), "w") as f:
    f.write("I,I_err,mu,mu_err,phi,phi_err,P,steps\n")
    for r in rows:
        f.write("%.6g,%.3g,%.6g,%.3g,%.6g,%.3g,%.6g,%d\n" % r)
