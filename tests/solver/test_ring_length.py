"""Checks of the set-up against the car: a ring too short for it."""

import pytest

from flexrail import load_config
from flexrail.errors import ConfigError
from flexrail.solver.build import build_simulation


def test_ring_shorter_than_the_car_is_refused_and_a_short_gap_warned(caplog):
    # The car's wheelsets span 20.5 m (bogie centres 18 m apart, wheelbase 2.5 m: the preset's geometry).
    with pytest.raises(ConfigError, match=r"track.window_length = 19.2 m: the ring \(32 sleepers, 19.2 m\) is not "
                                          r"longer than the car's wheelset span 20.5 m"):
        build_simulation(load_config(overrides=["track.window_length=19.2", "solver.duration=0.01"]))
    with caplog.at_level("WARNING", logger="flexrail"):
        build_simulation(load_config(overrides=["track.window_length=21.6", "solver.duration=0.01"]))
    assert "leaves 1.1 m of track between the car's last and first wheelsets" in caplog.text
