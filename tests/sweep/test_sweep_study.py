"""Study files: parsing, ranges, errors that name the field, case planning and stable case ids.

Reference: the case id is defined as the SHA-256 of the resolved configuration JSON, which the test
recomputes from ``flexrail.load_config`` independently of the planner.
"""

from __future__ import annotations

import hashlib

import pytest
from sweep_helpers import SHORT, tiny_study

import flexrail
from flexrail.errors import ConfigError
from flexrail.sweep import load_study, plan_study


def test_range_with_step_and_num_expand_inclusively(tmp_path):
    study = tiny_study(tmp_path, axes=[{"key": "solver.speed", "start": 200, "stop": 350, "step": 50, "unit": "km/h"},
                                       {"key": "vehicle.primary.cz", "start": 1e3, "stop": 2e3, "num": 3}])
    assert study.axes[0].raw_values() == [200.0, 250.0, 300.0, 350.0]
    assert study.axes[0].labels() == ["200.0 km/h", "250.0 km/h", "300.0 km/h", "350.0 km/h"]
    assert study.axes[1].raw_values() == [1000.0, 1500.0, 2000.0]


def test_grid_and_zip_plan_the_right_cases(tmp_path):
    axes = [{"key": "solver.speed", "values": ["200 km/h", "300 km/h"]}, {"key": "solver.time_step", "values": [1e-4, 5e-5]}]
    grid = plan_study(tiny_study(tmp_path, axes=axes, monte_carlo={"seeds": 3}))
    assert grid.dims == ["speed", "time_step"] and grid.shape == (2, 2) and grid.seeds == [1, 2, 3]
    assert len(grid.cases) == 12 and len(grid.runnable()) == 12
    assert grid.coords["speed"][1] == pytest.approx([200 / 3.6, 300 / 3.6])
    zipped = plan_study(tiny_study(tmp_path, axes=axes, combine="zip", monte_carlo={"seeds": [7, 9]}))
    assert zipped.dims == ["point"] and zipped.shape == (2,) and zipped.seeds == [7, 9]
    assert [c.describe() for c in zipped.cases[:2]] == [{"speed": "200 km/h", "time_step": "0.0001", "seed": 7},
                                                         {"speed": "200 km/h", "time_step": "0.0001", "seed": 9}]


def test_case_id_is_the_hash_of_the_resolved_config(tmp_path):
    study = tiny_study(tmp_path, axes=[{"key": "solver.speed", "values": ["250 km/h"]}], monte_carlo={"seeds": [4]})
    case = plan_study(study).cases[0]
    spec = flexrail.load_config(overrides=[SHORT, "solver.speed=250 km/h", "excitation.irregularity.seed=4"])
    assert case.case_id == hashlib.sha256(spec.model_dump_json().encode()).hexdigest()[:16]
    assert case.config_json == spec.model_dump_json()
    again = plan_study(tiny_study(tmp_path, axes=[{"key": "solver.speed", "values": ["250 km/h", "300 km/h"]}],
                                  monte_carlo={"seeds": [4]}))
    assert again.cases[0].case_id == case.case_id  # stable across studies
    assert again.cases[1].case_id != case.case_id


def test_points_with_the_same_resolved_config_share_one_run(tmp_path):
    same = 200 * (1 / 3.6)  # what '200 km/h' resolves to
    plan = plan_study(tiny_study(tmp_path, axes=[{"key": "solver.speed", "values": ["200 km/h", same]}]))
    assert len(plan.cases) == 2 and len(plan.runnable()) == 1


def test_an_invalid_value_is_planned_as_an_invalid_case(tmp_path):
    plan = plan_study(tiny_study(tmp_path, axes=[{"key": "solver.speed", "values": ["200 km/h", "-5 m/s"]}]))
    bad = plan.invalid()
    assert len(bad) == 1 and bad[0].case_id.startswith("invalid-")
    assert "solver.speed" in bad[0].error and "-5" in bad[0].error
    assert len(plan.runnable()) == 1


@pytest.mark.parametrize("table, expected", [
    ({"axes": [{"key": "solver.sped", "values": [1]}]}, "did you mean 'solver.speed'"),
    ({"axes": [{"key": "excitation.irregularity.seed", "values": [1, 2]}]}, "monte_carlo"),
    ({"axes": [{"key": "solver.speed", "values": [1], "start": 1}]}, "not both"),
    ({"axes": [{"key": "solver.speed", "start": 1, "stop": 2}]}, "exactly one of step or num"),
    ({"axes": [{"key": "solver.speed", "start": 3, "stop": 2, "step": 1}]}, "is empty"),
    ({"axes": [{"key": "solver", "values": [1]}]}, "is a table"),
    ({"combine": "zip", "axes": [{"key": "solver.speed", "values": [1, 2]}, {"key": "solver.time_step", "values": [1e-4]}]},
     "equal length"),
    ({"combine": "product"}, "combine"),
    ({"monte_carlo": {"seeds": [1, 1]}}, "distinct"),
    ({"metrics": [{"name": "m", "variable": "wheel_rail_vertical_force", "stat": "median"}]}, "allowed: max, min, mean, rms, std, abs_max"),
    ({"metrics": [{"name": "m"}]}, "exactly one of variable or index"),
    ({"metrics": [{"name": "bad name", "variable": "x"}]}, "identifier"),
    ({"metrics": [{"name": "seed", "variable": "x"}], "axes": []}, None),
])
def test_study_errors_name_the_field_and_what_is_allowed(tmp_path, table, expected):
    if expected is None:  # a metric may be called like a dimension only if no axis uses the name
        tiny_study(tmp_path, **table)
        return
    with pytest.raises(ConfigError, match="invalid study") as err:
        tiny_study(tmp_path, **table)
    assert expected in str(err.value)


def test_invalid_base_is_reported_before_planning(tmp_path):
    with pytest.raises(ConfigError, match="study base configuration is invalid.*solver.duration"):
        plan_study(tiny_study(tmp_path, base={"overrides": ["solver.duration=-1"]}))


def test_load_study_reads_toml_relative_to_its_folder(tmp_path):
    (tmp_path / "base.toml").write_text('preset = "zhong2014"\n[solver]\nduration = 0.05\n')
    (tmp_path / "s.toml").write_text(
        '[base]\nconfig = "base.toml"\n[[axes]]\nkey = "solver.speed"\nvalues = [60, 70]\n'
        '[[metrics]]\nname = "q"\nvariable = "wheel_rail_vertical_force"\n')
    study = load_study(tmp_path / "s.toml")
    assert study.name == "s" and study.default_output() == tmp_path / "s_results"
    plan = plan_study(study)
    assert [c.labels for c in plan.cases] == [(("speed", "60"),), (("speed", "70"),)]
    with pytest.raises(ConfigError, match="does not exist"):
        load_study(tmp_path / "missing.toml")


def test_a_bad_metric_is_reported_once_not_again_as_an_empty_list(tmp_path):
    # pydantic drops the failing item and then also fails the list's min_length rule; only the item's error is
    # the user's problem
    with pytest.raises(ConfigError) as err:
        tiny_study(tmp_path, metrics=[{"name": "m", "variable": "wheel_rail_vertical_force", "stat": "median"}])
    assert "stat 'median' is not known" in str(err.value)
    assert "at least 1 item" not in str(err.value)
    with pytest.raises(ConfigError, match="at least 1 item"):  # an empty list is still refused
        tiny_study(tmp_path, metrics=[])
