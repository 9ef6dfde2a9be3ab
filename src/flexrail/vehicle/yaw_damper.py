"""Anti-yaw dampers: a series spring and a nonlinear damper (Maxwell element), bogie to car body.

One damper per bogie side at the lateral semi-span d, acting longitudinally between the bogie
frame and the car body at the bogie-frame height. With the relative longitudinal displacement
d_x = (J_bogie - J_car) x of the two attachment points and the damper's own elongation e, the
element force is F = k_s (d_x - e) and the damper obeys F = f(de/dt), f the odd, piecewise-linear
force-velocity curve of the spec; beyond its last point the last segment's slope continues (a
relief valve is never perfectly flat, and the inverse stays single-valued). e is advanced with
the explicit step de/dt = f^-1(F) (time constant c/k_s ~ 0.3 s, far from stiff). The force on
the bogie is -F along d_x, on the car body +F.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail.config.vehicle import VehicleSpec
from flexrail.vehicle.layout import VehicleLayout
from flexrail.vehicle.suspension import VehicleGeometry, point_jacobian


class YawDampers(NamedTuple):
    on: int  # 1 when enabled
    rows: np.ndarray  # (4, n_dof) d_x of dampers (bogie 1 left, right, bogie 2 left, right)
    series_stiffness: float  # k_s [N/m]
    velocities: np.ndarray  # (m,) [m/s], from 0
    forces: np.ndarray  # (m,) [N]


def build_yaw_dampers(vehicle: VehicleSpec, layout: VehicleLayout) -> YawDampers:
    yd = vehicle.yaw_damper
    geo = VehicleGeometry.from_spec(vehicle)
    rows = np.zeros((4, layout.n_dof))
    for i, xb in enumerate(geo.bogie_x):
        for s, side in enumerate((-1.0, 1.0)):
            jb = point_jacobian(layout.n_dof, 1 + i, (0.0, side * yd.semi_span, 0.0))
            jc = point_jacobian(layout.n_dof, 0, (xb, side * yd.semi_span, geo.secondary_on_car_z - geo.secondary_on_bogie_z))
            rows[2 * i + s] = jb[0] - jc[0]
    return YawDampers(int(yd.enabled), rows, yd.series_stiffness, np.array(yd.velocities, float), np.array(yd.forces, float))


@njit(**NO_NRT, cache=True)
def damper_velocity(force, velocities, forces):
    """Inverse of the odd force-velocity curve: the damper velocity that carries ``force``."""
    f = abs(force)
    n = velocities.size
    for k in range(1, n):
        if f <= forces[k]:
            v = velocities[k - 1] + (f - forces[k - 1]) * (velocities[k] - velocities[k - 1]) / (forces[k] - forces[k - 1])
            return v if force >= 0.0 else -v
    slope = (velocities[n - 1] - velocities[n - 2]) / (forces[n - 1] - forces[n - 2])
    v = velocities[n - 1] + (f - forces[n - 1]) * slope
    return v if force >= 0.0 else -v


@njit(**NO_NRT, cache=True)
def yaw_damper_forces(yd, elongation, xv, force_out, fv):
    """Element forces into force_out (4,) and their generalised forces subtracted from fv."""
    for d in range(4):
        dx = 0.0
        for i in range(xv.size):
            dx += yd.rows[d, i] * xv[i]
        f = yd.series_stiffness * (dx - elongation[d])
        force_out[d] = f
        for i in range(xv.size):
            fv[i] -= yd.rows[d, i] * f


@njit(**NO_NRT, cache=True)
def advance_elongation(yd, elongation, force, dt):
    """Explicit step of the damper elongations: e += dt f^-1(F)."""
    for d in range(4):
        elongation[d] += dt * damper_velocity(force[d], yd.velocities, yd.forces)
