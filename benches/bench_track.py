"""Track benchmarks and the convergence study (reported, never asserted).

    python benches/bench_track.py timing        # us per track step, 200 m vs 2 km cost per simulated second
    python benches/bench_track.py convergence   # wheel-rail force vs cut-off frequency, ring length
    python benches/bench_track.py steps         # sleeper-passing lines vs time step (default and 1 kHz bases)
    python benches/bench_track.py all

The loops here integrate the track with Zhai's scheme (psi = phi = 1/2) inside one Numba function,
with eight simple wheels (unsprung mass 925 kg, constant load 65 kN, Hertz spring with Zhai's worn
tread constant for R = 0.43 m, optional series residual flexibility of the rail) running at
300 km/h, optionally over a harmonic vertical irregularity eta(x) = a sin(2 pi x / lambda).
"""

from __future__ import annotations

import math
import sys
import time

import numpy as np

from numba import njit

from flexrail.config import load_config
from flexrail.solver.integrators import zhai_predict
from flexrail.track import (new_track_work, build_track, rail_kinematics, residual_flexibility, stable_time_step, static_state,
                            track_accelerations)
from flexrail.track.kernels import track_pads, track_rails
from flexrail.track.residual import kernel_from_tables

G_HERTZ = 3.86e-8 * 0.43**-0.115
SPEED = 300 / 3.6
LOAD = 6.5e4
WHEEL_MASS = 925.0


@njit(cache=True)
def _contact(delta, g, r):  # noqa: D401
    """Hertz force with a series compliance r: P = ((delta - r P) / g)^1.5 (Newton)."""
    if delta <= 0.0:
        return 0.0
    p = (delta / g) ** 1.5
    if r <= 0.0:
        return p
    for _ in range(30):
        d = delta - r * p
        if d <= 0.0:
            p *= 0.5
            continue
        f = (d / g) ** 1.5 - p
        df = -1.5 * r * d**0.5 / g**1.5 - 1.0
        step = f / df
        p -= step
        if abs(step) < 1e-9 * p:
            break
    return p


@njit(cache=True)
def simulate(model, tw, q, qd, wx0, wr, zw, zwd, dt, n_steps, wflex, fz_last, amp, wavelength, out_force):
    nw = wx0.size
    n = q.size
    acc = np.zeros(n)
    prev = np.zeros(n)
    aw = np.zeros(nw)
    awp = np.zeros(nw)
    kin = np.zeros((nw, 6))
    res = np.zeros((nw, 3))
    wx = wx0.copy()
    fz = np.zeros(nw)
    zero = np.zeros(nw)
    for step in range(n_steps + 1):
        t = step * dt
        if step > 0:
            psi = 0.0 if step == 1 else 0.5
            zhai_predict(q, qd, acc, prev, dt, psi, psi)
            zhai_predict(zw, zwd, aw, awp, dt, psi, psi)
            prev[:] = acc
            awp[:] = aw
        for w in range(nw):
            wx[w] = wx0[w] + SPEED * t
        track_pads(model, tw, q, qd, wx, wr, SPEED, dt if step > 0 else 0.0, acc)
        rail_kinematics(model, tw, q, qd, wx, wr, kin)
        residual_flexibility(model, wx, wr, res)
        for w in range(nw):
            eta = amp * math.sin(2.0 * math.pi * wx[w] / wavelength) if amp != 0.0 else 0.0
            # the other wheels' loads of the last step through the left-out modes (same rail)
            other = 0.0
            for v in range(nw):
                if v != w and wr[v] == wr[w]:
                    other += wflex[w, v] * fz_last[v]
            fz[w] = _contact(zw[w] - kin[w, 0] - other - eta, G_HERTZ, res[w, 0])
            aw[w] = (LOAD - fz[w]) / WHEEL_MASS
        track_rails(model, tw, q, wx, wr, fz, zero, zero, dt if step > 0 else 0.0, acc)
        for w in range(nw):
            fz_last[w] = fz[w]
        if step > 0:
            for w in range(nw):
                out_force[step - 1, w] = fz[w]


def car():
    axles = 5.0 + np.array([0.0, 2.5, 18.0, 20.5])
    return np.concatenate([axles, axles]), np.array([0] * 4 + [1] * 4, dtype=np.int64)


def wheel_flex(model, wx, wr):
    out = np.zeros((wx.size, wx.size))
    for w in range(wx.size):
        for v in range(wx.size):
            if v != w and wr[v] == wr[w]:
                out[w, v] = kernel_from_tables(model, wx[v] - wx[w])[0, 0]
    return out


def start(model, wx, wr):
    load = np.full(wx.size, LOAD)
    tw = new_track_work(model)
    q = static_state(model, wx, wr, load, work=tw)
    kin = np.zeros((wx.size, 6))
    rail_kinematics(model, tw, q, np.zeros(model.n_dof), wx, wr, kin)
    res = np.zeros((wx.size, 3))
    residual_flexibility(model, wx, wr, res)
    wf = wheel_flex(model, wx, wr)
    zw = kin[:, 0] + wf @ load + G_HERTZ * LOAD ** (2 / 3) + res[:, 0] * LOAD
    return q, np.zeros(model.n_dof), zw, np.zeros(wx.size), tw, wf


def run(model, dt, seconds, amp=0.0, wavelength=1.0):
    """8 wheels over the track, every left-out-mode coupling on (flexrail.track.residual)."""
    wx, wr = car()
    q, qd, zw, zwd, tw, wf = start(model, wx, wr)
    n = int(round(seconds / dt))
    out = np.zeros((n, wx.size))
    t0 = time.perf_counter()
    simulate(model, tw, q, qd, wx, wr, zw, zwd, dt, n, wf, np.full(wx.size, LOAD), amp, wavelength, out)
    return out, time.perf_counter() - t0


def bench_timing(spec):
    model = build_track(spec)
    run(model, 1e-4, 0.001)  # compile
    _, wall = run(model, 1e-4, 1.0)
    print(f"default model: n_dof {model.n_dof}, ring {model.ring_length:.1f} m, {model.n_sleepers} sleepers")
    print(f"  Zhai step, 8 wheels (kinematics + accelerations + update): {wall / 1e4 * 1e6:.1f} us/step")
    acc = np.zeros(model.n_dof)
    q = np.random.default_rng(0).standard_normal(model.n_dof) * 1e-7
    wx, wr = car()
    f = np.full(8, LOAD)
    z = np.zeros(8)
    kin = np.zeros((8, 6))
    tw0 = new_track_work(model)
    _loop_kernels(model, tw0, q, wx, wr, f, z, acc, kin, 10)
    t0 = time.perf_counter()
    _loop_kernels(model, tw0, q, wx, wr, f, z, acc, kin, 20000)
    print(f"  track_accelerations + rail_kinematics alone: {(time.perf_counter() - t0) / 2e4 * 1e6:.1f} us")
    # cost per simulated second: 200 m (2.4 s) and 2 km (24 s) of travel on the same ring
    per = {}
    for dist in (200.0, 2000.0):
        _, wall = run(model, 1e-4, dist / SPEED)
        per[dist] = wall / (dist / SPEED)
        print(f"  {dist:6.0f} m of travel: {per[dist]:.3f} s wall per simulated second")
    print(f"  ratio 2 km / 200 m: {per[2000.0] / per[200.0]:.3f}")
    for length in (150.0, 300.0):
        m2 = build_track(spec.model_copy(update={"window_length": length}))
        run(m2, 1e-4, 0.001)
        _, wall = run(m2, 1e-4, 0.5)
        print(f"  ring {m2.ring_length:.1f} m ({m2.n_dof} dof): {wall / 5e3 * 1e6:.1f} us/step")


@njit(cache=True)
def _loop_kernels(model, tw, q, wx, wr, f, z, acc, kin, n):
    for _ in range(n):
        rail_kinematics(model, tw, q, q, wx, wr, kin)
        track_accelerations(model, tw, q, q, wx, wr, f, z, z, acc)


def _amplitude(force, dt, freq):
    """Amplitude of the force component at ``freq``: the DFT at that frequency over the whole number of its
    periods that fits at the end of the record (to within one sample; a window of a whole number of steps
    per period, rounded, leaks the mean and the other lines into it when the period is not a whole number
    of steps)."""
    n = int(np.floor(force.shape[0] * freq * dt) / (freq * dt))
    t = np.arange(n) * dt
    x = force[-n:] - force[-n:].mean(axis=0)
    c = 2 / n * np.abs((x * np.exp(-2j * np.pi * freq * t)[:, None]).sum(axis=0))
    return c.mean()


def convergence(spec):
    fs = SPEED / spec.sleeper.spacing
    cases = [(1000.0, 1000.0), (1500.0, 1500.0), (2500.0, 1500.0), (4000.0, 3500.0), (6000.0, 5000.0)]
    freqs = [100.0, 250.0, 400.0, 500.0]
    print(f"convergence: 8 wheels at 300 km/h (fs = {fs:.1f} Hz); irregularity 0.02 mm at 100-500 Hz")
    print("cut-off vert/lat [Hz] | dt [s] | resid | amplitude at fs, 2fs [N] | at 100, 250, 400, 500 Hz [N] (irregularity)")
    rows = []
    for cut_v, cut_l in cases:
        model = build_track(spec.model_copy(update={"cutoff_frequency": cut_v, "cutoff_frequency_lateral": cut_l}))
        dt = min(1e-4, 0.9 * stable_time_step(model, rel_tol=2e-2))
        dt = 1.0 / math.ceil(1.0 / dt)
        for resid in (True,):
            f_ideal, _ = run(model, dt, 0.6)
            a_ideal = [_amplitude(f_ideal[int(0.2 / dt):], dt, k * fs) for k in (1, 2)]
            a_irr = []
            for fr in freqs:
                out, _ = run(model, dt, 0.4, amp=2e-5, wavelength=SPEED / fr)
                a_irr.append(_amplitude(out[int(0.15 / dt):], dt, fr))
            rows.append((cut_v, cut_l, dt, resid, a_ideal, a_irr))
            print(f"{cut_v:6.0f}/{cut_l:6.0f} | {dt:.2e} | {'yes' if resid else 'no ':5s} | "
                  + " ".join(f"{a:8.1f}" for a in a_ideal) + " | " + " ".join(f"{a:8.1f}" for a in a_irr))
    ref = rows[-1]
    print("relative to the finest case (6000/5000 Hz, with residual):")
    for cut_v, cut_l, dt, resid, a_ideal, a_irr in rows:
        rel = [a / r - 1 for a, r in zip(a_ideal + a_irr, ref[4] + ref[5])]
        print(f"{cut_v:6.0f}/{cut_l:6.0f} resid={'yes' if resid else 'no ':3s} " + " ".join(f"{100 * x:+6.2f}%" for x in rel))
    # ring length: default ring vs 4x longer, forces under the wheels over 2 s (two laps)
    base = build_track(spec)
    long_ = build_track(spec.model_copy(update={"window_length": 300.0}))
    f1, _ = run(base, 1e-4, 2.0)
    f2, _ = run(long_, 1e-4, 2.0)
    print(f"ring {base.ring_length:.1f} m vs {long_.ring_length:.1f} m over 2 s (167 m): max |dF| = "
          f"{np.abs(f1 - f2).max():.2f} N, force range {np.ptp(f2[5000:]):.1f} N")


def time_steps(spec):
    """fs and 2fs lines of the ideal track against the time step, for the default basis and a 1 kHz basis, each
    against its own dt -> 0 (the finest step's value; the differences fall at second order)."""
    fs = SPEED / spec.sleeper.spacing
    print("cut-off vert/lat [Hz] | dt [s] | fs [N] | 2fs [N] | fs vs finest | 2fs vs finest")
    for (cut_v, cut_l), dts in (((2500.0, 1500.0), (1e-4, 5e-5, 2.5e-5, 1.25e-5)),
                                ((1000.0, 1000.0), (1.6e-4, 1.25e-4, 1e-4, 5e-5, 2.5e-5, 1.25e-5))):
        model = build_track(spec.model_copy(update={"cutoff_frequency": cut_v, "cutoff_frequency_lateral": cut_l}))
        rows = []
        for dt in dts:
            f, _ = run(model, dt, 0.6)
            rows.append((dt, [_amplitude(f[int(0.2 / dt):], dt, k * fs) for k in (1, 2)]))
        ref = rows[-1][1]
        for dt, a in rows:
            print(f"{cut_v:6.0f}/{cut_l:6.0f} | {dt:.3g} | {a[0]:8.2f} | {a[1]:8.2f} | {100 * (a[0] / ref[0] - 1):+6.2f}% "
                  f"| {100 * (a[1] / ref[1] - 1):+6.2f}%", flush=True)


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "all"
    track_spec = load_config(preset="zhong2014").track
    if what in ("timing", "all"):
        bench_timing(track_spec)
    if what in ("convergence", "all"):
        convergence(track_spec)
    if what in ("steps", "all"):
        time_steps(track_spec)
