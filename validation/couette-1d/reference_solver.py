#!/usr/bin/python3
"""Independent high-accuracy reference solver for the 1D non-local granular
fluidity (NGF) annular Couette problem (granulo DESIGN.md sections 2 and 3.2).

Problem (SI units).  Annulus R_in <= r <= R_out, uniform pressure P, grain
diameter d, grain density rho_s, inner/outer wall angular velocities Omega_in,
Omega_out.  Steady azimuthal flow, omega = v_theta / r.

* Momentum: r^2 sigma_rtheta = const, so |mu|(r) = |mu_w| (R_in/r)^2 exactly.
* Flow rule: gamma_dot = r |d omega/dr| = g |mu|.
* Fluidity: (1/r)(r g')' = k^2 (g - g_loc(|mu|)),  g'(R_in) = g'(R_out) = 0,
  k^2 = 1/xi^2 = |mu - mu_s|^(2 nu) / (A d)^2.
* g_loc = sqrt(P/(rho_s d^2)) I(mu)/mu for mu > mu_s, 0 otherwise, with
  I = (mu - mu_s)/b (linear law) or I = I_0 (mu - mu_s)/(mu_2 - mu) (Jop law).

Sign convention.  mu in the profiles is the (non-negative) stress ratio
tau/P = |mu_w| (R_in/r)^2.  The reported wall value mu_w is SIGNED:
mu_w = sign(Omega_in - Omega_out) |mu_w|, and torque_per_height =
2 pi R_in^2 mu_w P is the torque (about +z) that the inner wall exerts on the
grains, i.e. DESIGN's T = 2 pi int r^2 sigma_theta . n ds with n the outward
normal of the granular domain (n = -e_r at the inner wall); it is positive when
the inner wall drives the flow.  The shear band is always at the inner wall
(largest |mu|), whichever wall rotates.

Method (deliberately unlike the FE code: no mesh, no Newton, no weak form).
For a fixed |mu_w| the fluidity problem is linear.  Invariant imbedding
(Riccati sweep): write g' = Q g + S and integrate backward from R_out with
Q(R_out) = S(R_out) = 0

    Q' = k^2 - Q^2 - Q/r,      S' = -Q S - S/r - k^2 g_loc,

(Q < 0 and S >= 0 for r < R_out; S == 0 exactly beyond the yield radius
R_c = R_in sqrt(|mu_w|/mu_s)).  Then g(R_in) = -S/Q at R_in and
L = ln g is integrated forward, L' = Q + S exp(-L): relative accuracy of g even
when it is 1e-100.  omega follows from two quadratures of g|mu|/r, one
backward from R_out (u = |omega - Omega_out|, u(R_out) = 0, relative accuracy
in the tail) and one forward from R_in (J = |omega - Omega_in|); each sample
uses whichever of Omega_out + s u and Omega_in - s J has no cancellation.
All integrations: scipy DOP853, rtol 3e-14, every interval split at R_c
(kink of g_loc and |mu - mu_s|), dense output chained between the passes.
|mu_w| is the root of ln J(R_out; mu_w) = ln|Omega_in - Omega_out|, found by
Brent's method on x = ln(mu_w - mu_s) (linear) or on the logit
x = ln((mu_w - mu_s)/(mu_2 - mu_w)) (Jop), iterated to double precision;
mu_w - mu_s and mu_2 - mu_w are carried separately so that nothing cancels.

Self-checks: (1) the whole solve (root finding included) repeated with
rtol 1e-12; (2) an independent discretisation: scipy solve_bvp (4th-order
Lobatto collocation) of the transformed nonlinear BVP in
(ln g, g'/g, u/g, J) at the reference mu_w, mesh node at R_c.  The maximum
relative difference in v_theta over the points with |v_theta|/v_wall >= 1e-10
is reported.

CLI:  python3 reference_solver.py --all
      python3 reference_solver.py --case default
      python3 reference_solver.py --R-in 0.05 --omega-in 2 --law jop --out my.csv
"""

import argparse
import dataclasses
import math
import re
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp, solve_bvp
from scipy.optimize import brentq

HERE = os.path.dirname(os.path.abspath(__file__))
REFDIR = os.path.join(HERE, "reference")
TINY = 1e-300  # "atol" for variables controlled purely relatively
RTOL = 3e-14   # reference tolerance (DOP853; scipy floor is 100 eps = 2.2e-14)
RTOL_CHECK = 1e-12


@dataclasses.dataclass
class Params:
    R_in: float = 0.06
    R_out: float = 0.12
    d: float = 0.002
    rho_s: float = 2450.0
    P: float = 1e4
    Omega_in: float = 1.0
    Omega_out: float = 0.0
    law: str = "linear"       # linear | jop
    mu_s: float = 0.3819
    b: float = 0.9377
    mu_2: float = 0.6435
    I_0: float = 0.279
    A: float = 0.48
    nu: float = 0.5

    def validate(self):
        if not (self.R_in > 0 and self.R_out > self.R_in):
            raise ValueError("need 0 < R_in < R_out")
        for name in ("d", "rho_s", "P", "mu_s", "A", "nu"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0")
        if self.law not in ("linear", "jop"):
            raise ValueError("law must be 'linear' or 'jop'")
        if self.law == "linear" and not self.b > 0:
            raise ValueError("b must be > 0")
        if self.law == "jop" and not (self.mu_2 > self.mu_s and self.I_0 > 0):
            raise ValueError("Jop law needs mu_2 > mu_s and I_0 > 0")
        if self.Omega_in == self.Omega_out:
            raise ValueError("Omega_in == Omega_out: rigid rotation, mu_w undetermined")


BASE = Params()
CASES = {
    "default": Params(),
    "default-jop": dataclasses.replace(BASE, law="jop"),
    "creep": dataclasses.replace(BASE, Omega_in=1e-5),
    "fast-jop": dataclasses.replace(BASE, law="jop", Omega_in=400.0),
    "wide-gap": dataclasses.replace(BASE, R_out=0.06 + 200 * 0.002),
    "A-0.05": dataclasses.replace(BASE, A=0.05),
    "A-5": dataclasses.replace(BASE, A=5.0),
    "outer-rotating": dataclasses.replace(BASE, Omega_in=0.0, Omega_out=1.0),
    # issue 8 hard cases: R_out = 10 R_in, A < 0.1, a flowing layer thinner
    # than a grain; the tail falls below the range of doubles
    "wide-A-0.05": dataclasses.replace(BASE, R_out=0.6, A=0.05, Omega_in=0.1),
    "wide-A-0.02": dataclasses.replace(BASE, R_out=0.6, A=0.02, Omega_in=0.01),
}


# ----------------------------------------------------------------------------
# model for a fixed wall stress ratio
# ----------------------------------------------------------------------------
class Model:
    """Coefficients for fixed |mu_w|, given by eps = |mu_w| - mu_s (> 0) and,
    for the Jop law, delta = mu_2 - |mu_w| (> 0), both exact (no cancellation)."""

    def __init__(self, p: Params, eps: float, delta: float = None):
        self.p = p
        self.eps = eps
        if p.law == "jop":
            self.delta = delta if delta is not None else (p.mu_2 - p.mu_s) - eps
            self.mu_w = p.mu_s + eps if eps <= self.delta else p.mu_2 - self.delta
        else:
            self.delta = None
            self.mu_w = p.mu_s + eps
        self.C = math.sqrt(p.P / p.rho_s) / p.d
        self.inv_Ad2 = 1.0 / (p.A * p.d) ** 2
        # yield radius, with R_c - R_in computed without cancellation
        if eps > 0:
            self.Rc_minus_Rin = p.R_in * math.expm1(0.5 * math.log1p(eps / p.mu_s))
        else:
            self.Rc_minus_Rin = p.R_in * (math.sqrt(self.mu_w / p.mu_s) - 1.0)
        self.R_c = p.R_in + self.Rc_minus_Rin

    def mu(self, r):
        return self.mu_w * (self.p.R_in / r) ** 2

    def dmu_s(self, r):
        """mu(r) - mu_s = mu_s (R_c - r)(R_c + r)/r^2 (exact near R_c)."""
        Rc = self.R_c
        return self.p.mu_s * (Rc - r) * (Rc + r) / (r * r)

    def dmu_2(self, r):
        """mu_2 - mu(r) = delta + mu_w (r - R_in)(r + R_in)/r^2 (exact near R_in)."""
        Ri = self.p.R_in
        return self.delta + self.mu_w * (r - Ri) * (r + Ri) / (r * r)

    def k2(self, r):
        dm = abs(self.dmu_s(r))
        if self.p.nu == 0.5:
            return dm * self.inv_Ad2
        return dm ** (2.0 * self.p.nu) * self.inv_Ad2

    def gloc(self, r):
        dm = self.dmu_s(r)
        if dm <= 0.0:
            return 0.0
        if self.p.law == "linear":
            I = dm / self.p.b
        else:
            I = self.p.I_0 * dm / self.dmu_2(r)
        return self.C * I / self.mu(r)

    def k2_gloc(self, r):
        return self.k2(r) * self.gloc(r)


# ----------------------------------------------------------------------------
# piecewise dense solution
# ----------------------------------------------------------------------------
class Piecewise:
    def __init__(self):
        self.pieces = []  # (lo, hi, OdeSolution)

    def add(self, a, b, sol):
        self.pieces.append((min(a, b), max(a, b), sol))
        self.pieces.sort(key=lambda t: t[0])

    def __call__(self, r, comp=0):
        """scalar evaluation (used inside right-hand sides)"""
        for lo, hi, sol in self.pieces:
            if r <= hi:
                return sol(r)[comp]
        return self.pieces[-1][2](r)[comp]

    def vec(self, r, comp=0):
        r = np.asarray(r, dtype=float)
        out = np.empty_like(r)
        done = np.zeros(r.shape, bool)
        for lo, hi, sol in self.pieces:
            m = (~done) & (r <= hi)
            if m.any():
                out[m] = sol(r[m])[comp]
                done |= m
        if (~done).any():
            lo, hi, sol = self.pieces[-1]
            out[~done] = sol(r[~done])[comp]
        return out


def _ivp(fun, a, b, y0, rtol, atol):
    h0 = abs(b - a) * 1e-5
    sol = solve_ivp(fun, (a, b), y0, method="DOP853", rtol=rtol, atol=atol,
                    dense_output=True, first_step=h0)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed on [{a}, {b}]: {sol.message}")
    return sol


class FixedMuSolution:
    """Solution of the linear fluidity problem and omega quadratures for a fixed
    |mu_w|.  full=False stops after the forward pass (enough for root finding)."""

    def __init__(self, p: Params, eps, delta=None, rtol=RTOL, full=True):
        self.p = p
        self.m = m = Model(p, eps, delta)
        self.rtol = rtol
        Ri, Ro = p.R_in, p.R_out
        if not m.R_c > Ri:
            raise ValueError("|mu_w| <= mu_s: no flow")
        Rc = m.R_c
        self.has_tail = Rc < Ro
        self.breaks = [Ri, Rc, Ro] if self.has_tail else [Ri, Ro]
        k2, k2_gloc, mu = m.k2, m.k2_gloc, m.mu

        # ---- pass 1: Riccati sweep backward from R_out --------------------
        self.QS = Piecewise()
        if self.has_tail:
            def f_tail(r, y):
                Q = y[0]
                return [k2(r) - Q * Q - Q / r]
            s1 = _ivp(f_tail, Ro, Rc, [0.0], rtol, TINY)
            Q_c, S_c = s1.y[0, -1], 0.0
            self.QS.add(Ro, Rc, _WithZeroS(s1.sol))
            top = Rc
        else:
            Q_c, S_c, top = 0.0, 0.0, Ro

        def f_flow(r, y):
            Q, S = y
            return [k2(r) - Q * Q - Q / r, -Q * S - S / r - k2_gloc(r)]
        # S starts from 0 with a source vanishing like (R_c - r)^2: pure
        # relative control is impossible there, so use a tiny absolute
        # tolerance scaled by the size of the source term
        S_scale = k2_gloc(Ri) * (top - Ri) + TINY
        s2 = _ivp(f_flow, top, Ri, [Q_c, S_c], rtol, [TINY, 1e-6 * rtol * S_scale])
        self.QS.add(top, Ri, s2.sol)
        Q_in, S_in = s2.y[0, -1], s2.y[1, -1]
        self.g_in = -S_in / Q_in

        # ---- pass 2: forward, L = ln g, J = int_{R_in}^r g mu / s ds -----------
        QS = self.QS
        self.LJ = Piecewise()

        def f_fwd_flow(r, y):
            L = y[0]
            Q, S = QS(r, slice(0, 2))
            return [Q + S * math.exp(-L), math.exp(L) * mu(r) / r]
        s3 = _ivp(f_fwd_flow, Ri, top, [math.log(self.g_in), 0.0], rtol, [rtol, TINY])
        self.LJ.add(Ri, top, s3.sol)
        y_top = s3.y[:, -1]
        if self.has_tail:
            def f_fwd_tail(r, y):
                return [QS(r, 0), math.exp(y[0]) * mu(r) / r]
            s4 = _ivp(f_fwd_tail, Rc, Ro, list(y_top), rtol, [rtol, TINY])
            self.LJ.add(Rc, Ro, s4.sol)
            y_top = s4.y[:, -1]
        self.J_total = y_top[1]
        self.L_out = y_top[0]
        if not full:
            return

        # ---- pass 3: backward quadrature u = int_r^{R_out} g mu / s ds ----------
        LJ = self.LJ
        self.U = Piecewise()

        def f_u(r, y):
            return [-math.exp(LJ(r, 0)) * mu(r) / r]
        pts = self.breaks[::-1]
        u0 = 0.0
        for a, b in zip(pts[:-1], pts[1:]):
            s5 = _ivp(f_u, a, b, [u0], rtol, TINY)
            self.U.add(a, b, s5.sol)
            u0 = s5.y[0, -1]
        self.u_total = u0

    # ---- evaluation -------------------------------------------------------
    def sign(self):
        return 1.0 if self.p.Omega_in > self.p.Omega_out else -1.0

    def mu_w_signed(self):
        return self.sign() * self.m.mu_w

    def evaluate(self, r):
        """returns dict of arrays r, omega, v_theta, g, mu (|mu|) at r"""
        p = self.p
        r = np.clip(np.asarray(r, dtype=float), p.R_in, p.R_out)
        s = self.sign()
        g = np.exp(self.LJ.vec(r, 0))
        J = np.maximum(self.LJ.vec(r, 1), 0.0)
        u = np.maximum(self.U.vec(r, 0), 0.0)
        J[r == p.R_in] = 0.0
        u[r == p.R_out] = 0.0
        om_a = p.Omega_out + s * u     # accurate where |Omega_out| small vs u...
        om_b = p.Omega_in - s * J
        err_a = np.maximum(abs(p.Omega_out), u)
        err_b = np.maximum(abs(p.Omega_in), J)
        omega = np.where(err_a <= err_b, om_a, om_b)
        omega[r == p.R_in] = p.Omega_in
        omega[r == p.R_out] = p.Omega_out
        return dict(r=r, omega=omega, v_theta=r * omega, g=g, mu=self.m.mu(r))


class _WithZeroS:
    """wrap a dense output of [Q] so that it returns [Q, 0]"""

    def __init__(self, sol):
        self.sol = sol

    def __call__(self, r):
        q = self.sol(r)
        return np.concatenate([q, np.zeros_like(q)], axis=0)


# ----------------------------------------------------------------------------
# wall stress ratio from the wall velocities
# ----------------------------------------------------------------------------
def _from_x(p: Params, x):
    """root variable -> (eps, delta)"""
    if p.law == "linear":
        return math.exp(x), None
    D = p.mu_2 - p.mu_s
    # logistic without overflow/cancellation
    if x >= 0:
        e = math.exp(-x)
        return D / (1.0 + e), D * e / (1.0 + e)
    e = math.exp(x)
    return D * e / (1.0 + e), D / (1.0 + e)


def solve_case(p: Params, rtol=RTOL, verbose=False):
    """Find |mu_w| from |Omega_in - Omega_out| and return a FixedMuSolution."""
    p.validate()
    target = math.log(abs(p.Omega_in - p.Omega_out))
    nev = [0]

    def F(x):
        eps, delta = _from_x(p, x)
        nev[0] += 1
        s = FixedMuSolution(p, eps, delta, rtol=rtol, full=False)
        return math.log(s.J_total) - target

    # bracket: start from a moderate value, expand in steps
    x0 = math.log(0.1) if p.law == "linear" else 0.0
    f0 = F(x0)
    step = 2.0 if p.law == "linear" else 3.0
    xa, fa = x0, f0
    for _ in range(200):
        xb = xa - step if fa > 0 else xa + step
        fb = F(xb)
        if (fa > 0) != (fb > 0):
            break
        xa, fa = xb, fb
    else:
        raise RuntimeError("could not bracket mu_w")
    lo, hi = (xa, xb) if xa < xb else (xb, xa)
    x = brentq(F, lo, hi, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=300)
    eps, delta = _from_x(p, x)
    sol = FixedMuSolution(p, eps, delta, rtol=rtol, full=True)
    sol.root_x = x
    sol.n_evals = nev[0]
    if verbose:
        print(f"  root found after {nev[0]} evaluations (rtol={rtol:g})")
    return sol


def local_mu_w(p: Params):
    """Local-law (A -> 0) wall stress ratio, DESIGN section 3.1 closed form
    (linear law): |dOmega| = (C/b)[(mu_w - mu_s)/2 - (mu_s/2) ln(mu_w/mu_s)]
    if R_c <= R_out.  Returned for context only (NGF tends to it as A -> 0)."""
    if p.law != "linear":
        return float("nan")
    C = math.sqrt(p.P / p.rho_s) / p.d
    dOm = abs(p.Omega_in - p.Omega_out)

    def f(x):  # x = ln(mu_w/mu_s - 1)
        e = math.exp(x)
        return (C / p.b) * 0.5 * p.mu_s * (e - math.log1p(e)) - dOm
    x = brentq(f, -60.0, 10.0, xtol=1e-300, rtol=4 * np.finfo(float).eps)
    m = p.mu_s * (1.0 + math.exp(x))
    if p.R_in * math.sqrt(m / p.mu_s) > p.R_out:
        return float("nan")  # yield radius beyond the outer wall: other formula
    return m


# ----------------------------------------------------------------------------
# independent check: collocation (solve_bvp) on the transformed problem
# ----------------------------------------------------------------------------
def bvp_check(sol: FixedMuSolution, r_nodes, tol=1e-10, max_nodes=300000):
    """Independent discretisation (collocation) at the reference |mu_w|.

    Unknowns, with l = A d and x = (r - R_in)/l (everything O(1)):
       L = ln(g/g0), qt = l g'/g, w = u/g, zt = J/|dOmega|,
    (g0 = a constant, the Riccati g(R_in), only to keep |L| small near the
    wall: rounding of L limits the attainable collocation residual),
       L_x = qt,  qt_x = l^2 k^2 (1 - g_loc e^-L) - qt^2 - l qt / r,
       w_x = -l mu / r - qt w,   zt_x = l e^L mu / (r |dOmega|),
       qt(R_in) = qt(R_out) = 0,  w(R_out) = 0,  zt(R_in) = 0.
    Nonlinear in L, solved by scipy solve_bvp (4th-order Lobatto IIIA
    collocation, Newton, residual-based mesh refinement); R_c is a mesh node.
    Returns the solve_bvp result (res.ell, res.dOmega attached)."""
    p, m = sol.p, sol.m
    ell = p.A * p.d
    dOm = abs(p.Omega_in - p.Omega_out)
    g0 = sol.g_in

    def fun(x, y):
        L, qt, w, zt = y
        r = p.R_in + ell * x
        dm = m.dmu_s(r)
        k2l2 = np.abs(dm) ** (2 * p.nu)
        pos = dm > 0
        if p.law == "linear":
            I = np.where(pos, dm / p.b, 0.0)
        else:
            I = np.where(pos, p.I_0 * dm / m.dmu_2(r), 0.0)
        mu = m.mu(r)
        gl = m.C * I / mu
        eL = g0 * np.exp(L)
        return np.vstack([qt,
                          k2l2 * (1.0 - gl / eL) - qt * qt - ell * qt / r,
                          -ell * mu / r - qt * w,
                          ell * eL * mu / (r * dOm)])

    def bc(ya, yb):
        return np.array([ya[1], yb[1], yb[2], ya[3]])

    r = np.array(sorted(set(np.asarray(r_nodes).tolist()) | set(sol.breaks)))
    ev = sol.evaluate(r)
    g = ev["g"]
    Q = sol.QS.vec(r, 0)
    S = sol.QS.vec(r, 1)
    qt = ell * (Q + S / g)
    qt[0] = 0.0
    qt[-1] = 0.0
    w = np.maximum(sol.U.vec(r, 0), 0.0) / g
    zt = np.maximum(sol.LJ.vec(r, 1), 0.0) / dOm
    x = (r - p.R_in) / ell
    x[-1] = (p.R_out - p.R_in) / ell
    y0 = np.vstack([np.log(g / g0), qt, w, zt])
    res = solve_bvp(fun, bc, x, y0, tol=tol, max_nodes=max_nodes, bc_tol=1e-12)
    res.ell, res.dOmega, res.g0 = ell, dOm, g0
    return res


def bvp_evaluate(sol: FixedMuSolution, res, r):
    p = sol.p
    s = sol.sign()
    y = res.sol((r - p.R_in) / res.ell)
    g = res.g0 * np.exp(y[0])
    u = g * y[2]
    J = y[3] * res.dOmega
    u[r == p.R_out] = 0.0
    J[r == p.R_in] = 0.0
    om_a = p.Omega_out + s * u
    om_b = p.Omega_in - s * J
    err_a = np.maximum(abs(p.Omega_out), np.abs(u))
    err_b = np.maximum(abs(p.Omega_in), np.abs(J))
    omega = np.where(err_a <= err_b, om_a, om_b)
    return dict(omega=omega, v_theta=r * omega, g=g, J_total=res.y[3, -1] * res.dOmega)


# ----------------------------------------------------------------------------
# sampling, self-check, output
# ----------------------------------------------------------------------------
def sample_grid(p: Params, R_c, n_uniform=1601, n_cluster=200, closest=1e-7):
    Ri, Ro = p.R_in, p.R_out
    gap = Ro - Ri
    pts = [np.linspace(Ri, Ro, n_uniform)]
    dist = np.geomspace(closest * gap, 0.05 * gap, n_cluster)
    pts.append(Ri + dist)
    if Ri < R_c < Ro:
        pts.append(R_c + dist)
        pts.append(R_c - dist)
        pts.append([R_c])
    r = np.concatenate(pts)
    r = r[(r >= Ri) & (r <= Ro)]
    r = np.unique(np.concatenate([r, [Ri, Ro]]))
    # drop points closer than 1e-12 gap to each other (keeps ends and R_c)
    keep = np.concatenate([[True], np.diff(r) > 1e-12 * gap])
    return r[keep]


def rel_diff(v_ref, v_other, v_wall, floor=1e-10):
    mask = np.abs(v_ref) / v_wall >= floor
    # exclude the exact wall values fixed by the BCs from nothing: they are equal
    d = np.abs(v_other[mask] - v_ref[mask]) / np.abs(v_ref[mask])
    return float(d.max()) if d.size else 0.0, int(mask.sum())


def v_wall_of(p: Params):
    return max(abs(p.Omega_in) * p.R_in, abs(p.Omega_out) * p.R_out)


def run_case(name, p: Params, out=None, check=True, bvp=True, quiet=False):
    t0 = time.time()
    say = (lambda *a: None) if quiet else print
    say(f"== case {name}: law={p.law} R_in={p.R_in} R_out={p.R_out} A={p.A} "
        f"Omega_in={p.Omega_in} Omega_out={p.Omega_out}")
    sol = solve_case(p, rtol=RTOL, verbose=not quiet)
    m = sol.m
    r = sample_grid(p, m.R_c)
    ev = sol.evaluate(r)
    vw = v_wall_of(p)
    info = {}
    info["mu_w"] = sol.mu_w_signed()
    info["mu_w_minus_mu_s"] = m.eps
    if p.law == "jop":
        info["mu_2_minus_mu_w"] = m.delta
    info["R_c"] = m.R_c
    info["R_c_minus_R_in"] = m.Rc_minus_Rin
    info["local_law_mu_w_for_context"] = local_mu_w(p)
    info["torque_per_height"] = 2 * math.pi * p.R_in ** 2 * sol.mu_w_signed() * p.P
    info["g_R_in"] = sol.g_in
    info["g_R_out"] = math.exp(sol.L_out)  # 0 where the tail underflows
    info["ln_g_R_out"] = sol.L_out
    info["omega_consistency"] = abs(sol.u_total - sol.J_total) / sol.J_total
    # decay of |omega - Omega_moving| relative to |Omega_in - Omega_out|:
    # the moving wall is the one with the larger |v|; the shear band is at R_in
    dOm = abs(p.Omega_in - p.Omega_out)
    rd = p.R_out - p.d
    ev_d = sol.evaluate(np.array([rd]))
    u_d = sol.U.vec(np.array([rd]), 0)[0]
    info["rel_slip_at_R_out_minus_d"] = u_d / dOm
    info["v_theta_over_v_wall_at_R_out_minus_d"] = ev_d["v_theta"][0] / vw
    info["v_theta_over_v_wall_at_R_out"] = ev["v_theta"][-1] / vw
    # inf where the slip underflows (wide cells at small A: ln g(R_out) is
    # then the figure of the decay)
    info["decades_of_decay"] = -math.log10(u_d / dOm) if u_d > 0 else math.inf
    # first radius where |v|/v_wall < 1e-10
    frac = np.abs(ev["v_theta"]) / vw
    below = np.nonzero(frac < 1e-10)[0]
    below = below[below > 0]
    info["r_where_v_over_vwall_below_1e-10"] = float(r[below[0]]) if below.size else float("nan")
    say(f"  mu_w = {info['mu_w']:.17g}  (mu_w - mu_s = {m.eps:.6e}"
        + (f", mu_2 - mu_w = {m.delta:.6e}" if p.law == "jop" else "") + ")")
    say(f"  R_c = {m.R_c:.12g}  (R_c - R_in = {m.Rc_minus_Rin:.6e} m = "
        f"{m.Rc_minus_Rin / p.d:.4g} d)")
    say(f"  g(R_in) = {sol.g_in:.6e} 1/s, g(R_out) = {info['g_R_out']:.6e} 1/s "
        f"(ln g(R_out) = {sol.L_out:.6g})")
    say(f"  |omega-Omega_out|/|dOmega| at R_out - d: {u_d / dOm:.6e} "
        f"({info['decades_of_decay']:.2f} decades); v/v_wall there "
        f"{info['v_theta_over_v_wall_at_R_out_minus_d']:.6e}")
    say(f"  first r with v/v_wall < 1e-10: {info['r_where_v_over_vwall_below_1e-10']}")
    say(f"  quadrature consistency |u(R_in)-J(R_out)|/J = {info['omega_consistency']:.2e}")
    t_main = time.time() - t0

    if check:
        # (1) full re-solve (incl. root finding) at a 100x looser tolerance
        sol2 = solve_case(p, rtol=RTOL_CHECK)
        ev2 = sol2.evaluate(r)
        d1, n1 = rel_diff(ev["v_theta"], ev2["v_theta"], vw)
        info["check_rtol1e-12_max_rel_diff"] = d1
        info["check_rtol1e-12_mu_w_diff"] = abs(sol2.m.eps - m.eps)
        say(f"  check 1 (DOP853 rtol 1e-12, own root): max rel diff v_theta = {d1:.3e} "
            f"over {n1} pts; |d mu_w| = {info['check_rtol1e-12_mu_w_diff']:.2e}")
        checks = [d1]
        if bvp:
            tb = time.time()
            nodes = sample_grid(p, m.R_c, n_uniform=801, n_cluster=20, closest=1e-4)
            res = bvp_check(sol, nodes)
            evb = bvp_evaluate(sol, res, r)
            d2, n2 = rel_diff(ev["v_theta"], evb["v_theta"], vw)
            info["check_collocation_max_rel_diff"] = d2
            info["check_collocation_nodes"] = int(res.x.size)
            info["check_collocation_status"] = int(res.status)
            # Omega predicted by the collocation solution at the reference mu_w
            info["check_collocation_dOmega_rel"] = abs(evb["J_total"] - dOm) / dOm
            say(f"  check 2 (solve_bvp collocation, {res.x.size} nodes, status "
                f"{res.status}, {time.time() - tb:.1f}s): max rel diff v_theta = "
                f"{d2:.3e}; |J(R_out)-dOmega|/dOmega = {info['check_collocation_dOmega_rel']:.2e}")
            if res.status == 0:
                checks.append(d2)
            else:
                say("  WARNING: collocation check did not converge; not counted")
        info["self_check_max_rel_diff"] = max(checks)
        say(f"  self_check_max_rel_diff = {info['self_check_max_rel_diff']:.3e}")
    info["run_time_s"] = time.time() - t0
    info["run_time_main_s"] = t_main
    if out:
        write_csv(out, name, p, info, ev)
        say(f"  wrote {os.path.relpath(out)} ({r.size} rows), {info['run_time_s']:.1f}s")
    return sol, info, ev


def write_csv(path, name, p: Params, info, ev):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"# granulo 1D NGF annular Couette reference solution, case {name}\n")
        f.write("# generated by validation/couette-1d/reference_solver.py "
                f"(Riccati sweep, DOP853 rtol {RTOL:g})\n")
        f.write("# SI units. Column mu is tau/P >= 0. mu_w is signed: sign(Omega_in - Omega_out) |mu_w|;\n")
        f.write("# mu_w_minus_mu_s is |mu_w| - mu_s. torque_per_height is 2 pi R_in^2 mu_w P, the torque\n")
        f.write("# (about +z) of the inner wall on the grains (DESIGN T with the outward normal of the\n")
        f.write("# granular domain). decades_of_decay is -log10(|omega - Omega_out|/|Omega_in - Omega_out|)\n")
        f.write("# at r = R_out - d. omega = v_theta/r; v_theta(R_out)/v_wall is 0 by the no-slip BC.\n")
        for k in ("R_in", "R_out", "d", "rho_s", "P", "Omega_in", "Omega_out"):
            f.write(f"# {k} = {getattr(p, k):.17g}\n")
        f.write(f"# law = {p.law}\n")
        for k in ("mu_s", "b", "mu_2", "I_0", "A", "nu"):
            f.write(f"# {k} = {getattr(p, k):.17g}\n")
        for k, v in info.items():
            if k.startswith("run_time"):
                f.write(f"# {k} = {v:.3g}\n")
            elif isinstance(v, int):
                f.write(f"# {k} = {v}\n")
            else:
                f.write(f"# {k} = {v:.17g}\n")
        f.write("r,omega,v_theta,g,mu\n")
        for row in zip(ev["r"], ev["omega"], ev["v_theta"], ev["g"], ev["mu"]):
            f.write(",".join(f"{x:.17g}" for x in row) + "\n")
    os.replace(tmp, path)


def read_csv_table(path):
    """CSV with optional leading '# key = value' lines and one header line.
    Returns (meta dict of strings, data dict of float arrays)."""
    meta = {}
    with open(path) as f:
        lines = f.readlines()
    i = 0
    while i < len(lines) and (lines[i].startswith("#") or not lines[i].strip()):
        mm = re.match(r"#\s*([A-Za-z_][A-Za-z0-9_.+-]*)\s*=\s*(.*\S)\s*$", lines[i])
        if mm:
            meta[mm.group(1)] = mm.group(2)
        i += 1
    if i == len(lines):
        raise ValueError(f"{path}: no header line")
    header = [h.strip() for h in lines[i].split(",")]
    rows = []
    for n, line in enumerate(lines[i + 1:], start=i + 2):
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split(",")
        if len(parts) < len(header):
            raise ValueError(f"{path}:{n}: expected {len(header)} columns")
        try:
            rows.append([float(x) for x in parts[:len(header)]])
        except ValueError:
            raise ValueError(f"{path}:{n}: not a number") from None
    arr = np.array(rows, dtype=float).reshape(-1, len(header))
    return meta, {h: arr[:, k] for k, h in enumerate(header)}


def read_reference(path):
    """returns (Params, meta dict of strings, data dict of arrays)"""
    meta, data = read_csv_table(path)
    kw = {}
    for fld in dataclasses.fields(Params):
        if fld.name in meta:
            kw[fld.name] = meta[fld.name] if fld.name == "law" else float(meta[fld.name])
    return Params(**kw), meta, data


def solution_from_reference(path, rtol=RTOL):
    """Re-solve the case of a reference CSV at its stored mu_w (no root
    finding) so that it can be evaluated at arbitrary r (dense output)."""
    p, meta, data = read_reference(path)
    eps = float(meta["mu_w_minus_mu_s"])
    delta = float(meta["mu_2_minus_mu_w"]) if p.law == "jop" else None
    return FixedMuSolution(p, eps, delta, rtol=rtol, full=True), p, meta, data


# ----------------------------------------------------------------------------
def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--case", action="append", choices=sorted(CASES),
                    help="named case (repeatable); writes reference/<case>.csv")
    ap.add_argument("--all", action="store_true", help="all named cases")
    ap.add_argument("--list", action="store_true", help="list the named cases")
    ap.add_argument("--out", help="output CSV (custom case; default: print only)")
    ap.add_argument("--no-check", action="store_true", help="skip the self-checks")
    ap.add_argument("--no-bvp", action="store_true", help="skip the collocation check")
    names = {"R_in": "R-in", "R_out": "R-out", "d": "d", "rho_s": "rho-s", "P": "P",
             "Omega_in": "omega-in", "Omega_out": "omega-out", "law": "law",
             "mu_s": "mu-s", "b": "b", "mu_2": "mu-2", "I_0": "I-0", "A": "A", "nu": "nu"}
    for fld, opt in names.items():
        ap.add_argument(f"--{opt}", dest=fld, type=str if fld == "law" else float,
                        default=None, help=f"override {fld}")
    a = ap.parse_args(argv)
    if a.list:
        for k, v in CASES.items():
            print(k, v)
        return 0
    over = {f: getattr(a, f) for f in names if getattr(a, f) is not None}
    todo = list(CASES) if a.all else (a.case or [])
    t0 = time.time()
    summary = []
    if not todo:
        p = dataclasses.replace(BASE, **over)
        _, info, _ = run_case("custom", p, out=a.out, check=not a.no_check,
                              bvp=not a.no_bvp)
        summary.append(("custom", info))
    else:
        for name in todo:
            p = dataclasses.replace(CASES[name], **over)
            out = a.out if (a.out and len(todo) == 1) else (
                os.path.join(REFDIR, f"{name}.csv") if not over else None)
            _, info, _ = run_case(name, p, out=out, check=not a.no_check,
                                  bvp=not a.no_bvp)
            summary.append((name, info))
    print(f"\ntotal run time {time.time() - t0:.1f}s")
    print(f"{'case':16s} {'mu_w':>22s} {'mu_w-mu_s':>11s} {'mu_2-mu_w':>11s} "
          f"{'R_c':>10s} {'decades':>8s} {'self_check':>10s} {'t[s]':>6s}")
    for name, info in summary:
        print(f"{name:16s} {info['mu_w']:22.17g} {info['mu_w_minus_mu_s']:11.4e} "
              f"{info.get('mu_2_minus_mu_w', float('nan')):11.4e} {info['R_c']:10.6g} "
              f"{info['decades_of_decay']:8.2f} "
              f"{info.get('self_check_max_rel_diff', float('nan')):10.2e} "
              f"{info['run_time_s']:6.1f}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (ValueError, RuntimeError) as e:
        print(f"reference_solver.py: {e}", file=sys.stderr)
        sys.exit(2)
