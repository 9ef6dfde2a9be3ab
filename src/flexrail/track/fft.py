"""Complex FFTs of the track kernels: pocketfft through rocket-fft's Numba interface.

``fft_inplace(a, axes, direction)`` overwrites a 1-D complex array with its unnormalised discrete
Fourier transform ``A_m = sum_i a_i exp(-+2 pi i m i / n)`` (direction > 0, forward: minus sign;
direction < 0, inverse: plus sign, no 1/n; a float, because Numba compiles a function once per literal
bool it is called with). ``axes`` is the preallocated ``np.array([0], np.uint64)`` the model carries
(``TrackModel.fft_axes``), so the call allocates no array (pocketfft keeps its plans in a cache and
a small scratch buffer per call). About 4x faster than the radix-2 loop it replaces at n = 128
(benches/bench_track.py). A test compares it with numpy.fft.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from flexrail._jit import NO_NRT
from rocket_fft import c2c


def fft_axes() -> np.ndarray:
    return np.array([0], dtype=np.uint64)


@njit(**NO_NRT, cache=True, nogil=True)
def fft_inplace(a, axes, direction):
    c2c(a, a, axes, direction > 0.0, 1.0, 1)
