"""Runs through curves against independent references (docs/validation/curves.md).

Two runs of the preset car with rigid wheelsets on an ideal track (no irregularity), shared by the tests:

* A: R = 7000 m right-hand, 175 mm cant, 300 km/h (a cant excess: a_q = -0.165 m/s^2), in and out through 300 m
  transitions; 13.3 s. References: the momentum balance of the whole car (exact in a steady state), the linear
  steady-curving solution of tests/curve/steady_curving_reference.py (a two-axle bogie with linear creep,
  conicity and gravitational stiffness, written from the classical theory, not from flexrail's code), and the
  quasi-static a_q of every body along the transition.
* B: R = 600 m, 150 mm cant at its balancing speed (87.8 km/h), 40 m transition; 6 s at dt = 5e-5 s with a
  1 kHz lateral rail basis (flange contact: docs/theory/curves.md section 7). References: zero total lateral
  load at a_q = 0, the two-point (tread + flange) contact of the leading wheels.
"""

from __future__ import annotations

import numpy as np
import pytest

from flexrail import load_config
from flexrail.constants import GRAVITY
from flexrail.curve import geometry, quasi_static
from flexrail.solver.simulate import simulate
from steady_curving_reference import inputs_from_spec, solve_bogie

CHANNELS = ('output.channels=["wheel_rail_lateral_force","wheel_rail_vertical_force","wheelset_displacement",'
            '"rail_displacement","flange_normal_force","contact_points","normal_force"]')


def _spec(layout: str, *extra: str):
    return load_config(overrides=["axle.n_modes=0", "excitation.irregularity.kind=none", CHANNELS,
                                  f"track.layout={layout}", *extra])


@pytest.fixture(scope="module")
def run_a():
    spec = _spec('[{kind="straight",length=30.0},{kind="transition",length=300.0},'
                 '{kind="curve",length=500.0,radius=7000.0,direction="right",cant=0.175},'
                 '{kind="transition",length=300.0},{kind="straight",length=100.0}]', "solver.duration=13.3")
    return spec, simulate(spec)


@pytest.fixture(scope="module")
def run_b():
    spec = _spec('[{kind="straight",length=30.0},{kind="transition",length=40.0},'
                 '{kind="curve",length=500.0,radius=600.0,direction="right",cant=0.15}]',
                 "solver.duration=6.0", "solver.time_step=5e-5", "track.cutoff_frequency_lateral=1000.0",
                 f"solver.speed={float(quasi_static.balancing_speed(600.0, 0.15, 1.493)):.6f}")
    return spec, simulate(spec)


def _masses(spec):
    v = spec.vehicle
    lc, lt = v.geometry.half_bogie_distance, v.geometry.half_wheelbase
    body_x = np.array([0.0, lc, -lc, lc + lt, lc - lt, -lc + lt, -lc - lt])
    mass = np.array([v.carbody.mass] + [v.bogie.mass] * 2 + [v.wheelset.mass] * 4)
    return body_x, mass


def _steady(ds):
    """Run A's steady window: 5.5-9.5 s, the whole car in the circle (330-830 m) for 1.6 s before it."""
    t = ds["time"].values
    return (t > 5.5) & (t < 9.5)


def _car_centre(spec, ds):
    g = spec.vehicle.geometry
    return ds["distance"].values - (g.half_bogie_distance + g.half_wheelbase)


def test_steady_curving_momentum_balance(run_a):
    """In the circular part the rails carry the whole car's unbalanced load: sum Y = -M a_q, sum Q = M (g cos phi
    + v^2 kappa sin phi) (docs/theory/curves.md section 6). Exact in a steady state; the car body still sways
    (its lateral-roll mode, std 1.2 mm) over the 4 s mean, which leaves 0.3 % in sum Y: tolerance 1 %; the vertical
    motion is settled: 0.05 %."""
    spec, ds = run_a
    sel = _steady(ds)
    layout = geometry.layout_of(spec)
    assert np.all(geometry.segment_index(layout, _car_centre(spec, ds)[sel] - 10.25) == 2)  # all in the circle
    phi = np.arcsin(0.175 / 1.493)
    v = spec.solver.speed
    M = spec.vehicle.carbody.mass + 2 * spec.vehicle.bogie.mass + 4 * spec.vehicle.wheelset.mass
    a_q = v * v / 7000.0 * np.cos(phi) - GRAVITY * np.sin(phi)
    Y = ds["wheel_rail_lateral_force"].values[sel].sum(axis=(1, 2)).mean()
    Q = ds["wheel_rail_vertical_force"].values[sel].sum(axis=(1, 2)).mean()
    assert Y == pytest.approx(-M * a_q, rel=0.01)
    assert Q == pytest.approx(M * (GRAVITY * np.cos(phi) + v * v / 7000.0 * np.sin(phi)), rel=5e-4)


def test_steady_curving_against_the_linear_bogie(run_a):
    """Wheelset offsets (relative to the rails under them) and angles of attack of both bogies against the linear
    steady-curving reference with the run's a_q (section 4 of docs/theory/curves.md), each bogie with its own
    place in the car (x_c = +-l_c for the secondary yaw stiffness to the car body). The reference has the
    gravitational and the spin-creep lateral stiffness (k_g = 0.58, k_sp = 0.48 MN/m). Tolerances: the car
    body's sway (std 0.2 mm / 0.06 mrad over the 4 s, about four periods) leaves +-0.1 mm (5 %) and +-0.03 mrad in
    the means; saturation (SHE law), the flexible track and the spin moments the reference leaves out are below
    that. 10 % on the offsets and on the leading angle of attack, 0.03 mrad on the trailing one (a difference of
    terms ten times larger). Measured: within 6 % and 0.008 mrad."""
    spec, ds = run_a
    sel = _steady(ds)
    v = spec.solver.speed
    a_q = float(quasi_static.uncompensated_acceleration(v, 1 / 7000.0, np.arcsin(0.175 / 1.493)))
    params = inputs_from_spec(spec)
    wd = ds["wheelset_displacement"].values[sel].mean(axis=0)
    rail_y = ds["rail_displacement"].sel(direction="lateral").values[sel].mean(axis=(0, 2))
    y = wd[:, 0] - rail_y
    psi = wd[:, 3]
    for bogie, x_c in ((0, params.x_c), (1, -params.x_c)):
        ref = solve_bogie(params.with_(x_c=x_c), 1 / 7000.0, a_q)
        lead, trail = 2 * bogie, 2 * bogie + 1
        assert y[lead] == pytest.approx(ref.y[0], rel=0.10)
        assert y[trail] == pytest.approx(ref.y[1], rel=0.10)
        assert psi[lead] == pytest.approx(ref.psi[0], rel=0.10)
        assert psi[trail] == pytest.approx(ref.psi[1], abs=3e-5)
    # both leading wheelsets run nose outward (psi < 0 in a right-hand curve) and offset outward (y < 0)
    assert psi[0] < 0 and psi[2] < 0 and np.all(y < 0)


def test_transitions_follow_the_cant_deficiency(run_a):
    """In and out through both 300 m transitions the car's total lateral rail force follows the quasi-static load
    of every body at its own position, -sum_b m_b a_q(s_b(t)) (a_q from the layout's curvature and cant, the exact
    formula). Where a linear cant ramp starts and ends its roll rate v phi_t' jumps; the impulse sets the
    bogies and the car body swaying (+-5 kN on the rails near 3.5 Hz and slower sway near 1 Hz: the physics of a
    kinked ramp, docs/theory/curves.md section 6). Both signals go through the same zero-phase low-pass
    (2nd-order Butterworth at 0.3 Hz, forward and backward), which keeps the quasi-static part (the 3.6 s ramps)
    and attenuates the sway by (0.3 / f)^4 (1 % at 1 Hz): the remainder stays within 5 % of the value in the
    curve along the whole run (measured 2.8 %, at the kinks)."""
    from scipy.signal import butter, filtfilt

    spec, ds = run_a
    layout = geometry.layout_of(spec)
    body_x, mass = _masses(spec)
    s_car = _car_centre(spec, ds)
    s_b = s_car[:, None] + body_x[None, :]
    phi = geometry.cant_angle(layout, s_b)
    a_q = quasi_static.uncompensated_acceleration(spec.solver.speed, geometry.curvature(layout, s_b), phi)
    expect = -(a_q * mass).sum(axis=1)
    Y = ds["wheel_rail_lateral_force"].values.sum(axis=(1, 2))
    full = abs(float(expect[_steady(ds)].mean()))
    assert full == pytest.approx(7573, rel=2e-3)  # M |a_q|: 55.0 t x 0.1646 m/s^2 (M = 33.8 + 2 x 2.4 + 4 x 1.85 t)
    t = ds["time"].values
    b, a = butter(2, 0.3 / (0.5 / (t[1] - t[0])))
    remainder = filtfilt(b, a, Y) - filtfilt(b, a, expect)
    assert np.abs(remainder).max() < 0.05 * full
    # the layout does ramp through the run: the formula goes from 0 to the curve's value and back (at the end the
    # rear of the car is still on the exit ramp's last 20 m: 2 % of the value left)
    assert abs(expect[0]) < 1e-9 and abs(expect[-1]) < 0.03 * full


def test_balancing_speed_and_flange_contact(run_b):
    """At the balancing speed of R = 600 m / 150 mm (a_q = 0 in the circle) the rails carry no net lateral load:
    the sum of all eight wheels' Y vanishes (within 1 % of the leading wheels' Y; the car body's lateral mode is
    settled in 6 s). The wheelsets still steer through the curve: the leading ones run in flange contact with
    the outer (left) rail, tread and flange both loaded (two-point contact), Y of the outer wheel outward."""
    spec, ds = run_b
    sel = ds["time"].values > 4.0
    layout = geometry.layout_of(spec)
    assert np.all(geometry.segment_index(layout, _car_centre(spec, ds)[sel] - 10.25) == 2)
    Y = ds["wheel_rail_lateral_force"].values[sel].mean(axis=0)  # (wheelset, side)
    lead_outer = Y[0, 0]
    assert lead_outer < -5e3  # the outer rail pushed outward by the leading wheel's flange
    assert abs(Y.sum()) < 0.01 * abs(lead_outer)
    for bogie in (0, 1):  # each bogie's two wheelsets: their steering forces cancel too (no load on the bogie)
        assert abs(Y[2 * bogie: 2 * bogie + 2].sum()) < 0.02 * abs(lead_outer)
    flange = ds["flange_normal_force"].values[sel].mean(axis=0)
    normal = ds["normal_force"].values[sel].mean(axis=0)
    points = ds["contact_points"].values[sel]
    for lead in (0, 2):
        assert np.all(points[:, lead, 0] == 2)  # tread and flange of the outer wheel
        assert 0.1 * normal[lead, 0] < flange[lead, 0] < 0.9 * normal[lead, 0]
    assert np.all(points[:, [1, 3], :] == 1)  # the trailing wheelsets stay on their treads
