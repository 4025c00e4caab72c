#!/bin/bash
# granulo fit / compare on bad input: one line naming the file and line or
# entry, a non-zero exit, no output directory and no staging folder left.
set -u
source "$(dirname "$0")/expect_error.sh"
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$src/prm/fit-couette-xi.prm" fit.prm
mkdir -p data
good="$src/prm/data/couette-xi-profile.csv"

fit() { # data-file expected-text name [more --set]
  local data=$1 text=$2 name=$3
  shift 3
  expect_error "$name" "$text" fit fit.prm --set "Fit/Data file=$data" --set Output/Directory=out "$@"
}

grep -v '^#' "$good" | sed 's/v_theta_err/v_err/; s/^r,v_theta,/r,v,/' > data/missing.csv
fit data/missing.csv "missing.csv: no column 'v_theta'" "missing column"
grep -v '^#' "$good" | sed '5s/^\([^,]*\),[^,]*,/\1,fast,/' > data/text.csv
fit data/text.csv "text.csv:5: column 'v_theta': 'fast' is not a number" "non-numeric cell"
grep -v '^#' "$good" | awk 'NR==6{l=$0; next} NR==7{print; print l; next} {print}' > data/unsorted.csv
fit data/unsorted.csv "unsorted.csv:7: column 'r': unsorted" "unsorted positions"
grep -v '^#' "$good" | awk 'NR==6{print; print; next} {print}' > data/duplicate.csv
fit data/duplicate.csv "duplicate.csv:7: column 'r': duplicate" "duplicate positions"
grep -v '^#' "$good" | sed '9s/^\([^,]*\),[^,]*,/\1,nan,/' > data/nan.csv
fit data/nan.csv "nan.csv:9: column 'v_theta' is not finite (nan) between rows with values" "NaN"
grep -v '^#' "$good" | sed '2s/^\([^,]*\),[^,]*,/\1,nan,/' > data/nan-first.csv
fit data/nan-first.csv "nan-first.csv:2: column 'v_theta' is not finite (nan) (Fit/Missing values = refuse)" \
  "NaN in the first row, Missing values = refuse" --set "Fit/Missing values=refuse"
printf 'r,v_theta\n0.07,nan\n0.08,nan\n' > data/all-nan.csv
fit data/all-nan.csv "all-nan.csv: no row has a finite r and v_theta" "only missing rows"
grep -v '^#' "$good" | head -2 > data/short.csv
fit data/short.csv "short.csv (1 points, 1 fitted): 1 data points are too few" "too few points"
grep -v '^#' "$good" | sed '20s/^\([^,]*\),\([^,]*\),/\1,-\2,/' > data/sign.csv
fit data/sign.csv "sign.csv:20: v_theta = -.* opposite sign" "velocity sign change"
grep -v '^#' "$good" | sed '3s/^0.0603,/0.13,/' > data/outside.csv
fit data/outside.csv "outside.csv:4: column 'r': unsorted position 0.0606" "position beyond the cell (unsorted)"
printf 'r,v_theta\n0.05,1\n0.07,0.5\n0.08,0.1\n' > data/outside2.csv
fit data/outside2.csv "outside2.csv:2: r = 0.05 lies outside the cell" "position outside the cell"
fit data/none.csv "none.csv: cannot open data file" "missing data file"
fit "$good" "fit.prm: Fit/Parameters: 'Nonlocal amplitud' names no parameter" "unknown parameter" \
  --set "Fit/Parameters=Nonlocal amplitud"
fit "$good" "fit.prm: Fit/Parameters: 'b' names no parameter of the nonlocal jop" "parameter of another law" \
  --set "Fit/Parameters=b" --set "Rheology/Local law=jop"
# a fit that does not converge: its progress log on stderr (a header and one
# line per forward solve, 3 here, each "granulo fit: evaluation N (why): ..."
# with the parameter values), then the one-line message last; no output
rm -rf out
"$granulo" fit fit.prm --set "Fit/Data file=$good" --set Output/Directory=out \
  --set "Fit/Maximum forward solves=3" > stdout.txt 2> stderr.txt
rc=$?
evaluations=$(grep -c '^granulo fit: evaluation [0-9]* ([a-zA-Z0-9 ]*): Nonlocal amplitude = [0-9.e+-]*; .* Newton iterations; misfit .* s$' stderr.txt)
others=$(grep -v '^granulo fit: ' stderr.txt | grep -c .)
if [ $rc -ne 0 ] && [ "$evaluations" -eq 3 ] && [ "$others" -eq 1 ] &&
   [ "$(grep -c '^granulo fit: evaluation 1 (start): Nonlocal amplitude = 0.48; own start; converged' stderr.txt)" -eq 1 ] &&
   tail -n 1 stderr.txt | grep -q "fit.prm: Fit: the profile fit did not converge (evaluation budget exhausted) after 3 forward solves (each on a line of the log above); no output written" &&
   [ ! -e out ] && ! ls -a | grep -q partial; then
  echo "ok   fit not converged: $(tail -n 1 stderr.txt)"
  passed=$((passed + 1))
else
  echo "FAIL fit not converged: rc=$rc, $evaluations evaluation lines, $others other lines:"
  cat stderr.txt
  failures=$((failures + 1))
fi
printf 'I,mu\n0.01,0.4\n0.1,0.45\n' > data/mu.csv
expect_error "local rheology: too few points" "mu.csv (mu(I)): 2 data points are too few" \
  fit fit.prm --set "Fit/Type=local rheology" --set "Fit/Data file=data/mu.csv" \
  --set "Rheology/Local law=jop" --set "Fit/Parameters=" --set Output/Directory=out
expect_error "local rheology: phi without phi column" "needs phi, and" \
  fit fit.prm --set "Fit/Type=local rheology" --set "Fit/Data file=data/mu.csv" \
  --set "Fit/Parameters=mu_s, Maximum packing fraction" --set Output/Directory=out
fit "$good" "fit.prm: Fit/Profile: a 1D scene has one profile" "Fit/Profile of a 2D line in 1D" \
  --set "Fit/Profile=bottom"
# compare reads its data file by its own entries, and its messages name them
expect_error "compare: hole in the data" \
  "nan.csv:9: column 'v_theta' is not finite (nan) between rows with values (a hole in the profile; Compare/Missing values = skip leaves such rows out)" \
  compare "$src/prm/compare-couette.prm" --set "Compare/Data file=$work/data/nan.csv" \
  --set Output/Directory=out
expect_error "compare: Missing values = refuse" \
  "nan-first.csv:2: column 'v_theta' is not finite (nan) (Compare/Missing values = refuse)" \
  compare "$src/prm/compare-couette.prm" --set "Compare/Data file=$work/data/nan-first.csv" \
  --set "Compare/Missing values=refuse" --set Output/Directory=out
expect_error "compare: velocity sign change" "sign.csv:20: .*raise Compare/Velocity floor" \
  compare "$src/prm/compare-couette.prm" --set "Compare/Data file=$work/data/sign.csv" \
  --set Output/Directory=out
# ... and Compare/Missing values = skip leaves the hole out and scores the
# rest: one point fewer than the file without the hole
rm -rf out good-cmp
if "$granulo" compare "$src/prm/compare-couette.prm" --set "Compare/Data file=$work/data/nan.csv" \
     --set "Compare/Missing values=skip" --set Output/Directory=out > stdout.txt 2> stderr.txt &&
   "$granulo" compare "$src/prm/compare-couette.prm" --set "Compare/Data file=$good" \
     --set Output/Directory=good-cmp > /dev/null 2>> stderr.txt &&
   /usr/bin/python3 -c "
import json, sys
points = lambda d: json.load(open(d + '/compare.json'))['data']['points']
sys.exit(not (points('out') == points('good-cmp') - 1 > 100))"; then
  echo "ok   compare: Missing values = skip scores the rows around the hole"
  passed=$((passed + 1))
else
  echo "FAIL compare: Missing values = skip: $(cat stderr.txt)"
  failures=$((failures + 1))
fi
rm -rf out good-cmp

echo "$passed passed, $failures failed"
[ $failures -eq 0 ]
