#!/usr/bin/env python3
"""Design of the mu(I) calibration from scratch (run_mu_of_I_sweep.sh).

Predicts the 95 % half-width of mu_s of the Jop fit mu(I) = mu_s + (mu_2 -
mu_s)/(I_0/I + 1) of ten runs (five inertial numbers, two seeds each) from
the Jacobian of the fit, for the strain units measured at each inertial
number, and finds the split of a budget of DEM steps (2,000 spheres) that
makes it smallest.

Noise model, measured: the block error of a run's mu falls as 1/sqrt(steps
in its steady window), sigma^2 = V(I) / window steps, with V(I) from the
ten runs of the 2026-12-17 design (main 43caedd, 12 / 4 / 4 / 25 / 15
strain units at I = 0.02 / 0.05 / 0.1 / 0.3 / 0.5; bench/fit/README.md,
the data in validation/dem-to-xi/data/mu-of-I/). Per step the I = 0.02
runs are by far the noisiest (V = 7.4 against 0.13 - 0.28 elsewhere: their
block error at 12 strain units is 0.0031 - 0.0036, where a constant error
per sqrt(strain) would give 0.0010), so their steps constrain mu_s 10x
less per step than those at I = 0.05 and 0.5 (leverage: d ln C_00 per
window step of each point). One strain unit costs 1115 / I steps.

Three predictions of each design (t(0.975, 7) sqrt(s^2 C_00), s^2 = the
reduced chi^2, 1.32 in the reference fit):
  pooled:     sigma^2 = mean of the two seeds' V / (0.9 x measured steps),
  worst seed: the larger of the two seeds' V (the pessimistic one),
  rescaled:   each reference run's own error x sqrt(its window / the new
              window) (reproduces the reference fit's +- 0.00503).
    /usr/bin/python3 bench/fit/design_mu_of_I.py [--sweep FOLDER]
--sweep: take V(I), the errors and s^2 from another run of the sweep
(its sweep.csv and point-K/summary.json) instead of the reference.
"""
import argparse
import csv
import json
import os

import numpy as np
from scipy.optimize import least_squares, minimize
from scipy.stats import t as student_t

STEPS_PER_STRAIN_AT_I1 = 1115
INERTIAL_NUMBERS = np.array([0.02, 0.05, 0.1, 0.3, 0.5])
PREPARATION = np.array([0.5, 1, 1, 2, 2])  # strain units, as in run_mu_of_I_sweep.sh
WINDOW_FRACTION = 0.9  # the steady window: about 90 % of the measured steps
DESIGNS = {  # measured strain units at I = 0.02, 0.05, 0.1, 0.3, 0.5
    "2026-12-17 (43caedd - 8c833f5)": [12, 4, 4, 25, 15],
    "2026-12-25 (this script's)": [6, 14, 4, 50, 36],
}

# The reference sweep (main 43caedd; I, mu, mu_err and window steps of the
# steady window of every run, seeds 1 and 2 of each inertial number).
REFERENCE = {
    "I_target": [0.02, 0.02, 0.05, 0.05, 0.1, 0.1, 0.3, 0.3, 0.5, 0.5],
    "I": [0.020787, 0.020779, 0.050036, 0.049997, 0.100050, 0.100109, 0.300613, 0.300374, 0.500395,
          0.500732],
    "mu": [0.399774, 0.399384, 0.430686, 0.429112, 0.465420, 0.464059, 0.569218, 0.571019, 0.630306,
           0.637371],
    "mu_err": [0.0030857, 0.0035698, 0.0018659, 0.0017131, 0.0031060, 0.0017646, 0.0018005, 0.0006486,
               0.0037483, 0.0016160],
    "window": [668957, 668957, 89185, 80185, 44543, 44543, 92846, 88146, 12407, 29207],
    "measured": [669000, 669000, 89200, 89200, 44600, 44600, 92917, 92917, 33450, 33450],
}


def read_sweep(folder):
    out = {k: [] for k in REFERENCE}
    with open(os.path.join(folder, "sweep.csv")) as f:
        for row in csv.DictReader(f):
            with open(os.path.join(folder, row["folder"], "summary.json")) as g:
                s = json.load(g)
            out["I_target"].append(float(row["Simple shear/Inertial number"]))
            out["I"].append(float(row["I"]))
            out["mu"].append(float(row["mu"]))
            out["mu_err"].append(float(row["mu_err"]))
            out["window"].append(s["n_steps"] - s["window"]["from_step"])
            out["measured"].append(float(row["Integration/Number of steps"]))
    return out


def mu(I, p):
    return p[0] + (p[1] - p[0]) / (p[2] / I + 1)


def jacobian(I, p, h=1e-7):
    cols = []
    for k in range(3):
        q = np.array(p, float)
        q[k] += h
        cols.append((mu(I, q) - mu(I, p)) / h)
    return np.array(cols).T


class Model:
    def __init__(self, ref):
        r = {k: np.array(v, float) for k, v in ref.items()}
        self.r = r
        fit = least_squares(lambda p: (mu(r["I"], p) - r["mu"]) / r["mu_err"], [0.38, 0.9, 0.5])
        self.p = fit.x
        self.dof = len(r["I"]) - 3
        self.s2 = (fit.fun ** 2).sum() / self.dof
        self.t = student_t.ppf(0.975, self.dof)
        v = r["mu_err"] ** 2 * r["window"]
        self.index = np.array([np.argmin(abs(INERTIAL_NUMBERS - i)) for i in r["I_target"]])
        self.V_mean = np.array([v[self.index == k].mean() for k in range(5)])
        self.V_max = np.array([v[self.index == k].max() for k in range(5)])
        self.J = jacobian(r["I"], self.p)

    def half_width(self, sigma2, s2=None):
        C = np.linalg.inv(self.J.T @ np.diag(1 / sigma2) @ self.J)
        return self.t * np.sqrt((self.s2 if s2 is None else s2) * C[0, 0])

    def predictions(self, strain):
        steps = np.asarray(strain, float)[self.index] * STEPS_PER_STRAIN_AT_I1 / INERTIAL_NUMBERS[self.index]
        window = WINDOW_FRACTION * steps
        rescaled = self.r["mu_err"] ** 2 * self.r["window"] / (self.r["window"] * steps / self.r["measured"])
        return (self.half_width(self.V_mean[self.index] / window),
                self.half_width(self.V_max[self.index] / window),
                self.half_width(rescaled))

    def leverage(self):
        """-d ln C_00 per 1e5 window steps of each run (its error scaled as 1/sqrt(window))."""
        s2 = self.r["mu_err"] ** 2
        C = np.linalg.inv(self.J.T @ np.diag(1 / s2) @ self.J)
        out = []
        for k in range(len(s2)):
            g = self.J[k:k + 1] / np.sqrt(s2[k])
            out.append((C @ g.T @ g @ C)[0, 0] / C[0, 0] / self.r["window"][k] * 1e5)
        return np.array(out)


def total_steps(strain):
    return 2 * ((PREPARATION + np.asarray(strain, float)) * STEPS_PER_STRAIN_AT_I1 / INERTIAL_NUMBERS).sum()


def best_split(model, budget, minimum=(6, 4, 4, 8, 8)):
    """The measured strains that minimise the pooled half-width for `budget` steps."""
    per_strain = STEPS_PER_STRAIN_AT_I1 / INERTIAL_NUMBERS
    extra = budget - total_steps(minimum)
    if extra < 0:
        return None

    def strain(x):
        w = np.exp(x)
        return np.asarray(minimum, float) + extra / 2 * w / w.sum() / per_strain

    r = minimize(lambda x: np.log(model.predictions(strain(x))[0]), np.zeros(5), method="Nelder-Mead",
                 options={"maxiter": 5000, "xatol": 1e-6, "fatol": 1e-10})
    return strain(r.x)


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--sweep", help="a run_mu_of_I_sweep.sh output folder as the noise model")
    a = ap.parse_args()
    m = Model(read_sweep(a.sweep) if a.sweep else REFERENCE)
    print(f"noise model: {a.sweep or 'reference (43caedd)'}; fit mu_s, mu_2, I_0 = {np.round(m.p, 4)}, "
          f"reduced chi^2 {m.s2:.2f}, t = {m.t:.2f}")
    print("V(I) = sigma^2 x window steps, mean (max) of the seeds:",
          ", ".join(f"{i}: {v:.3f} ({w:.3f})" for i, v, w in zip(INERTIAL_NUMBERS, m.V_mean, m.V_max)))
    print("leverage, -d ln C_00 per 1e5 window steps, per run:",
          ", ".join(f"{i}: {x:.3f}" for i, x in zip(m.r["I_target"], m.leverage())))
    print("\nmu_s 95 % half-width at reduced chi^2", round(m.s2, 2),
          "| design (strain at I = 0.02 .. 0.5) | M steps | pooled | worst seed | rescaled")
    for name, strain in DESIGNS.items():
        p = m.predictions(strain)
        print(f"{name} | {strain} | {total_steps(strain) / 1e6:.3f} | {p[0]:.5f} | {p[1]:.5f} | {p[2]:.5f}")
    print("\nbest split (pooled), at least 6 / 4 / 4 / 8 / 8 strain units:")
    for budget in (1.6e6, 1.8e6, 2.0e6, 2.2e6):
        s = best_split(m, budget)
        p = m.predictions(s)
        print(f"{budget / 1e6:.1f} M steps | {np.round(s, 1)} | {p[0]:.5f} | {p[1]:.5f} | {p[2]:.5f}")
