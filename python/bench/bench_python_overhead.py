#!/usr/bin/python3
"""Per-call cost of the Python module against the C++ call on the same data, in one process.

  PYTHONPATH=build/release/python python/bench/bench_python_overhead.py [--repeats N]

1. A paper-size frame (12 x 35 cells, the drained layer's grid): liqcrit.surface() and
   liqcrit.planar() against the same criteria list evaluated in a C++ loop (no Python in it).
2. A 1024 x 1024 map: a one-shot call (new workspace, as every command-line call and most
   Python calls are) against the warm search (workspace reused), both in C++.
Times are the minimum over 5 rounds of N calls (the usual noise filter on a shared machine).
"""
import argparse
import time

import numpy as np

import liqcrit
from liqcrit import _liqcrit


def per_call(f, n, rounds=5):
    best = float("inf")
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        best = min(best, (time.perf_counter() - t0) / n)
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2000)
    o = ap.parse_args()
    rng = np.random.default_rng(20261216)
    p = rng.uniform(0.0, 3e6, (12, 35))
    z = (np.arange(12) + 0.5) * 0.002
    x = (np.arange(35) + 0.5) * 0.002
    for name, fn in (("surface", liqcrit.surface), ("planar", liqcrit.planar)):
        py = per_call(lambda: fn(p, sigma_n=2.4e6, spacing=(0.002, 0.002)), o.repeats)
        cpp = min(_liqcrit._cpp_seconds_per_call(p, z, x, o.repeats, name) for _ in range(5))
        print(f"12 x 35, liqcrit.{name}(): {py * 1e6:8.1f} us per call; C++ {cpp * 1e6:7.1f} us; "
              f"overhead {(py - cpp) * 1e6:6.1f} us ({py / cpp:4.2f}x the C++ time)")
    big = rng.uniform(0.0, 3e6, (1024, 1024))
    zb = (np.arange(1024) + 0.5) * 0.002
    warm = min(_liqcrit._cpp_seconds_per_call(big, zb, zb, 5, "surface") for _ in range(3))
    # Cold: a new spacing each call misses the workspace cache (a new search, first touch).
    spacings = iter(0.002 * (1 + 1e-9 * k) for k in range(1000))
    cold = per_call(lambda: liqcrit.surface(big, sigma_n=2.4e6, spacing=(next(spacings),) * 2),
                    3, 3)
    print(f"1024 x 1024: one-shot (cold) liqcrit.surface() {cold * 1e3:7.1f} ms; warm C++ loop "
          f"{warm * 1e3:7.1f} ms ({cold / warm:4.2f}x)")


if __name__ == "__main__":
    main()
