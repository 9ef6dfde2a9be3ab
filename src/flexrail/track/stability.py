"""Stability of Zhai's explicit scheme for the track: highest mode and the largest stable step.

Zhai's scheme with psi = phi = 1/2 applied to ``x'' + 2 zeta omega x' + omega^2 x = 0`` (acceleration
from the predicted state) has the amplification matrix below; its spectral radius stays <= 1 up to
``omega dt = Omega_c(zeta) = 2 (sqrt(1 + zeta^2) - zeta)`` (2.0 undamped, 1.81 at zeta = 0.05;
docs/references.md [FR-ZhaiStability]).

The track's damping is not proportional, and a bound from the modal damping ratios is not safe (a
6-sleeper test ring goes unstable 10 % below it). :func:`stable_time_step` therefore uses the exact
amplification matrix of the whole linear track, which splits into one small matrix per Bloch group
(the scheme is linear with the same scalar coefficients for every DOF, so it commutes with the
Bloch change of variables), and bisects on dt for spectral radius <= 1.
"""

from __future__ import annotations

import math

import numpy as np

import scipy.linalg
import scipy.sparse.linalg

from flexrail.track.model import TrackModel, new_track_work


def zhai_amplification(omega_dt: float, zeta: float, psi: float = 0.5, phi: float = 0.5) -> np.ndarray:
    """4x4 amplification matrix of state (x, v dt, a dt^2, a_prev dt^2) for the damped oscillator."""
    w, z = omega_dt, zeta
    x_row = np.array([1.0, 1.0, 0.5 + psi, -psi])
    v_row = np.array([0.0, 1.0, 1.0 + phi, -phi])
    a_row = -(w * w) * x_row - 2.0 * z * w * v_row
    return np.array([x_row, v_row, a_row, [0.0, 0.0, 1.0, 0.0]])


def critical_omega_dt(zeta: float) -> float:
    """Largest ``omega dt`` with spectral radius <= 1 (bisection; radius grows past the limit)."""
    def radius(w):
        return max(abs(np.linalg.eigvals(zhai_amplification(w, zeta))))
    lo, hi = 1e-3, 2.5
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if radius(mid) <= 1.0 + 1e-12:
            lo = mid
        else:
            hi = mid
    return lo


def highest_mode(model: TrackModel) -> tuple[float, float]:
    """``(omega_max, zeta)``: highest natural circular frequency of the undamped track and the
    damping ratio of that mode (Rayleigh quotient of its undamped mode shape)."""
    from flexrail.track.bloch import bloch_system

    sys = bloch_system(model)
    best = (-1.0, 0.0)
    for r in range(model.n_sleepers):
        keep = np.nonzero(sys.real[r])[0]
        k = sys.stiffness[r][np.ix_(keep, keep)]
        m = np.diag(sys.mass[r, keep])
        lam, vec = scipy.linalg.eigh(k, m, subset_by_index=[keep.size - 1, keep.size - 1])
        if lam[0] > best[0]:
            v = vec[:, 0]
            c = sys.damping[r][np.ix_(keep, keep)]
            omega = math.sqrt(lam[0])
            zeta = float((np.conj(v) @ c @ v).real / (2.0 * omega * (np.conj(v) @ m @ v).real))
            best = (lam[0], zeta)
    return math.sqrt(best[0]), best[1]


def _group_radius(sys, dt: float) -> float:
    """Largest spectral radius over the Bloch groups of Zhai's amplification matrix at step dt."""
    mass = np.where(sys.real, sys.mass, 1.0)  # padding members: unit mass on their unit spring
    a = -sys.stiffness / mass[:, :, None] * dt * dt
    b = -sys.damping / mass[:, :, None] * dt
    ng, m = mass.shape
    eye = np.broadcast_to(np.eye(m), (ng, m, m))
    zero = np.zeros((ng, m, m))
    # scaled state (x, v dt, a dt^2, a_prev dt^2), psi = phi = 1/2
    x_row = np.concatenate([eye, eye, eye, -0.5 * eye], axis=2)
    v_row = np.concatenate([zero, eye, 1.5 * eye, -0.5 * eye], axis=2)
    a_row = a @ x_row + b @ v_row
    p_row = np.concatenate([zero, zero, eye, zero], axis=2)
    t = np.concatenate([x_row, v_row, a_row, p_row], axis=1)
    return float(np.max(np.abs(np.linalg.eigvals(t))))


def amplification_radius(model: TrackModel, dt: float) -> float:
    """Spectral radius of Zhai's amplification matrix of the linear track at step ``dt``
    (<= 1 + 1e-9: stable). One evaluation, about 0.4 s for the default model."""
    from flexrail.track.bloch import bloch_system

    return _group_radius(bloch_system(model), dt)


def stable_time_step(model: TrackModel, contact_stiffness: float = 0.0, wheel_x=None, wheel_rail=None,
                     rel_tol: float = 5e-3) -> float:
    """Largest stable step [s] of Zhai's scheme (psi = phi = 1/2) for the linear track.

    Exact for the track alone (bisection on the spectral radius of the group amplification
    matrices, to ``rel_tol``; about 1 s for the default model). With ``contact_stiffness`` [N/m]
    (e.g. the linearised Hertz stiffness) at the points ``wheel_x`` on rails ``wheel_rail``, the
    result is scaled by ``omega_max / omega_contact``, the rise of the highest frequency caused by
    stiff springs from those points to a fixed wheel (Lanczos on the kernel; a heavy wheel barely
    moves at that frequency).
    """
    from flexrail.track.bloch import bloch_system

    sys = bloch_system(model)
    hi = 2.0 / model.omega_max
    lo = 0.5 * critical_omega_dt(model.zeta_top) / model.omega_max
    if _group_radius(sys, lo) > 1.0 + 1e-9:
        raise RuntimeError("track unstable even at half the modal estimate of the step; check the damping values")
    while hi - lo > rel_tol * lo:
        mid = 0.5 * (lo + hi)
        if _group_radius(sys, mid) <= 1.0 + 1e-9:
            lo = mid
        else:
            hi = mid
    if contact_stiffness <= 0.0 or wheel_x is None:
        return lo
    omega = highest_frequency_with_contact(model, contact_stiffness, wheel_x, wheel_rail)
    return lo * model.omega_max / max(omega, model.omega_max)


def highest_frequency_with_contact(model: TrackModel, contact_stiffness: float, wheel_x, wheel_rail,
                                   lateral_stiffness: float = 0.0) -> float:
    """Highest natural circular frequency of the track with springs from the contact points to fixed
    wheels: vertical ``contact_stiffness`` (Hertz) and lateral ``lateral_stiffness`` at the top of the
    head (the lateral creep force's series compliance, flexrail.solver.wheel_rail) [N/m]."""
    from flexrail.track.kernels import rail_kinematics, track_accelerations

    wx = np.ascontiguousarray(wheel_x, dtype=float)
    wr = np.ascontiguousarray(wheel_rail, dtype=np.int64)
    nw = wx.size
    zeros = np.zeros(model.n_dof)
    kin = np.zeros((nw, 6))
    acc = np.zeros(model.n_dof)
    sqrt_m = 1.0 / np.sqrt(model.inv_mass)
    mx = np.zeros(nw)
    work = new_track_work(model)

    def matvec(y):
        q = np.ascontiguousarray(y.ravel() / sqrt_m)
        rail_kinematics(model, work, q, zeros, wx, wr, kin)
        fz = -contact_stiffness * kin[:, 0]
        fy = -lateral_stiffness * kin[:, 2]
        track_accelerations(model, work, q, zeros, wx, wr, fz, fy, mx, acc)
        return -acc * sqrt_m

    op = scipy.sparse.linalg.LinearOperator((model.n_dof, model.n_dof), matvec=matvec, dtype=float)
    v0 = np.random.default_rng(0).standard_normal(model.n_dof)  # ARPACK's own start is random: the same answer each time
    lam = scipy.sparse.linalg.eigsh(op, k=1, which="LA", tol=1e-8, v0=v0, return_eigenvectors=False)
    return math.sqrt(float(lam[0]))
