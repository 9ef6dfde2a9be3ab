"""Curving rows of the rigid-against-flexible summary table (``flexrail compare`` on a curved layout).

For each circular part of the layout and the chosen wheelset: the quasi-static means
(:func:`flexrail.post.curving_summary.quasi_static_means`: over the circular part, the car length from both
ends) of the flange normal force, Y, Y/Q (sliding means), the lateral axle force sum Y (sliding mean) and the
angle of attack, and the quasi-static mean and the rms about it of each axle bending coordinate (NaN for a
run without bending modes). Rows are dicts in the form of :func:`flexrail.post.summary.summary_table`
(forces in kN, angles in mrad, bending coordinates in kg^0.5 mm).
"""

from __future__ import annotations

import math

import xarray as xr

from flexrail.config.post import PostSpec
from flexrail.post.curving_summary import SIDES, curve_run, quasi_static_means, quasi_static_statistics
from flexrail.post.summary import add_change

# signal of curving_signals -> (label, unit, factor from SI, per wheel)
QUANTITIES = {
    "flange_normal_force": ("flange normal force", "kN", 1e-3, True),
    "lateral_force": ("lateral force Y", "kN", 1e-3, True),
    "derailment_quotient": ("derailment quotient Y/Q ({length:g} m mean)", "1", 1.0, True),
    "lateral_axle_force": ("lateral axle force sum Y ({length:g} m mean)", "kN", 1e-3, False),
    "angle_of_attack": ("angle of attack", "mrad", 1e3, False),
}
BENDING = ("axle bending coordinate", "kg^0.5 mm", 1e3)


def curving_rows(runs: dict[str, xr.Dataset], wheelset: int = 1, limits: PostSpec | None = None) -> list[dict]:
    """The curving rows for ``runs`` (name -> result Dataset of the same layout), one column per run."""
    if wheelset not in (1, 2, 3, 4):
        raise ValueError(f"wheelset must be 1, 2, 3 or 4, got {wheelset!r}")
    first = next(iter(runs.values()))
    run = curve_run(first)
    lim = limits or PostSpec()
    means = {n: quasi_static_means(ds, lim) for n, ds in runs.items()}
    bending = {n: quasi_static_statistics(ds, ds["bending_coordinate"]) if "bending_coordinate" in ds else None
               for n, ds in runs.items()}
    modes = next((ds["bending_coordinate"] for ds in runs.values() if "bending_coordinate" in ds), None)
    rows = []
    for i, _, _ in run.curves:
        kappa = float(run.layout.kappa0[i])
        stat = f"quasi-static mean, curve {i} (R {1 / abs(kappa):g} m {'right' if kappa > 0 else 'left'})"
        for var, (label, unit, factor, per_wheel) in QUANTITIES.items():
            for side in SIDES if per_wheel else (None,):
                sel = {"curve": i, "wheelset": wheelset, **({"side": side} if side else {})}
                values = {n: float(m[var].sel(sel)) * factor if var in m else math.nan for n, m in means.items()}
                rows.append({"quantity": label.format(length=lim.sliding_mean_length), "wheelset": wheelset,
                             "side": f"{side} ({run.rail(i, side)})" if side else "-", "statistic": stat,
                             "unit": unit, **values})
        if modes is not None:
            rows += _bending_rows(bending, modes, i, wheelset, stat)
    return add_change(rows, list(runs))


def _bending_rows(bending: dict, modes: xr.DataArray, curve: int, wheelset: int, stat: str) -> list[dict]:
    label, unit, factor = BENDING
    rows = []
    for plane in modes["plane"].values:
        for mode in modes["mode"].values:
            for k, what in enumerate((stat, stat.replace("quasi-static mean", "rms about the quasi-static mean"))):
                values = {}
                for n, b in bending.items():
                    sel = {"curve": curve, "wheelset": wheelset, "plane": plane, "mode": mode}
                    ok = b is not None and mode in b[k]["mode"].values
                    values[n] = float(b[k].sel(sel)) * factor if ok else math.nan
                rows.append({"quantity": f"{label}, {plane} mode {int(mode)}", "wheelset": wheelset, "side": "-",
                             "statistic": what, "unit": unit, **values})
    return rows

