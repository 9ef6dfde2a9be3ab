"""Random samples against independent references: Welch PSD, quad band integrals, statistics.

References: the published spectra written out in exc_reference_formulas (not flexrail's code),
``scipy.signal.welch`` / ``periodogram`` and ``scipy.integrate.quad``.
"""

import math

import numpy as np
import pytest
from numba import njit
from scipy.integrate import quad
from scipy.signal import periodogram, welch

from flexrail.config.excitation import IrregularitySpec
from flexrail.excitation import COMPONENTS, rail_irregularity_arrays, sample, series_variance, spectrum
from flexrail.excitation.sampling import _ANCHOR, component_on_grid, series_coefficients

from exc_reference_formulas import CHINA, china_formula, fra_f, german_height_f

BAND = (1.0, 20.0)  # the paper's wavelength band [m]
F_LO, F_HI = 1 / BAND[1], 1 / BAND[0]
N, DX = 2**17, 0.1  # 13.1 km at 0.1 m (10 samples per shortest wavelength)


def reference(name, comp):
    """Independent S(f) [m^2/(1/m)] of the published formula, vectorised over f."""
    if name == "china_hsr":
        return np.vectorize(lambda f: china_formula(comp, f))
    if name.startswith("german"):
        return np.vectorize(lambda f: german_height_f(name, comp, f))
    return np.vectorize(lambda f: fra_f(int(name[-1]), comp, f))


def band_variance(name, comp):
    pts = [p for p in CHINA[comp][0] if F_LO < p < F_HI] if name == "china_hsr" else None
    return quad(lambda f: float(reference(name, comp)(f)), F_LO, F_HI, points=pts, limit=200)[0]


def series_variance_relative_std(freq, amp, length):
    """Relative std, over the random phases, of the mean square of sum a_k cos(2 pi f_k x + phi_k)
    over ``length``: the cross terms j != k average to a_j a_k sinc((f_j - f_k) L) cos(psi_jk)/2,
    so Var = 1/4 sum_{j != k} a_j^2 a_k^2 sinc^2((f_j - f_k) L)."""
    var = 0.0
    for i in range(0, freq.size, 512):
        m = (amp[i:i + 512, None] * amp[None, :]) ** 2 * np.sinc((freq[i:i + 512, None] - freq[None, :]) * length) ** 2
        m[np.arange(m.shape[0]), i + np.arange(m.shape[0])] = 0.0
        var += m.sum()
    return math.sqrt(0.25 * var) / (0.5 * np.sum(amp**2))


def variance_relative_std(name, comp, length):
    """Relative std of the sample variance of a Gaussian process over ``length``: sqrt(int S^2 df / L) / int S df."""
    s2 = quad(lambda f: float(reference(name, comp)(f)) ** 2, F_LO, F_HI, limit=200)[0]
    return math.sqrt(s2 / length) / band_variance(name, comp)


CASES = [("china_hsr", c) for c in COMPONENTS] + [("german_low", "cross_level"), ("fra_class4", "alignment")]


@pytest.fixture(scope="module")
def long_samples():
    """Component records (N,) per case: China through the public ``sample``, others per component."""
    ds = sample(IrregularitySpec(spectrum="china_hsr", seed=7, sample_spacing=DX), (N - 1) * DX)
    out = {("china_hsr", c): ds[c].values for c in COMPONENTS}
    for name, comp in CASES[4:]:
        out[(name, comp)] = component_on_grid(spectrum(name), comp, BAND, 7, 0.0, N, DX)[0]
    return out


@pytest.mark.parametrize("case", CASES)
def test_welch_psd_matches_target_in_band(long_samples, case):
    """Median Welch/target within +-10 % (issue 5); docs/references.md [FR-SpectraRMS] asks 1 +- 0.05, also checked.

    Welch (Hann, 4096 points = 410 m, 63 segments) has ~18 % scatter per bin, so the median over
    the ~390 in-band bins is within a few %; 2 bins are left out at each band edge (main lobe).
    """
    z = long_samples[case]
    f, p = welch(z, fs=1 / DX, nperseg=4096, window="hann")
    inside = (f > F_LO + 2 * f[1]) & (f < F_HI - 2 * f[1])
    ratio = p[inside] / reference(*case)(f[inside])
    assert abs(np.median(ratio) - 1.0) < 0.05


@pytest.mark.parametrize("case", CASES)
def test_no_energy_outside_band(long_samples, case):
    """Hann periodogram of the whole record: power beyond 10 bins (7.6e-4 1/m) of the band edges
    is below 1e-5 of the total (Hann side lobes fall as k^-6 in power: 10 bins give ~1e-6)."""
    z = long_samples[case]
    f, p = periodogram(z, fs=1 / DX, window="hann")
    margin = 10 * f[1]
    out = (f < F_LO - margin) | (f > F_HI + margin)
    assert p[out].sum() / p.sum() < 1e-5


@pytest.mark.parametrize("case", CASES)
def test_sample_rms_matches_band_integral(long_samples, case):
    """Sample RMS vs sqrt(quad of S over the band) within 3 % (issue 5).

    Statistical basis: the series has fixed amplitudes and random phases, so the sample mean
    square of a 13.1 km record scatters only through the cross terms (series_variance_relative_std,
    0.7-1.2 % here; the RMS half of that). The test first checks that 3 % is at least 3 sigma.
    """
    rms_ref = math.sqrt(band_variance(*case))
    freq, amp, _ = series_coefficients(spectrum(case[0]), case[1], BAND, 7)
    sigma_rms = 0.5 * series_variance_relative_std(freq, amp, N * DX)
    assert 3 * sigma_rms < 0.03
    assert np.std(long_samples[case]) == pytest.approx(rms_ref, rel=0.03)


@pytest.mark.parametrize("case", CASES)
def test_series_variance_equals_band_integral(case):
    """The infinite-length variance sum a_k^2/2 is a stratified quadrature of int S df: 0.2 %."""
    name, comp = case
    assert series_variance(spectrum(name), comp, BAND, 3) == pytest.approx(band_variance(*case), rel=2e-3)


def test_seeds_are_independent(long_samples):
    """Correlation of two seeds (and of two components of one seed) within 4 sigma of 0, with
    sigma = sqrt(int S^2 df / (2 L)) / int S df for independent Gaussian records of length L."""
    name, comp = "china_hsr", "vertical"
    a = long_samples[(name, comp)]
    b = component_on_grid(spectrum(name), comp, BAND, 8, 0.0, N, DX)[0]
    sigma = variance_relative_std(name, comp, N * DX) / math.sqrt(2)
    assert abs(np.corrcoef(a, b)[0, 1]) < 4 * sigma
    c = long_samples[(name, "alignment")]
    assert abs(np.corrcoef(a, c)[0, 1]) < 4 * sigma


def test_same_seed_same_track_for_any_start_length_and_spacing():
    """Same seed: the same values at the same x whatever x_start, length or dx, and equal to a direct
    numpy evaluation of sum a_k cos(2 pi f_k x + phi_k). Tolerance 1e-9 of the RMS: the kernel's
    rotation recurrence is re-anchored every 64 samples, so round-off is ~64 eps sum|a_k| ~ 1e-12 RMS."""
    spec = IrregularitySpec(seed=5)
    _, _, z1 = rail_irregularity_arrays(_exc(spec), 0.0, 200.0, 0.05)
    _, _, z2 = rail_irregularity_arrays(_exc(spec), 123.4, 20.0, 0.0125)
    x2 = 123.4 + 0.0125 * np.arange(z2.shape[1])
    common = np.round(x2 / 0.05, 6) % 1 == 0
    idx = np.rint(x2[common] / 0.05).astype(int)
    rms = z1[0].std()
    assert np.max(np.abs(z2[:, common] - z1[:, idx])) < 1e-9 * rms
    freq, amp, phase = series_coefficients(spectrum("china_hsr"), "alignment", BAND, 5)
    x = np.array([-3.3, 0.0, 17.77, 123.4 + 0.0125 * 17])
    direct = (amp[:, None] * np.cos(2 * np.pi * freq[:, None] * x[None] + phase[:, None])).sum(axis=0)
    ds = sample(spec, 1.0, x_start=x[2], dx=0.01)
    assert ds["alignment"].values[0] == pytest.approx(direct[2], abs=1e-9 * rms)
    assert np.abs(sample(spec, 0.0, x_start=x[0])["alignment"].values[0] - direct[0]) < 1e-9 * rms


def _exc(irr):
    from flexrail.config.excitation import ExcitationSpec

    return ExcitationSpec(irregularity=irr)


def test_derivative_is_dz_dx():
    """Series derivative vs central differences at h = 1e-3 m (error (2 pi f)^2 h^2 / 6 < 1e-5)."""
    sp = spectrum("german_high")
    x0, h = 50.0, 1e-3
    z, dz = component_on_grid(sp, "vertical", BAND, 2, x0, 4001, h)
    fd = (z[2:] - z[:-2]) / (2 * h)
    assert np.max(np.abs(fd - dz[1:-1])) < 1e-4 * np.max(np.abs(dz))


def test_band_change_keeps_the_common_frequencies():
    """Bins are on a fixed global grid with per-bin random numbers: a wider band adds lines only."""
    sp = spectrum("china_hsr")
    f1, a1, p1 = series_coefficients(sp, "gauge", (1.0, 20.0), 4)
    f2, a2, p2 = series_coefficients(sp, "gauge", (0.5, 20.0), 4)
    n = f1.size - 1  # the last bin of the narrow band is clipped there
    np.testing.assert_array_equal(f1[:n], f2[:n])
    np.testing.assert_array_equal(p1[:n], p2[:n])


@njit(cache=False)
def _term_by_term(x0, dx, n, freq, amp, phase, z, dz):
    """The series one term at a time (the kernel before it went in blocks of four)."""
    for k in range(freq.size):
        w = 2.0 * math.pi * freq[k]
        a = amp[k]
        cd = math.cos(w * dx)
        sd = math.sin(w * dx)
        i = 0
        while i < n:
            th = w * (x0 + i * dx) + phase[k]
            c = math.cos(th)
            s = math.sin(th)
            m = min(n, i + _ANCHOR)
            for j in range(i, m):
                z[j] += a * c
                dz[j] -= a * w * s
                c, s = c * cd - s * sd, s * cd + c * sd
            i = m


@pytest.mark.parametrize("n_terms, n, x0, dx", [(0, 10, 0.0, 0.1), (1, 5, 0.3, 0.1), (4, 64, 0.0, 0.5),
                                                (7, 130, -2.0, 0.07), (13, 1000, 12.3, 0.05), (400, 2500, 1.0, 0.05)])
def test_blocked_series_is_bit_for_bit_the_term_by_term_sum(n_terms, n, x0, dx):
    from flexrail.excitation.sampling import _series_on_grid

    freq, amp, phase = series_coefficients(spectrum("china_hsr"), "alignment", BAND, 3)
    assert freq.size >= n_terms
    args = (freq[:n_terms], amp[:n_terms], phase[:n_terms])
    ref, got = (np.full(n, 1e-3), np.full(n, -2e-4)), (np.full(n, 1e-3), np.full(n, -2e-4))  # adds into z, dz
    _term_by_term(x0, dx, n, *args, *ref)
    _series_on_grid(x0, dx, n, *args, *got)
    for r, g in zip(ref, got):
        assert np.array_equal(r.view(np.uint64), g.view(np.uint64))


def test_series_on_grid_matches_direct_evaluation():
    # Independent reference: each term's cos and sin evaluated directly at every point (NumPy). The kernel
    # rotates them from a direct value every _ANCHOR (256) points; each rotation adds a relative error of
    # about 1e-16, so after 256 of them a term is off by < 1e-13 of its amplitude, and 3892 terms of random
    # phase add up to < 1e-11 of the series' rms [measured: 2e-13].
    from flexrail.excitation.sampling import _series_on_grid

    freq, amp, phase = series_coefficients(spectrum("china_hsr"), "alignment", BAND, 3)
    n, x0, dx = 3000, 37.0, 0.05
    x = x0 + dx * np.arange(n)
    th = 2 * np.pi * freq[:, None] * x[None, :] + phase[:, None]
    z_ref = np.sum(amp[:, None] * np.cos(th), axis=0)
    dz_ref = -np.sum((amp * 2 * np.pi * freq)[:, None] * np.sin(th), axis=0)
    z, dz = np.zeros(n), np.zeros(n)
    _series_on_grid(x0, dx, n, freq, amp, phase, z, dz)
    assert np.max(np.abs(z - z_ref)) < 1e-11 * np.std(z_ref)
    assert np.max(np.abs(dz - dz_ref)) < 1e-11 * np.std(dz_ref)
