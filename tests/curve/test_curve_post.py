"""Curving indices on synthetic signals with closed-form answers."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from flexrail.config.layout import CurveSegment, StraightSegment, TransitionSegment
from flexrail.config.vehicle import VehicleGeometrySpec
from flexrail.curve import geometry as G
from flexrail.post import curving as C

V, DT = 50.0, 1e-3  # [m/s], [s]: 0.05 m between samples
LAYOUT = G.build_layout((StraightSegment(kind="straight", length=100), TransitionSegment(kind="transition", length=60),
                         CurveSegment(kind="curve", length=200, radius=600, direction="right", cant=0.1),
                         TransitionSegment(kind="transition", length=60), StraightSegment(kind="straight", length=50)),
                        1.493)


def signal(values, name="x", extra_dims=()):
    t = DT * np.arange(values.shape[-1])
    dims = (*extra_dims, "time")
    return xr.DataArray(values, dims=dims, coords={"time": t, "distance": ("time", 30.0 + V * t)}, name=name)


def test_angle_of_attack():
    s = np.array([120.0, 300.0, 450.0])
    psi_t = G.heading(LAYOUT, s)
    # a wheelset exactly following the tangent has zero attack angle, in the ground frame and in a body frame
    np.testing.assert_allclose(C.angle_of_attack(psi_t, s, LAYOUT), 0.0, atol=1e-15)
    ref = s - 2.5
    np.testing.assert_allclose(C.angle_of_attack(psi_t - G.heading(LAYOUT, ref), s, LAYOUT, ref), 0.0, atol=1e-15)
    # in the circular part the heading grows by ds/R: a yaw held at the tangent 1.25 m back gives -1.25/600
    s0 = 300.0
    assert C.angle_of_attack(G.heading(LAYOUT, s0 - 1.25), s0, LAYOUT) == pytest.approx(-1.25 / 600, rel=1e-12)
    da = C.angle_of_attack(xr.DataArray(psi_t, dims="time"), s, LAYOUT)
    assert da.attrs["units"] == "rad"


def test_wheelset_positions():
    x = VehicleGeometrySpec(half_bogie_distance=9.0, half_wheelbase=1.25).wheelset_x
    pos = C.wheelset_positions(np.array([100.0, 200.0]), x)
    np.testing.assert_allclose(pos, [[100, 97.5, 82, 79.5], [200, 197.5, 182, 179.5]])


def test_sliding_yq_of_constant_plus_two_metre_wave():
    n = 4000
    s = 30.0 + V * DT * np.arange(n)
    q = np.full((2, n), 60e3)
    y = np.stack([np.full(n, -20e3), 15e3 + 5e3 * np.sin(2 * np.pi * s / 2.0)])  # wave of exactly 2 m
    Y = signal(y, "Y", ("side",)).assign_coords(side=["left", "right"])
    Q = signal(q, "Q", ("side",)).assign_coords(side=["left", "right"])
    yq = C.sliding_derailment_quotient(Y, Q, 2.0)
    inner = yq.isel(time=slice(100, -100)).values
    # a 2 m mean removes the 2 m wave (exactly, to the window's sample rounding: 40 samples of 0.05 m)
    np.testing.assert_allclose(inner[0], 20 / 60, rtol=1e-12)
    np.testing.assert_allclose(inner[1], 15 / 60, rtol=1e-9)
    assert np.isnan(yq.values[:, 0]).all()


def test_sum_y_against_prudhomme():
    n = 2000
    Y = signal(np.stack([np.full(n, 30e3), np.full(n, 20e3)]), "Y", ("side",)).assign_coords(side=["left", "right"])
    # P0 = 140 kN: limit 10 + 140/3 = 56.667 kN; sum Y = 50 kN -> 0.8824
    r = C.sum_y_ratio(Y, 140e3)
    assert float(r.isel(time=1000)) == pytest.approx(50 / (10 + 140 / 3), rel=1e-12)
    assert C.prudhomme_limit(140e3) == pytest.approx(56666.667, rel=1e-7)


def test_wheel_unloading_reused():
    Q = signal(np.array([[60e3, 45e3, 30e3]]), "Q", ("side",))
    np.testing.assert_allclose(C.wheel_unloading_ratio(Q, 60e3).values, [[0, 0.25, 0.5]])


def test_quasi_static_mean_over_the_circular_part():
    # x(s) = 3 + sin(2 pi (s - 160) / 20) inside the circle (10 whole periods over 200 m), 10 elsewhere
    n = int(round((500 - 30) / (V * DT)))
    s = 30.0 + V * DT * np.arange(n)
    inside = (s >= 160) & (s <= 360)
    x = np.where(inside, 3 + np.sin(2 * np.pi * (s - 160) / 20), 10.0)
    da = signal(x[None, :], "a_q", ("wheelset",))
    qs = C.quasi_static_value(da, LAYOUT)
    assert qs.dims == ("curve", "wheelset") and list(qs["curve"].values) == [2]
    # discrete mean of whole sine periods: 3 to round-off plus the one extra end sample (sin = 0 there)
    assert float(qs.sel(curve=2, wheelset=0)) == pytest.approx(3.0, abs=1e-9)
    # measured 20.5 m behind the front wheelset: the mask moves with it, signal shifted the same way
    x2 = np.where((s - 20.5 >= 160) & (s - 20.5 <= 360), 3.0, 10.0)
    assert float(C.quasi_static_value(signal(x2, "b"), LAYOUT, offset=20.5).sel(curve=2)) == pytest.approx(3.0)
    # trim leaves out the ends: a ramp over the circle has its mean at the centre either way
    ramp = np.where(inside, s - 160, 0.0)
    assert float(C.quasi_static_value(signal(ramp, "r"), LAYOUT, trim=50).sel(curve=2)) == pytest.approx(100.0, abs=1e-6)
