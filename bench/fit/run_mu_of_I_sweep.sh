#!/bin/bash
# Complete mu(I) calibration from scratch: five Lees-Edwards runs of
# prm/dem-simple-shear.prm (2,000 bidisperse spheres, P = 10 kPa) at
# I = 0.01, 0.02, 0.04, 0.1, 0.3 as concurrent one-thread processes
# (tools/dem_sweep.py, JOBS at a time, default 2), then `granulo fit` of
# mu(I) and phi(I) (Jop law). Each point: a preparation of 1-2 strain units,
# then 5-10 strain units measured (the steady window is chosen by the run);
# the low-I points dominate the cost (1 strain unit = 1115/I steps).
#   bench/fit/run_mu_of_I_sweep.sh GRANULO OUTPUT_FOLDER [JOBS]
set -euo pipefail
granulo=$(realpath "$1")
out=$2
jobs=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
I=(0.01 0.02 0.04 0.1 0.3)
preparation=(1 1 1.5 2 2)
measured=(5 5 6 8 10)
steps=()
for k in "${!I[@]}"; do
  steps+=("$(/usr/bin/python3 -c "print(round(${measured[$k]} * 1115 / ${I[$k]}))")")
done
join() { local IFS=,; echo "$*"; }
start=$(date +%s.%N)
/usr/bin/python3 "$repo/tools/dem_sweep.py" "$repo/prm/dem-simple-shear.prm" \
  --vary "Simple shear/Inertial number=$(join "${I[@]}")" \
  --vary "Integration/Preparation strain=$(join "${preparation[@]}")" \
  --vary "Integration/Number of steps=$(join "${steps[@]}")" \
  --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0" \
  --output "$out" --jobs "$jobs" --threads 1 --granulo "$granulo"
dem_end=$(date +%s.%N)
"$granulo" fit "$repo/prm/fit-mu-of-I.prm" --set "Fit/Data file=$(realpath "$out")" \
  --set "Output/Directory=$out/../$(basename "$out")-fit"
end=$(date +%s.%N)
echo "DEM runs: $(echo "$dem_end - $start" | bc) s; fit: $(echo "$end - $dem_end" | bc) s"
