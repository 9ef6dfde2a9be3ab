"""Curved track (issue 15): layout geometry, quasi-static quantities, the curve's terms in the time loop.

The ``[[track.layout]]`` spec (flexrail.config.layout), the layout geometry along s
(:mod:`flexrail.curve.geometry`), the quasi-static quantities (:mod:`flexrail.curve.quasi_static`), the
curvilinear equations as the kernel applies them (:mod:`flexrail.curve.kernel`) and the curving indices
(:mod:`flexrail.post.curving`). Theory: docs/theory/curves.md.
"""
