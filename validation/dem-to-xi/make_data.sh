#!/bin/bash
# The DEM data of the dem-to-xi chain (long; times in the README):
#  1. the mu(I) sweep of bench/fit/run_mu_of_I_sweep.sh (five Lees-Edwards
#     points, two one-thread processes at a time) -> data/mu-of-I/point-K/;
#  2. the annular Couette run of dem-annular.prm (one thread) -> data/annular/.
# Only summary.json, sweep.csv and profile.csv are kept.
#   validation/dem-to-xi/make_data.sh build/bin/granulo WORK_FOLDER
set -euo pipefail
granulo=$(realpath "$1")
work=$2
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
mkdir -p "$work"
nice -n 10 "$repo/bench/fit/run_mu_of_I_sweep.sh" "$granulo" "$work/sweep" 2 &
nice -n 10 "$granulo" dem "$here/dem-annular.prm" --set "Output/Directory=$work/annular" \
  --set "Checkpoint/File=$work/annular.checkpoint" > "$work/annular.log" &
wait
rm -rf "$here/data/mu-of-I" "$here/data/annular"
mkdir -p "$here/data/annular"
for p in "$work"/sweep/point-*; do
  mkdir -p "$here/data/mu-of-I/$(basename "$p")"
  cp "$p/summary.json" "$here/data/mu-of-I/$(basename "$p")/"
done
cp "$work/sweep/sweep.csv" "$here/data/mu-of-I/"
cp "$work/annular/summary.json" "$work/annular/profile.csv" "$here/data/annular/"
