#!/bin/bash
# granulo fit writes the contract's files, and its parameters.prm is a
# valid `granulo solve` file with the fitted value set.
set -eu
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$granulo" fit "$src/prm/fit-couette-xi.prm" --set Output/Directory=fit --set Fit/Plot=false > /dev/null
for f in fit.json fit.csv fit_curve.csv parameters.prm; do
  [ -s "fit/$f" ] || { echo "FAIL: fit/$f missing"; exit 1; }
done
/usr/bin/python3 - <<'PY'
import json
j = json.load(open("fit/fit.json"))
for k in ("converged", "parameters", "misfit", "n_points", "forward_solves", "wall_time_s"):
    assert k in j, k
p = j["parameters"]["Nonlocal amplitude"]
assert j["converged"] and p["ci95"][0] <= 0.8 <= p["ci95"][1], p
assert j["n_points"] == 198, j["n_points"]
PY
grep -q "set Nonlocal amplitude *= 0.800" fit/parameters.prm || { echo "FAIL: fitted A not in parameters.prm"; exit 1; }
if grep -q "subsection Fit" fit/parameters.prm; then echo "FAIL: Fit subsection in parameters.prm"; exit 1; fi
"$granulo" solve fit/parameters.prm --set Output/Directory=solve --set "Nonlinear solver/Verbose=false" > /dev/null
/usr/bin/python3 - <<'PY'
import json
fit = json.load(open("fit/fit.json"))["torques_at_fit"]["inner"]
solve = json.load(open("solve/summary.json"))["torques"]["inner"]
assert abs(fit / solve - 1) < 1e-9, (fit, solve)
PY
# compare: statics (T = 2 pi R_in^2 mu_w P per unit height) for both models,
# the bundled profile (made at A = 0.8) matches the non-local model, and the
# local model's band is the narrower
"$granulo" compare "$src/prm/compare-couette.prm" --set Output/Directory=cmp > /dev/null
for f in compare.json compare.csv report.md parameters.prm; do
  [ -s "cmp/$f" ] || { echo "FAIL: cmp/$f missing"; exit 1; }
done
/usr/bin/python3 - <<'PY'
import json, math
j = json.load(open("cmp/compare.json"))
for m in ("nonlocal", "local"):
    T = j["torques"][m]["inner"]
    expected = 2 * math.pi * 0.06 ** 2 * j["mu_wall"][m] * 1e4
    assert abs(T / expected - 1) < 1e-6, (m, T, expected)
assert j["data"]["rms_ln_misfit"]["nonlocal"] < 0.05, j["data"]
assert j["data"]["rms_ln_misfit"]["local"] > 1, j["data"]
assert j["lambda"]["local"]["lambda"] < j["lambda"]["nonlocal"]["lambda"], j["lambda"]
assert abs(j["local_yield_radius"] - 0.06 * math.sqrt(j["mu_wall"]["local"] / 0.3819)) < 1e-12
PY
echo "ok: fit outputs, granulo solve of its parameters.prm gives the fit's torque, compare report"
