#!/usr/bin/python3
"""OpenMP wait policy and concurrent runs on a shared machine.

1. The chute scene (bench/dem/chute.prm) on 2 threads, alone and as two
   runs at once, with granulo's default (GOMP_SPINCOUNT=1000, set by
   granulo itself), sleeping at once (OMP_WAIT_POLICY=passive) and
   libgomp's default (spin 300,000 times before sleeping:
   GOMP_SPINCOUNT=300000).
2. A mu(I) sweep of --points points of prm/dem-simple-shear.prm, run one
   after the other on 2 threads each, and as concurrent one-thread
   processes (tools/dem_sweep.py --jobs 2 --threads 1).
Prints particle-steps per second (time loop, summary.json) and wall times.

usage: bench/dem/concurrency_benchmark.py [--build build] [--steps 2000]
           [--sweep-steps 20000] [--points 4]
"""
import argparse
import json
import os
import shutil
import subprocess
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--steps", type=int, default=2000)
ap.add_argument("--sweep-steps", type=int, default=20000)
ap.add_argument("--points", type=int, default=4)
args = ap.parse_args()
granulo = os.path.join(args.build, "bin", "granulo")
work = tempfile.mkdtemp(prefix="granulo-concurrency-")
chute = os.path.join(here, "chute.prm")


def chute_runs(n_at_once, policy):
    env = dict(os.environ)
    env.pop("OMP_WAIT_POLICY", None)
    env.pop("GOMP_SPINCOUNT", None)
    if policy == "spin":
        env["GOMP_SPINCOUNT"] = "300000"
    elif policy == "passive":
        env["OMP_WAIT_POLICY"] = "passive"
    procs = []
    for k in range(n_at_once):
        out = os.path.join(work, "chute-%d" % k)
        shutil.rmtree(out, ignore_errors=True)
        procs.append((subprocess.Popen(
            [granulo, "dem", chute, "--set", "Integration/Number of steps=%d" % args.steps,
             "--set", "Integration/Threads=2", "--set", "Output/Directory=" + out,
             "--set", "Output/Progress interval=0"], stdout=subprocess.DEVNULL, env=env), out))
    rates = []
    for p, out in procs:
        p.wait()
        rates.append(json.load(open(os.path.join(out, "summary.json")))["particle_steps_per_second"])
    return rates


print("load before: %s" % open("/proc/loadavg").read().split()[:3])
print("| runs at once (2 threads each) | wait policy | particle-steps/s of each run |")
print("|---|---|---|")
labels = {"default": "granulo default (spin 1000)", "passive": "passive (sleep at once)",
          "spin": "libgomp default (spin 300,000)"}
for n in (1, 2):
    for policy in ("default", "passive", "spin"):
        r = chute_runs(n, policy)
        print("| %d | %s | %s |" % (n, labels[policy], ", ".join("%.3g" % x for x in r)), flush=True)

inertial = ",".join("%g" % (0.02 * 2.5**k) for k in range(args.points))
common = ["--vary", "Simple shear/Inertial number=" + inertial,
          "--set", "Integration/Number of steps=%d" % args.sweep_steps,
          "--set", "Output/Progress interval=0", "--set", "Output/Snapshot interval=0",
          "--set", "Checkpoint/Interval=0", "--granulo", granulo]
print()
print("| mu(I) sweep, %d points x %d steps | wall [s] |" % (args.points, args.sweep_steps))
print("|---|---|")
for label, jobs, threads in (("one after the other, 2 threads each", 1, 2),
                             ("one after the other, Threads = 0 (automatic)", 1, 0),
                             ("2 concurrent one-thread processes", 2, 1)):
    out = os.path.join(work, "sweep-%d" % jobs)
    t0 = time.time()
    subprocess.run([os.path.join(root, "tools", "dem_sweep.py"), os.path.join(root, "prm", "dem-simple-shear.prm"),
                    "--output", out, "--jobs", str(jobs), "--threads", str(threads)] + common,
                   check=True, stdout=subprocess.DEVNULL)
    print("| %s | %.1f |" % (label, time.time() - t0), flush=True)
print("load after: %s" % open("/proc/loadavg").read().split()[:3])
shutil.rmtree(work)
