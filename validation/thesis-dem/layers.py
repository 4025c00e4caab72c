#!/usr/bin/python3
"""Split the (r, z) profile.csv of a bottom-driven annular run into the
v_theta(r) of its layers: data/bottom.csv (the layer on the bottom plate)
and data/mid.csv (the layer at mid-height, the upper of the two middle
layers for an even count), each with r, v_theta, v_theta_err, displacement,
z; plus data/layers.csv with every layer.

usage: layers.py profile.csv OUTDIR
"""
import csv
import sys

rows = list(csv.DictReader(open(sys.argv[1])))
out = sys.argv[2]
zs = sorted({float(r["z"]) for r in rows})
keep = ["r", "v_theta", "v_theta_err", "displacement", "z", "phi", "P", "mu", "gamma_dot", "I"]
with open("%s/layers.csv" % out, "w", newline="") as f:
    w = csv.writer(f, lineterminator="\n")
    w.writerow(keep)
    for r in rows:
        w.writerow([r[k] for k in keep])
for name, z in (("bottom", zs[0]), ("mid", zs[len(zs) // 2])):
    with open("%s/%s.csv" % (out, name), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(keep)
        for r in rows:
            if float(r["z"]) == z:
                w.writerow([r[k] for k in keep])
    print("%s: layer at z = %.4g m" % (name, z))
