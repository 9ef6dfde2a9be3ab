"""Numba-friendly containers: the compiled vehicle model, the state and the workspace.

MuJoCo's mjModel / mjData split: a :class:`Model` holds everything that does not change during a run
(read-only, shareable between runs and threads); a :class:`Data` holds everything a run writes --
the coordinates (:class:`State`), every other evolving quantity and all scratch (:class:`Workspace`),
and the track kernels' scratch (:class:`flexrail.track.model.TrackWork`). All arrays are allocated
once per run. A Data written at a chunk boundary and read back continues the run bit for bit
(flexrail.solver.checkpoint).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy import sparse

from flexrail.contact.geometry import NFIELDS
from flexrail.curve.kernel import NCL
from flexrail.solver.wheel_rail import NPT, NRES, ContactParams
from flexrail.track.model import TrackModel, TrackWork, new_track_work
from flexrail.vehicle.dummy import NPOSE
from flexrail.vehicle.model import VehicleModel


class KernelVehicle(NamedTuple):
    """Vehicle arrays as the kernel needs them (suspension matrices in CSR form)."""

    inv_mass: np.ndarray  # (n,) 1 / diagonal mass [1/kg, 1/(kg m^2)]
    k_ptr: np.ndarray  # CSR of the stiffness matrix [N/m ...]
    k_idx: np.ndarray
    k_val: np.ndarray
    c_ptr: np.ndarray  # CSR of the damping matrix [N s/m ...]
    c_idx: np.ndarray
    c_val: np.ndarray
    force: np.ndarray  # (n,) constant generalised forces [N, N m]
    wheelset_x: np.ndarray  # (4,) [m]
    seat_shape: np.ndarray  # (2, 2, N) [kg^-1/2]
    seat_slope: np.ndarray  # (2, 2, N) [kg^-1/2 m^-1]
    n_modes: int
    r0: float  # [m]
    b0: float  # [m]


def kernel_vehicle(model: VehicleModel) -> KernelVehicle:
    """CSR form of the vehicle model for the kernel."""
    k = sparse.csr_matrix(model.stiffness)
    c = sparse.csr_matrix(model.damping)
    n = max(model.n_modes, 1)  # numba needs a non-empty last axis
    seat_shape = np.zeros((2, 2, n))
    seat_slope = np.zeros((2, 2, n))
    if model.n_modes:
        seat_shape[:] = model.modal.seat_shape
        seat_slope[:] = model.modal.seat_slope
    return KernelVehicle(
        1.0 / model.mass, k.indptr.astype(np.int64), k.indices.astype(np.int64), k.data.copy(),
        c.indptr.astype(np.int64), c.indices.astype(np.int64), c.data.copy(), model.constant_force.copy(),
        model.wheelset_x.copy(), seat_shape, seat_slope, model.n_modes, model.wheel_radius, model.half_gauge_contact,
    )


class Excitation(NamedTuple):
    """Rail irregularity rows and wheel defect tables (flexrail.excitation)."""

    irr_x0: float  # [m] position of the first sample
    irr_dx: float  # [m] sample spacing
    irr_z: np.ndarray  # (8, n) rail irregularity rows (flexrail.excitation.rails)
    wdef_active: bool
    wdef_table: np.ndarray  # wheel defect radial deviation over the wheel angle
    wdef_dtheta: float  # [rad]


class Model(NamedTuple):
    """Everything the time loop reads and never writes (typed fields, no codes in float vectors)."""

    vehicle: KernelVehicle
    yaw_dampers: object  # flexrail.vehicle.yaw_damper.YawDampers
    track: TrackModel
    table: object  # flexrail.contact.table.ContactTable
    contact: ContactParams
    excitation: Excitation
    x_start: float  # [m] track position of the front wheelset at t = 0
    wheel_flex: np.ndarray  # (8, 8, 3) left-out rail modes' flexibility between two wheels of one rail
    curve: object  # flexrail.curve.kernel.CurveModel (on = 0: straight track)


class State(NamedTuple):
    """Displacements, velocities, accelerations and previous accelerations (Zhai needs A_{n-1})."""

    xv: np.ndarray  # (n_v,) vehicle coordinates [m, rad, kg^1/2 m]
    vv: np.ndarray
    av: np.ndarray
    avp: np.ndarray
    xt: np.ndarray  # (n_t,) track coordinates
    vt: np.ndarray
    at: np.ndarray
    atp: np.ndarray


def new_state(n_vehicle: int, n_track: int) -> State:
    z = np.zeros
    return State(z(n_vehicle), z(n_vehicle), z(n_vehicle), z(n_vehicle), z(n_track), z(n_track), z(n_track), z(n_track))


class Workspace(NamedTuple):
    """Per-wheel quantities of one run (8 wheels): evolving state marked (state), the rest scratch
    that each step overwrites before it reads it."""

    pose: np.ndarray  # (NPOSE,) wheel pose
    rk: np.ndarray  # (8, 6) rail kinematics under the wheels
    irr8: np.ndarray  # (8,) irregularity rows at one position
    irr: np.ndarray  # (8, 4) irregularity under each wheel: z, y, dz/dx, dy/dx
    geo: np.ndarray  # (2, NFIELDS) contact geometry of one wheel
    kal: np.ndarray  # (4,) Kalker coefficients
    creep: np.ndarray  # (3,) creep forces Tx, Ty, Msp
    res: np.ndarray  # (8, NRES) per-wheel results
    wheel_x: np.ndarray  # (8,) wheel track positions [m]
    wheel_rail: np.ndarray  # (8,) int rail index
    fz: np.ndarray  # (8,) forces on the rails of this step [N]
    fy: np.ndarray
    mx: np.ndarray  # (8,) [N m]
    fv: np.ndarray  # (n_v,) vehicle generalised forces
    dummy: np.ndarray  # (8, 4) dummy half-wheelset poses
    wdef: np.ndarray  # (2,) wheel defect value and slope
    lift: np.ndarray  # (8,) int consecutive lifted steps (state)
    bad_dof: np.ndarray  # (1,) int index of the DOF / wheel that stopped the run
    yd_e: np.ndarray  # (4,) yaw damper elongations [m] (state of the Maxwell elements)
    yd_f: np.ndarray  # (4,) yaw damper forces [N] (state)
    rres: np.ndarray  # (8, 3) rail residual flexibility under each wheel: vertical, lateral, torsion
    ty: np.ndarray  # (8, 2) lateral creep force of each wheel's tread/flange slot at the last step [N] (state)
    pts: np.ndarray  # (2, NPT) per-point scratch of one wheel
    nyq: np.ndarray  # (8,) int consecutive sign alternations of the lateral force (state)
    nyq_f: np.ndarray  # (8, 2) last lateral force and its last step-to-step change [N] (state)
    xg: np.ndarray  # (n_v,) coordinates the suspension sees in a curve: x + G (flexrail.curve.kernel)
    vg: np.ndarray  # (n_v,) ... and their rates v + dG/dt
    cl: np.ndarray  # (7, NCL) centre-line values at each body's position
    cl_prev: np.ndarray  # (7, NCL) ... one step back


def new_workspace(n_vehicle: int) -> Workspace:
    z = np.zeros
    return Workspace(
        z(NPOSE), z((8, 6)), z(8), z((8, 4)), z((2, NFIELDS)), z(4), z(3), z((8, NRES)), z(8),
        np.zeros(8, np.int64), z(8), z(8), z(8), z(n_vehicle), z((8, 4)), z(2), np.zeros(8, np.int64),
        np.zeros(1, np.int64), z(4), z(4), z((8, 3)), z((8, 2)), z((2, NPT)), np.zeros(8, np.int64), z((8, 2)),
        z(n_vehicle), z(n_vehicle), z((7, NCL)), z((7, NCL)),
    )


class Data(NamedTuple):
    """Everything one run writes (MuJoCo's mjData)."""

    state: State
    work: Workspace
    track: TrackWork


def new_data(n_vehicle: int, track: TrackModel) -> Data:
    """Zeroed Data for a vehicle of ``n_vehicle`` coordinates on ``track``."""
    return Data(new_state(n_vehicle, track.n_dof), new_workspace(n_vehicle), new_track_work(track))
