#!/usr/bin/python3
"""Generates the input-output data sets on which tests/peers/slicot_moesp.cc runs SLICOT's
MOESP and tests/estimation/subspace_slicot_peer_test.cc runs vodoe's; written to
tests/fixtures/subspace/<name>.csv (header u1..um,y1..yl, one row per sample, %.17g).

  /usr/bin/python3 tests/peers/make_subspace_datasets.py tests/fixtures/subspace

numpy only; the systems are written out below so the data can be regenerated bit for bit
(numpy.random.default_rng(seed), PCG64).
"""
import sys
import numpy as np


def rotation_block(r, a):
    return r * np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])


def system(n, m, l, seed):
    rng = np.random.default_rng(seed)
    blocks = np.zeros((n, n))
    i = 0
    while i + 1 < n:
        blocks[i:i + 2, i:i + 2] = rotation_block(rng.uniform(0.5, 0.92), rng.uniform(0.3, 2.5))
        i += 2
    if i < n:
        blocks[i, i] = rng.uniform(0.4, 0.9)
    t = rng.standard_normal((n, n)) + 2.0 * np.eye(n)
    a = t @ blocks @ np.linalg.inv(t)
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((l, n))
    k = 0.3 * rng.standard_normal((n, l))
    return a, b, c, k, rng


def simulate(a, b, c, k, u, e):
    n = a.shape[0]
    x = np.zeros(n)
    y = np.zeros((u.shape[0], c.shape[0]))
    for t in range(u.shape[0]):
        y[t] = c @ x + e[t]
        x = a @ x + b @ u[t] + k @ e[t]
    return y


def write(path, u, y):
    m, l = u.shape[1], y.shape[1]
    header = ",".join([f"u{i + 1}" for i in range(m)] + [f"y{i + 1}" for i in range(l)])
    np.savetxt(path, np.hstack([u, y]), delimiter=",", header=header, comments="", fmt="%.17g")


def main(out):
    # name, n, m, l, samples, noise sd (innovation form, D = 0), seed
    cases = [("det_3x3_n3", 3, 3, 3, 1000, 0.0, 1),
             ("det_2x2_n4", 4, 2, 2, 600, 0.0, 2),
             ("noisy_3x3_n3", 3, 3, 3, 2000, 0.1, 3)]
    for name, n, m, l, samples, sd, seed in cases:
        a, b, c, k, rng = system(n, m, l, seed)
        u = rng.standard_normal((samples, m))
        e = sd * rng.standard_normal((samples, l))
        y = simulate(a, b, c, k, u, e)
        write(f"{out}/{name}.csv", u, y)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
