"""Build the numeric vehicle model: masses, suspension matrices, modal data, constant loads.

Coordinates are displacements from the *nominal* configuration: every body at its design
position, every wheel touching its undeformed rail with zero penetration, every suspension
element carrying its static preload. Gravity and the preloads then leave, as the only constant
generalised force, the full static load 2 P0 on each wheelset's vertical DOF (P0 = (Mc/8 + Mb/4
+ Mw/2) g per wheel) and, for the bending modes, the primary preloads at the axle-box points.
The weight of the axle and wheels themselves projects to zero on every bending mode, because
free-free modes are mass-orthogonal to rigid translation (docs/theory/coupled-model.md).

The wheelsets spin at Omega = v / r0 (solver.speed): with ``axle.gyroscopic`` on, the skew-symmetric
gyroscopic matrix Omega G (rigid roll/yaw and the wheels' bending slopes, docs/theory/gyroscopic.md)
is part of ``damping``, so the kernel applies it with the velocities; ``gyroscopic`` holds it alone.
"""

from __future__ import annotations

import logging
from typing import NamedTuple

import numpy as np

from flexrail.config.root import FlexrailSpec
from flexrail.constants import GRAVITY  # noqa: F401  (re-exported)
from flexrail.vehicle.layout import ROLL, YAW, VehicleLayout
from flexrail.vehicle.suspension import VehicleGeometry, suspension_matrices
from flexrail.wheelset.gyroscopic import spin_gyroscopic
from flexrail.wheelset.modes import bending_modes

RIGID_INERTIA_TOLERANCE = 0.25  # warn when the rigid roll/yaw inertia and the beam model's differ by more
log = logging.getLogger("flexrail")


class WheelsetModal(NamedTuple):
    """Bending-mode data shared by the four (equal) wheelsets; plane 0 vertical, 1 horizontal."""

    omega: np.ndarray  # (2, N) natural circular frequencies [rad/s]
    seat_shape: np.ndarray  # (2, 2, N) U at the left/right wheel seats [kg^-1/2]
    seat_slope: np.ndarray  # (2, 2, N) dU/dy at the seats [kg^-1/2 m^-1]
    box_shape: np.ndarray  # (2, 2, N) U at the left/right axle-box points [kg^-1/2]


class VehicleModel(NamedTuple):
    """Immutable arrays of the vehicle (see flexrail.vehicle.layout for the DOF map)."""

    mass: np.ndarray  # (n,) diagonal mass / inertia [kg, kg m^2; 1 for modal coordinates]
    stiffness: np.ndarray  # (n, n) suspension + modal stiffness [N/m, ...]
    damping: np.ndarray  # (n, n) suspension + modal damping + gyroscopic Omega G [N s/m, ...]
    constant_force: np.ndarray  # (n,) static loads in nominal coordinates [N, N m]
    wheelset_x: np.ndarray  # (4,) wheelset positions ahead of the car centre [m]
    modal: WheelsetModal
    n_modes: int
    wheel_radius: float  # r0 [m]
    half_gauge_contact: float  # b0 [m]
    static_wheel_load: float  # P0 [N]
    spin_inertia: float  # [kg m^2]
    gyroscopic: np.ndarray | None = None  # (n, n) Omega G, skew-symmetric, included in damping [N m s/rad, ...]

    @property
    def dissipative_damping(self) -> np.ndarray:
        """The damping without the gyroscopic part (symmetric) [N s/m, ...]."""
        return self.damping if self.gyroscopic is None else self.damping - self.gyroscopic


def static_wheel_load(spec: FlexrailSpec) -> float:
    """P0 = (Mc/8 + Mb/4 + Mw/2) g [N]."""
    v = spec.vehicle
    return (v.carbody.mass / 8 + v.bogie.mass / 4 + v.wheelset.mass / 2) * GRAVITY


def wheelset_modal(spec: FlexrailSpec) -> WheelsetModal:
    """Mode shapes and slopes at seats and axle boxes for both planes."""
    n = spec.axle.n_modes
    L = spec.axle.length
    seats = np.array(spec.axle.seat_positions())
    dw = spec.vehicle.primary.semi_span
    if dw >= L / 2:
        raise ValueError(f"vehicle.primary.semi_span = {dw} m puts the axle boxes beyond the axle ends (L/2 = {L / 2} m)")
    boxes = np.array([L / 2 - dw, L / 2 + dw])
    out = [np.zeros((2, n)), np.zeros((2, 2, n)), np.zeros((2, 2, n)), np.zeros((2, 2, n))]
    if n == 0:
        return WheelsetModal(*out)
    for p, plane in enumerate(("vertical", "horizontal")):
        modes = bending_modes(spec.axle, n_modes=n, plane=plane)
        out[0][p] = modes.omega
        out[1][p] = modes.shape(seats).T
        out[2][p] = modes.slope(seats).T
        out[3][p] = modes.shape(boxes).T
    return WheelsetModal(*out)


def gyroscopic_matrix(layout: VehicleLayout, seat_slope: np.ndarray, spin_inertia: float,
                      wheel_polar_inertia: float) -> np.ndarray:
    """(n, n) gyroscopic matrix G of the four wheelsets per unit spin speed Omega [kg m^2 ...].

    Each wheel s adds Jp (j_x j_z^T - j_z j_x^T) with its rotations theta_x = phi + sum U'_v(y_s) q_v
    (row j_x) and theta_z = psi - sum U'_h(y_s) q_h (row j_z); the rest of the spin inertia
    (the axle, spin_inertia - 2 Jp) acts on the rigid roll phi and yaw psi only. Without bending
    modes the sum is spin_inertia on (phi, psi): Zhai's rigid wheelset terms.
    """
    n, nm = layout.n_dof, layout.n_modes
    g = np.zeros((n, n))
    for j in range(4):
        roll, yaw = layout.wheelset_dof(j, ROLL), layout.wheelset_dof(j, YAW)
        for side in range(2):
            jx, jz = np.zeros(n), np.zeros(n)
            jx[roll], jz[yaw] = 1.0, 1.0
            for m in range(nm):
                jx[layout.mode_dof(j, 0, m)] = seat_slope[0, side, m]
                jz[layout.mode_dof(j, 1, m)] = -seat_slope[1, side, m]
            g += spin_gyroscopic(jx, jz, wheel_polar_inertia)
        rest = spin_inertia - 2.0 * wheel_polar_inertia
        g[roll, yaw] += rest
        g[yaw, roll] -= rest
    return g


def check_rigid_inertia(spec: FlexrailSpec) -> float:
    """Relative difference of the rigid roll/yaw inertias from the beam model's; logs a warning above 25 %.

    The flexible wheelset's beam (uniform rhoA, wheels mw + Jw at the seats) has a rigid-body
    roll/yaw inertia of its own (AxleSpec.beam_rigid_inertia); the vehicle takes the rigid
    inertias from vehicle.wheelset (docs/theory/gyroscopic.md, "Rigid inertia").
    """
    beam = spec.axle.beam_rigid_inertia()
    w = spec.vehicle.wheelset
    worst = 0.0
    for name, value in (("roll_inertia", w.roll_inertia), ("yaw_inertia", w.yaw_inertia)):
        rel = (value - beam) / beam
        worst = max(worst, abs(rel))
        if abs(rel) > RIGID_INERTIA_TOLERANCE:
            log.warning("vehicle.wheelset.%s = %.4g kg m^2 differs by %+.0f %% from the axle beam model's rigid "
                        "inertia %.4g kg m^2 (axle.*: rhoA, L, wheel mass, seats, Jw); check the wheelset data",
                        name, value, 100 * rel, beam)
    return worst


def build_vehicle(spec: FlexrailSpec) -> VehicleModel:
    """Assemble the vehicle model of ``spec``."""
    v = spec.vehicle
    layout = VehicleLayout(spec.axle.n_modes)
    modal = wheelset_modal(spec)
    K, C = suspension_matrices(v, layout, modal.box_shape)
    mass = np.ones(layout.n_dof)
    bodies = [v.carbody, v.bogie, v.bogie]
    for b, body in enumerate(bodies):
        mass[5 * b: 5 * b + 5] = [body.mass, body.mass, body.roll_inertia, body.yaw_inertia, body.pitch_inertia]
    w = v.wheelset
    for j in range(4):
        b = layout.wheelset_dof(j, 0)
        mass[b: b + 5] = [w.mass, w.mass, w.roll_inertia, w.yaw_inertia, w.spin_inertia]
    zeta = spec.axle.damping_ratio
    p0 = static_wheel_load(spec)
    force = np.zeros(layout.n_dof)
    box_preload = (v.carbody.mass / 8 + v.bogie.mass / 4) * GRAVITY
    for j in range(4):
        force[layout.wheelset_dof(j, 1)] = 2 * p0
        for p in range(2):
            for m in range(layout.n_modes):
                i = layout.mode_dof(j, p, m)
                K[i, i] += modal.omega[p, m] ** 2
                C[i, i] += 2 * zeta * modal.omega[p, m]
                if p == 0:
                    force[i] = box_preload * modal.box_shape[0, :, m].sum()
    geo = VehicleGeometry.from_spec(v)
    g = v.geometry
    gyro = np.zeros_like(C)
    if spec.axle.gyroscopic:
        spin = spec.solver.speed / g.wheel_radius
        gyro = spin * gyroscopic_matrix(layout, modal.seat_slope, w.spin_inertia, spec.axle.wheel_polar_inertia)
        C = C + gyro
    if layout.n_modes:
        check_rigid_inertia(spec)
    return VehicleModel(mass, K, C, force, geo.wheelset_x, modal, layout.n_modes, g.wheel_radius,
                        g.half_rolling_circle_distance, p0, w.spin_inertia, gyro)
