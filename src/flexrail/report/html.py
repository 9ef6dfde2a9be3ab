"""``flexrail report``: one self-contained HTML page per result file.

Sections (their ``id``): parameters, frequencies, safety, curving, comfort, components, figures, warnings.
The curving section (flexrail.report.curving) holds the curving summary of a run on a curved layout and
says "straight track" otherwise.
Figures are PNGs embedded as base64 ``data:`` URIs, so the file can be mailed or archived alone.
"""

from __future__ import annotations

import html
import json
import math
from pathlib import Path

import xarray as xr

from flexrail.config.post import PostSpec
from flexrail.post import indices as idx
from flexrail.post._checks import config_of, limits_of
from flexrail.post.spectra import component_at
from flexrail.post.stages import characteristic_frequencies
from flexrail.report.curving import curving_section
from flexrail.report.parts import esc as _esc  # noqa: F401  (kept importable from here)
from flexrail.report.parts import png as _png
from flexrail.report.parts import table as _table

SECTIONS = ("parameters", "frequencies", "safety", "curving", "comfort", "components", "figures", "warnings")
CSS = ("body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em}table{border-collapse:collapse;"
       "margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 8px;text-align:left}tr.bad{background:#fdd}"
       "img{max-width:100%}li.warn{color:#a00}")


def _section(sid: str, title: str, body: str) -> str:
    return f'<section id="{sid}"><h2>{html.escape(title)}</h2>{body}</section>'


def _parameters(ds: xr.Dataset) -> str:
    cfg = config_of(ds)
    t = ds["time"].values
    rows = [["preset", ds.attrs.get("preset", cfg.get("name"))], ["description", cfg.get("description", "")],
            ["speed [km/h]", cfg["solver"]["speed"] * 3.6], ["time step [s]", cfg["solver"]["time_step"]],
            ["recorded time [s]", f"{t[0]:.4g} to {t[-1]:.4g}"],
            ["distance [m]", f"{float(ds['distance'][0]):.2f} to {float(ds['distance'][-1]):.2f}"],
            ["axle bending modes per plane", cfg["axle"]["n_modes"]],
            ["irregularity", f"{cfg['excitation']['irregularity']['kind']} (seed {ds.attrs.get('seed')})"],
            ["wheel / rail profiles", f"{cfg['contact']['wheel_profile']} / {cfg['contact']['rail_profile']}"],
            ["static wheel load [kN]", float(ds.attrs.get("static_wheel_load", math.nan)) / 1e3],
            ["versions", ", ".join(f"{k} {v}" for k, v in json.loads(ds.attrs.get("versions", "{}")).items())]]
    details = f"<details><summary>resolved configuration (JSON)</summary><pre>{html.escape(json.dumps(cfg, indent=1))}</pre></details>"
    return _table(["parameter", "value"], rows) + details


def _index_table(results: list[idx.IndexResult]) -> str:
    rows = [[r.name, r.value, r.unit, r.limit, "EXCEEDED" if r.exceeded else "ok", r.where, r.source] for r in results]
    return _table(["index", "max", "unit", "limit", "status", "where", "source of the limit"], rows,
                  [r.exceeded for r in results])


def _components(ds: xr.Dataset, freqs: dict, lim: PostSpec, wheelset: int = 1) -> str:
    rows = []
    for var in ("wheel_rail_vertical_force", "wheel_rail_lateral_force", "contact_position_rail"):
        for side in ("left", "right"):
            da = ds[var].sel(wheelset=wheelset, side=side)
            nyq = 0.5 / float(da["time"].diff("time").mean())
            amps = [float(component_at(da, f, bandwidth=lim.component_bandwidth)) if f < nyq else math.nan
                    for f in freqs.values()]
            rows.append([var, side, da.attrs.get("units", "")] + amps)
    head = ["variable", "side", "unit"] + [f"{k} = {v:.2f} Hz" for k, v in freqs.items()]
    return f"<p>Wheelset {wheelset}; amplitude of the equivalent sine in ±{lim.component_bandwidth:g} Hz.</p>" + _table(head, rows)


def _figures(ds: xr.Dataset) -> str:
    from flexrail.plot.paper import plot_overview
    from flexrail.plot.quick import plot_variable, select
    from flexrail.post.comfort import carbody_acceleration

    imgs = [_png(lambda p: plot_overview(ds, p))]
    imgs.append(_png(lambda p: plot_variable(select(ds, "contact_position_rail", wheelset=1), p, by="distance")))
    for direction in ("vertical", "lateral"):
        imgs.append(_png(lambda p, d=direction: plot_variable(carbody_acceleration(ds, d), p, spectrum="amplitude")))
    return "".join(f"<figure>{i}</figure>" for i in imgs)


def build_report(ds: xr.Dataset, *, title: str = "flexrail results", limits: PostSpec | None = None) -> str:
    """The HTML text of the report of ``ds`` (a result Dataset)."""
    lim = limits_of(ds, limits)
    freqs = characteristic_frequencies(ds)
    safety, comfort = idx.safety_indices(ds, lim), idx.comfort_indices(ds, lim)
    curving_html, curving_warnings = curving_section(ds, lim)
    warnings = idx.record_warnings(ds, lim) + idx.exceeded_warnings(safety + comfort) + curving_warnings
    warn = "".join(f'<li class="warn">{html.escape(w)}</li>' for w in warnings) or "<li>none</li>"
    parts = [
        _section("parameters", "Run parameters", _parameters(ds)),
        _section("frequencies", "Characteristic frequencies", _table(["name", "frequency [Hz]"], [[k, v] for k, v in freqs.items()])),
        _section("safety", "Running safety indices", _index_table(safety)),
        _section("curving", "Curving", curving_html),
        _section("comfort", "Ride comfort (Sperling)", _index_table(comfort)),
        _section("components", "Components at the characteristic frequencies", _components(ds, freqs, lim)),
        _section("figures", "Figures", _figures(ds)),
        _section("warnings", "Warnings", f"<ul>{warn}</ul>"),
    ]
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
            f"<style>{CSS}</style></head><body><h1>{html.escape(title)}</h1>{''.join(parts)}</body></html>")


def write_report(ds: xr.Dataset, path: str | Path, **kw) -> Path:
    """Write the report of ``ds`` to ``path`` (UTF-8 HTML)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(build_report(ds, **kw), encoding="utf-8")
    return path
