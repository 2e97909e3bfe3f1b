#!/usr/bin/env python3
"""The undrained run against the seed paper's Figure 1 (docs/validation.md).

For a run of datasets/scenes/undrained.ini (a sealed layer, lumped pressure): the mean pore
pressure rises to sigma_n, the friction falls to zero, and the onset comes when the layer has
compacted by beta Phi sigma_n. In the lumped model dP = -d(eps_v) / (beta Phi) (grains rigid,
pore volume change = layer volume change), so the volumetric strain at which P reaches sigma_n is
eps* = -beta Phi sigma_n, with Phi the storage porosity (3D-equivalent by default:
Phi_3D = 1 - 0.8574 (1 - Phi_2D)^(3/2)).

Prints: the onset (first record with p_mean >= (1 - tol) sigma_n), p_mean / sigma_n and mu_a
after it (mean and range), the volumetric strain at onset against -beta Phi sigma_n with Phi from
the porosity at the shear start and at onset.

Usage: scripts/undrained_check.py RUN.nc [--tolerance 0.04]
"""
import argparse

import netCDF4
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--tolerance", type=float, default=0.04)
    a = ap.parse_args()
    d = netCDF4.Dataset(a.run)
    t = d["time"][:]
    p = d["p_mean"][:]
    mu = d["mu_a"][:]
    ev = d["volumetric_strain"][:]
    phi2 = d["porosity"][:]
    s = float(d.getncattr("sigma_n"))
    scene = dict(l.split(" = ", 1) for l in d.getncattr("scene").splitlines() if " = " in l)
    beta = float(scene.get("compressibility", 4.5e-10))
    storage = scene.get("storage_porosity", "3d")
    phi = (lambda f: 1 - 0.8574 * (1 - f) ** 1.5) if storage == "3d" else (lambda f: f)
    on = np.nonzero(s - p <= a.tolerance * s)[0]
    if len(on) == 0:
        print(f"{a.run}: p_mean never reaches (1 - {a.tolerance}) sigma_n (max {p.max() / s:.3f})")
        return
    k = on[0]
    after = slice(k, None)
    print(f"{a.run}: {len(t)} records; onset at t = {t[k]:.4g} s (record {k})")
    print(f"  after onset: p_mean / sigma_n mean {np.mean(p[after]) / s:.4f} "
          f"[{np.min(p[after]) / s:.4f}, {np.max(p[after]) / s:.4f}], "
          f"mu_a mean {np.mean(mu[after]):.4f} [{np.min(mu[after]):.4f}, {np.max(mu[after]):.4f}]")
    print(f"  before onset: mu_a mean {np.mean(mu[:k]):.4f}")
    for label, f in (("shear start", phi2[0]), ("onset", phi2[k])):
        expect = -beta * phi(f) * s
        print(f"  volumetric strain at onset {ev[k]:.4e}; -beta Phi sigma_n = {expect:.4e} with "
              f"Phi_{storage} = {phi(f):.4f} (Phi_2D = {f:.4f} at the {label}); "
              f"ratio {ev[k] / expect:.4f}")


if __name__ == "__main__":
    main()
