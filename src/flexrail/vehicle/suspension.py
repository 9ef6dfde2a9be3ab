"""Linear primary and secondary suspensions assembled into vehicle stiffness and damping matrices.

Each element joins a point on body A to the coincident point on body B and has diagonal
stiffness diag(kx, ky, kz) and damping diag(cx, cy, cz) in track axes. With the point
displacement u = J x (J: 3 x n_dof, rigid-body kinematics of small rotations, plus the bending
mode shapes at the axle-box points for the primary elements), the relative displacement is
d = (J_A - J_B) x, the force on A is -K_e d - C_e d', and the assembled matrices are
K = sum (J_A - J_B)^T K_e (J_A - J_B), C likewise. Both are symmetric positive semi-definite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexrail.config.vehicle import VehicleSpec
from flexrail.vehicle.layout import VehicleLayout


def point_jacobian(n_dof: int, body: int, r: tuple[float, float, float]) -> np.ndarray:
    """3 x n_dof map from the coordinates to the displacement of a point at offset r of a body."""
    rx, ry, rz = r
    j = np.zeros((3, n_dof))
    b = 5 * body  # DOF order y, z, phi, psi, beta (wheelsets: the 5th is spin, which moves no box)
    j[0, b + 3], j[1, b + 0], j[1, b + 2], j[1, b + 3], j[2, b + 1], j[2, b + 2] = -ry, 1.0, -rz, rx, 1.0, ry
    if body <= 2:  # car body and bogies: pitch
        j[0, b + 4], j[2, b + 4] = rz, -rx
    return j


@dataclass(frozen=True)
class VehicleGeometry:
    """Resolved positions (SI, relative to centres of gravity) used by the suspension and contact."""

    wheelset_x: np.ndarray  # (4,) longitudinal position of each wheelset from the car centre [m]
    bogie_x: np.ndarray  # (2,) bogie centre positions [m]
    secondary_on_car_z: float  # Z of the secondary plane below the car CG [m]
    secondary_on_bogie_z: float  # Z of the secondary plane relative to the bogie CG [m]
    primary_on_bogie_z: float  # Z of the axle centre relative to the bogie CG [m]

    @classmethod
    def from_spec(cls, vehicle: VehicleSpec) -> "VehicleGeometry":
        g = vehicle.geometry
        return cls(
            wheelset_x=g.wheelset_x,
            bogie_x=np.array([g.half_bogie_distance, -g.half_bogie_distance]),
            secondary_on_car_z=g.carbody_above_secondary,
            secondary_on_bogie_z=g.secondary_below_bogie,
            primary_on_bogie_z=g.bogie_above_wheelset,
        )


def suspension_matrices(
    vehicle: VehicleSpec, layout: VehicleLayout, box_shapes: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and damping matrices (n_dof x n_dof) of primary and secondary suspensions.

    ``box_shapes[plane, side, mode]``: mode shape values at the left/right axle-box points
    (plane 0 vertical, 1 horizontal), needed when ``layout.n_modes > 0``.
    """
    n = layout.n_dof
    geo = VehicleGeometry.from_spec(vehicle)
    K, C = np.zeros((n, n)), np.zeros((n, n))
    sec, pri = vehicle.secondary, vehicle.primary
    for i, xb in enumerate(geo.bogie_x):
        for side in (-1.0, 1.0):
            ja = point_jacobian(n, 0, (xb, side * sec.semi_span, geo.secondary_on_car_z))
            jb = point_jacobian(n, 1 + i, (0.0, side * sec.semi_span, geo.secondary_on_bogie_z))
            _add_element(K, C, ja - jb, sec)
    for w, xw in enumerate(geo.wheelset_x):
        i = 0 if w < 2 else 1
        for s, side in enumerate((-1.0, 1.0)):
            ja = point_jacobian(n, 1 + i, (xw - geo.bogie_x[i], side * pri.semi_span, geo.primary_on_bogie_z))
            jb = point_jacobian(n, 3 + w, (0.0, side * pri.semi_span, 0.0))
            for m in range(layout.n_modes):
                jb[2, layout.mode_dof(w, 0, m)] = box_shapes[0, s, m]
                jb[0, layout.mode_dof(w, 1, m)] = box_shapes[1, s, m]
            _add_element(K, C, ja - jb, pri)
    return K, C


def _add_element(K: np.ndarray, C: np.ndarray, jrel: np.ndarray, s) -> None:
    K += jrel.T @ np.diag([s.kx, s.ky, s.kz]) @ jrel
    C += jrel.T @ np.diag([s.cx, s.cy, s.cz]) @ jrel
