"""Static solutions of the cyclic track: equilibrium state under wheel loads, deflection bowl."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from flexrail.config.track import TrackSpec
from flexrail.track.bloch import bloch_system, point_response, solve_harmonic, to_state
from flexrail.track.foundation import Z_B0, Z_S, PHI_S
from flexrail.track.model import TrackModel, build_track
from flexrail.track.receptance import load_position


def _loads(model: TrackModel, wheel_x, wheel_rail, fz, fy, mx):
    nw = np.size(wheel_x)
    fy = np.zeros(nw) if fy is None else np.broadcast_to(np.asarray(fy, float), (nw,))
    mx = np.zeros(nw) if mx is None else np.broadcast_to(np.asarray(mx, float), (nw,))
    fz = np.broadcast_to(np.asarray(fz, float), (nw,))
    items = []
    for x, j, pz, py, m in zip(np.atleast_1d(wheel_x) % model.ring_length, np.atleast_1d(wheel_rail), fz, fy, mx):
        j = int(j)
        items += [(3 * j, x, pz), (3 * j + 1, x, py), (3 * j + 2, x, m + model.h_head * py)]
    return items


def static_state(model: TrackModel, wheel_x, wheel_rail, fz, fy=None, mx=None, work=None, tol: float = 1e-10) -> np.ndarray:
    """Static equilibrium ``q0`` (n_dof,) of the track under constant wheel loads.

    Same conventions as :func:`flexrail.track.kernels.track_accelerations`; with ``qd = 0`` the
    kernel returns zero accelerations at ``q0``. The left-out modes in series with the pads make the
    equations slightly nonlinear in the modal coordinates' solver: the linear modal track is solved
    exactly on the ring (Bloch), then corrected by fixed-point steps with the kernel's residual
    accelerations (each step cuts the error by the pads' compliance ratio, a few per cent) until
    they are below ``tol`` times the first. ``work``: a TrackWork to leave in this state (its
    wheel loads recorded, :func:`flexrail.track.kernels.set_wheel_loads`). The
    deflection under each wheel's own load is not part of ``q``: add
    ``residual_flexibility(...)[w, 0] * fz`` (flexrail.track.residual) if the contact uses it.
    """
    from flexrail.track.bloch import solve_static_general
    from flexrail.track.kernels import track_accelerations
    from flexrail.track.model import new_track_work

    nw = np.size(wheel_x)
    wx = np.ascontiguousarray(np.atleast_1d(np.asarray(wheel_x, float)))
    wr = np.ascontiguousarray(np.atleast_1d(np.asarray(wheel_rail)).astype(np.int64))
    z = np.zeros(nw)
    # writable copies: a read-only array (a broadcast view) would make Numba compile the kernels again for it
    pz = np.array(np.broadcast_to(np.asarray(fz, float), (nw,)), dtype=float)
    py = z.copy() if fy is None else np.array(np.broadcast_to(np.asarray(fy, float), (nw,)), dtype=float)
    pm = z.copy() if mx is None else np.array(np.broadcast_to(np.asarray(mx, float), (nw,)), dtype=float)
    sys = bloch_system(model)
    sol = solve_harmonic(sys, 0.0, [_loads(model, wx, wr, pz, py, pm)])
    q = to_state(model, sys, sol[..., 0])
    tw = new_track_work(model) if work is None else work
    acc = np.zeros(model.n_dof)
    zero = np.zeros(model.n_dof)
    mass = 1.0 / model.inv_mass
    first = None
    for _ in range(40):
        track_accelerations(model, tw, q, zero, wx, wr, pz, py, pm, acc)
        err = np.max(np.abs(acc * mass))
        first = err if first is None else first
        if err <= tol * max(first, 1e-300) or err == 0.0:
            break
        q = q + solve_static_general(model, sys, acc * mass)
    return q


class StaticDeflection(NamedTuple):
    under_load: float        # rail deflection under the load, the left-out modes included [m]
    x: np.ndarray            # (nx,) positions relative to the load [m]
    rail: np.ndarray         # (nx,) vertical deflection of the loaded rail (modal part) [m]
    sleeper_x: np.ndarray    # (ns,) sleeper positions relative to the load, ascending [m]
    sleeper: np.ndarray      # (ns,) sleeper vertical displacement under the loaded rail's seat [m]
    ballast: np.ndarray      # (ns,) ballast mass displacement under the loaded rail's seat [m]


def static_deflection(track: TrackSpec | TrackModel, load: float, position="midspan", x=None,
                      rail: int = 0) -> StaticDeflection:
    """Deflection bowl under a vertical wheel load ``load`` [N] on ``rail`` at ``position``
    ('midspan', 'sleeper' or a distance from a sleeper in m); ``x`` are the offsets of the reported
    rail deflections (default: +-6 m every 0.05 m)."""
    model = track if isinstance(track, TrackModel) else build_track(track)
    x0 = load_position(model, position)
    xs = np.arange(-6.0, 6.0 + 1e-9, 0.05) if x is None else np.asarray(x, dtype=float)
    from flexrail.track.kernels import rail_kinematics
    from flexrail.track.model import new_track_work
    from flexrail.track.reference import beam_basis, beam_slice

    tw = new_track_work(model)
    q = static_state(model, [x0], [rail], [load], work=tw)
    sl = beam_slice(model, 3 * rail)
    w = beam_basis(model, 3 * rail, x0 + xs) @ q[sl]
    kin = np.zeros((1, 6))
    rail_kinematics(model, tw, q, np.zeros(model.n_dof), np.array([float(x0)]), np.array([rail], dtype=np.int64), kin)
    under = kin[0, 0] + model.residual[3 * rail] * load
    ns = model.n_sleepers
    f0 = model.fnd_offset
    y = model.y_seat[rail]
    seat = q[f0 + Z_S * ns: f0 + (Z_S + 1) * ns] + y * q[f0 + PHI_S * ns: f0 + (PHI_S + 1) * ns]
    ballast = q[f0 + (Z_B0 + rail) * ns: f0 + (Z_B0 + rail + 1) * ns]
    rel = (np.arange(ns) * model.spacing - x0 + 0.5 * model.ring_length) % model.ring_length - 0.5 * model.ring_length
    order = np.argsort(rel)
    return StaticDeflection(float(under), xs, w, rel[order], seat[order], ballast[order])
