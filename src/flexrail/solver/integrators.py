"""Explicit integrators, registered as data with their declared order of accuracy.

Zhai's two-step method (docs/references.md [Zhai1996]): with the accelerations A_n, A_{n-1},

    X_{n+1} = X_n + V_n dt + (1/2 + psi) A_n dt^2 - psi A_{n-1} dt^2
    V_{n+1} = V_n + (1 + phi) A_n dt - phi A_{n-1} dt
    A_{n+1} = M^-1 F(X_{n+1}, V_{n+1}, t_{n+1})

with psi = phi = 1/2, and psi = phi = 0 on the first step (no A_{-1}). The scheme is explicit;
all nonlinear forces are evaluated at the predicted state. Stability for psi = phi = 1/2:
omega_max dt <= 2 (undamped; somewhat less with damping), see :func:`stability_limit`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT


@dataclass(frozen=True)
class Scheme:
    """An explicit two-step scheme of the Zhai family."""

    name: str
    psi: float
    phi: float
    order: int  # declared global order of accuracy (checked by a test)
    stability_omega_dt: float  # largest undamped omega*dt with spectral radius <= 1


SCHEMES = {"zhai": Scheme("zhai", 0.5, 0.5, 2, 2.0)}


def get_scheme(name: str) -> Scheme:
    """The registered scheme ``name``."""
    if name not in SCHEMES:
        raise KeyError(f"unknown scheme {name!r}; registered: {', '.join(SCHEMES)}")
    return SCHEMES[name]


@njit(**NO_NRT, cache=True)
def zhai_predict(x, v, a, a_prev, dt, psi, phi):
    """In place: advance displacements x and velocities v by one Zhai predictor step."""
    c1, c2 = (0.5 + psi) * dt * dt, psi * dt * dt
    d1, d2 = (1.0 + phi) * dt, phi * dt
    for i in range(x.size):
        x[i] += v[i] * dt + c1 * a[i] - c2 * a_prev[i]
        v[i] += d1 * a[i] - d2 * a_prev[i]


def stability_limit(omega_max: float, damping_ratio: float = 0.0, scheme: str = "zhai") -> float:
    """Largest stable dt for a system whose highest circular frequency is ``omega_max``.

    The undamped bound 2/omega_max is reduced by the spectral radius of the SDOF amplification
    matrix with the given damping ratio, found numerically (docs/references.md [FR-ZhaiStability]).
    """
    s = get_scheme(scheme)
    lo, hi = 0.0, s.stability_omega_dt
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if spectral_radius(mid, damping_ratio, s) <= 1.0 + 1e-12 else (lo, mid)
    return lo / omega_max


def spectral_radius(omega_dt: float, zeta: float, scheme: Scheme) -> float:
    """Spectral radius of the scheme applied to x'' + 2 zeta w x' + w^2 x = 0 (w dt = omega_dt)."""
    w, dt = omega_dt, 1.0
    psi, phi = scheme.psi, scheme.phi
    # state (x_n, v_n, a_{n-1}) -> (x_{n+1}, v_{n+1}, a_n) with a_n = -w^2 x_n - 2 zeta w v_n
    a_of = np.array([-w * w, -2 * zeta * w, 0.0])
    x_row = np.array([1.0, dt, 0.0]) + (0.5 + psi) * dt * dt * a_of - np.array([0, 0, psi * dt * dt])
    v_row = np.array([0.0, 1.0, 0.0]) + (1 + phi) * dt * a_of - np.array([0, 0, phi * dt])
    amp = np.vstack([x_row, v_row, a_of])
    return float(np.max(np.abs(np.linalg.eigvals(amp))))
