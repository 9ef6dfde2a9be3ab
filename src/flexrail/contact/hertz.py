"""Hertz normal contact: Zhai's empirical constant, the general Hertz solution, the nonlinear spring.

Normal force (Zhai, docs/references.md [Zhai2020]): P = (delta / G)^(3/2) for delta > 0, else 0.

General Hertz (two identical elastic bodies, E, nu), principal relative curvatures A, B > 0:
the ellipse ratio k = b/a (a along the smaller curvature) solves

    B'/A' = [E(e) / k^2 - K(e)] / [K(e) - E(e)],   e^2 = 1 - k^2   (A' <= B'),

with K, E the complete elliptic integrals (computed here by the arithmetic-geometric mean). Then
(Timoshenko & Goodier; docs/references.md [TimoshenkoGoodier1951]) m = (2 E(e) / (pi k^2))^(1/3), n = (2 E(e) k / pi)^(1/3),
a = m c, b = n c, c = [3 N / (4 E* (A + B))]^(1/3), 1/E* = 2 (1 - nu^2) / E, and the approach
delta = p0 b K(e) / E* with p0 = 3 N / (2 pi a b), i.e. delta = G N^(2/3) with
G = G8 [(1.5 (1 - nu^2) / E)^2 (A + B)]^(1/3). The published m, n, G8 tables are the tests' reference.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT

TREAD_CONICAL, TREAD_WORN = 0, 1


@njit(**NO_NRT, cache=True)
def hertz_constant_zhai(radius, tread):
    """Zhai's G [m/N^(2/3)] for wheel radius [m]: tread 0 conical 4.57 R^-0.149e-8, 1 worn 3.86 R^-0.115e-8."""
    if tread == TREAD_CONICAL:
        return 4.57e-8 * radius ** -0.149
    return 3.86e-8 * radius ** -0.115


@njit(**NO_NRT, cache=True)
def hertz_normal_force(penetration, G):
    """P = (delta / G)^1.5 [N] for delta > 0, 0 when the wheel lifts."""
    if penetration <= 0.0:
        return 0.0
    return (penetration / G) ** 1.5


@njit(**NO_NRT, cache=True)
def _elliptic_ke(k):
    """Complete elliptic integrals K(e), E(e) for modulus e = sqrt(1 - k^2), via the AGM."""
    a, b = 1.0, k
    c2sum, power = 0.5 * (1.0 - k * k), 0.5     # sum 2^(n-1) c_n^2, c_0^2 = e^2
    for _ in range(40):
        an = 0.5 * (a + b)
        cn = 0.5 * (a - b)
        b = math.sqrt(a * b)
        a = an
        power *= 2.0
        c2sum += power * cn * cn
        if cn < 1e-16:
            break
    kk = math.pi / (2.0 * a)
    return kk, kk * (1.0 - c2sum)


@njit(**NO_NRT, cache=True)
def _ratio_of_k(k):
    kk, ee = _elliptic_ke(k)
    return (ee / (k * k) - kk) / (kk - ee)


@njit(**NO_NRT, cache=True)
def ellipse_ratio(curvature_ratio):
    """k = b/a <= 1 of the Hertz ellipse for B'/A' = curvature_ratio >= 1 (bisection in log k)."""
    if curvature_ratio <= 1.0 + 1e-12:
        return 1.0
    lo, hi = -12.0, -1e-9          # log k; the ratio decreases monotonically in k
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if _ratio_of_k(math.exp(mid)) > curvature_ratio:
            lo = mid
        else:
            hi = mid
    return math.exp(0.5 * (lo + hi))


MAX_CURVATURE_RATIO = 1e5


@njit(**NO_NRT, cache=True)
def _clamp(A, B):
    """Keep both relative curvatures positive: the smaller one at least 1/MAX_CURVATURE_RATIO of the larger."""
    big = max(A, B, 1e-12)
    return max(A, big / MAX_CURVATURE_RATIO), max(B, big / MAX_CURVATURE_RATIO)


@njit(**NO_NRT, cache=True)
def hertz_coefficients(A, B):
    """(m, n, G8, swapped): Hertz coefficients for relative curvatures A, B > 0.

    m goes with the semi-axis along the *smaller* curvature. ``swapped`` is True when that is B,
    i.e. when the major semi-axis is across (lateral) instead of along x. A conformal contact with
    B <= 0 (outside Hertz theory) is clamped to B'/A' = 1e5 (documented limitation).
    """
    A, B = _clamp(A, B)
    small, big = (A, B) if A <= B else (B, A)
    k = ellipse_ratio(big / small)
    kk, ee = _elliptic_ke(k)
    m = (2.0 * ee / (math.pi * k * k)) ** (1.0 / 3.0)
    n = (2.0 * ee * k / math.pi) ** (1.0 / 3.0)
    # delta / [(1.5(1-nu^2)/E)^2 (A+B) N^2]^(1/3) = (2/pi) K / m   (from delta = p0 b K / E*)
    g8 = 2.0 * kk / (math.pi * m)
    return m, n, g8, A > B


def _coefficient_table(n=4001, log_max=12.0):
    """m, n, G8 of the exact solution on a uniform grid of log(B'/A') in [0, log_max]."""
    x = np.linspace(0.0, log_max, n)
    tab = np.empty((3, n))
    for i, xi in enumerate(x):
        tab[0, i], tab[1, i], tab[2, i], _ = hertz_coefficients(1.0, math.exp(xi))
    return np.array([0.0, x[1] - x[0], n]), tab


_GRID, _TAB = _coefficient_table()


@njit(**NO_NRT, cache=True)
def hertz_coefficients_fast(A, B):
    """As :func:`hertz_coefficients`, interpolated (linear in log(B'/A'), 3e-3 steps; relative
    error < 1e-6) from the exact solution; ratios beyond e^12 are clamped."""
    A, B = _clamp(A, B)
    small, big = (A, B) if A <= B else (B, A)
    x = math.log(big / small) / _GRID[1]
    x = min(x, _GRID[2] - 1.000001)
    i = int(x)
    t = x - i
    m = _TAB[0, i] * (1.0 - t) + _TAB[0, i + 1] * t
    n = _TAB[1, i] * (1.0 - t) + _TAB[1, i + 1] * t
    g8 = _TAB[2, i] * (1.0 - t) + _TAB[2, i + 1] * t
    return m, n, g8, A > B


@njit(**NO_NRT, cache=True)
def hertz_constant(A, B, E, nu):
    """General Hertz G [m/N^(2/3)] from the principal relative curvatures A, B [1/m]."""
    A, B = _clamp(A, B)
    m, n, g8, _ = hertz_coefficients_fast(A, B)
    return g8 * ((1.5 * (1.0 - nu * nu) / E) ** 2 * (A + B)) ** (1.0 / 3.0)


@njit(**NO_NRT, cache=True)
def hertz_semi_axes(A, B, N, E, nu):
    """Semi-axes (a, b) [m]: a along x (rolling, curvature A), b across (curvature B)."""
    if N <= 0.0:
        return 0.0, 0.0
    A, B = _clamp(A, B)
    m, n, g8, swapped = hertz_coefficients_fast(A, B)
    estar = E / (2.0 * (1.0 - nu * nu))
    c = (3.0 * N / (4.0 * estar * (A + B))) ** (1.0 / 3.0)
    if swapped:
        return n * c, m * c
    return m * c, n * c
