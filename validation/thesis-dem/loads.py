#!/usr/bin/python3
"""Where the confining load goes in a bottom-driven run: the mean pressure
P of every (r, z) bin of profile.csv, layer by layer (inner to outer
radius), and the normal stress on every wall of summary.json (the top
plate, or each of its rings). Writes OUTDIR/loads.csv (z, r, P, P_err) and
prints the table.

usage: loads.py profile.csv summary.json OUTDIR"""
import csv
import json
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
summary = json.load(open(sys.argv[2]))
out = sys.argv[3]
zs = sorted({float(r["z"]) for r in rows})
with open("%s/loads.csv" % out, "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(["z", "r", "P", "P_err"])
    for r in rows:
        w.writerow([r["z"], r["r"], r["P"], r["P_err"]])
for z in zs:
    layer = [r for r in rows if float(r["z"]) == z]
    print("z = %5.1f mm: P [Pa] inner to outer: %s" %
          (z * 1e3, " ".join("%.0f" % float(r["P"]) for r in layer)))
for wall in summary.get("walls", []):
    print("wall %-11s normal stress %8.0f +- %.0f Pa" %
          (wall["name"], wall["normal_stress"]["mean"], wall["normal_stress"]["error"]))
