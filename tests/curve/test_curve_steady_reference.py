"""The steady-curving reference (steady_curving_reference.py) against hand-derived closed forms.

Every closed form is derived from the reference's equations by elimination (docs/theory/curves.md section 4),
so these tests check the assembly of the 6 x 6 system (signs, versine and tangent-rotation terms) and give
the numbers the kernel integration will be held against (docs/validation/curves.md).
"""

from __future__ import annotations

import numpy as np
import pytest

from flexrail.config import load_config
from flexrail.curve import quasi_static as QS
from steady_curving_reference import (flexible_bogie_closed_form, inputs_from_spec, pure_rolling_offset,
                                      rigid_bogie_closed_form, solve_bogie, solve_free_wheelset)

KAPPA = 1 / 7000


@pytest.fixture(scope="module")
def params():
    return inputs_from_spec(load_config())


def test_inputs_from_the_preset(params):
    p = params
    assert (p.r0, p.b0, p.a, p.x_c) == (0.43, 0.7465, 1.25, 9.0)
    assert p.k_y == 2 * 6.47e6 and p.k_psi == 2 * 1.0e7 * 1.0 ** 2 and p.k_s == pytest.approx(2 * 1.5e5 * 1.23 ** 2)
    assert p.m_b == 2400 + 33800 / 2 and p.m_w == 1850
    # profile-pair values (LMA on CHN60, 1:40): plausible ranges, not reference values
    assert 0.02 < p.conicity < 0.2 and 5e6 < p.f22 < p.f11 < 2e7 and p.k_g > 0
    # spin: f23 / r0 x d(sin dR - sin dL)/dy = 19.9 kN m / 0.43 m x 10.34 1/m (docs/validation/curves.md)
    assert 0 < p.k_sp < p.k_g and p.k_sp == pytest.approx(4.78e5, rel=0.01)


def test_free_wheelset_pure_rolling(params):
    # y = -r0 b0 kappa / lambda exactly (longitudinal creep vanishes); psi = ((k_g - k_sp) y + m a_q) / (2 f22)
    for kappa, a_q in ((KAPPA, 0.0), (1 / 600, 0.0), (KAPPA, 0.4), (-1 / 600, -0.3)):
        y, psi = solve_free_wheelset(params, kappa, a_q)
        y0 = pure_rolling_offset(params, kappa)
        assert y == pytest.approx(y0, rel=1e-12)
        k = params.k_g - params.k_sp
        assert psi == pytest.approx((k * y0 + params.m_w * a_q) / (2 * params.f22), rel=1e-12)
    # zhong2014: |y0| = 0.43 x 0.7465 / (lambda x 7000) = 0.65 mm
    assert abs(pure_rolling_offset(params, KAPPA)) == pytest.approx(0.43 * 0.7465 / (params.conicity * 7000))


@pytest.mark.parametrize("kappa", [KAPPA, 1 / 600, -1 / 2000])
def test_flexible_bogie_closed_form(params, kappa):
    p = params.with_(k_g=0.0, k_sp=0.0, m_w=0.0, m_b=0.0, k_s=0.0)
    sol = solve_bogie(p, kappa)
    y, psi, psi_b = flexible_bogie_closed_form(p, kappa)
    # both are exact solutions of the same linear equations: agreement to round-off (cond(A) ~ 1e8)
    np.testing.assert_allclose(sol.y, y, rtol=1e-9)
    np.testing.assert_allclose(sol.psi, psi, rtol=1e-9)
    assert sol.psi_b == pytest.approx(psi_b, rel=1e-9)


def test_rigid_bogie_limit(params):
    # k_y, k_psi -> infinity: the closed form holds up to the relative correction
    # 4 f11 f22 b0 lambda (a^2/k_psi + 1/k_y) / (r0 k_psi) of the flexible solution, ~1e-9 at 1e6 x stiffer
    p = params.with_(k_g=0.0, k_sp=0.0, k_s=0.0, k_y=params.k_y * 1e6, k_psi=params.k_psi * 1e6)
    corr = 4 * p.f11 * p.f22 * p.b0 * p.conicity * (p.a ** 2 / p.k_psi + 1 / p.k_y) / (p.r0 * p.k_psi)
    assert corr < 1e-8
    m_total = 2 * p.m_w + p.m_b
    for a_q in (0.0, 0.3, -0.2):
        sol = solve_bogie(p, KAPPA, a_q)
        y, psi = rigid_bogie_closed_form(p, KAPPA, a_q, m_total)
        # psi_1 = psi_b - kappa a can cancel to ~1e-6 rad out of terms of ~2e-4: absolute tolerance 1e-6 kappa a
        np.testing.assert_allclose(sol.psi, psi, rtol=1e-6, atol=1e-6 * KAPPA * p.a)
        np.testing.assert_allclose(sol.y, y, rtol=1e-6)
    # the rigid bogie's leading wheelset: attack angle -a/R (nose outward) without a_q
    assert solve_bogie(p, KAPPA).psi[0] == pytest.approx(-1.25 / 7000, rel=1e-6)


def test_soft_bogie_tends_to_free_wheelsets(params):
    # k -> 0 (no inertial load): each wheelset curves on its own, at the pure-rolling offset and radial
    p = params.with_(k_g=0.0, k_sp=0.0, m_w=0.0, m_b=0.0, k_s=0.0, k_y=1.0, k_psi=1.0)
    sol = solve_bogie(p, KAPPA)
    np.testing.assert_allclose(sol.y, pure_rolling_offset(p, KAPPA), rtol=1e-6)
    assert np.max(np.abs(sol.psi)) < 1e-12


def test_full_model_equilibrium_and_mirror(params):
    p = params
    h = 0.05
    v = 300 / 3.6
    a_q = float(QS.uncompensated_acceleration(v, KAPPA, np.arcsin(h / (2 * p.b0))))
    sol = solve_bogie(p, KAPPA, a_q)
    # the rails carry the whole unbalanced load of bogie + wheelsets (exact for the equations)
    assert sol.rail_lateral.sum() == pytest.approx((2 * p.m_w + p.m_b) * a_q, rel=1e-10)
    # longitudinal creep forces of a wheelset are equal and opposite (no net traction)
    np.testing.assert_allclose(sol.fx.sum(axis=1), 0.0, atol=1e-9)
    # at balance (a_q = 0) in a tight right-hand curve: leading wheelset nose outward (negative), trailing
    # inward, both shifted outward (to the left, -Y); with a large a_q the lateral creep it needs dominates
    tight = solve_bogie(p, 1 / 600, 0.0)
    assert tight.psi[0] < 0 < tight.psi[1] and np.all(tight.y < 0)
    # a left-hand curve is the mirror image
    mir = solve_bogie(p, -KAPPA, -a_q)
    np.testing.assert_allclose(mir.y, -sol.y, rtol=1e-12)
    np.testing.assert_allclose(mir.psi, -sol.psi, rtol=1e-12)


def test_reference_numbers_for_the_validation_page(params):
    """Numbers quoted in docs/validation/curves.md (R = 7000 m, 175 mm cant, 300 km/h; and R = 600 m at v_b)."""
    p = params
    v = 300 / 3.6
    a_q = float(QS.uncompensated_acceleration(v, KAPPA, np.arcsin(0.175 / (2 * p.b0))))
    # exact: 0.99206 cos(0.11749) - 9.81 x 0.175 / 1.493 = -0.1646 (the linear g h_d / e gives -0.1578)
    assert a_q == pytest.approx(-0.16464, abs=1e-4)
    sol = solve_bogie(p, KAPPA, a_q)
    tight = solve_bogie(p, 1 / 600, 0.0)
    lines = [f"R7000 a_q={a_q:.4f} y={sol.y * 1e3} mm psi={sol.psi * 1e3} mrad",
             f"R600 y={tight.y * 1e3} mm psi={tight.psi * 1e3} mrad"]
    print("\n".join(lines))
    assert np.all(np.isfinite(sol.y)) and np.all(np.isfinite(tight.y))
