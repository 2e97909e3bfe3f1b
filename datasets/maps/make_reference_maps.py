#!/usr/bin/python3
"""Builds the reference pressure-map series shipped in datasets/maps/ (run from any folder):

    /usr/bin/python3 datasets/maps/make_reference_maps.py

band_series.nc: 60 frames of a 2D layer on the paper's fluid grid (12 rows x 35 columns of 2 mm
cells: a layer 24 mm thick and 70 mm long, as the simulator's paper scenes), sigma_n = 2.4 MPa,
written with xarray (netCDF-4, CF-1.8).
Each frame is a smooth random background (sum of a few sine modes, fixed seed) plus a horizontal
band of high excess pore pressure whose amplitude ramps up over time:

  frames  0-19  the band builds up; no plane reaches sigma_n
  frames 20-39  the band is flat: a planar liquefaction event (best plane >= sigma_n)
  frames 40-59  the band turns sinuous (amplitude 5 mm, one wavelength along the layer) and its
                plane average drops below sigma_n while its crest line still carries more
                than sigma_n: only a non-planar surface finds it

band_3d.nc: one 3D frame (16 x 12 x 16) with a tilted sinuous band, for the 3D criteria.
small_grid.csv: one 8 x 6 frame as CSV (row 0 of the file is the bottom row, z index 0).

The two netCDF maps are periodic layers (their modes wrap around along x and y) and say so with
the global attribute periodic = "yes"; the CSV grid has no `# periodic` line, so it is read as
a bounded (walled) map.
"""
import os

import numpy as np
import xarray as xr

HERE = os.path.dirname(os.path.abspath(__file__))
SIGMA_N = 2.4e6  # Pa
rng = np.random.default_rng(20261212)


def smooth_background(nz, nx, z, x, lz, lx, amplitude):
    field = np.zeros((nz, nx))
    for _ in range(6):
        kx = rng.integers(0, 4)
        kz = rng.uniform(0.5, 3.0)
        phase = rng.uniform(0, 2 * np.pi, size=2)
        field += np.outer(np.cos(2 * np.pi * kz * z / lz + phase[0]),
                          np.cos(2 * np.pi * kx * x / lx + phase[1]))
    return amplitude * field / 6.0


def band_series():
    nz, nx, d = 12, 35, 0.002
    z = (np.arange(nz) + 0.5) * d
    x = (np.arange(nx) + 0.5) * d
    lz, lx = nz * d, nx * d
    nt = 60
    time = np.arange(nt) * 0.005  # s
    width = 0.0025  # band half-width (Gaussian sd), m
    z_band = 0.012
    p = np.empty((nt, nz, nx))
    for t in range(nt):
        bg = smooth_background(nz, nx, z, x, lz, lx, 0.25e6)
        if t < 20:
            amp, wiggle = 0.6e6 + 1.0e6 * t / 19, 0.0
        elif t < 40:
            amp, wiggle = 2.0e6 + 0.15e6 * np.sin(np.pi * (t - 20) / 19), 0.0
        else:
            amp, wiggle = 2.1e6, 0.005 * min(1.0, (t - 38) / 4)
        centre = z_band + wiggle * np.sin(2 * np.pi * x / lx)
        band = amp * np.exp(-0.5 * ((z[:, None] - centre[None, :]) / width) ** 2)
        p[t] = 0.6e6 + bg + band
    ds = xr.Dataset(
        {"pore_pressure": (("time", "z", "x"), p.astype(np.float32),
                           {"units": "Pa", "long_name": "excess pore pressure",
                            "standard_name": "pore_pressure"})},
        coords={
            "time": ("time", time, {"units": "s", "long_name": "time", "axis": "T"}),
            "z": ("z", z, {"units": "m", "long_name": "height above the bottom wall",
                           "axis": "Z", "positive": "up"}),
            "x": ("x", x, {"units": "m", "long_name": "position along the layer", "axis": "X"}),
        },
        attrs={"Conventions": "CF-1.8", "title": "liqcrit reference map series: band_series",
               "sigma_n": SIGMA_N, "sigma_n_units": "Pa", "periodic": "yes",
               "source": "datasets/maps/make_reference_maps.py (synthetic, seed 20261212)"})
    enc = {"pore_pressure": {"zlib": True, "complevel": 4, "_FillValue": np.float32(np.nan)},
           "time": {"_FillValue": None}, "z": {"_FillValue": None}, "x": {"_FillValue": None}}
    ds.to_netcdf(os.path.join(HERE, "band_series.nc"), format="NETCDF4", encoding=enc)


def band_3d():
    nz, ny, nx, d = 16, 12, 16, 0.002
    z = (np.arange(nz) + 0.5) * d
    y = (np.arange(ny) + 0.5) * d
    x = (np.arange(nx) + 0.5) * d
    lx, ly = nx * d, ny * d
    centre = 0.016 + 0.006 * np.sin(2 * np.pi * x[None, :] / lx) * np.cos(2 * np.pi * y[:, None] / ly)
    p = 0.5e6 + 3.0e6 * np.exp(-0.5 * ((z[:, None, None] - centre[None]) / 0.002) ** 2)
    p[0, 0, 0] = np.nan  # one masked cell
    ds = xr.Dataset(
        {"pore_pressure": (("z", "y", "x"), p, {"units": "Pa", "long_name": "excess pore pressure"})},
        coords={"z": ("z", z, {"units": "m", "axis": "Z"}),
                "y": ("y", y, {"units": "m", "axis": "Y"}),
                "x": ("x", x, {"units": "m", "axis": "X"})},
        attrs={"Conventions": "CF-1.8", "title": "liqcrit reference map: band_3d", "sigma_n": SIGMA_N,
               "periodic": "yes"})
    enc = {"pore_pressure": {"_FillValue": np.nan}, "x": {"_FillValue": None},
           "y": {"_FillValue": None}, "z": {"_FillValue": None}}
    ds.to_netcdf(os.path.join(HERE, "band_3d.nc"), format="NETCDF4", encoding=enc)


def small_grid():
    nz, nx = 8, 6
    p = 1.0e6 + 0.2e6 * rng.standard_normal((nz, nx))
    p[5, :] = 2.6e6 + 0.05e6 * rng.standard_normal(nx)
    with open(os.path.join(HERE, "small_grid.csv"), "w") as f:
        f.write("# liqcrit small CSV grid: row 0 = bottom (z index 0), columns = x\n")
        f.write("# units: Pa\n")
        f.write("# sigma_n: 2.4e6 Pa\n")
        for row in p:
            f.write(",".join(f"{v:.1f}" for v in row) + "\n")


if __name__ == "__main__":
    band_series()
    band_3d()
    small_grid()
