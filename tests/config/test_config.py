"""Configuration: the zhong2014 preset against the paper's Table A1, validation errors, overrides."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from flexrail import load_config
from flexrail.config import preset_sources, read_preset
from flexrail.config.introspect import leaf_values
from flexrail.errors import ConfigError

ROOT = Path(__file__).resolve().parents[2]

# Zhong et al. 2014, Table A1, as printed (SI)
TABLE_A1 = {
    "vehicle.carbody.mass": 3.38e4, "vehicle.bogie.mass": 2.4e3, "vehicle.wheelset.mass": 1.85e3,
    "vehicle.secondary.cy": 2.0e4, "vehicle.secondary.ky": 1.813e7, "vehicle.secondary.cz": 4.0e4,
    "vehicle.secondary.kz": 2.99e5, "vehicle.primary.cy": 0.0, "vehicle.primary.ky": 6.47e6,
    "vehicle.primary.cz": 1.5e4, "vehicle.primary.kz": 6.076e6, "track.rail.mass_per_length": 60.64,
    "track.sleeper.mass": 349.0, "track.ballast.mass": 466.0, "track.sleeper.spacing": 0.6,
    "track.rail.young_modulus": 2.06e11, "track.pad.kl": 2.0e7, "track.pad.cl": 5e4, "track.pad.kv": 4.0e7,
    "track.pad.cv": 5e4, "track.ballast.kv": 8.0e7, "track.ballast.cv": 1e5, "track.ballast.shear_stiffness": 7.8e7,
    "track.ballast.shear_damping": 8e4, "track.ballast.subgrade_stiffness": 6.5e7, "track.ballast.subgrade_damping": 3.1e4,
}


def test_preset_holds_table_a1_exactly():
    values = dict(leaf_values(load_config("zhong2014")))
    for key, printed in TABLE_A1.items():
        assert values[key] == printed, key


def test_every_preset_value_has_a_source():
    values = dict(leaf_values(load_config("zhong2014")))
    sources = preset_sources("zhong2014")
    raw = read_preset("zhong2014")
    given = [k for k in values if _in_table(raw, k)]
    missing = [k for k in given if k not in sources and k not in ("name", "description")]
    assert not missing, f"preset values without a [sources] entry: {missing}"
    stale = [k for k in sources if k not in values]
    assert not stale, f"[sources] entries that are not fields: {stale}"


def _in_table(table, dotted):
    node = table
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def test_quantity_strings_are_converted_to_si():
    spec = load_config(overrides=["solver.speed=300 km/h", "track.sleeper.spacing=600 mm", "axle.wheel_mass=0.4678 t"])
    assert spec.solver.speed == pytest.approx(300 / 3.6)
    assert spec.track.sleeper.spacing == pytest.approx(0.6)
    assert spec.axle.wheel_mass == pytest.approx(467.8)


@pytest.mark.parametrize(
    "override, expected",
    [
        ("vehicle.carbody.mass=-1", ["vehicle.carbody.mass", "-1", "greater than 0", "kg"]),
        ("axle.ratios=[0.6, 0.5, 0.2]", ["axle", "ratios must be positive and sum to 1"]),
        ("vehicle.carbody.mas=3e4", ["vehicle.carbody.mas", "unknown key", "did you mean 'mass'"]),
        ("solver.speed=300 kg", ["solver.speed", "'300 kg'", "not allowed", "km/h"]),
        ("contact.friction=2", ["contact.friction", "less than or equal to 1"]),
        # keys of list items and tagged unions (the known keys were listed empty before session 8)
        ('excitation.defects=[{kind="weld_dip",rail="left",position=50.0}]',
         ["excitation.defects.0.weld_dip.rail", "unknown key", "did you mean 'rails'"]),
        ('excitation.defects=[{kind="weld_dip",rails="left",position=50.0,strt=1}]',
         ["weld_dip.strt", "known keys here: kind, rails, position, shape, length, depth"]),
        ('track.layout=[{kind="straight",length=30.0,radiuz=3}]',
         ["track.layout.0.straight.radiuz", "known keys here: kind, length"]),
    ],
)
def test_bad_values_name_field_value_and_allowed(override, expected):
    with pytest.raises(ConfigError) as err:
        load_config(overrides=[override])
    for text in expected:
        assert text in str(err.value)


def test_wheel_seat_outside_axle_is_refused():
    with pytest.raises(ConfigError, match=r"wheel seats must satisfy 0 < left < right < length.*right=2.5"):
        load_config(overrides=["axle.wheel_seat_left=0.4", "axle.wheel_seat_right=2.5"])


def test_unknown_preset():
    with pytest.raises(ConfigError, match="unknown preset 'zhong2015'; available presets: .*zhong2014"):
        load_config("zhong2015")


def test_user_file_starting_from_a_preset(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text('preset = "zhong2014"\nname = "slow"\n[solver]\nspeed = "200 km/h"\n')
    spec = load_config(path=path, overrides=["axle.n_modes=0"])
    assert spec.name == "slow" and spec.solver.speed == pytest.approx(200 / 3.6) and spec.axle.n_modes == 0
    assert spec.vehicle.carbody.mass == 3.38e4  # the rest comes from the preset


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "flexrail.cli.main", *args], capture_output=True, text=True)


def test_cli_errors_have_no_traceback(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('preset = "zhong2014"\n[vehicle.bogie]\nmass = "2.4 m"\n')
    res = _cli("config", "check", str(bad))
    assert res.returncode == 2
    assert "vehicle.bogie.mass" in res.stderr and "Traceback" not in res.stderr


def test_cli_config_show_json_uses_override_paths():
    res = _cli("config", "show", "--json", "--set", "solver.speed=250 km/h")
    data = json.loads(res.stdout)
    assert data["solver"]["speed"] == pytest.approx(250 / 3.6)
    assert data["vehicle"]["primary"]["kz"] == 6.076e6
    # every dotted path of the JSON is a valid override key
    load_config(overrides=[f"vehicle.primary.kz={data['vehicle']['primary']['kz']}"])


def test_config_reference_is_generated_from_specs():
    from flexrail.config.reference import config_reference_markdown

    committed = (ROOT / "docs" / "config-reference.md").read_text()
    assert committed == config_reference_markdown(), "regenerate: flexrail config reference -o docs/config-reference.md"
