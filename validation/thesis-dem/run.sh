#!/bin/bash
# The bottom-driven thesis cell at P = 10 kPa, d_L/d_S = 1.5: the DEM run,
# v_theta(r) near the bottom and at mid-height, lambda of thesis Eq. 4.1.
#   validation/thesis-dem/run.sh build/bin/granulo [extra --set ...]
# The DEM run is a reduced version of prm/dem-thesis-bottom.prm (see
# README.md); everything after the executable is passed to granulo dem.
set -eu
granulo=$(realpath "$1")
shift
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$here"
rm -rf output/dem
nice -n 10 "$granulo" dem "$root/prm/dem-thesis-bottom.prm" \
  --set "Particles/Number of particles=3000" \
  --set "Annular/Inner radius=0.02" --set "Annular/Outer radius=0.035" \
  --set "Annular/Bottom angular velocity=10" \
  --set "Integration/Preparation strain=0.5" --set "Integration/Number of steps=400000" \
  --set "Output/Number of bins=10" --set "Output/Number of z bins=4" \
  --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0" \
  --set "Integration/Threads=1" --set "Output/Directory=output/dem" "$@"
mkdir -p data
cp output/dem/profile.csv data/profile.csv
cp output/dem/summary.json data/summary.json
/usr/bin/python3 layers.py data/profile.csv data
for layer in bottom mid; do
  "$granulo" fit fit-shear-band.prm --set "Fit/Data file=data/$layer.csv" \
    --set "Output/Directory=output/fit-$layer" || echo "($layer: no fit, see above)"
done
/usr/bin/python3 plot.py
# The variant with the inner cylinder turning with the bottom: README.md.
