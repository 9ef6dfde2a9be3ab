"""The compiled time loop: Zhai's explicit scheme over the coupled vehicle-track state.

One call of :func:`run_chunk` advances ``n_steps`` steps without allocating. It reads an immutable
:class:`~flexrail.solver.state.Model` (vehicle, yaw dampers, track, contact table, contact
parameters, excitation tables) and writes only into a :class:`~flexrail.solver.state.Data` (the
vehicle and track coordinates, velocities and accelerations, every other evolving quantity, and all
scratch), so two runs can share one model in two threads (the loop releases the GIL). Every
recorded step writes one row of the record buffer (layout in flexrail.results.record_layout).

Wheels are numbered w = 2 j + side (wheelset j = 0..3 front to rear, side 0 left, 1 right).
The front wheelset is at track position x = x_start + v t; wheelset j is
``wheelset_x[0] - wheelset_x[j]`` behind it.
"""

from __future__ import annotations

import math

from numba import njit

from flexrail._jit import NO_NRT
from flexrail.excitation.defects import wheel_defect_at
from flexrail.results.record_layout import (  # noqa: F401  (re-exported: K.W_*, K.NREC_WHEEL)
    NREC_WHEEL, VEHICLE_OFFSET, W_ANGLE, W_DROLL, W_DY, W_DYAW, W_DZ, W_IRR_Y, W_IRR_Z, W_MSP, W_N, W_NFLANGE,
    W_NPTS, W_PEN, W_Q, W_RADIUS, W_RAIL_Y, W_RAIL_Z, W_TX, W_TY, W_XISP, W_XIX, W_XIY, W_Y, W_YRAIL, W_YWHEEL,
)
from flexrail.excitation.rails import irregularity_at
from flexrail.solver.integrators import zhai_predict
from flexrail.solver.wheel_rail import (
    R_ANGLE, R_FX, R_FY, R_FZ, R_MX, R_MY, R_MZ, R_MSP, R_NORMAL, R_NORMAL_FLANGE, R_NPTS, R_PEN, R_RADIUS,
    R_OUTSIDE, R_RAIL_ARM, R_TX, R_TY, R_TY0, R_TY1, R_XISP, R_XIX, R_XIY, R_YRAIL, R_YWHEEL, wheel_rail_forces,
)
from flexrail.curve.kernel import C_DWID, C_KAPPA, C_WID, curve_terms
from flexrail.track.kernels import rail_kinematics, track_pads, track_rails
from flexrail.track.residual import residual_flexibility
from flexrail.vehicle.dummy import P_VX, P_VYAW, dummy_centre, wheel_pose
from flexrail.vehicle.layout import SPIN, modes_base, wheelset_base
from flexrail.vehicle.yaw_damper import advance_elongation, yaw_damper_forces

STATUS_OK, STATUS_NONFINITE, STATUS_LIFTED, STATUS_NYQUIST, STATUS_TABLE = 0, 1, 2, 3, 4
NYQUIST_STEPS = 40  # net steps (leaky count) in which a wheel's lateral force reverses its change stop a run
NYQUIST_SWING = 0.02  # ... each change larger than this fraction of the wheel's normal force


@njit(**NO_NRT, cache=True)
def _csr_sub(ptr, idx, val, x, out):
    """out -= A x for a CSR matrix A."""
    for i in range(ptr.size - 1):
        acc = 0.0
        for k in range(ptr[i], ptr[i + 1]):
            acc += val[k] * x[idx[k]]
        out[i] -= acc


@njit(**NO_NRT, cache=True)
def _add_wheel_loads(veh, j, side, res, fv):
    """Generalised forces of one wheel's contact on its wheelset (rigid DOF and bending modes)."""
    sigma = 2.0 * side - 1.0
    b0 = veh.b0
    b = wheelset_base(j)
    fx, fy, fz = res[R_FX], res[R_FY], res[R_FZ]
    mx, my, mz = res[R_MX], res[R_MY], res[R_MZ]
    fv[b] += fy
    fv[b + 1] += fz
    fv[b + 2] += mx + sigma * b0 * fz
    fv[b + 3] += mz - sigma * b0 * fx
    fv[b + 4] += -my
    n = veh.n_modes
    m0 = modes_base(n, j)
    for i in range(n):
        fv[m0 + i] += fz * veh.seat_shape[0, side, i] + mx * veh.seat_slope[0, side, i]
        fv[m0 + n + i] += fx * veh.seat_shape[1, side, i] - mz * veh.seat_slope[1, side, i]


@njit(**NO_NRT, cache=True)
def accelerations(model, t, dt, xv, vv, xt, vt, av, at, ws, tw):
    """Accelerations of vehicle (av) and track (at) at time t; per-wheel results in ws.res.

    model: the immutable Model; ws, tw: the run's Workspace and TrackWork (flexrail.solver.state).
    dt: the step since the last call, over which the lateral creep forces relax (ws.ty holds their
    last values, flexrail.solver.wheel_rail); dt = 0 (static solves) takes the steady creep law.
    """
    veh, yd, exc, cp, track = model.vehicle, model.yaw_dampers, model.excitation, model.contact, model.track
    speed = cp.speed
    # track positions of the wheels, pad forces and foundation accelerations (into at), rail kinematics
    # and irregularity under every wheel (one function with the rest: each compiled function that takes the
    # Model costs its compilation again)
    x_front = model.x_start + speed * t
    for w in range(8):
        j = w // 2
        ws.wheel_x[w] = x_front - (veh.wheelset_x[0] - veh.wheelset_x[j])
        ws.wheel_rail[w] = w % 2
    track_pads(track, tw, xt, vt, ws.wheel_x, ws.wheel_rail, speed, dt, at)
    rail_kinematics(track, tw, xt, vt, ws.wheel_x, ws.wheel_rail, ws.rk)
    # the rail modes left out of the basis respond quasi-statically: their deflection under the pads
    # is in rail_kinematics; under the other wheels of the same rail it is a constant flexibility of
    # the wheelbase (model.wheel_flex) times their loads of the last step (tw.wload[0], the track's record
    # of them: fz, fy and the torsion load mx + h_head fy; static evaluations keep the loads the
    # equilibrium set, flexrail.track.kernels.set_wheel_loads); under the wheel's own load
    # it is solved in series with the contact (along the normal with the Hertz spring, along the
    # lateral creep direction with the creep force, flexrail.solver.wheel_rail), not fed back as a
    # lagged displacement (that loop is unstable in flange contact: gain k_H sin^2(delta) r_lat > 1)
    h = track.h_head
    for w in range(8):
        for v in range(8):
            fl = model.wheel_flex[w, v]
            tor = fl[2] * tw.wload[0, v, 2]
            ws.rk[w, 0] += fl[0] * tw.wload[0, v, 0]
            ws.rk[w, 2] += fl[1] * tw.wload[0, v, 1] + h * tor
            ws.rk[w, 4] += tor
    residual_flexibility(track, ws.wheel_x, ws.wheel_rail, ws.rres)
    for w in range(8):
        irregularity_at(exc.irr_x0, exc.irr_dx, exc.irr_z, ws.wheel_x[w], ws.irr8)
        side = w % 2
        ws.irr[w, 0] = ws.irr8[side]
        ws.irr[w, 1] = ws.irr8[2 + side]
        ws.irr[w, 2] = ws.irr8[4 + side]
        ws.irr[w, 3] = ws.irr8[6 + side]
    for i in range(av.size):
        ws.fv[i] = veh.force[i]
    cv = model.curve
    xs, vs = xv, vv  # the coordinates the suspension sees: x + G, v + dG/dt in a curve (flexrail.curve.kernel)
    if cv.on:
        s_car = x_front - veh.wheelset_x[0]
        curve_terms(cv, speed, s_car, dt, ws.cl, ws.cl_prev, xv, vv, ws.xg, ws.vg, ws.fv)
        xs, vs = ws.xg, ws.vg
        for w in range(8):  # gauge widening: each rail shifted outward by w / 2
            c = ws.cl[3 + w // 2]
            sigma = 2.0 * (w % 2) - 1.0
            ws.irr[w, 1] += 0.5 * sigma * c[C_WID]
            ws.irr[w, 3] += 0.5 * sigma * c[C_DWID]
    for w in range(8):
        j, side = w // 2, w % 2
        wheel_pose(xv, vv, j, side, veh.n_modes, veh.seat_shape, veh.seat_slope, speed, veh.r0, veh.b0, ws.pose)
        if cv.on:  # the wheelset's absolute yaw rate: its frame turns at v kappa, the rails do not
            wz = speed * ws.cl[3 + j, C_KAPPA]
            ws.pose[P_VYAW] += wz
            ws.pose[P_VX] -= (2.0 * side - 1.0) * veh.b0 * wz
        if exc.wdef_active:  # wheel defect: radial deviation (material missing > 0) widens the gap
            theta = speed * t / veh.r0 + xv[wheelset_base(j) + SPIN]
            wheel_defect_at(exc.wdef_table, exc.wdef_dtheta, j, side, theta, ws.wdef)
            ws.irr[w, 0] += ws.wdef[0]
            ws.irr[w, 2] += ws.wdef[1] / veh.r0
        res = ws.res[w]
        wheel_rail_forces(model.table, side, ws.pose, ws.rk[w], ws.irr[w], cp, ws.rres[w], ws.ty[w], dt, ws.geo,
                          ws.kal, ws.creep, ws.pts, res)
        ws.ty[w, 0], ws.ty[w, 1] = res[R_TY0], res[R_TY1]
        _add_wheel_loads(veh, j, side, res, ws.fv)
        ws.fz[w] = -res[R_FZ]
        ws.fy[w] = -res[R_FY]
        ws.mx[w] = res[R_RAIL_ARM] * ws.fz[w]
        dummy_centre(ws.pose, side, veh.b0, ws.dummy[w])
    if yd.on:
        yaw_damper_forces(yd, ws.yd_e, xs, ws.yd_f, ws.fv)
    _csr_sub(veh.k_ptr, veh.k_idx, veh.k_val, xs, ws.fv)
    _csr_sub(veh.c_ptr, veh.c_idx, veh.c_val, vs, ws.fv)
    for i in range(av.size):
        av[i] = ws.fv[i] * veh.inv_mass[i]
    track_rails(model.track, tw, xt, ws.wheel_x, ws.wheel_rail, ws.fz, ws.fy, ws.mx, dt, at)


@njit(**NO_NRT, cache=True)
def _record(row, res, fz, fy, mx, dummy, rk, rres, irr, xv, av, h_head):
    """One record row (flexrail.results.record_layout) from the Workspace arrays it reads."""
    for w in range(8):
        r, o = res[w], w * NREC_WHEEL
        row[o + W_Q], row[o + W_Y] = fz[w], fy[w]
        row[o + W_N], row[o + W_NFLANGE], row[o + W_PEN] = r[R_NORMAL], r[R_NORMAL_FLANGE], r[R_PEN]
        row[o + W_YRAIL], row[o + W_YWHEEL] = r[R_YRAIL], r[R_YWHEEL]
        row[o + W_ANGLE], row[o + W_RADIUS] = r[R_ANGLE], r[R_RADIUS]
        row[o + W_XIX], row[o + W_XIY], row[o + W_XISP] = r[R_XIX], r[R_XIY], r[R_XISP]
        row[o + W_TX], row[o + W_TY], row[o + W_MSP], row[o + W_NPTS] = r[R_TX], r[R_TY], r[R_MSP], r[R_NPTS]
        for k in range(4):
            row[o + W_DY + k] = dummy[w, k]
        row[o + W_RAIL_Z] = rk[w, 0] + rres[w, 0] * fz[w]  # modes + left-out modes
        row[o + W_RAIL_Y] = rk[w, 2] + rres[w, 1] * fy[w] + h_head * rres[w, 2] * mx[w]
        row[o + W_IRR_Z], row[o + W_IRR_Y] = irr[w, 0], irr[w, 1]
    o = VEHICLE_OFFSET
    n = xv.size
    for i in range(n):
        row[o + i] = xv[i]
        row[o + n + i] = av[i]


@njit(**NO_NRT, cache=True, nogil=True)
def run_chunk(model, data, n_steps, step0, dt, psi, phi, lift_steps, record, rec_every, rec_row):
    """Advance ``n_steps`` Zhai steps from global step ``step0``; return (status, steps done, rows).

    model: the immutable Model; data: the run's Data (state, workspace, track scratch), the only
    thing written. Record rows are written from ``rec_row`` on.
    status: 0 ok, 1 a non-finite acceleration (ws.bad_dof names it), 2 a wheel lifted for more
    than ``lift_steps`` steps (ws.bad_dof holds the wheel), 3 a wheel's lateral force oscillates
    within a few steps (a numerical instability near the Nyquist frequency: its step-to-step change,
    larger than 2 % of the normal force, reverses sign in NYQUIST_STEPS more steps than it does not,
    which a force resolved by the step never does; ws.bad_dof holds the wheel), 4 a wheel's pose left
    the contact table's range by more than one grid step (flange climbing or a too small table;
    ws.bad_dof holds the wheel).
    """
    st, ws, tw = data.state, data.work, data.track
    for s in range(n_steps):
        n = step0 + s
        p, f = (0.0, 0.0) if n == 0 else (psi, phi)
        zhai_predict(st.xv, st.vv, st.av, st.avp, dt, p, f)
        zhai_predict(st.xt, st.vt, st.at, st.atp, dt, p, f)
        for i in range(st.av.size):
            st.avp[i] = st.av[i]
        for i in range(st.at.size):
            st.atp[i] = st.at[i]
        t = (n + 1) * dt
        if model.yaw_dampers.on:
            advance_elongation(model.yaw_dampers, ws.yd_e, ws.yd_f, dt)
        accelerations(model, t, dt, st.xv, st.vv, st.xt, st.vt, st.av, st.at, ws, tw)
        for i in range(st.av.size):
            if not math.isfinite(st.av[i]):
                ws.bad_dof[0] = i
                return STATUS_NONFINITE, s + 1, rec_row
        for w in range(8):
            ws.lift[w] = ws.lift[w] + 1 if ws.res[w, R_NPTS] == 0 else 0
            if ws.lift[w] > lift_steps:
                ws.bad_dof[0] = w
                return STATUS_LIFTED, s + 1, rec_row
            d = ws.fy[w] - ws.nyq_f[w, 0]
            swing = NYQUIST_SWING * ws.res[w, R_NORMAL]
            # leaky count: a beating numerical oscillation dips below the threshold near its nodes
            flip = d * ws.nyq_f[w, 1] < 0.0 and abs(d) > swing
            ws.nyq[w] = ws.nyq[w] + 1 if flip else max(ws.nyq[w] - 1, 0)
            ws.nyq_f[w, 0], ws.nyq_f[w, 1] = ws.fy[w], d
            if ws.nyq[w] > NYQUIST_STEPS:
                ws.bad_dof[0] = w
                return STATUS_NYQUIST, s + 1, rec_row
            if ws.res[w, R_OUTSIDE] > 1.0:
                ws.bad_dof[0] = w
                return STATUS_TABLE, s + 1, rec_row
        if (n + 1) % rec_every == 0 and rec_row < record.shape[0]:
            _record(record[rec_row], ws.res, ws.fz, ws.fy, ws.mx, ws.dummy, ws.rk, ws.rres, ws.irr, st.xv, st.av,
                    model.track.h_head)
            rec_row += 1
    return STATUS_OK, n_steps, rec_row
