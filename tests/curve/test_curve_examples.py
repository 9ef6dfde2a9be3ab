"""The example curve files validate, describe their layout, and hold the values their comments quote."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from flexrail.config import load_config
from flexrail.curve import geometry as G
from flexrail.curve import quasi_static as QS

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "curves"


@pytest.mark.parametrize("name", ["high_speed_R7000.toml", "tight_R600.toml"])
def test_example_validates_and_describes_its_layout(name):
    from flexrail.validate import validate

    spec = load_config(path=EXAMPLES / name)
    lay = G.layout_of(spec)
    # the whole car clears the last transition before the run ends
    last_transition_end = float(lay.end[-2])
    assert G.run_end_position(spec) - 20.5 > last_transition_end
    report = validate(spec, stability=False)
    assert report.ok, [str(e) for e in report.errors]
    check = [c for c in report.checks if c.name == "track layout"][0]
    assert "2 straight, 2 transition, 1 curve" in check.detail and "curve 2: R = " in check.detail


def test_high_speed_values():
    spec = load_config(path=EXAMPLES / "high_speed_R7000.toml")
    lay = G.layout_of(spec)
    c = spec.track.layout[2]
    assert (c.radius, c.cant, spec.track.layout[1].length, spec.track.layout[3].length) == (7000, 0.175, 300, 300)
    e = G.cant_base(spec)
    assert e == 2 * 0.7465
    hd = QS.cant_deficiency(spec.solver.speed, float(G.curvature(lay, 800.0)), float(G.cant(lay, 800.0)), e)
    assert hd == pytest.approx(-0.024016, abs=1e-6)  # the value quoted in the file and docs/validation/curves.md


def test_tight_curve_runs_at_its_balancing_speed():
    spec = load_config(path=EXAMPLES / "tight_R600.toml")
    lay = G.layout_of(spec)
    s = 370.0  # inside the circular part
    assert G.curvature(lay, s) == pytest.approx(-1 / 600) and G.segment_index(lay, s) == 2
    v_b = QS.balancing_speed(600.0, 0.15, G.cant_base(spec))
    assert v_b == pytest.approx(24.379644, rel=1e-7)  # sqrt(9.81 x 600 x 0.15 / sqrt(1.493^2 - 0.15^2))
    assert spec.solver.speed == pytest.approx(v_b, rel=1e-5)  # the file gives 6 digits
    # flange contact needs the finer step and the 1 kHz lateral rail basis (the file's comment)
    assert spec.solver.time_step == 5e-5 and spec.track.cutoff_frequency_lateral == 1000.0
    a_q = QS.uncompensated_acceleration(spec.solver.speed, G.curvature(lay, s), G.cant_angle(lay, s))
    assert abs(a_q) < 1e-4  # m/s^2: the rounding of the speed in the file
    assert np.isclose(G.heading(lay, 1000.0), -(300 + 120) / 600)
