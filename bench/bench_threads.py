"""Benchmark 4: thread scaling of the kick-timing scan, and its peak memory for 1e6 timings.

    python bench/bench_threads.py [--timings 40000] [--memory-timings 1000000]

Thread scaling: the same scan (scan_e5, realistic, rtol = atol = 1e-10) with 1 thread and with all
cores, best of 3 each, in this run; the ratio is what counts on a shared machine. Memory: peak RSS
of a fresh process that runs one scan of --memory-timings timings, minus the same process's RSS
before the scan, minus the output arrays' own size (energy, end, duration, somersaults, twists).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

import divecore

MEMORY_PROBE = r"""
import json, resource, sys, numpy as np, divecore
n = int(sys.argv[1])
taus = np.linspace(0, 0.1, n)
divecore.scan_e5(taus[:10])  # load everything first
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
result = divecore.scan_e5(taus)
after = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
arrays = sum(a.nbytes for a in (result.energy, result.end, result.duration, result.somersaults, result.twists))
print(json.dumps({"before_kib": before, "after_kib": after, "arrays_bytes": arrays}))
"""


def best(f, repeat=3):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timings", type=int, default=40000)
    parser.add_argument("--memory-timings", type=int, default=1_000_000)
    args = parser.parse_args()
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    taus = np.linspace(0, 0.1, args.timings)
    reference = divecore.scan_e5(taus, threads=1).energy
    print(f"{args.timings} timings, {cores} cores")
    one = best(lambda: divecore.scan_e5(taus, threads=1))
    for threads in sorted({2, cores}):
        t = best(lambda threads=threads: divecore.scan_e5(taus, threads=threads))
        same = np.array_equal(divecore.scan_e5(taus, threads=threads).energy, reference)
        print(f"threads={threads}: {1e6 * t / args.timings:7.2f} us/timing; speed-up over 1 thread {one / t:5.2f}x; "
              f"identical results: {same}")
    print(f"threads=1: {1e6 * one / args.timings:7.2f} us/timing")
    probe = subprocess.run([sys.executable, "-c", MEMORY_PROBE, str(args.memory_timings)], capture_output=True,
                           text=True, check=True)
    m = json.loads(probe.stdout)
    grown = (m["after_kib"] - m["before_kib"]) * 1024
    beyond = grown - m["arrays_bytes"]
    print(f"peak memory for {args.memory_timings} timings: RSS grew {grown / 2**20:.1f} MiB, output arrays "
          f"{m['arrays_bytes'] / 2**20:.1f} MiB, beyond them {beyond / 2**20:.1f} MiB (target < 100 MB)")


if __name__ == "__main__":
    main()
