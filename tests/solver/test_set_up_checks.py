"""Set-up checks: a ring too short for the car, a run that takes no step or records nothing."""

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


@pytest.mark.parametrize("overrides, message", [
    # 5e-5 s is half of the 1e-4 s step: round(0.5) = 0 steps (it crashed with a ZeroDivisionError)
    (["solver.duration=5e-5"], r"solver.duration = 5e-05 s is shorter than half a time step \(solver.time_step = "
                               r"0.0001 s\): the run would take no step"),
    # 500 steps, one row every 1000 (it wrote a result file without rows)
    (["solver.duration=0.05", "output.decimation=1000"], r"output.decimation = 1000 records every 1000-th step, "
                                                         r"and the run has 500 steps .* no row would be recorded"),
    # one row at t = 0.04 s, before the settling time 0.045 s: nothing kept
    (["solver.duration=0.05", "output.decimation=400", "solver.settling_time=0.045"], r"no row would be recorded"),
])
def test_a_run_without_steps_or_rows_is_refused(overrides, message):
    with pytest.raises(ConfigError, match=message):
        build_simulation(load_config(overrides=overrides))
