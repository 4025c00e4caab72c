#!/bin/bash
# The bottom-driven thesis cell at P = 10 kPa, d_L/d_S = 1.5 (and the Table 4.1
# neighbours: VARIANT below): the DEM run,
# v_theta(r) of every layer, lambda of thesis Eq. 4.1 near the bottom and
# at mid-height, free-amplitude exponentials per layer (expfit.py), the
# vertical decay per radius (vertical.py), and where the confining load
# goes (loads.py).
#   validation/thesis-dem/run.sh build/bin/granulo [VARIANT]
# VARIANT (data/VARIANT/, results-VARIANT.csv, profiles-VARIANT.png):
#   (none)       stationary cylinders, bottom at 10 rad/s, top plate of 6 rings
#   seed2        the same with Particles/Random seed = 2 (seedN: seed N)
#   with-bottom  the inner cylinder turning with the bottom (6 rings too)
#   with-bottom-seed2  that with seed 2
#   tokens joined with '-', after with-bottom or alone (variant.py):
#   drX d_L/d_S = X (d_S = 2 mm; the number of spheres keeps the fill
#   height), pY confining pressure Y kPa, roZ outer cylinder at Z mm, e.g.
#   with-bottom-p25, with-bottom-dr1.25, with-bottom-dr2-ro36.5 (d_L = 4 mm
#   needs R_out > R_in + 4 d_L = 36 mm), dr1.25, p50-seed2.
# The DEM run is a reduced version of prm/dem-thesis-bottom.prm (see
# README.md): 0.5 nominal strain of preparation, then 330,000 steps of
# 2e-6 s, the averaging window from a quarter of them on at the earliest
# (steady window from summary.json), long enough that the mid-height bins
# move a grain diameter. One thread, nice 15; /usr/bin/time -v into
# data/VARIANT/time.txt, the load average before and after into load.txt.
# The history runs (README.md): the one-piece plate (data/one-plate/) is
# --set "Annular/Top plate rings=1" --set "Integration/Time step=1e-6"
# --set "Integration/Number of steps=400000" --set "Output/Averaging
# start=0.5"; the 40,000-step ring run "Number of steps=40000", "Averaging
# start=0.5".
set -eu
granulo=$(realpath "$1")
variant=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$here"
# n_particles, outer_radius, fit_outer_radius, pressure, extra=(--set ...)
settings=$(/usr/bin/python3 variant.py "$variant")
eval "$settings"
suffix=${variant:+-$variant}
data=data${variant:+/$variant}
mkdir -p "$data"
uptime > "$data/load.txt"
nice -n 15 /usr/bin/time -v -o "$data/time.txt" "$granulo" dem "$root/prm/dem-thesis-bottom.prm" \
  --set "Particles/Number of particles=$n_particles" \
  --set "Annular/Inner radius=0.02" --set "Annular/Outer radius=$outer_radius" \
  --set "Annular/Bottom angular velocity=10" --set "Annular/Top plate rings=6" \
  --set "Integration/Time step=2e-6" \
  --set "Integration/Preparation strain=0.5" --set "Integration/Number of steps=330000" \
  --set "Output/Averaging start=0.25" \
  --set "Output/Number of bins=10" --set "Output/Number of z bins=4" \
  --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0" \
  --set "Integration/Threads=1" --set "Output/Directory=output/dem$suffix" "${extra[@]}"
uptime >> "$data/load.txt"
# the record names the repository's files relative to it (no machine's path)
sed -i "s|$root/||g" "$data/time.txt"
cp "output/dem$suffix/profile.csv" "$data/profile.csv"
cp "output/dem$suffix/summary.json" "$data/summary.json"
/usr/bin/python3 layers.py "$data/profile.csv" "$data"
/usr/bin/python3 loads.py "$data/profile.csv" "$data/summary.json" "$data"
mean_diameter=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["mean_diameter"])' "$data/summary.json")
# Eq. 4.1 with Omega R_in of the bottom's speed at the inner cylinder
# surface, bins that moved at least a grain diameter over the window.
for layer in bottom mid; do
  "$granulo" fit fit-shear-band.prm --set "Fit/Data file=$data/$layer.csv" \
    --set "Geometry/Outer radius=$fit_outer_radius" --set "Material/Grain diameter=$mean_diameter" \
    --set "Loading/Confining pressure=$pressure" \
    --set "Output/Directory=output/fit$suffix-$layer" || echo "($layer: no fit, see above)"
done
/usr/bin/python3 expfit.py "$data/layers.csv" > "$data/expfit.csv"
/usr/bin/python3 vertical.py "$data/layers.csv" > "$data/vertical.csv"
cat "$data/expfit.csv" "$data/vertical.csv"
/usr/bin/python3 plot.py $variant
/usr/bin/python3 trends.py
