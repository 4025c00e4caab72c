#!/bin/bash
# The bottom-driven thesis cell at P = 10 kPa, d_L/d_S = 1.5: the DEM run,
# v_theta(r) near the bottom and at mid-height, lambda of thesis Eq. 4.1,
# and where the confining load goes (loads.py).
#   validation/thesis-dem/run.sh build/bin/granulo [extra --set ...]
# The DEM run is a reduced version of prm/dem-thesis-bottom.prm with a top
# plate of 6 rings (see README.md); everything after the executable is
# passed to granulo dem. The earlier one-piece-plate run (data/one-plate/)
# is this with --set "Annular/Top plate rings=1" --set "Integration/Time
# step=1e-6" --set "Integration/Number of steps=400000".
set -eu
granulo=$(realpath "$1")
shift
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$here"
nice -n 10 "$granulo" dem "$root/prm/dem-thesis-bottom.prm" \
  --set "Particles/Number of particles=3000" \
  --set "Annular/Inner radius=0.02" --set "Annular/Outer radius=0.035" \
  --set "Annular/Bottom angular velocity=10" --set "Annular/Top plate rings=6" \
  --set "Integration/Time step=2e-6" \
  --set "Integration/Preparation strain=0.5" --set "Integration/Number of steps=40000" \
  --set "Output/Number of bins=10" --set "Output/Number of z bins=4" \
  --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0" \
  --set "Integration/Threads=1" --set "Output/Directory=output/dem" "$@"
mkdir -p data
cp output/dem/profile.csv data/profile.csv
cp output/dem/summary.json data/summary.json
/usr/bin/python3 layers.py data/profile.csv data
/usr/bin/python3 loads.py data/profile.csv data/summary.json data
# The mid-height layer's grains move less than a diameter over this
# short window (0.1-0.27 d): fitted with every bin (Minimum displacement
# 0), noise-dominated (README.md).
"$granulo" fit fit-shear-band.prm --set "Fit/Data file=data/bottom.csv" \
  --set "Output/Directory=output/fit-bottom" || echo "(bottom: no fit, see above)"
"$granulo" fit fit-shear-band.prm --set "Fit/Data file=data/mid.csv" \
  --set "Fit/Minimum displacement=0" \
  --set "Output/Directory=output/fit-mid" || echo "(mid: no fit, see above)"
/usr/bin/python3 plot.py
# The one-piece plate (data/one-plate/) and the inner cylinder turning with
# the bottom (data/with-bottom/): README.md.
