"""Geometry of a track layout along the centre line: curvature, cant, heading, their derivatives.

Pure NumPy, SI units; conventions in docs/theory/curves.md. Along the arc length s of the centre line:

* signed curvature kappa(s) [1/m], + for a right-hand curve (toward +Y in Zhai's axes X forward, Y right,
  Z down), so the track's heading psi_t(s) = integral kappa ds turns positive about Z-down, the same sense
  as a body's yaw psi;
* signed cant h(s) [m], + when the left rail is the higher (right-hand curve, outer rail left);
* cant angle phi_t(s) = asin(h / e) [rad], the roll of the track plane about X, + right side down (Zhai's
  roll sign), with e the cant base (:func:`cant_base`);
* gauge widening w(s) [m].

kappa, h and w are piecewise linear in s (constant on straights and curves, linear on transitions), so the
breakpoint table of :func:`breakpoints` with linear interpolation gives them **exactly**; phi_t follows from
h through asin. The uniform table of :func:`tabulate` (e.g. 0.5 m) is the form the time loop can read with
one index computation per step; its interpolation error is bounded in docs/validation/curves.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexrail.config.layout import RUN_START_MARGIN, segment_end_values

KINDS = ("straight", "transition", "curve")  # segment kind codes 0, 1, 2


@dataclass(frozen=True)
class Layout:
    """A layout as arrays, one entry per segment (SI).

    ``start``/``end`` [m]: segment ends along s; ``kind``: index into :data:`KINDS`; ``kappa0``/``kappa1``
    [1/m], ``cant0``/``cant1`` [m] (signed), ``widening0``/``widening1`` [m]: values at the segment's start
    and end (equal except on transitions); ``cant_base`` e [m]. The last segment, if a straight, extends
    to +infinity (``extends``).
    """

    start: np.ndarray
    end: np.ndarray
    kind: np.ndarray
    kappa0: np.ndarray
    kappa1: np.ndarray
    cant0: np.ndarray
    cant1: np.ndarray
    widening0: np.ndarray
    widening1: np.ndarray
    cant_base: float
    extends: bool

    @property
    def length(self) -> float:
        return float(self.end[-1])

    def __len__(self) -> int:
        return int(self.start.size)


def cant_base(spec) -> float:
    """Cant base e [m] = 2 b0, with b0 = ``vehicle.geometry.half_rolling_circle_distance``.

    The cant h is the height difference of the two rails at the nominal wheel-rail contact points, which are
    2 b0 apart (1.493 m for the zhong2014 car); EN 13803's design rules take e = 1.5 m for standard gauge
    (docs/references.md [EN13803]), 0.5 % more. The choice is stated in docs/theory/curves.md.
    """
    return 2.0 * float(spec.vehicle.geometry.half_rolling_circle_distance)


def build_layout(segments, cant_base_m: float) -> Layout:
    """:class:`Layout` from the validated ``track.layout`` segments (a tuple of segment specs)."""
    if not segments:
        raise ValueError("an empty layout is straight track; there is no curve geometry to build")
    e = float(cant_base_m)
    if not e > 0:
        raise ValueError(f"cant base must be a positive length in m, got {cant_base_m!r}")
    n = len(segments)
    values = [None if s.kind == "transition" else segment_end_values(s) for s in segments]
    rows = []
    s0 = 0.0
    for i, seg in enumerate(segments):
        if seg.kind == "transition":
            a, b = values[i - 1], values[i + 1]
        else:
            a = b = values[i]
        if max(abs(a[1]), abs(b[1])) >= e:
            raise ValueError(f"track.layout.{i}: cant {max(abs(a[1]), abs(b[1])):g} m is not below the cant base "
                             f"{e:g} m")
        rows.append((s0, s0 + seg.length, KINDS.index(seg.kind), a[0], b[0], a[1], b[1], a[2], b[2]))
        s0 += seg.length
    cols = [np.array(c, dtype=float) for c in zip(*rows)]
    return Layout(cols[0], cols[1], cols[2].astype(np.int64), cols[3], cols[4], cols[5], cols[6], cols[7], cols[8],
                  e, segments[n - 1].kind == "straight")


def layout_of(spec) -> Layout:
    """:class:`Layout` of a :class:`~flexrail.config.FlexrailSpec` (its ``track.layout``, cant base 2 b0)."""
    return build_layout(spec.track.layout, cant_base(spec))


def _positions(layout: Layout, s) -> np.ndarray:
    s = np.asarray(s, dtype=float)
    if np.any(~np.isfinite(s)) or np.any(s < 0):
        raise ValueError("track positions s must be finite and >= 0 m")
    if not layout.extends and np.any(s > layout.end[-1]):
        raise ValueError(f"track position {float(np.max(s)):g} m is beyond the layout's end {layout.end[-1]:g} m "
                         "(the last segment is not a straight, so it does not extend)")
    return s


def segment_index(layout: Layout, s) -> np.ndarray:
    """Index of the segment holding each position s (a boundary belongs to the segment it starts)."""
    s = _positions(layout, s)
    return np.clip(np.searchsorted(layout.start, s, side="right") - 1, 0, len(layout) - 1)


def _linear(layout: Layout, s, v0: np.ndarray, v1: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(value, d value / ds) of a quantity linear on each segment, from its end values."""
    s = _positions(layout, s)
    i = segment_index(layout, s)
    L = layout.end[i] - layout.start[i]
    slope = (v1[i] - v0[i]) / L
    u = np.minimum(s - layout.start[i], L)  # beyond a last straight the value stays constant (slope 0 there)
    return v0[i] + slope * u, slope


def curvature(layout: Layout, s) -> np.ndarray:
    """Signed curvature kappa(s) [1/m] (+ right-hand)."""
    return _linear(layout, s, layout.kappa0, layout.kappa1)[0]


def curvature_derivative(layout: Layout, s) -> np.ndarray:
    """d kappa / ds [1/m^2]: constant on each transition, zero elsewhere (right-continuous at a boundary)."""
    return _linear(layout, s, layout.kappa0, layout.kappa1)[1]


def cant(layout: Layout, s) -> np.ndarray:
    """Signed cant h(s) [m] (+ left rail higher, i.e. right-hand curve)."""
    return _linear(layout, s, layout.cant0, layout.cant1)[0]


def gauge_widening(layout: Layout, s) -> np.ndarray:
    """Gauge widening w(s) [m]."""
    return _linear(layout, s, layout.widening0, layout.widening1)[0]


def cant_angle(layout: Layout, s) -> np.ndarray:
    """Cant angle phi_t(s) = asin(h / e) [rad], + right side down (Zhai's roll sign)."""
    return np.arcsin(cant(layout, s) / layout.cant_base)


def cant_angle_derivative(layout: Layout, s) -> np.ndarray:
    """d phi_t / ds = (dh/ds) / sqrt(e^2 - h^2) [rad/m]; right-continuous at segment boundaries."""
    h, dh = _linear(layout, s, layout.cant0, layout.cant1)
    return dh / np.sqrt(layout.cant_base ** 2 - h * h)


def cant_angle_second_derivative(layout: Layout, s) -> np.ndarray:
    """d^2 phi_t / ds^2 [rad/m^2] inside segments: h (dh/ds)^2 / (e^2 - h^2)^(3/2) (h is linear, h'' = 0).

    At a transition's ends dphi/ds jumps, which is a Dirac impulse of d^2 phi/ds^2 not represented here;
    the time loop must take the jump of the roll rate v dphi/ds as it is (docs/theory/curves.md).
    """
    h, dh = _linear(layout, s, layout.cant0, layout.cant1)
    return h * dh * dh / (layout.cant_base ** 2 - h * h) ** 1.5


def heading(layout: Layout, s) -> np.ndarray:
    """Track heading psi_t(s) = integral_0^s kappa ds [rad] (exact: kappa is piecewise linear), + turned right."""
    s = _positions(layout, s)
    L = layout.end - layout.start
    seg_int = 0.5 * (layout.kappa0 + layout.kappa1) * L
    before = np.concatenate([[0.0], np.cumsum(seg_int)])
    i = segment_index(layout, s)
    u = np.minimum(s - layout.start[i], L[i])
    slope = (layout.kappa1[i] - layout.kappa0[i]) / L[i]
    beyond = np.maximum(s - layout.end[i], 0.0) * layout.kappa1[i]  # zero: only a last straight extends
    return before[i] + layout.kappa0[i] * u + 0.5 * slope * u * u + beyond


def centre_line(layout: Layout, s_end: float | None = None, spacing: float = 0.1) -> tuple[np.ndarray, ...]:
    """(s, X, Y) of the centre line in a ground frame (X along the initial heading, Y right) [m].

    X' = cos psi_t, Y' = sin psi_t integrated by Simpson's rule on each interval with the exact heading at the
    ends and the mid-point (error O(spacing^4 kappa'^2 ...), below 1e-9 m over 1 km at 0.1 m).
    """
    end = layout.length if s_end is None else float(s_end)
    n = max(int(np.ceil(end / spacing)), 1)
    s = np.linspace(0.0, end, n + 1)
    mid = 0.5 * (s[1:] + s[:-1])
    p, pm = heading(layout, s), heading(layout, mid)
    h = np.diff(s)
    dx = h / 6 * (np.cos(p[:-1]) + 4 * np.cos(pm) + np.cos(p[1:]))
    dy = h / 6 * (np.sin(p[:-1]) + 4 * np.sin(pm) + np.sin(p[1:]))
    return s, np.concatenate([[0.0], np.cumsum(dx)]), np.concatenate([[0.0], np.cumsum(dy)])


@dataclass(frozen=True)
class Breakpoints:
    """Exact piecewise-linear tables: kappa, h, w at every segment boundary (``s`` strictly increasing except
    that a boundary appears twice when the derivative jumps, which np.interp handles: left/right values equal)."""

    s: np.ndarray
    kappa: np.ndarray
    cant: np.ndarray
    widening: np.ndarray


def breakpoints(layout: Layout) -> Breakpoints:
    """Segment boundaries with kappa, h and w there; np.interp(s, bp.s, bp.kappa) is exact (continuous layout)."""
    s = np.concatenate([layout.start, layout.end[-1:]])
    return Breakpoints(s, np.concatenate([layout.kappa0, layout.kappa1[-1:]]),
                       np.concatenate([layout.cant0, layout.cant1[-1:]]),
                       np.concatenate([layout.widening0, layout.widening1[-1:]]))


@dataclass(frozen=True)
class LayoutTable:
    """Uniform table for the time loop: value at s_k = s0 + k ds, k = 0..n-1 (SI).

    ``kappa`` [1/m], ``dkappa`` [1/m^2], ``cant`` [m], ``phi`` [rad], ``dphi`` [rad/m], ``heading`` [rad],
    ``widening`` [m], ``segment`` (int). Derivatives are taken right-continuous at segment boundaries.
    """

    s0: float
    ds: float
    kappa: np.ndarray
    dkappa: np.ndarray
    cant: np.ndarray
    phi: np.ndarray
    dphi: np.ndarray
    heading: np.ndarray
    widening: np.ndarray
    segment: np.ndarray

    @property
    def s(self) -> np.ndarray:
        return self.s0 + self.ds * np.arange(self.kappa.size)

    def to_dataset(self):
        """The table as an xarray Dataset over ``s`` with units."""
        import xarray as xr

        meta = {"kappa": ("1/m", "signed curvature, + right-hand"), "dkappa": ("1/m^2", "d kappa / ds"),
                "cant": ("m", "signed cant, + left rail higher"), "phi": ("rad", "cant angle, + right side down"),
                "dphi": ("rad/m", "d phi / ds"), "heading": ("rad", "track heading, + turned right"),
                "widening": ("m", "gauge widening"), "segment": ("1", "segment index of track.layout")}
        return xr.Dataset({k: ("s", getattr(self, k), {"units": u, "long_name": d}) for k, (u, d) in meta.items()},
                          coords={"s": ("s", self.s, {"units": "m", "long_name": "track position (centre line)"})})


def tabulate(layout: Layout, s_end: float | None = None, spacing: float = 0.5) -> LayoutTable:
    """Uniform table from s = 0 to ``s_end`` (default the layout's end) at ``spacing`` [m]."""
    if not spacing > 0:
        raise ValueError(f"spacing must be a positive length in m, got {spacing!r}")
    end = layout.length if s_end is None else float(s_end)
    n = int(np.floor(end / spacing + 1e-9)) + 1
    s = spacing * np.arange(n)
    return LayoutTable(0.0, float(spacing), curvature(layout, s), curvature_derivative(layout, s), cant(layout, s),
                       cant_angle(layout, s), cant_angle_derivative(layout, s), heading(layout, s),
                       gauge_widening(layout, s), segment_index(layout, s))


def run_end_position(spec) -> float:
    """Track position [m] the front wheelset reaches at the end of the run (vehicle length + margin + v T)."""
    return spec.vehicle.geometry.wheelset_span + RUN_START_MARGIN + spec.solver.speed * spec.solver.duration


def circular_parts(layout: Layout) -> list[tuple[int, float, float]]:
    """(segment index, start, end) [m] of every circular curve of the layout."""
    return [(i, float(layout.start[i]), float(layout.end[i])) for i in range(len(layout)) if KINDS[layout.kind[i]] == "curve"]
