#!/usr/bin/python3
"""The variants of run.sh, one name each, parsed in one place (run.sh,
plot.py and trends.py use this file).

A name is an optional drive prefix followed by tokens joined with '-':
  with-bottom    the inner cylinder turns with the bottom (else stationary)
  one-plate      the one-piece top plate (history runs: plot.py only)
  seedN          Particles/Random seed = N
  drX            d_L/d_S = X (d_S = 2 mm stays; d_L = 2 mm * X)
  pY             confining pressure Y kPa on each top ring (default 10)
  roZ            outer cylinder at Z mm (sphere centres; default 35)
  playX          Annular/Top ring play = X small diameters (default 0.5;
                 play100: free rings, as before the play existed)
e.g. with-bottom-p25, with-bottom-dr1.25, with-bottom-dr2-ro36.5, seed3.

The cell keeps the reduced cell's fill height (13.7 mm at phi = 0.6): the
number of spheres is 3,000 scaled by the annulus area between the cylinder
surfaces and by the mean solid volume per sphere of the size ratio (equal
solid volumes of the two species), so that a size ratio changes the grains
but not the cell. At equal solid volumes the number-mean diameter hardly
depends on the ratio (2.17, 2.23, 2.22 mm at 1.25, 1.5, 2.0), so the gap
stays 5.8-6.0 mean diameters in the 20-35 mm cell.

usage: variant.py NAME   prints the bash assignments run.sh evaluates
       (n_particles, outer_radius, extra=(--set ...)), or fails on a name
       it does not know."""
import re
import shlex
import sys

D_S = 0.002          # m, small diameter (thesis Table 3.1)
R_IN = 0.020         # m, inner cylinder sphere centres
BASE_RATIO = 1.5     # prm/dem-thesis-bottom.prm: d_L = 3 mm
BASE_N = 3000        # spheres of the reduced cell at the base ratio
BASE_R_OUT = 0.035   # m

# Thesis Table 4.1: lambda [mm] +- error, keyed by (P [kPa], d_L/d_S).
THESIS = {(10, 1.25): (8.2, 0.6), (10, 1.5): (10.1, 0.8), (10, 2.0): (13.4, 1.1),
          (25, 1.25): (6.5, 0.5), (25, 1.5): (7.8, 0.6), (25, 2.0): (9.9, 0.8),
          (50, 1.25): (5.1, 0.4), (50, 1.5): (5.9, 0.5), (50, 2.0): (7.2, 0.6)}


def parse(name):
    v = dict(name=name, with_bottom=False, one_plate=False, seed=None, ratio=BASE_RATIO,
             p_kpa=10.0, r_out=BASE_R_OUT, play=None)
    rest = name
    for prefix, key in (("one-plate", "one_plate"), ("with-bottom", "with_bottom")):
        if rest == prefix or rest.startswith(prefix + "-"):
            v[key] = True
            rest = rest[len(prefix):].lstrip("-")
    seen = set()
    for tok in filter(None, rest.split("-")):
        m = re.fullmatch(r"(seed|dr|play|p|ro)([0-9]+(?:\.[0-9]+)?)", tok)
        if not m or m.group(1) in seen:
            raise ValueError("variant '%s': token '%s' is none of seedN, drX, pY, roZ, playX "
                             "(or repeats one)" % (name, tok))
        kind, x = m.group(1), float(m.group(2))
        seen.add(kind)
        if kind == "seed":
            v["seed"] = int(m.group(2))
        elif kind == "dr":
            if not x > 1:
                raise ValueError("variant '%s': d_L/d_S must exceed 1" % name)
            v["ratio"] = x
        elif kind == "p":
            v["p_kpa"] = x
        elif kind == "play":
            v["play"] = x
        else:
            v["r_out"] = x * 1e-3
    v["d_large"] = D_S * v["ratio"]
    if not v["r_out"] > R_IN + 4 * v["d_large"]:
        raise ValueError("variant '%s': granulo needs the outer cylinder beyond R_in + 4 d_L = "
                         "%.1f mm; add -roZ with Z > %.1f" % (name, 1e3 * (R_IN + 4 * v["d_large"]),
                                                             1e3 * (R_IN + 4 * v["d_large"])))
    v["n_particles"] = n_particles(v["ratio"], v["r_out"])
    v["thesis"] = THESIS.get((round(v["p_kpa"], 6), round(v["ratio"], 6)))
    return v


def mean_volume_factor(ratio):
    """<d^3> / d_S^3 at equal solid volumes of the two species."""
    return 2.0 / (1.0 + ratio ** -3)


def n_particles(ratio, r_out):
    """Spheres that fill the reduced cell's height at phi = 0.6."""
    def area(ro):
        a, b = R_IN + 0.5 * D_S, ro - 0.5 * D_S
        return b * b - a * a
    return int(round(BASE_N * area(r_out) / area(BASE_R_OUT)
                     * mean_volume_factor(BASE_RATIO) / mean_volume_factor(ratio)))


def describe(v):
    s = "P = %g kPa, $d_L/d_S$ = %g, R = %g-%g mm, %d spheres" % (
        v["p_kpa"], v["ratio"], 1e3 * R_IN, 1e3 * v["r_out"], v["n_particles"])
    if v["seed"] is not None:
        s += ", seed %d" % v["seed"]
    if v["play"] is not None:
        s += ", ring play %g $d_S$" % v["play"]
    return s


def shell(v):
    if v["one_plate"]:
        raise ValueError("variant '%s': the one-piece plate runs are history (README.md: "
                         "their --set lines)" % v["name"])
    extra = []
    if v["with_bottom"]:
        extra += ["--set", "Annular/Inner cylinder=with-bottom"]
    if v["seed"] is not None:
        extra += ["--set", "Particles/Random seed=%d" % v["seed"]]
    if v["ratio"] != BASE_RATIO:
        extra += ["--set", "Particles/Large diameter=%.6g" % v["d_large"]]
    if v["p_kpa"] != 10.0:
        extra += ["--set", "Loading/Confining pressure=%.6g" % (1e3 * v["p_kpa"])]
    if v["play"] is not None:
        extra += ["--set", "Annular/Top ring play=%.6g" % v["play"]]
    lines = ["n_particles=%d" % v["n_particles"],
             "outer_radius=%s" % ("%.6g" % v["r_out"]),
             "fit_outer_radius=%s" % ("%.6g" % (v["r_out"] - 0.5 * D_S)),
             "pressure=%s" % ("%.6g" % (1e3 * v["p_kpa"])),
             "extra=(%s)" % " ".join(shlex.quote(x) for x in extra)]
    return "\n".join(lines)


if __name__ == "__main__":
    try:
        print(shell(parse(sys.argv[1] if len(sys.argv) > 1 else "")))
    except ValueError as e:
        print("run.sh: %s" % e, file=sys.stderr)
        sys.exit(1)
