"""Turn the kernel's record buffer into a self-describing xarray Dataset."""

from __future__ import annotations

import json
import platform
from typing import NamedTuple

import numpy as np
import xarray as xr

import flexrail
import flexrail.post.accessor  # noqa: F401  (registers ds.flexrail on the Datasets flexrail returns)
from flexrail.results.channels import BODY_DOFS, BODY_NAMES, DOF_UNITS, WHEEL_CHANNELS, WHEELSET_DOFS
from flexrail.results.record_layout import NREC_WHEEL, VEHICLE_OFFSET
from flexrail.vehicle.layout import N_BODY_DOF, N_RIGID, VehicleLayout


def _versions() -> str:
    import numba
    import scipy

    return json.dumps({"flexrail": flexrail.__version__, "python": platform.python_version(), "numpy": np.__version__,
                       "scipy": scipy.__version__, "numba": numba.__version__, "xarray": xr.__version__})


DISTANCE_ATTRS = {"units": "m", "long_name": "track position of the front wheelset"}
VEHICLE_CHANNELS = ("body_displacement", "body_acceleration", "wheelset_displacement", "wheelset_acceleration",
                    "bending_coordinate", "bending_acceleration")


def channel_names() -> list[str]:
    """Names of every result variable that ``output.channels`` may select."""
    return [ch.name for ch in WHEEL_CHANNELS] + list(VEHICLE_CHANNELS)


def check_channels(channels) -> None:
    """Refuse unknown names in ``output.channels`` before a run starts."""
    from flexrail.errors import ConfigError
    from flexrail.results.track_channels import CHANNELS as TRACK

    known = channel_names()
    bad = [c for c in channels if c not in known]
    if bad:
        note = (f" ({', '.join(c for c in bad if c in TRACK)}: track quantities, written for every curved layout "
                "whatever output.channels selects)") if any(c in TRACK for c in bad) else ""
        raise ConfigError(f"output.channels: unknown channel(s) {bad}{note}; allowed: {', '.join(known)}")


class Variable(NamedTuple):
    """One result variable of a block of record rows: its dims, values (time first) and attributes."""

    dims: tuple[str, ...]
    data: np.ndarray
    attrs: dict


def record_variables(record: np.ndarray, n_modes: int, channels=()) -> dict[str, Variable]:
    """The result variables of the record rows ``record`` (n, 8 NREC_WHEEL + 2 nv), in Dataset order.

    Only the ``channels`` (empty = all) are extracted; the values are the record's, bit for bit.
    Called on the whole record (:func:`build_dataset`) or chunk by chunk (:mod:`flexrail.results.store`).
    """
    wanted = set(channels) if channels else None
    nt = record.shape[0]
    out: dict[str, Variable] = {}
    wheel = record[:, : 8 * NREC_WHEEL].reshape(nt, 4, 2, NREC_WHEEL)
    for ch in WHEEL_CHANNELS:
        if wanted is not None and ch.name not in wanted:
            continue
        if ch.extra_dim is None:
            data, dims = wheel[..., ch.fields[0]], ("time", "wheelset", "side")
        else:
            data, dims = wheel[..., list(ch.fields)], ("time", "wheelset", "side", ch.extra_dim)
        out[ch.name] = Variable(dims, data.copy(), {"units": ch.units, "long_name": ch.long_name})
    o = VEHICLE_OFFSET
    nv = (record.shape[1] - o) // 2
    ws0 = VehicleLayout.wheelset_dof(0, 0)  # after the car body and the two bogies
    for kind, off in (("displacement", o), ("acceleration", o + nv)):
        block = record[:, off: off + nv]
        unit = DOF_UNITS if kind == "displacement" else "m/s^2 (y, z), rad/s^2 (rotations)"
        names = [(f"body_{kind}", ("time", "body", "dof"), block[:, :ws0].reshape(nt, 3, N_BODY_DOF),
                  {"units": unit, "long_name": f"car body and bogie {kind}"}),
                 (f"wheelset_{kind}", ("time", "wheelset", "wheelset_dof"), block[:, ws0:N_RIGID].reshape(nt, 4, N_BODY_DOF),
                  {"units": unit, "long_name": f"rigid wheelset {kind}"})]
        if n_modes:
            name = "bending_coordinate" if kind == "displacement" else "bending_acceleration"
            unit_m = "kg^0.5 m" if kind == "displacement" else "kg^0.5 m/s^2"
            names.append((name, ("time", "wheelset", "plane", "mode"), block[:, N_RIGID:].reshape(nt, 4, 2, n_modes),
                          {"units": unit_m, "long_name": f"mass-normalised axle bending {kind.replace('displacement', 'coordinate')}"}))
        for name, dims, data, attrs in names:
            if wanted is None or name in wanted:
                out[name] = Variable(dims, data, attrs)
    order = [ch.name for ch in WHEEL_CHANNELS] + list(VEHICLE_CHANNELS)
    return {name: out[name] for name in order if name in out}


def dataset_from_variables(variables: dict[str, Variable], time: np.ndarray, n_modes: int, spec,
                           extra_attrs: dict) -> xr.Dataset:
    """Dataset with dims time, wheelset (1-4), side (left, right), ... from :func:`record_variables`.

    Every coordinate is present whatever ``output.channels`` selects.
    """
    coords = {"time": ("time", time, {"units": "s", "long_name": "time"}),
              "wheelset": ("wheelset", np.arange(1, 5), {"long_name": "wheelset (1 = front)"}),
              "side": ("side", ["left", "right"])}
    ds = xr.Dataset(coords=coords)
    for ch in WHEEL_CHANNELS:
        if ch.extra_dim is not None and ch.extra_dim not in ds.coords:
            ds = ds.assign_coords({ch.extra_dim: list(ch.extra_coords)})
    for name, var in variables.items():
        ds[name] = (var.dims, var.data, var.attrs)
    ds = ds.assign_coords(body=list(BODY_NAMES), dof=list(BODY_DOFS), wheelset_dof=list(WHEELSET_DOFS))
    if n_modes:
        ds = ds.assign_coords(plane=["vertical", "horizontal"], mode=np.arange(1, n_modes + 1))
    ds.attrs.update({
        "title": "flexrail vehicle-track coupled simulation",
        "config": spec.model_dump_json(),
        "preset": spec.name,
        "versions": _versions(),
        "seed": spec.excitation.irregularity.seed,
        "conventions": "SI; Zhai axes: X forward, Y right, Z down",
    })
    ds.attrs.update(extra_attrs)
    return ds


def build_dataset(record: np.ndarray, time: np.ndarray, n_modes: int, spec, extra_attrs: dict,
                  distance: np.ndarray | None = None) -> xr.Dataset:
    """Dataset with dims time, wheelset (1-4), side (left, right), ... from the record rows.

    Only the variables of ``spec.output.channels`` (empty = all) are kept; their coordinates stay.
    With ``distance`` (the front wheelset's track position of each row [m]) the ``distance`` coordinate
    and, on a curved layout, the track quantities of :mod:`flexrail.results.track_channels` are added,
    as the streamed results carry them (flexrail.results.store).
    """
    variables = record_variables(record, n_modes, spec.output.channels)
    if distance is None:
        return dataset_from_variables(variables, time, n_modes, spec, extra_attrs)
    from flexrail.results.track_channels import TrackChannels

    distance = np.asarray(distance, float)
    variables.update(TrackChannels(spec).variables(distance))
    ds = dataset_from_variables(variables, time, n_modes, spec, extra_attrs)
    return ds.assign_coords(distance=("time", distance, dict(DISTANCE_ATTRS)))
