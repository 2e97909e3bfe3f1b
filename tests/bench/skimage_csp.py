#!/usr/bin/python3
"""The exact periodic graph surface with scikit-image's minimum-cost path (the peer a user would
otherwise reach for), on the map written by `bench_surfaces dump N K FILE`.

Recipe (cell sums, forward moves only, so every path has exactly Nx + 1 cells):
  cost C = max(P) - P >= 0; append column 0 after the last column; MCP with offsets (d, 1),
  |d| <= K; for each start row s, the cheapest path (s, 0) -> (s, Nx) minus the duplicated cell;
  best sum = Nx max(P) - min_s cost. One Dijkstra per start row: the per-start exact method.
Usage: /usr/bin/python3 skimage_csp.py FILE N K [max_starts]
Prints: sum_over_columns seconds_total starts_run (seconds extrapolated to all rows if limited).
"""
import sys
import time

import numpy as np
from skimage.graph import MCP


def main():
    path, n, k = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    max_starts = int(sys.argv[4]) if len(sys.argv) > 4 else n
    p = np.fromfile(path, dtype=np.float64).reshape(n, n)  # [z][x]
    c = p.max() - p
    arr = np.concatenate([c, c[:, :1]], axis=1)
    offsets = [(d, 1) for d in range(-k, k + 1)]
    starts = np.linspace(0, n - 1, min(max_starts, n)).astype(int) if max_starts < n else range(n)
    best = np.inf
    t0 = time.perf_counter()
    m = MCP(arr, offsets=offsets, fully_connected=False)
    for s in starts:
        costs, _ = m.find_costs([(s, 0)], [(s, n)])
        best = min(best, costs[s, n] - arr[s, n])
    elapsed = time.perf_counter() - t0
    runs = len(starts)
    total = elapsed * n / runs
    print(f"{n * p.max() - best:.17g} {total:.6g} {runs}")


if __name__ == "__main__":
    main()
