"""Precomputed per-wheel contact table over (dy, roll) and its compiled lookup.

The table holds, for the right wheel, every tabulated field of both contact slots (see
:mod:`flexrail.contact.geometry` for fields, frames and signs) on a regular grid of
q = dy - r0 sin(roll) and roll, where dy is the wheel-centre lateral displacement and roll the wheel
roll relative to its rail. q is the lateral displacement of the wheel's lowest point: a roll of
1 mrad about the centre moves the tread 0.43 mm sideways, so tabulating over (dy, roll) would need a
roll step of 0.2 mrad to match the 0.1 mm lateral step; over (q, roll) the fields vary slowly in roll. The left wheel is the
mirror image. Yaw is not tabulated: it enters analytically (first order, see
:func:`flexrail.contact.geometry.mirror_and_yaw`). The lookup is bilinear; outside the grid the
pose is clamped to the grid edge (the caller can check ``dy``/``roll`` against ``table.grid``).

Usage inside a compiled loop::

    out = np.empty((2, NFIELDS))              # allocated once
    wheel_contact(table, side, dy, roll, yaw, out)
    for k in range(2):                        # both slots: slot 0 can be empty on the flange
        if out[k, F_GAP] > 0.5 * NO_CONTACT_GAP: continue
        pen = z_wheel - z_rail - z_irr - out[k, F_GAP]
        if pen > 0: N = hertz_normal_force(pen, G) ...
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail.contact.geometry import (
    NFIELDS, NO_CONTACT_GAP, NTABULATED, P_R0, WheelRailGeometry, mirror_and_yaw, place_pair, solve_wheel_contact,
)
from flexrail.contact.profiles import get_rail_profile, get_wheel_profile


class ContactTable(NamedTuple):
    """Contact table of one wheel/rail pair (numba accepts it as an argument)."""

    grid: np.ndarray     # (6,) dy0 [m], ddy [m], ndy, roll0 [rad], droll [rad], nroll
    data: np.ndarray     # (ndy, nroll, 2, NTABULATED) right-wheel fields (geometry.F_* order)
    params: np.ndarray   # (7,) the pair's placement parameters (geometry.P_*)


def build_contact_table(contact_spec, wheel_radius: float, half_rolling_circle_distance: float,
                        *, geometry: WheelRailGeometry | None = None) -> ContactTable:
    """Tabulate the right wheel of ``contact_spec`` (a :class:`flexrail.config.ContactSpec`).

    Grid (q = dy - r0 sin(roll) and roll): ``table_lateral_range``/``table_lateral_step`` and ``table_roll_range``/``table_roll_step``
    of the spec (defaults ±20 mm at 0.1 mm, ±0.02 rad at 1 mrad: 401 x 41 poses, about 1 s).
    """
    geo = geometry if geometry is not None else pair_from_spec(contact_spec, wheel_radius, half_rolling_circle_distance)
    s = contact_spec
    ndy = int(round(2 * s.table_lateral_range / s.table_lateral_step)) + 1
    nroll = int(round(2 * s.table_roll_range / s.table_roll_step)) + 1
    grid = np.array([-s.table_lateral_range, s.table_lateral_step, ndy,
                     -s.table_roll_range, s.table_roll_step, nroll], float)
    data = np.empty((ndy, nroll, 2, NTABULATED))
    _fill(geo, grid, data)
    return ContactTable(grid, data, geo.params.copy())


def pair_from_spec(contact_spec, wheel_radius: float, half_rolling_circle_distance: float | None) -> WheelRailGeometry:
    """Place the spec's wheel/rail pair (profiles, cant, gauge, flange-back spacing)."""
    s = contact_spec
    wheel = get_wheel_profile(s.wheel_profile, flange_back=s.wheel_flange_back_offset)
    rail = get_rail_profile(s.rail_profile)
    return place_pair(wheel, rail, cant=s.rail_cant, gauge=s.gauge, flange_back_spacing=s.flange_back_spacing,
                      wheel_radius=wheel_radius, half_rolling_circle_distance=half_rolling_circle_distance)


@njit(cache=True)
def _fill(geo, grid, data):
    # Compile time: ``side`` is a typed int64 (a literal 1 would compile solve_wheel_contact and
    # mirror_and_yaw a second time, for Literal[int](1)), and the copy is a loop (a slice assignment
    # makes Numba compile its broadcast shape-error message, ~3 s).
    out = np.empty((2, NFIELDS))
    right = np.int64(1)
    for i in range(int(grid[2])):
        for j in range(int(grid[5])):
            roll = grid[3] + j * grid[4]
            solve_wheel_contact(geo, right, grid[0] + i * grid[1] + geo.params[P_R0] * np.sin(roll), roll, 0.0, out)
            for k in range(2):
                for f in range(NTABULATED):
                    data[i, j, k, f] = out[k, f]


@njit(**NO_NRT, cache=True)
def wheel_contact(table, side, dy, roll, yaw, out):
    """Contact points of one wheel from the table; ``out`` (2, NFIELDS) preallocated.

    side: 0 = left, 1 = right. dy, roll, yaw: pose of the wheel relative to its rail in the track
    frame (SI). Returns the number of slots holding a contact point (gap < NO_CONTACT_GAP / 2).
    The slots keep their identity (0 tread, 1 flange): slot 0 may be empty while slot 1 holds the
    flange point, so loop over both slots and skip empty ones; do not loop over range(n).
    No allocation; 0.1-0.3 us per call.
    """
    if side == 0:
        dy, roll = -dy, -roll
    g = table.grid
    q = dy - table.params[P_R0] * np.sin(roll)       # lateral position of the wheel's lowest point
    x = min(max((q - g[0]) / g[1], 0.0), g[2] - 1.000001)
    y = min(max((roll - g[3]) / g[4], 0.0), g[5] - 1.000001)
    i, j = int(x), int(y)
    tx, ty = x - i, y - j
    w00, w10, w01, w11 = (1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty
    d = table.data
    for k in range(2):
        # interpolate each slot over the corners where it holds a contact point (renormalised);
        # the slot exists if those corners carry at least half of the weight
        v00 = 1.0 if d[i, j, k, 0] < 0.5 * NO_CONTACT_GAP else 0.0
        v10 = 1.0 if d[i + 1, j, k, 0] < 0.5 * NO_CONTACT_GAP else 0.0
        v01 = 1.0 if d[i, j + 1, k, 0] < 0.5 * NO_CONTACT_GAP else 0.0
        v11 = 1.0 if d[i + 1, j + 1, k, 0] < 0.5 * NO_CONTACT_GAP else 0.0
        wsum = w00 * v00 + w10 * v10 + w01 * v01 + w11 * v11
        for f in range(out.shape[1]):
            out[k, f] = 0.0
        if wsum < 0.5:
            out[k, 0] = NO_CONTACT_GAP
            continue
        a00, a10, a01, a11 = w00 * v00 / wsum, w10 * v10 / wsum, w01 * v01 / wsum, w11 * v11 / wsum
        for f in range(d.shape[3]):
            out[k, f] = (a00 * d[i, j, k, f] + a10 * d[i + 1, j, k, f] + a01 * d[i, j + 1, k, f]
                         + a11 * d[i + 1, j + 1, k, f])
    return mirror_and_yaw(out, side, yaw)
