#!/usr/bin/python3
"""Run the points of a DEM sweep as concurrent one-thread processes.

Each point is `granulo dem FILE.prm --set ENTRY=value ...` with one value of
every --vary entry (the lists are zipped: point k takes the k-th value of
each), the --set overrides common to all points, Integration/Threads set to
--threads, and its own Output/Directory OUTPUT/point-K. At most --jobs
points run at once (default: as many as there are cores, since one-thread
processes use 2 cores better than 2-thread runs one after the other: see
bench/dem/README.md). Then OUTPUT/sweep.csv gets one row per point: the
varied values, then every steady-window statistic of its summary.json
(`steady`: NAME and NAME_err for each {mean, error}), and the point's
folder.

usage:
  tools/dem_sweep.py FILE.prm --vary "Simple shear/Inertial number=0.01,0.03,0.1" \\
      [--vary "Integration/Number of steps=800000,300000,100000"] \\
      [--set ENTRY=VALUE]... --output DIR [--jobs N] [--threads 1] [--granulo PATH]

Exit status 0 if every point ran; otherwise 1 and sweep.csv lists the
points that did (the others' error lines are printed). OUTPUT is made if
missing; an existing OUTPUT must be an earlier sweep's (it holds
sweep.csv) or empty, and only its point-K folders and sweep.csv are
replaced (each point folder by granulo itself, which refuses to replace a
folder it did not write).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)


def parse_vary(text):
    if "=" not in text:
        sys.exit("dem_sweep: --vary %s: expected Section/Entry=v1,v2,..." % text)
    entry, values = text.split("=", 1)
    return entry, [v.strip() for v in values.split(",")]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("prm")
    ap.add_argument("--vary", action="append", default=[], required=True)
    ap.add_argument("--set", action="append", default=[], dest="overrides")
    ap.add_argument("--output", required=True)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--granulo", default=os.path.join(root, "build", "bin", "granulo"))
    args = ap.parse_args()

    varied = [parse_vary(v) for v in args.vary]
    n = len(varied[0][1])
    for entry, values in varied:
        if len(values) != n:
            sys.exit("dem_sweep: --vary %s has %d values, the first --vary %d" % (entry, len(values), n))
    if os.path.isdir(args.output):
        own = {"sweep.csv"} | {"point-%d" % k for k in range(1000)}
        foreign = [f for f in os.listdir(args.output) if f not in own]
        if foreign:
            sys.exit("dem_sweep: %s holds '%s', which a sweep did not write; choose a new folder"
                     % (args.output, foreign[0]))
    elif os.path.exists(args.output):
        sys.exit("dem_sweep: %s exists and is not a folder" % args.output)
    os.makedirs(args.output, exist_ok=True)

    def command(k):
        cmd = [args.granulo, "dem", args.prm]
        for o in args.overrides:
            cmd += ["--set", o]
        for entry, values in varied:
            cmd += ["--set", "%s=%s" % (entry, values[k])]
        cmd += ["--set", "Integration/Threads=%d" % args.threads,
                "--set", "Output/Directory=" + os.path.join(args.output, "point-%d" % k)]
        return cmd

    start = time.time()
    pending = list(range(n))
    running = {}
    status = {}
    while pending or running:
        while pending and len(running) < args.jobs:
            k = pending.pop(0)
            log = open(os.path.join(args.output, ".point-%d.log" % k), "w")
            running[k] = (subprocess.Popen(command(k), stdout=log, stderr=subprocess.STDOUT), log)
        time.sleep(0.05)
        for k, (proc, log) in list(running.items()):
            if proc.poll() is not None:
                log.close()
                status[k] = proc.returncode
                del running[k]
                text = open(log.name).read()
                os.remove(log.name)
                if proc.returncode != 0:
                    print("point %d failed (exit %d): %s" % (k, proc.returncode,
                          text.strip().splitlines()[-1] if text.strip() else ""), file=sys.stderr)
                else:
                    print("point %d done (%.0f s)" % (k, time.time() - start), flush=True)

    rows, names = [], []
    for k in range(n):
        folder = os.path.join(args.output, "point-%d" % k)
        if status[k] != 0:
            continue
        steady = json.load(open(os.path.join(folder, "summary.json"))).get("steady", {})
        row = {entry: values[k] for entry, values in varied}
        for name, stat in steady.items():
            if isinstance(stat, dict) and "mean" in stat:
                row[name] = stat["mean"]
                row[name + "_err"] = stat.get("error")
                if name not in names:
                    names.append(name)
        row["folder"] = "point-%d" % k
        rows.append(row)
    columns = [entry for entry, _ in varied] + [c for name in names for c in (name, name + "_err")] + ["folder"]
    tmp = os.path.join(args.output, ".sweep.csv.partial")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow(row)
    os.replace(tmp, os.path.join(args.output, "sweep.csv"))
    print("dem_sweep: %d of %d points in %s/sweep.csv (%.0f s wall)"
          % (len(rows), n, args.output, time.time() - start))
    return 0 if len(rows) == n else 1


if __name__ == "__main__":
    sys.exit(main())
