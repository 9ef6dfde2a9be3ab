"""Build every immutable part of a coupled run from a spec (the Model of the build-once, step-many pipeline)."""

from __future__ import annotations

import logging
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from threadpoolctl import threadpool_limits

from flexrail import cache
from flexrail.config.contact import ContactSpec
from flexrail.config.root import FlexrailSpec
from flexrail.config.track import TrackSpec
from flexrail.curve.geometry import layout_of
from flexrail.curve.kernel import build_curve_model
from flexrail.contact.creep import CREEP_MODELS
from flexrail.contact.table import ContactTable, build_contact_table
from flexrail.errors import ConfigError
from flexrail.excitation.defects import wheel_defect_arrays
from flexrail.excitation.rails import rail_irregularity_arrays
from flexrail.results.dataset import check_channels
from flexrail.results.store import kept_row_count
from flexrail.solver.state import Excitation, KernelVehicle, Model, kernel_vehicle
from flexrail.solver.wheel_rail import NORMAL_HERTZ, NORMAL_ZHAI_CONICAL, NORMAL_ZHAI_WORN, ContactParams
from flexrail.track import build_track
from flexrail.track.model import TrackModel
from flexrail.vehicle.layout import VehicleLayout
from flexrail.vehicle.model import VehicleModel, build_vehicle
from flexrail.vehicle.yaw_damper import YawDampers, build_yaw_dampers

START_MARGIN = 5.0  # [m] rear wheelset starts this far into the irregularity record
log = logging.getLogger("flexrail")

# [m] Least clear track between the car's last and first wheelsets around the ring for which the ring is not
# flagged: the wheel-rail forces on the random track then differ from a 120 m ring's by at most 0.1 % of their
# range (docs/validation/track.md, the ring around the car, the default basis and step: 45 N of 41 kN at a
# 27.5 m gap, 282 N at 17.9 m, 1.3 kN at 10.7 m, 11.5 kN at 1.1 m).
RING_GAP_MIN = 25.0
FADE_IN = 10.0  # [m] the irregularity is faded in over this length ahead of the front wheelset
NORMAL_CODES = {"zhai_conical": NORMAL_ZHAI_CONICAL, "zhai_worn": NORMAL_ZHAI_WORN, "hertz": NORMAL_HERTZ}
CREEP_CODES = CREEP_MODELS  # she, kalker_linear, fastsim, polach


class Simulation(NamedTuple):
    """Everything that does not change during a run."""

    spec: FlexrailSpec
    vehicle: VehicleModel
    kvehicle: KernelVehicle
    yaw_dampers: YawDampers
    track: TrackModel
    table: ContactTable
    cp: ContactParams  # contact laws' parameters
    irr_x0: float  # [m]
    irr_dx: float  # [m]
    irr_z: np.ndarray  # (8, n) rail irregularity rows (flexrail.excitation.rails)
    wdef_active: bool
    wdef_table: np.ndarray
    wdef_dtheta: float
    x_start: float  # [m] track position of the front wheelset at t = 0
    n_steps: int
    model: Model  # what the kernel reads (flexrail.solver.state)


def contact_parameters(spec: FlexrailSpec) -> ContactParams:
    """The kernel's contact parameters (typed fields)."""
    c = spec.contact
    return ContactParams(float(spec.solver.speed), float(c.friction), float(c.young_modulus), float(c.poisson_ratio),
                         float(c.shear_modulus), int(NORMAL_CODES[c.normal_model]), int(CREEP_CODES[c.creep_model]))


def fade_in(x0: float, dx: float, z: np.ndarray, x_begin: float, length: float) -> np.ndarray:
    """Multiply the irregularity by a cosine ramp from 0 at ``x_begin`` to 1 at ``x_begin + length``.

    All wheels then start on an ideal track (an exactly symmetric static equilibrium); rows 4-7
    (d/dx) get the product rule: d(r z)/dx = r' z + r dz/dx.
    """
    x = x0 + dx * np.arange(z.shape[1])
    u = np.clip((x - x_begin) / length, 0.0, 1.0)
    ramp = 0.5 - 0.5 * np.cos(np.pi * u)
    dramp = np.where((u > 0) & (u < 1), 0.5 * np.pi / length * np.sin(np.pi * u), 0.0)
    out = z.copy()
    out[:4] = ramp * z[:4]
    out[4:] = ramp * z[4:] + dramp * z[:4]
    return out




@lru_cache(maxsize=4)
def _track(track_json: str) -> TrackModel:
    """The track model of a TrackSpec JSON: in-process and on-disk cache (flexrail.cache)."""
    key = cache.entry_key("track", ("track", "config"), track_json)
    return cache.cached("track", key, TrackModel, lambda: _build_track(track_json))


def _build_track(track_json: str) -> TrackModel:
    # many small dense solves: BLAS threads only add overhead (and oversubscribe a busy machine)
    with threadpool_limits(limits=1):
        return build_track(TrackSpec.model_validate_json(track_json))


@lru_cache(maxsize=4)
def _table(contact_json: str, r0: float, b0: float) -> ContactTable:
    """The contact table of a ContactSpec JSON, r0 and b0; profile files enter the key by content."""
    spec = ContactSpec.model_validate_json(contact_json)
    key = cache.entry_key("contact", ("contact", "config"), contact_json, repr(float(r0)), repr(float(b0)),
                          cache.file_token(spec.wheel_profile), cache.file_token(spec.rail_profile))
    return cache.cached("contact", key, ContactTable, lambda: build_contact_table(spec, r0, b0))


def _check_defects(spec: FlexrailSpec, x_begin: float) -> None:
    """Refuse a rail defect that begins before ``x_begin`` (where the vehicle starts or the fade-in).

    The fade-in would silently scale such a defect down; a weld/joint dip is checked from its
    first point (centre - length/2, or the first point of its shape table), a corrugation from its start.
    """
    for i, d in enumerate(spec.excitation.defects):
        if getattr(d, "kind", None) == "corrugation":
            if d.start < x_begin:
                raise ConfigError(
                    f"excitation.defects[{i}].start = {d.start} m: the corrugation begins where the vehicle starts or "
                    f"in the {FADE_IN:g} m fade-in of the irregularity, which would fade it out; place it at "
                    f"start >= {x_begin:.2f} m (the front wheelset starts at x_start; distances are recorded in the "
                    "'distance' coordinate)")
            continue
        pos = getattr(d, "position", None)
        if pos is None:
            continue
        if getattr(d, "shape", None) == "table" and d.table_distance:
            first = pos + min(d.table_distance)
        else:
            first = pos - getattr(d, "length", 0.0) / 2
        if first < x_begin:
            raise ConfigError(
                f"excitation.defects[{i}].position = {pos} m lies where the vehicle starts or in the "
                f"{FADE_IN:g} m fade-in of the irregularity; place it at x >= {x_begin:.2f} m (the front "
                "wheelset starts at x_start; distances are recorded in the 'distance' coordinate)")


def front_start(spec: FlexrailSpec) -> float:
    """Track position [m] of the front wheelset at t = 0, x_start: the car's length past the margin (no model built)."""
    return spec.vehicle.geometry.wheelset_span + START_MARGIN


def defect_region_start(spec: FlexrailSpec) -> float:
    """First track position [m] where a rail defect may begin: x_start + FADE_IN (no model built)."""
    return front_start(spec) + FADE_IN


def wheel_flexibility(track: TrackModel, wheelset_x: np.ndarray) -> np.ndarray:
    """(8, 8, 3): the left-out rail modes' deflection (vertical, lateral, torsion) under wheel w from a
    unit load at wheel v of the same rail (flexrail.track.residual); zero on the diagonal (the wheel's
    own load is solved in series with the contact) and between rails."""
    from flexrail.track.residual import kernel_from_tables

    out = np.zeros((8, 8, 3))
    for w in range(8):
        for v in range(8):
            if w != v and w % 2 == v % 2:
                out[w, v] = kernel_from_tables(track, wheelset_x[v // 2] - wheelset_x[w // 2])[:, 0]
    return out


def _check_ring(spec: FlexrailSpec, track: TrackModel) -> None:
    """Refuse a ring that cannot hold the car (its wheelsets would meet their own images around it); warn when
    the clear track between the last and the first wheelset is shorter than :data:`RING_GAP_MIN`."""
    span = spec.vehicle.geometry.wheelset_span
    gap = track.ring_length - span
    if gap <= 0.0:
        raise ConfigError(
            f"track.window_length = {spec.track.window_length:g} m: the ring ({track.n_sleepers} sleepers, "
            f"{track.ring_length:g} m) is not longer than the car's wheelset span {span:g} m, so the wheels would "
            f"overlap their own images around it; use track.window_length >= {span + RING_GAP_MIN:g} m")
    if gap < RING_GAP_MIN:
        log.warning("track.window_length = %g m leaves %.1f m of track between the car's last and first wheelsets "
                    "around the ring (%d sleepers, %g m): the wheels feel each other around it (at 17.9 m the forces "
                    "differ by 0.7 %% of their range from a long track); use track.window_length >= %g m for "
                    "0.1 %%", spec.track.window_length, gap, track.n_sleepers, track.ring_length, span + RING_GAP_MIN)


def _check_record(spec: FlexrailSpec, n_steps: int) -> None:
    """Refuse a run that takes no step or records no row (after the settling time)."""
    sv, every = spec.solver, spec.output.decimation
    if n_steps < 1:
        raise ConfigError(f"solver.duration = {sv.duration:g} s is shorter than half a time step (solver.time_step = "
                          f"{sv.time_step:g} s): the run would take no step; use solver.duration >= {sv.time_step:g} s")
    if kept_row_count(n_steps // every, every, sv.time_step, sv.settling_time) < 1:
        raise ConfigError(
            f"output.decimation = {every} records every {every}-th step, and the run has {n_steps} steps "
            f"(solver.duration / solver.time_step) with solver.settling_time = {sv.settling_time:g} s: no row would "
            f"be recorded; use output.decimation <= {max(1, n_steps)} or a longer solver.duration")


def build_simulation(spec: FlexrailSpec) -> Simulation:
    """Vehicle, track, contact table, irregularity and defect tables of ``spec``.

    The track model and the contact table are cached by their spec (a sweep or a test builds
    them once per process) and shared: they are read-only, each run's scratch is its own Data.
    """
    check_channels(spec.output.channels)
    vehicle = build_vehicle(spec)
    track = _track(spec.track.modal_json())
    g = spec.vehicle.geometry
    table = _table(spec.contact.model_dump_json(), g.wheel_radius, g.half_rolling_circle_distance)
    _check_ring(spec, track)
    x_start = front_start(spec)
    _check_defects(spec, x_start + FADE_IN)
    n_steps = int(round(spec.solver.duration / spec.solver.time_step))
    travel = spec.solver.speed * spec.solver.duration
    dx = spec.excitation.irregularity.sample_spacing
    x0, dx, z = rail_irregularity_arrays(spec.excitation, 0.0, x_start + travel + 2.0, dx)
    z = fade_in(x0, dx, z, x_start, FADE_IN)
    wdef = wheel_defect_arrays(spec.excitation, g.wheel_radius)
    if spec.solver.settling_time >= spec.solver.duration:
        raise ConfigError(f"solver.settling_time = {spec.solver.settling_time} s must be below solver.duration = {spec.solver.duration} s")
    _check_record(spec, n_steps)
    yd = build_yaw_dampers(spec.vehicle, VehicleLayout(spec.axle.n_modes))
    kveh, cp = kernel_vehicle(vehicle), contact_parameters(spec)
    z, wtable = np.ascontiguousarray(z), np.ascontiguousarray(wdef.table)
    exc = Excitation(float(x0), float(dx), z, bool(wdef.any), wtable, float(wdef.dtheta))
    curve = build_curve_model(layout_of(spec) if spec.track.layout else None, vehicle)
    model = Model(kveh, yd, track, table, cp, exc, float(x_start), wheel_flexibility(track, vehicle.wheelset_x), curve)
    return Simulation(spec, vehicle, kveh, yd, track, table, cp, x0, dx, z, bool(wdef.any), wtable, float(wdef.dtheta),
                      x_start, n_steps, model)
