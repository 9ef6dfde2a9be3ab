"""Track irregularity spectra (docs/references.md, irregularity), one-sided, with explicit units.

Every spectrum is exposed in one internal form: the one-sided PSD ``S(f)`` in m^2/(1/m) of the
spatial frequency f = 1/wavelength (1/m). Cross level is always the HEIGHT DIFFERENCE between the
rails (m), also for the German spectrum whose published cross-level PSD is of an angle
(rad^2/(rad/m)); there the height PSD is (2b)^2 times the angle PSD with the spectrum's own
b = 0.75 m. Conversions: S_f(f) = 2 pi S_Omega(Omega) with Omega = 2 pi f (rad/m); the published
("native") forms are available through :meth:`Spectrum.native` with their units in
:attr:`Spectrum.native_units`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from flexrail.config.excitation import SPECTRUM_NAMES
from flexrail.errors import ConfigError

COMPONENTS = ("vertical", "alignment", "cross_level", "gauge")
PSD_UNITS = "m^2/(1/m)"
PSD_OMEGA_UNITS = "m^2/(rad/m)"
TWO_PI = 2.0 * math.pi

# --- Chinese high-speed ballastless track, TB/T 3352-2014 (docs/references.md [TBT3352]) ----------
# S(f) = A_i / f^n_i on the i-th segment between breakpoints; S in mm^2/(1/m), f in 1/m.
CHINA_HSR = {
    "vertical": ((0.0187, 0.0474, 0.1533), (1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4), (3.3891, 1.9271, 1.3643, 3.4516)),
    "alignment": ((0.0450, 0.1234), (3.9513e-3, 1.1047e-2, 7.5633e-4), (1.8670, 1.5354, 2.8171)),
    "cross_level": ((0.0258, 0.1163), (3.6148e-3, 4.3685e-2, 4.5867e-3), (1.7278, 1.0461, 2.0939)),
    "gauge": ((0.1090, 0.2938), (5.4978e-2, 5.0701e-3, 1.8778e-4), (0.8282, 1.9037, 4.5948)),
}

# --- German high-speed, low/high disturbance (docs/references.md [GermanSpectra]) -----------------
# Omega in rad/m, S in m^2/(rad/m); A in m^2 rad/m. The cross-level PSD is of the angle (rad).
GERMAN_OMEGA_C, GERMAN_OMEGA_R, GERMAN_OMEGA_S, GERMAN_B = 0.8246, 0.0206, 0.4380, 0.75
GERMAN = {"german_low": (4.032e-7, 2.119e-7, 0.532e-7), "german_high": (10.80e-7, 6.125e-7, 1.032e-7)}

# --- US FRA classes 1-6 (docs/references.md [FriesCoffey1990]) ------------------------------------
# Omega in rad/m, S in cm^2/(rad/m) with A in cm^2 rad/m; k = 0.25, Omega_c = 0.8245 rad/m.
# Vertical A_v: published ([LeiNoda2002] [V]). A_a and Omega_s: docs/references.md [FriesCoffey1990] [M], not confirmed
# against a retrieved primary source (see docs/theory/excitation.md, "FRA provenance").
FRA_K, FRA_OMEGA_C = 0.25, 0.8245
FRA_AV = (1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339)
FRA_AA = (3.3634, 1.2107, 0.4128, 0.3027, 0.0762, 0.0339)
FRA_OMEGA_S = (0.6046, 0.9308, 0.8520, 1.1312, 0.8209, 0.4380)


@dataclass(frozen=True)
class ComponentPSD:
    """S(f) of one component: call with f in 1/m, get m^2/(1/m) (one-sided)."""

    spectrum: "Spectrum"
    component: str
    units: str = PSD_UNITS

    def __call__(self, f):
        return self.spectrum.psd(self.component, f)


@dataclass(frozen=True)
class Spectrum:
    """A named set of four one-sided PSDs (see module docstring for units and forms)."""

    name: str
    description: str
    source: str
    _psd_f: dict[str, Callable[[np.ndarray], np.ndarray]] = field(repr=False)
    _native: dict[str, Callable[[np.ndarray], np.ndarray]] = field(repr=False)
    native_units: dict[str, str] = field(repr=False)
    native_variable: str = "f"  # "f" (1/m) or "Omega" (rad/m)
    breakpoints: dict[str, tuple[float, ...]] = field(default_factory=dict, repr=False)
    verified: dict[str, bool] = field(default_factory=dict)
    components: tuple[str, ...] = COMPONENTS
    units: str = PSD_UNITS

    def _check(self, component: str) -> None:
        if component not in COMPONENTS:
            raise ConfigError(f"unknown irregularity component {component!r}; allowed: {', '.join(COMPONENTS)}")

    def psd(self, component: str, f) -> np.ndarray:
        """One-sided S(f) [m^2/(1/m)] at spatial frequency f [1/m] (0 for f <= 0)."""
        self._check(component)
        f = np.asarray(f, dtype=float)
        out = np.zeros(f.shape)
        pos = f > 0
        out[pos] = self._psd_f[component](f[pos])
        return out

    def psd_omega(self, component: str, omega) -> np.ndarray:
        """One-sided S(Omega) [m^2/(rad/m)] at Omega [rad/m]: S_f(Omega/2pi) / (2pi)."""
        return self.psd(component, np.asarray(omega, dtype=float) / TWO_PI) / TWO_PI

    def native(self, component: str, x) -> np.ndarray:
        """The PSD in its published form and units (``native_units``, variable ``native_variable``)."""
        self._check(component)
        return np.asarray(self._native[component](np.asarray(x, dtype=float)), dtype=float)

    def __getitem__(self, component: str) -> ComponentPSD:
        self._check(component)
        return ComponentPSD(self, component)

    def band_variance(self, component: str, band: tuple[float, float]) -> float:
        """Integral of S(f) over the wavelength band (lambda_min, lambda_max) [m^2] (scipy quad)."""
        from scipy.integrate import quad  # here, not at the top: a run never needs it (0.3 s of import)

        lam_min, lam_max = band
        lo, hi = 1.0 / lam_max, 1.0 / lam_min
        pts = [p for p in self.breakpoints.get(component, ()) if lo < p < hi]
        value, _ = quad(lambda f: float(self.psd(component, f)), lo, hi, points=pts or None, limit=400)
        return value

    def band_rms(self, component: str, band: tuple[float, float]) -> float:
        """RMS [m] of the component limited to the wavelength band: sqrt of :meth:`band_variance`."""
        return math.sqrt(self.band_variance(component, band))


def _china() -> Spectrum:
    def make(comp):
        brk, amp, exp = CHINA_HSR[comp]

        def s_mm2(f):
            i = np.searchsorted(np.asarray(brk), f, side="right")
            return np.asarray(amp)[i] / f ** np.asarray(exp)[i]

        return s_mm2

    native = {c: make(c) for c in COMPONENTS}
    psd = {c: (lambda f, g=native[c]: 1e-6 * g(f)) for c in COMPONENTS}
    return Spectrum(
        "china_hsr", "Chinese high-speed ballastless track spectrum (TB/T 3352-2014)",
        "Kang Xi, Liu Xiubo et al., China Railway Science 35(2) 2014, adopted in TB/T 3352-2014 (docs/references.md [Kang2014])",
        psd, native, {c: "mm^2/(1/m)" for c in COMPONENTS}, "f",
        breakpoints={c: CHINA_HSR[c][0] for c in COMPONENTS}, verified={c: True for c in COMPONENTS},
    )


def _german(name: str) -> Spectrum:
    av, aa, ag = GERMAN[name]
    oc2, or2, os2 = GERMAN_OMEGA_C**2, GERMAN_OMEGA_R**2, GERMAN_OMEGA_S**2

    def base(w):
        return oc2 / ((w**2 + or2) * (w**2 + oc2))

    native = {
        "vertical": lambda w: av * base(w),
        "alignment": lambda w: aa * base(w),
        "cross_level": lambda w: (av / GERMAN_B**2) * base(w) * w**2 / (w**2 + os2),  # angle, rad^2/(rad/m)
        "gauge": lambda w: ag * base(w) * w**2 / (w**2 + os2),
    }
    height = {"cross_level": (2.0 * GERMAN_B) ** 2}
    psd = {c: (lambda f, g=native[c], k=height.get(c, 1.0): k * TWO_PI * g(TWO_PI * f)) for c in COMPONENTS}
    units = {c: "m^2/(rad/m)" for c in COMPONENTS} | {"cross_level": "rad^2/(rad/m) (angle; height = 2b x angle, b = 0.75 m)"}
    level = "low" if name == "german_low" else "high"
    return Spectrum(
        name, f"German high-speed track spectrum, {level} disturbance",
        "German high-speed spectra (docs/references.md [GermanSpectra]; Omega_c = 0.8246, Omega_r = 0.0206, Omega_s = 0.4380 rad/m, b = 0.75 m)",
        psd, native, units, "Omega", verified={c: True for c in COMPONENTS},
    )


def _fra(cls: int) -> Spectrum:
    av, aa, os_ = FRA_AV[cls - 1], FRA_AA[cls - 1], FRA_OMEGA_S[cls - 1]
    oc2, os2, k = FRA_OMEGA_C**2, os_**2, FRA_K
    native = {  # cm^2/(rad/m)
        "vertical": lambda w: k * av * oc2 / (w**2 * (w**2 + oc2)),
        "alignment": lambda w: k * aa * oc2 / (w**2 * (w**2 + oc2)),
        "cross_level": lambda w: 4.0 * k * av * oc2 / ((w**2 + oc2) * (w**2 + os2)),
        "gauge": lambda w: 4.0 * k * av * oc2 / ((w**2 + oc2) * (w**2 + os2)),
    }
    psd = {c: (lambda f, g=native[c]: 1e-4 * TWO_PI * g(TWO_PI * f)) for c in COMPONENTS}
    return Spectrum(
        f"fra_class{cls}", f"US FRA track class {cls} spectrum",
        "US FRA spectra (docs/references.md [FriesCoffey1990]): vertical published; alignment/cross-level/gauge coefficients UNVERIFIED",
        psd, native, {c: "cm^2/(rad/m)" for c in COMPONENTS}, "Omega",
        verified={"vertical": True, "alignment": False, "cross_level": False, "gauge": False},
    )


def _flat(rms: float, band: tuple[float, float]) -> Spectrum:
    lam_min, lam_max = band
    lo, hi = 1.0 / lam_max, 1.0 / lam_min
    level = rms**2 / (hi - lo)

    def s(f):
        return np.where((f >= lo) & (f <= hi), level, 0.0)

    return Spectrum(
        "flat", f"band-limited flat spectrum, RMS {rms:g} m per component over {lam_min:g}-{lam_max:g} m",
        "flexrail: S = rms^2 / (1/lambda_min - 1/lambda_max) inside the band, 0 outside",
        {c: s for c in COMPONENTS}, {c: s for c in COMPONENTS}, {c: PSD_UNITS for c in COMPONENTS}, "f",
        breakpoints={c: (lo, hi) for c in COMPONENTS}, verified={c: True for c in COMPONENTS},
    )


def spectrum(name: str, *, rms: float | None = None, band: tuple[float, float] | None = None) -> Spectrum:
    """The spectrum called ``name`` (one of :data:`SPECTRUM_NAMES`).

    ``flat`` needs ``rms`` [m] and the wavelength ``band`` (lambda_min, lambda_max) [m].
    """
    if name == "china_hsr":
        return _china()
    if name in GERMAN:
        return _german(name)
    if name.startswith("fra_class") and name[9:] in {"1", "2", "3", "4", "5", "6"}:
        return _fra(int(name[9:]))
    if name == "flat":
        if rms is None or band is None or rms <= 0 or not 0 < band[0] < band[1]:
            raise ConfigError(f"spectrum 'flat' needs rms > 0 and band = (lambda_min, lambda_max) with 0 < min < max; got rms={rms}, band={band}")
        return _flat(float(rms), (float(band[0]), float(band[1])))
    raise ConfigError(f"unknown spectrum {name!r}; allowed: {', '.join(SPECTRUM_NAMES)}")


def spectrum_for(irr) -> Spectrum:
    """The spectrum an :class:`~flexrail.config.excitation.IrregularitySpec` asks for."""
    return spectrum(irr.spectrum, rms=irr.flat_rms, band=(irr.wavelength_min, irr.wavelength_max))
