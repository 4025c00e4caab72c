#!/bin/bash
# The fits of the partial chain on the bundled DEM annular run:
# A (Type = profile), lambda (shear band), xi from the fields (dem fields).
#   validation/dem-to-xi/run.sh build/bin/granulo
set -u
granulo=$(realpath "$1")
cd "$(dirname "$0")"
"$granulo" fit fit-annular.prm --set Output/Directory=output/profile
"$granulo" fit fit-annular.prm --set "Fit/Type=shear band" --set "Fit/Parameters=" \
  --set Output/Directory=output/shear-band
"$granulo" fit fit-annular.prm --set "Fit/Type=dem fields" --set "Fit/Parameters=" \
  --set Output/Directory=output/dem-fields || echo "(dem fields: no fit, see the message above)"
"$granulo" fit fit-annular.prm --set "Fit/Minimum displacement=1" \
  --set Output/Directory=output/profile-moved || echo "(no bin moved a grain diameter)"
cp output/profile/fit.png profile-fit.png
cp output/shear-band/fit.png shear-band-fit.png
