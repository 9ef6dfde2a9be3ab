"""Figures of a run on a curved layout, along the track position of one wheelset, with the layout's
segments shaded (transitions light, circular curves darker): Y, Q and a_q for the report, and the outer
wheel's Y and flange force rigid against flexible for ``flexrail compare``.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from flexrail.curve import geometry  # noqa: E402
from flexrail.plot.paper import STYLE, _save  # noqa: E402
from flexrail.post import safety  # noqa: E402
from flexrail.post.curving_summary import CurveRun, curve_run  # noqa: E402
from flexrail.results.track_channels import TrackChannels  # noqa: E402

SHADE = {"transition": {"color": "0.85", "alpha": 0.5}, "curve": {"color": "tab:orange", "alpha": 0.15}}


def shade_segments(ax, layout: geometry.Layout, s_min: float, s_max: float) -> None:
    """Shade the transitions and circular curves of ``layout`` that overlap [s_min, s_max] [m]; the x axis
    is then set to that range."""
    for i in range(len(layout)):
        kind = geometry.KINDS[layout.kind[i]]
        a, b = max(float(layout.start[i]), s_min), min(float(layout.end[i]), s_max)
        if kind in SHADE and a < b:
            ax.axvspan(a, b, lw=0, **SHADE[kind])
    ax.set_xlim(s_min, s_max)


def _positions(ds: xr.Dataset, wheelset: int) -> tuple[np.ndarray, CurveRun]:
    run = curve_run(ds)
    return run.positions[:, wheelset - 1], run


def plot_curving(ds: xr.Dataset, path: str, *, wheelset: int = 1) -> None:
    """Three panels along the wheelset's track position: Y and Q of both wheels [kN], a_q under it [m/s^2]."""
    s, run = _positions(ds, wheelset)
    if "uncompensated_acceleration" in ds:
        a_q = ds["uncompensated_acceleration"].sel(wheelset=wheelset).values
    else:  # a file written before the track channels existed: the same closed form from its spec
        a_q = TrackChannels(run.spec).variables(ds["distance"].values)["uncompensated_acceleration"].data[:, wheelset - 1]
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, var, name in ((axes[0], "wheel_rail_lateral_force", "lateral force Y on the rail, + right [kN]"),
                          (axes[1], "wheel_rail_vertical_force", "vertical force Q [kN]")):
        for side, style in (("left", {"color": "tab:blue"}), ("right", {"color": "tab:red"})):
            ax.plot(s, 1e-3 * ds[var].sel(wheelset=wheelset, side=side).values, lw=0.7, label=f"{side} wheel", **style)
        ax.set_ylabel(name)
        ax.legend(fontsize=8)
    axes[2].plot(s, a_q, color="k", lw=0.9)
    axes[2].set_ylabel("a_q [m/s$^2$]")
    axes[2].set_xlabel(f"track position of wheelset {wheelset} [m]")
    for ax in axes:
        shade_segments(ax, run.layout, float(s.min()), float(s.max()))
        ax.grid(alpha=0.3)
    axes[0].set_title(f"wheelset {wheelset} along the layout (shaded: transitions grey, circular curves orange)")
    _save(fig, path)


def outer_side(kappa: np.ndarray) -> np.ndarray:
    """Index of the outer wheel (0 left, 1 right) at each sample: left where kappa > 0 (right-hand curve),
    right where kappa < 0; on straight track the side of the curve before (or, before the first, after)."""
    sign = np.sign(np.asarray(kappa, float))
    idx = np.where(sign != 0, np.arange(sign.size), -1)
    np.maximum.accumulate(idx, out=idx)  # last curved sample at or before each one
    first = int(np.flatnonzero(sign != 0)[0]) if np.any(sign != 0) else 0
    sign = sign[np.where(idx >= 0, idx, first)]
    return np.where(sign < 0, 1, 0)


def compare_curving(runs: dict[str, xr.Dataset], path: str, *, wheelset: int = 1) -> None:
    """Two panels along the wheelset's track position, one line per run: the outer wheel's lateral force
    on the rail, outward positive, and its flange normal force [kN]."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    run, lo, hi = None, np.inf, -np.inf
    for name, ds in runs.items():
        s, run = _positions(ds, wheelset)
        lo, hi = min(lo, float(s.min())), max(hi, float(s.max()))
        outer = outer_side(geometry.curvature(run.layout, s))
        rows = np.arange(s.size)
        y = safety.outward_lateral_force(ds["wheel_rail_lateral_force"].sel(wheelset=wheelset)).values[rows, outer]
        axes[0].plot(s, 1e-3 * y, label=name, **STYLE.get(name, {}))
        if "flange_normal_force" in ds:
            f = ds["flange_normal_force"].sel(wheelset=wheelset).values[rows, outer]
            axes[1].plot(s, 1e-3 * f, label=name, **STYLE.get(name, {}))
    axes[0].set_ylabel("outer wheel Y, outward + [kN]")
    axes[1].set_ylabel("outer wheel flange force [kN]")
    axes[1].set_xlabel(f"track position of wheelset {wheelset} [m]")
    for ax in axes:
        shade_segments(ax, run.layout, lo, hi)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    axes[0].set_title(f"wheelset {wheelset}, outer wheel (shaded: transitions grey, circular curves orange)")
    _save(fig, path)
