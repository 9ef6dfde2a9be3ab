"""Numerics of the coupled run: order of convergence, stability bound, divergence diagnosis."""

import numpy as np
import pytest

from coupled_runs import IDEAL, dip, run
from flexrail import load_config, simulate
from flexrail.errors import ConfigError, SimulationDiverged
from flexrail.solver.build import build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.solver.simulate import _run, data_of


def test_second_order_convergence_on_the_coupled_model():
    # Reference: the same run at dt = 6.25e-6 s. Errors of the front wheel's vertical force over
    # the weld-dip passage at dt = 1e-4, 5e-5, 2.5e-5 must fall at least at order 1.3 and be below
    # 1 % of the peak at dt = 1e-4 [measured: 708, 167, 33 N, order 2.2, 0.9 % of the peak].
    # Zhai's scheme is second order; the wheel loads' field at the pads is built at the wheels'
    # positions of the step (loads extrapolated, quadratic), the pads' series relaxation is backward
    # Euler (flexrail.track.residual), and the shear kink over each pad makes a sub-millisecond force
    # transient that the step samples with two or three points: the largest error is in that
    # transient. (With the field of the last step's positions and a backward-difference rate the
    # errors were 642, 177, 79 N, order 1.5.)
    base = (*IDEAL, dip(), "solver.duration=0.16")
    dts = [1e-4, 5e-5, 2.5e-5]
    ref = run(*base, "solver.time_step=6.25e-6", "output.decimation=16")
    q_ref = ref.wheel_rail_vertical_force.isel(wheelset=0, side=0).sel(time=slice(0.12, None))
    errors = []
    for dt in dts:
        ds = run(*base, f"solver.time_step={dt}", f"output.decimation={int(round(1e-4 / dt))}")
        q = ds.wheel_rail_vertical_force.isel(wheelset=0, side=0).sel(time=slice(0.12, None))
        errors.append(float(np.max(np.abs(q.values - q_ref.values))))
    order = np.polyfit(np.log(dts), np.log(errors), 1)[0]
    assert 1.3 < order < 2.7, (errors, order)
    assert errors[0] < 0.01 * float(q_ref.max())


def test_time_step_above_the_stability_bound_is_refused():
    spec = load_config(overrides=[*IDEAL, "solver.duration=0.01", "solver.time_step=2e-4"])
    with pytest.raises(ConfigError, match=r"solver.time_step = 0.0002 s is above the stability bound .* s"):
        simulate(spec)


def test_non_finite_state_is_diagnosed_with_dof_and_time():
    # Inject a NaN into one DOF: the run must stop at the first step and name that DOF.
    spec = load_config(overrides=[*IDEAL, "solver.duration=0.01"])
    sim = build_simulation(spec)
    st, ws, _ = initial_state(sim)
    st.xv[6] = np.nan  # bogie 1 vertical
    with pytest.raises(SimulationDiverged, match=r"non-finite acceleration of .* at t = 0.0001 s .*stability bound"):
        _run(sim, data_of(sim, st, ws), progress=False)


def test_wheel_lift_is_diagnosed():
    # A 50 mm deep, 4 m long dip passes in 48 ms at 300 km/h; the wheel cannot follow it and
    # stays off the rail longer than the allowed 20 ms: the run stops naming the wheel and place.
    deep = ('excitation.defects=[{kind = "weld_dip", rails = "left", position = 40.0, length = 4.0, '
            'depth = 0.05}]')
    spec = load_config(overrides=[*IDEAL, deep, "solver.duration=0.3"])
    with pytest.raises(SimulationDiverged, match=r"wheel (left|right) of wheelset \d lost contact .*\(distance \d+"):
        simulate(spec)


def test_defect_inside_the_start_zone_is_refused():
    spec = load_config(overrides=[*IDEAL, 'excitation.defects=[{kind = "weld_dip", position = 20.0}]',
                                  "solver.duration=0.01"])
    with pytest.raises(ConfigError, match=r"excitation.defects\[0\].position = 20.0 m .* x >= 35.50 m"):
        simulate(spec)


def test_output_channels_and_decimation():
    # output.channels keeps only the named variables; decimation records every n-th step
    ds = simulate(load_config(overrides=[*IDEAL, "solver.duration=0.02", "output.decimation=5",
                                         'output.channels=["wheel_rail_vertical_force", "dummy_pose"]']))
    assert set(ds.data_vars) == {"wheel_rail_vertical_force", "dummy_pose"}
    assert ds.sizes["time"] == 40 and np.allclose(np.diff(ds.time.values), 5e-4)
    with pytest.raises(ConfigError, match=r"output.channels: unknown channel\(s\) \['wheel_force'\]; allowed: "):
        simulate(load_config(overrides=[*IDEAL, "solver.duration=0.02", 'output.channels=["wheel_force"]']))


def test_settling_time_is_discarded():
    ds = simulate(load_config(overrides=[*IDEAL, "solver.duration=0.03", "solver.settling_time=0.01"]))
    assert float(ds.time[0]) >= 0.01 and float(ds.time[-1]) == pytest.approx(0.03)
    with pytest.raises(ConfigError, match=r"solver.settling_time = 0.05 s must be below solver.duration = 0.03 s"):
        simulate(load_config(overrides=[*IDEAL, "solver.duration=0.03", "solver.settling_time=0.05"]))
