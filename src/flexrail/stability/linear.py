"""Linear stability: eigenvalues of the vehicle linearised about its static equilibrium, against speed.

The model (docs/theory/stability.md):

* the vehicle of the spec (35 rigid DOF + 8 N bending coordinates, ``flexrail.vehicle.model``) with its
  suspension stiffness and damping and, with ``axle.gyroscopic``, the gyroscopic matrix Omega G at each
  speed (Omega = v / r0);
* the wheel-rail forces linearised about the static equilibrium of the vehicle on the ideal track: the
  Jacobians dF/dq and dF/dq' of the generalised forces of all eight wheels are taken by central
  differences of the very force law the time integration uses (``flexrail.solver.wheel_rail``,
  steady creep). They therefore contain the contact table's local derivatives of the rolling radius
  difference, the contact angle difference and the wheelset roll with respect to the lateral
  displacement (the table is a lookup of the same geometry), the gravitational stiffness (the lateral
  components of the normal forces), the Hertz springs, and the creep forces' tangent at the static
  creepages, which for every creep law equals Kalker's linear coefficients f_ij = G a b C_ij at the
  static load (``flexrail.contact.kalker``);
* the anti-yaw dampers as linear Maxwell elements: their series stiffness and the first segment of the
  damper curve (the slope at zero velocity), one first-order state each.

The track (``track=``):

* ``"receptance"`` (default): **the track reduced to its receptance at the contact**. Under each wheel
  the rail gets two coordinates, its vertical deflection and the lateral displacement of its head top,
  which enter the same force law as the rail's state (the contact forces depend on the wheel's motion
  relative to the rail, the creepages on the rail's velocity), and the rail obeys
  k_r u + c_r u' = f_r with k_r + i omega c_r = 1 / alpha(omega), alpha the point receptance of the
  track model (``flexrail.track.receptance``, with the static residual of the truncated modes, averaged
  over the sleeper bay). The receptance depends on frequency, so the eigenproblem is nonlinear in the
  eigenvalue: each pole is iterated to its own frequency (``follow_pole``); the hunting modes use the
  receptance at the least-damped lateral vehicle mode's frequency (|alpha| within 1.4 % of its 2.5 Hz value
  below 10 Hz, within 7 % below 20 Hz).
  Left out: the cross-receptances between wheels and between the two rails, the rail roll as a
  coordinate of its own (its head motion is in the lateral receptance; its change of the contact
  geometry is not), the contact patch's tangential compliance (2 % of the rail's lateral one).
* ``"rigid"``: the rails fixed. A modal track cannot enter a constant-coefficient eigenproblem (the
  contact slides along the mode shapes and meets the sleepers periodically), but its point receptance
  can; the rigid rail is the limit alpha -> 0. It is not accurate: the rail's quasi-static lateral
  receptance at the head (~1.2e-7 m/N) is comparable with the lateral creep compliance v / (omega f22)
  at the hunting frequency (~4e-7 m/N at 3 Hz, 300 km/h), and the rigid track puts the linear critical
  speed 9-14 % higher; near fb1 (100 Hz) the rail's vertical receptance (~1e-8 m/N) is ten times the
  Hertz spring's compliance and the rigid track overstates the bending poles' damping five-fold
  (docs/validation/stability.md).
"""


from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

RIGID_FRACTION = 0.5  # a mode whose kinetic energy is at least this much in rigid DOFs is a "vehicle mode"
ZERO_EIGENVALUE = 1e-3  # |lambda| [1/s] below this: the spin angles' pure integrators (no stiffness)
STEP_X = 1e-7  # [m, rad, kg^1/2 m] central-difference step of the coordinates
STEP_V = 1e-6  # [m/s, rad/s, ...] central-difference step of the velocities
LATERAL_DOFS = ("y", "roll", "yaw")


# --- the model parts --------------------------------------------------------------------------------
@dataclass
class LinearParts:
    """What the linearisation needs from a spec (no track is built)."""

    spec: Any
    vehicle: Any
    table: Any
    cp: Any  # flexrail.solver.wheel_rail.ContactParams
    yaw_dampers: Any
    names: list[str]
    load_map: list[np.ndarray]
    speed: float  # [m/s]: the creep law's and the gyroscopic matrix's speed

    def at_speed(self, speed: float) -> "LinearParts":
        """The same parts at another speed: creep law speed and Omega G = (v / r0) G rescaled."""
        veh = self.vehicle
        damping = veh.damping
        gyro = veh.gyroscopic
        if gyro is not None and self.speed > 0:
            gyro = gyro * (speed / self.speed)
            damping = veh.dissipative_damping + gyro
        cp = self.cp._replace(speed=float(speed))
        return LinearParts(self.spec, veh._replace(damping=damping, gyroscopic=gyro), self.table, cp,
                           self.yaw_dampers, self.names, self.load_map, float(speed))


def model_parts(spec) -> LinearParts:
    from flexrail.solver.build import _table, contact_parameters
    from flexrail.solver.reference import wheel_load_map
    from flexrail.vehicle.layout import VehicleLayout
    from flexrail.vehicle.model import build_vehicle
    from flexrail.vehicle.yaw_damper import build_yaw_dampers

    veh = build_vehicle(spec)
    g = spec.vehicle.geometry
    table = _table(spec.contact.model_dump_json(), g.wheel_radius, g.half_rolling_circle_distance)
    layout = VehicleLayout(spec.axle.n_modes)
    yd = build_yaw_dampers(spec.vehicle, layout)
    lm = [wheel_load_map(veh, j, s) for j in range(4) for s in range(2)]
    return LinearParts(spec, veh, table, contact_parameters(spec), yd, layout.names(), lm, float(spec.solver.speed))


def wheel_result(parts: LinearParts, xv: np.ndarray, vv: np.ndarray, j: int, side: int,
                 rail: np.ndarray | None = None) -> np.ndarray:
    """``res`` (NRES,) of wheel (j, side) at (xv, vv) against its rail: ``rail`` the rail's state at the
    contact (RK_* layout: z, z', y, y', roll, roll'; None: the rigid rail at rest). Steady creep."""
    from flexrail.solver.wheel_rail import NPT, NRES, wheel_rail_forces
    from flexrail.vehicle.dummy import NPOSE, wheel_pose

    veh = parts.vehicle
    pose, geo, kal, creep = np.zeros(NPOSE), np.zeros((2, 11)), np.zeros(4), np.zeros(3)
    pts, res = np.zeros((2, NPT)), np.zeros(NRES)
    rk = np.zeros(6) if rail is None else np.asarray(rail, dtype=float)
    wheel_pose(xv, vv, j, side, veh.n_modes, veh.modal.seat_shape, veh.modal.seat_slope, parts.speed,
               veh.wheel_radius, veh.half_gauge_contact, pose)
    wheel_rail_forces(parts.table, side, pose, rk, np.zeros(4), parts.cp, np.zeros(3), np.zeros(2), 0.0,
                      geo, kal, creep, pts, res)
    return res


def contact_force(parts: LinearParts, xv: np.ndarray, vv: np.ndarray, wheelsets=range(4),
                  results: np.ndarray | None = None) -> np.ndarray:
    """Generalised wheel-rail forces (n,) of the vehicle at (xv, vv) on a rigid ideal track (steady creep)."""
    fv = np.zeros(xv.size)
    for j in wheelsets:
        for side in range(2):
            res = wheel_result(parts, xv, vv, j, side)
            if results is not None:
                results[2 * j + side] = res
            fv += parts.load_map[2 * j + side] @ res[:6]
    return fv


def vehicle_force(parts: LinearParts, xv, vv) -> np.ndarray:
    """Generalised force of suspension, constant loads and contact (the yaw dampers aside)."""
    veh = parts.vehicle
    return veh.constant_force - veh.stiffness @ xv - veh.damping @ vv + contact_force(parts, xv, vv)


def static_equilibrium(parts: LinearParts) -> tuple[np.ndarray, np.ndarray]:
    """(xv, vv) of the vehicle at rest on the rigid ideal track: every DOF but the spin angles in
    equilibrium, and each wheelset spinning so that its mean longitudinal creepage is zero."""
    from scipy.optimize import root

    from flexrail.contact.hertz import hertz_constant_zhai
    from flexrail.errors import SimulationDiverged
    from flexrail.solver.wheel_rail import NRES, R_RADIUS, R_XIX
    from flexrail.vehicle.layout import SPIN, Z, VehicleLayout

    veh = parts.vehicle
    n = veh.mass.size
    xv, vv = np.zeros(n), np.zeros(n)
    sag = hertz_constant_zhai(veh.wheel_radius, 1) * veh.static_wheel_load ** (2.0 / 3.0)
    xv[VehicleLayout(0).dofs(Z)] = sag
    spins = [VehicleLayout.wheelset_dof(j, SPIN) for j in range(4)]
    free = np.array([i for i in range(n) if i not in spins])
    res = np.zeros((8, NRES))
    speed = parts.speed

    def residual(u):
        xv[free] = u
        return vehicle_force(parts, xv, vv)[free] / veh.mass[free]

    for it in range(4):
        sol = root(residual, xv[free].copy(), method="hybr")
        if np.max(np.abs(sol.fun)) > 1e-7:  # Powell's method can stall on the Hertz kink
            sol = root(residual, sol.x if np.all(np.isfinite(sol.x)) else xv[free].copy(), method="lm",
                       options={"xtol": 1e-14, "ftol": 1e-14})
        xv[free] = sol.x
        if it == 3:
            break
        contact_force(parts, xv, vv, results=res)
        for j in range(4):
            r = 0.5 * (res[2 * j, R_RADIUS] + res[2 * j + 1, R_RADIUS])
            if r > 0.0:
                vv[15 + 5 * j + 4] += 0.5 * (res[2 * j, R_XIX] + res[2 * j + 1, R_XIX]) * speed / r
    worst = np.max(np.abs(residual(xv[free])))
    if worst > 1e-3:  # m/s^2: far below what would move the Jacobians
        raise SimulationDiverged(f"linear stability: the static equilibrium on the rigid track was not found "
                                 f"(residual {worst:.3g} m/s^2)")
    return xv, vv


def wheelset_columns(n_modes: int, j: int) -> list[int]:
    """The coordinates that the contact forces of wheelset j depend on: its rigid DOFs and its bending."""
    return list(range(15 + 5 * j, 20 + 5 * j)) + list(range(35 + 2 * n_modes * j, 35 + 2 * n_modes * (j + 1)))


def contact_jacobians(parts: LinearParts, xv, vv, wheelsets=range(4)) -> tuple[np.ndarray, np.ndarray]:
    """(K_c, C_c): minus the derivatives of the contact forces by coordinates and velocities (n, n).

    Central differences; the wheels of wheelset j depend only on wheelset j's own coordinates."""
    n = xv.size
    kc, cc = np.zeros((n, n)), np.zeros((n, n))
    for j in wheelsets:
        for i in wheelset_columns(parts.vehicle.n_modes, j):
            for mat, h, pos in ((kc, STEP_X, True), (cc, STEP_V, False)):
                base = xv if pos else vv
                up, dn = base.copy(), base.copy()
                up[i] += h
                dn[i] -= h
                if pos:
                    fp, fm = contact_force(parts, up, vv, (j,)), contact_force(parts, dn, vv, (j,))
                else:
                    fp, fm = contact_force(parts, xv, up, (j,)), contact_force(parts, xv, dn, (j,))
                mat[:, i] = -(fp - fm) / (2.0 * h)
    return kc, cc


# --- the state-space model and its eigenvalues --------------------------------------------------
def yaw_damper_linear(parts: LinearParts) -> tuple[np.ndarray, float, float] | None:
    """(rows (4, n), series stiffness, damping at zero velocity c0 = F1 / v1) or None when off."""
    yd = parts.yaw_dampers
    if not yd.on:
        return None
    c0 = float(yd.forces[1] / yd.velocities[1])
    return yd.rows, float(yd.series_stiffness), c0


def state_matrix(mass, K, C, dampers=None) -> np.ndarray:
    """First-order system matrix A of M q'' + C q' + K q = -R^T k_s (R q - e), c0 e' = k_s (R q - e).

    State (q, q', e); without dampers (q, q')."""
    n = mass.size
    minv = 1.0 / mass
    nd = 0 if dampers is None else dampers[0].shape[0]
    a = np.zeros((2 * n + nd, 2 * n + nd))
    a[:n, n:2 * n] = np.eye(n)
    a[n:2 * n, :n] = -minv[:, None] * K
    a[n:2 * n, n:2 * n] = -minv[:, None] * C
    if dampers is not None:
        rows, ks, c0 = dampers
        a[n:2 * n, :n] -= minv[:, None] * (ks * rows.T @ rows)
        a[n:2 * n, 2 * n:] = minv[:, None] * (ks * rows.T)
        a[2 * n:, :n] = ks / c0 * rows
        a[2 * n:, 2 * n:] = -ks / c0 * np.eye(nd)
    return a


def linear_system(spec, parts: LinearParts | None = None, speed: float | None = None) -> tuple[np.ndarray, LinearParts, np.ndarray]:
    """(A, parts, static xv) of the linearised vehicle of ``spec`` at ``speed`` (default: its own);
    ``parts``: already built ones (moved to that speed)."""
    parts = model_parts(spec) if parts is None else parts
    parts = parts.at_speed(spec.solver.speed if speed is None else speed)
    xv, vv = static_equilibrium(parts)
    kc, cc = contact_jacobians(parts, xv, vv)
    veh = parts.vehicle
    a = state_matrix(veh.mass, veh.stiffness + kc, veh.damping + cc, yaw_damper_linear(parts))
    return a, parts, xv


@dataclass
class Mode:
    eigenvalue: complex
    frequency_hz: float
    damping_ratio: float
    name: str
    rigid_fraction: float  # kinetic-energy share of the rigid-body DOFs
    lateral_fraction: float  # kinetic-energy share of the lateral-plane DOFs (y, roll, yaw, horizontal bending)
    shares: dict[str, float]  # energy share of the dominant DOFs
    shape: np.ndarray | None = field(default=None, repr=False, compare=False)  # complex q part of the eigenvector

    def as_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "damping_ratio": self.damping_ratio, "mode": self.name,
                "eigenvalue": [self.eigenvalue.real, self.eigenvalue.imag], "rigid_fraction": self.rigid_fraction}


def readable(dof: str) -> str:
    """'bogie1.yaw' -> 'bogie 1 yaw', 'wheelset2.y' -> 'wheelset 2 lateral', 'wheelset1.mode_h1' -> ..."""
    body, d = dof.split(".")
    words = {"y": "lateral", "z": "vertical", "roll": "roll", "yaw": "yaw", "pitch": "pitch", "spin": "spin"}
    if body == "carbody":
        label = "car body"
    else:
        label = body.rstrip("1234") + " " + body[len(body.rstrip("1234")):]
    if d.startswith("mode_"):
        plane = "vertical" if d[5] == "v" else "horizontal"
        return f"{label} {plane} bending {d[6:]}"
    return f"{label} {words.get(d, d)}"


def describe_modes(a: np.ndarray, mass: np.ndarray, names: list[str], n_rigid: int = 35) -> list[Mode]:
    """Eigenvalues of A with their frequency, damping ratio and the DOFs that carry their energy.

    One of each complex-conjugate pair is kept (Im >= 0); the spin angles' zero eigenvalues are dropped.
    The share of DOF i is m_i |q_i|^2 (kinetic energy of the mode's coordinates, up to omega^2)."""
    from scipy.linalg import eig
    from threadpoolctl import threadpool_limits

    n = mass.size
    with threadpool_limits(limits=1):  # a small dense problem: BLAS threads only add overhead
        lam, vec = eig(a)
    modes = []
    for k in np.argsort(-lam.real):
        lk = lam[k]
        if abs(lk) < ZERO_EIGENVALUE or lk.imag < -1e-9 * abs(lk):
            continue
        q = vec[:n, k]
        e = mass * np.abs(q) ** 2
        if not np.isfinite(e.sum()) or e.sum() <= 0:
            continue
        e = e / e.sum()
        order = np.argsort(-e)
        top = [i for i in order[:3] if e[i] >= 0.15 * e[order[0]]][:2]
        shares = {names[i]: float(e[i]) for i in order[:4]}
        lateral = sum(e[i] for i, nm in enumerate(names) if nm.split(".")[1] in LATERAL_DOFS or "mode_h" in nm)
        modes.append(Mode(complex(lk), float(abs(lk.imag)) / (2 * np.pi), float(-lk.real / abs(lk)),
                          " / ".join(readable(names[i]) for i in top), float(e[:n_rigid].sum()), float(lateral), shares,
                          q.copy()))
    return modes


@dataclass
class LinearResult:
    """Eigen-analysis against speed (speeds in m/s; the JSON in km/h)."""

    speeds: np.ndarray
    least_damped: list[Mode]  # per speed: the least-damped lateral vehicle (rigid-body) mode
    least_damped_any: list[Mode]  # per speed: the least-damped mode of all (bending modes included)
    modes: list[list[Mode]]  # per speed: all modes
    critical_speed: float | None  # [m/s] where the least damping ratio first crosses zero
    unstable_from_start: bool
    bending_frequency_hz: float | None  # first free vertical bending frequency fb1
    notes: list[str] = field(default_factory=list)
    track: str = "rigid"  # the track of the eigenvalues against speed
    bending: list[Mode] = field(default_factory=list)  # the bending poles near fb1 at bending_speed
    bending_track: str | None = None  # the track of ``bending`` ("receptance": each pole at its own frequency)
    bending_speed: float | None = None  # [m/s] the spec's own speed

    def bending_modes(self, i: int, span: float = 0.5) -> list[Mode]:
        """The modes at speed i dominated by bending coordinates with frequency within fb1 (1 +- span), as
        the sweep's track gives them (with ``track="receptance"`` the rail is taken at the hunting
        frequency, not theirs: use ``bending`` for those)."""
        if self.bending_frequency_hz is None:
            return []
        fb = self.bending_frequency_hz
        return [m for m in self.modes[i] if m.rigid_fraction < RIGID_FRACTION and abs(m.frequency_hz - fb) <= span * fb]

    def as_json(self) -> dict:
        """The interface of ``flexrail stability linear --json``."""
        return {"speeds_kmh": [float(v * 3.6) for v in self.speeds],
                "least_damped": [{"speed_kmh": float(v * 3.6), "frequency_hz": m.frequency_hz,
                                  "damping_ratio": m.damping_ratio, "mode": m.name}
                                 for v, m in zip(self.speeds, self.least_damped)],
                "critical_speed_kmh": None if self.critical_speed is None else float(self.critical_speed * 3.6)}


def zero_crossing(speeds: np.ndarray, zeta: np.ndarray) -> tuple[float | None, bool]:
    """(first speed where zeta falls through 0, linearly interpolated; unstable at the first speed)."""
    if zeta[0] < 0:
        return None, True
    for i in range(1, len(speeds)):
        if zeta[i] < 0 <= zeta[i - 1]:
            return float(speeds[i - 1] + (speeds[i] - speeds[i - 1]) * zeta[i - 1] / (zeta[i - 1] - zeta[i])), False
    return None, False


def preset_notes(spec) -> list[str]:
    """Where the zhong2014 car's stability rests on assumed values."""
    notes = []
    if spec.track.layout:
        notes.append(f"track.layout has {len(spec.track.layout)} segments: the linear analysis is of straight track "
                     "(the layout is not used); the runs of `flexrail stability nonlinear` follow it")
    if getattr(spec, "name", "") == "zhong2014":
        v = spec.vehicle
        notes.append(f"zhong2014: the secondary lateral stiffness K_ty = {v.secondary.ky:.4g} N/m is Table A1 as printed "
                     "(about 100x a usual air spring's 1.8e5 N/m); it ties the bogie to the car body laterally")
        if v.yaw_damper.enabled:
            notes.append("zhong2014: the anti-yaw damper (series stiffness "
                         f"{v.yaw_damper.series_stiffness:.3g} N/m, curve {list(v.yaw_damper.forces)} N at "
                         f"{list(v.yaw_damper.velocities)} m/s) is a flexrail assumption, not in the paper; the "
                         "critical speed depends on it")
    return notes


def linear(spec, speeds, *, track: str = "receptance", bending_track: str | None = "receptance",
           progress=None) -> LinearResult:
    """Eigenvalues of the linearised vehicle of ``spec`` at each speed [m/s] (array-like).

    ``track``: the track of the eigenvalues against speed and the critical speed: ``"receptance"``
    (default: the rail under each wheel reduced to its point receptance, taken at the frequency of the
    least-damped lateral vehicle mode below LOW_FREQUENCY; the modes below LOW_FREQUENCY are then
    consistent, and the critical speed is taken from them) or ``"rigid"`` (the rails fixed; it puts
    the critical speed 9-14 % higher, docs/validation/stability.md). ``bending_track``: the track of
    the report of the bending poles near fb1 at the spec's own speed (default ``"receptance"``, each
    pole with the receptance at its own frequency; None: no report).
    """
    check_track(track)
    if bending_track is not None:
        check_track(bending_track, "bending_track")
    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size == 0 or np.any(speeds <= 0) or np.any(np.diff(speeds) <= 0):
        raise ValueError(f"speeds = {speeds.tolist()!r} m/s: must be positive and increasing")
    least, least_any, all_modes = [], [], []
    base = model_parts(spec)
    report = bending_track is not None and bool(spec.axle.n_modes)  # rigid axles: no bending poles
    needs_rail = track == "receptance" or (report and bending_track == "receptance")
    rail = rail_receptance(spec) if needs_rail else None  # built once: the track is the same at every speed
    for v in speeds:
        model = linear_model(spec, base, float(v), track, rail)
        modes = hunting_modes(model)
        vehicle_modes = [m for m in modes if m.rigid_fraction >= RIGID_FRACTION and m.lateral_fraction >= 0.5]
        least.append(min(vehicle_modes, key=lambda m: m.damping_ratio))
        judged = modes if track == "rigid" else [m for m in modes if m.frequency_hz <= LOW_FREQUENCY]
        least_any.append(min(judged, key=lambda m: m.damping_ratio))
        all_modes.append(modes)
        if progress:
            progress(v)
    zeta = np.array([m.damping_ratio for m in least_any])
    crit, from_start = zero_crossing(speeds, zeta)
    fb1 = None
    if spec.axle.n_modes:
        fb1 = float(model.parts.vehicle.modal.omega[0, 0] / (2 * np.pi))
    notes = preset_notes(spec)
    if from_start:
        notes.append(f"unstable already at the lowest speed {speeds[0] * 3.6:.0f} km/h: lower the first speed")
    bending = []
    if report:
        bending = bending_in_contact(spec, None, bending_track, parts=base, rail=rail)
    return LinearResult(speeds, least, least_any, all_modes, crit, from_start, fb1, notes, track, bending,
                        bending_track, float(spec.solver.speed))


# --- the track reduced to its receptance at the contact ------------------------------------------
TRACKS = ("rigid", "receptance")
RECEPTANCE_GRID = np.geomspace(0.1, 1000.0, 321)  # [Hz] where the rail's point receptance is tabulated
BAY = ((0.0, 0.25), (0.25, 0.5), (0.5, 0.25))  # (fraction of the sleeper spacing, weight): trapezoid over the half bay
RAIL_DIRECTIONS = ("vertical", "lateral")  # rail coordinates under each wheel: z (down +), y of the head top (right +)
POLE_TOL = 1e-6  # relative change of the eigenvalue that ends the frequency iteration
POLE_ITERATIONS = 30
LOW_FREQUENCY = 20.0  # [Hz] modes below this see the rail at the hunting frequency's receptance (|alpha| within 7 %)


def check_track(track: str, name: str = "track") -> str:
    if track not in TRACKS:
        raise ValueError(f"{name} = {track!r}: allowed {', '.join(repr(t) for t in TRACKS)}")
    return track


@dataclass
class RailReceptance:
    """The rail's point receptance at the contact [m/N] on a frequency grid, averaged over the sleeper bay:
    vertical (force and deflection down) and lateral at the head top (force and displacement to the right,
    the rail roll times the head height included). From :func:`flexrail.track.receptance` with the
    quasi-static residual of the truncated modes (``residual="static"``: what a run adds in series)."""

    frequency: np.ndarray  # (nf,) [Hz]
    vertical: np.ndarray  # (nf,) complex
    lateral: np.ndarray  # (nf,) complex

    def at(self, f: float) -> np.ndarray:
        """(vertical, lateral) receptance at f [Hz], interpolated (real and imaginary parts on log f)."""
        f = float(f)
        if not self.frequency[0] <= f <= self.frequency[-1]:
            raise ValueError(f"frequency {f:g} Hz is outside the tabulated receptance "
                             f"({self.frequency[0]:g}-{self.frequency[-1]:g} Hz)")
        x, lf = np.log(self.frequency), np.log(f)
        return np.array([np.interp(lf, x, a.real) + 1j * np.interp(lf, x, a.imag) for a in (self.vertical, self.lateral)])

    def impedance(self, f: float) -> tuple[np.ndarray, np.ndarray]:
        """(k, c) per rail direction: the spring and damper whose dynamic stiffness k + i omega c equals
        1 / receptance at f (the rail under a wheel as a massless Kelvin element fitted at that frequency)."""
        z = 1.0 / self.at(f)
        return z.real, z.imag / (2 * np.pi * f)


def rail_receptance(spec, frequencies=RECEPTANCE_GRID) -> RailReceptance:
    """The bay-averaged point receptance of the left rail of ``spec.track`` (the right one is its mirror
    image: equal receptances in these sign conventions), through the public track functions."""
    from flexrail.track import build_track, receptance

    model = build_track(spec.track)
    freq = np.asarray(frequencies, dtype=float)
    spacing = 2.0 * receptance(model, freq[:1], position="midspan").position
    vert, lat = np.zeros(freq.size, complex), np.zeros(freq.size, complex)
    for frac, w in BAY:
        r = receptance(model, freq, position=frac * spacing, residual="static")
        vert += w * r.vertical
        lat += w * r.lateral
    if not (np.all(np.isfinite(vert)) and np.all(np.isfinite(lat))):
        raise ValueError("the track's point receptance is not finite on the grid")
    return RailReceptance(freq, vert, lat)


@dataclass
class RailCoupling:
    """Derivatives of the linearised contact with the rail free under each wheel (w = 2 j + side,
    rail coordinates u = (z_w, y_w) in RAIL_DIRECTIONS order, 16 in all):

    F_c = Dq q + Dv q' + Du u + Dw u'    (generalised force on the vehicle, beyond the rigid-rail K_c, C_c)
    f_r = Eq q + Ev q' + Eu u + Ew u'    (force on the rails: minus the wheels' F_z, F_y)."""

    Du: np.ndarray  # (n, 16)
    Dw: np.ndarray
    Eq: np.ndarray  # (16, n)
    Ev: np.ndarray
    Eu: np.ndarray  # (16, 16)
    Ew: np.ndarray


def rail_coupling(parts: LinearParts, xv, vv) -> RailCoupling:
    """Central differences of the same force law (steady creep) in the rail's state at the contact:
    its vertical deflection and lateral head displacement and their rates (RK_Z, RK_Y, RK_VZ, RK_VY)."""
    from flexrail.solver.wheel_rail import R_FY, R_FZ, RK_VY, RK_VZ, RK_Y, RK_Z

    n = xv.size
    nr = 2 * 8
    out = RailCoupling(np.zeros((n, nr)), np.zeros((n, nr)), np.zeros((nr, n)), np.zeros((nr, n)),
                       np.zeros((nr, nr)), np.zeros((nr, nr)))

    def rail_force(res):
        return -res[[R_FZ, R_FY]]

    for j in range(4):  # the rail forces by the vehicle coordinates
        for i in wheelset_columns(parts.vehicle.n_modes, j):
            for mat, h, pos in ((out.Eq, STEP_X, True), (out.Ev, STEP_V, False)):
                base = xv if pos else vv
                up, dn = base.copy(), base.copy()
                up[i] += h
                dn[i] -= h
                for side in range(2):
                    w = 2 * j + side
                    if pos:
                        fp, fm = wheel_result(parts, up, vv, j, side), wheel_result(parts, dn, vv, j, side)
                    else:
                        fp, fm = wheel_result(parts, xv, up, j, side), wheel_result(parts, xv, dn, j, side)
                    mat[2 * w:2 * w + 2, i] = (rail_force(fp) - rail_force(fm)) / (2.0 * h)
    for j in range(4):  # both forces by the rail's state
        for side in range(2):
            w = 2 * j + side
            lm = parts.load_map[w]
            for d, (kx, kv) in enumerate(((RK_Z, RK_VZ), (RK_Y, RK_VY))):
                for dmat, emat, k, h in ((out.Du, out.Eu, kx, STEP_X), (out.Dw, out.Ew, kv, STEP_V)):
                    up, dn = np.zeros(6), np.zeros(6)
                    up[k], dn[k] = h, -h
                    fp, fm = wheel_result(parts, xv, vv, j, side, up), wheel_result(parts, xv, vv, j, side, dn)
                    dmat[:, 2 * w + d] = lm @ (fp[:6] - fm[:6]) / (2.0 * h)
                    emat[2 * w:2 * w + 2, 2 * w + d] = (rail_force(fp) - rail_force(fm)) / (2.0 * h)
    return out


@dataclass
class LinearModel:
    """The linearised vehicle at one speed: its matrices, and with ``track="receptance"`` the rail coupling,
    so that the state matrix can be formed with the rail's receptance taken at any frequency."""

    parts: LinearParts
    K: np.ndarray  # suspension + rigid-rail contact stiffness (n, n)
    C: np.ndarray
    dampers: Any
    coupling: RailCoupling | None = None
    rail: RailReceptance | None = None

    def matrix(self, frequency: float | None = None) -> np.ndarray:
        """The first-order state matrix: (q, q', e) on the rigid track; (q, q', u, e) with the rail under
        each wheel as a massless Kelvin element k_r u + c_r u' = f_r fitted to the receptance at
        ``frequency`` [Hz]: then u' = P (Eq q + Ev q' + (Eu - K_r) u), P = (C_r - Ew)^-1, and
        M q'' = ... + Du u + Dw u'."""
        mass = self.parts.vehicle.mass
        a = state_matrix(mass, self.K, self.C, self.dampers)
        if self.coupling is None:
            return a
        if frequency is None or not frequency > 0:
            raise ValueError(f"frequency = {frequency!r}: the receptance model needs the frequency [Hz] of the mode")
        cp = self.coupling
        n = mass.size
        nr = cp.Eu.shape[0]
        k, c = self.rail.impedance(frequency)
        kr, cr = np.diag(np.tile(k, nr // 2)), np.diag(np.tile(c, nr // 2))
        P = np.linalg.inv(cr - cp.Ew)
        uq, uv, uu = P @ cp.Eq, P @ cp.Ev, P @ (cp.Eu - kr)
        nd = a.shape[0] - 2 * n
        m = 2 * n + nr + nd
        out = np.zeros((m, m))
        keep = np.r_[0:2 * n, 2 * n + nr:m]  # rows / columns of (q, q', e)
        out[np.ix_(keep, keep)] = a
        minv = (1.0 / mass)[:, None]
        out[2 * n:2 * n + nr, :n], out[2 * n:2 * n + nr, n:2 * n], out[2 * n:2 * n + nr, 2 * n:2 * n + nr] = uq, uv, uu
        # M q'' += Du u + Dw u'
        out[n:2 * n, :n] += minv * (cp.Dw @ uq)
        out[n:2 * n, n:2 * n] += minv * (cp.Dw @ uv)
        out[n:2 * n, 2 * n:2 * n + nr] += minv * (cp.Du + cp.Dw @ uu)
        return out

    def modes(self, frequency: float | None = None) -> list[Mode]:
        return describe_modes(self.matrix(frequency), self.parts.vehicle.mass, self.parts.names)


def linear_model(spec, parts: LinearParts | None = None, speed: float | None = None, track: str = "rigid",
                 rail: RailReceptance | None = None) -> LinearModel:
    """The :class:`LinearModel` of ``spec`` at ``speed`` [m/s] (default: its own) on the rigid track or
    with the rail reduced to its receptance at the contact (``rail``: a tabulated one, else built)."""
    check_track(track)
    parts = model_parts(spec) if parts is None else parts
    parts = parts.at_speed(spec.solver.speed if speed is None else speed)
    xv, vv = static_equilibrium(parts)
    kc, cc = contact_jacobians(parts, xv, vv)
    veh = parts.vehicle
    model = LinearModel(parts, veh.stiffness + kc, veh.damping + cc, yaw_damper_linear(parts))
    if track == "receptance":
        model.coupling = rail_coupling(parts, xv, vv)
        model.rail = rail if rail is not None else rail_receptance(spec)
    return model


def mac(a: np.ndarray, b: np.ndarray, mass: np.ndarray) -> float:
    """Mass-weighted modal assurance criterion of two complex mode shapes (1: the same shape)."""
    ab = np.vdot(a, mass * b)
    return float(abs(ab) ** 2 / (np.vdot(a, mass * a).real * np.vdot(b, mass * b).real))


def follow_pole(model: LinearModel, start: Mode, window: float = 0.3) -> tuple[Mode, int]:
    """The pole of ``model`` that continues ``start`` with the rail's receptance taken at the pole's own
    frequency: solve at f, take the mode of largest MAC with the previous shape within f (1 +- window),
    repeat until the eigenvalue moves by less than POLE_TOL (a nonlinear eigenvalue problem solved by
    fixed-point iteration on the frequency). Returns (mode, iterations)."""
    from flexrail.errors import SimulationDiverged

    mass = model.parts.vehicle.mass
    cur = start
    for it in range(1, POLE_ITERATIONS + 1):
        cands = [m for m in model.modes(cur.frequency_hz) if abs(m.frequency_hz - cur.frequency_hz) <= window * cur.frequency_hz]
        if not cands:
            raise SimulationDiverged(f"linear stability: lost the pole at {cur.frequency_hz:.3f} Hz in the frequency iteration")
        nxt = max(cands, key=lambda m: mac(m.shape, cur.shape, mass))
        done = abs(nxt.eigenvalue - cur.eigenvalue) <= POLE_TOL * abs(cur.eigenvalue)
        cur = nxt
        if done and it > 1:
            return cur, it
    raise SimulationDiverged(f"linear stability: the frequency iteration of the pole at {cur.frequency_hz:.3f} Hz did "
                             f"not settle in {POLE_ITERATIONS} iterations")


def bending_in_contact(spec, speed: float | None = None, track: str = "receptance", span: float = 0.5,
                       parts: LinearParts | None = None, rail: RailReceptance | None = None) -> list[Mode]:
    """The poles near fb1 (within fb1 (1 +- span)) dominated by bending coordinates, at ``speed`` [m/s]
    (default: the spec's), on the rigid track or with the rail's receptance in series at each pole's own
    frequency (:func:`follow_pole`, started from the rigid-track poles). Sorted by frequency."""
    check_track(track)
    if not spec.axle.n_modes:
        return []
    model = linear_model(spec, parts, speed, track, rail)
    fb = float(model.parts.vehicle.modal.omega[0, 0] / (2 * np.pi))
    rigid = LinearModel(model.parts, model.K, model.C, model.dampers).modes()
    start = [m for m in rigid if m.rigid_fraction < RIGID_FRACTION and abs(m.frequency_hz - fb) <= span * fb]
    if track == "rigid":
        return sorted(start, key=lambda m: m.frequency_hz)
    out = []
    for m in start:
        pole, _ = follow_pole(model, m)
        if pole.rigid_fraction < RIGID_FRACTION and not any(abs(pole.eigenvalue - o.eigenvalue) <= 1e-6 * abs(o.eigenvalue) for o in out):
            out.append(pole)
    return sorted(out, key=lambda m: m.frequency_hz)


def hunting_modes(model: LinearModel, iterations: int = 6) -> list[Mode]:
    """All modes of ``model``; with the receptance model, with the rail taken at the frequency of the
    least-damped lateral vehicle mode below LOW_FREQUENCY (iterated until that frequency settles to 1e-4)."""
    if model.coupling is None:
        return model.modes()
    f = None
    modes = LinearModel(model.parts, model.K, model.C, model.dampers).modes()
    for _ in range(iterations):
        vm = [m for m in modes if m.rigid_fraction >= RIGID_FRACTION and m.lateral_fraction >= 0.5
              and m.frequency_hz <= LOW_FREQUENCY] or [m for m in modes if m.frequency_hz <= LOW_FREQUENCY]
        f_new = max(min(vm, key=lambda m: m.damping_ratio).frequency_hz, model.rail.frequency[0])
        if f is not None and abs(f_new - f) <= 1e-4 * f:
            break
        f = f_new
        modes = model.modes(f)
    return modes


# --- a single wheelset (validation against the closed forms) -------------------------------------
def single_wheelset_system(spec, ky: float = 0.0, kpsi: float = 0.0) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """(A, mass, names) of wheelset 1 of ``spec`` alone on the rigid track, carrying its static load
    2 P0, with its lateral and yaw DOFs tied to a fixed frame by springs ky [N/m] and kpsi [N m/rad].

    Its five rigid DOFs (y, z, roll, yaw, spin) with the contact Jacobians of the full
    linearisation (rigid wheelset: the spec must have axle.n_modes = 0); no suspension, no gyroscopic term.
    """
    if spec.axle.n_modes:
        raise ValueError("single_wheelset_system needs a rigid wheelset (axle.n_modes = 0)")
    parts = model_parts(spec)
    veh = parts.vehicle
    n = veh.mass.size
    b = 15
    idx = np.arange(b, b + 5)
    xv, vv = np.zeros(n), np.zeros(n)
    from scipy.optimize import root

    from flexrail.solver.wheel_rail import NRES, R_RADIUS, R_XIX

    f0 = np.zeros(n)
    f0[b + 1] = 2 * veh.static_wheel_load
    res = np.zeros((8, NRES))

    def residual(u):
        xv[[b + 1]] = u
        return [(f0 + contact_force(parts, xv, vv, (0,)))[b + 1]]

    for _ in range(3):
        xv[b + 1] = root(residual, [xv[b + 1] or 1e-4]).x[0]
        contact_force(parts, xv, vv, (0,), results=res)
        r = 0.5 * (res[0, R_RADIUS] + res[1, R_RADIUS])
        vv[b + 4] += 0.5 * (res[0, R_XIX] + res[1, R_XIX]) * spec.solver.speed / r
    kc, cc = contact_jacobians(parts, xv, vv, (0,))
    K = kc[np.ix_(idx, idx)].copy()
    C = cc[np.ix_(idx, idx)].copy()
    K[0, 0] += ky
    K[3, 3] += kpsi
    mass = veh.mass[idx]
    return state_matrix(mass, K, C), mass, [parts.names[i] for i in idx]


def wickens_two_dof(m, inertia, f11, f22, b0, r0, conicity, ky, kpsi, speed) -> np.ndarray:
    """A of Wickens' two-DOF wheelset (y, psi) with linear creep, springs ky, kpsi to a fixed frame:

        m y'' + 2 f22 (y'/v - psi) + ky y = 0,   I psi'' + 2 f11 b0 (b0 psi'/v + lambda y / r0) + kpsi psi = 0.
    """
    K = np.array([[ky, -2 * f22], [2 * f11 * b0 * conicity / r0, kpsi]])
    C = np.array([[2 * f22 / speed, 0.0], [0.0, 2 * f11 * b0 ** 2 / speed]])
    return state_matrix(np.array([m, inertia]), K, C)


def wickens_critical_speed(m, inertia, f11, f22, b0, r0, conicity, ky, kpsi) -> float:
    """Closed form of the critical speed of Wickens' two-DOF wheelset (Routh-Hurwitz boundary of
    :func:`wickens_two_dof`; docs/theory/stability.md):

        v_c^2 = A B / (A^2 lambda / (b0 r0) - (m kpsi - I ky)^2),
        A = 2 (m f11 b0^2 + I f22),   B = 2 (f22 kpsi + f11 b0^2 ky).
    """
    A = 2 * (m * f11 * b0 ** 2 + inertia * f22)
    B = 2 * (f22 * kpsi + f11 * b0 ** 2 * ky)
    den = A ** 2 * conicity / (b0 * r0) - (m * kpsi - inertia * ky) ** 2
    return float(np.sqrt(A * B / den)) if den > 0 else float("inf")


def kinematic_wavelength(r0: float, b0: float, conicity: float) -> float:
    """Klingel's wavelength lambda_kin = 2 pi sqrt(r0 b0 / lambda_e) [m]."""
    return float(2 * np.pi * np.sqrt(r0 * b0 / conicity))


def contact_constants(spec) -> dict:
    """Local conicity (d delta_r / dy / 2 at y = 0, from the contact table), Kalker's f11, f22 at P0
    and the contact semi-axes of the centred wheelset: the inputs of the closed forms."""
    from flexrail.contact.geometry import F_CURV_A, F_CURV_B, F_RADIUS
    from flexrail.contact.hertz import hertz_semi_axes
    from flexrail.contact.kalker import kalker_coefficients
    from flexrail.contact.table import wheel_contact
    from flexrail.vehicle.model import static_wheel_load

    parts = model_parts(spec)
    h = 2e-4
    geo = np.zeros((2, 11))

    def radius(side, dy):
        wheel_contact(parts.table, side, dy, 0.0, 0.0, geo)
        return float(geo[0, F_RADIUS])

    # delta_r = r_right - r_left for a wheelset displaced to the right by y (both wheels move by y)
    dr = lambda y: radius(1, y) - radius(0, y)
    conicity = abs(dr(h) - dr(-h)) / (2 * h) / 2
    wheel_contact(parts.table, 0, 0.0, 0.0, 0.0, geo)
    c = spec.contact
    p0 = static_wheel_load(spec)
    a, b = hertz_semi_axes(geo[0, F_CURV_A], geo[0, F_CURV_B], p0, c.young_modulus, c.poisson_ratio)
    kal = np.zeros(4)
    kalker_coefficients(a / b, c.poisson_ratio, kal)
    gab = c.shear_modulus * a * b
    return {"conicity": conicity, "f11": gab * kal[0], "f22": gab * kal[1], "f23": gab * kal[2] * np.sqrt(a * b),
            "a": a, "b": b, "P0": p0, "r0": parts.vehicle.wheel_radius, "b0": parts.vehicle.half_gauge_contact,
            "mass": spec.vehicle.wheelset.mass, "yaw_inertia": spec.vehicle.wheelset.yaw_inertia}


def critical_speed_of(system, lo: float, hi: float, tol: float = 1e-4) -> float | None:
    """Bisect the speed where the largest real part of ``system(v)``'s eigenvalues crosses zero."""
    def growth(v):
        lam = np.linalg.eigvals(system(v))
        lam = lam[np.abs(lam) > ZERO_EIGENVALUE]
        return float(np.max(lam.real))

    if growth(lo) > 0 or growth(hi) < 0:
        return None
    while hi - lo > tol * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if growth(mid) < 0 else (lo, mid)
    return 0.5 * (lo + hi)
