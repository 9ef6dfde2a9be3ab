"""Per-wheel contact geometry: placement of a wheel/rail pair and the direct (non-tabulated) solver.

Frames (Zhai): X forward, Y lateral to the right, Z vertical **down**; roll phi about X positive when
the right side goes down. All geometry is solved for the **right** wheel on the right rail; the left
wheel is its mirror image (Y -> -Y: dy -> -dy, roll -> -roll, yaw -> -yaw, lateral outputs negated).

Pose of one wheel: ``dy`` = lateral displacement of the wheel centre (on the axle axis, in the plane
of the nominal rolling circle at ``b0`` from the wheelset centre) from its centred position [m];
``roll`` = rotation of the wheel about X through that centre [rad]; ``yaw`` about Z [rad].

Method: the wheel profile is swept point by point (0.05 mm); for each wheel point the vertical
distance to the canted rail surface below it is evaluated; contact points are the minima of this
vertical gap (where wheel and rail tangents are parallel). The wheel is split at ``s_split`` (the
lateral wheel coordinate between tread and flange, see :func:`find_flange_split`) into a tread
slot 0 and a flange slot 1; each slot returns its minimum, so two-point contact is represented and
every output is a continuous function of the pose except where the minimum jumps within a slot.

Output fields per contact point (``out[slot, F_*]``), both wheels, track-aligned:

* ``F_GAP`` vertical gap g [m]; the normal approach is ``z_wheel_centre - z_rail - z_irr - g``
  (Z down). The reference is chosen so that the centred wheelset (dy = roll = 0) has min g = 0.
* ``F_ANGLE`` contact angle delta [rad] in the *per-wheel* convention: positive toward the flange,
  i.e. the rail-on-wheel normal force is N (-sigma sin delta, -cos delta) in (Y, Z), with
  sigma = +1 for the right wheel and -1 for the left one (positive delta pushes the wheel toward
  the track centre).
* ``F_RADIUS`` rolling radius [m]; ``F_Y_WHEEL`` lateral contact position on the wheel from the
  wheel centre plane, and ``F_Y_RAIL`` on the rail from its centre line (canted rail frame), both
  positive toward +Y; ``F_CURV_A``, ``F_CURV_B`` principal relative curvatures [1/m] (Hertz A
  along X, B across); ``F_RHO_Y``, ``F_RHO_Z`` the vector wheel centre -> contact point in the
  track frame [m]; ``F_X_LEAD`` longitudinal position of the contact point ahead of the wheel
  centre due to yaw [m]; ``F_ANGLE_WHEEL`` contact angle relative to the wheel axis [rad].
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail.contact.profiles import Profile

F_GAP, F_ANGLE, F_RADIUS, F_Y_WHEEL, F_Y_RAIL, F_CURV_A, F_CURV_B = 0, 1, 2, 3, 4, 5, 6
F_RHO_Y, F_RHO_Z, F_ANGLE_WHEEL, F_X_LEAD = 7, 8, 9, 10
NFIELDS = 11
NTABULATED = 10              # F_X_LEAD is computed from yaw at lookup time
NO_CONTACT_GAP = 1.0         # gap [m] reported by an unused slot
GAUGE_DEPTH = 0.014          # gauge measured 14 mm below the rail top (docs/references.md [Shackleton2008])
RAIL_STEP = 2e-5             # lateral step of the placed rail grid [m]
P_R0, P_B0, P_OFF, P_SPLIT, P_GAP0, P_CANT, P_YCROWN = 0, 1, 2, 3, 4, 5, 6


class WheelRailGeometry(NamedTuple):
    """A placed right wheel/rail pair as flat arrays (numba-friendly)."""

    wheel_grid: np.ndarray   # (2,) first lateral wheel coordinate s0 [m], step ds [m]
    w: np.ndarray            # (nw,) wheel radius increment at s0 + i ds [m]
    w1: np.ndarray           # (nw,) dw/ds [1]
    w2: np.ndarray           # (nw,) d2w/ds2 [1/m]
    rail_grid: np.ndarray    # (2,) first track Y of the rail grid [m] (relative to b0), step [m]
    rail_z: np.ndarray       # (nr,) rail surface Z (down) at that Y, crown at Z = r0 [m]
    rail_u: np.ndarray       # (nr,) rail-frame lateral coordinate of that surface point [m]
    rail_h1: np.ndarray      # (nr,) rail profile slope dh/du there [1]
    rail_h2: np.ndarray      # (nr,) rail profile d2h/du2 there [1/m]
    params: np.ndarray       # (7,) r0, b0, off, s_split, gap0, cant, y_crown  (indices P_*)


def place_pair(wheel: Profile, rail: Profile, *, cant: float, gauge: float, flange_back_spacing: float,
               wheel_radius: float, half_rolling_circle_distance: float | None = None,
               s_split: float | None = None) -> WheelRailGeometry:
    """Place the right wheel over the right rail (centred wheelset, nominal track)."""
    b0 = flange_back_spacing / 2 + wheel.flange_back if half_rolling_circle_distance is None else half_rolling_circle_distance
    off = flange_back_spacing / 2 + wheel.flange_back - b0
    ws = wheel.y
    cu, cz = np.cos(cant), np.sin(cant)
    u = rail.y
    yr, zr = u * cu + rail.z * cz, -u * cz + rail.z * cu          # canted, crown at origin
    y_crown = gauge / 2 - gauge_point(yr, zr, u)
    grid_y = np.arange(yr[0], yr[-1], RAIL_STEP)
    rail_u = np.interp(grid_y, yr, u)
    params = np.array([wheel_radius, b0, off, -np.inf, 0.0, cant, y_crown])
    geo = WheelRailGeometry(
        np.array([ws[0], ws[1] - ws[0]]), wheel.height(ws), wheel.slope(ws), wheel.second_derivative(ws),
        np.array([y_crown - b0 + grid_y[0], RAIL_STEP]), wheel_radius + np.interp(grid_y, yr, zr),
        rail_u, rail.slope(rail_u), rail.second_derivative(rail_u), params)
    if s_split is None:
        s_split = find_flange_split(geo)
    params[P_SPLIT] = s_split
    out = np.empty((2, NFIELDS))
    solve_wheel_contact(geo, 1, 0.0, 0.0, 0.0, out)
    params[P_GAP0] = min(out[0, F_GAP], out[1, F_GAP])
    return geo


def gauge_point(yr: np.ndarray, zr: np.ndarray, u: np.ndarray) -> float:
    """Canted-frame Y of the gauge-side point GAUGE_DEPTH below the rail top."""
    top = zr.min()
    inner = u < u[np.argmin(zr)]
    yi, zi = yr[inner], zr[inner]
    k = np.flatnonzero(zi <= top + GAUGE_DEPTH)
    if k.size == 0 or k[0] == 0:
        raise ValueError("rail profile too short to reach the gauge point 14 mm below the top")
    j = k[0]
    t = (top + GAUGE_DEPTH - zi[j - 1]) / (zi[j] - zi[j - 1])
    return float(yi[j - 1] + t * (yi[j] - yi[j - 1]))


def find_flange_split(geo: WheelRailGeometry, dy_max: float = 0.015) -> float:
    """Wheel coordinate separating tread and flange contact: the middle of the largest jump of the
    single (global-minimum) contact point as the wheel moves toward its flange (dy = 0 .. dy_max,
    roll = 0). Returns -inf (one slot only) when the contact point moves without a jump > 2 mm."""
    out = np.empty((2, NFIELDS))
    s_prev, best, split = None, 2e-3, -np.inf
    off = geo.params[P_OFF]
    for dy in np.arange(0.0, dy_max, 2e-5):
        solve_wheel_contact(geo, 1, dy, 0.0, 0.0, out)
        s = out[0, F_Y_WHEEL] - off
        if s_prev is not None and s_prev - s > best:
            best, split = s_prev - s, 0.5 * (s_prev + s)
        s_prev = s
    return split


@njit(cache=True)
def _gap_at(geo, i, dy, cphi, sphi):
    """Vertical gap (rail Z - wheel Z) under wheel point i, and that point's track Y."""
    r0, off = geo.params[P_R0], geo.params[P_OFF]
    yl = geo.wheel_grid[0] + i * geo.wheel_grid[1] + off
    zl = r0 + geo.w[i]
    y = dy + yl * cphi - zl * sphi
    z = yl * sphi + zl * cphi
    k = (y - geo.rail_grid[0]) / geo.rail_grid[1]
    n = geo.rail_z.size
    if k < 0.0 or k > n - 1.0:
        return 1e3
    j = min(int(k), n - 2)
    t = k - j
    return geo.rail_z[j] * (1.0 - t) + geo.rail_z[j + 1] * t - z


@njit(cache=True)
def _slot_minimum(geo, i0, i1, dy, cphi, sphi):
    """Refined minimum of the gap over wheel points [i0, i1): (fractional index, gap)."""
    best, ib = 1e30, -1
    for i in range(i0, i1):
        g = _gap_at(geo, i, dy, cphi, sphi)
        if g < best:
            best, ib = g, i
    if ib <= i0 or ib >= i1 - 1:
        return float(ib), best
    gm, gp = _gap_at(geo, ib - 1, dy, cphi, sphi), _gap_at(geo, ib + 1, dy, cphi, sphi)
    den = gm - 2.0 * best + gp
    t = 0.0 if den <= 0.0 else min(0.5, max(-0.5, 0.5 * (gm - gp) / den))
    return ib + t, best - 0.25 * (gm - gp) * t


@njit(cache=True)
def _interp(a, x):
    n = a.size
    j = min(max(int(x), 0), n - 2)
    t = x - j
    return a[j] * (1.0 - t) + a[j + 1] * t


@njit(cache=True)
def _point_fields(geo, x, gap, dy, phi, row):
    """Fill one output row for the right wheel at fractional wheel index x."""
    r0, off = geo.params[P_R0], geo.params[P_OFF]
    cphi, sphi = np.cos(phi), np.sin(phi)
    w, w1, w2 = _interp(geo.w, x), _interp(geo.w1, x), _interp(geo.w2, x)
    yl = geo.wheel_grid[0] + x * geo.wheel_grid[1] + off
    zl = r0 + w
    y = dy + yl * cphi - zl * sphi
    k = (y - geo.rail_grid[0]) / geo.rail_grid[1]
    u, h1, h2 = _interp(geo.rail_u, k), _interp(geo.rail_h1, k), _interp(geo.rail_h2, k)
    dw = -np.arctan(w1)
    row[F_GAP] = gap - geo.params[P_GAP0]
    row[F_ANGLE] = dw - phi
    row[F_ANGLE_WHEEL] = dw
    row[F_RADIUS] = zl
    row[F_Y_WHEEL] = yl
    row[F_Y_RAIL] = u
    row[F_CURV_A] = 0.5 * np.cos(dw) / zl
    row[F_CURV_B] = 0.5 * (-w2 / (1.0 + w1 * w1) ** 1.5 + h2 / (1.0 + h1 * h1) ** 1.5)
    row[F_RHO_Y] = yl * cphi - zl * sphi
    row[F_RHO_Z] = yl * sphi + zl * cphi
    row[F_X_LEAD] = 0.0


@njit(cache=True)
def _solve_right(geo, dy, phi, out):
    """Both slots for the right wheel (no yaw); unused slot gets NO_CONTACT_GAP."""
    ds, s0 = geo.wheel_grid[1], geo.wheel_grid[0]
    nw = geo.w.size
    isplit = int(np.ceil((geo.params[P_SPLIT] - s0) / ds)) if np.isfinite(geo.params[P_SPLIT]) else 0
    isplit = min(max(isplit, 0), nw)
    cphi, sphi = np.cos(phi), np.sin(phi)
    interior = np.zeros(2, dtype=np.bool_)
    for slot in range(2):
        i0, i1 = (isplit, nw) if slot == 0 else (0, isplit)
        if i1 - i0 < 3:
            out[slot, :] = 0.0
            out[slot, F_GAP] = NO_CONTACT_GAP
            continue
        x, g = _slot_minimum(geo, i0, i1, dy, cphi, sphi)
        interior[slot] = i0 < x < i1 - 1
        _point_fields(geo, x, g, dy, phi, out[slot])
    # a slot whose minimum sits on its boundary is the tail of the other slot's contact, not a
    # contact point of its own (slot 0 is kept if neither minimum is interior)
    for slot in range(2):
        if not interior[slot] and (slot == 1 or interior[1]):
            out[slot, :] = 0.0
            out[slot, F_GAP] = NO_CONTACT_GAP


@njit(**NO_NRT, cache=True)
def mirror_and_yaw(out, side, yaw):
    """Turn right-wheel rows into the output for ``side`` (0 left, 1 right) and apply yaw.

    Yaw (leading order, documented in docs/theory/contact.md): the yawed wheel's envelope reaches
    lower by yaw^2 tan(d_w) (r tan(d_w) - y_wheel) / 2 at the contact point (the first term from the
    circles' tilt, the second from the cos(yaw) foreshortening of the profile), and the point leads
    the wheel centre by yaw (r tan(d_w) - y_wheel); both in the mirrored right-wheel frame
    (yaw -> -yaw on the left).
    """
    psi = yaw if side == 1 else -yaw
    for slot in range(2):
        row = out[slot]
        if row[F_GAP] >= NO_CONTACT_GAP:
            continue
        tw = np.tan(row[F_ANGLE_WHEEL])
        row[F_GAP] -= 0.5 * psi * psi * tw * (row[F_RADIUS] * tw - row[F_Y_WHEEL])
        row[F_X_LEAD] = psi * (row[F_RADIUS] * tw - row[F_Y_WHEEL])
        if side == 0:
            row[F_Y_WHEEL] = -row[F_Y_WHEEL]
            row[F_Y_RAIL] = -row[F_Y_RAIL]
            row[F_RHO_Y] = -row[F_RHO_Y]
    n = 0
    for slot in range(2):
        if out[slot, F_GAP] < 0.5 * NO_CONTACT_GAP:
            n += 1
    return n


@njit(cache=True)
def solve_wheel_contact(geo, side, dy, roll, yaw, out):
    """Direct (non-tabulated) contact of one wheel; fills ``out`` (2, NFIELDS); returns n points."""
    if side == 1:
        _solve_right(geo, dy, roll, out)
    else:
        _solve_right(geo, -dy, -roll, out)
    return mirror_and_yaw(out, side, yaw)


def contact_points(geo: WheelRailGeometry, side: int, dy: float, roll: float, yaw: float = 0.0) -> np.ndarray:
    """Convenience wrapper: (2, NFIELDS) array from :func:`solve_wheel_contact`."""
    out = np.empty((2, NFIELDS))
    solve_wheel_contact(geo, side, float(dy), float(roll), float(yaw), out)
    return out
