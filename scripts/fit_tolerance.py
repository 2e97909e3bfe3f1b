#!/usr/bin/python3
"""Fit the liquefaction tolerance of `liqcrit analyze --tolerance` from a sheared undrained run.

Terzaghi's effective stress carries the friction: mu_a = tau / sigma_n = mu' s + b with
s = (sigma_n - <P>) / sigma_n the effective stress over sigma_n. The tolerance is the s at which
the fitted mu_a reaches the liquefaction threshold (mu_a = 0.01 by default):
    tolerance = (threshold - b) / mu'.
The fit uses the time-series records (every output.series_interval) after `--skip` seconds of
shear whose s lies in [0, --s-max]; the 95% interval comes from a moving-block bootstrap over
time (blocks of --block records), since successive records are correlated.

usage: scripts/fit_tolerance.py RUN.nc [--threshold 0.01] [--s-max 0.1] [--skip 0.002]
                                [--block 20] [--resamples 2000] [--seed 1]
"""
import argparse
import sys

import netCDF4
import numpy as np


def fit(s, mu, threshold):
    a, b = np.polyfit(s, mu, 1)
    return a, b, (threshold - b) / a


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run")
    p.add_argument("--threshold", type=float, default=0.01)
    p.add_argument("--s-max", type=float, default=0.1)
    p.add_argument("--skip", type=float, default=0.002)
    p.add_argument("--block", type=int, default=20)
    p.add_argument("--resamples", type=int, default=2000)
    p.add_argument("--seed", type=int, default=1)
    o = p.parse_args()
    with netCDF4.Dataset(o.run) as d:
        t = np.asarray(d["time"][:], dtype=float)
        mu = np.asarray(d["mu_a"][:], dtype=float)
        pm = np.asarray(d["p_mean"][:], dtype=float)
        sn = float(d.getncattr("sigma_n"))
    s = (sn - pm) / sn
    keep = (t >= o.skip) & (s >= 0) & (s <= o.s_max) & np.isfinite(mu)
    s, mu = s[keep], mu[keep]
    if s.size < 3 * o.block:
        sys.exit(f"{o.run}: only {s.size} records with 0 <= s <= {o.s_max}; nothing to fit")
    a, b, tol = fit(s, mu, o.threshold)
    rng = np.random.default_rng(o.seed)
    n, L = s.size, o.block
    starts_max = n - L + 1
    boot = []
    for _ in range(o.resamples):
        starts = rng.integers(0, starts_max, size=(n + L - 1) // L)
        idx = (starts[:, None] + np.arange(L)[None, :]).ravel()[:n]
        boot.append(fit(s[idx], mu[idx], o.threshold))
    boot = np.array(boot)
    lo, hi = np.percentile(boot, [2.5, 97.5], axis=0)
    r = np.corrcoef(s, mu)[0, 1]
    print(f"run {o.run}: {n} records (t >= {o.skip} s, 0 <= s <= {o.s_max}), sigma_n = {sn:g} Pa")
    print(f"mu_a = mu' s + b: mu' = {a:.4f} [{lo[0]:.4f}, {hi[0]:.4f}], "
          f"b = {b:.2e} [{lo[1]:.2e}, {hi[1]:.2e}], r = {r:.3f}")
    print(f"tolerance at mu_a = {o.threshold:g}: {tol:.4f} [{lo[2]:.4f}, {hi[2]:.4f}] "
          f"(95%, moving-block bootstrap, blocks of {L} records, {o.resamples} resamples)")


if __name__ == "__main__":
    main()
