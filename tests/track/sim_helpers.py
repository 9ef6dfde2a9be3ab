"""Test-only time integration: Zhai's explicit two-step scheme (docs/references.md [Zhai1996], psi = phi = 1/2,
first step psi = phi = 0) over the track kernel, with either constant moving loads or simple
wheels (unsprung mass, constant downward load, Hertz spring P = (dz/G)^1.5). Written here, not taken
from flexrail's solver, so the track tests stand alone."""

from __future__ import annotations

import numpy as np
from numba import njit

from flexrail.track import rail_kinematics, track_accelerations


@njit(cache=True)
def zhai_step(x, v, a, a_prev, dt, psi):
    """One step of Zhai's scheme (psi = phi) in place: x and v from the accelerations a (now) and
    a_prev (the step before), then a_prev = a."""
    for i in range(x.size):
        x[i] += v[i] * dt + (0.5 + psi) * a[i] * dt * dt - psi * a_prev[i] * dt * dt
        v[i] += (1.0 + psi) * a[i] * dt - psi * a_prev[i] * dt
        a_prev[i] = a[i]


@njit(cache=True)
def run_zhai(model, tw, q, qd, wheel_x0, wheel_rail, speed, dt, n_steps, load, wheel_mass, hertz_g,
             zw, zwd, probe_x, out_force, out_probe):
    """Advance ``n_steps`` (tw: the track kernels' scratch); ``wheel_mass <= 0``: constant loads ``load`` on the rail; else wheels.

    Records per step the contact forces (nw) and the rail deflection at ``probe_x`` (np) [m].
    """
    nw = wheel_x0.size
    n = q.size
    acc = np.zeros(n)
    acc_prev = np.zeros(n)
    aw = np.zeros(nw)
    aw_prev = np.zeros(nw)
    kin = np.zeros((nw, 6))
    pk = np.zeros((probe_x.size, 6))
    prail = np.zeros(probe_x.size, dtype=np.int64)
    wx = wheel_x0.copy()
    fz = np.zeros(nw)
    zero = np.zeros(nw)

    def forces(t):
        for w in range(nw):
            wx[w] = wheel_x0[w] + speed * t
        if wheel_mass <= 0.0:
            for w in range(nw):
                fz[w] = load[w]
        else:
            rail_kinematics(model, tw, q, qd, wx, wheel_rail, kin)
            for w in range(nw):
                dz = zw[w] - kin[w, 0]
                fz[w] = (dz / hertz_g) ** 1.5 if dz > 0.0 else 0.0
                aw[w] = (load[w] - fz[w]) / wheel_mass
        track_accelerations(model, tw, q, qd, wx, wheel_rail, fz, zero, zero, acc)

    forces(0.0)
    for step in range(n_steps):
        psi = 0.0 if step == 0 else 0.5
        for i in range(n):
            dq = qd[i] * dt + (0.5 + psi) * acc[i] * dt * dt - psi * acc_prev[i] * dt * dt
            qd[i] += (1.0 + psi) * acc[i] * dt - psi * acc_prev[i] * dt
            q[i] += dq
            acc_prev[i] = acc[i]
        for w in range(nw):
            dz = zwd[w] * dt + (0.5 + psi) * aw[w] * dt * dt - psi * aw_prev[w] * dt * dt
            zwd[w] += (1.0 + psi) * aw[w] * dt - psi * aw_prev[w] * dt
            zw[w] += dz
            aw_prev[w] = aw[w]
        forces((step + 1) * dt)
        for w in range(nw):
            out_force[step, w] = fz[w]
        rail_kinematics(model, tw, q, qd, probe_x, prail, pk)
        for p in range(probe_x.size):
            out_probe[step, p] = pk[p, 0]
