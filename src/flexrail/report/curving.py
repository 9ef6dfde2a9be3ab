"""The report's curving section: the curving summary (flexrail.post.curving_summary) against its limits,
and a figure of Y, Q and a_q along the track (flexrail.plot.curves). Straight runs get one line."""

from __future__ import annotations

import xarray as xr

from flexrail.config.post import PostSpec
from flexrail.post._checks import config_of
from flexrail.post.curving_summary import curve_run, curving_summary, exceeded_warnings
from flexrail.report.parts import png, table

DISPLAY = {"N": ("kN", 1e-3), "rad": ("mrad", 1e3), "m": ("mm", 1e3)}  # SI -> shown in the table


def _shown(value: float | None, unit: str) -> tuple[float | None, str]:
    name, factor = DISPLAY.get(unit, (unit, 1.0))
    return (None if value is None else value * factor), name


def curving_section(ds: xr.Dataset, limits: PostSpec) -> tuple[str, list[str]]:
    """(HTML body of the section, warnings of the values over their limits)."""
    if not config_of(ds).get("track", {}).get("layout"):
        return "<p>Straight track (track.layout is empty): no curving indices.</p>", []
    from flexrail.plot.curves import plot_curving

    rows = curving_summary(ds, limits)
    run = curve_run(ds)
    cells, bad = [], []
    for r in rows:
        value, unit = _shown(r.value, r.unit)
        limit, _ = _shown(r.limit, r.unit)
        wheel = "-" if r.side is None else f"{r.side} ({r.rail})"
        status = "-" if r.limit is None else ("EXCEEDED" if r.exceeded else "ok")
        cells.append([r.curve, r.wheelset if r.wheelset is not None else "-", wheel, r.quantity, r.statistic, value,
                      unit, limit, status, r.source])
        bad.append(r.exceeded)
    intro = (f"<p>Per circular part of the layout (segment index of track.layout): quasi-static means over the "
             f"samples where the wheelset is in the circular part, {run.trim:g} m (the car length) from both ends; "
             "maxima over the circular part and the transitions next to it. The angle of attack is the wheelset's "
             "yaw to the local track tangent (+ nose right). A value missing ('-') had no sample there.</p>")
    head = ["curve", "wheelset", "wheel (rail)", "quantity", "statistic", "value", "unit", "limit", "status",
            "source of the limit / formula"]
    figure = png(lambda p: plot_curving(ds, p, wheelset=1))
    return intro + table(head, cells, bad) + f"<figure>{figure}</figure>", exceeded_warnings(rows)
