"""Kalker's linear creep coefficients C11, C22, C23, C33 interpolated in a/b and nu.

In g: piecewise linear on the table abscissa (a/b for a <= b, b/a for a > b), as in the published
tables; outside 0.1 <= g the asymptotic expressions of docs/references.md [Kalker1990] (CONTACT ``linrol``),
except C33 for a >> b, held at the table end (the quoted asymptote does not join the table).
In nu: C11, C22, C23 by quadratic Lagrange interpolation of 1/C through nu = 0, 0.25, 0.5
(CONTACT's rule); C33, tabulated at nu = 0.25 and 0.5 only, linearly in C.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail.contact.tables import C33, C33_NU, KALKER_AB, KALKER_C

_AB = KALKER_AB.copy()
_C = KALKER_C.copy()
_C33 = C33.copy()
_C33NU = C33_NU.copy()


@njit(**NO_NRT, cache=True)
def _interp_g(row, ratio):
    """Linear interpolation of one table row on the combined abscissa (a/b <= 1, then b/a)."""
    n = _AB.size
    for j in range(n - 1):
        if ratio <= _AB[j + 1]:
            x0, x1 = _AB[j], _AB[j + 1]
            if ratio > 1.0 or x1 > 1.0 + 1e-12:   # b/a branch: linear in b/a
                x0, x1, x = 1.0 / x0, 1.0 / x1, 1.0 / ratio
            else:
                x = ratio
            t = (x - x0) / (x1 - x0)
            return row[j] * (1.0 - t) + row[j + 1] * t
    return row[n - 1]


@njit(**NO_NRT, cache=True)
def _lagrange_inverse(c0, c1, c2, nu):
    """Quadratic Lagrange interpolation of 1/C through nu = 0, 0.25, 0.5."""
    l0 = (nu - 0.25) * (nu - 0.5) / 0.125
    l1 = nu * (nu - 0.5) / -0.0625
    l2 = nu * (nu - 0.25) / 0.125
    return 1.0 / (l0 / c0 + l1 / c1 + l2 / c2)


@njit(**NO_NRT, cache=True)
def _asymptotic(ratio, nu, out):
    """CONTACT's asymptotes for g = min(a/b, b/a) < 0.1 (docs/references.md [CONTACT])."""
    if ratio < 1.0:
        g = ratio
        out[0] = math.pi ** 2 / (4.0 * (1.0 - nu))
        out[1] = math.pi ** 2 / 4.0
        out[2] = math.pi * math.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
        out[3] = math.pi ** 2 / (16.0 * (1.0 - nu) * g)
    else:
        g = 1.0 / ratio
        lam = math.log(16.0 / (g * g))
        out[0] = 2.0 * math.pi / ((lam - 2.0 * nu) * g) * (1.0 + (3.0 - math.log(4.0)) / (lam - 2.0 * nu))
        d = (1.0 - nu) * lam + 2.0 * nu
        out[1] = 2.0 * math.pi / g * (1.0 + (1.0 - nu) * (3.0 - math.log(4.0)) / d) / d
        out[2] = 2.0 * math.pi / (3.0 * g ** 1.5 * ((1.0 - nu) * lam - 2.0 + 4.0 * nu))
        # the quoted C33 asymptote (docs/references.md [FR-KalkerC33], [M]) gives 0.75 at b/a = 0.1 against the
        # table's 0.47: not used; C33 is held at the table end for a >> b
        out[3] = _C33[0, -1] + (nu - _C33NU[0]) / (_C33NU[1] - _C33NU[0]) * (_C33[1, -1] - _C33[0, -1])


@njit(**NO_NRT, cache=True)
def kalker_coefficients(a_over_b, nu, out):
    """Fill out[0:4] = C11, C22, C23, C33 for semi-axis ratio a/b (a along rolling) and nu."""
    if a_over_b < _AB[0] or a_over_b > _AB[-1]:
        _asymptotic(a_over_b, nu, out)
        return
    for c in range(3):
        out[c] = _lagrange_inverse(_interp_g(_C[c, 0], a_over_b), _interp_g(_C[c, 1], a_over_b),
                                   _interp_g(_C[c, 2], a_over_b), nu)
    v0, v1 = _interp_g(_C33[0], a_over_b), _interp_g(_C33[1], a_over_b)
    out[3] = v0 + (nu - _C33NU[0]) / (_C33NU[1] - _C33NU[0]) * (v1 - v0)


def kalker_table(a_over_b: float, nu: float) -> np.ndarray:
    """Python convenience: array [C11, C22, C23, C33]."""
    out = np.empty(4)
    kalker_coefficients(float(a_over_b), float(nu), out)
    return out
