#!/usr/bin/python3
"""Runs one work-precision study (on one core by default) and records each variant's CPU time.

`liqcrit study` records each variant's wall time; on a shared machine that mostly measures the
other users. This runs `nice liqcrit study STUDY.ini --jobs 1 --out OUT -q` and, every 0.2 s,
reads the user + system CPU time of each `liqcrit simulate` process the study started
(/proc/PID/stat of its children; the variant from the process's --out argument). It writes
OUT/cpu_seconds.tsv (variant, cpu seconds, wall seconds seen), which scripts/work_precision.py
uses as the cost when present. The last poll before a process ends is at most 0.2 s old, so a
variant's CPU time is short by at most that.

With --jobs N the study runs N variants at a time (each variant is still one process on one core,
so its CPU time is its own; on a machine with N cores the runs then share its memory bandwidth).

Usage: scripts/work_precision_run.py STUDY.ini OUT [--exe build/release/apps/liqcrit] [--resume]
       [--jobs N]
"""
import argparse
import os
import re
import subprocess
import sys
import time

TICK = os.sysconf("SC_CLK_TCK")


def children(pid):
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                st = f.read()
            rest = st[st.rindex(")") + 2:].split()
            if int(rest[1]) != pid:
                continue
            with open(f"/proc/{d}/cmdline", "rb") as f:
                cmd = f.read().split(b"\0")
            cpu = (int(rest[11]) + int(rest[12])) / TICK
            out.append((int(d), [c.decode() for c in cmd], cpu))
        except (OSError, ValueError, IndexError):
            continue
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("out")
    ap.add_argument("--exe", default=os.path.join(os.path.dirname(__file__), "..", "build",
                                                  "release", "apps", "liqcrit"))
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args()
    cmd = ["nice", a.exe, "study", a.study, "--jobs", str(a.jobs), "--out", a.out, "-q"]
    if a.resume:
        cmd.append("--resume")
    study = subprocess.Popen(cmd)
    # nice execs liqcrit in place, so the study's pid is the Popen pid
    seen = {}  # variant -> [cpu, first seen, last seen]
    pat = re.compile(r"variant_(\d+)\.nc$")
    while study.poll() is None:
        for pid, argv, cpu in children(study.pid):
            v = next((int(m.group(1)) for x in argv for m in [pat.search(x)] if m), None)
            if v is None:
                continue
            now = time.monotonic()
            e = seen.setdefault(v, [0.0, now, now])
            e[0] = max(e[0], cpu)
            e[2] = now
        time.sleep(0.2)
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "cpu_seconds.tsv")
    old = {}
    if a.resume and os.path.exists(path):
        with open(path) as f:
            for line in f.read().splitlines()[1:]:
                v, c, w = line.split("\t")
                old[int(v)] = (float(c), float(w))
    for v, (c, t0, t1) in seen.items():
        old[v] = (c, t1 - t0)
    with open(path, "w") as f:
        f.write("variant\tcpu_seconds\twall_seen_seconds\n")
        for v in sorted(old):
            f.write(f"{v}\t{old[v][0]:.3f}\t{old[v][1]:.3f}\n")
    sys.exit(study.returncode)


if __name__ == "__main__":
    main()
