"""Plain per-step NumPy implementation of the coupled equations (reference for the kernel).

The same equations as :mod:`flexrail.solver.kernel`, written with NumPy arrays: dense vehicle
matrices, the track's assembled matrices (flexrail.track.reference), the wheel kinematics and the
generalised-force map of each wheel as explicit matrices, and Zhai's predictor as array
expressions. Only the per-contact-point force law (table lookup, Hertz, creep) is shared, called
as plain Python. It is slow (about a millisecond per step): the tests compare the kernel with it
over a few hundred steps, and the bench reports the speed ratio.
"""

from __future__ import annotations

import numpy as np

from flexrail.excitation.rails import irregularity_at
from flexrail.solver.wheel_rail import (
    NPT, NRES, R_FX, R_FY, R_FZ, R_MX, R_MY, R_MZ, R_RAIL_ARM, R_TY0, R_TY1, wheel_rail_forces,
)
from flexrail.track.reference import (
    accelerations_from_pads, element_matrix, pad_forces_reference, rail_kinematics_with_residual,
)
from flexrail.track.residual import residual_flexibility
from flexrail.vehicle.dummy import NPOSE
from flexrail.vehicle.layout import VehicleLayout


def _py(f):
    return getattr(f, "py_func", f)


def wheel_load_map(veh, j: int, side: int) -> np.ndarray:
    """(n_v, 6): generalised forces of [F, M about the wheel centre] of wheel (j, side)."""
    n = veh.n_modes
    sigma, b0, b = 2.0 * side - 1.0, veh.half_gauge_contact, VehicleLayout.wheelset_dof(j, 0)
    m0 = VehicleLayout(n).mode_dof(j, 0, 0)
    g = np.zeros((veh.mass.size, 6))
    g[b, 1] = g[b + 1, 2] = g[b + 2, 3] = g[b + 3, 5] = 1.0
    g[b + 2, 2], g[b + 3, 0], g[b + 4, 4] = sigma * b0, -sigma * b0, -1.0
    for i in range(n):
        g[m0 + i, [2, 3]] = veh.modal.seat_shape[0, side, i], veh.modal.seat_slope[0, side, i]
        g[m0 + n + i, [0, 5]] = veh.modal.seat_shape[1, side, i], -veh.modal.seat_slope[1, side, i]
    return g


class ReferenceModel:
    """Dense matrices and per-wheel maps built from a :class:`flexrail.solver.build.Simulation`."""

    def __init__(self, sim):
        self.sim = sim
        veh = sim.vehicle
        self.mass, self.K, self.C, self.f0 = veh.mass, veh.stiffness, veh.damping, veh.constant_force
        self.element_matrix = element_matrix(sim.track)
        self.load_map = [self._load_map(j, s) for j in range(4) for s in range(2)]
        self.pose_map = [self._pose_map(j, s) for j in range(4) for s in range(2)]

    def _load_map(self, j: int, side: int) -> np.ndarray:
        return wheel_load_map(self.sim.vehicle, j, side)

    def _pose_map(self, j: int, side: int) -> np.ndarray:
        """(4, n_v): linear part of [bending dz, bending roll, bending dx, bending yaw] at the seat."""
        veh, n = self.sim.vehicle, self.sim.vehicle.n_modes
        m = np.zeros((4, self.mass.size))
        for i in range(n):
            v, h = VehicleLayout(n).mode_dof(j, 0, i), VehicleLayout(n).mode_dof(j, 1, i)
            m[0, v], m[1, v] = veh.modal.seat_shape[0, side, i], veh.modal.seat_slope[0, side, i]
            m[2, h], m[3, h] = veh.modal.seat_shape[1, side, i], -veh.modal.seat_slope[1, side, i]
        return m


def wheel_pose_numpy(ref: ReferenceModel, xv, vv, j: int, side: int) -> np.ndarray:
    """The dummy half-wheelset pose of wheel (j, side), written out with NumPy (paper Eq. 27)."""
    sim, b = ref.sim, VehicleLayout.wheelset_dof(j, 0)
    sigma, b0 = 2.0 * side - 1.0, sim.vehicle.half_gauge_contact
    y, z, phi, psi = xv[b: b + 4]
    dz, broll, dx, byaw = ref.pose_map[2 * j + side] @ xv
    ddz, dbroll, ddx, dbyaw = ref.pose_map[2 * j + side] @ vv
    arm = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]]) @ np.array([sigma * b0, dz])
    pose = np.zeros(NPOSE)
    pose[:5] = y + arm[0] - sigma * b0, z + arm[1], phi + broll, psi + byaw, dx - sigma * b0 * psi
    pose[5] = vv[b] - arm[1] * vv[b + 2] - ddz * np.sin(phi)
    pose[6] = vv[b + 1] + arm[0] * vv[b + 2] + ddz * np.cos(phi)
    pose[7:10] = vv[b + 2] + dbroll, vv[b + 3] + dbyaw, ddx - sigma * b0 * vv[b + 3]
    pose[10] = sim.spec.solver.speed / sim.vehicle.wheel_radius + vv[b + 4]
    return pose


def yaw_damper_numpy(sim, xv, elongation) -> np.ndarray:
    """Forces of the four Maxwell yaw-damper elements, F = k_s (d_x - e)."""
    yd = sim.yaw_dampers
    return yd.series_stiffness * (yd.rows @ xv - elongation) if yd.on else np.zeros(4)


def damper_velocity_numpy(sim, force: np.ndarray) -> np.ndarray:
    """Inverse of the odd force-velocity curve (last segment's slope continued beyond its end)."""
    v, f = sim.yaw_dampers.velocities, sim.yaw_dampers.forces
    slope = (v[-1] - v[-2]) / (f[-1] - f[-2])
    mag = np.where(np.abs(force) <= f[-1], np.interp(np.abs(force), f, v), v[-1] + (np.abs(force) - f[-1]) * slope)
    return np.sign(force) * mag


def accelerations_numpy(ref: ReferenceModel, t: float, xv, vv, xt, vt, elongation=None, ty=None, dt=0.0, track=None):
    """(av, at, forces, damper forces) at time t; ``elongation`` the yaw dampers' elongations, ``ty``
    (8, 2) the lateral creep forces of the last step (updated in place), relaxed over ``dt`` (0: steady law);
    ``track`` a dict with the last step's pad element forces ``pad`` (6, Ns) and the wheel loads of
    the last three steps ``loads``, ``loads_before``, ``loads_before2`` (wheel_x, fz, fy, mx),
    updated in place (the left-out rail modes, flexrail.track.residual)."""
    sim = ref.sim
    track_model, speed = sim.track, sim.spec.solver.speed
    wx = sim.x_start + speed * t - np.repeat(sim.vehicle.wheelset_x[0] - sim.vehicle.wheelset_x, 2)
    wr = np.tile(np.array([0, 1], np.int64), 4)
    rres = np.zeros((8, 3))
    _py(residual_flexibility)(track_model, wx, wr, rres)
    fd = yaw_damper_numpy(sim, xv, np.zeros(4) if elongation is None else elongation)
    fv = ref.f0 - ref.K @ xv - ref.C @ vv - sim.yaw_dampers.rows.T @ fd
    fz, fy, mx = np.zeros(8), np.zeros(8), np.zeros(8)
    geo, kal, creep, res, irr8 = np.zeros((2, 11)), np.zeros(4), np.zeros(3), np.zeros(NRES), np.zeros(8)
    pts = np.zeros((2, NPT))
    pad = pad_forces_reference(track_model, xt, vt, wx, wr, track["loads"][1:], track["loads_before"][1:],
                               track["loads_before2"][1:], track["pad"], speed, dt, t=ref.element_matrix)
    rk_all = rail_kinematics_with_residual(track_model, xt, vt, wx, wr, pad)
    _, lz, ly, lm = track["loads"]
    h = track_model.h_head
    flex = sim.model.wheel_flex
    for w in range(8):
        j, side = divmod(w, 2)
        rk = rk_all[w].copy()
        tor = flex[w, :, 2] @ (lm + h * ly)
        rk[0] += flex[w, :, 0] @ lz
        rk[2] += flex[w, :, 1] @ ly + h * tor
        rk[4] += tor
        _py(irregularity_at)(sim.irr_x0, sim.irr_dx, sim.irr_z, wx[w], irr8)
        irr = irr8[[side, 2 + side, 4 + side, 6 + side]]
        pose = wheel_pose_numpy(ref, xv, vv, j, side)
        ty_w = np.zeros(2) if ty is None else ty[w]
        _py(wheel_rail_forces)(sim.table, side, pose, rk, irr, sim.cp, rres[w], ty_w, dt, geo, kal, creep, pts, res)
        if ty is not None:
            ty[w] = res[[R_TY0, R_TY1]]
        fv += ref.load_map[w] @ res[[R_FX, R_FY, R_FZ, R_MX, R_MY, R_MZ]]
        fz[w], fy[w] = -res[R_FZ], -res[R_FY]
        mx[w] = res[R_RAIL_ARM] * fz[w]
    at = accelerations_from_pads(track_model, xt, vt, pad, wx, wr, fz, fy, mx, t=ref.element_matrix)
    if dt > 0:
        track["loads_before2"], track["loads_before"] = track["loads_before"], track["loads"]
        track["pad"], track["loads"] = pad, (wx, fz, fy, mx)
    return fv / ref.mass, at, (fz, fy, mx), fd


def run_numpy(sim, state, n_steps: int, step0: int = 0, dampers=None, lateral_creep=None, track=None):
    """Advance ``n_steps`` Zhai steps with NumPy; returns the front-left vertical force per step.

    ``dampers`` = (elongations, forces) of the yaw dampers at the start (zeros if None);
    ``lateral_creep`` (8, 2) the lateral creep forces of the step before (zeros if None);
    ``track`` = (pad element forces (6, Ns), wheel x (8,), fz, fy, mx (8,)) of the step before,
    e.g. ``(tw.force, ws.wheel_x, ws.fz, ws.fy, ws.mx)`` of the kernel's Data at the start of a run (the
    loads of the step before that are taken equal, as the kernel's Data starts).
    """
    ref = ReferenceModel(sim)
    e, fd = (np.zeros(4), np.zeros(4)) if dampers is None else (np.array(dampers[0]), np.array(dampers[1]))
    ty = np.zeros((8, 2)) if lateral_creep is None else np.array(lateral_creep, dtype=float)
    pad0, lx, lz, ly, lm = (np.array(a, dtype=float) for a in track)
    tstate = {"pad": pad0, "loads": (lx, lz, ly, lm), "loads_before": (lx, lz, ly, lm), "loads_before2": (lx, lz, ly, lm)}
    dt = sim.spec.solver.time_step
    xv, vv, av, avp = (np.array(a, dtype=float) for a in (state.xv, state.vv, state.av, state.avp))
    xt, vt, at, atp = (np.array(a, dtype=float) for a in (state.xt, state.vt, state.at, state.atp))
    out = np.zeros(n_steps)
    for s in range(n_steps):
        n = step0 + s
        psi = phi = 0.0 if n == 0 else 0.5
        xv, vv = xv + vv * dt + (0.5 + psi) * dt**2 * av - psi * dt**2 * avp, vv + (1 + phi) * dt * av - phi * dt * avp
        xt, vt = xt + vt * dt + (0.5 + psi) * dt**2 * at - psi * dt**2 * atp, vt + (1 + phi) * dt * at - phi * dt * atp
        avp, atp = av, at
        if sim.yaw_dampers.on:
            e = e + dt * damper_velocity_numpy(sim, fd)
        av, at, forces, fd = accelerations_numpy(ref, (n + 1) * dt, xv, vv, xt, vt, e, ty, dt, tstate)
        out[s] = forces[0][0]
    return out, (xv, vv, xt, vt)
