"""Left and right rail irregularity arrays for the coupled simulation.

Combination (docs/references.md [Kang2014]), with Zhai's axes (x forward, y to the right, z DOWN):

    rail_L,z = vertical - cross_level/2      rail_R,z = vertical + cross_level/2
    rail_L,y = alignment - gauge/2           rail_R,y = alignment + gauge/2

so vertical > 0 lowers both rails (a dip), alignment > 0 shifts the track to the right, a positive
cross level (a height difference in m) puts the right rail lower than the left one, and a positive
gauge irregularity widens the gauge. Rail defects are added to the vertical rows of the rails
they sit on.

Layout of ``z`` (float64, shape (8, n), uniform grid x_i = x0 + i dx):

    0 left vertical [m]   1 right vertical [m]   2 left lateral [m]   3 right lateral [m]
    4..7 the same four differentiated along x [1] (velocity input: dz/dt = V dz/dx)
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from flexrail import cache
from flexrail.errors import ConfigError
from flexrail.excitation.defects import add_rail_defects
from flexrail.excitation.measured import load_measured, measured_on_grid
from flexrail.excitation.sampling import components_on_grid
from flexrail.excitation.spectra import spectrum_for

ROWS = (
    "left_vertical", "right_vertical", "left_lateral", "right_lateral",
    "left_vertical_slope", "right_vertical_slope", "left_lateral_slope", "right_lateral_slope",
)


def grid_points(x_start: float, length: float, dx: float) -> int:
    """Number of points of the grid x0 + i dx that covers [x_start, x_start + length]."""
    if not (dx > 0 and length >= 0 and math.isfinite(x_start)):
        raise ConfigError(f"need dx > 0, length >= 0 and a finite x_start; got dx={dx}, length={length}, x_start={x_start}")
    return int(math.ceil(length / dx - 1e-9)) + 1


def combine_rails(comp: np.ndarray) -> np.ndarray:
    """Rail rows (8, n) from components (2, 4, n) ordered vertical, alignment, cross_level, gauge."""
    z = np.empty((8, comp.shape[2]))
    for d in range(2):  # 0 = values, 1 = derivatives
        v, a, c, g = comp[d]
        z[4 * d + 0] = v - 0.5 * c
        z[4 * d + 1] = v + 0.5 * c
        z[4 * d + 2] = a - 0.5 * g
        z[4 * d + 3] = a + 0.5 * g
    return z


class RandomComponents(NamedTuple):
    """A cache entry of :func:`random_components`."""

    comp: np.ndarray  # (2, 4, n) [value m, d/dx 1] x (vertical, alignment, cross_level, gauge) x points


def random_components(irr, x0: float, n: int, dx: float) -> np.ndarray:
    """The random irregularity's components (2, 4, n) before ``irr.scale``, through the set-up cache.

    The series costs ~0.1 s per component and 1000 m (flexrail.excitation.sampling); the key is
    the IrregularitySpec JSON (less ``scale``), the grid and the sources of ``excitation``/``config``.
    """
    grid = repr((float(x0), int(n), float(dx)))
    key = cache.entry_key("irregularity", ("excitation", "config"), irr.model_dump_json(exclude={"scale"}), grid)
    build = lambda: RandomComponents(  # noqa: E731
        components_on_grid(spectrum_for(irr), (irr.wavelength_min, irr.wavelength_max), irr.seed, x0, n, dx))
    return cache.cached("irregularity", key, RandomComponents, build).comp


def irregularity_components(irr, x0: float, n: int, dx: float) -> np.ndarray:
    """The four components (2, 4, n) [value m, d/dx 1] of an IrregularitySpec on the grid."""
    band = (irr.wavelength_min, irr.wavelength_max)
    if irr.kind == "none" or irr.scale == 0.0:
        return np.zeros((2, 4, n))
    if irr.kind == "random":
        comp = random_components(irr, x0, n, dx)
    else:
        meas = load_measured(irr.file, irr.measured_value_unit)
        x = x0 + dx * np.arange(n)
        comp = measured_on_grid(meas, x, band if irr.measured_band_filter else None, irr.sample_spacing)
    return comp * irr.scale


def rail_irregularity_arrays(excitation_spec, x_start: float, length: float, dx: float):
    """(x0, dx, z): rail irregularities plus rail defects on x_i = x_start + i dx covering the run.

    ``excitation_spec`` is an ExcitationSpec (a FlexrailSpec is accepted too). z is (8, n), see the
    module docstring. The same spec gives the same values at the same x for any x_start, length or
    dx (random kind: exact series evaluation).
    """
    spec = getattr(excitation_spec, "excitation", excitation_spec)
    n = grid_points(x_start, length, dx)
    comp = irregularity_components(spec.irregularity, float(x_start), n, float(dx))
    z = combine_rails(comp)
    add_rail_defects(spec, float(x_start) + float(dx) * np.arange(n), z)
    return float(x_start), float(dx), z


@njit(**NO_NRT, cache=True)
def irregularity_at(x0, dx, z, x, out):
    """Linear interpolation of z (8, n) at x into out[8]; returns 0 inside, 1 if clamped to an end."""
    n = z.shape[1]
    u = (x - x0) / dx
    flag = 0
    if u <= 0.0:
        j, t = 0, 0.0
        flag = 1 if u < 0.0 else 0
    elif u >= n - 1:
        j, t = n - 2, 1.0
        flag = 1 if u > n - 1 else 0
    else:
        j = int(math.floor(u))
        t = u - j
    if n == 1:
        for r in range(8):
            out[r] = z[r, 0]
        return flag
    for r in range(8):
        out[r] = (1.0 - t) * z[r, j] + t * z[r, j + 1]
    return flag
