"""The track CLI and the new TrackSpec fields (units, bounds, errors that name the field)."""

import json

import pytest

from flexrail.cli.main import main
from flexrail.config import load_config
from flexrail.errors import ConfigError

KEYS = ["frequency", "vertical_midspan", "vertical_sleeper", "lateral_midspan", "lateral_sleeper"]


def test_receptance_json_and_plot(capsys, tmp_path):
    plot = tmp_path / "rec.png"
    rc = main(["track", "receptance", "--preset", "zhong2014", "--json", "--fmax", "200", "--step", "50",
               "--plot", str(plot)])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    assert list(data) == KEYS
    assert data["frequency"] == [10.0, 60.0, 110.0, 160.0]
    for key in KEYS[1:]:
        assert len(data[key]) == 4 and all(1e-10 < v < 1e-6 for v in data[key])
    assert data["lateral_midspan"][0] > data["vertical_midspan"][0]  # laterally softer
    assert plot.stat().st_size > 1000


def test_bad_frequency_range_is_a_user_error(capsys):
    assert main(["track", "receptance", "--fmin", "100", "--fmax", "50"]) == 2
    assert "fmin" in capsys.readouterr().err


def test_info_json(capsys):
    assert main(["track", "info", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["n_sleepers"] == 100 and data["ring_length_m"] == pytest.approx(60.0)
    assert data["stable_time_step_s"] > 1e-4


@pytest.mark.parametrize("override, field", [
    ("track.rail.beam_model=rayleigh", "track.rail.beam_model"),
    ("track.rail.shear_centre_height=-0.01", "track.rail.shear_centre_height"),
    ("track.cutoff_frequency_lateral=50", "track.cutoff_frequency_lateral"),
])
def test_new_fields_are_validated(override, field):
    with pytest.raises(ConfigError, match=field.replace(".", r"\.")):
        load_config(preset="zhong2014", overrides=[override])


def test_quantity_strings_for_new_fields():
    spec = load_config(preset="zhong2014", overrides=["track.rail.height=176 mm", "track.cutoff_frequency=2.4 kHz"])
    assert spec.track.rail.height == pytest.approx(0.176)
    assert spec.track.cutoff_frequency == pytest.approx(2400.0)
