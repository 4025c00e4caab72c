#!/usr/bin/env python3
"""Design of the mu(I) calibration from scratch (run_mu_of_I_sweep.sh).

Predicts the 95 % half-width of mu_s of the Jop fit mu(I) = mu_s + (mu_2 -
mu_s)/(I_0/I + 1) of ten runs (five inertial numbers, two seeds each) from
the Jacobian of the fit, for the strain units measured at each inertial
number, and finds the split of a budget of DEM steps (2,000 spheres) that
makes it smallest.

Noise model, measured: the block error of a run's mu falls as 1/sqrt(steps
in its steady window), sigma^2 = V(I) / window steps, V(I) from the runs of
the two earlier designs (bench/fit/README.md): the 2026-12-17 one (main
43caedd, 12 / 4 / 4 / 25 / 15 strain units at I = 0.02 / 0.05 / 0.1 / 0.3
/ 0.5) and 6 / 14 / 4 / 50 / 36 (2026-12-25, main 8c833f5). Both started
the I = 0.02 window after 0.5 strain units of preparation, inside the
compaction of the loose start (phi 0.3 -> 0.6 at the servo's maximum rate
of one strain unit per strain unit takes >= ln 2 = 0.69; P is within 1 % of
the target after 0.83 - 0.84): V = 6.4 - 16 there, against 0.72 and 1.0 in
the same runs' time series from strain 1.0 on (the I = 0.02 values below;
the mean mu of seed 2 moves from 0.3954 to 0.4020). With 1 strain unit of
preparation at I = 0.02, the steps there constrain mu_s most, then those
at I = 0.3 and 0.5. One strain unit costs 1115 / I steps.

Two predictions of each design, t(0.975, 7) sqrt(s^2 C_00) with s^2 = 1.32
(the reduced chi^2 of both earlier fits): pooled (the mean V of the runs at
each I, window = 0.9 x the measured steps) and worst run (the largest V).
    /usr/bin/python3 bench/fit/design_mu_of_I.py [--sweep FOLDER]
--sweep: V(I), the parameters and s^2 from a run_mu_of_I_sweep.sh output
folder (its sweep.csv and point-K/summary.json, the runs' own windows), and
that sweep's errors rescaled by sqrt(its window / the new window).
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
PREPARATION = np.array([1, 1, 1, 2, 2])  # strain units, as in run_mu_of_I_sweep.sh
WINDOW_FRACTION = 0.9  # the steady window: about 90 % of the measured steps
DESIGNS = {  # measured strain units at I = 0.02, 0.05, 0.1, 0.3, 0.5 (preparation as above)
    "2026-12-17 (43caedd)": [12, 4, 4, 25, 15],
    "2026-12-25 first": [6, 14, 4, 50, 36],
    "2026-12-25 (this script's)": [8, 4, 4, 30, 26],
}
# V = mu_err^2 x window steps of every run (the runs at I = 0.1 of both
# designs are the same runs, counted once; I = 0.02: from strain 1.0 on)
NOISE = {0.02: [0.721, 0.999], 0.05: [0.310, 0.235, 0.485, 0.189], 0.1: [0.430, 0.139],
         0.3: [0.301, 0.037, 0.219, 0.198], 0.5: [0.174, 0.076, 0.221, 0.242]}
PARAMETERS = (0.3839, 0.9131, 0.5500)  # mu_s, mu_2, I_0 of the 43caedd fit
REDUCED_CHI2 = 1.32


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
    """Two runs (seeds) at each of INERTIAL_NUMBERS."""

    def __init__(self, V_mean, V_max, p=PARAMETERS, s2=REDUCED_CHI2, sweep=None):
        self.index = np.repeat(np.arange(5), 2)
        self.V_mean, self.V_max, self.p, self.s2 = np.array(V_mean), np.array(V_max), np.array(p), s2
        self.t = student_t.ppf(0.975, 7)
        self.J = jacobian(INERTIAL_NUMBERS[self.index], self.p)
        self.sweep = sweep

    def half_width(self, sigma2):
        C = np.linalg.inv(self.J.T @ np.diag(1 / sigma2) @ self.J)
        return self.t * np.sqrt(self.s2 * C[0, 0])

    def predictions(self, strain):
        """pooled, worst run[, the sweep's errors rescaled]"""
        steps = np.asarray(strain, float)[self.index] * STEPS_PER_STRAIN_AT_I1 / INERTIAL_NUMBERS[self.index]
        window = WINDOW_FRACTION * steps
        out = [self.half_width(self.V_mean[self.index] / window), self.half_width(self.V_max[self.index] / window)]
        if self.sweep:
            r = self.sweep
            out.append(self.half_width(r["mu_err"] ** 2 * r["measured"] / steps))
        return out

    def leverage(self, strain):
        """-d ln C_00 per 1e5 window steps of each I (both seeds; pooled V)."""
        steps = np.asarray(strain, float)[self.index] * STEPS_PER_STRAIN_AT_I1 / INERTIAL_NUMBERS[self.index]
        window = WINDOW_FRACTION * steps
        s2 = self.V_mean[self.index] / window
        C = np.linalg.inv(self.J.T @ np.diag(1 / s2) @ self.J)
        g = [(C @ (self.J[k:k + 1].T @ self.J[k:k + 1]) @ C)[0, 0] / s2[k] / C[0, 0] / window[k] * 1e5
             for k in range(10)]
        return np.array(g).reshape(5, 2).sum(axis=1)


def from_sweep(folder):
    r = {k: [] for k in ("I_target", "I", "mu", "mu_err", "window", "measured")}
    with open(os.path.join(folder, "sweep.csv")) as f:
        rows = sorted(csv.DictReader(f), key=lambda row: float(row["Simple shear/Inertial number"]))
    for row in rows:
        with open(os.path.join(folder, row["folder"], "summary.json")) as g:
            s = json.load(g)
        r["I_target"].append(float(row["Simple shear/Inertial number"]))
        r["I"].append(float(row["I"]))
        r["mu"].append(float(row["mu"]))
        r["mu_err"].append(float(row["mu_err"]))
        r["window"].append(s["n_steps"] - s["window"]["from_step"])
        r["measured"].append(float(row["Integration/Number of steps"]))
    r = {k: np.array(v, float) for k, v in r.items()}
    assert list(r["I_target"]) == list(np.repeat(INERTIAL_NUMBERS, 2)), "two runs at each of " + str(INERTIAL_NUMBERS)
    fit = least_squares(lambda p: (mu(r["I"], p) - r["mu"]) / r["mu_err"], [0.38, 0.9, 0.5])
    V = (r["mu_err"] ** 2 * r["window"]).reshape(5, 2)
    return Model(V.mean(axis=1), V.max(axis=1), fit.x, (fit.fun ** 2).sum() / 7, r)


def total_steps(strain):
    return 2 * ((PREPARATION + np.asarray(strain, float)) * STEPS_PER_STRAIN_AT_I1 / INERTIAL_NUMBERS).sum()


def best_split(model, budget, minimum=(4, 4, 4, 8, 8)):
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
    if a.sweep:
        m = from_sweep(a.sweep)
    else:
        m = Model([np.mean(NOISE[i]) for i in INERTIAL_NUMBERS], [np.max(NOISE[i]) for i in INERTIAL_NUMBERS])
    print(f"noise model: {a.sweep or 'NOISE'}; mu_s, mu_2, I_0 = {np.round(m.p, 4)}, s^2 = {m.s2:.2f}, "
          f"t = {m.t:.2f}")
    print("V(I) = sigma^2 x window steps, mean (largest):",
          ", ".join(f"{i}: {v:.3f} ({w:.3f})" for i, v, w in zip(INERTIAL_NUMBERS, m.V_mean, m.V_max)))
    names = "pooled | worst run" + (" | rescaled" if a.sweep else "")
    print(f"\ndesign | strain at I = 0.02 .. 0.5 | M steps | mu_s 95 % half-width: {names} | "
          "leverage -d ln C_00 per 1e5 window steps at each I")
    for name, strain in DESIGNS.items():
        p = m.predictions(strain)
        print(f"{name} | {strain} | {total_steps(strain) / 1e6:.3f} | " + " | ".join(f"{x:.5f}" for x in p),
              "|", np.round(m.leverage(strain), 3))
    print("\nbest split (pooled; at least 4 / 4 / 4 / 8 / 8 strain units):")
    for budget in (1.4e6, 1.6e6, 1.8e6, 2.0e6):
        s = best_split(m, budget)
        print(f"{budget / 1e6:.1f} M steps | {np.round(s, 1)} | " + " | ".join(f"{x:.5f}" for x in m.predictions(s)))
