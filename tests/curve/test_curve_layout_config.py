"""track.layout: validation rules and the run guard (config only; no time loop runs)."""

from __future__ import annotations

import pytest

from flexrail.config import load_config
from flexrail.config.layout import RUN_START_MARGIN
from flexrail.errors import ConfigError

LEAD = '{kind="straight", length=100}'
TRANS = '{kind="transition", length=%g}'
CURVE = '{kind="curve", length=200, radius=%s, direction="right", cant=0.1}'


def layout(*items: str) -> str:
    return "track.layout=[" + ", ".join(items) + "]"


def err(*items: str, extra=()) -> str:
    with pytest.raises(ConfigError) as exc:
        load_config(overrides=[layout(*items), *extra])
    return str(exc.value)


def test_default_preset_is_straight():
    assert load_config().track.layout == ()
    assert load_config("zhong2014_fine").track.layout == ()


def test_valid_layout_and_units():
    spec = load_config(overrides=[layout(LEAD, TRANS % 50, '{kind="curve", length="0.3 km", radius="7 km", '
                                  'direction="left", cant="175 mm", gauge_widening="5 mm"}', TRANS % 50, LEAD)])
    c = spec.track.layout[2]
    assert (c.length, c.radius, c.direction) == (300.0, 7000.0, "left")
    assert c.cant == pytest.approx(0.175, rel=1e-15) and c.gauge_widening == pytest.approx(0.005, rel=1e-15)


@pytest.mark.parametrize("radius", ["0", "-600"])
def test_radius_must_be_positive(radius):
    msg = err(LEAD, TRANS % 50, CURVE % radius, TRANS % 50, LEAD)
    assert "track.layout.2.curve.radius" in msg and f"= {float(radius):g}".replace(".0", "") in msg.replace(".0", "")
    assert "greater than 0" in msg


def test_cant_and_widening_bounds():
    assert "less than or equal to 0.2" in err(LEAD, TRANS % 50, '{kind="curve", length=200, radius=600, '
                                              'direction="right", cant=0.25}', TRANS % 50, LEAD)
    assert "greater than or equal to 0" in err(LEAD, TRANS % 50, '{kind="curve", length=200, radius=600, '
                                                'direction="right", gauge_widening=-0.001}', TRANS % 50, LEAD)


def test_unknown_key_on_a_straight():
    assert "radius" in err('{kind="straight", length=100, radius=600}')


def test_transition_must_be_between_two_segments():
    msg = err(TRANS % 50, CURVE % 600)
    assert "track.layout.0" in msg and "must lie between two segments" in msg
    assert "two transitions in a row" in err(LEAD, TRANS % 50, TRANS % 50, CURVE % 600)


def test_jump_without_transition_is_refused_even_without_cant():
    msg = err(LEAD, '{kind="curve", length=200, radius=3000, direction="right"}')
    assert "track.layout.0 (straight) is followed directly by track.layout.1" in msg
    assert "kind = \"transition\"" in msg
    # two curves of different radius also need a transition
    assert "followed directly" in err(LEAD, TRANS % 50, CURVE % 600, CURVE % 700)


def test_transition_shorter_than_vehicle():
    msg = err(LEAD, TRANS % 20, CURVE % 600, TRANS % 50, LEAD)
    # zhong2014: 2 (9 + 1.25) = 20.5 m
    assert "track.layout.1.length = 20 m" in msg and "20.5 m" in msg


def test_first_segment_must_be_a_straight_under_the_car():
    msg = err('{kind="straight", length=20}', TRANS % 50, CURVE % 600, TRANS % 50, LEAD)
    assert "track.layout.0" in msg and f"{20.5 + RUN_START_MARGIN:g} m" in msg


def test_layout_shorter_than_the_run_unless_last_is_straight():
    # default run: 12 s at 83.33 m/s from 25.5 m: the front wheelset reaches 1025.5 m
    msg = err(LEAD, TRANS % 50, CURVE % 600)
    assert "add up to 350 m" in msg and "1025.5 m" in msg
    spec = load_config(overrides=[layout(LEAD, TRANS % 50, CURVE % 600, TRANS % 50, LEAD)])  # last straight extends
    assert len(spec.track.layout) == 5
    long_curve = '{kind="curve", length=2000, radius=600, direction="right", cant=0.1}'
    assert len(load_config(overrides=[layout(LEAD, TRANS % 50, long_curve)]).track.layout) == 3


def test_start_margin_matches_the_solver():
    from flexrail.solver.build import START_MARGIN

    assert RUN_START_MARGIN == START_MARGIN


def test_run_with_a_layout_is_accepted_and_described():
    from flexrail.validate import validate

    spec = load_config(overrides=[layout(LEAD, TRANS % 50, CURVE % 600, TRANS % 50, LEAD)])
    report = validate(spec, stability=False)
    assert report.ok, [str(e) for e in report.errors]
    check = [c for c in report.checks if c.name == "track layout"][0]
    assert check.ok and "5 segments (2 straight, 2 transition, 1 curve)" in check.detail
    assert "curve 2: R = 600 m right" in check.detail


def test_straight_run_passes_the_layout_check():
    from flexrail.validate import validate

    report = validate(load_config(), stability=False)
    check = [c for c in report.checks if c.name == "track layout"][0]
    assert check.ok and "straight track" in check.detail


def test_the_check_warns_of_flange_contact_and_a_large_a_q(caplog):
    """A tight curve with the default step, and a curve far beyond its balancing speed, are named in warnings."""
    import logging

    from flexrail.validate import validate

    spec = load_config(overrides=[layout(LEAD, TRANS % 50, CURVE % 600, TRANS % 50, LEAD)])  # 300 km/h on R 600
    with caplog.at_level(logging.WARNING, logger="flexrail"):
        validate(spec, stability=False)
    text = caplog.text
    # 83.333^2 / 600 cos(phi) - 9.81 sin(phi), phi = asin(0.1 / 1.493): 11.549 x 0.99776 - 0.657 = 10.89 m/s^2
    assert "track.layout.2" in text and "a_q = +10.89" in text
    assert "solver.time_step <= 5e-5 s" in text
    caplog.clear()
    ok = load_config(overrides=[layout(LEAD, TRANS % 50, CURVE % 600, TRANS % 50, LEAD), "solver.speed=20",
                                "solver.time_step=5e-5", "track.cutoff_frequency_lateral=1000"])
    with caplog.at_level(logging.WARNING, logger="flexrail"):
        validate(ok, stability=False)
    assert "track.layout" not in caplog.text
