"""Plain-NumPy reference of the track equations: assembled matrices ``M, C, K`` in the model's
coordinates. Used by the tests to check the compiled kernel; too slow for time stepping.

The rail part of ``K`` is ``diag(omega_n^2)`` plus the pads' ``T^T k T``, with ``T`` built from the
mode shapes evaluated by direct cos/sin at every rail seat (no FFT), and the foundation part comes
from the element table of :mod:`flexrail.track.foundation`.
"""

from __future__ import annotations

import numpy as np

from flexrail.track.model import TrackModel


def beam_basis(model: TrackModel, b: int, x: np.ndarray) -> np.ndarray:
    """Values of the basis functions of beam ``b`` at points ``x``: shape (len(x), 2 N_b + 1),
    columns ``[W_0, W_n cos(k_n x) (n = 1..N), W_n sin(k_n x) (n = 1..N)]``."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    n_b = int(model.beam_n[b])
    s = model.shape[b]
    out = np.empty((x.size, 2 * n_b + 1))
    out[:, 0] = s[0]
    n = np.arange(1, n_b + 1)
    arg = np.outer(x, n * model.wave_step)
    out[:, 1: n_b + 1] = s[1: n_b + 1] * np.cos(arg)
    out[:, n_b + 1:] = s[1: n_b + 1] * np.sin(arg)
    return out


def beam_slice(model: TrackModel, b: int) -> slice:
    o = int(model.beam_offset[b])
    return slice(o, o + 2 * int(model.beam_n[b]) + 1)


def element_matrix(model: TrackModel) -> np.ndarray:
    """``T`` (n_el * Ns, n_dof): deformation of every element of every sleeper bay."""
    ns, n_el = model.n_sleepers, model.el_stiffness.size
    t = np.zeros((n_el * ns, model.n_dof))
    x_seat = np.arange(ns) * model.spacing
    basis = [beam_basis(model, b, x_seat) for b in range(6)]
    for i in range(ns):
        rows = slice(i * n_el, (i + 1) * n_el)
        for b in range(6):
            t[rows, beam_slice(model, b)] += np.outer(model.el_seat[:, b], basis[b][i])
        for c in range(5):
            t[rows, model.fnd_offset + c * ns + i] += model.el_cell[:, c]
            t[rows, model.fnd_offset + c * ns + (i + 1) % ns] += model.el_next[:, c]
    return t


def assemble(model: TrackModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(mass_diagonal, C, K)`` of the linear track, dense."""
    t = element_matrix(model)
    ns = model.n_sleepers
    k_el = np.tile(model.el_stiffness, ns)
    c_el = np.tile(model.el_damping, ns)
    stiff = t.T @ (k_el[:, None] * t)
    damp = t.T @ (c_el[:, None] * t)
    for b in range(6):
        sl = beam_slice(model, b)
        w2 = model.omega2[b, : int(model.beam_n[b]) + 1]
        diag = np.concatenate([w2, w2[1:]])
        stiff[sl, sl] += np.diag(diag)
    return 1.0 / model.inv_mass, damp, stiff


def wheel_load_vector(model, wheel_x, wheel_rail, fz, fy, mx) -> np.ndarray:
    """Generalised forces of the wheel loads (same conventions as the kernel)."""
    f = np.zeros(model.n_dof)
    for x, j, pz, py, m in zip(np.asarray(wheel_x) % model.ring_length, wheel_rail, fz, fy, mx):
        f[beam_slice(model, 3 * j)] += pz * beam_basis(model, 3 * j, x)[0]
        f[beam_slice(model, 3 * j + 1)] += py * beam_basis(model, 3 * j + 1, x)[0]
        f[beam_slice(model, 3 * j + 2)] += (m + model.h_head * py) * beam_basis(model, 3 * j + 2, x)[0]
    return f


def accelerations_reference(model, q, qd, wheel_x, wheel_rail, fz, fy, mx, matrices=None) -> np.ndarray:
    """``M^-1 (f - C qd - K q)``; pass ``matrices=assemble(model)`` to reuse them."""
    mass, damp, stiff = matrices if matrices is not None else assemble(model)
    f = wheel_load_vector(model, wheel_x, wheel_rail, fz, fy, mx)
    return (f - damp @ qd - stiff @ q) / mass


PAD_ROWS = {"pad_vertical": 0, "pad_lateral": 1, "pad_roll": 2}


def _pad_rows(model: TrackModel) -> list[tuple[int, int]]:
    """(element row in a bay, kernel index 3 j + kind) of the six pad elements: the rows that deform
    with the rail at the seat (``el_seat``), kind 0 vertical (the vertical beam only), 1 lateral
    (the lateral beam, with the torsion beam's lever at the foot), 2 roll (the torsion beam only)."""
    rows = []
    for row in np.nonzero(np.any(model.el_seat != 0.0, axis=1))[0]:
        cols = np.nonzero(model.el_seat[row])[0]
        j = int(cols[0]) // 3
        kind = 1 if model.el_seat[row, 3 * j + 1] != 0.0 else (0 if model.el_seat[row, 3 * j] != 0.0 else 2)
        rows.append((int(row), 3 * j + kind))
    return rows


def seat_deflection(model: TrackModel, wheel_x, wheel_rail, fz, fy, mx) -> np.ndarray:
    """(6, Ns): the left-out modes' deflection at the rail seats under wheel loads (explicit sums
    over the residues, no FFT)."""
    from flexrail.track.residual import couplings

    ns = model.n_sleepers
    e = np.exp(2j * np.pi * np.outer(np.arange(ns), np.arange(ns)) / ns)  # e[i, r]
    d = np.zeros((6, ns))
    for x, j, pz, py, m in zip(np.asarray(wheel_x) % model.ring_length, wheel_rail, fz, fy, mx):
        u = couplings(model, x)
        for f, load in enumerate((pz, py, m + model.h_head * py)):
            d[3 * j + f] += (e @ np.conj(u[f])).real * load
    return d


def seat_residual(model: TrackModel, wheel_x, wheel_rail, loads, loads_prev, loads_prev2, speed: float,
                  dt: float) -> tuple:
    """(d, d_dot) (6, Ns) at the seats for this step, the wheels at ``wheel_x`` moving at ``speed``,
    from the wheel loads of the last three steps (each (fz, fy, mx), newest first): the quadratic
    through them extrapolated to this step, its value and slope; the position rate is the secant of
    the field over ``wheel_x -+ speed dt / 2`` (dt = 0: the last loads, without rate)."""
    if dt <= 0:
        return seat_deflection(model, wheel_x, wheel_rail, *loads), np.zeros((6, model.n_sleepers))
    p0, p1, p2 = (np.array(v, dtype=float) for v in (loads, loads_prev, loads_prev2))  # (3, nw) each
    load = 3.0 * p0 - 3.0 * p1 + p2
    rate = (2.5 * p0 - 4.0 * p1 + 1.5 * p2) / dt
    d = seat_deflection(model, wheel_x, wheel_rail, *load)
    dd = seat_deflection(model, wheel_x, wheel_rail, *rate)
    half = 0.5 * speed * dt
    if half > 0:
        x = np.asarray(wheel_x, dtype=float)
        ahead = seat_deflection(model, x + half, wheel_rail, *load)
        behind = seat_deflection(model, x - half, wheel_rail, *load)
        dd = dd + speed * (ahead - behind) / (2 * half)
    return d, dd


def pads_in_series(model: TrackModel, f0: np.ndarray, pad_prev: np.ndarray, dt: float) -> np.ndarray:
    """Pad element forces (6, Ns) from the forces without the series compliance ``f0`` and the
    last step's forces ``pad_prev`` (backward Euler per residue, dense 2x2 solves)."""
    ns = model.n_sleepers
    f0h, ph = np.fft.fft(f0, axis=1), np.fft.fft(pad_prev, axis=1)
    out = np.zeros((6, ns), dtype=complex)
    hf = model.h_foot
    inv_h = 1.0 / dt if dt > 0 else 0.0
    k, c = np.diag([model.kpl, model.kpt]), np.diag([model.cpl, model.cpt]) * inv_h
    for r in range(ns):
        av, al, at = model.res_pad[:, r]
        a_lr = np.array([[al + hf**2 * at, -hf * at], [-hf * at, at]])
        lhs = np.eye(2) + (k + c) @ a_lr
        for j in range(2):
            b = 3 * j
            out[b, r] = (f0h[b, r] + model.cpv * av * inv_h * ph[b, r]) / (1 + model.kpv * av + model.cpv * av * inv_h)
            out[b + 1: b + 3, r] = np.linalg.solve(lhs, f0h[b + 1: b + 3, r] + c @ a_lr @ ph[b + 1: b + 3, r])
    return np.fft.ifft(out, axis=1).real


def pad_forces_reference(model, q, qd, wheel_x, wheel_rail, last_loads, loads_before=None, loads_before2=None,
                         pad_prev=None, speed=0.0, dt=0.0, t=None):
    """Pad element forces (6, Ns) with the left-out modes in series (dense): the deflection at the
    seats of the wheels at ``wheel_x`` from the wheel loads of the last three steps ``last_loads``,
    ``loads_before``, ``loads_before2`` = (fz, fy, mx) (:func:`seat_residual`), the pads'
    backward-Euler relaxation from ``pad_prev`` (dt = 0: static)."""
    ns, n_el = model.n_sleepers, model.el_stiffness.size
    t = element_matrix(model) if t is None else t
    d, dd = seat_residual(model, wheel_x, wheel_rail, last_loads, loads_before, loads_before2, speed, dt)
    f0 = np.zeros((6, ns))
    for row, kb in _pad_rows(model):
        sel = np.arange(ns) * n_el + row
        defo = t[sel] @ q + sum(model.el_seat[row, b] * d[b] for b in range(6))
        rate = t[sel] @ qd + sum(model.el_seat[row, b] * dd[b] for b in range(6))
        f0[kb] = model.el_stiffness[row] * defo + model.el_damping[row] * rate
    return pads_in_series(model, f0, np.zeros((6, ns)) if pad_prev is None else pad_prev, dt)


def accelerations_from_pads(model, q, qd, pad, wheel_x, wheel_rail, fz, fy, mx, t=None) -> np.ndarray:
    """Track accelerations (dense) with the pad element forces ``pad`` (6, Ns) and the wheel loads."""
    ns, n_el = model.n_sleepers, model.el_stiffness.size
    t = element_matrix(model) if t is None else t
    f_el = np.tile(model.el_stiffness, ns) * (t @ q) + np.tile(model.el_damping, ns) * (t @ qd)
    for row, kb in _pad_rows(model):
        f_el[np.arange(ns) * n_el + row] = pad[kb]
    rail_diag = np.zeros(model.n_dof)
    for b in range(6):
        sl = beam_slice(model, b)
        w2 = model.omega2[b, : int(model.beam_n[b]) + 1]
        rail_diag[sl] = np.concatenate([w2, w2[1:]])
    f = wheel_load_vector(model, wheel_x, wheel_rail, fz, fy, mx)
    return (f - t.T @ f_el - rail_diag * q) * model.inv_mass


def accelerations_with_residual(model, q, qd, wheel_x, wheel_rail, fz, fy, mx):
    """Static-evaluation accelerations (dense; the kernel's ``track_accelerations``) and the pad forces."""
    t = element_matrix(model)
    pad = pad_forces_reference(model, q, qd, wheel_x, wheel_rail, (fz, fy, mx), t=t)
    return accelerations_from_pads(model, q, qd, pad, wheel_x, wheel_rail, fz, fy, mx, t=t), pad


def rail_kinematics_with_residual(model, q, qd, wheel_x, wheel_rail, pad) -> np.ndarray:
    """(nw, 6) rail kinematics at the wheels: the modes plus the left-out modes' deflection under
    the pad forces ``pad`` (6, Ns) (dense sums over the pads)."""
    from flexrail.track.residual import couplings

    ns = model.n_sleepers
    on_rail = np.zeros((6, ns))
    for j in range(2):
        on_rail[3 * j] = -pad[3 * j]
        on_rail[3 * j + 1] = -pad[3 * j + 1]
        on_rail[3 * j + 2] = -pad[3 * j + 2] + model.h_foot * pad[3 * j + 1]
    e = np.exp(-2j * np.pi * np.outer(np.arange(ns), np.arange(ns)) / ns)  # DFT matrix e[r, i]
    spec = on_rail @ e.T
    out = np.zeros((np.size(wheel_x), 6))
    for w, (x, j) in enumerate(zip(np.asarray(wheel_x) % model.ring_length, wheel_rail)):
        u = couplings(model, x)
        res = [(spec[3 * j + f] * u[f]).sum().real for f in range(3)]
        val = [beam_basis(model, 3 * j + f, x)[0] @ v[beam_slice(model, 3 * j + f)] for v in (q, qd) for f in range(3)]
        z, y, th, zd, yd, thd = val
        th_all = th + res[2]
        out[w] = [z + res[0], zd, y + res[1] + model.h_head * th_all, yd + model.h_head * thd, th_all, thd]
    return out
