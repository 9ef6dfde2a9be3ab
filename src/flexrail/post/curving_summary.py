"""Curving summary of a result on a curved layout: per circular part, wheelset and wheel, the indices of
:mod:`flexrail.post.curving` against the limits of :class:`~flexrail.config.post.PostSpec`.

Where each value is taken (docs/theory/curves.md section 5, docs/user-guide-results.md "Curves"):

* **quasi-static** values: the mean over the samples where the wheelset is in the circular part, at least
  ``trim`` from both of its ends (default the car length 2 (l_c + l_t): the whole car is then in the circle,
  past the transition);
* **max** values: over the samples where the wheelset is in the curve's **region**: its circular part and
  the transitions on either side of it (a transition between two curves belongs to both).

Each wheelset's track position is s_j = distance - (x_1 - x_j) (:func:`~flexrail.post.curving.wheelset_positions`).
The simulation's bodies have curvilinear coordinates (flexrail.curve.kernel): a wheelset's recorded yaw is
already its angle of attack, relative to the local track tangent.

Y/Q and |sum Y| are processed as in :func:`flexrail.post.indices.safety_indices`: ``force_lowpass``
zero-phase low-pass, then the ``sliding_mean_length`` sliding mean along the distance; the wheel unloading
is (Q0 - Q) / Q0 of the low-passed Q. Units SI (N, rad, m/s^2, m).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from flexrail.config.post import PostSpec
from flexrail.curve import geometry
from flexrail.curve import quasi_static as qs
from flexrail.post import curving, filters, safety
from flexrail.post._checks import PostError, limits_of, require_var

SIDES = ("left", "right")


@dataclass(frozen=True)
class CurvingRow:
    """One value of the curving summary: what, where (curve, wheelset, wheel), its limit."""

    curve: int  # segment index of track.layout
    radius: float  # [m]
    direction: str  # 'left' / 'right'
    quantity: str
    statistic: str  # 'quasi-static mean', 'max', 'max |.|', 'layout'
    value: float
    unit: str
    wheelset: int | None = None
    side: str | None = None
    rail: str | None = None  # 'outer' / 'inner'
    limit: float | None = None
    source: str = ""

    @property
    def exceeded(self) -> bool:
        return self.limit is not None and not (self.value <= self.limit)

    @property
    def where(self) -> str:
        parts = [f"curve {self.curve} (R {self.radius:g} m {self.direction})"]
        if self.wheelset is not None:
            parts.append(f"wheelset {self.wheelset}")
        if self.side is not None:
            parts.append(f"{self.side} wheel ({self.rail} rail)")
        return ", ".join(parts)

    def as_dict(self) -> dict:
        return {"curve": self.curve, "radius": self.radius, "direction": self.direction, "quantity": self.quantity,
                "statistic": self.statistic, "wheelset": self.wheelset, "side": self.side, "rail": self.rail,
                "value": self.value, "unit": self.unit, "limit": self.limit, "exceeded": self.exceeded,
                "source": self.source}


@dataclass(frozen=True)
class CurveRun:
    """What the summary needs from a result: its spec, layout, wheelset positions and the masks."""

    spec: object  # FlexrailSpec
    layout: geometry.Layout
    positions: np.ndarray  # (time, 4) track position of each wheelset [m]
    trim: float  # [m]

    @property
    def curves(self) -> list[tuple[int, float, float]]:
        return geometry.circular_parts(self.layout)

    def circle_mask(self, curve: int) -> np.ndarray:
        """(time, 4): the wheelset in the circular part of segment ``curve``, ``trim`` from its ends."""
        seg, _ = curving.circular_mask(self.layout, self.positions, self.trim)
        return seg == curve

    def region_mask(self, curve: int) -> np.ndarray:
        """(time, 4): the wheelset in the circular part of segment ``curve`` or a transition next to it."""
        lay = self.layout
        first = curve - 1 if curve > 0 and geometry.KINDS[lay.kind[curve - 1]] == "transition" else curve
        last = curve + 1 if curve + 1 < len(lay) and geometry.KINDS[lay.kind[curve + 1]] == "transition" else curve
        return (self.positions >= lay.start[first]) & (self.positions <= lay.end[last])

    def rail(self, curve: int, side: str) -> str:
        """'outer' or 'inner': the outer rail of a right-hand curve is the left one."""
        right = self.layout.kappa0[curve] > 0
        return "outer" if (side == "left") == right else "inner"


def curve_run(ds: xr.Dataset, trim: float | None = None) -> CurveRun:
    """The :class:`CurveRun` of a result Dataset (its ``config`` attribute and ``distance`` coordinate).

    ``trim`` [m]: how far from the ends of a circular part the quasi-static means start (default the car
    length). A straight run (empty ``track.layout``) is a :class:`PostError`.
    """
    from flexrail.config.root import FlexrailSpec

    if not ds.attrs.get("config"):
        raise PostError("the dataset has no 'config' attribute: the track layout of the run is unknown")
    if "distance" not in ds.coords:
        raise PostError("the dataset has no 'distance' coordinate (track position of the front wheelset)")
    spec = FlexrailSpec.model_validate_json(ds.attrs["config"])
    if not spec.track.layout:
        raise PostError("the run is on straight track (track.layout is empty): there is no curve to summarise")
    g = spec.vehicle.geometry
    trim = g.wheelset_span if trim is None else float(trim)
    if not trim >= 0:
        raise PostError(f"trim must be a length >= 0 m, got {trim!r}")
    positions = curving.wheelset_positions(ds["distance"].values, g.wheelset_x)
    return CurveRun(spec, geometry.layout_of(spec), positions, trim)


def curving_signals(ds: xr.Dataset, limits: PostSpec | None = None) -> xr.Dataset:
    """The time series the summary reduces, over (time, wheelset[, side]): Y, Q, the flange normal force,
    the angle of attack, Y/Q of the sliding means, the sliding-mean lateral axle force sum Y (signed) and
    its |.| / Prud'homme, the wheel unloading ratio."""
    lim = limits_of(ds, limits)
    Y, Q = require_var(ds, "wheel_rail_lateral_force"), require_var(ds, "wheel_rail_vertical_force")
    q0 = safety.static_wheel_load(ds)
    y_lp = filters.lowpass(Y, lim.force_lowpass, lim.filter_order)
    q_lp = filters.lowpass(Q, lim.force_lowpass, lim.filter_order)
    slide = lim.sliding_mean_length
    out = {"lateral_force": Y, "vertical_force": Q,
           "derailment_quotient": safety.derailment_quotient(filters.sliding_mean(y_lp, slide),
                                                             filters.sliding_mean(q_lp, slide)),
           "unloading_ratio": safety.wheel_unloading_ratio(q_lp, q0),
           "lateral_axle_force": filters.sliding_mean(safety.lateral_axle_force(y_lp), lim.sliding_mean_length),
           "sum_y_ratio": curving.sum_y_ratio(y_lp, 2 * q0, lim.sliding_mean_length, lim.prudhomme_alpha)}
    if "flange_normal_force" in ds:
        out["flange_normal_force"] = ds["flange_normal_force"]
    if "wheelset_displacement" in ds:  # curvilinear coordinates: the recorded yaw is the angle of attack
        yaw = ds["wheelset_displacement"].sel(wheelset_dof="yaw", drop=True)
        out["angle_of_attack"] = yaw.assign_attrs(units="rad", long_name="angle of attack (wheelset yaw to the "
                                                                         "local track tangent), + nose right")
    return xr.Dataset(out)


def _masked(da: xr.DataArray, mask: np.ndarray) -> xr.DataArray:
    """``da`` where the (time, wheelset) ``mask`` holds, NaN elsewhere."""
    return da.where(xr.DataArray(mask, dims=("time", "wheelset"), coords={"wheelset": da["wheelset"]}))


def quasi_static_means(ds: xr.Dataset, limits: PostSpec | None = None, trim: float | None = None,
                       signals: xr.Dataset | None = None) -> xr.Dataset:
    """Means of :func:`curving_signals` (or ``signals``, any (time, wheelset, ...) variables) over each circular
    part (trimmed), over a new dimension ``curve`` (the segment index); NaN where no sample falls in it."""
    sig = curving_signals(ds, limits) if signals is None else signals
    return _quasi_static_means(curve_run(ds, trim), sig)


def _quasi_static_means(run: CurveRun, sig: xr.Dataset) -> xr.Dataset:
    parts = []
    for i, _, _ in run.curves:
        mask = run.circle_mask(i)
        parts.append(xr.Dataset({k: _masked(v, mask).mean("time") for k, v in sig.data_vars.items()}))
    out = xr.concat(parts, dim=xr.DataArray([c[0] for c in run.curves], dims="curve", name="curve"))
    return out.assign_attrs(quasi_static=f"mean over the circular part, {run.trim:g} m from both ends")


def quasi_static_statistics(ds: xr.Dataset, da: xr.DataArray, trim: float | None = None) -> tuple[xr.DataArray, xr.DataArray]:
    """(mean, rms about the mean) of ``da`` (time, wheelset, ...) over each circular part (trimmed), over a
    new dimension ``curve``; NaN where no sample falls in it."""
    run = curve_run(ds, trim)
    means, rms = [], []
    for i, _, _ in run.curves:
        x = _masked(da, run.circle_mask(i))
        m = x.mean("time")
        means.append(m)
        rms.append(np.sqrt(((x - m) ** 2).mean("time")))
    curve = xr.DataArray([c[0] for c in run.curves], dims="curve", name="curve")
    return xr.concat(means, dim=curve), xr.concat(rms, dim=curve)


def curving_summary(ds: xr.Dataset, limits: PostSpec | None = None, trim: float | None = None) -> list[CurvingRow]:
    """Rows of the curving summary of ``ds``, for each circular part of its layout (see the module's
    docstring): the layout's a_q and cant deficiency at the run's speed; per wheelset the angle of attack
    (quasi-static mean, max |.|) and |sum Y| / Prud'homme (max, limit 1); per wheel the quasi-static Y, Q and
    flange normal force, the maximum flange force, Y/Q (max, limit ``derailment_quotient_limit``) and the
    wheel unloading ratio (max, limit ``unloading_ratio_limit``)."""
    lim = limits_of(ds, limits)
    run = curve_run(ds, trim)
    sig = curving_signals(ds, lim)
    means = _quasi_static_means(run, sig)
    rows: list[CurvingRow] = []
    for i, _, _ in run.curves:
        kappa = float(run.layout.kappa0[i])
        head = {"curve": i, "radius": 1.0 / abs(kappa), "direction": "right" if kappa > 0 else "left"}
        rows += _layout_rows(run, i, head)
        qsm, peak = means.sel(curve=i), _region_maxima(sig, run.region_mask(i))
        for j in sig["wheelset"].values:
            rows += _wheelset_rows(qsm.sel(wheelset=j), peak.sel(wheelset=j), {**head, "wheelset": int(j)}, lim,
                                   safety.prudhomme_limit(2 * safety.static_wheel_load(ds), lim.prudhomme_alpha))
            for side in SIDES:
                w = {**head, "wheelset": int(j), "side": side, "rail": run.rail(i, side)}
                rows += _wheel_rows(qsm.sel(wheelset=j, side=side), peak.sel(wheelset=j, side=side), w, lim)
    return rows


def _layout_rows(run: CurveRun, i: int, head: dict) -> list[CurvingRow]:
    v, e = float(run.spec.solver.speed), run.layout.cant_base
    kappa, h = float(run.layout.kappa0[i]), float(run.layout.cant0[i])
    a_q = float(qs.uncompensated_acceleration(v, kappa, math.asin(h / e)))
    return [CurvingRow(**head, quantity="uncompensated acceleration a_q", statistic="layout", value=a_q, unit="m/s^2",
                       source=f"v^2 kappa cos(phi_t) - g sin(phi_t) at {v * 3.6:.4g} km/h"),
            CurvingRow(**head, quantity="cant deficiency h_d", statistic="layout",
                       value=float(qs.cant_deficiency(v, kappa, h, e)), unit="m", source=f"e v^2 kappa / g - h, e = {e:g} m")]


def _region_maxima(sig: xr.Dataset, mask: np.ndarray) -> xr.Dataset:
    """Maxima over the region (|.| of the angle of attack); NaN for a wheelset with no sample there."""
    out = {}
    for k, da in sig.data_vars.items():
        x = abs(da) if k == "angle_of_attack" else da
        out[k] = _masked(x, mask).max("time") if mask.any() else x.isel(time=0, drop=True) * np.nan
    return xr.Dataset(out)


def _wheelset_rows(qsm: xr.Dataset, peak: xr.Dataset, at: dict, lim: PostSpec, h_lim: float) -> list[CurvingRow]:
    rows = []
    if "angle_of_attack" in qsm:
        rows += [CurvingRow(**at, quantity="angle of attack", statistic="quasi-static mean",
                            value=float(qsm["angle_of_attack"]), unit="rad"),
                 CurvingRow(**at, quantity="angle of attack", statistic="max |.|", value=float(peak["angle_of_attack"]),
                            unit="rad")]
    rows.append(CurvingRow(**at, quantity=f"|sum Y| / Prud'homme limit ({lim.sliding_mean_length:g} m mean)",
                           statistic="max", value=float(peak["sum_y_ratio"]), unit="1", limit=1.0,
                           source=f"Prud'homme alpha (10 kN + P0/3) = {h_lim / 1e3:.4g} kN, alpha = {lim.prudhomme_alpha:g}"))
    return rows


def _wheel_rows(qsm: xr.Dataset, peak: xr.Dataset, w: dict, lim: PostSpec) -> list[CurvingRow]:
    mean = "quasi-static mean"
    rows = [CurvingRow(**w, quantity="lateral force Y", statistic=mean, value=float(qsm["lateral_force"]), unit="N"),
            CurvingRow(**w, quantity="vertical force Q", statistic=mean, value=float(qsm["vertical_force"]), unit="N")]
    if "flange_normal_force" in qsm:
        rows += [CurvingRow(**w, quantity="flange normal force", statistic=mean,
                            value=float(qsm["flange_normal_force"]), unit="N"),
                 CurvingRow(**w, quantity="flange normal force", statistic="max", value=float(peak["flange_normal_force"]),
                            unit="N")]
    yq = f"{lim.force_lowpass:g} Hz low-pass, {lim.sliding_mean_length:g} m mean; EN 14363 / Chinese high-speed practice"
    rows += [CurvingRow(**w, quantity=f"derailment quotient Y/Q ({lim.sliding_mean_length:g} m mean)", statistic="max",
                        value=float(peak["derailment_quotient"]), unit="1", limit=lim.derailment_quotient_limit,
                        source=yq),
             CurvingRow(**w, quantity=f"wheel unloading ratio dQ/Q ({lim.force_lowpass:g} Hz low-pass)", statistic="max",
                        value=float(peak["unloading_ratio"]), unit="1", limit=lim.unloading_ratio_limit,
                        source="GB 5599-1985 allowable")]
    return rows


def exceeded_warnings(rows: list[CurvingRow]) -> list[str]:
    """One warning line per summary value above its limit."""
    return [f"{r.quantity} = {r.value:.4g} {r.unit} exceeds the limit {r.limit:.4g} {r.unit} at {r.where} ({r.source})"
            for r in rows if r.exceeded]
