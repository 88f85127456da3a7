#!/usr/bin/env python3
"""NumPy peer of vodoe's overlapping Allan deviation, timed side by side with allan_bench.

The peer computes oadev the way allantools does (allantools.oadev -> calc_adev_phase): the
phase x = cumsum(y)/rate, then for each averaging factor m of the octave grid
    v = x[2m:] - 2*x[m:-m] + x[:-2m];  avar = sum(v*v) / (2 * n * tau^2)
as vectorised NumPy array expressions. It writes the same 10^6-sample series (standard normal,
numpy default_rng(42)) as raw float64 to a temporary file, times the peer in-process
(best of --repeat), runs the C++ benchmark BM_OadevOctaveSharedSeries on that file, prints the
largest relative difference of the two sets of deviations, both times and the ratio.

Usage (from the source root, after building the release preset's allan_bench):
    /usr/bin/python3 bench/peers/allan_numpy.py --bench build/release/bench/allan_bench
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def oadev_numpy(y, rate, ms):
    x = np.concatenate(([0.0], np.cumsum(y))) / rate  # phase, as allantools frequency2phase
    out = []
    for m in ms:
        tau = m / rate
        v = x[2 * m:] - 2.0 * x[m:-m] + x[:-2 * m]
        n = v.size
        out.append(np.sum(v * v) / (2.0 * n * tau * tau))
    return np.sqrt(np.array(out))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bench", required=True, help="path of the allan_bench executable")
    p.add_argument("--samples", type=int, default=1_000_000)
    p.add_argument("--repeat", type=int, default=7)
    a = p.parse_args()
    rate = 100.0
    y = np.random.default_rng(42).standard_normal(a.samples)
    ms = [1 << k for k in range(64) if (1 << k) <= a.samples // 2]
    best = float("inf")
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        dev = oadev_numpy(y, rate, ms)
        best = min(best, time.perf_counter() - t0)
    with tempfile.NamedTemporaryFile(suffix=".f64", delete=False) as f:
        y.astype("<f8").tofile(f)
        path = f.name
    try:
        env = dict(os.environ, VODOE_ALLAN_SERIES=path)
        res = subprocess.run([a.bench, "--benchmark_filter=BM_OadevOctaveSharedSeries",
                              "--benchmark_format=json", "--benchmark_repetitions=5",
                              "--benchmark_report_aggregates_only=true"],
                             env=env, check=True, capture_output=True, text=True)
        bench = json.loads(res.stdout)["benchmarks"]
        cpp = {b["aggregate_name"]: b for b in bench if b.get("run_type") == "aggregate"}
        counters = cpp["median"]
        ours = np.array([counters[f"adev_m{m}"] for m in ms])
        worst = float(np.max(np.abs(ours / dev - 1.0)))
    finally:
        os.unlink(path)
    cpp_ms = cpp["median"]["real_time"]  # unit: ms (the benchmark sets kMillisecond)
    cpp_cpu_ms = cpp["median"]["cpu_time"]
    print(f"samples {a.samples}, octave grid {len(ms)} taus, numpy {np.__version__}")
    print(f"numpy oadev (best of {a.repeat}): {best * 1e3:.2f} ms; largest relative difference of the deviations: {worst:.2e}")
    print(f"vodoe oadev (median of 5): {cpp_ms:.2f} ms wall, {cpp_cpu_ms:.2f} ms cpu")
    print(f"ratio numpy / vodoe: {best * 1e3 / cpp_ms:.1f}x (wall), {best * 1e3 / cpp_cpu_ms:.1f}x (vs cpu)")


if __name__ == "__main__":
    sys.exit(main())
