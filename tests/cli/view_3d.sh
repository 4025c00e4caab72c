#!/bin/bash
# Output/3D view: the coarse thesis cell (R 60-120 mm, height 20 mm) written
# revolved about its axis. solution_3d.vtu must hold every 2D cell 32 times
# (one patch per 1/32 turn, 2 x 2 x 2 points each), all its points on the
# cell's annulus (R_in <= distance from the axis <= R_out) at heights 0..H,
# over the whole turn, with the same fields as solution.vtu. Points are read
# from the file itself (deal.II's zlib-compressed base64 blocks).
set -u
granulo=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$granulo" solve "$src/prm/thesis-cell.prm" \
  --set "Discretization/Number of cells=12" --set "Discretization/Number of cells along z=6" \
  --set "Output/3D view=true" --set "Output/Directory=$work/out" > "$work/log" 2>&1 ||
  { cat "$work/log"; echo "FAIL: solve"; exit 1; }
[ -s "$work/out/solution_3d.pvd" ] || { echo "FAIL: no solution_3d.pvd"; exit 1; }
/usr/bin/python3 - "$work/out" <<'PY'
import base64, re, struct, sys, zlib
import numpy as np
out = sys.argv[1]
def read(name):
    text = open(f"{out}/{name}").read()
    n_points, n_cells = map(int, re.search(r'NumberOfPoints="(\d+)" NumberOfCells="(\d+)"', text).groups())
    names = re.findall(r'<DataArray[^>]*Name="([A-Za-z_]+)"', text)
    return text, n_points, n_cells, [n for n in names if n not in ("connectivity", "offsets", "types")]
_, n2, c2, fields2 = read("solution.vtu")
text, n3, c3, fields3 = read("solution_3d.vtu")
cells_2d = c2 // 4            # degree 2: each cell written as 2 x 2 patches
ok = True
def check(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok = ok and cond
check(cells_2d == 72, f"2D cells {cells_2d} == 12 x 6")
check(c3 == 32 * cells_2d, f"3D cells {c3} == 32 x {cells_2d}")
check(n3 == 8 * c3, f"3D points {n3} == 8 x {c3}")
check(fields3 == [f for f in fields2 if f != "refinement_level"], f"fields {fields3}")
block = re.search(r'<Points>\s*<DataArray[^>]*>\s*([^<]+)<', text).group(1).strip()
header = struct.unpack('<4I', base64.b64decode(block[:24]))
p = np.frombuffer(zlib.decompress(base64.b64decode(block[24:])), dtype='<f4').reshape(-1, 3)
check(p.shape[0] == n3 and header[0] == 1, f"{p.shape[0]} points decoded")
# DataOutRotation writes the axis coordinate (z of the (r, z) plane) first
axial, radius = p[:, 0], np.hypot(p[:, 1], p[:, 2])
check(abs(axial.min()) < 1e-7 and abs(axial.max() - 0.02) < 1e-7, f"heights {axial.min()} .. {axial.max()}")
check(abs(radius.min() - 0.06) < 1e-6 and abs(radius.max() - 0.12) < 1e-6, f"radii {radius.min()} .. {radius.max()}")
angle = np.arctan2(p[:, 2], p[:, 1])
sectors = np.unique(np.floor((angle + np.pi) / (2 * np.pi) * 32 + 1e-3).astype(int) % 32)
check(len(sectors) == 32, f"{len(sectors)} of 32 sectors of the turn hold points")
sys.exit(0 if ok else 1)
PY
