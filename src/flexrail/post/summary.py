"""Rigid-against-flexible summary table: statistics, frequency components and indices of runs.

Rows are plain dicts (CSV / Markdown ready). Forces are given in kN and positions in mm (the
output boundary); everything is computed in SI from the result variables.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import xarray as xr

from flexrail.config.post import PostSpec
from flexrail.post.indices import comfort_indices, safety_indices
from flexrail.post.spectra import component_at

QUANTITIES = {  # variable -> (label, output unit, factor from SI)
    "wheel_rail_lateral_force": ("lateral force Y", "kN", 1e-3),
    "wheel_rail_vertical_force": ("vertical force Q", "kN", 1e-3),
    "contact_position_rail": ("contact position on rail", "mm", 1e3),
    "contact_position_wheel": ("contact position on wheel", "mm", 1e3),
}
STATISTICS = ("mean", "rms", "max")  # rms: of the oscillation about the mean


def signal_statistics(x: np.ndarray) -> dict[str, float]:
    """mean, RMS of the oscillation about the mean, and maximum of a 1-D record."""
    x = np.asarray(x, dtype=float)
    return {"mean": float(x.mean()), "rms": float(np.sqrt(np.mean((x - x.mean()) ** 2))), "max": float(x.max())}


def _wheel_rows(da: xr.DataArray, freqs: dict[str, float], bandwidth: float) -> list[tuple[str, float]]:
    stats = list(signal_statistics(da.values).items())
    comps = [(f"amplitude at {k} ({v:.1f} Hz)", float(component_at(da, v, bandwidth=bandwidth)))
             for k, v in freqs.items() if v < 0.5 / float(da["time"].diff("time").mean())]
    return stats + comps


def _quantity_rows(runs: dict[str, xr.Dataset], wheels, freqs, bandwidth) -> list[dict]:
    rows = []
    for var, (label, unit, factor) in QUANTITIES.items():
        for ws, side in wheels:
            per_run = {name: _wheel_rows(ds[var].sel(wheelset=ws, side=side), freqs, bandwidth)
                       for name, ds in runs.items() if var in ds}
            if not per_run:
                continue
            first = next(iter(per_run.values()))
            for k, (stat, _) in enumerate(first):
                rows.append({"quantity": label, "wheelset": ws, "side": side, "statistic": stat, "unit": unit,
                             **{n: v[k][1] * factor for n, v in per_run.items()}})
    return rows


def _index_rows(runs: dict[str, xr.Dataset], limits: PostSpec | None) -> list[dict]:
    per_run = {n: safety_indices(ds, limits) + comfort_indices(ds, limits) for n, ds in runs.items()}
    first = next(iter(per_run.values()))
    rows = []
    for k, res in enumerate(first):
        if res.name.startswith("Sperling") and "centre" not in res.where:
            continue
        unit, factor = ("kN", 1e-3) if res.unit == "N" else (res.unit, 1.0)
        stat = "car body centre" if res.name.startswith("Sperling") else "max over wheels"
        rows.append({"quantity": res.name, "wheelset": "all", "side": "-", "statistic": stat, "unit": unit,
                     **{n: v[k].value * factor for n, v in per_run.items()},
                     "limit": None if res.limit is None else res.limit * factor})
    return rows


def summary_table(runs: dict[str, xr.Dataset], freqs: dict[str, float], *, window_runs=None,
                  wheels=((1, "left"), (1, "right")), limits: PostSpec | None = None,
                  bandwidth: float = 2.0) -> list[dict]:
    """Rows: per wheel, mean/RMS/max and components at ``freqs`` of each force and contact position
    (computed on ``window_runs``, default ``runs``), then the safety and comfort indices of ``runs``.

    ``runs`` maps a model name ('rigid', 'flexible') to its Dataset; each row has one column per run
    and ``change_percent`` = (last - first) / |first| * 100 for two runs.
    """
    rows = _quantity_rows(window_runs or runs, wheels, freqs, bandwidth) + _index_rows(runs, limits)
    return add_change(rows, list(runs))


def add_change(rows: list[dict], names: list[str]) -> list[dict]:
    """Set ``change_percent`` = (last - first) / |first| * 100 of the run columns ``names`` in every row
    (NaN unless there are two runs and the first value is finite and non-zero)."""
    for r in rows:
        a, b = r[names[0]], r[names[-1]]
        r["change_percent"] = (b - a) / abs(a) * 100.0 if len(names) == 2 and a and np.isfinite(a) else math.nan
    return rows


def columns(rows: list[dict]) -> list[str]:
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    return keys


def write_csv(rows: list[dict], path: str | Path) -> Path:
    """Write ``rows`` as CSV (full precision)."""
    path = Path(path)
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns(rows), restval="")
        writer.writeheader()
        writer.writerows(rows)
    return path


def _fmt(v) -> str:
    if isinstance(v, float):
        return "-" if not math.isfinite(v) else f"{v:.4g}"
    return "-" if v is None else str(v)


def markdown_table(rows: list[dict]) -> str:
    """``rows`` as a GitHub Markdown table (4 significant digits)."""
    keys = columns(rows)
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(_fmt(r.get(k)) for k in keys) + " |" for r in rows]
    return "\n".join(lines) + "\n"
