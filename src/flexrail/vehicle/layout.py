"""Degree-of-freedom layout of the vehicle (35 rigid DOF + bending coordinates).

Index map of the vehicle state vector (all SI, Zhai axes: X forward, Y right, Z down):

=========  ==========================================  =====================================
indices    body                                        DOF order
=========  ==========================================  =====================================
0-4        car body                                    y, z, roll phi, yaw psi, pitch beta
5-9        bogie 1 (front), 10-14 bogie 2 (rear)       y, z, phi, psi, beta
15-34      wheelsets 1-4 (front to rear), 5 each       y, z, phi, psi, spin perturbation theta
35-        bending coordinates, per wheelset:          vertical modes 1..N, then horizontal 1..N
=========  ==========================================  =====================================

The spin perturbation theta is positive in the direction of forward rolling: the wheelset's
angular velocity about +Y is -(v / r0 + d(theta)/dt). Rotations are small: a point at body
offset r = (rx, ry, rz) moves by u + (phi, beta, psi) x r.
"""

from __future__ import annotations

from dataclasses import dataclass

from numba import njit

from flexrail._jit import NO_NRT

N_BODY_DOF = 5
N_RIGID = 35
CARBODY = 0
BOGIES = (1, 2)
WHEELSETS = (3, 4, 5, 6)
DOF_NAMES = ("y", "z", "roll", "yaw", "pitch")
WHEELSET_DOF_NAMES = ("y", "z", "roll", "yaw", "spin")
Y, Z, ROLL, YAW, PITCH = range(5)
SPIN = 4  # the fifth wheelset DOF


@njit(**NO_NRT, cache=True, inline="always")
def wheelset_base(j):
    """Index of the first rigid DOF (y) of wheelset j = 0..3 (compiled; the one place that knows it)."""
    return N_BODY_DOF * (3 + j)


@njit(**NO_NRT, cache=True, inline="always")
def modes_base(n_modes, j):
    """Index of the first bending coordinate (vertical mode 1) of wheelset j (compiled)."""
    return N_RIGID + 2 * n_modes * j


@dataclass(frozen=True)
class VehicleLayout:
    """Where each DOF of the 35 + 8N vehicle coordinates lives."""

    n_modes: int  # bending modes per plane per wheelset (0 = rigid)

    @property
    def n_dof(self) -> int:
        return N_RIGID + 4 * 2 * self.n_modes

    @staticmethod
    def body_dof(body: int, dof: int) -> int:
        """Index of DOF ``dof`` (0..4) of body 0 (car), 1-2 (bogies) or 3-6 (wheelsets)."""
        return N_BODY_DOF * body + dof

    @staticmethod
    def wheelset_dof(wheelset: int, dof: int) -> int:
        """Index of rigid DOF ``dof`` of wheelset 0..3."""
        return wheelset_base.py_func(wheelset) + dof

    def mode_dof(self, wheelset: int, plane: int, mode: int) -> int:
        """Index of bending coordinate ``mode`` in ``plane`` (0 vertical, 1 horizontal)."""
        return modes_base.py_func(self.n_modes, wheelset) + plane * self.n_modes + mode

    def dofs(self, body_dof: int, bodies=range(7)) -> list[int]:
        """Indices of DOF ``body_dof`` (Y, Z, ROLL, YAW, PITCH/SPIN) of the given bodies (0 car, 1-2 bogies, 3-6 wheelsets)."""
        return [self.body_dof(b, body_dof) for b in bodies]

    def names(self) -> list[str]:
        """Readable name of every DOF, e.g. 'bogie1.yaw', 'wheelset3.mode_v2'."""
        out = [f"carbody.{n}" for n in DOF_NAMES]
        out += [f"bogie{i}.{n}" for i in (1, 2) for n in DOF_NAMES]
        out += [f"wheelset{j}.{n}" for j in (1, 2, 3, 4) for n in WHEELSET_DOF_NAMES]
        for j in range(4):
            out += [f"wheelset{j + 1}.mode_{p}{i + 1}" for p in ("v", "h") for i in range(self.n_modes)]
        return out
