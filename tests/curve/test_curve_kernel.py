"""The curve's terms in the time loop (flexrail.curve.kernel) against an independent evaluation of the geometry.

The reference side does not use the kernel's segment integrals: the offset of each body's track frame from the
car body's comes from the centre line integrated in a ground frame (flexrail.curve.geometry.centre_line,
Simpson's rule on cos/sin of the exact heading) and rotated into the car body's tangent; the rates are central
differences of those offsets in time; the loads are the closed forms of docs/theory/curves.md section 6 with
the cant angle and curvature of flexrail.curve.geometry. A mirror test runs the whole kernel through a right-
and a left-hand curve.
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from flexrail import load_config
from flexrail.constants import GRAVITY
from flexrail.curve import geometry
from flexrail.curve.kernel import C_KAPPA, NCL, curve_terms
from flexrail.solver import kernel as K
from flexrail.solver.build import build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.solver.simulate import data_of

V = 300 / 3.6


def _layout(direction: str, n_modes: int = 2, speed: float = V) -> list[str]:
    return [f"axle.n_modes={n_modes}", "excitation.irregularity.kind=none", "solver.duration=0.05", f"solver.speed={speed}",
            'track.layout=[{kind="straight",length=30.0},{kind="transition",length=40.0},'
            f'{{kind="curve",length=100.0,radius=900.0,direction="{direction}",cant=0.12,gauge_widening=0.004}},'
            '{kind="transition",length=40.0},{kind="straight",length=10.0}]']


@pytest.fixture(scope="module")
def right():
    return build_simulation(load_config(overrides=_layout("right")))


def _frame_offsets(layout, s_car, body_x):
    """(y, yaw, roll) of each body's track frame seen from the car body's, from the ground-frame centre line."""
    s, X, Y = geometry.centre_line(layout, s_end=s_car + 40.0, spacing=0.002)
    th_c = float(geometry.heading(layout, s_car))
    p_c = np.array([np.interp(s_car, s, X), np.interp(s_car, s, Y)])
    out = []
    for dx in body_x:
        sb = s_car + dx
        d = np.array([np.interp(sb, s, X), np.interp(sb, s, Y)]) - p_c
        lateral = -np.sin(th_c) * d[0] + np.cos(th_c) * d[1]
        out.append((lateral, float(geometry.heading(layout, sb)) - th_c,
                    float(geometry.cant_angle(layout, sb) - geometry.cant_angle(layout, s_car))))
    return np.array(out)


@pytest.mark.parametrize("s_car", [45.0, 75.0, 120.0, 195.0])  # transition in, circle (twice), transition out
def test_frame_offsets_loads_and_rates(right, s_car):
    sim = right
    cv = sim.model.curve
    layout = geometry.layout_of(sim.spec)
    n = sim.vehicle.mass.size
    rng = np.random.default_rng(3)
    xv, vv = rng.normal(0, 1e-3, n), rng.normal(0, 1e-2, n)
    xg, vg, fv = np.zeros(n), np.zeros(n), np.zeros(n)
    cl, cl_prev = np.zeros((7, NCL)), np.zeros((7, NCL))
    dt = 1e-4
    curve_terms(cv, V, s_car, dt, cl, cl_prev, xv, vv, xg, vg, fv)
    body_x = cv.body_x
    G = _frame_offsets(layout, s_car, body_x)
    # central difference over h = 0.05 m of travel: its error v h^2 / 6 |kappa'(s_b) - kappa'(s_car)| <= 1e-6 m/s;
    # the linear interpolation of the centre line at 2 mm, kappa (2 mm)^2 / 8 = 6e-10 m, adds v 6e-10 / h = 1e-6 m/s
    h = 0.05
    dG = (_frame_offsets(layout, s_car + h, body_x) - _frame_offsets(layout, s_car - h, body_x)) * V / (2 * h)
    rigid = np.arange(35)
    dx, dv = (xg - xv)[rigid].reshape(7, 5), (vg - vv)[rigid].reshape(7, 5)
    assert np.all(xg[35:] == xv[35:]) and np.all(vg[35:] == vv[35:])  # the bending coordinates see no frame
    # the versine of the 2.5 m wheelbase at R = 900 m is 0.9 mm, of the 18 m bogie distance 45 mm: the
    # small-angle offsets of the kernel differ from the exact chord by ~(kappa dx)^2 / 6 ~ 7e-5 relatively
    np.testing.assert_allclose(dx[:, 0], G[:, 0], rtol=2e-4, atol=1e-9)
    np.testing.assert_allclose(dx[:, 3], G[:, 1], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(dx[:, 2], G[:, 2], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(dv[:, 0], dG[:, 0], rtol=2e-4, atol=5e-6)
    np.testing.assert_allclose(dv[:, 3], dG[:, 1], rtol=1e-6, atol=1e-10)
    np.testing.assert_allclose(dv[:, 2], dG[:, 2], rtol=1e-6, atol=1e-10)
    assert np.all(dx[:, [1, 4]] == 0) and np.all(dv[:, [1, 4]] == 0)
    # loads in each body's own frame: -m a_q laterally, m (g cos phi + v^2 kappa sin phi - g) normally,
    # the frame's yaw and roll accelerations over the step; the gyroscopic terms of the car frame's rates
    m = sim.vehicle.mass
    f = np.zeros(n)
    for b in range(7):
        sb = s_car + body_x[b]
        k, phi = float(geometry.curvature(layout, sb)), float(geometry.cant_angle(layout, sb))
        f[5 * b] = m[5 * b] * (GRAVITY * np.sin(phi) - V * V * k * np.cos(phi))
        f[5 * b + 1] = m[5 * b] * (GRAVITY * (np.cos(phi) - 1) + V * V * k * np.sin(phi))
        dk = k - float(geometry.curvature(layout, sb - V * dt))
        dphi = float(geometry.cant_angle_derivative(layout, sb) - geometry.cant_angle_derivative(layout, sb - V * dt))
        f[5 * b + 3] = -m[5 * b + 3] * V * dk / dt
        f[5 * b + 2] = -m[5 * b + 2] * V * dphi / dt
    omega = np.zeros(n)  # the car body frame's roll and yaw rates on every wheelset's roll and yaw
    for j in range(4):
        omega[15 + 5 * j + 2] = V * float(geometry.cant_angle_derivative(layout, s_car))
        omega[15 + 5 * j + 3] = V * float(geometry.curvature(layout, s_car))
    f -= sim.vehicle.gyroscopic @ omega
    np.testing.assert_allclose(fv, f, rtol=1e-9, atol=1e-9 * np.abs(f).max())
    assert np.abs(f[:35:5]).max() > 100.0  # the lateral loads are exercised (kN on the car body)


def test_a_straight_layout_adds_nothing():
    """Straight segments only: the kernel's curve terms are exactly zero (no frame offsets, no loads)."""
    sim = build_simulation(load_config(overrides=[
        "excitation.irregularity.kind=none", 'track.layout=[{kind="straight",length=500.0}]']))
    n = sim.vehicle.mass.size
    xv, vv = np.linspace(0, 1e-3, n), np.linspace(0, 1e-2, n)
    xg, vg, fv = np.zeros(n), np.zeros(n), np.zeros(n)
    curve_terms(sim.model.curve, V, 100.0, 1e-4, np.zeros((7, NCL)), np.zeros((7, NCL)), xv, vv, xg, vg, fv)
    assert np.all(xg == xv) and np.all(vg == vv) and np.all(fv == 0.0)


def _mirror(n_modes, seat_shape):
    """Sign of each vehicle coordinate under the left-right mirror: y, roll, yaw flip; z, pitch, spin stay;
    a bending mode keeps its sign when its shape is symmetric about the axle's centre."""
    sign = np.tile([-1.0, 1.0, -1.0, -1.0, 1.0], 7)
    modes = []
    for _ in range(4):
        for p in range(2):
            for i in range(n_modes):
                modes.append(1.0 if np.isclose(seat_shape[p, 0, i], seat_shape[p, 1, i]) else -1.0)
    return np.concatenate([sign, modes])


def test_left_and_right_hand_curves_mirror():
    """The whole kernel (frames, loads, creepages with the absolute yaw rate, widening, contact, track) through a
    right- and a left-hand curve from the same state: mirror images of each other. From the static state on
    the straight, the front wheelset at s = 29 m, 1 m before the transition, the car runs 3000 steps (0.3 s,
    12 m at 40 m/s) into it;
    the left and right wheels use mirrored contact tables and rail rows, so the two runs differ by round-off
    amplified by the contact's stiffness (1e-6 relative, as the kernel against its NumPy reference)."""
    runs = []
    for direction in ("right", "left"):
        sim = build_simulation(load_config(overrides=_layout(direction, speed=40.0)))  # a_q = 1 m/s^2 in the curve
        st, ws, _ = initial_state(sim)
        data = data_of(sim, st, ws)
        n = 3000
        record = np.zeros((n, 8 * K.NREC_WHEEL + 2 * st.xv.size))
        step0 = int(round((29.0 - sim.x_start) / (40.0 * sim.spec.solver.time_step)))
        status, done, _ = K.run_chunk(sim.model, data, n, step0, sim.spec.solver.time_step, 0.5, 0.5, 10**6, record, 1, 0)
        assert status == K.STATUS_OK and done == n
        runs.append((sim, copy.deepcopy(st.xv), record))
    (sim, xr_, rec_r), (_, xl_, rec_l) = runs
    sign = _mirror(sim.vehicle.n_modes, sim.vehicle.modal.seat_shape)
    assert np.abs(xr_[:35:5]).max() > 1e-5  # the curve did move the bodies laterally (> 0.01 mm)
    np.testing.assert_allclose(xl_, sign * xr_, rtol=1e-6, atol=1e-9 * np.abs(xr_).max())
    q_r = rec_r[:, [w * K.NREC_WHEEL + K.W_Q for w in range(8)]]
    q_l = rec_l[:, [(w ^ 1) * K.NREC_WHEEL + K.W_Q for w in range(8)]]
    y_r = rec_r[:, [w * K.NREC_WHEEL + K.W_Y for w in range(8)]]
    y_l = rec_l[:, [(w ^ 1) * K.NREC_WHEEL + K.W_Y for w in range(8)]]
    np.testing.assert_allclose(q_l, q_r, rtol=1e-6)
    np.testing.assert_allclose(y_l, -y_r, rtol=1e-6, atol=1e-6 * np.abs(y_r).max())
    # the gauge widening reaches the contact: each rail outward by w / 2 in the recorded lateral rail position,
    # w = 4 mm x 11 m / 40 m under the front wheelset, 11 m into the transition at the end
    irr = rec_r[-1, [w * K.NREC_WHEEL + K.W_IRR_Y for w in range(8)]]
    np.testing.assert_allclose(irr[1::2], -irr[0::2], rtol=1e-12)
    s_front = 29.0 + 40.0 * n * sim.spec.solver.time_step
    assert irr[1] == pytest.approx(0.5 * 0.004 * (s_front - 30.0) / 40.0, rel=1e-9)


def test_the_wheelset_frame_curvature_reaches_the_creepages(right):
    """kappa of each wheelset's frame (cl rows 3-6) is the layout's at the wheelset: the value the creepages'
    absolute yaw rate v kappa uses."""
    sim = right
    cv = sim.model.curve
    layout = geometry.layout_of(sim.spec)
    n = sim.vehicle.mass.size
    cl = np.zeros((7, NCL))
    s_car = 60.0
    curve_terms(cv, V, s_car, 1e-4, cl, np.zeros((7, NCL)), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n),
                np.zeros(n))
    expect = geometry.curvature(layout, s_car + sim.vehicle.wheelset_x)
    np.testing.assert_allclose(cl[3:, C_KAPPA], expect, rtol=1e-12)


@pytest.mark.parametrize("law", ["she", "polach", "fastsim"])
def test_two_point_contact_carries_both_points_forces(law):
    """A wheel pressed against its rail at a lateral offset where the profiles touch at the tread and at the
    flange (LMA on CHN60, left wheel 9-12 mm toward its rail, yawed as a leading wheelset in a curve): both
    points get a Hertz normal force and creep forces by the chosen law, and the wheel's force is their sum in
    the contact frames of docs/theory/contact.md (n = (0, -sigma sin delta, -cos delta), e2 = (0, cos delta,
    -sigma sin delta)), assembled here from the per-point values."""
    from flexrail.contact.geometry import F_ANGLE, F_GAP, NFIELDS
    from flexrail.contact.table import wheel_contact
    from flexrail.solver.wheel_rail import (
        NPT, NRES, R_FX, R_FY, R_FZ, R_NORMAL, R_NORMAL_FLANGE, R_NPTS, T_NORMAL, T_TX, T_TY, wheel_rail_forces)
    from flexrail.vehicle.dummy import NPOSE, P_SPIN, P_VY, P_Y, P_YAW, P_Z

    sim = build_simulation(load_config(overrides=["excitation.irregularity.kind=none", f"contact.creep_model={law}"]))
    table, cp = sim.table, sim.cp
    geo = np.zeros((2, NFIELDS))
    found = None
    for dy in np.linspace(-0.008, -0.013, 51):  # the left wheel moves toward its rail (-Y)
        wheel_contact(table, 0, dy, 0.0, -3e-3, geo)
        if geo[0, F_GAP] < 1e-3 and geo[1, F_GAP] < 1e-3:
            found = dy
            break
    assert found is not None, "no two-point pose in 8-13 mm"
    pose = np.zeros(NPOSE)
    pose[P_Y], pose[P_YAW] = found, -3e-3
    pose[P_Z] = max(geo[0, F_GAP], geo[1, F_GAP]) + 6e-5  # both points pressed in
    pose[P_VY] = -0.05  # sliding toward the rail: lateral creepage at both points
    pose[P_SPIN] = cp.speed / sim.vehicle.wheel_radius
    res, pts = np.zeros(NRES), np.zeros((2, NPT))
    n = wheel_rail_forces(table, 0, pose, np.zeros(6), np.zeros(4), cp, np.zeros(3), np.zeros(2), 0.0, geo,
                          np.zeros(4), np.zeros(3), pts, res)
    assert n == 2 and res[R_NPTS] == 2
    assert np.all(pts[:, T_NORMAL] > 1e3)  # kN at both points
    assert np.all(np.abs(pts[:, T_TY]) > 1.0) and np.all(np.abs(pts[:, T_TX]) > 1.0)
    sigma = -1.0
    delta = geo[:, F_ANGLE]
    fy = np.sum(pts[:, T_TY] * np.cos(delta) - sigma * np.sin(delta) * pts[:, T_NORMAL])
    fz = np.sum(-sigma * np.sin(delta) * pts[:, T_TY] - np.cos(delta) * pts[:, T_NORMAL])
    assert res[R_FX] == pytest.approx(pts[:, T_TX].sum(), rel=1e-12)
    assert res[R_FY] == pytest.approx(fy, rel=1e-12)
    assert res[R_FZ] == pytest.approx(fz, rel=1e-12)
    assert res[R_NORMAL] == pytest.approx(pts[:, T_NORMAL].sum(), rel=1e-12)
    assert res[R_NORMAL_FLANGE] == pytest.approx(pts[1, T_NORMAL], rel=1e-12)
    assert delta[1] > 0.5 > delta[0]  # the flange point is steep (> 29 deg), the tread flat
