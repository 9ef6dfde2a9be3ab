"""Rigid against flexible wheelsets: the same case (seed, speed, track) run twice, plus the
ideal-track flexible run of paper Fig. 9; writes both result files, the figures of paper
Figs. 9-13 and a summary table (CSV and Markdown).

On a curved layout (non-empty ``track.layout``) the ideal-track run is left out (paper Fig. 9 is a
straight-track figure: the start stage of the bending response on ideal straight track), the table gets
the curving rows of :func:`flexrail.post.curving_table.curving_rows` and a figure of the outer wheel's
lateral and flange forces along the track, rigid against flexible (``curving``).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from pathlib import Path

import xarray as xr

from flexrail.config.post import PostSpec
from flexrail.config.root import FlexrailSpec
from flexrail.plot import paper
from flexrail.post import indices, stages, summary
from flexrail.results.io import write_results

log = logging.getLogger("flexrail")
WINDOW_LENGTH = 50.0  # [m] length of the analysis window (the paper plots 900-950 m)
MIN_CIRCLE_WINDOW = 10.0  # [m] shortest stretch of a circular part that the default window takes on a curve
FIGURES = {"fig09": "fig09_stage_spectra.png", "fig10": "fig10_irregularity.png",
           "fig11a": "fig11a_lateral_force.png", "fig11b": "fig11b_vertical_force.png",
           "fig12a": "fig12a_lateral_force_spectrum.png", "fig12b": "fig12b_vertical_force_spectrum.png",
           "fig13a": "fig13a_contact_position.png", "fig13b": "fig13b_contact_position_spectrum.png"}
CURVING_FIGURE = "curving_outer_wheel.png"
IDEAL_ON_CURVES = ("the ideal-track run (paper Fig. 9) is left out: the layout has a curve, and Fig. 9 is a "
                   "straight-track figure")


@dataclass
class ComparisonResult:
    """What :func:`run_comparison` wrote and computed."""

    out_dir: Path
    files: dict[str, Path]
    rows: list[dict]
    frequencies: dict[str, float]
    boundary: float  # [s] start of the steady stage
    window: tuple[float, float]  # [m] analysis window of the time and spectrum figures
    warnings: list[str] = field(default_factory=list)


def with_value(spec: FlexrailSpec, dotted: str, value) -> FlexrailSpec:
    """A validated copy of ``spec`` with one dotted field replaced."""
    data = spec.model_dump()
    *path, last = dotted.split(".")
    node = data
    for key in path:
        node = node[key]
    node[last] = value
    return FlexrailSpec.model_validate(data)


def comparison_specs(spec: FlexrailSpec, ideal: bool = True) -> dict[str, FlexrailSpec]:
    """'rigid' (n_modes = 0), 'flexible' (the spec's modes, 2 if it has none) and 'ideal' (flexible, no
    irregularity, started with undeformed axles as in the paper's start stage; only on straight track)."""
    modes = spec.axle.n_modes or 2
    specs = {"rigid": with_value(spec, "axle.n_modes", 0), "flexible": with_value(spec, "axle.n_modes", modes)}
    if ideal and not spec.track.layout:
        # paper Fig. 9: ideal track, axles undeformed at the start (the start stage shows fb1)
        ideal = with_value(specs["flexible"], "excitation.irregularity.kind", "none")
        specs["ideal"] = with_value(ideal, "solver.start", "reference")
    return specs


def steady_boundary(ds: xr.Dataset, limits: PostSpec, warnings: list[str]) -> float:
    """The stage boundary, or the record's midpoint (with a warning) when it lies past the record."""
    b = stages.stage_boundary(ds, limits)
    t = ds["time"].values
    if not t[0] < b < t[-1]:
        mid = float(t[0] + 0.5 * (t[-1] - t[0]))
        warnings.append(f"stage boundary {b:.3g} s is outside the record ({t[0]:.3g}-{t[-1]:.3g} s); the "
                        f"steady stage is taken from {mid:.3g} s (set post.stage_boundary or a longer duration)")
        b = mid
    return b


def analysis_window(steady: xr.Dataset, window: tuple[float, float] | None,
                    spec: FlexrailSpec | None = None) -> tuple[float, float]:
    """``window`` [m], or the last WINDOW_LENGTH metres of the steady stage; on a curved layout (``spec``)
    the last WINDOW_LENGTH metres of it in the first circular part that holds the whole car (the front
    wheelset's distance at least the car length past the circle's start), if the record reaches one."""
    if window is not None:
        return float(window[0]), float(window[1])
    x = steady["distance"].values
    lo, hi = float(x[0]), float(x[-1])
    if spec is not None and spec.track.layout:
        from flexrail.curve import geometry

        car = spec.vehicle.geometry.wheelset_span
        for _, s0, s1 in geometry.circular_parts(geometry.layout_of(spec)):
            a, b = max(lo, s0 + car), min(hi, s1)
            if b - a >= MIN_CIRCLE_WINDOW:
                return max(a, b - WINDOW_LENGTH), b
    return max(lo, hi - WINDOW_LENGTH), hi


def _simulate(name: str, spec: FlexrailSpec, path: Path, progress: bool) -> xr.Dataset:
    from flexrail import simulate

    log.info("running %s (axle.n_modes = %d, irregularity %s)", name, spec.axle.n_modes, spec.excitation.irregularity.kind)
    ds = simulate(spec, progress=progress)
    write_results(ds, path)
    log.info("wrote %s", path)
    return ds


def run_comparison(spec: FlexrailSpec, out_dir: str | Path, *, ideal: bool = True,
                   window: tuple[float, float] | None = None, wheelset: int = 1, side: str = "left",
                   limits: PostSpec | None = None, progress: bool = False) -> ComparisonResult:
    """Run rigid, flexible (and ideal-track) cases of ``spec``; write results, figures and the table."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    specs = comparison_specs(spec, ideal)
    runs = {n: _simulate(n, s, out / f"{n}.nc", progress) for n, s in specs.items()}
    files = {n: out / f"{n}.nc" for n in runs}
    lim = limits or PostSpec()
    warnings: list[str] = []
    boundary = steady_boundary(runs["flexible"], lim, warnings)
    steady = {n: stages.stage(runs[n], "steady", boundary) for n in ("rigid", "flexible")}
    win = analysis_window(steady["flexible"], window, spec)
    windowed = {n: stages.window(d, *win, by="distance") for n, d in steady.items()}
    freqs = stages.characteristic_frequencies(runs["flexible"])
    files.update(_figures(out, runs, windowed, boundary, freqs, wheelset, side))
    rows = summary.summary_table(steady, freqs, window_runs=windowed, limits=lim, bandwidth=lim.component_bandwidth,
                                 wheels=((wheelset, "left"), (wheelset, "right")))
    if spec.track.layout:
        rows += _curving(out, runs, files, wheelset, lim, warnings, ideal)
    for n, d in steady.items():
        warnings += [f"{n}: {w}" for w in indices.record_warnings(d, lim)]
    files.update(_tables(out, rows, spec, boundary, win, freqs, warnings))
    return ComparisonResult(out, files, rows, freqs, boundary, win, warnings)


def _curving(out: Path, runs, files: dict, wheelset: int, lim: PostSpec, warnings: list[str], ideal: bool) -> list[dict]:
    """Curving rows and figure of the rigid and flexible runs (over the whole record: the quasi-static means
    are taken in the circular part, the car length past its ends)."""
    from flexrail.plot.curves import compare_curving
    from flexrail.post.curving_table import curving_rows

    pair = {n: runs[n] for n in ("rigid", "flexible")}
    if ideal:
        warnings.append(IDEAL_ON_CURVES)
    files["curving"] = out / CURVING_FIGURE
    compare_curving(pair, str(files["curving"]), wheelset=wheelset)
    return curving_rows(pair, wheelset, lim)


def _figures(out: Path, runs, windowed, boundary, freqs, wheelset, side) -> dict[str, Path]:
    f = {k: out / v for k, v in FIGURES.items()}
    kw = {"wheelset": wheelset, "side": side}
    if "ideal" in runs:
        paper.fig09_stage_spectra(runs["ideal"], min(boundary, float(runs["ideal"]["time"][-1])), freqs, str(f["fig09"]), **kw)
    else:
        del f["fig09"]
    paper.fig10_irregularity(windowed["flexible"], str(f["fig10"]), **kw)
    paper.compare_forces(windowed, tuple(str(f[k]) for k in ("fig11a", "fig11b", "fig12a", "fig12b")), freqs, **kw)
    paper.compare_contact_position(windowed, (str(f["fig13a"]), str(f["fig13b"])), freqs, **kw)
    return f


def _tables(out: Path, rows, spec, boundary, win, freqs, warnings) -> dict[str, Path]:
    csv_path = summary.write_csv(rows, out / "summary.csv")
    head = [f"# Rigid against flexible wheelsets: {spec.name}", "",
            f"Speed {spec.solver.speed * 3.6:.1f} km/h, seed {spec.excitation.irregularity.seed}, "
            f"irregularity {spec.excitation.irregularity.kind}. Steady stage from t = {boundary:.3f} s; "
            f"statistics and components over x = {win[0]:.1f}-{win[1]:.1f} m, indices over the steady stage.", "",
            "Frequencies: " + ", ".join(f"{k} = {v:.2f} Hz" for k, v in freqs.items()) + ".", ""]
    if spec.track.layout:
        from flexrail.curve.describe import describe_layout

        car = spec.vehicle.geometry.wheelset_span
        head += [(f"Layout: {describe_layout(spec)}. Curving rows: quasi-static means over the whole record's "
                  f"samples in each circular part, {car:g} m (the car length) from its ends."), ""]
    tail = ["", "## Warnings", ""] + ([f"- {w}" for w in warnings] or ["- none"])
    md = out / "summary.md"
    md.write_text("\n".join(head) + "\n" + summary.markdown_table(rows) + "\n".join(tail) + "\n", encoding="utf-8")
    return {"summary_csv": csv_path, "summary_md": md}
