"""The rail modes left out of the basis, coupled quasi-statically at every force point (wheels and
pads, flexrail.track.residual), against independent references:

* statics: the wheel's static flexibility along the bay is the same for every basis (the left-out
  modes complete it exactly) and the frequency-domain Bloch solution with a much finer basis
  converges to it;
* dynamics: the wheel's receptance at the sleeper-passing frequency and its harmonic, from a
  time-domain run of the kernels with a harmonic wheel load, against the frequency-domain Bloch
  solution of a 20 kHz basis whose modes above the kept cut-off are massless (quasi-static): the
  model the kernels integrate, solved another way;
* the tables: the coupling kernel R(d) from the bay tables against its direct sum over wave
  numbers.
"""

import numpy as np
import pytest
from numba import njit

from flexrail.track import build_track, new_track_work, rail_kinematics, static_state
from flexrail.track.bloch import bloch_system, point_response, solve_harmonic
from flexrail.track.kernels import set_wheel_loads, track_pads, track_rails
from flexrail.track.model import _assemble, beam_families
from flexrail.track.residual import kernel_direct, kernel_from_tables, residual_coefficients
from sim_helpers import zhai_step

XI = np.array([0.0, 0.075, 0.15, 0.3, 0.45, 0.525]) + 12 * 0.6  # positions in one bay [m]


def _static_flexibility(model, x, lateral=False):
    tw = new_track_work(model)
    load = 1e5
    q = static_state(model, [x], [0], [0.0 if lateral else load], [load if lateral else 0.0], work=tw)
    out = np.zeros((1, 6))
    rail_kinematics(model, tw, q, np.zeros(model.n_dof), np.array([x]), np.zeros(1, np.int64), out)
    if lateral:
        return out[0, 2] / load + model.residual[1] + model.h_head**2 * model.residual[2]
    return out[0, 0] / load + model.residual[0]


@pytest.fixture(scope="module")
def models(track_spec):
    return {fc: build_track(track_spec.model_copy(update={"cutoff_frequency": fc, "cutoff_frequency_lateral": fc}))
            for fc in (1000.0, 2500.0)}


def test_static_flexibility_does_not_depend_on_the_basis(models):
    """Two bases (1 and 2.5 kHz, 61/115 vertical modes) give the same static flexibility at every
    position in the bay, vertical and lateral: the left-out modes' static field is exact. Bound:
    1e-9 relative (the sums over 131 072 wave numbers and the iterative static solve, 1e-10)."""
    for lateral in (False, True):
        a = np.array([_static_flexibility(models[1000.0], x, lateral) for x in XI])
        b = np.array([_static_flexibility(models[2500.0], x, lateral) for x in XI])
        assert np.max(np.abs(a / b - 1)) < 1e-9
        assert np.ptp(b) > 0.01 * b.mean()  # the flexibility does vary along the bay


def test_static_flexibility_is_the_limit_of_finer_bases(track_spec, models):
    """The Bloch solution of the linear track with a fine basis (free-beam residual added at the
    load point only) approaches flexrail's value like 1/N: its error halves from 20 to 40 kHz. At
    40 kHz it is within 0.05 % of flexrail's, and flexrail's bay variation within 3 % of it."""
    mine = np.array([_static_flexibility(models[2500.0], x) for x in XI])
    err = {}
    for fh in (20000.0, 40000.0):
        hi = _assemble(track_spec.model_copy(update={"cutoff_frequency": fh, "cutoff_frequency_lateral": 5000.0}))
        s = bloch_system(hi)
        sol = solve_harmonic(s, 0.0, [[(0, x, 1.0)] for x in XI])
        ref = np.array([point_response(s, sol[..., [j]], 0, x)[0].real for j, x in enumerate(XI)]) + hi.residual[0]
        err[fh] = np.max(np.abs(mine - ref))
        last = ref
    assert err[40000.0] < 0.6 * err[20000.0]
    assert np.max(np.abs(mine / last - 1)) < 5e-4
    assert abs(np.ptp(mine) / np.ptp(last) - 1) < 0.03


@njit(cache=True)
def _harmonic_run(model, tw, q, qd, x, load, omega, dt, n, out):
    """Zhai's explicit scheme (psi = phi = 1/2) over the track under a harmonic vertical load at x."""
    acc = np.zeros(q.size)
    prev = np.zeros(q.size)
    wx = np.array([x])
    wr = np.zeros(1, dtype=np.int64)
    z = np.zeros(1)
    f = np.zeros(1)
    kin = np.zeros((1, 6))
    for step in range(n + 1):
        if step > 0:
            zhai_step(q, qd, acc, prev, dt, 0.0 if step == 1 else 0.5)
        f[0] = load * np.sin(omega * step * dt)
        track_pads(model, tw, q, qd, wx, wr, 0.0, dt if step > 0 else 0.0, acc)
        rail_kinematics(model, tw, q, qd, wx, wr, kin)
        out[step] = kin[0, 0] + model.residual[0] * f[0]
        track_rails(model, tw, q, wx, wr, f, z, z, dt, acc)


def _receptance_time_domain(model, x, freq, dt=2e-5, periods=40):
    n = int(round(periods / (freq * dt)))
    out = np.zeros(n + 1)
    tw = new_track_work(model)
    q, qd = np.zeros(model.n_dof), np.zeros(model.n_dof)
    set_wheel_loads(model, tw, np.zeros(1), np.zeros(1), np.zeros(1), 0.0)
    _harmonic_run(model, tw, q, qd, x, 1.0, 2 * np.pi * freq, dt, n, out)
    t = np.arange(n + 1) * dt
    keep = t > 0.5 * t[-1]  # after the start transient (track damping ratio > 0.1 at these frequencies)
    a = np.column_stack([np.sin(2 * np.pi * freq * t[keep]), np.cos(2 * np.pi * freq * t[keep])])
    c = np.linalg.lstsq(a, out[keep], rcond=None)[0]
    return c[0] + 1j * c[1]  # force sin(w t) = Re(-i e^{i w t}) gives Re(alpha) sin + Im(alpha) cos


@pytest.mark.parametrize("freq", [138.9, 277.8])
def test_receptance_along_the_bay_matches_quasi_static_left_out_modes(track_spec, models, freq):
    """Reference: Bloch with 20 and 40 kHz bases whose modes above the kept 2.5 kHz are massless
    (quasi-static): what the kernels integrate (kept modes dynamic, the rest quasi-static), solved
    in the frequency domain. Its own truncation error falls like 1/N (the shear branch's kink at the
    pads; the static test above), so the two are Richardson-extrapolated (2 R40 - R20). Bound: 2 %
    of the variation of the receptance along the bay, the quantity that drives the sleeper-passing
    force (a static position table under the wheel alone was off by 12 %); measured 0.3-0.7 %. The
    time step (2e-5 s) and the lag of the wheel loads' deflection at the pads (one step, extrapolated)
    contribute < 0.5 %."""
    model = models[2500.0]
    xs = XI[[0, 2, 4]]
    refs = []
    for fh in (20000.0, 40000.0):
        hi = _assemble(track_spec.model_copy(update={"cutoff_frequency": fh, "cutoff_frequency_lateral": 2500.0}))
        s = bloch_system(hi)
        s.mass[((s.beam == 0) | (s.beam == 3)) & (np.abs(s.n) > model.beam_n[0])] = 0.0
        sol = solve_harmonic(s, 2 * np.pi * freq, [[(0, x, 1.0)] for x in xs])
        refs.append(np.array([point_response(s, sol[..., [j]], 0, x)[0] for j, x in enumerate(xs)]) + hi.residual[0])
    ref = 2 * refs[1] - refs[0]
    mine = np.array([_receptance_time_domain(model, x, freq) for x in xs])
    assert np.max(np.abs(mine - ref)) < 0.02 * np.ptp(ref.real)


def test_coupling_tables_match_the_direct_sum(track_spec, models):
    """R(d) from the bay tables (linear interpolation over 64 intervals per bay) against the direct
    sum over 131 072 wave numbers: within 0.5 % of R(0) at distances up to 20 m (the interpolation of
    the cusp-free parts, O(h^2))."""
    model = models[2500.0]
    fams = beam_families(track_spec.model_copy(update={"cutoff_frequency": 2500.0, "cutoff_frequency_lateral": 2500.0}),
                         model.ring_length)
    c = residual_coefficients(track_spec, model.ring_length, fams)
    d = np.array([0.0, 0.013, 0.3, 0.61, 1.25, 2.5, 7.7, 18.0, 20.5])
    direct = kernel_direct(c, model.ring_length, d, residual_self=np.array([f.residual for f in fams]))
    table = kernel_from_tables(model, d)
    for f in range(3):
        assert np.max(np.abs(table[f] - direct[f])) < 5e-3 * direct[f, 0]


@njit(cache=True)
def _rolling_wheels(model, tw, q, qd, wx0, speed, load, mass, g_hertz, dt, n, out):
    """Wheels (unsprung ``mass``, constant downward ``load``, Hertz spring ``P = (dz / g)^1.5`` in series
    with the rail's point residual) rolling on rail 0 at ``speed``, the track stepped as in a run:
    ``track_pads`` with the step (the pads' series relaxation and the wheel loads' field at the pads
    extrapolated to this step), the contact, ``track_rails``; Zhai's scheme (psi = phi = 1/2)."""
    nw = wx0.size
    acc, prev = np.zeros(q.size), np.zeros(q.size)
    aw, awp = np.zeros(nw), np.zeros(nw)
    zw, zwd = np.zeros(nw), np.zeros(nw)
    wr = np.zeros(nw, dtype=np.int64)
    wx, fz, zero = wx0.copy(), np.full(nw, load), np.zeros(nw)
    kin = np.zeros((nw, 6))
    r0 = model.residual[0]
    for step in range(n + 1):
        if step > 0:
            psi = 0.0 if step == 1 else 0.5
            zhai_step(q, qd, acc, prev, dt, psi)
            zhai_step(zw, zwd, aw, awp, dt, psi)
        for w in range(nw):
            wx[w] = wx0[w] + speed * step * dt
        track_pads(model, tw, q, qd, wx, wr, speed, dt if step > 0 else 0.0, acc)
        rail_kinematics(model, tw, q, qd, wx, wr, kin)
        for w in range(nw):
            if step == 0:  # the wheel where the static contact force is the load
                zw[w] = kin[w, 0] + g_hertz * load ** (2.0 / 3.0) + r0 * load
            delta = zw[w] - kin[w, 0]
            p = fz[w]
            for _ in range(40):  # Newton on P = ((delta - r0 P) / g)^1.5
                d = delta - r0 * p
                if d <= 0.0:
                    p = 0.5 * p
                    continue
                f = (d / g_hertz) ** 1.5 - p
                step_p = f / (-1.5 * r0 * d ** 0.5 / g_hertz ** 1.5 - 1.0)
                p -= step_p
                if abs(step_p) < 1e-10 * load:
                    break
            fz[w] = p
            aw[w] = (load - p) / mass
        track_rails(model, tw, q, wx, wr, fz, zero, zero, dt if step > 0 else 0.0, acc)
        if step > 0:
            for w in range(nw):
                out[step - 1, w] = fz[w]


def _line(force, dt, freq):
    """Amplitude of the component at ``freq`` over a whole number of its periods at the end of the record."""
    per = 1.0 / (freq * dt)
    n = int(np.floor(force.size / per) * per)
    x = force[-n:] - force[-n:].mean()
    return 2.0 / n * abs(np.sum(x * np.exp(-2j * np.pi * freq * dt * np.arange(n))))


def test_sleeper_passing_lines_converge_in_the_time_step(models):
    """Two wheels of a bogie (2.5 m apart, 65 kN, 925 kg, Hertz) roll over the discretely supported
    track at 300 km/h, stepped as in a run. The fs and 2fs lines of the front wheel's force at
    dt = 1e-4 and 5e-5 s against dt = 2.5e-5 s (converged: the differences fall with dt). The wheel
    loads' field at the pads is built at the wheels' positions of the step with the mean slope over the
    step, so the kink of the field over each pad enters where it falls; before (the field of the last
    step's positions, extrapolated, with a backward-difference rate) the fs line was 1.7 % high at
    1e-4 s and converged at first order. Bounds: 0.5 % (fs) and 1 % (2fs) at 1e-4 s, and the error
    at 5e-5 s at most half of that at 1e-4 s (plus 0.02 % of round-off and record length) [measured: +0.009 % and
    +0.19 % at 1e-4 s, +0.003 % and +0.03 % at 5e-5 s]."""
    model = models[1000.0]
    speed, load, fs = 300.0 / 3.6, 6.5e4, 300.0 / 3.6 / 0.6
    wx0 = np.array([7.5, 5.0])
    lines = {}
    for dt in (1e-4, 5e-5, 2.5e-5):
        n = int(round(0.4 / dt))
        out = np.zeros((n, 2))
        tw = new_track_work(model)
        q = static_state(model, wx0, [0, 0], [load, load], work=tw)
        _rolling_wheels(model, tw, q, np.zeros(model.n_dof), wx0, speed, load, 925.0, 3.86e-8 * 0.43**-0.115, dt, n,
                        out)
        f = out[int(round(0.15 / dt)):, 0]
        lines[dt] = np.array([_line(f, dt, k * fs) for k in (1, 2)])
    ref = lines[2.5e-5]
    err1, err2 = np.abs(lines[1e-4] / ref - 1), np.abs(lines[5e-5] / ref - 1)
    assert ref[0] > 300.0  # the line is there: several hundred N at 65 kN
    assert err1[0] < 5e-3 and err1[1] < 1e-2, (lines, err1)
    assert np.all(err2 <= 0.5 * err1 + 2e-4), (lines, err1, err2)


def test_mean_slope_over_a_step_weighs_the_kink_over_a_pad_by_the_window(models):
    """The coupling's mean slope over a wheel's step (``wheel_slope``, the kinematic rate of the wheel loads'
    field at the pads) across the kink over a pad at x = p Ls: ((h + d) S+ + (h - d) S-) / (2 h) for a window
    [x - h, x + h] with x = p Ls + d, S- and S+ the slopes of the table intervals just before and after the pad,
    taken here from the table's nodes (H_r at the bay's end, rotated to the next bay, and at the next bay's first
    node). Exact for the piecewise-linear table, so 1e-9 of the slopes."""
    from flexrail.track.residual import N_XI, bay_table, wheel_slope

    model = models[2500.0]
    ns, ls = model.n_sleepers, model.spacing
    p = 7
    hx = ls / N_XI
    roots = np.exp(2j * np.pi * np.arange(ns) / ns)
    h = bay_table(model)
    # u_r(x) = exp(2 pi i r q / Ns) H_r(xi) in bay q: the node before the pad at x = p Ls is bay p - 1's
    # node N_XI - 1, the pad itself bay p's node 0, the node after it bay p's node 1
    before = roots ** (p - 1) * h[:, N_XI - 1]
    at_pad = roots ** p * h[:, 0]
    after = roots ** p * h[:, 1]
    s_minus, s_plus = (at_pad - before) / hx, (after - at_pad) / hx
    parts = np.zeros((3, 2, ns))

    def slope(x, half):
        wheel_slope(model, x, half, parts)
        return parts[:, 0] + 1j * parts[:, 1]

    half = 0.004  # a 1e-4 s step at 80 m/s, below one table interval (9.4 mm)
    for d in (-0.003, -0.001, 0.0, 0.0015, 0.0035):
        du = slope(p * ls + d, half)
        expect = ((half + d) * s_plus + (half - d) * s_minus) / (2 * half)
        assert np.max(np.abs(du - expect)) < 1e-9 * np.max(np.abs(s_plus)), d
    # away from any node the mean slope is the interval's slope, and zero without motion
    du = slope(p * ls + 4.5 * hx, 0.3 * hx)
    inside = roots ** p * (h[:, 5] - h[:, 4]) / hx
    assert np.max(np.abs(du - inside)) < 1e-9 * np.max(np.abs(inside))
    assert np.all(slope(p * ls + 4.5 * hx, 0.0) == 0.0)


def test_wheel_field_rate_does_not_depend_on_what_was_evaluated_before(models):
    """The couplings' mean slope is kept per wheelset position and window: a static evaluation at a
    position (no rate) followed by a step at the same position gives the same field and rate as the step
    alone (bit for bit), and the rate is there."""
    model = models[1000.0]
    wx, wr = np.array([12.3, 12.3]), np.array([0, 1], dtype=np.int64)
    q, qd, acc = np.zeros(model.n_dof), np.zeros(model.n_dof), np.zeros(model.n_dof)
    load = np.array([6.5e4, 6.4e4])
    out = []
    for static_first in (False, True):
        tw = new_track_work(model)
        set_wheel_loads(model, tw, load, np.zeros(2), np.zeros(2), 0.0)
        if static_first:
            track_pads(model, tw, q, qd, wx, wr, 0.0, 0.0, acc)
        track_pads(model, tw, q, qd, wx, wr, 83.3, 1e-4, acc)
        out.append((tw.wres.copy(), tw.wrate.copy()))
    assert np.max(np.abs(out[0][1])) > 0.0
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])
