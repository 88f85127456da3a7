#!/usr/bin/python3
"""Independent peer of vodoe's innovation-model identification: PO-MOESP (deterministic part) and a
prediction-error fit of the Kalman gain K and of the predictor's initial state (noise part), written
from the method in numpy/scipy, not from vodoe's C++.

Model (innovation form, no feedthrough):
    x(t+1) = A x(t) + B u(t) + K e(t),   y(t) = C x(t) + e(t),   cov e = Sigma_e.

1. PO-MOESP (Verhaegen & Verdult, Filtering and System Identification, 2007, chapter 9: the
   innovation model identified with past inputs and outputs as instrumental variables). With s
   block rows, the block-Hankel matrices of the past (U_p, Y_p: samples 0..s-1 ahead of each column) and of
   the future (U_f, Y_f: s..2s-1), the RQ factorisation
        [U_f; Z; Y_f] = [R11 0 0; R21 R22 0; R31 R32 R33] Q,      Z = [U_p; Y_p],
   gives the column space of the extended observability matrix Gamma_s as that of R32 (as the
   number of columns grows): its first n left singular vectors U_n.
   C = U_n(1:l, :), and A from the shift invariance U_n(1:(s-1)l, :) A = U_n(l+1:sl, :) in
   least squares (V&V chapter 9).
2. B and x(0) with D = 0 by linear least squares on the output equation
        y(t) = C A^t x0 + sum_{tau<t} C A^(t-1-tau) B u(tau) + v(t)
   (V&V chapter 9, as for the deterministic model), the regressors of vec(B) and x0 obtained
   by simulating the model with unit parameters.
3. The noise model by prediction error with A, B, C fixed: the predictor
        xh(t+1) = (A - K C) xh(t) + B u(t) + K y(t),   eps(t) = y(t) - C xh(t),   xh(0) = xh0,
   and theta = (vec K, xh0) minimising det((1/N) sum eps eps^T) (the prediction-error method:
   V&V chapter 8, Ljung, System Identification, 1999, chapter 7). Solved as iteratively re-weighted Gauss-Newton: minimise sum eps^T W eps with
   W = V(theta_prev)^-1 (scipy.optimize.least_squares, trust-region reflective, analytic Jacobian
   from the sensitivity recursions d xh / d theta), then W updated, until V stops changing; at the
   fixed point the gradient of log det V vanishes (it equals that of the weighted trace with
   W = V^-1). Started from three gains — K = 0 (the output-error predictor, when A is stable),
   K = A C^+ / 2 and K = A C^+ (A - K C = A (I - C^+ C) / 2 and 0 for an invertible C: stable) — and
   the fit of smallest det V kept: from K = 0 alone, a pole of A near 1 (0.9994) can stall the fit
   on the stability boundary rho(A - K C) -> 1 (2 of 208 study flights). Sigma_e = V at the
   optimum (the residuals' own covariance, divisor N).
4. E_abs of the steady-state predictor (thesis eq. 3.70) run over the whole flight from xh0:
   per axis the mean and sd (divisor N-1) of |y_i - yh_i|, and of the norm ||y - yh||_2.

With --truth F.truth.json (vodoe simulate's sidecar) it also writes the generator's model as seen
from the identification input, its minimum-phase innovation form (the steady-state Kalman
predictor of the same output noise: filter Riccati equation with Q = K Sigma K^T, S = K Sigma,
R = Sigma, iterated from a large P to the stabilising solution), the relative H2 errors of the
identified input channel G = C (zI-A)^-1 B and noise channel H = (I + C (zI-A)^-1 K) Sigma^(1/2)
against both truths, and E_abs of the true (minimum-phase) predictor from xh(0) = 0.

Usage (Debian 12: /usr/bin/python3, numpy 1.24, scipy 1.10):
    /usr/bin/python3 tests/peers/pomoesp_pe_peer.py FLIGHT.csv [--truth FLIGHT.truth.json]
        [--order 3] [--block-rows 10] [--inputs vo_x,vo_y,vo_z] [--outputs err_x,err_y,err_z]
        [--seen-from vo_position] > FLIGHT.pomoesp_pe.json
"""
import argparse
import csv
import json
import sys

import numpy as np
import scipy
import scipy.linalg
import scipy.optimize
import scipy.signal


# ----------------------------------------------------------------------------- data

def read_columns(path, names):
    with open(path, newline="") as f:
        reader = csv.reader(row for row in f if row.strip() and not row.startswith("#"))
        header = next(reader)
        index = []
        for name in names:
            if name not in header:
                raise SystemExit(f"{path}: no column '{name}' (columns: {', '.join(header)})")
            index.append(header.index(name))
        rows = [[float(r[i]) for i in index] for r in reader]
    return np.array(rows, dtype=float)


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


# ----------------------------------------------------------------------------- truth and scores

def sym_sqrt(s):
    w, v = np.linalg.eigh((s + s.T) / 2)
    return v @ np.diag(np.sqrt(np.clip(w, 0.0, None))) @ v.T


def minimum_phase_form(a, c, k, sigma, max_iter=2_000_000):
    """Steady-state Kalman predictor of w = K e, v = e: iterate the filter Riccati difference
    equation from a large P (P = 0 is a fixed point too, the non-stabilising one when A - K C is
    unstable) until it stops changing."""
    if np.max(np.abs(np.linalg.eigvals(a - k @ c))) < 1.0:
        return k.copy(), sigma.copy(), 0
    q = k @ sigma @ k.T
    s = k @ sigma
    r = sigma
    n = a.shape[0]
    p = np.eye(n) * 10.0 * max(np.trace(q), np.trace(r))
    for it in range(max_iter):
        re = c @ p @ c.T + r
        g = (a @ p @ c.T + s) @ np.linalg.inv(re)
        p_new = a @ p @ a.T + q - g @ re @ g.T
        p_new = (p_new + p_new.T) / 2
        if np.max(np.abs(p_new - p)) <= 1e-15 * max(1.0, np.max(np.abs(p))):
            p = p_new
            break
        p = p_new
    re = c @ p @ c.T + r
    g = (a @ p @ c.T + s) @ np.linalg.inv(re)
    return g, re, it + 1


def h2_norm(a, b, c, d):
    if np.max(np.abs(np.linalg.eigvals(a))) >= 1.0:
        return float("nan")
    wc = scipy.linalg.solve_discrete_lyapunov(a, b @ b.T)
    return float(np.sqrt(max(np.trace(c @ wc @ c.T + d @ d.T), 0.0)))


def rel_h2(model, truth, channel):
    """||X - X_true||_2 / ||X_true||_2, X = G (input) or H (noise), as a block-diagonal difference."""
    def parts(mod):
        a, b, c, k, sigma = mod
        if channel == "input":
            return a, b, c, np.zeros((c.shape[0], b.shape[1]))
        root = sym_sqrt(sigma)
        return a, k @ root, c, root
    a1, b1, c1, d1 = parts(model)
    a2, b2, c2, d2 = parts(truth)
    a = scipy.linalg.block_diag(a1, a2)
    b = np.vstack([b1, b2])
    c = np.hstack([c1, -c2])
    return h2_norm(a, b, c, d1 - d2) / h2_norm(a2, b2, c2, d2)


def abs_error_stats(eps):
    absval = np.abs(eps)
    norm = np.linalg.norm(eps, axis=1)
    return {"mean_abs": absval.mean(axis=0).tolist(), "sd_abs": absval.std(axis=0, ddof=1).tolist(),
            "mean_norm": float(norm.mean()), "sd_norm": float(norm.std(ddof=1))}


def rows(m):
    return np.atleast_2d(m).tolist()


# ----------------------------------------------------------------------------- main

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv")
    ap.add_argument("--truth")
    ap.add_argument("--replicate", type=int, default=0, help="the rows of this replicate (1-based) only; 0 = all")
    ap.add_argument("--order", type=int, default=3)
    ap.add_argument("--block-rows", type=int, default=10)
    ap.add_argument("--inputs", default="vo_x,vo_y,vo_z")
    ap.add_argument("--outputs", default="err_x,err_y,err_z")
    ap.add_argument("--seen-from", default="vo_position", help="the truth seen from this identification input")
    args = ap.parse_args()

    in_names = args.inputs.split(",")
    out_names = args.outputs.split(",")
    extra = ["replicate"] if args.replicate else []
    data = read_columns(args.csv, extra + in_names + out_names)
    if args.replicate:
        data = data[data[:, 0] == args.replicate, 1:]
    m = len(in_names)
    u = data[:, :m]
    y = data[:, m:]
    n, s = args.order, args.block_rows

    a, c, sv = po_moesp(u, y, n, s)
    b, x0 = b_and_x0(a, c, u, y)
    k, xh0, sigma, eps, info = fit_noise_model_multistart(a, b, c, u, y, x0)
    res_cov = eps.T @ eps / eps.shape[0]
    out = {
        "peer": "tests/peers/pomoesp_pe_peer.py (PO-MOESP, V&V 2007 ch. 9; K, xh0 by prediction error, det criterion)",
        "numpy": np.__version__, "scipy": scipy.__version__,
        "data": args.csv, "inputs": in_names, "outputs": out_names, "samples": int(u.shape[0]),
        "order": n, "block_rows": s, "feedthrough": False,
        "singular_values": sv.tolist(),
        "A": rows(a), "B": rows(b), "C": rows(c), "x0": x0.tolist(),
        "K": rows(k), "innovation_cov": rows(sigma), "predictor_x0": xh0.tolist(),
        "predictor_spectral_radius": float(np.max(np.abs(np.linalg.eigvals(a - k @ c)))),
        "eig_A_abs": sorted(np.abs(np.linalg.eigvals(a)).tolist(), reverse=True),
        "innovation_cov_ratio": (np.diag(sigma) / np.diag(res_cov)).tolist(),
        "fit": info,
        "predictor_e_abs": abs_error_stats(eps),
    }
    if args.truth:
        with open(args.truth) as f:
            tj = json.load(f)
        reps = tj["replicates"]
        rec = next(r for r in reps if r["replicate"] == args.replicate) if args.replicate else reps[0]
        ss = rec["state_space"]
        seen = ss["seen_from"][args.seen_from]
        ta, tb, tc, tk = (np.array(seen[key], dtype=float) for key in ("A", "B", "C", "K"))
        tsig = np.array(seen.get("innovation_covariance", ss["innovation_covariance"]), dtype=float)
        kmp, smp, iters = minimum_phase_form(ta, tc, tk, tsig)
        ident = (a, b, c, k, sigma)
        gen = (ta, tb, tc, tk, tsig)
        mp = (ta, tb, tc, kmp, smp)
        eps_true, _ = predictor_residuals(ta, tb, tc, kmp, np.zeros(ta.shape[0]), u, y, False)
        out["truth"] = {
            "source": args.truth, "replicate": rec["replicate"], "tav": ss.get("tav"),
            "seen_from": args.seen_from,
            "generator": {"A": rows(ta), "B": rows(tb), "C": rows(tc), "K": rows(tk), "innovation_cov": rows(tsig),
                          "predictor_spectral_radius": float(np.max(np.abs(np.linalg.eigvals(ta - tk @ tc))))},
            "minimum_phase": {"K": rows(kmp), "innovation_cov": rows(smp), "riccati_iterations": iters,
                              "predictor_spectral_radius": float(np.max(np.abs(np.linalg.eigvals(ta - kmp @ tc))))},
            "rel_h2_error": rel_h2(ident, gen, "input"),
            "rel_h2_noise_error_generator": rel_h2(ident, gen, "noise"),
            "rel_h2_noise_error_minimum_phase": rel_h2(ident, mp, "noise"),
            "true_predictor_e_abs": abs_error_stats(eps_true),
        }
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
