# SPDX-License-Identifier: MIT
"""Closed forms of the inextensible elastica for the load-deflection figures (numpy only).

Clamped-free column under a compressive end load P (Euler's elastica past buckling), tip
rotation alpha, k = sin(alpha / 2):
    P / P_cr = (2 K(k) / pi)^2,  P_cr = pi^2 EI / (4 L^2),  lateral tip deflection d / L = 2 k / K(k),
    axial shortening (L - x_tip) / L = 2 - 2 E(k) / K(k).
Cantilever under a transverse dead tip load P (Bisshopp and Drucker 1945), tip rotation t0,
k^2 = (1 + sin t0) / 2, sin phi1 = 1 / (k sqrt 2), dF = K(k) - F(phi1, k), dE = E(k) - E(phi1, k):
    sqrt(P L^2 / EI) = dF,  transverse tip deflection d / L = 1 - 2 dE / dF,
    axial tip position x_tip / L = sqrt(2 sin t0) / dF.
K is the arithmetic-geometric mean K(k) = pi / (2 AGM(1, sqrt(1 - k^2))); the incomplete
integrals over [phi1, pi/2] have smooth integrands (k < 1) and are taken by Gauss-Legendre
quadrature (GAUSS_POINTS points: rounding-level accuracy for k^2 <= 0.999).
"""
import math

import numpy as np

GAUSS_POINTS = 64


def agm(a, b):
    for _ in range(64):  # quadratic convergence: a handful of steps reach rounding
        if abs(a - b) <= 4e-16 * abs(a):
            break
        a, b = 0.5 * (a + b), math.sqrt(a * b)
    return 0.5 * (a + b)


def ellipk(k):
    """The complete elliptic integral of the first kind K(k), modulus k in [0, 1)."""
    return math.pi / (2.0 * agm(1.0, math.sqrt(1.0 - k * k)))


def _integrals(k, lo, hi):
    """F and E of modulus k between amplitudes lo and hi, by Gauss-Legendre quadrature."""
    x, w = np.polynomial.legendre.leggauss(GAUSS_POINTS)
    phi = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
    root = np.sqrt(1.0 - (k * np.sin(phi)) ** 2)
    half = 0.5 * (hi - lo)
    return half * float(np.sum(w / root)), half * float(np.sum(w * root))


def ellipe(k):
    """The complete elliptic integral of the second kind E(k)."""
    return _integrals(k, 0.0, 0.5 * math.pi)[1]


def column_postbuckling(alpha):
    """(P / P_cr, lateral d / L, shortening / L) of the clamped-free elastica, tip rotation alpha."""
    k = math.sin(0.5 * alpha)
    kk = ellipk(k)
    return (2.0 * kk / math.pi) ** 2, 2.0 * k / kk, 2.0 - 2.0 * ellipe(k) / kk


def _cantilever(t0):
    k = math.sqrt(0.5 * (1.0 + math.sin(t0)))
    phi1 = math.asin(min(1.0, 1.0 / (k * math.sqrt(2.0))))
    df, de = _integrals(k, phi1, 0.5 * math.pi)
    return df, de


def cantilever_curve(t0):
    """(P L^2 / EI, transverse d / L, x_tip / L) at the tip rotation t0 in (0, pi/2)."""
    df, de = _cantilever(t0)
    return df * df, 1.0 - 2.0 * de / df, math.sqrt(2.0 * math.sin(t0)) / df


def cantilever_tip_load(load):
    """(tip rotation t0 [rad], transverse d / L, x_tip / L) for P L^2 / EI = load (> 0)."""
    target = math.sqrt(load)
    lo, hi = 0.0, 0.5 * math.pi * (1.0 - 1e-12)
    for _ in range(200):  # bisection: dF grows with t0 from 0 to infinity
        mid = 0.5 * (lo + hi)
        if _cantilever(mid)[0] < target:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-15:
            break
    t0 = 0.5 * (lo + hi)
    df, de = _cantilever(t0)
    return t0, 1.0 - 2.0 * de / df, math.sqrt(2.0 * math.sin(t0)) / df
