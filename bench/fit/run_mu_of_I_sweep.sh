#!/bin/bash
# Complete mu(I) calibration from scratch: Lees-Edwards runs of
# prm/dem-simple-shear.prm (2,000 bidisperse spheres, P = 10 kPa) at five
# inertial numbers, two seeds (Particles/Random seed = 1, 2) at each, as
# concurrent one-thread processes (tools/dem_sweep.py, JOBS at a time,
# default 2), then `granulo fit` of mu(I) and phi(I) (Jop law) on the ten
# runs. The design (bench/fit/README.md, design_mu_of_I.py): the measured
# strain of each point where it shrinks the mu_s interval most per step,
# with the block errors of the 2026-12-17 runs as the noise model (their
# error falls as 1/sqrt(steps); per step the variance of mu at I = 0.02
# is 27-60x that at I = 0.05 - 0.5, so those steps constrain mu_s about
# 10x less than steps at 0.05 or 0.5): 6 / 14 / 4 / 50 / 36 strain units at I = 0.02 / 0.05 / 0.1 /
# 0.3 / 0.5 (2.06 M steps; 1 strain unit = 1115/I steps), predicted
# +- 0.0035 - 0.0046 at the reference fit's reduced chi^2 (1.32); before:
# 12 / 4 / 4 / 25 / 15 (2.00 M steps, +- 0.00503). Two seeds per point give
# 10 points for 3 parameters (t(0.975, 7) = 2.36 instead of t(0.975, 2) =
# 4.30 with five) and a run-to-run scatter to check the block errors
# against. The two long I = 0.02 runs go first, one per process.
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
preparation=(0.5 0.5 1 1 1 1 2 2 2 2)
measured=(6 6 14 14 4 4 50 50 36 36)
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
