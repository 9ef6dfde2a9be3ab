"""The compiled time loop against the plain per-step NumPy implementation of the same equations.

This is a check of the implementation, not of the physics: the NumPy reference shares the vehicle
matrices, the per-point force law (wheel_rail_forces: contact table, Hertz, creep law and the
relaxation of the lateral creep force) and the residual flexibility with the kernel, so a mistake
in those is invisible here. The physics is checked against independent references elsewhere
(tests/verification, tests/wheelset, tests/contact, tests/track).

The NumPy version (flexrail.solver.reference) builds the vehicle's generalised-force maps and the
track's dense matrices independently of the kernel's loops (CSR products, the FFT pad forces, the
trigonometric chains); both must give the same trajectory to round-off (1e-7 relative after
300 steps: the FFT and direct sums differ in rounding, amplified by the contact's stiffness).
"""

import copy

import numpy as np

from coupled_runs import IDEAL
from flexrail import load_config
from flexrail.solver import kernel as K
from flexrail.solver.build import build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.solver.reference import run_numpy
from flexrail.solver.simulate import data_of


def test_kernel_matches_numpy_reference():
    # undeformed axles at the start (bending transient), a yawed bogie and sleeper passing excite
    # every DOF, the yaw dampers included
    spec = load_config(overrides=[*IDEAL, "solver.start=reference", "solver.duration=0.05",
                                  "track.window_length=21.6"])  # 36 sleepers: small, still longer than the car
    sim = build_simulation(spec)
    st, ws, _ = initial_state(sim)
    st.xv[8] = 2e-3  # bogie 1 yawed by 2 mrad: lateral and yaw motion, yaw dampers loaded
    st0 = copy.deepcopy(st)
    dampers0 = (ws.yd_e.copy(), ws.yd_f.copy())
    creep0 = ws.ty.copy()
    assert sim.yaw_dampers.on
    n = 300
    record = np.zeros((n, 8 * K.NREC_WHEEL + 2 * st.xv.size))
    data = data_of(sim, st, ws)
    track0 = (data.track.force.copy(), ws.wheel_x.copy(), ws.fz.copy(), ws.fy.copy(), ws.mx.copy())
    K.run_chunk(sim.model, data, n, 0, spec.solver.time_step, 0.5, 0.5, 10**6, record, 1, 0)
    q_numpy, (xv, vv, xt, vt) = run_numpy(sim, st0, n, dampers=dampers0, lateral_creep=creep0, track=track0)
    q_kernel = record[:, K.W_Q]
    assert np.abs(ws.yd_f).max() > 1e3  # the Maxwell yaw dampers are exercised
    assert np.ptp(q_kernel) > 5e3  # the start transient does excite the wheel
    assert np.abs(ws.ty).max() > 1e2  # the relaxed lateral creep forces are exercised
    np.testing.assert_allclose(q_kernel, q_numpy, rtol=1e-7)
    np.testing.assert_allclose(st.xv, xv, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(st.xt, xt, rtol=1e-6, atol=1e-12 * np.abs(xt).max())
