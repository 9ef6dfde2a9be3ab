"""Wheel and rail profiles: the `Profile` object and the registry of built-in profiles.

Conventions (SI, metres), each profile in its own body frame:

* **Wheel**: ``y`` is the lateral coordinate from the nominal rolling circle (taping line), positive
  toward the **field side** (away from the flange); ``z`` is the radius increment, positive where the
  radius is larger (toward the flange tip). The rolling radius at ``y`` is ``r0 + z(y)``.
  ``flange_back`` is the distance from the taping line to the flange back (0.070 m for S1002/LMA).
* **Rail**: ``y`` is the lateral coordinate from the rail centre line (through the crown), positive
  toward the **field side**; ``z`` is the depth below the crown top, positive **down** (``z(0) = 0``
  on a symmetric head). The rail is given upright; the cant is applied when it is placed.

The same wheel/rail object describes the right and the left side: the left is the mirror image.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Callable

import numpy as np

from flexrail.errors import ProfileError

if TYPE_CHECKING:
    from scipy.interpolate import CubicSpline

#: Sample spacing of the built-in profiles [m].
SAMPLE_STEP = 5e-5


@dataclass(frozen=True)
class Profile:
    """A wheel or rail profile as a smooth graph ``z(y)`` (see the module docstring for axes)."""

    name: str
    kind: str                      # "wheel" or "rail"
    y: np.ndarray                  # (n,) lateral coordinate [m], strictly increasing
    z: np.ndarray                  # (n,) wheel: radius increment [m]; rail: depth below crown [m]
    flange_back: float = 0.070     # wheel only: taping line to flange back [m]
    description: str = ""
    _spline: CubicSpline = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.kind not in ("wheel", "rail"):
            raise ProfileError(f"profile kind {self.kind!r} is not allowed; use 'wheel' or 'rail'")
        y, z = np.asarray(self.y, float), np.asarray(self.z, float)
        if y.ndim != 1 or y.shape != z.shape or y.size < 4 or np.any(np.diff(y) <= 0):
            raise ProfileError(f"profile {self.name!r}: y must be 1-D, strictly increasing, >= 4 points")
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        from scipy.interpolate import CubicSpline  # here: a run from a cached contact table needs no profile

        object.__setattr__(self, "_spline", CubicSpline(y, z))

    def height(self, y: np.ndarray | float) -> np.ndarray:
        """Profile ordinate z(y) [m]."""
        return self._spline(y)

    def slope(self, y: np.ndarray | float) -> np.ndarray:
        """dz/dy [1]."""
        return self._spline(y, 1)

    def second_derivative(self, y: np.ndarray | float) -> np.ndarray:
        """d2z/dy2 [1/m]."""
        return self._spline(y, 2)

    def curvature(self, y: np.ndarray | float) -> np.ndarray:
        """Curvature of the body surface [1/m], positive where the body is convex.

        Rail (material below, z down): convex crown has z'' > 0. Wheel (material toward the axle,
        z = radius increment): a convex tread bulges outward, z'' < 0.
        """
        d1, d2 = self.slope(y), self.second_derivative(y)
        sign = 1.0 if self.kind == "rail" else -1.0
        return sign * d2 / (1.0 + d1 * d1) ** 1.5

    @property
    def span(self) -> tuple[float, float]:
        return float(self.y[0]), float(self.y[-1])


# ---------------------------------------------------------------- registry of built-in profiles
_WHEELS: dict[str, Callable[[], Profile]] = {}
_RAILS: dict[str, Callable[[], Profile]] = {}
_ALIASES = {"UIC60": "60E1", "S1002CN": "S1002"}
_CACHE: dict[tuple[str, str], Profile] = {}


def register_profile(kind: str, name: str, builder: Callable[[], Profile]) -> None:
    """Register a built-in profile builder under ``name`` (upper case)."""
    (_WHEELS if kind == "wheel" else _RAILS)[name.upper()] = builder


def builtin_names(kind: str) -> list[str]:
    """Names of the built-in wheel or rail profiles."""
    _load_builtins()
    names = list(_WHEELS if kind == "wheel" else _RAILS)
    return names + [a for a, t in _ALIASES.items() if t in names]


def _load_builtins() -> None:
    # importing registers them; kept lazy to avoid import cycles
    from flexrail.contact import chn60, lma, rail_60e1, s1002  # noqa: F401


def _get(kind: str, name_or_path: str | Path | Profile, **file_options) -> Profile:
    if isinstance(name_or_path, Profile):
        if name_or_path.kind != kind:
            raise ProfileError(f"profile {name_or_path.name!r} is a {name_or_path.kind} profile, not a {kind}")
        return name_or_path
    _load_builtins()
    registry = _WHEELS if kind == "wheel" else _RAILS
    key = str(name_or_path).upper()
    key = _ALIASES.get(key, key)
    if key in registry:
        if (kind, key) not in _CACHE:
            _CACHE[(kind, key)] = registry[key]()
        return _CACHE[(kind, key)]
    path = Path(name_or_path)
    if path.suffix or path.exists() or "/" in str(name_or_path):
        from flexrail.contact.measured import load_profile_file

        return load_profile_file(path, kind, **file_options)
    raise ProfileError(
        f"{kind} profile {str(name_or_path)!r} is neither a built-in name ({', '.join(builtin_names(kind))}) "
        "nor a file path"
    )


def get_wheel_profile(name_or_path: str | Path | Profile, **file_options) -> Profile:
    """A wheel profile: built-in name ("S1002", "LMA") or a two-column file in mm (see measured.py)."""
    return _get("wheel", name_or_path, **file_options)


def get_rail_profile(name_or_path: str | Path | Profile, **file_options) -> Profile:
    """A rail profile: built-in name ("60E1" alias "UIC60", "CHN60") or a two-column file in mm."""
    return _get("rail", name_or_path, **file_options)


def sample_uniform(func: Callable[[np.ndarray], np.ndarray], y0: float, y1: float) -> tuple[np.ndarray, np.ndarray]:
    """Sample ``func`` (taking and returning metres) on a uniform grid of SAMPLE_STEP."""
    n = int(round((y1 - y0) / SAMPLE_STEP)) + 1
    y = np.linspace(y0, y1, n)
    return y, func(y)
