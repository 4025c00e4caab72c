#!/bin/bash
# The distributed 2D solver (p4est, Trilinos) on 2 MPI processes, started as
# `mpirun -np 2 granulo solve ...` (granulo execs granulo-fem in place on
# every process), against the serial solver on the same problem. The torques
# on all walls and omega along a profile must agree to the solver tolerance
# (relative 1e-8; both are converged to a scaled residual of 1e-12), so must
# the stress ratios mu and mu_pointwise along it and mu_wall, and the
# output folder must hold every file once (written by process 0, the VTU by
# all through MPI-IO). Cases (second argument):
# - thesis-cell: on a coarse mesh with two adaptive refinement cycles
#   (hanging nodes, distributed refinement); omega at mid-height;
# - split-bottom: the example on a coarse mesh (two rigid regions, so the
#   rigid lift of omega and the 2D start on the distributed mesh); omega
#   along the free surface.
set -u
granulo=$1
src=$2
case=${3:-thesis-cell}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
if [ "$case" = split-bottom ]; then
  prm=$src/prm/split-bottom.prm
  profile=profile.csv
  common=(--set "Discretization/Number of cells=20"
          --set "Discretization/Number of cells along z=10"
          --set "Geometry/Height=0.02"
          --set "Material/Grain diameter=0.001"
          --set "Mesh refinement/Type=fixed")
else
  prm=$src/prm/thesis-cell.prm
  profile=profile_mid_height.csv
  common=(--set "Discretization/Number of cells=12"
          --set "Discretization/Number of cells along z=6"
          --set "Mesh refinement/Type=adaptive"
          --set "Mesh refinement/Refinement cycles=2")
fi
"$granulo" solve "$prm" "${common[@]}" \
  --set Output/Directory=serial > serial.log 2>&1 ||
  { echo "FAIL serial run"; cat serial.log; exit 1; }
# In a -DGRANULO_SANITIZE=ON build, LeakSanitizer must unwind the allocation
# stacks through Open MPI's libraries (built without frame pointers) so that
# the suppressions of tests/sanitizer/lsan.supp, which name them, match;
# ignored by other builds.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0"
mpirun --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -np 2 "$granulo" solve \
  "$prm" "${common[@]}" \
  --set Output/Directory=parallel > parallel.log 2>&1 ||
  { echo "FAIL mpirun -np 2 run"; cat parallel.log; exit 1; }
grep -q "distributed over 2 MPI processes" parallel.log ||
  { echo "FAIL the run was not distributed"; cat parallel.log; exit 1; }
PROFILE=$profile /usr/bin/python3 - <<'PY'
import csv, json, os, sys
s = json.load(open("serial/summary.json"))
p = json.load(open("parallel/summary.json"))
failures = 0
scale = max(abs(v) for v in s["torques"].values())
for wall, T in s["torques"].items():
    d = abs(p["torques"][wall] - T) / scale
    ok = d < 1e-8
    failures += not ok
    print(("ok  " if ok else "FAIL"), f"torque {wall}: serial {T:.12g}, 2 ranks {p['torques'][wall]:.12g}, rel. diff {d:.1e}")
if s["n_dofs"] != p["n_dofs"]:
    failures += 1
    print("FAIL n_dofs", s["n_dofs"], p["n_dofs"])
def field(path, name):
    return {round(float(r["r"]), 12): float(r[name]) for r in csv.DictReader(open(path))}
profile = os.environ["PROFILE"]
# omega, and the stress ratio of the fluidity source (the cell stress ratio)
# and the pointwise one, which the two post-processings compute apart
for name in ["omega", "mu", "mu_pointwise"]:
    a, b = field("serial/" + profile, name), field("parallel/" + profile, name)
    common = sorted(set(a) & set(b))
    worst = max(abs(a[r] - b[r]) for r in common) / max(abs(v) for v in a.values())
    ok = len(common) == len(a) == len(b) and worst < 1e-8
    failures += not ok
    print(("ok  " if ok else "FAIL"), f"{name} along {profile}: {len(common)} of {len(a)} radii, largest difference {worst:.1e} of max |{name}|")
for wall, mu in s["mu_wall"].items():
    d = abs(p["mu_wall"][wall] - mu) / abs(mu)
    ok = d < 1e-8
    failures += not ok
    print(("ok  " if ok else "FAIL"), f"mu_wall {wall}: serial {mu:.12g}, 2 ranks {p['mu_wall'][wall]:.12g}, rel. diff {d:.1e}")
for run in ["serial", "parallel"]:
    vtu = open(os.path.join(run, "solution.vtu"), errors="replace").read()
    for name in ["mu", "mu_pointwise"]:
        if f'Name="{name}"' not in vtu:
            failures += 1
            print("FAIL", run, "solution.vtu has no field", name)
for f in ["parameters.prm", "profile.csv", "profile_bottom.csv", "profile_mid_height.csv", "solution.vtu", "solution.pvd", "summary.json"]:
    if not os.path.getsize(os.path.join("parallel", f)):
        failures += 1
        print("FAIL empty or missing", f)
sys.exit(1 if failures else 0)
PY
