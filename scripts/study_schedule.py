#!/usr/bin/env python3
"""Scheduling simulation of `liqcrit study` on many ranks, from measured variant times.

Reads the done variants of one or more study indexes (study.nc: wall_seconds, estimated_steps),
draws a study of RANKS x --per-rank variants from them (with replacement, fixed seed), and
replays the scheduler: variants in order of estimated cost (longest first, as `study` does; or
in random order for comparison), each given to the first free rank, costing --overhead seconds
of scheduling on top of its run (process start, the summary of its run file, two messages).

Prints per rank count: the efficiency sum(run times) / (ranks x makespan), and the tail: the
share of the makespan during which some rank already sits idle at the end.

Usage: scripts/study_schedule.py STUDY.nc [...] [--ranks 1,2,64,256,1024] [--per-rank 4]
       [--overhead 0.2] [--seed 1]
"""
import argparse
import heapq
import sys

import netCDF4
import numpy as np


def measured(paths):
    wall, est = [], []
    for p in paths:
        with netCDF4.Dataset(p) as d:
            s = d["status"][:]
            w = d["wall_seconds"][:]
            e = d["estimated_steps"][:]
            for k in range(len(s)):
                if s[k] == 1:
                    wall.append(float(w[k]))
                    est.append(float(e[k]) * (1.5 if "fluid.model=none" not in
                                              str(d["overrides"][k]) else 1.0))
    if not wall:
        sys.exit("no done variants in " + ", ".join(paths))
    return np.array(wall), np.array(est)


def replay(times, order, ranks, overhead):
    free = [(0.0, r) for r in range(ranks)]
    heapq.heapify(free)
    ends = np.zeros(ranks)
    for k in order:
        t, r = heapq.heappop(free)
        t += overhead + times[k]
        ends[r] = t
        heapq.heappush(free, (t, r))
    makespan = ends.max()
    return times.sum() / (ranks * makespan), (makespan - ends.min()) / makespan


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("index", nargs="+")
    ap.add_argument("--ranks", default="1,2,64,128,256,512,1024")
    ap.add_argument("--per-rank", type=int, default=4)
    ap.add_argument("--overhead", type=float, default=0.2)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    wall, est = measured(a.index)
    rng = np.random.default_rng(a.seed)
    print(f"{len(wall)} measured variants: run times {wall.min():.2f}-{wall.max():.2f} s "
          f"(mean {wall.mean():.2f}); overhead {a.overhead} s per variant; "
          f"{a.per_rank} variants per rank")
    print("| ranks | variants | efficiency (longest first) | tail | efficiency (random order) |")
    print("|---|---|---|---|---|")
    for ranks in [int(r) for r in a.ranks.split(",")]:
        n = ranks * a.per_rank
        pick = rng.integers(0, len(wall), n)
        times, costs = wall[pick], est[pick]
        longest = np.argsort(-costs, kind="stable")
        e1, tail = replay(times, longest, ranks, a.overhead)
        e2, _ = replay(times, rng.permutation(n), ranks, a.overhead)
        print(f"| {ranks} | {n} | {e1:.3f} | {tail:.3f} | {e2:.3f} |")


if __name__ == "__main__":
    main()
