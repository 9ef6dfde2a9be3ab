"""Stability bound of the explicit step, estimated from the model before the run.

Every stiff coupling that the step integrates explicitly is checked, each wheel on its linearised
Hertz spring k_H = 1.5 P0^(1/3) / G and on the series spring k_s of its lateral creep force
(contact patch and residual rail flexibility, flexrail.solver.wheel_rail):

* the track: the spectral radius of Zhai's amplification matrices of the (non-proportionally
  damped) track at the step, scaled by the rise of the highest frequency that the contact springs
  (vertical k_H, lateral k_s at the head) cause (Lanczos on the kernel) -- exact for the track,
  see flexrail.track.stability;
* the vehicle: the largest eigenvalue of M^-1 (K + K_H) of the vehicle with each wheel on a fixed
  Hertz spring, with the undamped bound omega dt <= 2;
* the lateral creep force's Maxwell element on the rail head: its force is advanced from the
  predicted velocity by backward Euler, F_{n+1} = E F_n - (1 - E) c u_{n+1}, E = (tau/dt)/(1 + tau/dt); the spectral radius of Zhai's step
  for one rail's lateral/torsion modes tied to a fixed wheel by that element
  (:func:`maxwell_head_radius`, exact for the free rail beams) must be <= 1;
* the creep damping left explicit on the wheel side: c mu_w dt <= 1 (Zhai's velocity update is
  Adams-Bashforth 2, whose real stability interval is [-1, 0]) for the longitudinal force
  (c = f11 / v) and for the direct part (f22 / v) / (1 + tau/dt) of the relaxed lateral force,
  with mu_w the wheel's mobility at the contact (rigid DOFs and bending modes).

The run is refused when either part is unstable at the requested step. The track part and the
rail head's radius cost about 0.5 s together; both are pure functions of the track spec, the
contact springs and the step, cached in the process and on disk (flexrail.cache, kind ``step``).
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from threadpoolctl import threadpool_limits

from flexrail.contact.geometry import F_CURV_A, F_CURV_B, F_RHO_Y, F_RHO_Z, NFIELDS
from flexrail.contact.hertz import hertz_constant_zhai, hertz_semi_axes
from flexrail.contact.kalker import kalker_coefficients
from flexrail.contact.table import wheel_contact
from flexrail.solver.reference import wheel_load_map
from flexrail.vehicle.layout import VehicleLayout
from flexrail.errors import ConfigError
from flexrail.solver.integrators import stability_limit
from flexrail.track import critical_omega_dt, highest_frequency_with_contact
from flexrail.track.stability import amplification_radius


class StabilityBound(NamedTuple):
    omega_max: float  # [rad/s]
    dt_max: float  # [s]
    source: str  # which part sets the bound


def hertz_stiffness(sim) -> float:
    """Linearised Hertz stiffness at the static wheel load [N/m] (worn-tread G; the stiffer choice)."""
    p0 = sim.vehicle.static_wheel_load
    G = hertz_constant_zhai(sim.vehicle.wheel_radius, 1)
    return 1.5 * p0 ** (1.0 / 3.0) / G


class ContactCoupling(NamedTuple):
    """Linearised wheel-rail coupling of a centred wheel at the static load."""

    hertz: float  # k_H [N/m]
    lateral: float  # k_s: series spring of the lateral creep force, patch and stiffest residual [N/m]
    patch: float  # k_t = 3 pi b G C22 / 8 [N/m]
    c_lateral: float  # f22 / v [N s/m]
    c_longitudinal: float  # f11 / v [N s/m]
    mobility_lateral: float  # wheel-side mobility to a lateral contact force [1/kg]
    mobility_longitudinal: float  # ... to a longitudinal one [1/kg]


def contact_coupling(sim) -> ContactCoupling:
    """The couplings of the centred left wheel of wheelset 1 (all wheels are alike at rest)."""
    spec, veh = sim.spec, sim.vehicle
    geo = np.zeros((2, NFIELDS))
    wheel_contact(sim.table, 0, 0.0, 0.0, 0.0, geo)
    c = spec.contact
    p0 = veh.static_wheel_load
    a, b = hertz_semi_axes(geo[0, F_CURV_A], geo[0, F_CURV_B], p0, c.young_modulus, c.poisson_ratio)
    kal = np.zeros(4)
    kalker_coefficients(a / b, c.poisson_ratio, kal)
    g_ab = c.shear_modulus * a * b
    patch = 0.375 * np.pi * b * c.shear_modulus * kal[1]
    lateral = 1.0 / (1.0 / patch + float(sim.track.residual[1] + sim.track.h_head**2 * sim.track.residual[2]))
    v = spec.solver.speed
    g = wheel_load_map(veh, 0, 0)
    ry, rz = geo[0, F_RHO_Y], geo[0, F_RHO_Z]
    # unit lateral force at the contact (moment about the wheel centre rho x F) and unit longitudinal
    lat = g @ np.array([0.0, 1.0, 0.0, -rz, 0.0, 0.0])
    lon = g @ np.array([1.0, 0.0, 0.0, 0.0, rz, -ry])
    inv_m = 1.0 / veh.mass
    return ContactCoupling(hertz_stiffness(sim), lateral, patch, g_ab * kal[1] / v, g_ab * kal[0] / v,
                           float(lat @ (inv_m * lat)), float(lon @ (inv_m * lon)))


def check_creep_damping(sim, coupling: ContactCoupling, dt: float) -> float:
    """Largest c mu_w dt of the creep damping left explicit on the wheel side (must be <= 1)."""
    tau = coupling.c_lateral / coupling.lateral
    direct = coupling.c_lateral / (1.0 + tau / dt)  # backward Euler of the series spring
    return max(direct * coupling.mobility_lateral, coupling.c_longitudinal * coupling.mobility_longitudinal) * dt


def _head_modes(track) -> tuple[np.ndarray, np.ndarray]:
    """(omega (N,) [rad/s], g (N,)): one rail's lateral-bending and torsion modes that move the top of
    the head at a point, and their head lateral value there (shape, or h_head times the torsion
    shape). On the ring every degenerate cos/sin pair couples to a point through one combination,
    so the modes of the point x = 0 (the cos modes) stand for every position."""
    om, g = [], []
    for b, lever in ((1, 1.0), (2, track.h_head)):
        n = track.beam_n[b]
        om.append(np.sqrt(track.omega2[b, : n + 1]))
        g.append(lever * track.shape[b, : n + 1])
    return np.concatenate(om), np.concatenate(g)


class _TrackChecked(NamedTuple):
    """:func:`_track_check`'s result as stored in the set-up cache."""

    stable: bool
    omega: float
    bound: float


class _Radius(NamedTuple):
    """:func:`_maxwell_head_radius`'s result as stored in the set-up cache."""

    radius: float


def _on_disk(name: str, cls, build, *inputs):
    """``build()`` (a ``cls``) through the set-up cache, keyed by ``name``, the inputs and the sources of
    the track, solver and configuration code."""
    from flexrail import cache

    key = cache.entry_key("step", ("track", "solver", "config"), name, *map(repr, inputs))
    return cache.cached("step", key, cls, build)


@lru_cache(maxsize=16)
def _maxwell_head_radius(track_json: str, k_s: float, c: float, dt: float) -> float:
    def build() -> _Radius:
        from flexrail.solver.build import _track

        omega, g = _head_modes(_track(track_json))
        return _Radius(maxwell_head_radius(omega, g, k_s, c, dt))

    return _on_disk("maxwell_head_radius", _Radius, build, track_json, k_s, c, dt).radius


def maxwell_head_radius(omega: np.ndarray, g: np.ndarray, k_s: float, c: float, dt: float) -> float:
    """Spectral radius of Zhai's step for the rail head's modes (unit modal mass, free-beam
    frequencies ``omega``, head values ``g``) tied to a fixed wheel by the lateral creep force's
    Maxwell element (series spring k_s, creep damping c, tau = c / k_s) whose force is advanced by
    backward Euler from the predicted velocity: F_{n+1} = E F_n - (1 - E) c g.v_{n+1}, E = (tau/dt) /
    (1 + tau/dt)
    (flexrail.solver.wheel_rail). State (x, v, a, a_prev, F); the pads are left out (their
    stiffness adds < 1 % to the head's top frequencies). About 0.5 s for the default basis."""
    n = omega.size
    eye, zero, col = np.eye(n), np.zeros((n, n)), np.zeros((n, 1))
    e = (c / k_s / dt) / (1.0 + c / k_s / dt)  # backward Euler of the Maxwell element, E = (tau/dt) / (1 + tau/dt)
    x_row = np.hstack([eye, dt * eye, dt * dt * eye, -0.5 * dt * dt * eye, col])
    v_row = np.hstack([zero, eye, 1.5 * dt * eye, -0.5 * dt * eye, col])
    f_row = -(1.0 - e) * c * (g @ v_row)
    f_row[-1] += e
    a_row = -(omega ** 2)[:, None] * x_row + g[:, None] * f_row[None, :]
    p_row = np.hstack([zero, zero, eye, zero, col])
    amp = np.vstack([x_row, v_row, a_row, p_row, f_row[None, :]])
    with threadpool_limits(limits=1):
        return float(np.max(np.abs(np.linalg.eigvals(amp))))


def head_mobility(track) -> float:
    """Point mobility of the top of one rail's head to a lateral force [1/kg]: lateral bending of
    the shear centre plus h_head^2 times torsion (sum of the squared mass-normalised modes)."""
    return float(np.sum(_head_modes(track)[1] ** 2))


def lateral_creep_bound(sim, coupling: ContactCoupling, dt: float) -> tuple[bool, float]:
    """(stable at dt, bound): the bound is bisected to 2 % when dt is refused, else dt itself."""
    track_json = sim.spec.track.modal_json()

    def ok(h):
        return _maxwell_head_radius(track_json, float(coupling.lateral), float(coupling.c_lateral), h) <= 1.0 + 1e-9

    if ok(dt):
        return True, dt
    lo, hi = 0.5 * dt, dt
    while not ok(lo):
        lo, hi = 0.5 * lo, lo
    while hi - lo > 0.02 * hi:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return False, lo


def vehicle_omega_max(sim, k_h: float) -> float:
    """Highest circular frequency of the vehicle with every wheel on a fixed Hertz spring."""
    veh = sim.vehicle
    K = veh.stiffness.copy()
    n = veh.n_modes
    b0 = veh.half_gauge_contact
    for j in range(4):
        zb = VehicleLayout.wheelset_dof(j, 0)
        m0 = VehicleLayout(n).mode_dof(j, 0, 0)
        for side, sigma in ((0, -1.0), (1, 1.0)):
            jac = np.zeros(K.shape[0])
            jac[zb + 1], jac[zb + 2] = 1.0, sigma * b0
            for i in range(n):
                jac[m0 + i] = veh.modal.seat_shape[0, side, i]
            K += k_h * np.outer(jac, jac)
    minv = 1.0 / np.sqrt(veh.mass)
    return float(np.sqrt(np.max(np.linalg.eigvalsh(minv[:, None] * K * minv[None, :]))))


@lru_cache(maxsize=16)
def _track_check(track_json: str, wheelset_x: tuple, k_h: float, k_s: float, dt: float) -> tuple[bool, float, float]:
    """(stable, omega with contact, estimated dt bound) of the track at step dt with the contact springs."""
    def build() -> _TrackChecked:
        return _TrackChecked(*_track_check_built(track_json, wheelset_x, k_h, k_s, dt))

    return tuple(_on_disk("track_check", _TrackChecked, build, track_json, wheelset_x, k_h, k_s, dt))


def _track_check_built(track_json: str, wheelset_x: tuple, k_h: float, k_s: float, dt: float) -> tuple[bool, float, float]:
    """:func:`_track_check` computed.

    The contact springs raise the highest frequency from omega_max to omega_c (Lanczos on the
    kernel); the track is then checked at the equivalent step dt * omega_c / omega_max by the
    spectral radius of Zhai's amplification matrices (exact for the non-proportionally damped
    track, flexrail.track.stability.amplification_radius).
    """
    from flexrail.solver.build import _track

    model = _track(track_json)
    x = -(wheelset_x[0] - np.array(wheelset_x))
    wx, wr = np.repeat(x, 2), np.tile(np.array([0, 1], np.int64), 4)
    with threadpool_limits(limits=1):  # many small eigenproblems: threads only add overhead
        omega = max(highest_frequency_with_contact(model, k_h, wx, wr, k_s), model.omega_max)
        scale = omega / model.omega_max
        stable = amplification_radius(model, dt * scale) <= 1.0 + 1e-9
        estimate = critical_omega_dt(model.zeta_top) / omega
        if stable:
            return True, omega, max(estimate, dt)
        lo, hi = 0.5 * min(estimate, dt), min(estimate, dt)  # refused: bisect the bound for the message
        if amplification_radius(model, hi * scale) <= 1.0 + 1e-9:
            return False, omega, hi
        while hi - lo > 0.01 * lo:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if amplification_radius(model, mid * scale) <= 1.0 + 1e-9 else (lo, mid)
    return False, omega, lo


# The track check linearises each contact (Hertz spring, lateral creep as its series spring) and is
# exact for that linear model (its spectral-radius bound); held against real runs with the left-out rail
# modes coupled at the pads (tests/coupled/test_rail_velocity.py), it is optimistic at the lateral basis'
# edge: at dt = 1e-4 s the 2.3 kHz basis (radius bound 1.03e-4 s) settles on a 4 kN lateral-force limit
# cycle and 2.2 kHz (1.07e-4 s) grows, while 2.1 kHz (1.11e-4 s) is stable. The track must therefore be
# stable at a step this much larger than the one requested (the default, 1.14e-4 s, passes).
TRACK_MARGIN = 1.08


def check_time_step(sim) -> StabilityBound:
    """Refuse a time step above the stability bound, with a clear message."""
    coupling = contact_coupling(sim)
    k_h = coupling.hertz
    dt = sim.spec.solver.time_step
    stable, w_track, dt_track = _track_check(sim.spec.track.modal_json(), tuple(sim.vehicle.wheelset_x), k_h,
                                             coupling.lateral, dt * TRACK_MARGIN)
    dt_track /= TRACK_MARGIN
    w_veh = vehicle_omega_max(sim, k_h)
    dt_veh = stability_limit(w_veh)
    # the radius check at dt decides; when refused, the bound in the message is bisected (1 %)
    dt_track = dt_track if stable else min(dt_track, 0.999 * dt)
    if dt_track <= dt_veh:
        dt_max, omega, source = dt_track, w_track, "track with Hertz springs"
    else:
        dt_max, omega, source = dt_veh, w_veh, "vehicle on Hertz springs"
    if dt > dt_max:
        raise ConfigError(
            f"solver.time_step = {dt:g} s is above the stability bound {dt_max:.3g} s of this model "
            f"(omega_max = {omega:.4g} rad/s = {omega / 2 / np.pi:.4g} Hz, set by the {source}); "
            f"use solver.time_step <= {dt_max:.3g} s, or lower track.cutoff_frequency / cutoff_frequency_lateral")
    stable_creep, dt_creep = lateral_creep_bound(sim, coupling, dt)
    if not stable_creep:
        raise ConfigError(
            f"solver.time_step = {dt:g} s is above the stability bound {dt_creep:.3g} s of the lateral creep "
            f"force on the rail head (series contact spring {coupling.lateral:.3g} N/m on the head's point "
            f"mobility {head_mobility(sim.track):.3g} 1/kg with the lateral/torsion rail modes up to "
            f"{sim.spec.track.cutoff_frequency_lateral:g} Hz); use solver.time_step <= {dt_creep:.3g} s, or lower "
            "track.cutoff_frequency_lateral")
    creep = check_creep_damping(sim, coupling, dt)
    if creep > 1.0:
        raise ConfigError(
            f"solver.time_step = {dt:g} s: the explicit creep damping on the wheelset, c mu dt = {creep:.3g}, "
            f"exceeds 1 (longitudinal f11/v = {coupling.c_longitudinal:.3g} N s/m on a wheel mobility of "
            f"{coupling.mobility_longitudinal:.3g} 1/kg); use solver.time_step <= {dt / creep:.3g} s")
    return StabilityBound(omega, dt_max, source)
