"""Local defects: rail dips (weld, joint), corrugation, wheel flats and wheel out-of-roundness.

Rail defects are functions of the track position x, positive DOWN (a positive value lowers the
rail top). Wheel defects are functions of the wheel-fixed angle psi [rad] of the material point in
contact, as radial deviations positive where material is missing (the wheel-rail gap grows); they
travel with the wheel. The contact point of a wheel with rotation angle theta is the material
point psi = theta (mod 2 pi): theta grows by ds/R as the wheel rolls forward by ds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail.config.excitation import (
    CorrugationSpec,
    ExcitationSpec,
    RailDipSpec,
    WheelFlatSpec,
    WheelOutOfRoundSpec,
)
from flexrail.errors import ConfigError

TWO_PI = 2.0 * math.pi
RAIL_INDEX = {"left": (0,), "right": (1,), "both": (0, 1)}


# --- rail defects -----------------------------------------------------------------------------
def rail_dip_shape(defect: RailDipSpec, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Depth z(x) [m] (positive down) and dz/dx [1] of a weld or joint dip."""
    s = np.asarray(x, dtype=float) - defect.position
    if defect.shape == "cosine":
        half, k = 0.5 * defect.length, TWO_PI / defect.length
        inside = np.abs(s) <= half
        z = np.where(inside, 0.5 * defect.depth * (1.0 + np.cos(k * s)), 0.0)
        dz = np.where(inside, -0.5 * defect.depth * k * np.sin(k * s), 0.0)
        return z, dz
    ts, tz = np.asarray(defect.table_distance), np.asarray(defect.table_depth)
    z = np.interp(s, ts, tz, left=0.0, right=0.0)
    slopes = np.diff(tz) / np.diff(ts)
    seg = np.searchsorted(ts, s, side="right") - 1
    inside = (seg >= 0) & (seg < slopes.size)
    dz = np.where(inside, slopes[np.clip(seg, 0, slopes.size - 1)], 0.0)
    return z, dz


def corrugation_periods(defect: CorrugationSpec) -> int:
    """Number of whole wavelengths in the corrugated stretch (extent rounded, at least 1)."""
    return max(1, int(round(defect.extent / defect.wavelength)))


def corrugation_shape(defect: CorrugationSpec, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """z = D/2 (1 - cos(2 pi s / lambda)) for 0 <= s <= n lambda (s = x - start), and dz/dx."""
    s = np.asarray(x, dtype=float) - defect.start
    k = TWO_PI / defect.wavelength
    inside = (s >= 0.0) & (s <= corrugation_periods(defect) * defect.wavelength)
    z = np.where(inside, 0.5 * defect.depth * (1.0 - np.cos(k * s)), 0.0)
    dz = np.where(inside, 0.5 * defect.depth * k * np.sin(k * s), 0.0)
    return z, dz


def lateral_kink_shape(defect, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lateral offset y(x) [m] (positive right) and dy/dx [1] of a lateral kink (cosine bump)."""
    s = np.asarray(x, dtype=float) - defect.position
    half, k = 0.5 * defect.length, TWO_PI / defect.length
    inside = np.abs(s) <= half
    y = np.where(inside, 0.5 * defect.amplitude * (1.0 + np.cos(k * s)), 0.0)
    dy = np.where(inside, -0.5 * defect.amplitude * k * np.sin(k * s), 0.0)
    return y, dy


def add_rail_defects(spec: ExcitationSpec, x: np.ndarray, z: np.ndarray) -> None:
    """Add every rail defect of ``spec`` into the rail arrays z (8, n) on the points x (n,):
    vertical defects into rows 0-1 (and d/dx 4-5), a lateral kink into rows 2-3 (and 6-7)."""
    for defect in spec.defects:
        if getattr(defect, "kind", None) == "lateral_kink":
            value, slope = lateral_kink_shape(defect, x)
            for rail in RAIL_INDEX[defect.rails]:
                z[2 + rail] += value
                z[6 + rail] += slope
            continue
        if isinstance(defect, RailDipSpec):
            value, slope = rail_dip_shape(defect, x)
        elif isinstance(defect, CorrugationSpec):
            value, slope = corrugation_shape(defect, x)
        else:
            continue
        for rail in RAIL_INDEX[defect.rails]:
            z[rail] += value
            z[4 + rail] += slope


# --- wheel defects ----------------------------------------------------------------------------
def _wrap(psi: np.ndarray) -> np.ndarray:
    """Angle mapped into [-pi, pi)."""
    return (np.asarray(psi, dtype=float) + math.pi) % TWO_PI - math.pi


def fresh_flat_depth(length: float, radius: float) -> float:
    """Depth of a fresh flat (chord of length L): R - sqrt(R^2 - L^2/4) ~ L^2/(8R) [m]."""
    return radius - math.sqrt(radius**2 - 0.25 * length**2)


def rounded_flat_depth(length: float, radius: float) -> float:
    """Default depth of a rounded flat of arc length L: L^2/(16 R) [m] (Wu & Thompson 2002)."""
    return length**2 / (16.0 * radius)


def wheel_flat_shape(defect: WheelFlatSpec, radius: float, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Radial deviation r(psi) [m] (material missing) and dr/dpsi [m/rad] of a wheel flat."""
    if defect.length >= 2.0 * radius:
        raise ConfigError(f"wheel_flat length {defect.length:g} m must be shorter than the wheel diameter {2 * radius:g} m")
    t = _wrap(np.asarray(psi, dtype=float) - defect.angle)
    if defect.shape == "fresh":
        alpha = math.asin(0.5 * defect.length / radius)  # half the angle subtended by the chord
        inside = np.abs(t) <= alpha
        c = np.cos(np.where(inside, t, 0.0))
        r = np.where(inside, radius - radius * math.cos(alpha) / c, 0.0)
        dr = np.where(inside, -radius * math.cos(alpha) * np.sin(t) / c**2, 0.0)
        return r, dr
    depth = defect.depth if defect.depth is not None else rounded_flat_depth(defect.length, radius)
    k = TWO_PI * radius / defect.length  # phase per radian of wheel angle
    inside = np.abs(radius * t) <= 0.5 * defect.length
    r = np.where(inside, 0.5 * depth * (1.0 + np.cos(k * t)), 0.0)
    dr = np.where(inside, -0.5 * depth * k * np.sin(k * t), 0.0)
    return r, dr


def out_of_round_shape(defect: WheelOutOfRoundSpec, psi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """r(psi) = sum A_i cos(n_i psi + phi_i) [m] and dr/dpsi [m/rad]."""
    psi = np.asarray(psi, dtype=float)
    r = np.zeros(psi.shape)
    dr = np.zeros(psi.shape)
    for n, a, p in zip(defect.orders, defect.amplitudes, defect.phases):
        r += a * np.cos(n * psi + p)
        dr -= a * n * np.sin(n * psi + p)
    return r, dr


@dataclass(frozen=True)
class WheelDefectTables:
    """Radial deviation of every wheel over one revolution.

    table: float64 (n_wheelsets, 2, 2, n_theta): [wheelset, side (0 left, 1 right),
    (0 = r [m], 1 = dr/dpsi [m/rad]), psi_j = j * dtheta], periodic in psi with period 2 pi.
    """

    table: np.ndarray
    dtheta: float
    wheel_radius: float

    @property
    def any(self) -> bool:
        """True if some wheel carries a defect."""
        return bool(np.any(self.table))


def _wheels(defect, n_wheelsets: int) -> list[tuple[int, int]]:
    if defect.wheelset == "all":
        sets = range(n_wheelsets)
    else:
        if defect.wheelset >= n_wheelsets:
            raise ConfigError(
                f"excitation.defects: {defect.kind} wheelset = {defect.wheelset} but the vehicle has "
                f"{n_wheelsets} wheelsets (allowed 0..{n_wheelsets - 1} or 'all')"
            )
        sets = (defect.wheelset,)
    return [(w, s) for w in sets for s in RAIL_INDEX[defect.side]]


def wheel_defect_arrays(excitation_spec, wheel_radius: float, n_wheelsets: int = 4, n_theta: int = 8192) -> WheelDefectTables:
    """Tables of the wheel defects of ``excitation_spec`` over the wheel angle (see the class)."""
    spec = getattr(excitation_spec, "excitation", excitation_spec)
    if not wheel_radius > 0 or n_theta < 16:
        raise ConfigError(f"wheel_radius must be > 0 and n_theta >= 16; got {wheel_radius}, {n_theta}")
    dtheta = TWO_PI / n_theta
    psi = np.arange(n_theta) * dtheta
    table = np.zeros((n_wheelsets, 2, 2, n_theta))
    for defect in spec.defects:
        if isinstance(defect, WheelFlatSpec):
            r, dr = wheel_flat_shape(defect, wheel_radius, psi)
        elif isinstance(defect, WheelOutOfRoundSpec):
            r, dr = out_of_round_shape(defect, psi)
        else:
            continue
        for w, s in _wheels(defect, n_wheelsets):
            table[w, s, 0] += r
            table[w, s, 1] += dr
    table.setflags(write=False)
    return WheelDefectTables(table, dtheta, float(wheel_radius))


@njit(**NO_NRT, cache=True)
def wheel_defect_at(table, dtheta, wheelset, side, theta, out):
    """Fill out[0] = r [m], out[1] = dr/dpsi [m/rad] of one wheel at angle theta (periodic, linear)."""
    n = table.shape[3]
    u = (theta / dtheta) % n
    j = int(math.floor(u))
    if j >= n:
        j = n - 1
    t = u - j
    j1 = j + 1 if j + 1 < n else 0
    for q in range(2):
        out[q] = (1.0 - t) * table[wheelset, side, q, j] + t * table[wheelset, side, q, j1]
