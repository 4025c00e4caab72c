#!/usr/bin/python3
"""Compare a granulo 1D FE profile with a reference solution of
validation/couette-1d.

    python3 plot_comparison.py FE_OUTPUT_DIR reference/default.csv [--png out.png]
                               [--interp] [--tol 1e-6] [--floor 1e-10]

FE_OUTPUT_DIR/profile.csv must have the columns
r,omega,v_theta,g,mu,I,P,gamma_dot,phi (extra columns are ignored).

The reference is evaluated at the FE radii EXACTLY (default): the case is
re-solved from the parameters stored in the reference file at its stored wall
stress ratio (mu_w - mu_s and mu_2 - mu_w are stored to 17 digits, so no root
finding is repeated) and the DOP853 dense output is evaluated at the FE r.
This has the reference accuracy (~1e-11 relative in v_theta, see README).

--interp instead interpolates the tabulated reference: piecewise cubic
splines (split at R_c) of ln g and of w = |omega - Omega_out| / g, both smooth
and O(1)-varying, so that the interpolated v_theta keeps relative accuracy in
the tail.  Its own error is estimated (and printed) by comparing the
interpolant with the exact re-solve at the FE points.

Printed: max relative error |v_FE - v_ref| / |v_ref| over the FE points with
|v_ref| / v_wall >= floor (1e-10), also for g; exit status 1 if above --tol.
The PNG shows |v_theta|/v_wall (FE and reference, log axis), the pointwise
relative error of v_theta and of g, and the floor.
"""

import argparse
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import reference_solver as rs  # noqa: E402


def read_profile(path):
    try:
        _, data = rs.read_csv_table(path)
    except (OSError, ValueError) as e:
        raise SystemExit(str(e))
    for c in ("r", "v_theta", "g"):
        if c not in data:
            raise SystemExit(f"{path}: missing column '{c}'")
    return data


def interp_reference(p, meta, data, r):
    from scipy.interpolate import CubicSpline
    Rc = float(meta["R_c"])
    s = 1.0 if p.Omega_in > p.Omega_out else -1.0
    rr, g = data["r"], data["g"]
    w = s * (data["omega"] - p.Omega_out) / g
    out_g = np.empty_like(r)
    out_w = np.empty_like(r)
    segs = [(p.R_in, Rc), (Rc, p.R_out)] if p.R_in < Rc < p.R_out else [(p.R_in, p.R_out)]
    for k, (a, b) in enumerate(segs):
        m = (rr >= a) & (rr <= b)
        sl = CubicSpline(rr[m], np.log(g[m]))
        sw = CubicSpline(rr[m], w[m])
        q = (r >= a) & (r <= b) if k == 0 else (r > a) & (r <= b)
        out_g[q] = np.exp(sl(r[q]))
        out_w[q] = sw(r[q])
    omega = p.Omega_out + s * out_g * out_w
    return dict(omega=omega, v_theta=r * omega, g=out_g)


def main(argv=None):
    ap = argparse.ArgumentParser(description="FE vs reference, 1D NGF Couette")
    ap.add_argument("fe_dir")
    ap.add_argument("reference")
    ap.add_argument("--png", help="output PNG (default FE_DIR/comparison-<ref>.png)")
    ap.add_argument("--interp", action="store_true",
                    help="interpolate the tabulated reference instead of re-solving")
    ap.add_argument("--floor", type=float, default=1e-10,
                    help="compare where |v_ref|/v_wall >= floor (1e-10)")
    ap.add_argument("--tol", type=float, default=1e-6, help="pass threshold (1e-6)")
    a = ap.parse_args(argv)

    prof_path = os.path.join(a.fe_dir, "profile.csv")
    if not os.path.isfile(prof_path):
        raise SystemExit(f"{prof_path}: not found")
    fe = read_profile(prof_path)
    r = fe["r"]
    sol, p, meta, data = rs.solution_from_reference(a.reference)
    if r.min() < p.R_in * (1 - 1e-12) or r.max() > p.R_out * (1 + 1e-12):
        raise SystemExit(f"{prof_path}: r outside [{p.R_in}, {p.R_out}] of {a.reference}")
    exact = sol.evaluate(r)
    ref = exact
    interp_err = None
    if a.interp:
        ref = interp_reference(p, meta, data, np.clip(r, p.R_in, p.R_out))
        vw_ = rs.v_wall_of(p)
        msk = np.abs(exact["v_theta"]) / vw_ >= a.floor
        msk &= exact["v_theta"] != 0
        interp_err = float(np.max(np.abs(ref["v_theta"][msk] / exact["v_theta"][msk] - 1)))

    vw = rs.v_wall_of(p)
    vref = ref["v_theta"]
    mask = (np.abs(vref) / vw >= a.floor) & (vref != 0)
    rel_v = np.full_like(r, np.nan)
    rel_v[vref != 0] = np.abs(fe["v_theta"][vref != 0] - vref[vref != 0]) / np.abs(vref[vref != 0])
    # (a tail below the range of doubles has g_ref = 0: no relative error)
    gref = ref["g"]
    rel_g = np.full_like(r, np.nan)
    rel_g[gref > 0] = np.abs(fe["g"][gref > 0] - gref[gref > 0]) / gref[gref > 0]
    max_v = float(np.nanmax(rel_v[mask])) if mask.any() else 0.0
    imax = int(np.nanargmax(np.where(mask, rel_v, -1)))
    max_g = float(np.nanmax(rel_g[mask])) if mask.any() else 0.0

    fe_muw = None
    sj = os.path.join(a.fe_dir, "summary.json")
    if os.path.isfile(sj):
        try:
            with open(sj) as f:
                summ = json.load(f)
            fe_muw = summ.get("mu_inner_wall", summ.get("mu_at_walls", None))
        except (OSError, ValueError):
            pass

    print(f"reference {a.reference}: mu_w = {meta['mu_w']}, R_c = {meta['R_c']}")
    if fe_muw is not None:
        print(f"FE summary.json wall mu: {fe_muw}")
    if "mu" in fe:
        print(f"FE mu(R_in) = {fe['mu'][np.argmin(r)]:.17g} (reference |mu_w| = "
              f"{abs(float(meta['mu_w'])):.17g})")
    print(f"{'interpolated' if a.interp else 're-solved (exact)'} reference at "
          f"{r.size} FE points; {int(mask.sum())} with |v_ref|/v_wall >= {a.floor:g}")
    if interp_err is not None:
        print(f"interpolation error of the reference (vs exact re-solve): {interp_err:.3e}")
    print(f"max relative error v_theta = {max_v:.3e} at r = {r[imax]:.9g} "
          f"(v_ref/v_wall = {vref[imax] / vw:.3e})")
    print(f"max relative error g       = {max_g:.3e}")
    ok = max_v <= a.tol
    print("PASS" if ok else "FAIL", f"(tol {a.tol:g})")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    png = a.png or os.path.join(
        a.fe_dir, "comparison-" + os.path.splitext(os.path.basename(a.reference))[0] + ".png")
    fig, ax = plt.subplots(2, 1, figsize=(7.5, 8), sharex=True)
    x = (r - p.R_in) / p.d
    dx = (data["r"] - p.R_in) / p.d
    ax[0].semilogy(dx, np.abs(data["v_theta"]) / vw, "-", color="k", lw=1.2,
                   label="reference (Riccati sweep)")
    ax[0].semilogy(x, np.abs(fe["v_theta"]) / vw, "o", ms=2.5, mfc="none", color="C1",
                   label="FE (profile.csv)")
    ax[0].axhline(a.floor, color="0.6", ls=":", lw=1, label=f"floor {a.floor:g}")
    Rc = float(meta["R_c"])
    if Rc < p.R_out:
        for axx in ax:
            axx.axvline((Rc - p.R_in) / p.d, color="0.7", ls="--", lw=0.8)
    # a tail that underflows (wide cells, small A) would give the log axis
    # thousands of decades: the axis stops at 1e-300
    ax[0].set_ylim(max(ax[0].get_ylim()[0], 1e-300), None)
    ax[0].set_ylabel(r"$|v_\theta| / v_{wall}$")
    ax[0].set_title(f"{os.path.basename(a.reference)}: $\\mu_w$ = {float(meta['mu_w']):.10g}, "
                    f"max rel. err. = {max_v:.2e}", fontsize=10)
    ax[0].legend(fontsize=8)
    ax[1].semilogy(x[mask], np.maximum(rel_v[mask], 1e-17), ".", ms=3, color="C0",
                   label=r"$|v_{FE}-v_{ref}|/|v_{ref}|$")
    ax[1].semilogy(x[~mask], np.maximum(np.nan_to_num(rel_v[~mask], nan=1e-17), 1e-17), ".",
                   ms=3, color="0.75", label="(below floor, not counted)")
    ax[1].semilogy(x, np.maximum(np.nan_to_num(rel_g, nan=1e-17), 1e-17), "-", lw=0.8, color="C2",
                   label=r"$|g_{FE}-g_{ref}|/g_{ref}$")
    ax[1].axhline(a.tol, color="r", ls=":", lw=1, label=f"tol {a.tol:g}")
    ax[1].set_xlabel(r"$(r - R_{in}) / d$  (dashed: $R_c$)")
    ax[1].set_ylabel("relative error")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
