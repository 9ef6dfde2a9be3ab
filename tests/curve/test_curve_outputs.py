"""Outputs of a curved run: the track channels of the result, the curving summary, the report's curving
section and ``flexrail compare`` on a curve, against values computed here independently (closed forms of
the layout written out in this file, means and filters of the raw arrays with masks built from the layout's
numbers).

One short `flexrail compare` run on an R = 600 m curve at its balancing speed (rigid and flexible, 4 s each,
dt = 5e-5 s for the flange contact) serves every test; two more runs of the rigid case check the streamed and
the checkpointed result files.
"""

from __future__ import annotations

import csv
import math
import re
from html.parser import HTMLParser

import numpy as np
import pytest
import xarray as xr
from scipy import signal

import flexrail
from flexrail.cli.main import main
from flexrail.compare import CURVING_FIGURE, IDEAL_ON_CURVES, with_value
from flexrail.config import load_config
from flexrail.config.post import PostSpec
from flexrail.config.root import FlexrailSpec
from flexrail.post import PostError
from flexrail.post.curving_summary import curving_summary
from flexrail.report.curving import curving_section
from flexrail.results.track_channels import TrackChannels
from flexrail.solver.simulate import simulate_to_file

SPEED, RADIUS, CANT = 24.3797, 600.0, 0.15  # [m/s], [m], [m]: the balancing speed of the circle (g = 9.81)
E, G = 1.493, 9.81  # cant base 2 b0 [m] (zhong2014), gravity [m/s^2]
S_TRANSITION, S_CURVE, S_END = 30.0, 70.0, 3070.0  # [m]: segment boundaries of LAYOUT
LAYOUT = ('track.layout=[{kind="straight",length=30.0},{kind="transition",length=40.0},'
          '{kind="curve",length=3000.0,radius=600.0,direction="right",cant=0.15}]')
OVERRIDES = ["solver.duration=4", f"solver.speed={SPEED}", "solver.time_step=5e-5", "track.cutoff_frequency_lateral=1000",
             LAYOUT]
OFFSETS = np.array([0.0, 2.5, 18.0, 20.5])  # [m] wheelsets behind the front one: 2 l_t, 2 l_c, 2 (l_c + l_t)
CAR = 20.5  # [m] car length 2 (l_c + l_t): the summary's default trim
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    d = tmp_path_factory.mktemp("curve_compare")
    assert main(["compare", "-q", "-o", str(d), *[a for o in OVERRIDES for a in ("--set", o)]]) == 0
    return d


@pytest.fixture(scope="module")
def rigid(out):
    return flexrail.open_results(out / "rigid.nc")


@pytest.fixture(scope="module")
def flexible(out):
    return flexrail.open_results(out / "flexible.nc")


def positions(ds) -> np.ndarray:
    """(time, 4) track position of each wheelset, from the front one's distance and the car's geometry."""
    return ds["distance"].values[:, None] - OFFSETS[None, :]


def circle_mask(ds, trim=CAR) -> np.ndarray:
    s = positions(ds)
    return (s >= S_CURVE + trim) & (s <= S_END - trim)


def test_car_geometry_is_the_one_written_here(rigid):
    g = FlexrailSpec.model_validate_json(rigid.attrs["config"]).vehicle.geometry
    assert (g.half_bogie_distance, g.half_wheelbase, 2 * g.half_rolling_circle_distance) == (9.0, 1.25, E)


def test_track_channels_against_the_closed_form(rigid, flexible):
    s = positions(rigid)
    # the layout by hand: kappa and h ramp linearly over the transition, then stay at 1/R and h
    ramp = np.clip((s - S_TRANSITION) / (S_CURVE - S_TRANSITION), 0.0, 1.0)
    kappa, h = ramp / RADIUS, ramp * CANT
    phi = np.arcsin(h / E)
    segment = np.where(s < S_TRANSITION, 0, np.where(s < S_CURVE, 1, 2))
    expected = {"track_position": s, "curvature": kappa, "cant": h, "cant_deficiency": E * SPEED ** 2 * kappa / G - h,
                "uncompensated_acceleration": SPEED ** 2 * kappa * np.cos(phi) - G * np.sin(phi)}
    for ds in (rigid, flexible):
        for name, ref in expected.items():
            da = ds[name]
            assert da.dims == ("time", "wheelset") and da.attrs["units"], name
            # 1e-12 of the scale: the same closed form evaluated in another order (round-off ~1e-16 relative)
            scale = max(float(np.abs(ref).max()), 1.0 / RADIUS)
            np.testing.assert_allclose(da.values, ref, rtol=0, atol=1e-12 * scale, err_msg=name)
        np.testing.assert_array_equal(ds["track_segment"].values, segment)
    assert rigid["uncompensated_acceleration"].attrs["units"] == "m/s^2"
    # the run covers all three segments, the front wheelset is in the circle at the end
    assert set(np.unique(segment)) == {0, 1, 2} and segment[-1, 0] == 2
    # at the balancing speed a_q vanishes in the circle (to the rounding of the speed: 6e-6 m/s^2)
    assert np.abs(rigid["uncompensated_acceleration"].values[segment == 2]).max() < 1e-5


def test_straight_runs_get_no_track_channels():
    assert TrackChannels(load_config()).variables(np.array([30.0, 40.0])) == {}


def _bit_identical(a: xr.Dataset, b: xr.Dataset) -> None:
    xr.testing.assert_identical(a, b)
    assert list(a.data_vars) == list(b.data_vars)
    for name in a.variables:
        va, vb = a[name].values, b[name].values
        assert va.dtype == vb.dtype, name
        if va.dtype.kind == "f":
            assert np.array_equal(va.view(np.uint64), vb.view(np.uint64)), name


def test_streamed_and_checkpointed_files_equal_the_in_memory_result(rigid, tmp_path):
    # compare wrote rigid.nc from simulate()'s in-memory Dataset; the same spec streamed by
    # simulate_to_file (NetCDFSink) and checkpointed (PartialSink, then NetCDFSink) gives the same file
    spec = FlexrailSpec.model_validate_json(rigid.attrs["config"])
    streamed = flexrail.simulate_to_file(spec, tmp_path / "streamed.nc")
    _bit_identical(rigid, flexrail.open_results(streamed.path))
    checkpointed = simulate_to_file(spec, tmp_path / "checkpointed.nc", checkpoint=tmp_path / "run.ckpt",
                                    checkpoint_every=20)
    _bit_identical(rigid, flexrail.open_results(checkpointed.path))
    assert rigid["track_segment"].dtype == np.int64


def _row(rows, quantity, statistic, wheelset=None, side=None):
    hits = [r for r in rows if r.quantity.startswith(quantity) and r.statistic == statistic
            and r.wheelset == wheelset and r.side == side]
    assert len(hits) == 1, (quantity, statistic, wheelset, side, len(hits))
    return hits[0]


def _lowpass_mean(x: np.ndarray, dt: float, n: int) -> np.ndarray:
    """20 Hz zero-phase Butterworth (order 4), then the centred mean of n samples (NaN at the edges)."""
    sos = signal.butter(4, 20.0, fs=1 / dt, output="sos")
    y = signal.sosfiltfilt(sos, x, axis=0)
    out = np.full(x.shape, np.nan)
    m = np.apply_along_axis(lambda c: np.convolve(c, np.ones(n) / n, mode="valid"), 0, y)
    out[(n - 1) // 2: (n - 1) // 2 + m.shape[0]] = m
    return out


def test_summary_against_the_raw_arrays(rigid):
    rows = curving_summary(rigid)
    assert {r.curve for r in rows} == {2} and {r.radius for r in rows} == {RADIUS}
    mask = circle_mask(rigid)
    assert mask.sum(axis=0).min() > 200  # every wheelset has > 0.5 s in the trimmed circle
    Y, Q = rigid.wheel_rail_lateral_force.values, rigid.wheel_rail_vertical_force.values
    F, yaw = rigid.flange_normal_force.values, rigid.wheelset_displacement.sel(wheelset_dof="yaw").values
    for j in range(4):
        m = mask[:, j]
        # the same samples averaged in another order: 1e-12 relative
        assert _row(rows, "angle of attack", "quasi-static mean", j + 1).value == pytest.approx(yaw[m, j].mean(), rel=1e-12)
        for k, side in enumerate(("left", "right")):
            row = _row(rows, "lateral force Y", "quasi-static mean", j + 1, side)
            assert row.value == pytest.approx(Y[m, j, k].mean(), rel=1e-12)
            assert row.rail == ("outer" if side == "left" else "inner")  # right-hand curve: the left rail is outer
            assert _row(rows, "vertical force Q", "quasi-static mean", j + 1, side).value == pytest.approx(
                Q[m, j, k].mean(), rel=1e-12)
            assert _row(rows, "flange normal force", "quasi-static mean", j + 1, side).value == pytest.approx(
                F[m, j, k].mean(), rel=1e-12, abs=1e-9)
    # the leading wheelset of each bogie in flange contact on the outer rail, nose outward (negative yaw)
    assert _row(rows, "flange normal force", "quasi-static mean", 1, "left").value > 10e3
    assert _row(rows, "angle of attack", "quasi-static mean", 1).value < 0
    # maxima over the circle and the transition before it, of the 20 Hz low-passed 2 m means (scipy here)
    dt = float(rigid.time[1] - rigid.time[0])
    n = round(2.0 / (SPEED * dt))
    region = (positions(rigid) >= S_TRANSITION) & (positions(rigid) <= S_END)
    y2, q2 = _lowpass_mean(Y, dt, n), _lowpass_mean(Q, dt, n)
    q0 = rigid.attrs["static_wheel_load"]
    for j in range(4):
        r = region[:, j]
        for k, side in enumerate(("left", "right")):
            ref = np.nanmax(np.abs(y2[r, j, k]) / q2[r, j, k])
            # the same filter and mean (sosfiltfilt, then cumulative sums there): 1e-9 relative
            assert _row(rows, "derailment quotient", "max", j + 1, side).value == pytest.approx(ref, rel=1e-9)
        h = np.abs(y2[r, j, 0] + y2[r, j, 1])
        ref = np.nanmax(h) / (10e3 + 2 * q0 / 3)  # Prud'homme, alpha = 1, P0 = 2 Q0
        assert _row(rows, "|sum Y| / Prud'homme", "max", j + 1).value == pytest.approx(ref, rel=1e-9)
    phi = math.asin(CANT / E)
    a_q = _row(rows, "uncompensated acceleration", "layout")
    assert a_q.value == pytest.approx(SPEED ** 2 / RADIUS * math.cos(phi) - G * math.sin(phi), abs=1e-15)
    assert _row(rows, "cant deficiency", "layout").value == pytest.approx(E * SPEED ** 2 / (G * RADIUS) - CANT, abs=1e-15)


def test_summary_has_one_block_per_circular_part(rigid):
    # the recorded forces under a layout of two curves (a right-hand R 600 m, a left-hand R 800 m): the summary's
    # bookkeeping, not the physics (the run was made on another layout); trim 2 m so that both have samples
    two = [{"kind": "straight", "length": 30.0}, {"kind": "transition", "length": 21.0},
           {"kind": "curve", "length": 30.0, "radius": 600.0, "direction": "right", "cant": 0.15},
           {"kind": "transition", "length": 21.0},
           {"kind": "curve", "length": 3000.0, "radius": 800.0, "direction": "left", "cant": 0.1}]
    spec = with_value(FlexrailSpec.model_validate_json(rigid.attrs["config"]), "track.layout", two)
    ds = rigid.assign_attrs(config=spec.model_dump_json())
    rows = curving_summary(ds, trim=2.0)
    assert sorted({(r.curve, r.radius, r.direction) for r in rows}) == [(2, 600.0, "right"), (4, 800.0, "left")]
    s = positions(ds)
    Y = ds.wheel_rail_lateral_force.values
    for curve, (lo, hi), outer in ((2, (53.0, 79.0), "left"), (4, (104.0, 3100.0), "right")):
        m = (s[:, 0] >= lo) & (s[:, 0] <= hi)
        assert m.sum() > 100
        for k, side in enumerate(("left", "right")):
            row = next(r for r in rows if r.curve == curve and r.quantity == "lateral force Y" and r.wheelset == 1
                       and r.side == side)
            assert row.value == pytest.approx(Y[m, 0, k].mean(), rel=1e-12)
            assert row.rail == ("outer" if side == outer else "inner")


def test_summary_refuses_straight_track(rigid):
    spec = with_value(FlexrailSpec.model_validate_json(rigid.attrs["config"]), "track.layout", [])
    straight = rigid.assign_attrs(config=spec.model_dump_json())
    with pytest.raises(PostError, match="straight track"):
        curving_summary(straight)
    html, warnings = curving_section(straight, PostSpec())
    assert "Straight track" in html and warnings == []


class _Page(HTMLParser):
    """Text of each section; the rows with class 'bad' (their cell texts)."""

    def __init__(self):
        super().__init__()
        self.section, self.text, self.bad, self.images = None, {}, {}, {}
        self._row, self._bad = None, False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "section":
            self.section = a["id"]
            self.text[self.section], self.bad[self.section], self.images[self.section] = [], [], 0
        elif tag == "tr":
            self._row, self._bad = [], a.get("class") == "bad"
        elif tag == "img":
            self.images[self.section] += 1

    def handle_endtag(self, tag):
        if tag == "tr" and self._bad:
            self.bad[self.section].append(" | ".join(self._row))
        if tag == "tr":
            self._row = None

    def handle_data(self, data):
        if self.section:
            self.text[self.section].append(data)
        if self._row is not None:
            self._row.append(data)


def test_report_has_the_curving_section(out, flexible):
    path = out / "report.html"
    assert main(["report", str(out / "flexible.nc"), "-o", str(path)]) == 0
    page = _Page()
    page.feed(path.read_text(encoding="utf-8"))
    text = " ".join(page.text["curving"])
    for what in ("angle of attack", "flange normal force", "derailment quotient Y/Q (2 m mean)",
                 "|sum Y| / Prud'homme limit", "wheel unloading ratio", "uncompensated acceleration a_q"):
        assert what in text, what
    assert page.images["curving"] == 1
    yq = [r for r in curving_summary(flexible) if r.quantity.startswith("derailment quotient")]
    default_bad = [r for r in page.bad["curving"] if "derailment quotient" in r]
    assert len(default_bad) == sum(r.value > PostSpec().derailment_quotient_limit for r in yq)
    # a Y/Q limit below the largest Y/Q of the summary marks those rows bad and warns
    limit = 0.5 * max(r.value for r in yq)
    body, warnings = curving_section(flexible, PostSpec(derailment_quotient_limit=limit))
    low = _Page()
    low.feed(f'<section id="curving">{body}</section>')
    bad = [r for r in low.bad["curving"] if "derailment quotient" in r]
    assert len(bad) == sum(r.value > limit for r in yq) > 0
    assert all("EXCEEDED" in r for r in bad)
    assert sum("derailment quotient" in w for w in warnings) == len(bad)


def _csv(out):
    with (out / "summary.csv").open() as fh:
        return list(csv.DictReader(fh))


def test_compare_table_has_the_curving_rows(out, rigid, flexible):
    assert not (out / "ideal.nc").exists()  # left out on curves (paper Fig. 9 is straight track)
    assert IDEAL_ON_CURVES in (out / "summary.md").read_text()
    assert (out / CURVING_FIGURE).read_bytes()[:8] == PNG
    rows = [r for r in _csv(out) if r["statistic"].startswith(("quasi-static mean, curve 2", "rms about"))]
    quantities = {r["quantity"] for r in rows}
    for q in ("flange normal force", "lateral force Y", "derailment quotient Y/Q (2 m mean)",
              "lateral axle force sum Y (2 m mean)", "angle of attack", "axle bending coordinate, vertical mode 1",
              "axle bending coordinate, horizontal mode 2"):
        assert q in quantities, q
    # quasi-static means of the raw arrays over the independent mask, wheelset 1 (CSV at full precision: 1e-12)
    pick = {(r["quantity"], r["side"], r["statistic"].split(",")[0]): r for r in rows}
    for name, ds in (("rigid", rigid), ("flexible", flexible)):
        m = circle_mask(ds)[:, 0]
        f = ds.flange_normal_force.sel(wheelset=1, side="left").values[m].mean() / 1e3
        assert float(pick[("flange normal force", "left (outer)", "quasi-static mean")][name]) == pytest.approx(f, rel=1e-12)
        y = ds.wheel_rail_lateral_force.sel(wheelset=1, side="right").values[m].mean() / 1e3
        assert float(pick[("lateral force Y", "right (inner)", "quasi-static mean")][name]) == pytest.approx(y, rel=1e-12)
        yaw = ds.wheelset_displacement.sel(wheelset=1, wheelset_dof="yaw").values[m].mean() * 1e3
        assert float(pick[("angle of attack", "-", "quasi-static mean")][name]) == pytest.approx(yaw, rel=1e-12)
    m = circle_mask(flexible)[:, 0]
    q = flexible.bending_coordinate.sel(wheelset=1, plane="vertical", mode=1).values[m]
    bend = {k[2]: r for k, r in pick.items() if k[0] == "axle bending coordinate, vertical mode 1"}
    assert float(bend["quasi-static mean"]["flexible"]) == pytest.approx(q.mean() * 1e3, rel=1e-12)
    assert float(bend["rms about the quasi-static mean"]["flexible"]) == pytest.approx(q.std() * 1e3, rel=1e-9)
    assert bend["quasi-static mean"]["rigid"] in ("", "nan")  # no bending modes in the rigid run
    # at the balancing speed the leading wheelset runs in flange contact on the outer rail, in both models
    for n in ("rigid", "flexible"):
        assert float(pick[("flange normal force", "left (outer)", "quasi-static mean")][n]) > 10.0  # kN
    md = (out / "summary.md").read_text()
    assert "Curving rows: quasi-static means" in md
    # the default analysis window: the steady stage's part of the circle with the whole car in it (the front
    # wheelset at least the car length past the circle's start), here shorter than 50 m
    lo, hi = S_CURVE + CAR, float(rigid.distance[-1])
    assert re.search(rf"statistics and components over x = {lo:.1f}-{hi:.1f} m", md)
