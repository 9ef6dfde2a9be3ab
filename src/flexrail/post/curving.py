"""Curving indices: angle of attack, sliding-mean Y/Q and sum Y against Prud'homme, quasi-static means.

Units SI (N, m, rad). Sign conventions: flexrail.post.safety (Y on the rail, +Y right; Q on the rail, down) and
flexrail.curve.geometry (heading psi_t + turned right, like a body's yaw). The functions take the layout
(:func:`flexrail.curve.geometry.layout_of` or :func:`~flexrail.curve.geometry.build_layout`) and track
positions; a result file's ``distance`` coordinate is the **front** wheelset's position, and
:func:`wheelset_positions` gives the others. Definitions and sources: docs/theory/curves.md section 5.

These functions are tested on synthetic signals with closed-form answers (tests/curve/test_curve_post.py);
:mod:`flexrail.post.curving_summary` applies them to a simulated run (the report's curving section,
``flexrail compare``). In a simulated run the bodies have curvilinear coordinates (flexrail.curve.kernel):
a wheelset's recorded yaw is already its angle of attack (``angle_of_attack`` with ``reference_position``
equal to ``position``).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from flexrail.curve import geometry
from flexrail.post import filters, safety
from flexrail.post._checks import PostError, require_dim

wheel_unloading_ratio = safety.wheel_unloading_ratio  # (Q0 - Q) / Q0, reused as it is
prudhomme_limit = safety.prudhomme_limit  # alpha (10 kN + P0 / 3), reused as it is


def wheelset_positions(distance, wheelset_x) -> np.ndarray:
    """Track position of every wheelset [m]: s_j = distance - (x_0 - x_j), shape (..., n_wheelsets).

    ``wheelset_x``: body-fixed X of the wheelsets, leading first (flexrail.vehicle: +lc+lt, +lc-lt, -lc+lt,
    -lc-lt); ``distance``: the front wheelset's track position.
    """
    x = np.asarray(wheelset_x, float)
    return np.asarray(distance, float)[..., None] - (x[0] - x)


def angle_of_attack(yaw, position, layout: geometry.Layout, reference_position=None):
    """Angle of attack [rad]: the wheelset's yaw relative to the local track tangent at its position.

    ``yaw`` [rad] is measured from the X axis of a reference frame: the track tangent at
    ``reference_position`` [m] (e.g. the body's own track frame in a curvilinear formulation), or, with
    None, the track's direction at s = 0 (a ground-fixed frame). The result is
    yaw - (psi_t(position) - psi_t(reference_position)), + when the wheelset is turned to the right of the
    tangent (in a right-hand curve the leading wheelset of a bogie runs at a negative angle, nose
    outward). NumPy arrays or DataArrays (broadcast).
    """
    psi = geometry.heading(layout, np.asarray(position, float))
    ref = 0.0 if reference_position is None else geometry.heading(layout, np.asarray(reference_position, float))
    out = yaw - (psi - ref)
    if isinstance(out, xr.DataArray):
        out.attrs = {"units": "rad", "long_name": "angle of attack (wheelset yaw minus track heading), + right"}
        out = out.rename("angle_of_attack")
    return out


def sliding_derailment_quotient(lateral: xr.DataArray, vertical: xr.DataArray, length: float = 2.0, *,
                                lowpass: float | None = None, order: int = 4, signed: bool = False) -> xr.DataArray:
    """Y/Q of the ``length`` sliding means of Y and Q along ``distance`` (EN 14363 form: 2 m; optional
    zero-phase low-pass first, e.g. 20 Hz). Reuses :func:`flexrail.post.filters.sliding_mean` and
    :func:`flexrail.post.safety.derailment_quotient`; NaN where the window is incomplete."""
    y, q = lateral, vertical
    if lowpass is not None:
        y, q = filters.lowpass(y, lowpass, order), filters.lowpass(q, lowpass, order)
    return safety.derailment_quotient(filters.sliding_mean(y, length, by="distance"),
                                      filters.sliding_mean(q, length, by="distance"), signed=signed)


def sum_y_ratio(lateral: xr.DataArray, static_axle_load: float, length: float = 2.0, alpha: float = 1.0) -> xr.DataArray:
    """|sum Y| (``length`` sliding mean, per wheelset) over the Prud'homme limit alpha (10 kN + P0/3) [1].

    ``static_axle_load`` P0 [N] (2 Q0). A value above 1 exceeds the limit.
    """
    h = abs(filters.sliding_mean(safety.lateral_axle_force(lateral), length, by="distance"))
    out = h / safety.prudhomme_limit(static_axle_load, alpha)
    out.attrs = {"units": "1", "long_name": f"|sum Y| ({length:g} m mean) / Prud'homme limit, alpha = {alpha:g}, "
                                            f"P0 = {static_axle_load / 1e3:.4g} kN"}
    return out.rename("sum_y_ratio")


def circular_mask(layout: geometry.Layout, position, trim: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(curve segment index or -1, mask) of each position: in the circular part of a curve, ``trim`` [m] away
    from both of its ends."""
    if trim < 0:
        raise PostError(f"trim must be >= 0 m, got {trim!r}")
    s = np.asarray(position, float)
    idx = geometry.segment_index(layout, s)
    inside = (np.asarray([geometry.KINDS[k] for k in layout.kind])[idx] == "curve")
    inside &= (s >= layout.start[idx] + trim) & (s <= layout.end[idx] - trim)
    return np.where(inside, idx, -1), inside


def quasi_static_value(da: xr.DataArray, layout: geometry.Layout, offset: float = 0.0, trim: float = 0.0,
                       dim: str = "time") -> xr.DataArray:
    """Mean of ``da`` over the circular part of every curve of the layout, by the segment index.

    The samples' track positions are ``da['distance'] - offset`` (``offset`` [m]: how far the measured point
    is behind the front wheelset, e.g. x_0 - x_j for wheelset j); ``trim`` [m] leaves out both ends of each
    circular part (the settling after the transition). Returns the means over a new dimension ``curve``
    (the segment index of track.layout); a curve no sample falls in gives NaN.
    """
    require_dim(da, dim)
    if "distance" not in da.coords:
        raise PostError(f"{da.name!r} has no 'distance' coordinate (track position of the front wheelset)")
    s = np.asarray(da["distance"].values, float) - float(offset)
    seg, _ = circular_mask(layout, s, trim)
    curves = [i for i, _, _ in geometry.circular_parts(layout)]
    if not curves:
        raise PostError("the layout has no circular curve")
    means = []
    for i in curves:
        sel = xr.DataArray(seg == i, dims=dim)
        means.append(da.where(sel).mean(dim) if bool(sel.any()) else da.isel({dim: 0}) * np.nan)
    out = xr.concat(means, dim=xr.DataArray(curves, dims="curve", name="curve"))
    out.attrs = {**da.attrs, "quasi_static": f"mean over the circular part of each curve, ends trimmed by {trim:g} m"}
    return out.drop_vars("distance", errors="ignore")
