#!/usr/bin/python3
"""mu(I) and phi(I) of the thesis material from Lees-Edwards simple shear.

Runs prm/dem-simple-shear.prm (2,000 bidisperse spheres, d_S = 2 mm,
d_L = 3 mm, mu_p = 0.5, e = 0.7, k_n = 1e5 N/m, mean pressure
P = -tr(sigma)/3 = 10 kPa held by the box servo) at several
inertial numbers, each prepared over 2 strain units and run for 8 more
(the window chosen by the steadiness test), and
writes mu_of_I.csv (I, mu = tau/P, phi, P, mu_normal = tau/sigma_yy with
block errors, N_1/P, N_2/P, whether the window was steady).

usage: validation/dem-mu-of-I/run.py [--build build] [--strain 8] [--work DIR]
"""
import argparse, json, math, os, subprocess, tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--strain", type=float, default=8.0)
ap.add_argument("--I", default="0.01,0.03,0.1,0.3")
ap.add_argument("--work", help="folder of the runs (default: a new temporary one); "
                "a point whose folder already has a summary.json is not run again")
args = ap.parse_args()

prm = os.path.join(root, "prm", "dem-simple-shear.prm")
work = args.work or tempfile.mkdtemp(prefix="granulo-muI-")
print("runs in", work, flush=True)
rows = []
for I in [float(x) for x in args.I.split(",")]:
    # gamma_dot = I sqrt(P/rho)/d_mean; d_mean of the mixture ~ 2.23 mm.
    rate = I * math.sqrt(1e4 / 2500) / 2.23e-3
    steps = int(args.strain / rate / 1e-6)
    out = os.path.join(work, "I%g" % I)
    if not os.path.exists(os.path.join(out, "summary.json")):
        subprocess.run([os.path.join(args.build, "bin", "granulo"), "dem", prm,
                        "--set", "Simple shear/Inertial number=%g" % I,
                        "--set", "Integration/Number of steps=%d" % steps,
                        "--set", "Output/Directory=" + out,
                        "--set", "Output/Sample interval=%d" % max(100, steps // 1000),
                        "--set", "Output/Time series interval=%d" % max(100, steps // 1000),
                        "--set", "Output/Snapshot interval=0", "--set", "Checkpoint/Interval=0",
                        "--set", "Output/Progress interval=0"], check=True, stdout=subprocess.DEVNULL)
    summary = json.load(open(os.path.join(out, "summary.json")))
    s = summary["steady"]
    rows.append((s["I"]["mean"], s["I"]["error"], s["mu"]["mean"], s["mu"]["error"],
                 s["phi"]["mean"], s["phi"]["error"], s["P"]["mean"], s["P"]["error"],
                 s["mu_normal"]["mean"], s["mu_normal"]["error"],
                 s["N_1"]["mean"] / s["P"]["mean"], s["N_2"]["mean"] / s["P"]["mean"],
                 int(bool(summary["window"]["steady"])), steps))
    print("I = %.4f +- %.4f  mu = %.4f +- %.4f  phi = %.4f +- %.4f  P = %.0f +- %.0f Pa  "
          "mu_normal = %.4f +- %.4f  N_1/P = %.3f  N_2/P = %.3f  steady %d  (%d steps)" % rows[-1],
          flush=True)
with open(os.path.join(here, "mu_of_I.csv"), "w") as f:
    f.write("I,I_err,mu,mu_err,phi,phi_err,P,P_err,mu_normal,mu_normal_err,N_1_over_P,N_2_over_P,"
            "steady,steps\n")
    for r in rows:
        f.write("%.6g,%.3g,%.6g,%.3g,%.6g,%.3g,%.6g,%.3g,%.6g,%.3g,%.4g,%.4g,%d,%d\n" % r)
