#!/bin/bash
# Benchmarks of granulo fit (process wall time, pinned to one core):
#  1. A from a 200-point Couette profile (made by granulo solve at A = 1 with
#     2 % noise), start A = 0.48, no plot and with the plot;
#  2. mu(I) and phi(I) from the five bundled Lees-Edwards runs.
#   bench/fit/run.sh build/bin/granulo [REPEATS]
set -euo pipefail
granulo=$(realpath "$1")
repeats=${2:-5}
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$repo/validation/synthetic-round-trip/make_data.py" "$granulo" 1.0 0.02 7 \
  "$work/profile.csv" 200
echo "points: $(grep -vc '^#' "$work/profile.csv") (header included)"
time_of() { # label command...
  local label=$1
  shift
  local times=""
  for k in $(seq "$repeats"); do
    rm -rf "$work/out"
    local t0 t1
    t0=$(date +%s.%N)
    taskset -c 0 "$@" --set "Output/Directory=$work/out" > /dev/null
    t1=$(date +%s.%N)
    times="$times $(echo "$t1 - $t0" | bc)"
  done
  local json
  json=$(cat "$work/out/fit.json")
  echo "$label: process wall time [s]:$times; forward solves $(echo "$json" | grep -m1 '"forward_solves"' | tr -dc '0-9'); fit.json wall_time_s $(echo "$json" | grep -m1 '"wall_time_s"' | tr -dc '0-9.')"
}
time_of "xi fit, 200 points, no plot" "$granulo" fit "$repo/prm/fit-couette-xi.prm" \
  --set "Fit/Data file=$work/profile.csv" --set "Fit/Plot=false"
time_of "xi fit, 200 points, with fit.png" "$granulo" fit "$repo/prm/fit-couette-xi.prm" \
  --set "Fit/Data file=$work/profile.csv"
time_of "mu(I) fit, 5 runs, no plot" "$granulo" fit "$repo/prm/fit-mu-of-I.prm" --set "Fit/Plot=false"
time_of "mu(I) fit, 5 runs, with fit.png" "$granulo" fit "$repo/prm/fit-mu-of-I.prm"
uptime
