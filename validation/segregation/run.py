#!/usr/bin/python3
"""Early-time segregation velocity in plane shear with gravity.

Runs prm/dem-plane-shear-gravity.prm (rough fixed bottom, rough top plate
under 2 kPa moving at --plate-velocity, gravity -9.81 m/s^2 along y, 50:50
by volume, small grains d_S = 2 mm) for d_L/d_S = 1.25, 1.5 and 2.0, each
from a mixed packing: --prep-strain nominal strain of preparation, then
--steps steps averaged from the start (the early time: segregation across
the layer takes hundreds of strain units). From profile.csv it takes the
large species' segregation velocity w_L (mean velocity along y relative to
the mixture) and the local shear rate in the interior bins (two bins next
to each wall dropped), and writes results.csv: per size ratio the
means of w_L and of gamma_dot d_S (R - 1) over those bins and their
ratio, and A of the bin-by-bin fit w_L = A gamma_dot d_S (R - 1), with
block errors. The runs go as concurrent one-thread processes.

With --seeds 1,2,3 every size ratio runs once per packing seed
(Particles/Random seed; folders R<ratio>-s<seed>, data/profile_R<ratio>-s<seed>.csv,
seed 1 keeps the old names) and results_seeds.csv has one row per ratio and
seed plus, per ratio, the mean of A and of the ratio over the seeds with
the standard error of that mean (scatter across seeds / sqrt(n)).

usage: validation/segregation/run.py [--build build] [--jobs 3] [--seeds 1]
"""
import argparse, csv, json, math, os, subprocess, tempfile
from concurrent.futures import ThreadPoolExecutor

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--ratios", default="1.25,1.5,2.0")
ap.add_argument("--particles", type=int, default=1500)
ap.add_argument("--plate-velocity", type=float, default=1.0)
ap.add_argument("--prep-strain", type=float, default=0.5)
ap.add_argument("--steps", type=int, default=150000)
ap.add_argument("--jobs", type=int, default=3)
ap.add_argument("--work", default=None)
ap.add_argument("--seeds", default="1")
args = ap.parse_args()

prm = os.path.join(root, "prm", "dem-plane-shear-gravity.prm")
work = args.work or tempfile.mkdtemp(prefix="granulo-segregation-")
d_S = 0.002


def run(R, seed=1):
    tag = "R%g" % R + ("" if seed == 1 else "-s%d" % seed)
    out = os.path.join(work, tag)
    if not os.path.exists(os.path.join(out, "profile.csv")):
        subprocess.run([os.path.join(args.build, "bin", "granulo"), "dem", prm,
                        "--set", "Particles/Small diameter=%g" % d_S,
                        "--set", "Particles/Large diameter=%g" % (R * d_S),
                        "--set", "Particles/Number of particles=%d" % args.particles,
                        "--set", "Plane shear/Plate velocity=%g" % args.plate_velocity,
                        "--set", "Integration/Preparation strain=%g" % args.prep_strain,
                        "--set", "Integration/Number of steps=%d" % args.steps,
                        "--set", "Integration/Threads=1",
                        "--set", "Particles/Random seed=%d" % seed,
                        "--set", "Output/Averaging start=0",
                        "--set", "Output/Window=fixed",
                        "--set", "Output/Number of bins=10",
                        "--set", "Output/Snapshot interval=0",
                        "--set", "Output/Progress interval=0",
                        "--set", "Output/Directory=" + out],
                       check=True, stdout=subprocess.DEVNULL)
    os.makedirs(os.path.join(here, "data"), exist_ok=True)
    with open(os.path.join(out, "profile.csv")) as src, \
         open(os.path.join(here, "data", "profile_%s.csv" % tag), "w") as dst:
        dst.write(src.read())
    rows = list(csv.DictReader(open(os.path.join(out, "profile.csv"))))[2:-2]
    s = json.load(open(os.path.join(out, "summary.json")))
    w = [float(r["w_large"]) for r in rows]
    we = [max(float(r["w_large_err"]), 1e-12) for r in rows]
    ws = [float(r["w_small"]) for r in rows]
    g = [abs(float(r["gamma_dot"])) for r in rows]
    n = len(rows)
    w_mean = sum(w) / n
    w_err = math.sqrt(sum(e * e for e in we)) / n
    g_mean = sum(g) / n
    scale = g_mean * d_S * (R - 1)
    # Bin by bin: w_L = A gamma_dot d_S (R - 1), least squares through the
    # origin weighted by the bins' errors.
    x = [gk * d_S * (R - 1) for gk in g]
    sxx = sum(xk * xk / ek / ek for xk, ek in zip(x, we))
    A = sum(xk * wk / ek / ek for xk, wk, ek in zip(x, w, we)) / sxx
    return dict(R=R, seed=seed, gamma_dot=g_mean, w_large=w_mean, w_large_err=w_err,
                w_small=sum(ws) / n, scale=scale, ratio=w_mean / scale, ratio_err=w_err / scale,
                A=A, A_err=1 / math.sqrt(sxx),
                strain=s["final_strain"], steps=s["n_steps"], wall_time_s=s["wall_time_s"])


ratios = [float(x) for x in args.ratios.split(",")]
seeds = [int(x) for x in args.seeds.split(",")]
with ThreadPoolExecutor(args.jobs) as pool:
    everything = list(pool.map(lambda rs: run(*rs), [(R, k) for k in seeds for R in ratios]))
results = [r for r in everything if r["seed"] == seeds[0]]
if len(seeds) > 1:
    with open(os.path.join(here, "results_seeds.csv"), "w") as f:
        f.write("R,seed,gamma_dot,ratio,ratio_err,A,A_err,steps,wall_time_s\n")
        for R in ratios:
            rows = [r for r in everything if r["R"] == R]
            for r in rows:
                f.write("%.6g,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%d,%.6g\n" % (
                    R, r["seed"], r["gamma_dot"], r["ratio"], r["ratio_err"], r["A"], r["A_err"],
                    r["steps"], r["wall_time_s"]))
            n = len(rows)
            mean = {k: sum(r[k] for r in rows) / n for k in ("gamma_dot", "ratio", "A")}
            sem = {k: math.sqrt(sum((r[k] - mean[k]) ** 2 for r in rows) / (n - 1) / n)
                   for k in ("gamma_dot", "ratio", "A")}
            f.write("%.6g,mean of %d,%.6g,%.6g,%.6g,%.6g,%.6g,,\n" % (
                R, n, mean["gamma_dot"], mean["ratio"], sem["ratio"], mean["A"], sem["A"]))
            print("d_L/d_S = %.2f over seeds %s: A = %.3f +- %.3f (standard error across seeds), "
                  "ratio of the means %.3f +- %.3f" % (R, args.seeds, mean["A"], sem["A"],
                                                       mean["ratio"], sem["ratio"]))
keys = ["R", "gamma_dot", "w_large", "w_large_err", "w_small", "scale", "ratio", "ratio_err",
        "A", "A_err", "strain", "steps", "wall_time_s"]
with open(os.path.join(here, "results.csv"), "w") as f:
    f.write(",".join(keys) + "\n")
    for r in results:
        f.write(",".join("%.6g" % r[k] for k in keys) + "\n")
for r in results:
    print("d_L/d_S = %.2f: gamma_dot = %.2f 1/s, w_L = %.3g +- %.2g m/s, "
          "w_L / (gamma_dot d_S (R-1)) = %.3f +- %.3f, bin-by-bin A = %.3f +- %.3f" %
          (r["R"], r["gamma_dot"], r["w_large"], r["w_large_err"], r["ratio"], r["ratio_err"],
           r["A"], r["A_err"]))
print("runs in", work)
