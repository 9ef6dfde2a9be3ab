"""Curved track in the time loop: the layout as the kernel reads it, and its terms in the equations.

Curvilinear formulation (docs/theory/curves.md, section 6). Every body b (car body, two bogie frames, four
wheelsets) has its coordinates relative to its **own track frame**: the frame that moves along the centre
line at speed v, at the body's nominal track position s_b = s_car + x_b, with X along the local tangent, Y in
the canted track plane, Z normal to it (Zhai's axes, rolled by the cant angle phi_t(s_b)). The track model
lives in the same frames: it is straight in s (the rails' curvature is left out of the beam equations).

Per step, with s_car the car centre's position and, for each body, the centre line evaluated exactly from the
piecewise-linear layout (:func:`centre_line_at`: curvature kappa, its slope, heading psi_t, the integral of
the heading, cant angle phi_t and its slope, gauge widening):

* **suspension**: body b's frame seen from the car body's frame is offset laterally by
  G_y = integral_{s_car}^{s_b} (psi_t(u) - psi_t(s_car)) du (the versine, kappa x_b^2 / 2 on a circle) and turned
  by G_psi = psi_t(s_b) - psi_t(s_car) in yaw and G_phi = phi_t(s_b) - phi_t(s_car) in roll. Every element
  deflects as if body b's coordinates were x_b + G_b, its rate as if its velocities were v_b + dG_b/dt: the
  kernel applies the stiffness and damping matrices to x + G and v + dG/dt (and the yaw dampers to x + G);
* **loads on every body**, in its own frame: lateral m (g sin phi_t - v^2 kappa cos phi_t) = -m a_q, normal
  m (g cos phi_t + v^2 kappa sin phi_t - g) (the nominal g is in the preloads already), and the frame's angular
  accelerations: yaw -I_z d(v kappa)/dt, roll -I_x d(v phi_t')/dt, as the change over the step of the frame's
  rates (at a transition's end the roll rate v phi_t' jumps: the body gets that impulse within one step);
* **gyroscopic moments** of the spinning wheelsets act on their absolute roll and yaw rates: the damping matrix
  applied to v + dG/dt adds the frames' rates relative to the car body's; the car body frame's own rates
  (v phi_t'(s_car), v kappa(s_car)) on every wheelset are added with the gyroscopic matrix's columns;
* **creepages**: the rails do not turn, the wheelset's frame turns at v kappa(s_w): the wheel's yaw rate in the
  creepages is its absolute one (the longitudinal creepage gets -+ b0 kappa from the wheel centre's speed, the
  spin kappa cos(delta));
* **gauge widening** w(s): each rail shifted outward by w / 2, as a lateral rail position under the wheel.

Wheel positions and sleeper positions stay the centre line's s (sleepers are radial; the rails' length differs
from the centre line's by b0 kappa, 1e-4 at R = 7000 m, left out).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail.constants import GRAVITY

# centre-line values at a position (out[...] of centre_line_at)
C_KAPPA, C_DKAPPA, C_HEAD, C_LAT, C_PHI, C_DPHI, C_WID, C_DWID = range(8)
NCL = 8
N_BODIES = 7  # car body, bogie frames 1-2, wheelsets 1-4 (5 rigid DOF each: y, z, roll, yaw, pitch/spin)


class CurveModel(NamedTuple):
    """The layout and the body data the time loop needs for curves (SI; ``on`` = 0: straight track)."""

    on: int
    seg_start: np.ndarray  # (m,) [m]
    seg_length: np.ndarray  # (m,) [m] (the last segment, a straight, extends without end)
    kappa0: np.ndarray  # (m,) curvature at the segment start [1/m]
    dkappa: np.ndarray  # (m,) d kappa / ds [1/m^2]
    head0: np.ndarray  # (m,) heading at the segment start [rad]
    lat0: np.ndarray  # (m,) integral of the heading from s = 0 to the segment start [m]
    cant0: np.ndarray  # (m,) signed cant at the segment start [m]
    dcant: np.ndarray  # (m,) d h / ds [1]
    wid0: np.ndarray  # (m,) gauge widening at the segment start [m]
    dwid: np.ndarray  # (m,) d w / ds [1]
    cant_base: float  # e [m]
    gravity: float  # [m/s^2]
    body_x: np.ndarray  # (7,) nominal X of each body's centre from the car centre [m]
    body_mass: np.ndarray  # (7,) [kg]
    roll_inertia: np.ndarray  # (7,) [kg m^2]
    yaw_inertia: np.ndarray  # (7,) [kg m^2]
    gyro_roll: np.ndarray  # (n_v,) gyroscopic matrix times a unit roll rate of every wheelset [N m s ...]
    gyro_yaw: np.ndarray  # (n_v,) ... times a unit yaw rate of every wheelset


def straight_curve_model(n_vehicle: int) -> CurveModel:
    """The model of straight track (no layout): ``on`` = 0, arrays of one dummy segment."""
    one, z7 = np.zeros(1), np.zeros(7)
    return CurveModel(0, one, np.ones(1), one, one, one, one, one, one, one, one, 1.0, GRAVITY, z7, z7, z7, z7,
                      np.zeros(n_vehicle), np.zeros(n_vehicle))


def build_curve_model(layout, vehicle) -> CurveModel:
    """:class:`CurveModel` of a :class:`flexrail.curve.geometry.Layout` for a
    :class:`flexrail.vehicle.model.VehicleModel` (or ``None`` layout: straight track)."""
    from flexrail.curve.geometry import heading
    from flexrail.vehicle.layout import ROLL, YAW, VehicleLayout

    n = vehicle.mass.size
    if layout is None:
        return straight_curve_model(n)
    start = np.asarray(layout.start, float)
    length = np.asarray(layout.end, float) - start
    kappa0 = np.asarray(layout.kappa0, float)
    dkappa = (np.asarray(layout.kappa1, float) - kappa0) / length
    head0 = heading(layout, start)
    lat_end = head0 * length + 0.5 * kappa0 * length ** 2 + dkappa * length ** 3 / 6.0
    lat0 = np.concatenate([[0.0], np.cumsum(lat_end)[:-1]])
    cant0 = np.asarray(layout.cant0, float)
    dcant = (np.asarray(layout.cant1, float) - cant0) / length
    wid0 = np.asarray(layout.widening0, float)
    dwid = (np.asarray(layout.widening1, float) - wid0) / length
    if layout.extends:  # the last straight goes on: zero slopes there already; mark it endless
        length = length.copy()
        length[-1] = np.inf
    lay = VehicleLayout(vehicle.n_modes)
    body_x = np.concatenate([[0.0], [vehicle.wheelset_x[:2].mean(), vehicle.wheelset_x[2:].mean()],
                             vehicle.wheelset_x])
    m = vehicle.mass
    body_mass = np.array([m[5 * b] for b in range(N_BODIES)])
    roll_inertia = np.array([m[5 * b + ROLL] for b in range(N_BODIES)])
    yaw_inertia = np.array([m[5 * b + YAW] for b in range(N_BODIES)])
    gyro = vehicle.gyroscopic if vehicle.gyroscopic is not None else np.zeros((n, n))
    e_roll, e_yaw = np.zeros(n), np.zeros(n)
    for j in range(4):
        e_roll[lay.wheelset_dof(j, ROLL)] = 1.0
        e_yaw[lay.wheelset_dof(j, YAW)] = 1.0
    return CurveModel(1, start, length, kappa0, dkappa, head0, lat0, cant0, dcant, wid0, dwid,
                      float(layout.cant_base), GRAVITY, body_x, body_mass, roll_inertia, yaw_inertia,
                      gyro @ e_roll, gyro @ e_yaw)


@njit(**NO_NRT, cache=True)
def centre_line_at(cv, s, out):
    """Centre-line values at track position s into out (NCL,): kappa, kappa', heading, the heading's integral
    from 0, cant angle phi_t, phi_t', widening w, w' (exact for the piecewise-linear layout)."""
    i = 0
    m = cv.seg_start.size
    while i + 1 < m and s >= cv.seg_start[i + 1]:
        i += 1
    u = max(s - cv.seg_start[i], 0.0)
    if u > cv.seg_length[i]:  # beyond a last segment that does not extend (the layout checks prevent it)
        u = cv.seg_length[i]
    k0, dk = cv.kappa0[i], cv.dkappa[i]
    out[C_KAPPA] = k0 + dk * u
    out[C_DKAPPA] = dk
    out[C_HEAD] = cv.head0[i] + k0 * u + 0.5 * dk * u * u
    out[C_LAT] = cv.lat0[i] + cv.head0[i] * u + 0.5 * k0 * u * u + dk * u * u * u / 6.0
    h = cv.cant0[i] + cv.dcant[i] * u
    e = cv.cant_base
    out[C_PHI] = math.asin(h / e)
    out[C_DPHI] = cv.dcant[i] / math.sqrt(e * e - h * h)
    out[C_WID] = cv.wid0[i] + cv.dwid[i] * u
    out[C_DWID] = cv.dwid[i]


@njit(**NO_NRT, cache=True)
def curve_terms(cv, speed, s_car, dt, cl, cl_prev, xv, vv, xg, vg, fv):
    """Add the curve's terms for the car centre at s_car: xg = xv + G, vg = vv + dG/dt (the coordinates the
    suspension sees), the body loads and the frames' inertial and gyroscopic terms into fv. cl, cl_prev:
    (7, NCL) the centre line at each body (this step, one step back; the kernel reads cl's wheelset rows)."""
    v = speed
    for i in range(xv.size):
        xg[i] = xv[i]
        vg[i] = vv[i]
    for b in range(N_BODIES):
        centre_line_at(cv, s_car + cv.body_x[b], cl[b])
        centre_line_at(cv, s_car + cv.body_x[b] - v * dt, cl_prev[b])
    c0 = cl[0]
    g = cv.gravity
    for b in range(N_BODIES):
        c = cl[b]
        dx = cv.body_x[b]
        o = 5 * b
        if b > 0:
            xg[o] += c[C_LAT] - c0[C_LAT] - c0[C_HEAD] * dx
            xg[o + 2] += c[C_PHI] - c0[C_PHI]
            xg[o + 3] += c[C_HEAD] - c0[C_HEAD]
            vg[o] += v * (c[C_HEAD] - c0[C_HEAD] - c0[C_KAPPA] * dx)
            vg[o + 2] += v * (c[C_DPHI] - c0[C_DPHI])
            vg[o + 3] += v * (c[C_KAPPA] - c0[C_KAPPA])
        cph, sph = math.cos(c[C_PHI]), math.sin(c[C_PHI])
        ac = v * v * c[C_KAPPA]
        m = cv.body_mass[b]
        fv[o] += m * (g * sph - ac * cph)
        fv[o + 1] += m * (g * (cph - 1.0) + ac * sph)
        if dt > 0.0:  # the frame's angular accelerations over the step (an impulse where v phi_t' jumps)
            fv[o + 2] -= cv.roll_inertia[b] * v * (c[C_DPHI] - cl_prev[b][C_DPHI]) / dt
            fv[o + 3] -= cv.yaw_inertia[b] * v * (c[C_KAPPA] - cl_prev[b][C_KAPPA]) / dt
        else:
            fv[o + 3] -= cv.yaw_inertia[b] * v * v * c[C_DKAPPA]
    wr, wy = v * c0[C_DPHI], v * c0[C_KAPPA]
    for i in range(fv.size):
        fv[i] -= cv.gyro_roll[i] * wr + cv.gyro_yaw[i] * wy
