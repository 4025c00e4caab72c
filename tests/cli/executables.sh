#!/bin/bash
# The granulo executable starts without deal.II (the DEM runs in it), hands
# the finite-element commands to granulo-fem, and resolves relative input
# files of a parameter file against the folder of that file.
set -u
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
failures=0
check() { # name command...
  local name=$1
  shift
  if "$@" > out.txt 2> err.txt; then
    echo "ok   $name"
  else
    echo "FAIL $name: $(head -c 600 out.txt err.txt)"
    failures=$((failures + 1))
  fi
}

check "granulo links no deal.II" bash -c "! ldd '$granulo' | grep -q 'deal\.ii\|trilinos\|petsc'"
check "--help lists both kinds of command" bash -c \
  "'$granulo' --help | grep -q '^  solve' && '$granulo' --help | grep -q '^  dem'"
check "--print-parameters solve (deal.II, via granulo-fem)" bash -c \
  "'$granulo' --print-parameters solve | grep -q '^subsection Rheology'"
check "--print-parameters dem (documented)" bash -c \
  "'$granulo' --print-parameters dem | grep -q '# k_n in N/m (thesis: 1e5). \[a number >= 0\]'"

# A DEM case in its own folder, run from elsewhere: its data file is named
# relative to the parameter file.
mkdir -p case/data
cp "$src/tests/dem/data/four_spheres.data" case/data/
cat > case/four.prm <<'PRM'
set Scene = lammps-data
subsection LAMMPS
  set Data file = data/four_spheres.data
  set Periodic  = false, false, false
end
subsection Integration
  set Number of steps = 10
  set Threads = 1
end
subsection Output
  set Directory = four-out
  set Progress interval = 0
end
PRM
check "dem: relative data file resolves against the parameter file" \
  "$granulo" dem case/four.prm
check "dem: output folder relative to the working folder" test -f four-out/summary.json
check "dem: the echo names the data file by an absolute path" \
  grep -q "set Data file = $work/case/data/four_spheres.data" four-out/parameters.prm
# Given with --set, a relative file is relative to the working folder.
check "dem: --set file relative to the working folder" \
  "$granulo" dem case/four.prm --set "LAMMPS/Data file=case/data/four_spheres.data" \
  --set Output/Directory=o2
# The same rule for the finite-element commands (Geometry/Mesh file).
sed 's/^set Dimension *=.*/set Dimension = 2/' "$src/prm/couette-1d-nonlocal.prm" > case/mesh.prm
printf 'subsection Geometry\n  set Type = mesh file\n  set Mesh file = meshes/none.msh\nend\n' >> case/mesh.prm
check "solve: relative mesh file resolves against the parameter file" bash -c \
  "'$granulo' solve case/mesh.prm --set Output/Directory=o3 2>&1 | grep -q \"cannot read 'case/meshes/none.msh'\""

echo "$((9 - failures)) passed, $failures failed"
[ $failures -eq 0 ]
