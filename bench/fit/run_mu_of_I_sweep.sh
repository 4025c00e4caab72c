#!/bin/bash
# Complete mu(I) calibration from scratch: Lees-Edwards runs of
# prm/dem-simple-shear.prm (2,000 bidisperse spheres, P = 10 kPa) at five
# inertial numbers, two seeds (Particles/Random seed = 1, 2) at each, as
# concurrent one-thread processes (tools/dem_sweep.py, JOBS at a time,
# default 2), then `granulo fit` of mu(I) and phi(I) (Jop law) on the ten
# runs. The design (bench/fit/README.md, design_mu_of_I.py): the measured
# strain of each point where it shrinks the mu_s interval most per step
# (the runs' block errors fall as 1/sqrt(steps); the noise model is the
# runs of the earlier designs): 8 / 4 / 4 / 30 / 26 strain units at
# I = 0.02 / 0.05 / 0.1 / 0.3 / 0.5 (1 strain unit = 1115/I steps) after
# 1 / 1 / 1 / 2 / 2 of preparation, 1.70 M steps, mu_s predicted to
# +- 0.0035 - 0.0039. At least 1 strain unit of preparation everywhere: the
# servo compacts the loose start (phi 0.3 -> 0.6) at most at the shear
# rate, >= ln 2 = 0.69 strain units (P within 1 % of the target after
# 0.83 - 1.08 at I <= 0.1); the earlier 0.5 at I = 0.02 put the compaction
# into the window and made that point 10x noisier per step. Two seeds per
# point give 10 points for 3 parameters (t(0.975, 7) = 2.36 instead of
# t(0.975, 2) = 4.30 with five) and a run-to-run scatter to check the
# block errors against. The two long I = 0.02 runs go first, one per
# process.
#   bench/fit/run_mu_of_I_sweep.sh GRANULO OUTPUT_FOLDER [JOBS]
# Prints the wall time and the CPU time (user + system of every process).
set -euo pipefail
granulo=$(realpath "$1")
out=$2
jobs=${3:-2}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
I=(0.02 0.02 0.05 0.05 0.1 0.1 0.3 0.3 0.5 0.5)
seed=(1 2 1 2 1 2 1 2 1 2)
preparation=(1 1 1 1 1 1 2 2 2 2)
measured=(8 8 4 4 4 4 30 30 26 26)
steps=()
for k in "${!I[@]}"; do
  steps+=("$(/usr/bin/python3 -c "print(round(${measured[$k]} * 1115 / ${I[$k]}))")")
done
join() { local IFS=,; echo "$*"; }
echo "load before: $(uptime)"
start=$(date +%s.%N)
TIMEFORMAT="DEM runs: %R s wall, %U s user + %S s system (CPU of all processes)"
time /usr/bin/python3 "$repo/tools/dem_sweep.py" "$repo/prm/dem-simple-shear.prm" \
  --vary "Simple shear/Inertial number=$(join "${I[@]}")" \
  --vary "Particles/Random seed=$(join "${seed[@]}")" \
  --vary "Integration/Preparation strain=$(join "${preparation[@]}")" \
  --vary "Integration/Number of steps=$(join "${steps[@]}")" \
  --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0" \
  --output "$out" --jobs "$jobs" --threads 1 --granulo "$granulo"
echo "load after DEM: $(uptime)"
dem_end=$(date +%s.%N)
TIMEFORMAT="fit: %R s wall, %U s user + %S s system"
time "$granulo" fit "$repo/prm/fit-mu-of-I.prm" --set "Fit/Data file=$(realpath "$out")" \
  --set "Output/Directory=$out/../$(basename "$out")-fit"
end=$(date +%s.%N)
echo "total: $(echo "$end - $start" | bc) s wall"
