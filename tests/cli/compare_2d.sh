#!/bin/bash
# granulo compare in 2D (prm/compare-thesis-cell.prm on a coarse 12 x 6
# mesh), checked against numbers it does not make itself:
# - its non-local and local torques and profiles on every line equal those
#   of separate `granulo solve` runs of the same scene (profile.csv,
#   profile_bottom.csv, profile_mid_height.csv, summary.json);
# - the torques on all walls sum to zero (steady state) for both models;
# - the tail figures (where the local model under-predicts by 2x, the
#   geometric-mean ratio) recomputed here from the two solves' files;
# - with the inner cylinder turning too, lambda of thesis Eq. 4.1 on the
#   mid-height line recomputed here by linear least squares in ln v;
# - a data file (the solve's own profile_bottom.csv) scores ~0 on the bottom
#   line and not on the mid-height line; bad input is refused.
set -u
source "$(dirname "$0")/expect_error.sh"
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
coarse=(--set "Discretization/Number of cells=12" --set "Discretization/Number of cells along z=6")
run() { # name command...
  local name=$1
  shift
  if ! "$granulo" "$@" > "$name.log" 2>&1; then
    echo "FAIL $name: $(tail -3 "$name.log")"
    exit 1
  fi
}
run compare compare "$src/prm/compare-thesis-cell.prm" "${coarse[@]}" --set Output/Directory=cmp
run solve-nonlocal solve "$src/prm/thesis-cell.prm" "${coarse[@]}" --set Output/Directory=nl
run solve-local solve "$src/prm/thesis-cell.prm" "${coarse[@]}" --set Rheology/Model=local \
  --set Output/Directory=l
run compare-data compare "$src/prm/compare-thesis-cell.prm" "${coarse[@]}" \
  --set "Compare/Data file=$work/nl/profile_bottom.csv" --set Output/Directory=cmp-bottom
run compare-data-mid compare "$src/prm/compare-thesis-cell.prm" "${coarse[@]}" \
  --set "Compare/Data file=$work/nl/profile_bottom.csv" --set Compare/Profile=mid-height \
  --set Output/Directory=cmp-mid
run compare-inner compare "$src/prm/compare-thesis-cell.prm" "${coarse[@]}" \
  --set "Boundary conditions/Inner wall angular velocity=2" --set Output/Directory=cmp-inner
for f in compare.json compare.csv report.md parameters.prm; do
  [ -s "cmp/$f" ] || { echo "FAIL: cmp/$f missing"; exit 1; }
done
if ! /usr/bin/python3 - <<'PY'
import csv, json, math
j = json.load(open("cmp/compare.json"))
rows = list(csv.DictReader(open("cmp/compare.csv")))
mu_s, R_in, v_wall = 0.3819, 0.06, 2 * 0.06
assert abs(j["v_wall"] - v_wall) < 1e-15, j["v_wall"]
files = {"surface": "profile.csv", "bottom": "profile_bottom.csv", "mid-height": "profile_mid_height.csv"}
for model, folder in (("nonlocal", "nl"), ("local", "l")):
    solve = json.load(open(folder + "/summary.json"))
    assert sorted(solve["torques"]) == sorted(j["torques"][model]), (solve["torques"], j["torques"][model])
    for wall, T in solve["torques"].items():
        assert abs(j["torques"][model][wall] - T) <= 1e-9 * abs(T), (model, wall, T, j["torques"][model][wall])
    # steady state: the torques of all walls balance
    T = list(solve["torques"].values())
    assert abs(sum(T)) < 1e-6 * max(abs(t) for t in T), (model, T)
    for line, name in files.items():
        ref = list(csv.DictReader(open(folder + "/" + name)))
        got = [r for r in rows if r["line"] == line]
        assert len(got) == len(ref) > 20, (model, line, len(got), len(ref))
        for g, s in zip(got, ref):
            assert abs(float(g["r"]) - float(s["r"])) < 1e-12, (line, g["r"], s["r"])
            v = abs(float(s["v_theta"]))
            assert abs(float(g["v_" + model]) - v) <= 1e-9 * v + 1e-15, (model, line, g["r"], g["v_" + model], v)
            assert abs(float(g["mu_" + model]) - float(s["mu"])) <= 1e-9, (model, line, g["r"])
lines = {o["line"]: o for o in j["lines"]}
assert lines["surface"]["at_rest"], "the top plate at rest"
# the tail from the two solves' files
for line, name in (("bottom", "profile_bottom.csv"), ("mid-height", "profile_mid_height.csv")):
    nl = list(csv.DictReader(open("nl/" + name)))
    lo = list(csv.DictReader(open("l/" + name)))
    under, logs = [], []
    for a, b in zip(nl, lo):
        vn, vl, rigid = abs(float(a["v_theta"])), abs(float(b["v_theta"])), float(b["mu"]) < mu_s
        if vn <= 1e-12 * v_wall:
            continue
        if vl < 0.5 * vn:
            under.append(float(a["r"]))
            logs.append(math.log(vn / vl))
    t = lines[line]["tail"]
    assert t["local_under_predicts_by_2x"]["points"] == len(under), (line, t, len(under))
    gm = math.exp(sum(logs) / len(logs))
    assert abs(t["v_nonlocal_over_v_local"]["geometric_mean"] / gm - 1) < 1e-9, (line, t, gm)
# at mid-height the local model is rigid everywhere inside (only
# regularisation creep: below 1e-4 v_wall) while the non-local model flows
mid = lines["mid-height"]
assert mid["tail"]["local_rigid"]["points"] == mid["points"] - 2, mid["tail"]["local_rigid"]
assert mid["v_max_over_v_wall"]["local"] < 1e-4 < 0.1 < mid["v_max_over_v_wall"]["nonlocal"], mid
assert mid["tail"]["v_nonlocal_over_v_local"]["geometric_mean"] > 1e3, mid["tail"]
# the bottom line is not an exponential from the inner cylinder (it rises)
assert not lines["bottom"]["lambda"]["nonlocal"]["holds_beyond_first_point"], lines["bottom"]["lambda"]
# inner cylinder turning: Eq. 4.1's lambda on the mid-height line by
# least squares of ln(v/v_wall) = -(r - R_in)/lambda over v >= 1e-3 v_wall
k = json.load(open("cmp-inner/compare.json"))
assert k["drive"]["wall"] == "inner", k["drive"]
rows = [r for r in csv.DictReader(open("cmp-inner/compare.csv")) if r["line"] == "mid-height"]
for model in ("nonlocal", "local"):
    pts = [(float(r["r"]) - R_in, math.log(float(r["v_" + model]) / v_wall)) for r in rows
           if float(r["v_" + model]) >= 1e-3 * v_wall and not (model == "local" and int(r["local_rigid"]))]
    lam = -sum(x * x for x, _ in pts) / sum(x * y for x, y in pts)
    got = {o["line"]: o for o in k["lines"]}["mid-height"]["lambda"][model]
    assert got["points"] == len(pts), (model, got, len(pts))
    assert abs(got["lambda"] / lam - 1) < 1e-6, (model, got["lambda"], lam)
    print(model, "mid-height lambda, inner cylinder turning:", got["lambda"], "recomputed", lam)
# a rigid plug turning with a moving wall is not under-predicted (regression:
# compare counted every rigid point as under-predicted, true only of plugs at
# rest): with the inner cylinder turning, the local model's grains next to it
# on the bottom line turn with it and the plate
for line in ("mid-height", "bottom"):
    rows = [r for r in csv.DictReader(open("cmp-inner/compare.csv")) if r["line"] == line]
    under = [r for r in rows if float(r["v_nonlocal"]) > 1e-12 * v_wall and
             float(r["v_local"]) < 0.5 * float(r["v_nonlocal"])]
    plug = [r for r in rows if int(r["local_rigid"]) and float(r["v_local"]) >= 0.5 * float(r["v_nonlocal"])]
    t = {o["line"]: o for o in k["lines"]}[line]["tail"]
    got = t["local_under_predicts_by_2x"]["points"] if t["local_under_predicts_by_2x"] else 0
    assert got == len(under), (line, got, len(under))
    if line == "bottom":
        assert len(plug) >= 5, len(plug)
        assert t["local_rigid"]["points"] == len(plug), (t["local_rigid"], len(plug))
# a data file: the non-local solve's bottom profile, on the right and the wrong line
a = json.load(open("cmp-bottom/compare.json"))["data"]
b = json.load(open("cmp-mid/compare.json"))["data"]
assert a["line"] == "bottom" and b["line"] == "mid-height", (a, b)
assert a["rms_ln_misfit"]["nonlocal"] < 1e-6 < 0.1 < a["rms_ln_misfit"]["local"], a
assert b["rms_ln_misfit"]["nonlocal"] > 0.5, b
print("ok: compare 2D = granulo solve (torques, profiles on 3 lines), torque balance, tail, lambda, data")
PY
then
  exit 1
fi
grep -q "## Line mid-height" cmp/report.md || { echo "FAIL: report.md has no mid-height line"; exit 1; }
# bad input
expect_error "compare: Compare/Profile in 1D" "Compare/Profile: a 1D scene has one profile" \
  compare "$src/prm/compare-couette.prm" --set Compare/Profile=bottom --set Output/Directory=out
expect_error "compare 2D: distributed mesh" "Parallel/Distributed mesh: granulo compare runs" \
  compare "$src/prm/compare-thesis-cell.prm" "${coarse[@]}" --set "Parallel/Distributed mesh=always" \
  --set Output/Directory=out
expect_error "compare 2D: no wall turns" "there is no flow to compare" \
  compare "$src/prm/compare-thesis-cell.prm" "${coarse[@]}" \
  --set "Boundary conditions/Bottom angular velocity=0" --set Output/Directory=out
echo "$passed passed, $failures failed"
[ "$failures" -eq 0 ]
