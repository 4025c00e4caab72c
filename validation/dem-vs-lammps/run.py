#!/usr/bin/python3
"""mu(I) and phi(I) of the thesis material: LAMMPS against granulo.

For each packing fraction phi: LAMMPS (`lmp`, in.shear) shears the
material at constant volume and shear rate gamma_dot and measures the
stress; granulo then shears the same material (prm/dem-simple-shear.prm:
Lees-Edwards, the servo holding the mean pressure) at the gamma_dot and
P = -tr(sigma)/3 that LAMMPS measured, and measures phi and mu. Both report
mu = |sigma_xy| / P and I = gamma_dot d / sqrt(P / rho_p) (d the number-mean
diameter), averaged over the second part of the run, with block errors.
Writes results.csv (one row per phi and code); plot.py makes the figure.

usage: validation/dem-vs-lammps/run.py [--build build] [--phi 0.55,0.565,0.58]
          [--strain 10] [--jobs 2] [--pairs hooke-history|granular-no-tension]
          [--reuse-lammps --work DIR | --lammps-from results-PAIRS.csv]
          [--granulo-strain S] [--granulo-average-from F] [--granulo-bins 10] [--output CSV]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import tempfile
import time

import numpy as np

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))

ap = argparse.ArgumentParser()
ap.add_argument("--build", default=os.path.join(root, "build"))
ap.add_argument("--phi", default="0.55,0.565,0.58")
ap.add_argument("--strain", type=float, default=10.0, help="strain units sheared")
ap.add_argument("--average-from", type=float, default=0.4, help="fraction of the shear run discarded")
ap.add_argument("--jobs", type=int, default=2, help="concurrent one-core runs")
ap.add_argument("--work", default=None, help="keep the runs in this folder")
ap.add_argument("--pairs", default="hooke-history", choices=["hooke-history", "granular-no-tension"],
                help="LAMMPS contact law (pairs-*.lmp)")
ap.add_argument("--reuse-lammps", action="store_true",
                help="keep the LAMMPS runs already in --work (rerun granulo only)")
ap.add_argument("--granulo-strain", type=float, default=None,
                help="strain units of the granulo runs (default: --strain)")
ap.add_argument("--granulo-average-from", type=float, default=None,
                help="fraction of the granulo run discarded (default: --average-from)")
ap.add_argument("--lammps-from", default=None,
                help="take the LAMMPS rows (P, gamma_dot, ...) of this results CSV instead of "
                     "running or reading LAMMPS (rerun granulo only)")
ap.add_argument("--granulo-bins", type=int, default=10, help="bins of the granulo profiles")
ap.add_argument("--output", default=None, help="results CSV (default: results-PAIRS[-granulo-rerun].csv)")
args = ap.parse_args()

# The material (prm/dem-simple-shear.prm): 2,000 spheres, d_S = 2 mm,
# d_L = 3 mm in equal solid volumes (granulo's rounding of the number of
# large spheres), rho_p = 2500, k_n = 1e5 N/m, k_t = 2/7 k_n, mu_p = 0.5,
# e = 0.7, gamma_t = gamma_n / 2, dt = 1e-6 s, box 8 x Ly x 8 mean diameters.
N, dS, dL, rho, kn, mu_p, e, dt = 2000, 0.002, 0.003, 2500.0, 1e5, 0.5, 0.7, 1e-6
nl_frac = (0.5 / dL**3) / (0.5 / dL**3 + 0.5 / dS**3)
NL = int(round(N * nl_frac))
NS = N - NL
d_mean = (NL * dL + NS * dS) / N
Lx = Lz = 8 * d_mean
V_solid = math.pi / 6 * (NL * dL**3 + NS * dS**3)
mS, mL = rho * math.pi / 6 * dS**3, rho * math.pi / 6 * dL**3


def damping_rate(m1, m2):
    """LAMMPS gamma_n (1/s, force m_eff gamma_n v_n) for restitution e."""
    m_eff = m1 * m2 / (m1 + m2)
    l = math.log(e)
    return 2 * math.sqrt(kn / m_eff) * (-l) / math.sqrt(math.pi**2 + l * l)


def expected_I(phi):
    """Rough I(phi) of this material at 10 kPa (validation/dem-mu-of-I),
    only to choose a shear rate that gives P of order 10 kPa."""
    return float(np.interp(phi, [0.5457, 0.5808, 0.5950, 0.5992], [0.3, 0.1, 0.03, 0.01]))


def block_stats(x, n_blocks=10):
    """Mean and standard error of the mean of n_blocks block means."""
    blocks = np.array([b.mean() for b in np.array_split(np.asarray(x), n_blocks)])
    return blocks.mean(), blocks.std(ddof=1) / math.sqrt(n_blocks), blocks


work = args.work or tempfile.mkdtemp(prefix="granulo-vs-lammps-")
os.makedirs(work, exist_ok=True)
phis = [float(p) for p in args.phi.split(",")]


def write_packing(filename, Ly0, seed):
    """Random sequential insertion of the NL large and NS small spheres
    (large first, no overlaps) in the Lx x Ly0 x Lz box; a LAMMPS data
    file (atom_style sphere: id type diameter density x y z) with a
    triclinic box of zero tilt."""
    rng = np.random.default_rng(seed)
    size = np.array([Lx, Ly0, Lz])
    cell = dL
    ncell = np.maximum((size / cell).astype(int), 1)
    grid = {}
    atoms = []
    for typ, d, count in ((2, dL, NL), (1, dS, NS)):
        for _ in range(count):
            for attempt in range(100000):
                x = rng.random(3) * size
                c = (x / size * ncell).astype(int) % ncell
                ok = True
                for off in np.ndindex(3, 3, 3):
                    for j in grid.get(tuple((c + np.array(off) - 1) % ncell), ()):
                        dx = x - atoms[j][2]
                        dx -= size * np.round(dx / size)
                        if dx @ dx < (0.5 * (d + atoms[j][1]))**2:
                            ok = False
                            break
                    if not ok:
                        break
                if ok:
                    grid.setdefault(tuple(c), []).append(len(atoms))
                    atoms.append((typ, d, x))
                    break
            else:
                raise SystemExit("could not insert sphere %d" % len(atoms))
    with open(filename, "w") as f:
        f.write("thesis material, loose random packing\n\n%d atoms\n2 atom types\n\n" % len(atoms))
        f.write("0 %r xlo xhi\n0 %r ylo yhi\n0 %r zlo zhi\n0 0 0 xy xz yz\n\nAtoms # sphere\n\n" % (Lx, Ly0, Lz))
        for k, (typ, d, x) in enumerate(atoms):
            f.write("%d %d %r %r %r %r %r\n" % (k + 1, typ, d, rho, x[0], x[1], x[2]))


def lammps_command(phi):
    rate = expected_I(phi) * math.sqrt(1e4 / rho) / d_mean
    Ly = V_solid / (phi * Lx * Lz)
    Ly0 = V_solid / (0.2 * Lx * Lz)
    nshear = 100 * int(args.strain / rate / dt / 100)
    folder = os.path.join(work, "lammps-%s-%g" % (args.pairs, phi))
    os.makedirs(folder, exist_ok=True)
    if not args.reuse_lammps:
        write_packing(os.path.join(folder, "packing.data"), Ly0, seed=4242)
    var = dict(pairs=os.path.join(here, "pairs-%s.lmp" % args.pairs), Ly=Ly, rate=rate,
               nprofile=int((1 - args.average_from) * nshear / 100),
               gn11=damping_rate(mS, mS), gn12=damping_rate(mS, mL), gn22=damping_rate(mL, mL),
               mu=mu_p, kn=kn, dt=dt, skin=0.1 * dL, ncompress=20000, nrelax=10000,
               nshear=nshear, every=max(100, nshear // 2000))
    cmd = ["lmp", "-in", os.path.join(here, "in.shear"), "-log", "log.lammps", "-screen", "none"]
    for k, v in var.items():
        cmd += ["-var", k, repr(v) if isinstance(v, float) else str(v)]
    return cmd, folder, rate


def lammps_result(phi, folder, rate):
    data = np.loadtxt(os.path.join(folder, "stress.txt"))
    data = data[int(args.average_from * len(data)):]
    pxx, pyy, pzz, pxy = data[:, 1], data[:, 2], data[:, 3], data[:, 4]
    P_series = (pxx + pyy + pzz) / 3
    P, P_err, P_blocks = block_stats(P_series)
    tau_blocks = block_stats(np.abs(pxy))[2]
    mu_blocks = tau_blocks / P_blocks
    I_blocks = rate * d_mean / np.sqrt(P_blocks / rho)
    se = lambda b: b.std(ddof=1) / math.sqrt(len(b))
    profile = np.loadtxt(os.path.join(folder, "profile.txt"), skiprows=4)
    Ly = V_solid / (phi * Lx * Lz)
    shear_rates = np.diff(profile[:, 3]) / (np.diff(profile[:, 1]) * Ly)  # bins at reduced y
    return dict(code="lammps-" + args.pairs, phi_set=phi, phi=phi, phi_err=0.0, gamma_dot=rate,
                P=P, P_err=P_err, mu=mu_blocks.mean(), mu_err=se(mu_blocks),
                I=I_blocks.mean(), I_err=se(I_blocks),
                N2_over_P=np.mean((pyy - pzz) / P_series), sigma_yy=np.mean(pyy),
                bin_rate_min=shear_rates.min() / rate, bin_rate_max=shear_rates.max() / rate)


def granulo_command(phi, lammps):
    rate, P = lammps["gamma_dot"], lammps["P"]
    steps = int((args.granulo_strain or args.strain) / rate / dt)
    out = os.path.join(work, "granulo-%s-%g" % (args.pairs, phi))
    cmd = [os.path.join(args.build, "bin", "granulo"), "dem", os.path.join(root, "prm", "dem-simple-shear.prm"),
           "--set", "Simple shear/Control=shear-rate", "--set", "Simple shear/Shear rate=%r" % rate,
           "--set", "Loading/Confining pressure=%r" % P,
           "--set", "Integration/Number of steps=%d" % steps, "--set", "Integration/Threads=1",
           "--set", "Output/Averaging start=%g" % (args.granulo_average_from or args.average_from),
           "--set", "Output/Sample interval=%d" % max(100, steps // 2000),
           "--set", "Output/Time series interval=%d" % max(100, steps // 2000),
           "--set", "Output/Snapshot interval=0", "--set", "Checkpoint/Interval=0",
           "--set", "Output/Progress interval=0", "--set", "Output/Directory=" + out,
           # The LAMMPS box: 8 x L_y x 8 mean diameters (L_y about 31 d at phi = 0.55).
           "--set", "Simple shear/Box length x=8", "--set", "Simple shear/Box length z=8",
           "--set", "Output/Number of bins=%d" % args.granulo_bins]
    return cmd, out


def granulo_result(phi, out, lammps):
    s = json.load(open(os.path.join(out, "summary.json")))["steady"]
    bins = list(csv.DictReader(open(os.path.join(out, "profile.csv"))))
    rates = [float(b["gamma_dot"]) / lammps["gamma_dot"] for b in bins]
    return dict(code="granulo", phi_set=phi, bin_rate_min=min(rates), bin_rate_max=max(rates), phi=s["phi"]["mean"], phi_err=s["phi"]["error"],
                gamma_dot=lammps["gamma_dot"], P=s["P"]["mean"], P_err=s["P"]["error"],
                mu=s["mu"]["mean"], mu_err=s["mu"]["error"], I=s["I"]["mean"], I_err=s["I"]["error"],
                N2_over_P=s["N_2"]["mean"] / s["P"]["mean"] if "N_2" in s else float("nan"),
                sigma_yy=float("nan"))


def run_all(jobs):
    """jobs: list of (cmd, cwd); at most args.jobs at once; wall seconds of each."""
    pending, running, times = list(enumerate(jobs)), {}, {}
    while pending or running:
        while pending and len(running) < args.jobs:
            k, (cmd, cwd) = pending.pop(0)
            running[k] = (subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL,
                                           env=dict(os.environ, OMP_NUM_THREADS="1")), time.time())
        time.sleep(0.2)
        for k, (p, t0) in list(running.items()):
            if p.poll() is not None:
                if p.returncode != 0:
                    raise SystemExit("run %d failed: %s" % (k, " ".join(jobs[k][0])))
                times[k] = time.time() - t0
                del running[k]
    return [times[k] for k in range(len(jobs))]


t0 = time.time()
if args.lammps_from:
    rows_in = [r for r in csv.DictReader(open(args.lammps_from)) if r["code"].startswith("lammps")]
    lammps = []
    for phi in phis:
        r = [x for x in rows_in if abs(float(x["phi_set"]) - phi) < 1e-9]
        if not r:
            raise SystemExit("%s: no LAMMPS row at phi = %g" % (args.lammps_from, phi))
        lammps.append({k: (v if k == "code" else float(v)) for k, v in r[0].items()})
    ltimes = [l["wall_s"] for l in lammps]
else:
    lcmds = [lammps_command(phi) for phi in phis]
    if args.reuse_lammps:
        ltimes = [float("nan")] * len(lcmds)
    else:
        ltimes = run_all([(c, f) for c, f, _ in lcmds])
    lammps = [lammps_result(phi, f, r) for phi, (c, f, r) in zip(phis, lcmds)]
gcmds = [granulo_command(phi, l) for phi, l in zip(phis, lammps)]
gtimes = run_all([(c, work) for c, _ in gcmds])
granulo = [granulo_result(phi, o, l) for phi, (c, o), l in zip(phis, gcmds, lammps)]

rows = []
for l, g, lt, gt in zip(lammps, granulo, ltimes, gtimes):
    l["wall_s"], g["wall_s"] = lt, gt
    rows += [l, g]
fields = ["code", "phi_set", "phi", "phi_err", "gamma_dot", "P", "P_err", "mu", "mu_err", "I", "I_err",
          "N2_over_P", "sigma_yy", "bin_rate_min", "bin_rate_max", "wall_s"]
rerun = args.reuse_lammps or args.lammps_from
with open(args.output or os.path.join(here, "results-%s%s.csv" % (args.pairs, "-granulo-rerun" if rerun else "")),
          "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("%.6g" % r[k] if isinstance(r[k], float) else r[k]) for k in fields})
print("| phi (LAMMPS) | gamma_dot [1/s] | code | P [Pa] | phi | I | mu | bins' gamma_dot / imposed | wall [s] |")
print("|---|---|---|---|---|---|---|---|---|")
for r in rows:
    print("| %.3f | %.1f | %s | %.0f +- %.0f | %.4f +- %.4f | %.4f +- %.4f | %.4f +- %.4f | %.2f-%.2f | %.0f |" % (
        r["phi_set"], r["gamma_dot"], r["code"], r["P"], r["P_err"], r["phi"], r["phi_err"],
        r["I"], r["I_err"], r["mu"], r["mu_err"], r["bin_rate_min"], r["bin_rate_max"], r["wall_s"]))
print("total wall time %.0f s; runs in %s" % (time.time() - t0, work))
