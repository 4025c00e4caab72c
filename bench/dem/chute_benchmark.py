#!/usr/bin/python3
"""LAMMPS chute benchmark: LAMMPS versus granulo dem on the identical scene.

Runs the LAMMPS granular chute benchmark (32,000 spheres, gran/hooke/history,
frozen rough base, gravity 26 deg) with `lmp` on 1 and 2 MPI ranks and with
`granulo dem bench/dem/chute.prm` on 1 and 2 OpenMP threads, then granulo on
the thesis scene (prm/dem-thesis.prm, 25,000 spheres). Prints a Markdown table
of particle-steps per second (time loop only for both codes: LAMMPS "Loop
time", granulo summary.json loop_time_s) and the granulo/LAMMPS ratio per core.

usage: bench/dem/chute_benchmark.py [--build build-dem] [--steps 2000]
                                    [--scene bench/dem/lammps-chute]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))

ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build-dem"))
ap.add_argument("--steps", type=int, default=2000)
ap.add_argument("--thesis-steps", type=int, default=20000)
ap.add_argument("--scene", default=os.path.join(here, "lammps-chute"))
ap.add_argument("--repeat", type=int, default=1, help="best of N runs")
args = ap.parse_args()

granulo = os.path.join(args.build, "bin", "granulo")
work = tempfile.mkdtemp(prefix="granulo-chute-")
shutil.copy(os.path.join(args.scene, "data.chute"), work)
with open(os.path.join(args.scene, "in.chute")) as f:
    script = re.sub(r"^run\s+\d+", "run %d" % args.steps, f.read(), flags=re.M)
with open(os.path.join(work, "in.bench"), "w") as f:
    f.write(script)


def lammps(ranks):
    best = None
    for _ in range(args.repeat):
        cmd = ["lmp", "-in", "in.bench", "-log", "none", "-screen", "lmp.out"]
        if ranks > 1:
            cmd = ["mpirun", "-np", str(ranks)] + cmd
        env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        subprocess.run(cmd, cwd=work, check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL, env=env)
        text = open(os.path.join(work, "lmp.out")).read()
        m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
        rate = int(m.group(4)) * int(m.group(3)) / float(m.group(1))
        ke = re.findall(r"^\s+%d\s+\d+\s+([0-9.eE+-]+)\s+([0-9.eE+-]+)" % args.steps, text, flags=re.M)
        best = max(best or (0, None), (rate, ke[-1] if ke else None))
    return best


def granulo_run(prm, threads, steps, extra=()):
    best = None
    for _ in range(args.repeat):
        out = os.path.join(work, "granulo-%d" % threads)
        cmd = [granulo, "dem", prm, "--set", "Integration/Number of steps=%d" % steps,
               "--set", "Integration/Threads=%d" % threads, "--set", "Output/Directory=" + out,
               "--set", "Output/Progress interval=0"] + list(extra)
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_PROC_BIND="false"))
        s = json.load(open(os.path.join(out, "summary.json")))
        last = open(os.path.join(out, "timeseries.csv")).read().strip().splitlines()[-1].split(",")
        best = max(best or (0, None), (s["particle_steps_per_second"], (last[6], last[7])))
    return best


chute = os.path.join(here, "chute.prm")
data = ["--set", "LAMMPS/Data file=" + os.path.join(work, "data.chute"), "--set", "Output/Time series interval=%d" % args.steps]
rows = []
l1 = lammps(1)
l2 = lammps(2)
g1 = granulo_run(chute, 1, args.steps, data)
g2 = granulo_run(chute, 2, args.steps, data)


def thesis(threads):
    """Throughput on the compacted thesis packing: run thesis-steps (the
    servo compacts the loose start), stop with a checkpoint, then time the
    restarted run over the next thesis-steps."""
    prm = os.path.join(root, "prm", "dem-thesis.prm")
    common = ["--set", "Output/Snapshot interval=0", "--set", "Checkpoint/Interval=0",
              "--set", "Integration/Preparation strain=0",
              "--set", "Checkpoint/File=" + os.path.join(work, "thesis.checkpoint")]
    out = os.path.join(work, "granulo-%d" % threads)
    subprocess.run([granulo, "dem", prm, "--set", "Integration/Number of steps=%d" % (2 * args.thesis_steps),
                    "--set", "Integration/Threads=%d" % threads, "--set", "Output/Directory=" + out,
                    "--set", "Checkpoint/Stop after step=%d" % args.thesis_steps] + common,
                   check=True, stdout=subprocess.DEVNULL)
    return granulo_run(prm, threads, 2 * args.thesis_steps, common + ["--set", "Checkpoint/Restart=true"])


t1 = thesis(1) if args.thesis_steps > 0 else None  # --thesis-steps 0: chute only
t2 = thesis(2) if args.thesis_steps > 0 else None

print("| scene | code | cores | particle-steps/s | per core | granulo / LAMMPS per core |")
print("|---|---|---|---|---|---|")
print("| chute (32,000) | LAMMPS | 1 | %.3g | %.3g | |" % (l1[0], l1[0]))
print("| chute (32,000) | LAMMPS | 2 | %.3g | %.3g | |" % (l2[0], l2[0] / 2))
print("| chute (32,000) | granulo | 1 | %.3g | %.3g | %.2f |" % (g1[0], g1[0], g1[0] / l1[0]))
print("| chute (32,000) | granulo | 2 | %.3g | %.3g | %.2f |" % (g2[0], g2[0] / 2, g2[0] / l2[0]))
if t1:
    print("| thesis (25,000 + walls) | granulo | 1 | %.3g | %.3g | |" % (t1[0], t1[0]))
    print("| thesis (25,000 + walls) | granulo | 2 | %.3g | %.3g | |" % (t2[0], t2[0] / 2))
print()
print("Same physics check after %d steps: kinetic energy LAMMPS %s, granulo %s; "
      "rotational LAMMPS %s, granulo %s" % (args.steps, l1[1][0] if l1[1] else "?", g1[1][0],
                                           l1[1][1] if l1[1] else "?", g1[1][1]))
shutil.rmtree(work)
