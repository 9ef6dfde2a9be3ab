"""A one-line description of a spec's track layout (for ``flexrail config check`` / :func:`flexrail.validate`)."""

from __future__ import annotations

import logging
import math

log = logging.getLogger("flexrail")
A_Q_WARN = 1.5  # [m/s^2] |a_q| above the usual design limits of passenger lines (cant deficiency ~150-180 mm)
FLANGE_RADIUS = 1500.0  # [m] below this radius the leading wheelsets of the preset car run on their flanges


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
        R = 1.0 / abs(kappa)
        parts.append(f"curve {i}: R = {R:g} m {'right' if kappa > 0 else 'left'}, cant {abs(h) * 1e3:g} mm, "
                     f"s = {s0:g}-{s1:g} m, a_q = {a_q:+.3f} m/s^2 at {v * 3.6:g} km/h (balancing {vb * 3.6:.1f} km/h)")
        if abs(a_q) > A_Q_WARN:
            log.warning("track.layout.%d: R = %g m at solver.speed = %g m/s gives an uncompensated lateral acceleration "
                        "a_q = %+.2f m/s^2, beyond the usual limits (about 1-1.5 m/s^2): expect flange contact, "
                        "high Y/Q and possibly a run stopped for leaving the contact table", i, R, v, a_q)
        dt, lat = float(spec.solver.time_step), float(spec.track.cutoff_frequency_lateral)
        if R < FLANGE_RADIUS and (dt > 5e-5 or (dt > 2.5e-5 and lat > 1000.0)):
            log.warning("track.layout.%d: on R = %g m the leading wheelsets run in flange contact, which needs "
                        "solver.time_step <= 5e-5 s with track.cutoff_frequency_lateral <= 1000 Hz (or <= 2.5e-5 s "
                        "with a finer basis); at time_step = %g s, cutoff %g Hz the run may stop with a near-Nyquist "
                        "diagnosis (docs/theory/curves.md, section 7)", i, R, dt, lat)
    for i in range(len(layout)):
        if geometry.KINDS[layout.kind[i]] != "transition":
            continue
        dh = (float(layout.cant1[i]) - float(layout.cant0[i])) / float(layout.end[i] - layout.start[i])
        if dh:  # the roll rate of the track frame jumps by v phi_t' at the ramp's ends (docs/theory/curves.md s. 6)
            parts.append(f"transition {i}: cant rate {abs(dh) * v * 1e3:.0f} mm/s, roll rate step "
                         f"{abs(dh) * v / layout.cant_base:.3f} rad/s at its ends")
    return f"{len(kinds)} segments ({what}); " + "; ".join(parts)
