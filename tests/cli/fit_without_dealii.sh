#!/bin/bash
# Local-rheology fits run in the granulo executable itself, without deal.II:
# they work with granulo-fem out of reach, give granulo-fem's numbers and
# files, and their parameters.prm is a `granulo solve` file with the fitted
# values. Fits of other types, and files that set entries of other
# subsections, still go to granulo-fem; bad input gets granulo-fem's message.
set -eu
granulo=$(realpath "$1")
src=$(realpath "$2")
fem=$(dirname "$(dirname "$granulo")")/libexec/granulo-fem
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
# granulo alone: no ../libexec/granulo-fem next to it
mkdir bin
cp "$granulo" bin/granulo
fail() { echo "FAIL: $*"; exit 1; }

bin/granulo fit "$src/prm/fit-mu-of-I.prm" --set Output/Directory=light --set Fit/Plot=false > light.log \
  || fail "local rheology fit without granulo-fem: $(cat light.log)"
"$fem" fit "$src/prm/fit-mu-of-I.prm" --set Output/Directory=fem --set Fit/Plot=false > fem.log
for f in fit.csv fit_curve.csv table.csv table.json; do
  cmp -s light/$f fem/$f || fail "$f differs between granulo and granulo-fem"
done
/usr/bin/python3 - <<'PY'
import json, re
light = json.load(open("light/fit.json"))
fem = json.load(open("fem/fit.json"))
assert light["converged"] and fem["converged"]
assert light["parameters"].keys() == fem["parameters"].keys()
for name, p in fem["parameters"].items():
    q = light["parameters"][name]
    assert q["value"] == p["value"] and q["ci95"] == p["ci95"], (name, p, q)
assert light["misfit"] == fem["misfit"] and light["n_points"] == fem["n_points"]

def entries(file):
    """(section path, entry) -> value of a parameter file."""
    out, path = {}, []
    for line in open(file):
        line = line.split("#")[0].strip()
        if line.startswith("subsection "):
            path.append(line[len("subsection "):])
        elif line == "end":
            path.pop()
        elif line.startswith("set "):
            k, v = line[4:].split("=", 1)
            out[("/".join(path), k.strip())] = v.strip()
    return out
l, f = entries("light/parameters.prm"), entries("fem/parameters.prm")
assert ("Fit", "Type") not in l, "Fit subsection in parameters.prm"
for k, v in l.items():
    if k == ("Output", "Directory"):
        continue  # each run its own
    assert f.get(k) == v, (k, v, f.get(k))
fitted = float(l[("Rheology", "mu_s")])
assert abs(fitted - fem["parameters"]["mu_s"]["value"]) < 1e-8, fitted
PY
# the light parameters.prm is read by granulo solve as it stands
"$granulo" solve light/parameters.prm --set Output/Directory=solve \
  --set "Nonlinear solver/Verbose=false" > solve.log || fail "granulo solve light/parameters.prm: $(tail -1 solve.log)"

# what needs granulo-fem still goes there
if bin/granulo fit "$src/prm/fit-couette-xi.prm" --set Output/Directory=xi 2> xi.err > /dev/null; then
  fail "a profile fit ran without granulo-fem"
fi
grep -q "granulo-fem" xi.err || fail "profile fit without granulo-fem: $(cat xi.err)"
if bin/granulo fit "$src/prm/fit-mu-of-I.prm" --set "Geometry/Inner radius=0.05" \
     --set Output/Directory=geo 2> geo.err > /dev/null; then
  fail "a file with a Geometry entry did not go to granulo-fem"
fi
grep -q "granulo-fem" geo.err || fail "Geometry entry: $(cat geo.err)"
"$granulo" fit "$src/prm/fit-mu-of-I.prm" --set "Geometry/Inner radius=0.05" \
  --set Output/Directory=geo --set Fit/Plot=false > /dev/null

# bad input: the same one-line message and exit status from both
printf 'I,mu\n0.01,0.4\n0.1,0.45\n' > two.csv
same_refusal() { # overrides...
  set +e
  "$granulo" fit "$src/prm/fit-mu-of-I.prm" "$@" --set Output/Directory=bad > /dev/null 2> light.err
  local light_status=$?
  "$fem" fit "$src/prm/fit-mu-of-I.prm" "$@" --set Output/Directory=bad > /dev/null 2> fem.err
  local fem_status=$?
  set -e
  [ "$light_status" -ne 0 ] || fail "$*: exit 0"
  [ "$light_status" -eq "$fem_status" ] || fail "$*: exit $light_status vs $fem_status"
  cmp -s light.err fem.err || fail "$*: '$(cat light.err)' vs '$(cat fem.err)'"
  [ "$(wc -l < light.err)" -eq 1 ] || fail "$*: not one line: $(cat light.err)"
  [ ! -e bad ] || fail "$*: output written"
}
same_refusal --set "Fit/Data_file=none"                   # unknown entry
same_refusal --set "Fit/Data file=$work/two.csv"          # too few points for 3 + 2 parameters
same_refusal --set "Rheology/mu_2=0.1"                    # mu_2 below mu_s
same_refusal --set "Fit/Data file=$work/missing.csv"      # no such file
echo "fit without deal.II: ok"
