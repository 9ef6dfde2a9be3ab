"""A one-line description of a spec's track layout (for ``flexrail config check`` / :func:`flexrail.validate`)."""

from __future__ import annotations

import math


def describe_layout(spec) -> str:
    """'straight track' or the segments with each circular curve's radius, cant and a_q at the run's speed."""
    from flexrail.curve import geometry, quasi_static

    if not spec.track.layout:
        return "straight track (track.layout is empty)"
    kinds = [seg.kind for seg in spec.track.layout]
    what = ", ".join(f"{kinds.count(k)} {k}" for k in ("straight", "transition", "curve") if k in kinds)
    layout = geometry.layout_of(spec)
    v = float(spec.solver.speed)
    parts = []
    for i, s0, s1 in geometry.circular_parts(layout):
        kappa, h = float(layout.kappa0[i]), float(layout.cant0[i])
        phi = math.asin(h / layout.cant_base)
        a_q = float(quasi_static.uncompensated_acceleration(v, kappa, phi))
        vb = float(quasi_static.balancing_speed(1.0 / abs(kappa), abs(h), layout.cant_base)) if h else 0.0
        parts.append(f"curve {i}: R = {1 / abs(kappa):g} m {'right' if kappa > 0 else 'left'}, cant {abs(h) * 1e3:g} mm, "
                     f"s = {s0:g}-{s1:g} m, a_q = {a_q:+.3f} m/s^2 at {v * 3.6:g} km/h (balancing {vb * 3.6:.1f} km/h)")
    return f"{len(kinds)} segments ({what}); " + "; ".join(parts)
