"""Initial state: static equilibrium of vehicle and track under gravity (no drop transient).

Fixed-point iteration between the two subsystems:

1. wheel loads P (start: the static wheel load P0 on every wheel) -> track static state under P
   (flexrail.track.static_state, exact linear solve on the ring);
2. with the rail fixed there, the vehicle's static equilibrium with the nonlinear Hertz contact is
   solved by scipy.optimize.root on the accelerations of the compiled model at zero velocity
   (every DOF except the four spin perturbations, which have no static stiffness);
3. the contact forces of that state (vertical and lateral, and the torsion moments on the rails)
   are the new loads; repeat until they change by < 1e-6 P0 (moments over a 0.1 m arm).

``solver.start = "reference"`` then sets the axle bending coordinates to zero (undeformed axles,
the paper's start stage), so the bending modes ring at their natural frequencies at the start.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.optimize import root

from flexrail.contact.hertz import hertz_constant_zhai
from flexrail.errors import SimulationDiverged
from flexrail.solver import kernel as K
from flexrail.solver.state import State, Workspace, new_state, new_workspace
from flexrail.track.model import TrackWork, new_track_work
from flexrail.vehicle.layout import N_RIGID, PITCH, SPIN, Z, VehicleLayout
from flexrail.solver.wheel_rail import R_RADIUS, R_XIX
from flexrail.track import static_state


class StaticSolution(NamedTuple):
    iterations: int
    wheel_loads: np.ndarray  # (8,) [N]


def _wheel_positions(sim) -> tuple[np.ndarray, np.ndarray]:
    x = sim.x_start - (sim.vehicle.wheelset_x[0] - sim.vehicle.wheelset_x)
    return np.repeat(x, 2), np.tile(np.array([0, 1], np.int64), 4)


def _accelerations(sim, st: State, ws: Workspace, tw: TrackWork) -> None:
    K.accelerations(sim.model, 0.0, 0.0, st.xv, st.vv, st.xt, st.vt, st.av, st.at, ws, tw)


def _solve_vehicle(sim, st: State, ws: Workspace, tw: TrackWork, free: np.ndarray) -> None:
    """Solve the ``free`` DOFs for zero generalised force, M a = 0 (forces [N], moments [N m], modal forces).

    The residual is the force, not the acceleration: in accelerations a heavy body's residual is
    smaller by its mass, so a root finder stalls on it (the car body's yaw with one out-of-round
    wheel stopped at 0.0027 rad/s^2, a 5.6 kN m moment). Converged when every residual is below
    1e-6 P0 (a moment over 1 m), the tolerance of the load iteration of :func:`initial_state`."""
    mass = 1.0 / sim.kvehicle.inv_mass[free]
    tol = 1e-6 * sim.vehicle.static_wheel_load

    def residual(u):
        st.xv[free] = u
        _accelerations(sim, st, ws, tw)
        return mass * st.av[free]

    sol = root(residual, st.xv[free].copy(), method="hybr")
    if np.max(np.abs(sol.fun)) > tol:  # Powell's hybrid method can stall on the Hertz kink: retry
        sol = root(residual, st.xv[free].copy() if not np.all(np.isfinite(sol.x)) else sol.x, method="lm",
                   options={"xtol": 1e-14, "ftol": 1e-14})
    if not np.max(np.abs(sol.fun)) <= tol:
        worst = int(free[np.nanargmax(np.abs(sol.fun))]) if np.any(np.isfinite(sol.fun)) else int(free[0])
        raise SimulationDiverged(f"static equilibrium not found: {sol.message} (largest residual "
                                 f"{np.max(np.abs(sol.fun)):.3g} N or N m, allowed {tol:.3g}, on vehicle DOF "
                                 f"{VehicleLayout(sim.vehicle.n_modes).names()[worst]}); check masses, stiffnesses and profiles")
    st.xv[free] = sol.x


def initial_state(sim) -> tuple[State, Workspace, StaticSolution]:
    """State in static equilibrium (or with undeformed axles), workspace, and how it was found."""
    nv = sim.kvehicle.inv_mass.size
    st, ws, tw = new_state(nv, sim.track.n_dof), new_workspace(nv), new_track_work(sim.track)
    wx, wr = _wheel_positions(sim)
    p0 = sim.vehicle.static_wheel_load
    loads = (np.full(8, p0), np.zeros(8), np.zeros(8))
    layout = VehicleLayout(sim.vehicle.n_modes)
    free = _symmetric_unknowns(layout)
    for it in range(1, 30):
        st.xt[:] = static_state(sim.track, wx, wr, loads[0], loads[1], loads[2], work=tw)  # records the loads in tw
        if it == 1:
            sag = _initial_sag(sim, st, ws, tw)
            st.xv[layout.dofs(Z)] = sag
            _accelerations(sim, st, ws, tw)
            _set_rolling_speed(sim, st, ws)
        for _ in range(3):  # the spin speed and the horizontal bending settle together
            _solve_vehicle(sim, st, ws, tw, free)
            _set_rolling_speed(sim, st, ws)
        new = _mirror_symmetric(ws.fz, ws.fy, ws.mx)
        # all three loads feed the track's static state
        change = max(np.max(np.abs(new[0] - loads[0])), np.max(np.abs(new[1] - loads[1])),
                     np.max(np.abs(new[2] - loads[2])) / 0.1)
        loads = new
        if change < 1e-6 * p0:
            break
    else:
        raise SimulationDiverged("static equilibrium: the vehicle-track iteration did not converge in 30 iterations")
    _accelerations(sim, st, ws, tw)
    spins = layout.dofs(SPIN, range(3, 7))  # adjust dynamically within milliseconds; no static role
    if np.max(np.abs(np.delete(st.av, spins))) > 5e-2:
        # not symmetric enough (e.g. creep forces of a nearly conformal profile pair): solve every
        # DOF but the spins, from the symmetric state, with the track held
        _solve_vehicle(sim, st, ws, tw, np.array([i for i in range(nv) if i not in spins]))
    if sim.spec.solver.start == "reference":
        st.xv[N_RIGID:] = 0.0
    _accelerations(sim, st, ws, tw)
    st.avp[:] = st.av
    st.atp[:] = st.at
    return st, ws, StaticSolution(it, loads[0])


def _mirror_symmetric(fz, fy, mx):
    """Loads made exactly left-right mirror symmetric (fz even, fy and mx odd).

    The iteration loads -> track -> contact is unstable in the antisymmetric mode (gain about
    -k_Hertz times the rail flexibility, ~ -20): round-off would grow by that factor per iteration.
    The unknowns of the vehicle solve are symmetric, so the converged loads are; this removes the
    antisymmetric round-off.
    """
    z, y, m = (np.asarray(a, dtype=float).reshape(4, 2) for a in (fz, fy, mx))
    z = np.repeat(z.mean(axis=1), 2)
    y = np.outer(0.5 * (y[:, 1] - y[:, 0]), [-1.0, 1.0]).ravel()
    m = np.outer(0.5 * (m[:, 1] - m[:, 0]), [-1.0, 1.0]).ravel()
    return z, y, m


def _symmetric_unknowns(layout: VehicleLayout) -> np.ndarray:
    """DOFs that a left-right symmetric static state can move: bounce, pitch, all bending modes.

    Lateral, roll and yaw DOFs vanish by symmetry (the irregularity is faded in ahead of the
    vehicle, flexrail.solver.build), and the spins have no static stiffness.
    """
    rigid = sorted(layout.dofs(Z) + layout.dofs(PITCH, range(3)))
    return np.array(rigid + list(range(N_RIGID, layout.n_dof)), dtype=np.int64)


def _set_rolling_speed(sim, st: State, ws: Workspace) -> None:
    """Spin each wheelset so that it rolls without slip: the mean longitudinal creepage of its two
    wheels is zero (xi_x falls by r / v per unit of spin speed, r the rolling radius)."""
    v = sim.spec.solver.speed
    for j in range(4):
        r = 0.5 * (ws.res[2 * j, R_RADIUS] + ws.res[2 * j + 1, R_RADIUS])
        if r > 0.0:
            st.vv[VehicleLayout.wheelset_dof(j, SPIN)] += 0.5 * (ws.res[2 * j, R_XIX] + ws.res[2 * j + 1, R_XIX]) * v / r


def _initial_sag(sim, st: State, ws: Workspace, tw: TrackWork) -> float:
    """Rail deflection plus Hertz compression under P0: the first guess of every body's sag."""
    _accelerations(sim, st, ws, tw)
    rail = float(np.mean(ws.rk[:, 0]))
    G = hertz_constant_zhai(sim.vehicle.wheel_radius, 1)
    return rail + G * sim.vehicle.static_wheel_load ** (2.0 / 3.0)
