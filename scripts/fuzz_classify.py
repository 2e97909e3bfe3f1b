#!/usr/bin/env python3
"""Reads a libFuzzer log that ended in a finding and says whose code it lies in.

Prints one word, then the frame it rests on:
  liqcrit   the first frame below the sanitizer and fuzzer runtime is in liqcrit's own code
            (or the log has no stack to tell): a defect of this project;
  upstream  it is inside libhdf5 (or a compression library it calls): a defect of that library
            on a corrupt HDF5 file, which liqcrit cannot guard against (docs/io.md, known limits).
Used by scripts/fuzz.sh:  scripts/fuzz_classify.py build/fuzz/fuzz_netcdf.log
"""
import re
import sys

RUNTIME = re.compile(
    r"^(__interceptor_|__asan|__sanitizer|__ubsan|__lsan|__msan|fuzzer::|__libc_|__GI_|"
    r"__pthread|pthread_|raise|abort|gsignal|malloc|calloc|realloc|free|operator new|"
    r"operator delete|mem(cpy|move|set|cmp)|str[a-z]*$|__memcpy|__memmove|__strlen|"
    r"std::|__gnu_cxx::|__cxa_|_Unwind|LLVMFuzzerTestOneInput$)")
RUNTIME_MODULES = re.compile(r"/(libc\.so|libstdc\+\+\.so|libgcc_s\.so|libm\.so|ld-linux)")
# libnetcdf is not among them: liqcrit checks a classic (CDF-1/2/5) header before libnetcdf
# parses it, so a crash there is a gap in that check (as a CDF5 name length of 2^64 - 1 was).
UPSTREAM_MODULES = re.compile(r"/lib(hdf5[^/ ]*|sz|aec|z|bz2|zstd|blosc)\.so")
FRAME = re.compile(r"^\s+#\d+ 0x[0-9a-f]+(?: in (?P<fn>.+?))? \((?P<mod>[^)+]*)(?:\+0x[0-9a-f]+)?\)")
FRAME_SRC = re.compile(r"^\s+#\d+ 0x[0-9a-f]+ in (?P<fn>.+?) (?P<src>/\S+):\d+")


def frames(lines):
    """The frames of the first stack after the report's ERROR line."""
    started = False
    out = []
    for line in lines:
        if not started:
            started = "ERROR:" in line or "runtime error:" in line or "ALARM:" in line
            continue
        m = FRAME_SRC.match(line) or FRAME.match(line)
        if m:
            d = m.groupdict()
            out.append((d.get("fn") or "", d.get("mod") or d.get("src") or ""))
        elif out and not line.strip():
            break
    return out


def main():
    lines = open(sys.argv[1], errors="replace").read().splitlines()
    for fn, where in frames(lines):
        if RUNTIME.match(fn) or RUNTIME_MODULES.search(where):
            continue
        kind = "upstream" if UPSTREAM_MODULES.search(where) else "liqcrit"
        print(kind, (fn or "?") + " in " + where.rsplit("/", 1)[-1])
        return
    print("liqcrit", "no stack in the log")


if __name__ == "__main__":
    main()
