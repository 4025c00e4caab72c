#!/bin/bash
# Install the Debian 12 packages granulo needs, build it in Release, and run
# the bundled example (non-local annular Couette cell).
#   ./setup.sh            (as root, or with sudo available)
set -euo pipefail
cd "$(dirname "$0")"

packages="cmake g++ make libdeal.ii-dev libgtest-dev googletest nlohmann-json3-dev
          libeigen3-dev libboost-dev ccache bc python3-numpy python3-scipy python3-matplotlib
          openmpi-bin"
missing=""
for p in $packages; do
  dpkg -s "$p" > /dev/null 2>&1 || missing="$missing $p"
done
if [ -n "$missing" ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y $missing
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

build/bin/granulo solve prm/couette-1d-nonlocal.prm
