"""Frequency-domain and static solutions of the cyclic track by Bloch (Floquet) decomposition.

The ring is periodic with one sleeper bay as cell. Write every rail beam in complex exponentials
``phi_n(x) = g_n exp(i k_n x)``, n = -N..N (``g_n = W_|n| / sqrt 2``, ``g_0 = W_0``; unit modal mass)
and every foundation DOF as ``u_{c,i} = sum_r U_{c,r} exp(2 pi i r i / Ns)``. Because the sleepers
sit at ``x_i = i Ls`` and ``k_n Ls = 2 pi n / Ns``, a rail exponential n couples only with the
foundation harmonic ``r = n mod Ns`` and with the other exponentials of the same r. The linear
system thus splits exactly into Ns independent small systems ("groups"), one per r, with

    K_r = diag(omega_n^2, 0) + Ns T_r^H diag(k) T_r,   C_r = Ns T_r^H diag(c) T_r,
    M_r = diag(1, Ns m_c),

where ``T_r`` holds the element table with the rail seat quantity ``sum_n g_n c_n`` and the next
cell's DOFs multiplied by ``exp(2 pi i r / Ns)``. A point force ``F`` at ``x`` on a beam loads each
exponential with ``conj(phi_n(x)) F``; the response at ``x`` is ``sum_n phi_n(x) c_n``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from flexrail.track.model import TrackModel


class BlochSystem(NamedTuple):
    """Ns groups of size m (rail members first, padding, then the 5 cell DOFs)."""

    beam: np.ndarray       # (Ns, m) int: beam of each rail member, -1 for padding and cell DOFs
    n: np.ndarray          # (Ns, m) int: signed wave-number index of each rail member
    g: np.ndarray          # (Ns, m) float: g_n of each rail member, 0 elsewhere
    k: np.ndarray          # (Ns, m) float: k_n of each rail member [rad/m]
    stiffness: np.ndarray  # (Ns, m, m) complex
    damping: np.ndarray    # (Ns, m, m) complex
    mass: np.ndarray       # (Ns, m) float diagonal mass (0 for padding)
    real: np.ndarray       # (Ns, m) bool: True for rail members and cell DOFs


def bloch_system(model: TrackModel) -> BlochSystem:
    """Assemble the Ns group systems of ``model``."""
    ns = model.n_sleepers
    members: list[list[tuple[int, int]]] = [[] for _ in range(ns)]
    for b in range(6):
        for n in range(-int(model.beam_n[b]), int(model.beam_n[b]) + 1):
            members[n % ns].append((b, n))
    n_rail = max(len(mem) for mem in members)
    m = n_rail + 5
    beam = np.full((ns, m), -1)
    nn = np.zeros((ns, m), dtype=int)
    g = np.zeros((ns, m))
    mass = np.zeros((ns, m))
    real = np.zeros((ns, m), dtype=bool)
    stiff_diag = np.zeros((ns, m))
    for r, mem in enumerate(members):
        for col, (b, n) in enumerate(mem):
            beam[r, col], nn[r, col] = b, n
            g[r, col] = model.shape[b, abs(n)] / (np.sqrt(2.0) if n != 0 else 1.0)
            mass[r, col] = 1.0
            stiff_diag[r, col] = model.omega2[b, abs(n)]
            real[r, col] = True
        stiff_diag[r, len(mem): n_rail] = 1.0  # padding: decoupled unit springs
    mass[:, n_rail:] = ns * model.cell_mass
    real[:, n_rail:] = True
    t = np.zeros((ns, model.el_stiffness.size, m), dtype=complex)
    phase = np.exp(2j * np.pi * np.arange(ns) / ns)
    for r in range(ns):
        cols = beam[r, :n_rail] >= 0
        t[r, :, :n_rail][:, cols] = model.el_seat[:, beam[r, :n_rail][cols]] * g[r, :n_rail][cols]
        t[r, :, n_rail:] = model.el_cell + model.el_next * phase[r]
    th = np.conj(np.transpose(t, (0, 2, 1)))
    stiffness = ns * th @ (model.el_stiffness[None, :, None] * t)
    damping = ns * th @ (model.el_damping[None, :, None] * t)
    idx = np.arange(m)
    stiffness[:, idx, idx] += stiff_diag
    return BlochSystem(beam, nn, g, nn * model.wave_step, stiffness, damping, mass, real)


def _load_vector(sys: BlochSystem, loads) -> np.ndarray:
    """Right-hand sides (Ns, m, n_cases) for point loads.

    ``loads`` is a list of cases; each case is a list of ``(beam, x, force)``.
    """
    rhs = np.zeros(sys.g.shape + (len(loads),), dtype=complex)
    for case, items in enumerate(loads):
        for b, x, force in items:
            on = sys.beam == b
            rhs[..., case] += np.where(on, sys.g * np.exp(-1j * sys.k * x), 0.0) * force
    return rhs


def point_response(sys: BlochSystem, solution: np.ndarray, b: int, x: float) -> np.ndarray:
    """Deflection of beam ``b`` at ``x`` from group solutions (Ns, m, n_cases) -> (n_cases,)."""
    weights = np.where(sys.beam == b, sys.g * np.exp(1j * sys.k * x), 0.0)
    return np.einsum("rm,rmc->c", weights, solution)


def solve_harmonic(sys: BlochSystem, omega: float, loads) -> np.ndarray:
    """Group solutions (Ns, m, n_cases) of ``(K + i omega C - omega^2 M) X = F``."""
    dyn = sys.stiffness + 1j * omega * sys.damping
    idx = np.arange(sys.mass.shape[1])
    dyn[:, idx, idx] -= omega**2 * sys.mass
    return np.linalg.solve(dyn, _load_vector(sys, loads))


def to_state(model: TrackModel, sys: BlochSystem, solution: np.ndarray) -> np.ndarray:
    """Real state vector ``q`` (n_dof,) from group solutions (Ns, m) of one load case: a rail mode pair
    (a_n, b_n) is ((c_+n + c_-n)/sqrt 2, Re i (c_+n - c_-n)/sqrt 2), a foundation DOF row the inverse
    DFT of its cell column."""
    ns = model.n_sleepers
    q = np.zeros(model.n_dof)
    on = sys.beam >= 0
    beam, n, value = sys.beam[on], sys.n[on], solution[on]
    width = int(np.max(model.beam_n)) + 1
    plus = np.zeros((6, width), complex)  # c_+n of each beam (n = 0 in both)
    minus = np.zeros((6, width), complex)
    up, down = n >= 0, n <= 0
    plus[beam[up], n[up]] = value[up]
    minus[beam[down], -n[down]] = value[down]
    root2 = np.sqrt(2.0)
    for b in range(6):
        o = int(model.beam_offset[b])
        nb = int(model.beam_n[b])
        cp, cm = plus[b, 1: nb + 1], minus[b, 1: nb + 1]
        q[o] = plus[b, 0].real
        q[o + 1: o + nb + 1] = ((cp + cm) / root2).real
        q[o + nb + 1: o + 2 * nb + 1] = (1j * (cp - cm) / root2).real
    n_rail = sys.mass.shape[1] - 5
    for c in range(5):
        cells = ns * np.fft.ifft(solution[:, n_rail + c])
        q[model.fnd_offset + c * ns: model.fnd_offset + (c + 1) * ns] = cells.real
    return q


def from_generalised_forces(model: TrackModel, sys: BlochSystem, force: np.ndarray) -> np.ndarray:
    """Group right-hand sides (Ns, m) of a generalised force vector ``force`` (n_dof,) in the model's
    coordinates (the adjoint of :func:`to_state`: a rail mode pair (a_n, b_n) loads the exponentials
    +-n with ``(Q_a -+ i Q_b) / sqrt 2``, a foundation DOF row its DFT over the cells)."""
    ns = model.n_sleepers
    on = sys.beam >= 0
    b = np.where(on, sys.beam, 0)
    an = np.abs(sys.n)
    o = model.beam_offset[b]
    qa = force[o + an]  # every index lies in its beam's block (padding members read beam 0; masked below)
    qb = force[o + model.beam_n[b] + an]
    root2 = np.sqrt(2.0)
    rhs = np.where(sys.n > 0, (qa - 1j * qb) / root2, (qa + 1j * qb) / root2)
    rhs = np.where(on, np.where(an > 0, rhs, qa), 0.0)
    n_rail = sys.mass.shape[1] - 5
    for c in range(5):
        rhs[:, n_rail + c] = np.fft.fft(force[model.fnd_offset + c * ns: model.fnd_offset + (c + 1) * ns])
    return rhs


def solve_static_general(model: TrackModel, sys: BlochSystem, force: np.ndarray) -> np.ndarray:
    """State ``q`` (n_dof,) of ``K q = force`` for a generalised force vector (the model's linear
    track, without the left-out modes)."""
    sol = np.linalg.solve(sys.stiffness, from_generalised_forces(model, sys, force)[..., None])
    return to_state(model, sys, sol[..., 0])
