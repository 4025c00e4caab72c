#!/bin/bash
# Bad input must end with a one-line message naming the file and entry,
# a non-zero exit, and no output directory.
set -u
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
base="$src/prm/couette-1d-nonlocal.prm"

expect_error() { # name expected-text args...
  local name=$1 text=$2
  shift 2
  rm -rf out
  "$granulo" "$@" > stdout.txt 2> stderr.txt
  local rc=$?
  local lines
  lines=$(grep -c . stderr.txt)
  if [ $rc -eq 0 ] || [ "$lines" -ne 1 ] || ! grep -q -- "$text" stderr.txt || [ -e out ] ||
     ls -a | grep -q partial; then
    echo "FAIL $name: rc=$rc lines=$lines: $(cat stderr.txt)"
    failures=$((failures + 1))
  else
    echo "ok   $name: $(cat stderr.txt)"
  fi
}

sed 's/set Grain density  = 2450/set Grain densty = 2450/' "$base" > unknown.prm
expect_error "unknown entry" "unknown.prm" solve unknown.prm --set Output/Directory=out
expect_error "non-numeric" "Outer radius" solve "$base" --set "Geometry/Outer radius=abc" --set Output/Directory=out
expect_error "R_out <= R_in" "Geometry/Outer radius" solve "$base" --set "Geometry/Outer radius=0.05" --set Output/Directory=out
expect_error "mu_2 <= mu_s" "Rheology/mu_2" solve "$base" --set "Rheology/mu_2=0.3" --set Output/Directory=out
expect_error "d <= 0" "Material/Grain diameter" solve "$base" --set "Material/Grain diameter=0" --set Output/Directory=out
expect_error "unreadable file" "missing.prm" solve missing.prm
expect_error "unknown override" "Nope" solve "$base" --set "Geometry/Nope=1" --set Output/Directory=out
expect_error "not converged" "did not reach" solve "$base" --set "Nonlinear solver/Maximum iterations=1" --set Output/Directory=out

expect_error "zero fill height" "Geometry/Height" solve "$src/prm/annulus-2d.prm" --set "Geometry/Height=0" --set Output/Directory=out
expect_error "split radius outside" "Geometry/Split radius" solve "$src/prm/split-bottom.prm" --set "Geometry/Split radius=0.2" --set Output/Directory=out
expect_error "split radius at the wall" "Geometry/Split radius" solve "$src/prm/split-bottom.prm" --set "Geometry/Split radius=0.065" --set Output/Directory=out
expect_error "unknown top surface" "Top surface" solve "$src/prm/thesis-cell.prm" --set "Boundary conditions/Top surface=lid" --set Output/Directory=out

echo "$((12 - failures)) passed, $failures failed"
[ $failures -eq 0 ]
