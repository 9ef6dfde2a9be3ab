"""Quasi-static residual of the rail modes that the basis leaves out, at every force point.

A truncated Fourier basis cannot represent the slope kink of a Timoshenko rail under a point force,
neither under a wheel nor over a pad. Above the cut-off the left-out modes (the bending branch above
``N_b`` and the shear branch of every wave number) respond quasi-statically, so they add a static
deflection field

    d(x) = sum_k R(x - x_k) F_k,   R(d) = sum_{n >= 1} c_n cos(k_n d),
    c_n = (2/L) (K_k^-1)_11 - [n <= N_b] W_n^2 / omega_n^2

to the modal deflection, where the sum over k runs over *all* point forces on the beam: the wheels
and the pads (``(K_k^-1)_11 = 1/(EI k^4) + 1/(kappa G A k^2)`` for bending, ``1/(GK k^2)`` for
torsion; flexrail.track.rail_modes). ``R(0)`` is the position-independent point residual
(``model.residual``); the kernel is long-ranged and oscillating (a sharp cut in wave number), so the
couplings between force points matter: at 300 km/h the wheel's receptance at the sleeper-passing
frequency differs by 12 % of its variation along the bay if only a static position-dependent table
under the wheel is used (docs/validation/track.md).

Pads sit at ``x_i = i Ls`` and ``k_n Ls = 2 pi n / Ns``, so the field at the pads of the pad forces
is a circulant convolution, diagonal in the pads' discrete Fourier transform (residue r = n mod Ns):
the pad element of residue r is in series with the compliance ``A_r = (Ns/2) (Q_r + Q_{Ns-r})``,
``Q_r = sum_{n = r mod Ns} c_n``. Between a wheel at ``x = p Ls + xi`` and the pads the coupling is
``u_r(x) = sum_{n = r mod Ns} c_n exp(i k_n x) = exp(2 pi i r p / Ns) H_r(xi)``, a table over one bay:

* pad forces -> wheel: ``d(x_w) = Re sum_r G_r u_r(x_w)`` with ``G_r`` the pad forces' DFT;
* wheel -> pads: ``d(x_i) = Re sum_r exp(2 pi i r i / Ns) conj(u_r(x_w)) P``.

Between two wheels on the same rail, ``R(x_w - x_w')`` is a constant of the vehicle (fixed
wheelbase). Everything here is built once from the track spec (:func:`residual_tables`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT

# contraction (FMA) and reciprocals only: no reassociation, so a result does not depend on how the
# arrays happen to be aligned (a resumed run is bit for bit the uninterrupted one), and NaN and inf keep
# their IEEE meaning (the run's checks rely on them)
FAST = {"contract", "arcp", "nsz"}
N_XI = 64             # table intervals per sleeper bay
TERMS_PER_RESIDUE = 1024  # wave numbers summed: n < Ns * TERMS_PER_RESIDUE (the rest: a delta at the point)


def residual_coefficients(track, ring_length: float, families) -> np.ndarray:
    """``c_n`` (3, Ns * TERMS_PER_RESIDUE) of the vertical, lateral and torsion families [m/N, m/N, rad/(N m)].

    ``families`` are the kept :class:`~flexrail.track.rail_modes.BeamFamily` (vertical, lateral, torsion).
    """
    r = track.rail
    ns = int(round(ring_length / track.sleeper.spacing))
    n = np.arange(ns * TERMS_PER_RESIDUE)
    k = n * (2.0 * math.pi / ring_length)
    timo = r.beam_model == "timoshenko"
    c = np.zeros((3, n.size))
    with np.errstate(divide="ignore"):
        for f, (ei, kga) in enumerate(((r.young_modulus * r.inertia_vertical, r.shear_coefficient * r.shear_modulus * r.area),
                                       (r.young_modulus * r.inertia_lateral,
                                        r.shear_coefficient_lateral * r.shear_modulus * r.area))):
            c[f] = 1.0 / (ei * k**4) + (1.0 / (kga * k**2) if timo else 0.0)
        c[2] = 1.0 / (r.torsion_stiffness * k**2)
    c *= 2.0 / ring_length
    c[:, 0] = 0.0
    for f, fam in enumerate(families):
        kept = fam.n_max
        c[f, 1: kept + 1] -= fam.shape[1: kept + 1] ** 2 / fam.omega[1: kept + 1] ** 2
    return np.maximum(c, 0.0)


def residual_tables(c: np.ndarray, residual_self: np.ndarray, n_sleepers: int) -> tuple[np.ndarray, np.ndarray]:
    """``H`` (3, N_XI + 1, Ns) complex and the pad compliances ``A`` (3, Ns).

    ``H[f, j, r] = sum_{n = r mod Ns} c_n exp(i k_n xi_j)``, ``xi_j = j Ls / N_XI``; the part of
    ``R(0) = residual_self[f]`` beyond the summed wave numbers is a delta at the point, spread evenly
    over the residues at ``xi = 0`` (and at the next pad, ``xi = Ls``).
    """
    ns = n_sleepers
    m = c.shape[1] // ns
    cm = c.reshape(3, m, ns)                                   # n = mu * Ns + r
    fold = cm.reshape(3, m // N_XI, N_XI, ns).sum(axis=1)      # sum over mu with the same mu mod N_XI
    j = np.arange(N_XI + 1)
    mu = np.arange(N_XI)
    inner = np.einsum("fmr,jm->fjr", fold, np.exp(2j * np.pi * np.outer(j, mu) / N_XI))
    r = np.arange(ns)
    h = inner * np.exp(2j * np.pi * np.outer(j, r) / (ns * N_XI))[None]
    tail = (residual_self - c.sum(axis=1)) / ns
    h[:, 0, :] += tail[:, None]
    h[:, N_XI, :] += tail[:, None] * np.exp(2j * np.pi * r / ns)[None]
    q = h[:, 0, :].real
    a = 0.5 * ns * (q + q[:, (-r) % ns])
    return h, a


def kernel_direct(c: np.ndarray, ring_length: float, d, residual_self=None) -> np.ndarray:
    """``R_f(d)`` (3, nd) by the direct sum over wave numbers (reference; the delta beyond the
    summed wave numbers is added at d = 0 when ``residual_self`` is given)."""
    d = np.atleast_1d(np.asarray(d, dtype=float))
    k = np.arange(c.shape[1]) * (2.0 * math.pi / ring_length)
    out = c @ np.cos(np.outer(k, d))
    if residual_self is not None:
        out[:, np.isclose(d % ring_length, 0.0) | np.isclose(d % ring_length, ring_length)] += \
            (residual_self - c.sum(axis=1))[:, None]
    return out


def kernel_from_tables(model, d) -> np.ndarray:
    """``R_f(d)`` (3, nd) from the model's tables (the kernel's own evaluation, in NumPy)."""
    d = np.atleast_1d(np.asarray(d, dtype=float)) % model.ring_length
    out = np.zeros((3, d.size))
    for i, x in enumerate(d):
        out[:, i] = couplings(model, x).sum(axis=1).real
    return out


@njit(**NO_NRT, cache=True, nogil=True, inline="always")
def _bay_point(spacing, ns, x):
    """(bay p, table interval j, fraction a) of a position x in [0, L), L = ns spacing."""
    p = int(x / spacing)
    if p >= ns:
        p = ns - 1
    t = (x - p * spacing) / spacing * N_XI
    j = int(t)
    if j >= N_XI:
        j = N_XI - 1
    return p, j, t - j


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def wheel_weights(m, x, u):
    """``u[f, 0, r] + 1j u[f, 1, r] = u_r(x)`` for f = vertical, lateral, torsion, at a position ``x`` in
    [0, L) of the model ``m`` (:func:`couplings` gives the complex values): the table ``m.res_bay``
    interpolated linearly in the bay p and rotated by ``exp(2 pi i r p / Ns)`` (``m.bay_roots[p]``). The real
    and imaginary parts are separate rows, and the rotations a row per bay (a table lookup, not a recurrence
    over r), so the loops over the residues vectorise."""
    ns = m.n_sleepers
    h = m.res_bay
    p, j, a = _bay_point(m.spacing, ns, x)
    er, ei = m.bay_roots[p, 0], m.bay_roots[p, 1]
    for f in range(3):
        h0r, h0i, h1r, h1i = h[f, j, 0], h[f, j, 1], h[f, j + 1, 0], h[f, j + 1, 1]
        ur, ui = u[f, 0], u[f, 1]
        for r in range(ns):
            hr = h0r[r] + a * (h1r[r] - h0r[r])
            hi = h0i[r] + a * (h1i[r] - h0i[r])
            c, s = er[r], ei[r]
            ur[r] = c * hr - s * hi
            ui[r] = c * hi + s * hr


def couplings(model, x: float) -> np.ndarray:
    """``u_r(x)`` (3, Ns) complex at ``x`` in [0, L) (NumPy, for references and tests: the kernels' rows of
    real and imaginary parts, :func:`wheel_weights`, combined)."""
    u = np.zeros((3, 2, model.n_sleepers))
    wheel_weights.py_func(model, x, u)
    return u[:, 0] + 1j * u[:, 1]


def bay_table(model) -> np.ndarray:
    """The coupling table ``H_r(xi)`` (3, N_XI + 1, Ns) complex, from the model's rows of real and imaginary
    parts (``model.res_bay``)."""
    return model.res_bay[:, :, 0] + 1j * model.res_bay[:, :, 1]


@njit(**NO_NRT, cache=True, nogil=True, fastmath=FAST)
def wheel_slope(m, x, half, du):
    """``du[f, 0, r] + 1j du[f, 1, r]``: the mean slope along x of ``u_r`` over ``[x - half, x + half]``
    [1/m] (the secant; the field's kink over a pad then enters a step in proportion to the part of the
    step after it); ``half`` = 0 (a wheel that does not move, or a static evaluation): zero, the rate it
    multiplies is zero."""
    ns = m.n_sleepers
    h, roots, spacing, ring = m.res_bay, m.bay_roots, m.spacing, m.ring_length
    if half <= 0.0:
        for f in range(3):
            for r in range(ns):
                du[f, 0, r] = 0.0
                du[f, 1, r] = 0.0
        return
    pa, ja, aa = _bay_point(spacing, ns, (x - half) % ring)
    pb, jb, ab = _bay_point(spacing, ns, (x + half) % ring)
    inv = 0.5 / half
    ear, eai, ebr, ebi = roots[pa, 0], roots[pa, 1], roots[pb, 0], roots[pb, 1]
    for f in range(3):
        a0r, a0i, a1r, a1i = h[f, ja, 0], h[f, ja, 1], h[f, ja + 1, 0], h[f, ja + 1, 1]
        b0r, b0i, b1r, b1i = h[f, jb, 0], h[f, jb, 1], h[f, jb + 1, 0], h[f, jb + 1, 1]
        dr, di = du[f, 0], du[f, 1]
        for r in range(ns):
            har = a0r[r] + aa * (a1r[r] - a0r[r])
            hai = a0i[r] + aa * (a1i[r] - a0i[r])
            hbr = b0r[r] + ab * (b1r[r] - b0r[r])
            hbi = b0i[r] + ab * (b1i[r] - b0i[r])
            ca, sa, cb, sb = ear[r], eai[r], ebr[r], ebi[r]
            dr[r] = ((cb * hbr - sb * hbi) - (ca * har - sa * hai)) * inv
            di[r] = ((cb * hbi + sb * hbr) - (ca * hai + sa * har)) * inv


@njit(**NO_NRT, cache=True, nogil=True)
def residual_flexibility(m, wheel_x, wheel_rail, out):
    """``out[w] = [r_vertical, r_lateral_head, r_torsion]``: the point residual of a wheel's own
    load (m/N, m/N, rad/(N m)), solved in series with the contact; it is the same at every position
    (the position dependence comes from the couplings with the pads, :func:`wheel_weights`)."""
    h = m.h_head
    for w in range(wheel_x.size):
        b = 3 * wheel_rail[w]
        out[w, 0] = m.residual[b]
        out[w, 1] = m.residual[b + 1] + h * h * m.residual[b + 2]
        out[w, 2] = m.residual[b + 2]
