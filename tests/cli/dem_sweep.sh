#!/bin/bash
# tools/dem_sweep.py: every point runs with its own values (zipped lists),
# one thread, its own folder, and sweep.csv has one row per point with the
# steady statistics; a folder holding someone else's file is refused.
set -u
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL $*"; exit 1; }
/usr/bin/python3 "$src/tools/dem_sweep.py" "$src/prm/dem-simple-shear.prm" --granulo "$granulo" \
  --vary "Simple shear/Inertial number=0.1,0.3" --vary "Integration/Number of steps=600,400" \
  --set "Particles/Number of particles=200" --set "Output/Progress interval=0" \
  --set "Integration/Preparation strain=0" \
  --set "Simple shear/Box length x=8" --set "Simple shear/Box length z=8" \
  --set "Output/Snapshot interval=0" --set "Checkpoint/Interval=0" --output sweep --jobs 2 \
  > log.txt 2>&1 || fail "sweep: $(cat log.txt)"
[ "$(wc -l < sweep/sweep.csv)" -eq 3 ] || fail "expected 2 rows: $(cat sweep/sweep.csv)"
head -1 sweep/sweep.csv | grep -q "^Simple shear/Inertial number,Integration/Number of steps,.*mu,mu_err.*,folder$" ||
  fail "header: $(head -1 sweep/sweep.csv)"
sed -n 3p sweep/sweep.csv | grep -q "^0.3,400,.*,point-1$" || fail "row 2: $(sed -n 3p sweep/sweep.csv)"
for k in 0 1; do
  grep -q '"threads": 1' sweep/point-$k/summary.json || fail "point $k not on one thread"
done
grep -q '"n_steps": 400' sweep/point-1/summary.json || fail "point 1 did not get its own steps"
touch sweep/notes.txt
if /usr/bin/python3 "$src/tools/dem_sweep.py" "$src/prm/dem-simple-shear.prm" --granulo "$granulo" \
     --vary "Simple shear/Inertial number=0.1" --output sweep > log.txt 2>&1; then
  fail "a folder with a foreign file was accepted"
fi
grep -q "notes.txt" log.txt || fail "refusal does not name the file: $(cat log.txt)"
echo "ok"
