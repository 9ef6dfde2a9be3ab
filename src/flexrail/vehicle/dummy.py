"""Kinematics of each wheel and of its dummy rigid half-wheelset (paper Eqs. 26-31, docs/references.md [Zhong2014]).

Wheel s of wheelset j (sigma = -1 left, +1 right) sits at the seat y_s of the axle. Its centre
moves with the rigid wheelset and with the bending of the axle at the seat:

    c = (0, y_w, z_w) + Rx(phi_w) [dx_b, sigma b0, dz_b]^T - [0, sigma b0, 0]^T  (+ yaw, first order)

with dz_b = sum U_vi(y_s) q_vi (vertical plane, +Z) and dx_b = sum U_hi(y_s) q_hi (horizontal
plane, +X). The wheel turns with the bending slope at its seat:

    roll_DW = phi_w + sum U_vi'(y_s) q_vi,   yaw_DW = psi_w - sum U_hi'(y_s) q_hi.

(The minus sign: a yaw psi about +Z moves the right side backward, x = -psi y, so a horizontal
slope du_x/dy is a yaw of -du_x/dy.) The dummy half-wheelset DW_s is the rigid wheelset whose
wheel s coincides with the real wheel: its centre is c - Rx(roll_DW)[0, sigma b0, 0] + [0, sigma b0, 0]
(the paper's Eq. 27). With zero bending both dummies coincide with the rigid wheelset exactly.
"""

from __future__ import annotations

import math

from numba import njit

from flexrail._jit import NO_NRT
from flexrail.vehicle.layout import modes_base, wheelset_base

# pose layout (wheel centre displacement and wheel orientation, track frame)
P_Y, P_Z, P_ROLL, P_YAW, P_X = 0, 1, 2, 3, 4
P_VY, P_VZ, P_VROLL, P_VYAW, P_VX, P_SPIN = 5, 6, 7, 8, 9, 10
NPOSE = 11


@njit(**NO_NRT, cache=True)
def wheel_pose(xv, vv, j, side, n_modes, seat_shape, seat_slope, speed, r0, b0, pose):
    """Fill ``pose`` (NPOSE) for wheel ``side`` (0 left, 1 right) of wheelset ``j``.

    xv, vv: vehicle coordinates and velocities (flexrail.vehicle.layout); seat_shape,
    seat_slope: (2 planes, 2 sides, N) modal values at the seats.
    """
    sigma = 2.0 * side - 1.0
    b = wheelset_base(j)
    y, z, phi, psi = xv[b], xv[b + 1], xv[b + 2], xv[b + 3]
    vy, vz, vphi, vpsi, vtheta = vv[b], vv[b + 1], vv[b + 2], vv[b + 3], vv[b + 4]
    dz = ddz = dx = ddx = broll = dbroll = byaw = dbyaw = 0.0
    m0 = modes_base(n_modes, j)
    for i in range(n_modes):
        qv, qh = xv[m0 + i], xv[m0 + n_modes + i]
        dqv, dqh = vv[m0 + i], vv[m0 + n_modes + i]
        dz += seat_shape[0, side, i] * qv
        ddz += seat_shape[0, side, i] * dqv
        broll += seat_slope[0, side, i] * qv
        dbroll += seat_slope[0, side, i] * dqv
        dx += seat_shape[1, side, i] * qh
        ddx += seat_shape[1, side, i] * dqh
        byaw -= seat_slope[1, side, i] * qh
        dbyaw -= seat_slope[1, side, i] * dqh
    c, s = math.cos(phi), math.sin(phi)
    arm_y = sigma * b0 * c - dz * s  # rotated seat offset, lateral
    arm_z = sigma * b0 * s + dz * c  # rotated seat offset, vertical
    pose[P_Y] = y + arm_y - sigma * b0
    pose[P_Z] = z + arm_z
    pose[P_ROLL] = phi + broll
    pose[P_YAW] = psi + byaw
    pose[P_X] = dx - sigma * b0 * psi
    pose[P_VY] = vy - arm_z * vphi - ddz * s
    pose[P_VZ] = vz + arm_y * vphi + ddz * c
    pose[P_VROLL] = vphi + dbroll
    pose[P_VYAW] = vpsi + dbyaw
    pose[P_VX] = ddx - sigma * b0 * vpsi
    pose[P_SPIN] = speed / r0 + vtheta


@njit(**NO_NRT, cache=True)
def dummy_centre(pose, side, b0, out):
    """Centre of the dummy half-wheelset of this wheel: out = (y, z, roll, yaw) (paper Eq. 27)."""
    sigma = 2.0 * side - 1.0
    roll = pose[P_ROLL]
    out[0] = pose[P_Y] - sigma * b0 * math.cos(roll) + sigma * b0
    out[1] = pose[P_Z] - sigma * b0 * math.sin(roll)
    out[2] = roll
    out[3] = pose[P_YAW]
