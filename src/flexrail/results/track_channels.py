"""Per-wheelset track quantities of a curved run: where each wheelset is on the layout and what it sees there.

Written with the record's variables (for a non-empty ``track.layout`` only; straight runs are unchanged),
row by row from the front wheelset's track position ``distance`` = x_start + v t, so that the streamed file
and the in-memory result carry the same values (flexrail.results.store). Each is (time, wheelset):

* ``track_position`` s_j = distance - (x_1 - x_j) [m] (x_j: the wheelset's X on the car, leading first);
* ``track_segment``: the index of the ``track.layout`` segment holding s_j (a boundary belongs to the
  segment it starts);
* ``curvature`` kappa(s_j) [1/m] (+ right-hand), ``cant`` h(s_j) [m] (+ left rail higher);
* ``cant_deficiency`` h_d = e v^2 kappa / g - h [m] and ``uncompensated_acceleration``
  a_q = v^2 kappa cos(phi_t) - g sin(phi_t) [m/s^2] (exact form) at the run's speed v
  (flexrail.curve.quasi_static, docs/theory/curves.md section 3).
"""

from __future__ import annotations

import numpy as np

from flexrail.results.dataset import Variable

DIMS = ("time", "wheelset")
CHANNELS = {  # name -> (units, long_name)
    "track_position": ("m", "track position of the wheelset along the centre line (from s = 0)"),
    "track_segment": ("1", "index of the track.layout segment under the wheelset"),
    "curvature": ("1/m", "signed curvature of the track under the wheelset, + right-hand"),
    "cant": ("m", "signed cant under the wheelset, + left rail higher"),
    "cant_deficiency": ("m", ("cant deficiency e v^2 kappa / g - h under the wheelset at the run's speed "
                              "(negative: cant excess)")),
    "uncompensated_acceleration": ("m/s^2", ("uncompensated lateral acceleration in the track plane "
                                             "v^2 kappa cos(phi_t) - g sin(phi_t) under the wheelset, + right")),
}


class TrackChannels:
    """The track quantities of a spec's layout as a function of the front wheelset's track position."""

    def __init__(self, spec):
        from flexrail.curve import geometry

        self.on = bool(spec.track.layout)
        if not self.on:
            return
        self.wheelset_x = spec.vehicle.geometry.wheelset_x
        self.layout = geometry.layout_of(spec)
        self.speed = float(spec.solver.speed)

    def variables(self, distance: np.ndarray) -> dict[str, Variable]:
        """The channels at the front wheelset's positions ``distance`` [m] (n,): arrays (n, 4); {} when straight."""
        if not self.on:
            return {}
        from flexrail.curve import geometry as G
        from flexrail.curve import quasi_static as QS

        d = np.asarray(distance, float)
        s = d[:, None] - (self.wheelset_x[0] - self.wheelset_x)[None, :]
        lay, v = self.layout, self.speed
        kappa, h = G.curvature(lay, s), G.cant(lay, s)
        values = {"track_position": s, "track_segment": G.segment_index(lay, s).astype(np.int64),
                  "curvature": kappa, "cant": h,
                  "cant_deficiency": QS.cant_deficiency(v, kappa, h, lay.cant_base),
                  "uncompensated_acceleration": QS.uncompensated_acceleration(v, kappa, G.cant_angle(lay, s))}
        return {name: Variable(DIMS, np.ascontiguousarray(values[name]).reshape(d.size, 4),
                               {"units": u, "long_name": ln}) for name, (u, ln) in CHANNELS.items()}
