#!/bin/bash
# Complete mu(I) calibration from scratch: five Lees-Edwards runs of
# prm/dem-simple-shear.prm (2,000 spheres, P = 10 kPa) at I = 0.025 ... 0.4,
# each to a shear strain of about 3 (steps = 4000 / I, at least 40,000;
# the last half averaged), then `granulo fit` of mu(I), phi(I) (Jop law).
#   bench/fit/run_mu_of_I_sweep.sh GRANULO OUTPUT_FOLDER [THREADS]
set -euo pipefail
granulo=$1
out=$2
threads=${3:-0}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
mkdir -p "$out"
start=$(date +%s.%N)
for I in 0.025 0.05 0.1 0.2 0.4; do
  steps=$(python3 -c "print(max(40000, int(4000 / $I)))")
  "$granulo" dem "$repo/prm/dem-simple-shear.prm" --set "Simple shear/Inertial number=$I" \
    --set "Integration/Number of steps=$steps" --set "Output/Snapshot interval=0" \
    --set "Checkpoint/Interval=0" --set "Integration/Threads=$threads" --set "Output/Directory=$out/I-$I" > "$out/I-$I.log"
done
dem_end=$(date +%s.%N)
"$granulo" fit "$repo/prm/fit-mu-of-I.prm" --set "Fit/Data file=$out" \
  --set "Output/Directory=$out/fit"
end=$(date +%s.%N)
echo "DEM runs: $(echo "$dem_end - $start" | bc) s; fit: $(echo "$end - $dem_end" | bc) s"
