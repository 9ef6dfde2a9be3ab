"""Wheel-rail forces of one wheel, compiled: geometry lookup, Hertz, creepages, creep forces.

For wheel s (sigma = -1 left, +1 right) in the pose of its dummy half-wheelset
(flexrail.vehicle.dummy) against its rail (displacement, velocity and roll of the rail head at
the contact, plus the irregularity), for each contact point k (tread, flange):

* normal approach  dz = z_c - z_rail - z_irr - g_k  (vertical, Z down; z_rail the modal rail
  deflection); approach along the normal dn = dz cos(delta_k), shared by the Hertz spring and the
  rail's quasi-static residual flexibility (truncated modes) along the normal, in series:
  G N^(2/3) + (r_vert cos^2(delta) + r_lat sin^2(delta)) N = dn (N = 0 when dz <= 0: the wheel
  lifts); r_lat is the head's lateral flexibility (torsion lever included), which carries a flange
  contact's normal force;
* contact frame: normal on the wheel n = (0, -sigma sin delta, -cos delta), longitudinal
  e1 = (1, 0, 0), lateral e2 = (0, cos delta, -sigma sin delta) (e2 ~ +Y);
* creepages from the relative velocity of the wheel's material point at the contact
  (flexrail.contact.creep.creepages: wheel centre velocity + omega x rho - rail point velocity,
  spin about the normal pointing into the rail). The rail point moves with v times the
  irregularity slope (the rail is not straight) and with the rail's vibration: the head's
  lateral velocity (shear centre + h_head * roll rate), and the vertical velocity plus
  a * roll rate at the contact's lateral position a on the head. The rail's roll rate has no
  component along the contact normal (the normal lies in the Y-Z plane), so it does not enter
  the spin creepage. Creep forces by the chosen law (flexrail.contact.creep.creep_forces);
* non-steady lateral creep: the lateral creep force does not follow the steady-state law at once.
  Between the wheel's rigid motion and the modal rail there are two compliances in series with
  the creep law: the tangential compliance of the contact patch (Kalker's simplified theory:
  uniform displacement over the ellipse, k_t = pi a b / L2 = 3 pi b G C22 / 8) and the rail's
  quasi-static residual flexibility along the lateral contact direction (r = cos^2 delta r_lat +
  sin^2 delta r_vert, the truncated rail modes); k_s = 1 / (1/k_t + r). The slip is the rigid
  creepage plus the rate of the elastic deflection, xi_s = xi_y + (dF/dt) / (k_s v), and the force
  is the creep law at the slip, F = Ty(xi_x, xi_s, xi_sp): for the linear law a relaxation
  tau dF/dt + F = F_ss with tau = f22 / (v k_s) (2-5e-4 s on the tread). It is integrated by
  backward Euler, F_{n+1} = Ty(xi_x, xi_y + (F_{n+1} - F_n) / (k_s v dt), xi_sp), solved by Newton
  per point: L-stable, and through saturation the force can change by at most k_s v dt times the
  creepage per step, so a light rail head in full slip does not chatter (an explicit saturated
  creep force flips sign every step there). Without the series compliance the creep damping on the
  rail head's small effective mass (~2.6 kg for a 2.2 kHz basis) would need dt < ~2e-5 s; with it
  the stiffest coupling is the series spring on that mass, which the stability check covers
  (docs/theory/coupled-model.md). The longitudinal force and the spin moment are the law's at the
  same slip (their own patch relaxation time 8a / (3 pi v) ~ 6e-5 s is below the step, and no rail
  DOF moves along X). The recorded creepage is the slip xi_s;
* the force on the wheel F = Tx e1 + Ty e2 + N n and the spin moment Msp about the rail-ward
  normal (0, sigma sin delta, cos delta) act at the contact;
  the rail gets -F.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

from flexrail._jit import NO_NRT
from flexrail.contact.creep import creep_forces, creepages
from flexrail.contact.geometry import (
    P_R0, F_ANGLE, F_CURV_A, F_CURV_B, F_GAP, F_RADIUS, F_RHO_Y, F_RHO_Z, F_X_LEAD, F_Y_RAIL, F_Y_WHEEL,
    NO_CONTACT_GAP,
)
from flexrail.contact.hertz import hertz_constant, hertz_constant_zhai, hertz_semi_axes
from flexrail.contact.kalker import kalker_coefficients
from flexrail.contact.table import wheel_contact
from flexrail.vehicle.dummy import P_ROLL, P_SPIN, P_VROLL, P_VX, P_VY, P_VYAW, P_VZ, P_YAW, P_Y, P_Z



class ContactParams(NamedTuple):
    """The contact laws' parameters as the kernel reads them (typed fields of the Model)."""

    speed: float  # forward speed v [m/s]
    friction: float  # mu [1]
    young: float  # E [Pa]
    poisson: float  # nu [1]
    shear: float  # G used in Kalker's coefficients [Pa]
    normal_law: int  # NORMAL_ZHAI_CONICAL, NORMAL_ZHAI_WORN or NORMAL_HERTZ
    creep_law: int  # flexrail.contact.creep.CREEP_* code
NORMAL_ZHAI_CONICAL, NORMAL_ZHAI_WORN, NORMAL_HERTZ = 0, 1, 2

# rail state at the contact (rk): from flexrail.track rail_kinematics
RK_Z, RK_VZ, RK_Y, RK_VY, RK_ROLL, RK_VROLL = 0, 1, 2, 3, 4, 5
# irregularity at the contact for this rail (irr): z, y, dz/dx, dy/dx
IR_Z, IR_Y, IR_DZ, IR_DY = 0, 1, 2, 3

# results per wheel (res)
R_FX, R_FY, R_FZ, R_MX, R_MY, R_MZ = 0, 1, 2, 3, 4, 5  # force on the wheel, moment about wheel centre
R_NORMAL, R_NORMAL_FLANGE, R_PEN = 6, 7, 8
R_XIX, R_XIY, R_XISP, R_TX, R_TY, R_MSP = 9, 10, 11, 12, 13, 14
R_YRAIL, R_YWHEEL, R_ANGLE, R_RADIUS, R_NPTS = 15, 16, 17, 18, 19
R_RAIL_ARM = 20  # lateral position of the (force-weighted) contact on the rail [m]
R_TY0, R_TY1 = 21, 22  # lateral creep force of each slot after relaxation [N] (state of the next step)
R_OUTSIDE = 23  # how far the wheel's pose lies beyond the contact table's lateral or roll range [grid steps]
NRES = 24
# per-point scratch (pts[k, T_*])
T_NORMAL, T_SD, T_CD, T_TX, T_TY, T_MSP, T_XIX, T_XIY, T_XISP = range(9)
NPT = 9
CREEP_STEP = 1e-7  # finite-difference step of the creep law's tangent in xi_y [-]
MAX_NEWTON = 20  # iterations of the non-steady lateral creep force (3-5 are typical)
NEWTON_TOL = 1e-10  # ... relative to |F| + mu N


@njit(**NO_NRT, cache=True)
def _normal_constant(cp, radius, A, B):
    model = cp.normal_law
    if model == NORMAL_HERTZ:
        return hertz_constant(A, B, cp.young, cp.poisson)
    return hertz_constant_zhai(radius, 0 if model == NORMAL_ZHAI_CONICAL else 1)


@njit(**NO_NRT, cache=True)
def normal_force_in_series(approach, G, compliance):
    """N with the Hertz spring in series with a linear compliance: G N^(2/3) + c N = approach.

    The compliance is the rail's quasi-static residual flexibility (truncated modes) along the
    normal. Newton on s = N^(1/3), where the equation G s^2 + c s^3 = approach is convex and
    increasing, started from the c = 0 root (an upper bound): monotone convergence.
    """
    if approach <= 0.0:
        return 0.0
    s = math.sqrt(approach / G)
    if compliance > 0.0:
        for _ in range(30):
            f = G * s * s + compliance * s * s * s - approach
            step = f / (2.0 * G * s + 3.0 * compliance * s * s)
            s -= step
            if abs(step) <= 1e-14 * s:
                break
    return s * s * s


@njit(**NO_NRT, cache=True)
def wheel_rail_forces(table, side, pose, rk, irr, cp, rres, ty_prev, dt, geo, kal, creep, pts, res):
    """Forces of one wheel; geo (2, NFIELDS), kal (4,), creep (3,), pts (2, NPT) scratch; res (NRES,).

    rres (3,): the rail's quasi-static residual flexibility under the wheel (vertical, lateral at
    the head [m/N], torsion); ty_prev (2,): each slot's lateral creep force of the last step [N];
    dt: the step over which it relaxes (0: the steady law, the static solver's case).

    Returns the number of points in contact (0 = wheel lifted).
    """
    sigma = 2.0 * side - 1.0
    for i in range(NRES):
        res[i] = 0.0
    # wheel centre seen from the rolled rail: the rail turns about its shear centre, so its roll
    # shifts the wheel centre (r0 above the head) by -r0 roll in the rail frame
    dy = pose[P_Y] - rk[RK_Y] - irr[IR_Y] - table.params[P_R0] * rk[RK_ROLL]
    roll = pose[P_ROLL] - rk[RK_ROLL]
    wheel_contact(table, side, dy, roll, pose[P_YAW], geo)
    res[R_OUTSIDE] = _outside_table(table, side, dy, roll)
    n_contact = 0
    w_best = -1.0
    for k in range(2):  # both slots: slot 0 (tread) may be empty while slot 1 (flange) is in contact
        for i in range(NPT):
            pts[k, i] = 0.0
        if geo[k, F_GAP] > 0.5 * NO_CONTACT_GAP:
            continue
        dz = pose[P_Z] - rk[RK_Z] - irr[IR_Z] - geo[k, F_GAP]
        if dz <= 0.0:
            continue
        delta = geo[k, F_ANGLE]
        sd, cd = math.sin(delta), math.cos(delta)
        G = _normal_constant(cp, geo[k, F_RADIUS], geo[k, F_CURV_A], geo[k, F_CURV_B])
        normal = normal_force_in_series(dz * cd, G, rres[0] * cd * cd + rres[1] * sd * sd)
        n_contact += 1
        _point_creep(side, pose, rk, irr, cp, geo, k, sd, cd, normal, rres, ty_prev[k], dt, kal, creep, pts[k])
        if normal > w_best:  # report the geometry of the most loaded point
            w_best = normal
            res[R_PEN] = dz
            res[R_YRAIL], res[R_YWHEEL] = geo[k, F_Y_RAIL], geo[k, F_Y_WHEEL]
            res[R_ANGLE], res[R_RADIUS] = delta, geo[k, F_RADIUS]
        pts[k, T_NORMAL] = normal
    best = -1.0
    for k in range(2):
        normal = pts[k, T_NORMAL]
        if normal <= 0.0:
            continue
        _add_point_forces(sigma, geo, k, pts[k], res)
        res[R_RAIL_ARM] += normal * geo[k, F_Y_RAIL]
        if k == 1:
            res[R_NORMAL_FLANGE] = normal
        res[R_NORMAL] += normal
        if normal > best:  # creepages and creep forces of the most loaded point
            best = normal
            res[R_XIX], res[R_XIY], res[R_XISP] = pts[k, T_XIX], pts[k, T_XIY], pts[k, T_XISP]
            res[R_TX], res[R_TY], res[R_MSP] = pts[k, T_TX], pts[k, T_TY], pts[k, T_MSP]
    res[R_TY0], res[R_TY1] = pts[0, T_TY], pts[1, T_TY]
    if res[R_NORMAL] > 0.0:
        res[R_RAIL_ARM] /= res[R_NORMAL]
    res[R_NPTS] = n_contact
    return n_contact


@njit(**NO_NRT, cache=True)
def _outside_table(table, side, dy, roll):
    """Distance of the pose beyond the table's grid, in grid steps (0 inside; the table clamps there)."""
    g = table.grid
    if side == 0:
        dy, roll = -dy, -roll
    x = (dy - table.params[P_R0] * math.sin(roll) - g[0]) / g[1]
    y = (roll - g[3]) / g[4]
    return max(0.0, -x, x - (g[2] - 1.0), -y, y - (g[5] - 1.0))


@njit(**NO_NRT, cache=True)
def _point_creep(side, pose, rk, irr, cp, geo, k, sd, cd, normal, rres, ty_prev, dt, kal, creep, pt):
    """Creepages and creep forces of contact point k into pt (NPT,).

    With dt > 0 the lateral force is that of the non-steady law over the step (backward Euler of the
    series spring): F = Ty(xi_x, xi_y + (F - F_n) / (k_s v dt), xi_sp), solved by Newton (the left
    side minus the right rises with slope >= 1 in F, so the root is unique); the longitudinal force
    and the spin moment come from the law at the same slip. dt = 0: the steady law at xi_y.
    """
    v = cp.speed
    # rail point velocity: travel along a wavy rail, plus the rail's vibration at the contact point
    vr_y = v * irr[IR_DY] + rk[RK_VY]
    vr_z = v * irr[IR_DZ] + rk[RK_VZ] + geo[k, F_Y_RAIL] * rk[RK_VROLL]
    creepages(v, v + pose[P_VX], pose[P_VY], pose[P_VZ], pose[P_VROLL], pose[P_VYAW], pose[P_SPIN], pose[P_YAW],
              pose[P_ROLL], geo[k, F_X_LEAD], geo[k, F_RHO_Y], geo[k, F_RHO_Z], geo[k, F_ANGLE], side, vr_y, vr_z, creep)
    xi_x, xi_y, xi_sp = creep[0], creep[1], creep[2]
    a, b = hertz_semi_axes(geo[k, F_CURV_A], geo[k, F_CURV_B], normal, cp.young, cp.poisson)
    kalker_coefficients(a / b, cp.poisson, kal)
    mu, g, law = cp.friction, cp.shear, cp.creep_law
    pt[T_SD], pt[T_CD] = sd, cd
    k_patch = 0.375 * math.pi * b * g * kal[1]  # tangential stiffness of the patch, pi a b / L2
    xi_s = xi_y
    if dt > 0.0 and k_patch > 0.0:
        r = cd * cd * rres[1] + sd * sd * rres[0]  # rail residual flexibility along the lateral direction
        kvdt = v * dt / (1.0 / k_patch + r)  # series spring times v dt [N]
        f = ty_prev
        for _ in range(MAX_NEWTON):
            xi_s = xi_y + (f - ty_prev) / kvdt
            creep_forces(xi_x, xi_s, xi_sp, normal, a, b, g, kal, mu, law, creep)
            t0 = creep[1]
            step = math.copysign(CREEP_STEP, xi_s)  # mirrored wheels get mirrored iterates exactly
            creep_forces(xi_x, xi_s + step, xi_sp, normal, a, b, g, kal, mu, law, creep)
            slope = 1.0 - (creep[1] - t0) / step / kvdt  # >= 1: the law's tangent is <= 0
            df = (f - t0) / slope
            f -= df
            if abs(df) <= NEWTON_TOL * (abs(f) + mu * normal):
                break
        xi_s = xi_y + (f - ty_prev) / kvdt
    creep_forces(xi_x, xi_s, xi_sp, normal, a, b, g, kal, mu, law, creep)
    pt[T_TX], pt[T_TY], pt[T_MSP] = creep[0], creep[1], creep[2]
    pt[T_XIX], pt[T_XIY], pt[T_XISP] = xi_x, xi_s, xi_sp


@njit(**NO_NRT, cache=True)
def _add_point_forces(sigma, geo, k, pt, res):
    """Add one contact point's force and moment on the wheel to ``res``."""
    sd, cd, normal = pt[T_SD], pt[T_CD], pt[T_NORMAL]
    tx, ty, msp = pt[T_TX], pt[T_TY], pt[T_MSP]
    rx, ry, rz = geo[k, F_X_LEAD], geo[k, F_RHO_Y], geo[k, F_RHO_Z]
    # force on the wheel in track axes, and moment about the wheel centre (rho x F + Msp n)
    fx = tx
    fy = ty * cd - sigma * sd * normal
    fz = -sigma * sd * ty - cd * normal
    res[R_FX] += fx
    res[R_FY] += fy
    res[R_FZ] += fz
    res[R_MX] += ry * fz - rz * fy
    res[R_MY] += rz * fx - rx * fz + sigma * sd * msp  # spin moment about n = (0, sigma sd, cd)
    res[R_MZ] += rx * fy - ry * fx + cd * msp
