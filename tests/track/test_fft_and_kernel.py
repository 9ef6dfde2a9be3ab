"""The compiled kernel against plain-NumPy references: the FFT against numpy.fft, the accelerations
against the assembled element matrix T (direct cos/sin mode shapes at every rail seat) with the
left-out modes' pad compliance solved per residue with numpy.fft and dense 2x2 solves and the wheel
couplings summed explicitly (flexrail.track.reference), the rail kinematics against the mode shapes
plus the explicit sums, and the static state against the kernel's own equilibrium. Tolerances are
round-off level (1e-10 relative): these are the same equations computed two ways."""

import numpy as np

import pytest

from flexrail.track import new_track_work, build_track, rail_kinematics, static_state, track_accelerations
from flexrail.track.fft import fft_axes, fft_inplace
from flexrail.track.reference import accelerations_with_residual, rail_kinematics_with_residual


@pytest.mark.parametrize("n", [2, 8, 64, 128])
def test_fft_matches_numpy(n):
    rng = np.random.default_rng(n)
    a = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    fwd = a.copy()
    fft_inplace(fwd, fft_axes(), 1.0)
    np.testing.assert_allclose(fwd, np.fft.fft(a), rtol=0, atol=1e-12 * np.abs(a).sum())
    inv = a.copy()
    fft_inplace(inv, fft_axes(), -1.0)
    np.testing.assert_allclose(inv, n * np.fft.ifft(a), rtol=0, atol=1e-12 * np.abs(a).sum())


@pytest.fixture(scope="module")
def small(track_spec):
    spec = track_spec.model_copy(update={
        "window_length": 4.8, "cutoff_frequency": 3000.0,
        "ballast": track_spec.ballast.model_copy(update={"cross_shear_stiffness": 3e7, "cross_shear_damping": 2e4}),
    })
    return build_track(spec)


_RNG = np.random.default_rng(2)
_AT = {0: 0.3, 1: 1.1, 2: 2.77, 3: 4.8 + 3.05, 5: 1.7, 6: -0.7}
WHEEL_SETS = {
    # wheel positions beyond the ring and negative: the kernel wraps them
    "four wheels": (np.array([0.3, 2.77, 4.8 + 1.1, -0.45]), np.array([0, 1, 0, 1]), np.array([7e4, 6e4, 1e3, 5e4]),
                    np.array([1e3, -2e3, 5e2, 0.0]), np.array([10.0, 20.0, -5.0, 3.0])),
    # eight wheels at six positions (more than the work's four slots), the rails mixed: the loads on the modes go
    # four wheels of a rail per pass, and here a slot taken for a later wheel of a pass evicts an earlier one's
    # tables (found by simulating the slot ring), which the pass must not use
    "eight wheels, six positions": (np.array([_AT[i] for i in (1, 5, 1, 6, 3, 2, 0, 3)]), np.array([0, 0, 1, 0, 1, 1, 0, 1]),
                                    4e4 + 3e4 * _RNG.random(8), 2e3 * _RNG.standard_normal(8),
                                    20.0 * _RNG.standard_normal(8)),
}


@pytest.mark.parametrize("wheels", WHEEL_SETS)
def test_accelerations_match_assembled_reference(small, wheels):
    m = small
    rng = np.random.default_rng(1)
    wx, wr, fz, fy, mx = WHEEL_SETS[wheels]
    for _ in range(3):
        q = rng.standard_normal(m.n_dof) * 1e-4
        qd = rng.standard_normal(m.n_dof) * 1e-2
        acc = np.zeros(m.n_dof)
        tw = new_track_work(m)
        track_accelerations(m, tw, q, qd, wx, wr, fz, fy, mx, acc)
        ref, pad = accelerations_with_residual(m, q, qd, wx, wr, fz, fy, mx)
        assert np.max(np.abs(acc - ref)) <= 1e-10 * np.max(np.abs(ref))
        assert np.max(np.abs(tw.force - pad)) <= 1e-10 * np.max(np.abs(pad))


def test_kinematics_are_mode_shapes_plus_pad_residual_at_the_head(small):
    m = small
    rng = np.random.default_rng(2)
    q, qd = rng.standard_normal(m.n_dof) * 1e-4, rng.standard_normal(m.n_dof) * 1e-2
    wx = np.array([0.1, 1.9, 3.3])
    wr = np.array([1, 0, 1])
    tw = new_track_work(m)
    acc = np.zeros(m.n_dof)
    track_accelerations(m, tw, q, qd, wx, wr, np.full(3, 6e4), np.zeros(3), np.zeros(3), acc)
    out = np.zeros((3, 6))
    rail_kinematics(m, tw, q, qd, wx, wr, out)
    expect = rail_kinematics_with_residual(m, q, qd, wx, wr, tw.force.copy())
    np.testing.assert_allclose(out, expect, rtol=1e-10, atol=1e-10 * np.abs(expect).max())


def test_static_state_is_equilibrium_of_the_kernel(track_spec):
    m = build_track(track_spec)
    wx = np.array([10.3, 12.8, 28.3, 30.8, 10.3, 12.8, 28.3, 30.8]) + 70.0  # wraps
    wr = np.array([0, 0, 0, 0, 1, 1, 1, 1])
    fz = np.full(8, 7.0e4)
    fy = np.array([5e3, -5e3, 0, 0, 1e3, 0, 0, -2e3])
    q0 = static_state(m, wx, wr, fz, fy)
    acc = np.zeros(m.n_dof)
    tw = new_track_work(m)
    track_accelerations(m, tw, q0, np.zeros(m.n_dof), wx, wr, fz, fy, np.zeros(8), acc)
    # compare with the size of the elastic forces: omega_n^2 q of the rail modes
    scale = np.max(np.abs(m.omega2.max() * q0))
    assert np.max(np.abs(acc)) < 1e-11 * scale
    out = np.zeros((8, 6))
    rail_kinematics(m, tw, q0, np.zeros(m.n_dof), wx, wr, out)
    assert 0.9e-3 < out[:, 0].min() and out[:, 0].max() < 1.4e-3  # about 1.1 mm under 70 kN

