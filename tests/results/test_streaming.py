"""Streamed recording (memory flat in duration) gives exactly the result of the whole-record path.

A check of the implementation, not of the physics: both paths run the same kernel and dataset builder;
the test shows that streaming, the channel selection and the settling filter lose or alter nothing.
"""

import numpy as np
import pytest
import xarray as xr

import flexrail
from flexrail import load_config
from flexrail.errors import SimulationDiverged
from flexrail.results.dataset import build_dataset
from flexrail.results.io import open_results, write_results
from flexrail.solver import simulate as S
from flexrail.solver.build import build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.solver.stability import check_time_step

# random irregularity, three chunks of 2000 steps (the last one partial), decimation not dividing the chunk
BASE = ["solver.duration=0.55", "output.decimation=3", "solver.settling_time=0.2013"]


def _whole_record(spec) -> xr.Dataset:
    """The pre-streaming path: one record buffer for the whole run, filtered and built afterwards."""
    sim = build_simulation(spec)
    stability = check_time_step(sim)
    st, ws, static = initial_state(sim)
    every = spec.output.decimation
    sink = S.MemorySink(sim.n_steps // every, S._n_fields(st))
    row = S._run(sim, S.data_of(sim, st, ws), False, sink)
    record = sink.record[:row]
    t_rec = (np.arange(row) + 1) * every * spec.solver.time_step
    keep = t_rec >= spec.solver.settling_time
    extra = {"stable_time_step": stability.dt_max, "omega_max": stability.omega_max,
             "static_wheel_load": sim.vehicle.static_wheel_load, "static_iterations": static.iterations,
             "start": spec.solver.start, "x_start": sim.x_start}
    ds = build_dataset(record[keep], t_rec[keep], sim.vehicle.n_modes, spec, extra)
    distance = sim.x_start + spec.solver.speed * ds.time.values
    return ds.assign_coords(distance=("time", distance, {"units": "m", "long_name": "track position of the front wheelset"}))


def _assert_bit_identical(a: xr.Dataset, b: xr.Dataset) -> None:
    xr.testing.assert_identical(a, b)
    assert list(a.data_vars) == list(b.data_vars)
    for name in list(a.variables):
        va, vb = a[name].values, b[name].values
        assert va.dtype == vb.dtype and va.shape == vb.shape, name
        if va.dtype.kind == "f":
            assert np.array_equal(va.view(np.uint64), vb.view(np.uint64)), name  # every bit, NaN included


@pytest.mark.parametrize("write_bytes", [None, 1, 600_000])  # rows gathered: all, one chunk per write, some chunks
@pytest.mark.parametrize("channels", [None, '["wheel_rail_vertical_force", "creep_force", "bending_coordinate"]'])
def test_streamed_results_equal_the_whole_record(tmp_path, channels, write_bytes, monkeypatch):
    if write_bytes is not None:
        from flexrail.results import store

        monkeypatch.setattr(store, "WRITE_BYTES", write_bytes)
    overrides = BASE + ([f"output.channels={channels}"] if channels else [])
    spec = load_config(overrides=overrides)
    ref = _whole_record(spec)
    assert ref.sizes["time"] == 1163  # rows 670 ... 1832 of 1833 (t = (i + 1) 3e-4 s >= 0.2013 s)

    ds = flexrail.simulate(spec)
    _assert_bit_identical(ref, ds)

    result = flexrail.simulate_to_file(spec, tmp_path / "streamed.nc")
    assert result.path == tmp_path / "streamed.nc"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["streamed.nc"]  # no temporary file left
    write_results(ref, tmp_path / "whole.nc")
    _assert_bit_identical(open_results(tmp_path / "whole.nc"), open_results(result.path))
    if channels is None:
        q = ref.wheel_rail_vertical_force.values
        assert result.stats["q_max"] == q.max() and result.stats["y_absmax"] == np.abs(ref.wheel_rail_lateral_force.values).max()
        assert result.stats["q_mean"] == pytest.approx(q.mean(), rel=1e-12)
    else:
        assert set(ds.data_vars) == {"wheel_rail_vertical_force", "creep_force", "bending_coordinate"}
        assert result.stats["y_absmax"] is None


def test_failed_streamed_run_leaves_the_old_file(tmp_path):
    deep = ('excitation.defects=[{kind = "weld_dip", rails = "left", position = 40.0, length = 4.0, '
            'depth = 0.05}]')
    spec = load_config(overrides=["excitation.irregularity.kind=none", deep, "solver.duration=0.3"])
    target = tmp_path / "r.nc"
    target.write_text("old")
    with pytest.raises(SimulationDiverged):
        flexrail.simulate_to_file(spec, target)
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["r.nc"]
