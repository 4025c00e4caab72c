#!/bin/bash
# Error against the independent reference vs DoFs vs time for the default
# non-local Couette case (mesh grading of the example), degrees 1-4, and
# Newton vs Picard on the default and the creep (1e-5 rad/s) cases.
#   bench/couette-1d/run.sh [build/bin/granulo [convergence.png]]
# The residual histories of the Newton / Picard runs are plotted into the
# second argument (default convergence.png in the current directory).
set -eu
granulo=${1:-build/bin/granulo}
png=${2:-convergence.png}
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prm="$here/prm/couette-1d-nonlocal.prm"
ref="$here/validation/couette-1d/reference/default.csv"

field() { /usr/bin/python3 -c "import json,sys; s=json.load(open('$1/summary.json')); print(s['$2'])"; }

printf "%-6s %-6s %-7s %-6s %-11s %-11s %-12s\n" degree cells n_dofs iters solve_s process_s max_rel_err
for degree in 1 2 3 4; do
  for cells in 60 120 240 480; do
    out="$work/d${degree}c${cells}"
    start=$(date +%s.%N)
    "$granulo" solve "$prm" --set "Discretization/Degree=$degree" \
      --set "Discretization/Number of cells=$cells" \
      --set "Nonlinear solver/Verbose=false" --set "Output/Directory=$out" > /dev/null
    end=$(date +%s.%N)
    err=$(/usr/bin/python3 "$here/validation/couette-1d/plot_comparison.py" "$out" "$ref" \
          --png "$work/x.png" 2>/dev/null | sed -n 's/^max relative error v_theta = \([^ ]*\).*/\1/p')
    printf "%-6s %-6s %-7s %-6s %-11.4f %-11.3f %-12s\n" "$degree" "$cells" \
      "$(field "$out" n_dofs)" "$(field "$out" newton_iterations)" \
      "$(field "$out" wall_time_s)" "$(echo "$end - $start" | bc)" "$err"
  done
done

echo
# Newton vs Picard to a scaled residual of 1e-10 (issue 2), each from the
# stress-level shooting state (the default) and from the plain uniform
# initial guess (Newton then uses its continuation). The baseline of the
# ratio is Picard from the plain initial guess.
printf "%-8s %-8s %-11s %-10s %-13s %-10s %-12s\n" case method start iterations linear_solves solve_s final_residual
for case in default creep; do
  speed=1
  [ $case = creep ] && speed=1e-5
  for method in newton picard; do
    for start in shooting plain; do
      out="$work/$case-$method-$start"
      shooting=true
      [ $start = plain ] && shooting=false
      "$granulo" solve "$prm" --set "Nonlinear solver/Method=$method" \
        --set "Nonlinear solver/Stress level shooting=$shooting" \
        --set "Nonlinear solver/Tolerance=1e-10" \
        --set "Boundary conditions/Inner wall angular velocity=$speed" \
        --set "Nonlinear solver/Maximum iterations=20000" \
        --set "Nonlinear solver/Verbose=false" --set "Output/Directory=$out" > /dev/null
      printf "%-8s %-8s %-11s %-10s %-13s %-10.4f %-12s\n" "$case" "$method" "$start" \
        "$(field "$out" newton_iterations)" "$(field "$out" linear_solves)" \
        "$(field "$out" wall_time_s)" \
        "$(/usr/bin/python3 -c "import json; print('%.2e' % json.load(open('$out/summary.json'))['residual_history'][-1])")"
    done
  done
  t() { field "$work/$case-$1" wall_time_s; }
  /usr/bin/python3 -c "
n, np, p, ps = $(t newton-shooting), $(t newton-plain), $(t picard-plain), $(t picard-shooting)
print('$case: Newton %.1fx faster than the Picard baseline (Picard from the plain guess);'
      ' from a common start: %.1fx (both shooting), %.1fx (both plain)' % (p / n, ps / n, p / np))"
done

/usr/bin/python3 "$here/bench/couette-1d/plot_convergence.py" "$png" \
  "$work"/default-*-* "$work"/creep-*-*
