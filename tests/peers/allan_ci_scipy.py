#!/usr/bin/env python3
"""Cosine-integral fixture for tests/estimation/allan_noise_terms_test.cc.

Peer: SciPy's scipy.special.sici (Cephes), independent of vodoe's Boost-quadrature Ci.
Run:  /usr/bin/python3 tests/peers/allan_ci_scipy.py > tests/fixtures/allan/cosine_integral_scipy.csv
"""
import scipy
import scipy.special

xs = [1e-3, 0.1, 0.5, 1.0, 2.0, 3.9, 4.0, 4.1, 5.0, 10.0, 20.0, 57.3, 100.0, 1000.0, 12345.6]
print(f"# scipy {scipy.__version__} scipy.special.sici(x)[1]")
print("x,ci")
for x in xs:
    print(f"{x!r},{scipy.special.sici(x)[1]!r}")
