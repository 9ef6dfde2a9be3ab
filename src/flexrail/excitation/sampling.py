"""Random irregularity samples by a trigonometric (spectral-representation) series.

    z(x) = sum_k a_k cos(2 pi f_k x + phi_k),   a_k = sqrt(2 S(f_k) w_k)

(docs/references.md [Shinozuka1972]). Reproducibility: the frequency bins are the fixed global grid
[j, j+1) * FREQUENCY_STEP (j = 0, 1, ...) clipped to the band [1/lambda_max, 1/lambda_min]; w_k is
the clipped bin width, f_k a uniformly random point inside the clipped bin and phi_k ~ U(0, 2 pi).
The random numbers of bin j are the j-th pair of a PCG64 stream seeded with (seed, component), so
the track depends only on (spectrum, band, seed): not on the run start, length, sample spacing or
time step, and a wider band keeps the common bins unchanged. Evaluation is exact at any x (no
interpolation); the derivative dz/dx is the analytic derivative of the series.
"""

from __future__ import annotations

import math
import numpy as np
from numba import njit

from flexrail.excitation.spectra import COMPONENTS, Spectrum

FREQUENCY_STEP = 1.0 / 4096.0  # 1/m: bin width of the series (line spacing ~ 2.4e-4 1/m)
_ANCHOR = 256  # recompute cos/sin directly every _ANCHOR samples (rotation recurrence between)
_BLOCK = 4  # terms evaluated side by side (the full block is written out for 4)


def _stream(seed: int, component: str, n_bins: int) -> np.ndarray:
    """(n_bins, 2) uniform numbers of bins 0..n_bins-1; prefix-stable in n_bins."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([int(seed), COMPONENTS.index(component)])))
    return rng.random((n_bins, 2))


def series_coefficients(spec: Spectrum, component: str, band: tuple[float, float], seed: int):
    """Frequencies f_k [1/m], amplitudes a_k [m] and phases phi_k [rad] of the series (cached)."""
    key = (spec.name, spec.description, component, float(band[0]), float(band[1]), int(seed))
    return _coefficients_cached(key, spec)


_CACHE: dict = {}  # key -> (freq, amp, phase); a spectrum is identified by name + description


def _coefficients_cached(key, spec: Spectrum):
    if key in _CACHE:
        return _CACHE[key]
    _, _, component, lam_min, lam_max, seed = key
    lo, hi = 1.0 / lam_max, 1.0 / lam_min
    j0, j1 = int(math.floor(lo / FREQUENCY_STEP)), int(math.ceil(hi / FREQUENCY_STEP))
    u = _stream(seed, component, j1)[j0:j1]
    left = np.maximum(np.arange(j0, j1) * FREQUENCY_STEP, lo)
    right = np.minimum(np.arange(j0 + 1, j1 + 1) * FREQUENCY_STEP, hi)
    width = right - left
    keep = width > 0
    left, width, u = left[keep], width[keep], u[keep]
    freq = left + u[:, 0] * width
    amp = np.sqrt(2.0 * spec.psd(component, freq) * width)
    phase = 2.0 * math.pi * u[:, 1]
    out = (freq, amp, phase)
    for arr in out:
        arr.setflags(write=False)
    if len(_CACHE) > 64:
        _CACHE.clear()
    _CACHE[key] = out
    return out


def series_variance(spec: Spectrum, component: str, band: tuple[float, float], seed: int) -> float:
    """Exact mean square of the infinite-length series, sum a_k^2 / 2 [m^2]."""
    _, amp, _ = series_coefficients(spec, component, band, seed)
    return float(0.5 * np.sum(amp**2))


@njit(cache=True)
def _series_on_grid(x0, dx, n, freq, amp, phase, z, dz):
    """Add the series and its x-derivative on x_i = x0 + i dx into z[n], dz[n].

    Terms go in blocks of _BLOCK: their rotation recurrences are independent, so the CPU runs
    them side by side (the single recurrence is latency-bound). Every term is evaluated by the
    same operations as one at a time, and z[j], dz[j] still add the terms in ascending k: the
    result is bit for bit that of the term-by-term loop (tests/excitation/test_exc_sampling.py).
    """
    nk = freq.size
    w = np.empty(_BLOCK)
    a = np.empty(_BLOCK)
    aw = np.empty(_BLOCK)
    cd = np.empty(_BLOCK)
    sd = np.empty(_BLOCK)
    c = np.empty(_BLOCK)
    s = np.empty(_BLOCK)
    for k0 in range(0, nk, _BLOCK):
        nb = min(_BLOCK, nk - k0)
        for b in range(nb):
            w[b] = 2.0 * math.pi * freq[k0 + b]
            a[b] = amp[k0 + b]
            aw[b] = a[b] * w[b]
            cd[b] = math.cos(w[b] * dx)
            sd[b] = math.sin(w[b] * dx)
        i = 0
        while i < n:
            for b in range(nb):
                th = w[b] * (x0 + i * dx) + phase[k0 + b]
                c[b] = math.cos(th)
                s[b] = math.sin(th)
            m = min(n, i + _ANCHOR)
            if nb == _BLOCK:  # written out: the four states stay in registers
                a0, a1, a2, a3 = a[0], a[1], a[2], a[3]
                w0, w1, w2, w3 = aw[0], aw[1], aw[2], aw[3]
                p0, p1, p2, p3 = cd[0], cd[1], cd[2], cd[3]
                q0, q1, q2, q3 = sd[0], sd[1], sd[2], sd[3]
                c0, c1, c2, c3 = c[0], c[1], c[2], c[3]
                s0, s1, s2, s3 = s[0], s[1], s[2], s[3]
                for j in range(i, m):
                    zj = z[j]
                    zj += a0 * c0
                    zj += a1 * c1
                    zj += a2 * c2
                    zj += a3 * c3
                    z[j] = zj
                    dj = dz[j]
                    dj -= w0 * s0
                    dj -= w1 * s1
                    dj -= w2 * s2
                    dj -= w3 * s3
                    dz[j] = dj
                    c0, s0 = c0 * p0 - s0 * q0, s0 * p0 + c0 * q0
                    c1, s1 = c1 * p1 - s1 * q1, s1 * p1 + c1 * q1
                    c2, s2 = c2 * p2 - s2 * q2, s2 * p2 + c2 * q2
                    c3, s3 = c3 * p3 - s3 * q3, s3 * p3 + c3 * q3
            else:
                for j in range(i, m):
                    for b in range(nb):
                        z[j] += a[b] * c[b]
                        dz[j] -= aw[b] * s[b]
                        c[b], s[b] = c[b] * cd[b] - s[b] * sd[b], s[b] * cd[b] + c[b] * sd[b]
            i = m


def component_on_grid(spec: Spectrum, component: str, band, seed: int, x0: float, n: int, dx: float):
    """The component and its derivative on x_i = x0 + i dx, i < n: two float64 arrays (n,), [m], [1]."""
    freq, amp, phase = series_coefficients(spec, component, band, seed)
    z = np.zeros(n)
    dz = np.zeros(n)
    _series_on_grid(float(x0), float(dx), int(n), freq, amp, phase, z, dz)
    return z, dz


def components_on_grid(spec: Spectrum, band, seed: int, x0: float, n: int, dx: float) -> np.ndarray:
    """All four components, shape (2, 4, n): [value, d/dx] x COMPONENTS x points."""
    out = np.empty((2, len(COMPONENTS), n))
    for c, name in enumerate(COMPONENTS):
        out[0, c], out[1, c] = component_on_grid(spec, name, band, seed, x0, n, dx)
    return out
