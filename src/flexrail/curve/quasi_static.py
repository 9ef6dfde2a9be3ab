"""Quasi-static quantities of a vehicle on a canted curve at speed v (SI; docs/theory/curves.md).

Signs: kappa is the signed curvature (+ right-hand), h the signed cant and phi = asin(h / e) the signed
cant angle (both + for a right-hand curve's normal cant), e the cant base (2 b0,
:func:`flexrail.curve.geometry.cant_base`), g = flexrail.constants.GRAVITY (9.81 m/s^2, the value of the
vehicle's loads, so that these formulas describe the simulated vehicle). For a left-hand curve every signed result
changes sign with kappa, h and phi; magnitudes are the same.

* cant deficiency (EN 13803 definition with e = 2 b0):      h_d = e v^2 kappa / g - h        [m]
* uncompensated lateral acceleration in the track plane:     a_q = v^2 kappa cos(phi) - g sin(phi)   (exact)
  (the centripetal acceleration v^2 kappa is horizontal; its component along the canted track's lateral axis
  is v^2 kappa cos(phi), gravity's is g sin(phi)); linearised (cos phi -> 1): a_q ~ v^2 kappa - g sin(phi)
  = v^2 kappa - g h / e = g h_d / e exactly, since sin(phi) = h / e.
* balancing (equilibrium) speed, a_q = 0:  exact v_b = sqrt(g R tan(phi)) = sqrt(g R h / sqrt(e^2 - h^2));
  small-angle v_b = sqrt(g R h / e).
* load normal to the track plane per unit mass: g cos(phi) + v^2 kappa sin(phi).
"""

from __future__ import annotations

import numpy as np

from flexrail.constants import GRAVITY as G  # [m/s^2]


def _check_base(e: float) -> float:
    e = float(e)
    if not e > 0:
        raise ValueError(f"cant base e must be a positive length in m, got {e!r}")
    return e


def cant_deficiency(speed, kappa, cant, cant_base: float, g: float = G):
    """h_d = e v^2 kappa / g - h [m] (signed like kappa; negative = cant excess)."""
    e = _check_base(cant_base)
    return e * np.asarray(speed, float) ** 2 * np.asarray(kappa, float) / g - np.asarray(cant, float)


def equilibrium_cant(speed, kappa, cant_base: float, g: float = G):
    """Cant h with zero cant deficiency, e v^2 kappa / g [m] (the small-angle form; the exact h with a_q = 0 is
    e sin(atan(v^2 kappa / g)))."""
    e = _check_base(cant_base)
    return e * np.asarray(speed, float) ** 2 * np.asarray(kappa, float) / g


def uncompensated_acceleration(speed, kappa, phi, g: float = G, *, exact: bool = True):
    """a_q [m/s^2] in the track plane, + toward the curve's centre side for a right-hand curve (+Y).

    ``exact``: v^2 kappa cos(phi) - g sin(phi); else v^2 kappa - g sin(phi) (cos phi -> 1), which is g h_d / e.
    """
    v2k = np.asarray(speed, float) ** 2 * np.asarray(kappa, float)
    phi = np.asarray(phi, float)
    if exact:
        return v2k * np.cos(phi) - g * np.sin(phi)
    return v2k - g * np.sin(phi)


def normal_acceleration(speed, kappa, phi, g: float = G):
    """Acceleration the rails carry normal to the track plane per unit mass, g cos(phi) + v^2 kappa sin(phi)."""
    return g * np.cos(np.asarray(phi, float)) + np.asarray(speed, float) ** 2 * np.asarray(kappa, float) * np.sin(phi)


def balancing_speed(radius, cant, cant_base: float, g: float = G, *, exact: bool = True):
    """Speed with zero uncompensated acceleration [m/s]; ``radius`` > 0 [m], ``cant`` >= 0 [m] (magnitudes).

    exact: sqrt(g R h / sqrt(e^2 - h^2)) (= sqrt(g R tan(phi))); else sqrt(g R h / e).
    """
    e = _check_base(cant_base)
    R, h = np.asarray(radius, float), np.asarray(cant, float)
    if np.any(R <= 0) or np.any(h < 0) or np.any(h >= e):
        raise ValueError(f"radius must be > 0 m and 0 <= cant < e = {e:g} m")
    return np.sqrt(g * R * h / (np.sqrt(e * e - h * h) if exact else e))
