#!/usr/bin/python3
"""The percolation criterion against the surface search, in C++ loops (minimum of 5 rounds):
a 1024 x 1024 noise map and a paper-size 12 x 35 frame.
  PYTHONPATH=build/release/python python/bench/bench_percolation.py
"""
import numpy as np
from liqcrit import _liqcrit
rng=np.random.default_rng(5); zb=(np.arange(1024)+0.5)
big=rng.uniform(0,3e6,(1024,1024))
z=(np.arange(12)+0.5)*0.002; x=(np.arange(35)+0.5)*0.002; small=rng.uniform(0,3e6,(12,35))
print("1024x1024 surface, percolation (ms):", [round(min(_liqcrit._cpp_seconds_per_call(big, zb, zb, 3, n) for _ in range(5))*1e3,1) for n in ('surface','percolation')],
      "12x35 percolation (us):", round(min(_liqcrit._cpp_seconds_per_call(small, z, x, 3000, 'percolation') for _ in range(5))*1e6,2))
