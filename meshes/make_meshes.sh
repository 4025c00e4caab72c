#!/bin/bash
# Regenerate the committed .msh files from their .geo sources (Gmsh 4,
# Debian's gmsh package; format 4.1 ASCII, which deal.II's GridIn reads).
set -euo pipefail
cd "$(dirname "$0")"
for geo in *.geo; do
  gmsh -2 -format msh4 "$geo" -o "${geo%.geo}.msh" > /dev/null
  echo "${geo%.geo}.msh"
done
# the coarse meshes of tests/fem/test_mesh_file.cc (16 x 8 cells, as the
# built-in scenes it compares with)
gmsh -2 -format msh4 -setnumber nr 16 -setnumber nz 8 annulus.geo -o ../tests/fem/meshes/annulus-16x8.msh > /dev/null
gmsh -2 -format msh4 -setnumber n 16 -setnumber nz 8 split-bottom.geo -o ../tests/fem/meshes/split-bottom-16x8.msh > /dev/null
gmsh -2 -format msh4 ../tests/fem/meshes/sloped-bottom.geo -o ../tests/fem/meshes/sloped-bottom.msh > /dev/null
# the bad meshes of tests/cli/mesh_file_bad_input.sh
for geo in ../tests/cli/meshes/*.geo; do
  gmsh -2 -format msh4 "$geo" -o "${geo%.geo}.msh" > /dev/null
done
