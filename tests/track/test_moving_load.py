"""Moving loads on the cyclic track, integrated with Zhai's scheme (sim_helpers.run_zhai).

* A constant load moving slowly (5 m/s; sleeper passing 8 Hz, far below the track's first resonance
  at about 45 Hz) must give, at a fixed rail point, the static deflection bowl of the independent FE
  ring (fe_reference.py) shifted by the load position: within 2 % of the peak deflection (the
  modal-vs-FE static difference is below 1 %, quasi-static dynamic amplification below 0.5 %).
* A car's eight wheels (unsprung mass, Hertz springs) at 300 km/h: the wheel-rail forces on the
  default 60 m ring and on a 307 m ring agree to 0.1 % of the static load, so the ring's wrap
  around does not reach the wheels.
* Runs of any length: on a 38.4 m ring a bogie laps three times; the force at the same place on the
  ring two laps apart differs by less than 0.05 % of the static load (the response under the load
  does not drift with distance).
"""

import math

import numpy as np
import pytest

from fe_reference import FERing
from flexrail.track import build_track, new_track_work, static_state
from sim_helpers import run_zhai

DT = 1e-4
G_HERTZ = 3.86e-8 * 0.43**-0.115  # Zhai's worn-tread contact constant, R = 0.43 m (docs/references.md [Zhai2020])


def _wheels_at_rest(model, wx, wr, load):
    q = static_state(model, wx, wr, load)
    from flexrail.track import rail_kinematics

    kin = np.zeros((wx.size, 6))
    rail_kinematics(model, new_track_work(model), q, np.zeros(model.n_dof), wx, wr, kin)
    zw = kin[:, 0] + G_HERTZ * load ** (2.0 / 3.0)
    return q, zw


def _run(model, wx, wr, speed, n_steps, load, wheel_mass, probe=np.zeros(1)):
    if wheel_mass > 0:
        q, zw = _wheels_at_rest(model, wx, wr, load)
    else:
        q, zw = static_state(model, wx, wr, load), np.zeros(wx.size)
    forces = np.zeros((n_steps, wx.size))
    defl = np.zeros((n_steps, probe.size))
    run_zhai(model, new_track_work(model), q, np.zeros(model.n_dof), wx, wr, speed, DT, n_steps, load, wheel_mass, G_HERTZ,
             zw, np.zeros(wx.size), probe, forces, defl)
    return forces, defl


def test_slow_moving_load_reproduces_static_bowl(short_spec):
    model = build_track(short_spec)
    fe = FERing(short_spec, model.n_sleepers, n_elem=12)
    load = 7.0e4
    x_fe, w_fe = fe.static(load, "midspan")
    speed, x_probe, start = 5.0, 20.1, 20.1 - 3.0
    n = int(6.0 / speed / DT)
    _, defl = _run(model, np.array([start]), np.array([0]), speed, n, np.array([load]), 0.0,
                   probe=np.array([x_probe]))
    rel = x_probe - (start + speed * DT * np.arange(1, n + 1))  # probe relative to the load
    expected = np.interp(-rel, x_fe, w_fe)
    err = np.max(np.abs(defl[:, 0] - expected))
    assert err < 0.02 * w_fe.max(), err / w_fe.max()
    assert defl[:, 0].max() == pytest.approx(w_fe.max(), rel=0.02)


def _car(offset=5.0):
    axles = offset + np.array([0.0, 2.5, 18.0, 20.5])
    return np.concatenate([axles, axles]), np.array([0] * 4 + [1] * 4, dtype=np.int64)


def test_longer_ring_gives_same_wheel_rail_forces(track_spec):
    wx, wr = _car()
    load = np.full(8, 6.5e4)
    speed = 300 / 3.6
    n = 4000
    f_short, _ = _run(build_track(track_spec), wx, wr, speed, n, load, 925.0)
    f_long, _ = _run(build_track(track_spec.model_copy(update={"window_length": 300.0})), wx, wr, speed, n,
                     load, 925.0)
    assert np.ptp(f_short) > 0.02 * load[0]  # the sleeper passing excites a real dynamic force
    assert np.max(np.abs(f_short - f_long)) < 1e-3 * load[0]


def test_response_under_load_repeats_lap_after_lap(short_spec):
    model = build_track(short_spec)
    speed = 300 / 3.6
    steps_per_bay = round(model.spacing / speed / DT)
    assert math.isclose(steps_per_bay * speed * DT, model.spacing, rel_tol=1e-9)
    lap = steps_per_bay * model.n_sleepers
    wx = np.array([1.0, 3.5, 1.0, 3.5])
    wr = np.array([0, 0, 1, 1], dtype=np.int64)
    load = np.full(4, 6.5e4)
    forces, _ = _run(model, wx, wr, speed, 3 * lap, load, 925.0)
    assert np.ptp(forces[2 * lap:]) > 0.005 * load[0]  # sleeper passing: about 1 % of the load
    assert np.max(np.abs(forces[2 * lap:] - forces[lap: 2 * lap])) < 5e-4 * load[0]
