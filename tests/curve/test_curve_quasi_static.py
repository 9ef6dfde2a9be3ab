"""Quasi-static curve quantities against closed forms and a published design rule."""

from __future__ import annotations

import numpy as np
import pytest

from flexrail.curve import quasi_static as QS

E, g = 1.493, QS.G


def test_balancing_speed_zeroes_the_acceleration():
    for R, h in ((7000.0, 0.175), (600.0, 0.15), (300.0, 0.2)):
        phi = np.arcsin(h / E)
        v = QS.balancing_speed(R, h, E)
        assert QS.uncompensated_acceleration(v, 1 / R, phi) == pytest.approx(0, abs=1e-12)
        v_lin = QS.balancing_speed(R, h, E, exact=False)
        assert QS.cant_deficiency(v_lin, 1 / R, h, E) == pytest.approx(0, abs=1e-15)
        assert QS.uncompensated_acceleration(v_lin, 1 / R, phi, exact=False) == pytest.approx(0, abs=1e-12)
        # the two differ by the factor (1 - (h/e)^2)^(-1/4) exactly
        assert v / v_lin == pytest.approx((1 - (h / E) ** 2) ** -0.25, rel=1e-14)
    assert QS.balancing_speed(7000.0, 0.175, E) * 3.6 == pytest.approx(324.10, abs=0.01)  # g = 9.81 m/s^2


def test_equilibrium_cant_rule_11_8():
    # the classical design rule h [mm] = 11.8 V^2 / R (V in km/h, R in m) is e v^2/(g R) with e = 1500 mm:
    # 1500 / (9.81 x 3.6^2) = 11.80 (rounded to 3 digits: 1.3e-4 relative)
    for V, R in ((350.0, 7000.0), (300.0, 7000.0), (160.0, 1600.0)):
        h = QS.equilibrium_cant(V / 3.6, 1 / R, 1.5, g=9.81) * 1e3
        assert h == pytest.approx(11.8 * V ** 2 / R, rel=2e-4)
    # 300 km/h through R = 7000 m with 175 mm cant: a cant excess of 24.0 mm (e = 2 b0 = 1.493 m)
    # 1.493 x 83.333^2 / (9.81 x 7000) - 0.175 = 0.150984 - 0.175 (g = flexrail.constants.GRAVITY)
    assert QS.cant_deficiency(300 / 3.6, 1 / 7000, 0.175, E) == pytest.approx(-0.024016, abs=1e-6)


def test_linear_and_exact_acceleration_and_the_total_load():
    v, k = 300 / 3.6, 1 / 7000
    for h in (0.0, 0.05, 0.175):
        phi = np.arcsin(h / E)
        a_ex = QS.uncompensated_acceleration(v, k, phi)
        a_lin = QS.uncompensated_acceleration(v, k, phi, exact=False)
        # the linear form is g h_d / e exactly (sin phi = h / e); the exact one differs by v^2 k (1 - cos phi)
        assert a_lin == pytest.approx(g * QS.cant_deficiency(v, k, h, E) / E, rel=1e-12, abs=1e-15)
        assert a_lin - a_ex == pytest.approx(v * v * k * (1 - np.cos(phi)), rel=1e-9, abs=1e-15)
        assert abs(a_ex - a_lin) <= v * v * k * phi ** 2 / 2
        # rotating the frame keeps the length of (centripetal - gravity): a_q^2 + n^2 = (v^2 k)^2 + g^2
        n = QS.normal_acceleration(v, k, phi)
        assert a_ex ** 2 + n ** 2 == pytest.approx((v * v * k) ** 2 + g ** 2, rel=1e-14)


def test_left_hand_curve_is_the_mirror():
    v, k, h = 50.0, 1 / 600, 0.1
    phi = np.arcsin(h / E)
    assert QS.uncompensated_acceleration(v, -k, -phi) == -QS.uncompensated_acceleration(v, k, phi)
    assert QS.cant_deficiency(v, -k, -h, E) == -QS.cant_deficiency(v, k, h, E)


def test_errors():
    with pytest.raises(ValueError):
        QS.balancing_speed(-5.0, 0.1, E)
    with pytest.raises(ValueError):
        QS.cant_deficiency(10.0, 1e-3, 0.1, 0.0)
