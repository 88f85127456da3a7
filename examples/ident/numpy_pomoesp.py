#!/usr/bin/python3
"""A numpy PO-MOESP with a prediction-error noise model, as an external identification method of
`vodoe run` (analysis.ident.methods):

    analysis:
      ident:
        methods: [po-moesp, {name: numpy-po-moesp, order: 3, timeout: 120,
                             command: [/usr/bin/python3, examples/ident/numpy_pomoesp.py, "{in}", "{out}"]}]

vodoe writes the flight's series to {in} (HDF5: /u T x m, /y T x l, /rate, /order, ...; README,
"Your own identification code in the runner") and reads the model back from the JSON file {out}:
A, B, C, K, innovation_cov (arrays of rows), x0 (the predictor's initial state).

The method (written from the literature, not from vodoe's C++; tests/peers/pomoesp_pe_peer.py is the
same code as a peer tool):
 1. PO-MOESP (Verhaegen & Verdult 2007, ch. 9): A, C from the column space of R32;
 2. B and x(0) by linear least squares with D = 0;
 3. K and the predictor's x(0) by prediction error (det of the residual covariance; V&V ch. 8,
    Ljung 1999 ch. 7), Sigma_e = the residuals' covariance.
Needs python3-numpy, python3-scipy and python3-h5py (Debian 12).
"""
import json
import sys

import h5py
import numpy as np
import scipy
import scipy.linalg
import scipy.optimize
import scipy.signal


def block_hankel(w, first, rows, cols):
    """Rows block i (0..rows-1), column j: w[first + i + j] (w: N x d) -> (rows*d) x cols."""
    d = w.shape[1]
    h = np.empty((rows * d, cols))
    for i in range(rows):
        h[i * d:(i + 1) * d, :] = w[first + i:first + i + cols, :].T
    return h


# ----------------------------------------------------------------------------- PO-MOESP

def po_moesp(u, y, n, s):
    """A, C, the singular values of R32 (PO-MOESP, V&V chapter 9)."""
    N, m = u.shape
    l = y.shape[1]
    cols = N - 2 * s + 1
    uf = block_hankel(u, s, s, cols)
    up = block_hankel(u, 0, s, cols)
    yp = block_hankel(y, 0, s, cols)
    yf = block_hankel(y, s, s, cols)
    stacked = np.vstack([uf, up, yp, yf])
    # RQ of `stacked` through the QR of its transpose: stacked = L Q^T with L = R^T lower triangular.
    r = np.linalg.qr(stacked.T, mode="r")
    low = r.T
    i_z = m * s
    i_yf = m * s + (m + l) * s
    r32 = low[i_yf:, i_z:i_yf]
    un, sv, _ = np.linalg.svd(r32, full_matrices=False)
    un = un[:, :n]
    c = un[:l, :]
    a = np.linalg.lstsq(un[:-l, :], un[l:, :], rcond=None)[0]
    return a, c, sv


class StateFilter:
    """x(t+1) = F x(t) + G w(t), x(0) = 0, for G = each unit vector e_i, by transfer functions
    (zI - F)^-1 e_i = adj(zI - F) e_i / det(zI - F) and scipy.signal.lfilter: the time loop runs
    in C, the same numbers as the state recursion to rounding for a stable F of low order."""

    def __init__(self, f):
        self.n = f.shape[0]
        self.den = np.poly(f)
        # num[i][k]: numerator of x_k / w_i, strictly proper (leading coefficient 0).
        self.num = [scipy.signal.ss2tf(f, np.eye(self.n)[:, [i]], np.eye(self.n), np.zeros((self.n, 1)))[0]
                    for i in range(self.n)]

    def response(self, i, w):
        """States (N x n x q) driven through direction e_i by the q signals w (N x q)."""
        return np.stack([scipy.signal.lfilter(self.num[i][k], self.den, w, axis=0) for k in range(self.n)], axis=1)

    def drive(self, w):
        """States (N x n) driven by the n-vector sequence w (N x n)."""
        x = np.zeros_like(w)
        for i in range(self.n):
            x += self.response(i, w[:, [i]])[:, :, 0]
        return x

    def powers(self, length):
        """F^t for t = 0..length-1 (length x n x n)."""
        impulse = np.zeros((length + 1, self.n))
        impulse[0] = 1.0
        out = np.zeros((length, self.n, self.n))
        for i in range(self.n):
            out[:, :, i] = self.response(i, impulse[:, [i]])[1:, :, 0]
        return out


def b_and_x0(a, c, u, y):
    """B and x(0) by least squares, D = 0 (V&V chapter 9): y(t) = C A^t x0 + sum C A^(t-1-tau) B u(tau)."""
    N, m = u.shape
    n = a.shape[0]
    l = c.shape[0]
    filt = StateFilter(a)
    p = n * m + n  # parameters: vec(B) column-major (B[i, j] -> j*n + i), then x0
    phi = np.zeros((N, l, p))
    for i in range(n):
        states = filt.response(i, u)  # d x / d B_ij for all j: N x n x m
        for j in range(m):
            phi[:, :, j * n + i] = states[:, :, j] @ c.T
    phi[:, :, n * m:] = np.einsum("ik,tkj->tij", c, filt.powers(N))
    theta = np.linalg.lstsq(phi.reshape(N * l, p), y.reshape(N * l), rcond=None)[0]
    b = theta[:n * m].reshape(m, n).T
    x0 = theta[n * m:]
    return b, x0


# ----------------------------------------------------------------------------- prediction error

def predictor_residuals(a, b, c, k, xh0, u, y, sensitivities):
    """eps (N x l) of the predictor xh(t+1) = (A - K C) xh + B u + K y, eps = y - C xh, and
    d eps / d theta (N x l x (n l + n)) when asked; theta = (vec K column-major, xh0)."""
    N = u.shape[0]
    n, l = k.shape
    filt = StateFilter(a - k @ c)
    phi = filt.powers(N)  # d xh(t) / d xh0
    xh = filt.drive(u @ b.T + y @ k.T) + phi @ xh0
    eps = y - xh @ c.T
    if not sensitivities:
        return eps, None
    # d xh(t+1) / d K_ij = F d xh(t) / d K_ij + e_i eps_j(t)
    deps = np.empty((N, l, n * l + n))
    for i in range(n):
        states = filt.response(i, eps)  # N x n x l: the sensitivities to K_ij for every j
        for j in range(l):
            deps[:, :, j * n + i] = -states[:, :, j] @ c.T
    deps[:, :, n * l:] = -np.einsum("ik,tkj->tij", c, phi)
    return eps, deps


def unpack(theta, n, l):
    k = theta[:n * l].reshape(l, n).T
    return k, theta[n * l:]


def fit_noise_model(a, b, c, u, y, x0_init, k_init=None, max_outer=60, tol=1e-10):
    n = a.shape[0]
    l = c.shape[0]
    N = u.shape[0]
    k_init = np.zeros((n, l)) if k_init is None else k_init
    theta = np.concatenate([k_init.T.reshape(n * l), x0_init])
    eps, _ = predictor_residuals(a, b, c, k_init, x0_init, u, y, False)
    v = eps.T @ eps / N
    history = []
    cache = {}

    def evaluate(th):
        key = th.tobytes()
        if key not in cache:
            cache.clear()
            k, xh0 = unpack(th, n, l)
            if np.max(np.abs(np.linalg.eigvals(a - k @ c))) >= 1.0:
                cache[key] = (None, None)
            else:
                cache[key] = predictor_residuals(a, b, c, k, xh0, u, y, True)
        return cache[key]

    for outer in range(max_outer):
        w_half = np.linalg.cholesky(np.linalg.inv(v))  # W = L L^T; residual L^T eps

        def fun(th):
            eps_t, _ = evaluate(th)
            if eps_t is None:
                return np.full(N * l, 1e30)  # an unstable predictor: rejected by the trust region
            return (eps_t @ w_half).reshape(N * l)

        def jac(th):
            eps_t, deps_t = evaluate(th)
            if eps_t is None:
                return np.zeros((N * l, theta.size))
            return np.einsum("tip,ij->tjp", deps_t, w_half).reshape(N * l, theta.size)

        sol = scipy.optimize.least_squares(fun, theta, jac=jac, method="trf", x_scale="jac", xtol=1e-14,
                                           ftol=1e-14, gtol=1e-14, max_nfev=400)
        theta = sol.x
        eps, _ = evaluate(theta)
        v_new = eps.T @ eps / N
        change = abs(np.linalg.slogdet(v_new)[1] - np.linalg.slogdet(v)[1])
        history.append(float(np.linalg.slogdet(v_new)[1]))
        v = v_new
        if change < tol and outer > 0:
            break
    k, xh0 = unpack(theta, n, l)
    eps, deps = predictor_residuals(a, b, c, k, xh0, u, y, True)
    v = eps.T @ eps / N
    # Gradient of log det V: (2/N) sum_t eps^T V^-1 d eps / d theta; zero at the optimum.
    grad = 2.0 / N * np.einsum("ti,ij,tjp->p", eps, np.linalg.inv(v), deps)
    return k, xh0, v, eps, {"outer_iterations": len(history), "log_det_history": history,
                            "gradient_norm": float(np.linalg.norm(grad))}


def fit_noise_model_multistart(a, b, c, u, y, x0_init):
    """fit_noise_model from K = 0 (when A is stable), A C^+ / 2 and A C^+; the smallest log det V."""
    deadbeat = a @ np.linalg.pinv(c)
    starts = [("zero", np.zeros_like(deadbeat)), ("half_deadbeat", 0.5 * deadbeat), ("deadbeat", deadbeat)]
    best = None
    for name, k0 in starts:
        if np.max(np.abs(np.linalg.eigvals(a - k0 @ c))) >= 1.0:
            continue
        k, xh0, v, eps, info = fit_noise_model(a, b, c, u, y, x0_init, k_init=k0)
        info["start"] = name
        logdet = np.linalg.slogdet(v)[1]
        if best is None or logdet < best[0]:
            best = (logdet, (k, xh0, v, eps, info))
    if best is None:
        raise RuntimeError("no stable starting gain")
    return best[1]



def rows(m):
    return np.atleast_2d(m).tolist()


def identify(u, y, order, block_rows):
    """The answer vodoe reads (a dict of the JSON keys) for u (T x m), y (T x l)."""
    n = order if order > 0 else 3
    a, c, sv = po_moesp(u, y, n, block_rows)
    b, x0 = b_and_x0(a, c, u, y)
    k, xh0, sigma, eps, info = fit_noise_model_multistart(a, b, c, u, y, x0)
    return {"A": rows(a), "B": rows(b), "C": rows(c), "K": rows(k), "innovation_cov": rows(sigma),
            "x0": xh0.tolist(), "singular_values": sv.tolist()}


def main():
    if len(sys.argv) != 3:
        raise SystemExit("usage: numpy_pomoesp.py IN.h5 OUT.json")
    with h5py.File(sys.argv[1], "r") as f:
        u = f["u"][()]
        y = f["y"][()]
        order = int(f["order"][()])
        block_rows = int(f.attrs["block_rows"])
    answer = identify(u, y, order, block_rows)
    with open(sys.argv[2], "w") as out:
        json.dump(answer, out)


if __name__ == "__main__":
    main()
