"""One validation stage: everything about a run that can be known before the time loop.

:func:`validate` checks a configuration in this order and collects every problem it finds:

1. field bounds and cross-field rules (the pydantic spec, re-validated);
2. the track layout (a curved ``track.layout`` is refused until the time loop integrates curves) and the
   output channels (``output.channels``);
3. the run size (irregularity samples);
4. defects (after the start and the fade-in of the irregularity, wheelsets and flat lengths);
5. the profiles (built-in names or readable, usable files) and their placement;
6. the contact table's range (the wheel keeps a contact on the rail at every corner of the table);
7. the measured irregularity file (readable, covering the run);
8. the output file or folder (it can be written);
9. the model build and the stability bound of the time step
   (:func:`flexrail.solver.stability.check_time_step`), skipped while earlier checks fail or with
   ``stability=False``.

``flexrail config check``, ``run``, ``compare`` and ``sweep`` (per case) call it, so a case that
``config check`` passes is not refused by ``run`` before its time loop starts. Every problem is a
:class:`~flexrail.errors.FlexrailError` naming the field, the value and what is allowed; a numerical
failure while building the model (an unphysical value overflowing an eigenproblem) is reported as
a :class:`~flexrail.errors.ConfigError` that names the values furthest from the default preset.
"""

from __future__ import annotations

import math
import os
import tempfile
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

import numpy as np

from flexrail.errors import ConfigError, FlexrailError, InputFileError, ProfileError

MAX_IRREGULARITY_SAMPLES = 2e7  # 8 rows x 8 bytes each: 1.3 GB
FAR_FACTOR = 1e3  # a value this many times above or below the preset's is named as a suspect


@dataclass(frozen=True)
class Check:
    """One check of :func:`validate`: its name, whether it passed, and what was found."""

    name: str
    ok: bool
    detail: str


@dataclass
class ValidationReport:
    """What :func:`validate` checked, the problems found and the stability bound (when checked)."""

    spec: Any
    output: str | None = None
    checks: list[Check] = field(default_factory=list)
    errors: list[FlexrailError] = field(default_factory=list)
    stability: Any = None  # flexrail.solver.stability.StabilityBound, None when not checked
    simulation: Any = None  # the built flexrail.solver.build.Simulation, None when not built

    @property
    def ok(self) -> bool:
        return not self.errors

    def raise_for_errors(self) -> ValidationReport:
        """Raise the problem found (one), or a :class:`ConfigError` listing all of them; else return self."""
        if not self.errors:
            return self
        if len(self.errors) == 1:
            raise self.errors[0]
        raise ConfigError(f"{len(self.errors)} problems:\n" + "\n".join(f"- {e}" for e in self.errors))

    def lines(self) -> list[str]:
        """One line per check: ``ok`` or ``FAILED``, its name and detail."""
        return [f"  {'ok' if c.ok else 'FAILED':<6} {c.name}: {c.detail}" for c in self.checks]

    def _run(self, name: str, fn: Callable[[], str]) -> bool:
        try:
            detail = fn()
        except FlexrailError as exc:
            self.checks.append(Check(name, False, str(exc).splitlines()[0] if str(exc) else type(exc).__name__))
            self.errors.append(exc)
            return False
        self.checks.append(Check(name, True, detail))
        return True

    def _skip(self, name: str, why: str) -> None:
        self.checks.append(Check(name, True, f"not checked ({why})"))


def validate(spec, output: str | Path | None = None, *, stability: bool = True,
             output_kind: str = "file") -> ValidationReport:
    """Check ``spec`` (a :class:`~flexrail.config.FlexrailSpec`) and ``output`` before a run.

    ``output`` is the result file (``output_kind='file'``) or folder (``'directory'``) the run
    will write; None: not checked. ``stability=False`` skips the model build and the stability
    bound (about 1 s per new track or vehicle), so only the checks that need no model are made.
    Problems are collected in the report; call :meth:`ValidationReport.raise_for_errors` to raise.
    """
    report = ValidationReport(spec, None if output is None else str(output))
    if not report._run("fields and cross-field rules", lambda: _fields(spec)):
        return report  # the other checks assume a valid spec
    report._run("track layout", lambda: _layout(spec))
    report._run("output channels", lambda: _channels(spec))
    report._run("run size", lambda: _run_size(spec))
    report._run("defects", lambda: _defects(spec))
    geometry: list[Any] = []
    if report._run("profiles", lambda: _profiles(spec, geometry)):
        report._run("contact table range", lambda: _table_range(spec, geometry[0]))
    else:
        report._skip("contact table range", "the profiles failed")
    report._run("measured irregularity file", lambda: _measured(spec))
    if output is None:
        report._skip("output", "no output path given")
    else:
        report._run(f"output {output_kind}", lambda: check_output_path(output, output_kind))
    if not stability:
        report._skip("model build and stability bound", "stability=False")
    elif report.errors:
        report._skip("model build and stability bound", "fix the problems above first")
    else:
        report._run("model build and stability bound", lambda: _stability(spec, report))
    return report


def check(spec, output: str | Path | None = None, **options) -> ValidationReport:
    """:func:`validate` and raise the problems found (the run commands' gate)."""
    return validate(spec, output, **options).raise_for_errors()


# --- the checks -----------------------------------------------------------------------------------

def _fields(spec) -> str:
    from pydantic import ValidationError

    from flexrail.config.loader import format_validation_error
    from flexrail.config.root import FlexrailSpec

    if not isinstance(spec, FlexrailSpec):
        raise ConfigError(f"validate() needs a FlexrailSpec (use flexrail.load_config), got {type(spec).__name__}")
    try:
        FlexrailSpec.model_validate(spec.model_dump())  # catches a spec made with model_construct/model_copy
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, spec.name)) from None
    return f"all values within their bounds and cross-field rules ({spec.name})"


def _layout(spec) -> str:
    from flexrail.curve.describe import describe_layout

    return describe_layout(spec)


def _channels(spec) -> str:
    from flexrail.results.dataset import channel_names, check_channels

    check_channels(spec.output.channels)
    n = len(spec.output.channels) or len(channel_names())
    return f"{n} channel(s) recorded" + ("" if spec.output.channels else " (all)")


def run_end(spec) -> float:
    """Last track position the irregularity record must cover [m] (as flexrail.solver.build)."""
    from flexrail.solver.build import front_start

    return front_start(spec) + spec.solver.speed * spec.solver.duration + 2.0


def _run_size(spec) -> str:
    s, irr = spec.solver, spec.excitation.irregularity
    n_steps = s.duration / s.time_step
    n_samples = run_end(spec) / irr.sample_spacing
    if n_samples > MAX_IRREGULARITY_SAMPLES:
        raise ConfigError(
            f"excitation.irregularity.sample_spacing = {irr.sample_spacing:g} m over the {run_end(spec):.4g} m the run "
            f"covers (solver.duration = {s.duration:g} s at solver.speed = {s.speed:g} m/s) gives {n_samples:.3g} "
            f"samples per row; at most {MAX_IRREGULARITY_SAMPLES:.0e} are allowed: use a coarser sample_spacing "
            "or a shorter run")
    return f"{n_steps:.6g} time steps, {n_samples:.6g} irregularity samples over {run_end(spec):.5g} m"


def _defects(spec) -> str:
    from flexrail.excitation.defects import wheel_defect_arrays
    from flexrail.solver.build import _check_defects, defect_region_start

    defects = spec.excitation.defects
    if not defects:
        return "none"
    x_begin = defect_region_start(spec)
    _check_defects(spec, x_begin)
    wheel_defect_arrays(spec.excitation, spec.vehicle.geometry.wheel_radius, n_theta=256)
    return f"{len(defects)} defect(s); rail defects after the fade-in (x >= {x_begin:.2f} m)"


def _profile(kind: str, spec) -> Any:
    from flexrail.contact.profiles import builtin_names, get_rail_profile, get_wheel_profile

    c = spec.contact
    key = f"contact.{kind}_profile"
    name = c.wheel_profile if kind == "wheel" else c.rail_profile
    if "\x00" in name:
        raise ProfileError(f"{key} = {name!r}: a file name cannot contain a NUL character")
    allowed = f"a built-in name ({', '.join(builtin_names(kind))}) or a two-column profile file [mm]"
    if not name.strip():
        raise ProfileError(f"{key} = {name!r}: give {allowed}")
    try:
        if kind == "wheel":
            return get_wheel_profile(name, flange_back=c.wheel_flange_back_offset)
        return get_rail_profile(name)
    except FlexrailError as exc:
        raise ProfileError(f"{key} = {name!r}: {exc}") from None
    except (OSError, ValueError, IndexError, ArithmeticError) as exc:  # anything a garbage file may cause
        raise ProfileError(f"{key} = {name!r}: the profile cannot be used ({type(exc).__name__}: {exc}); "
                           f"give {allowed}") from None


def _profiles(spec, out: list) -> str:
    from flexrail.contact.geometry import place_pair

    wheel, rail = _profile("wheel", spec), _profile("rail", spec)
    c, g = spec.contact, spec.vehicle.geometry
    try:
        geo = place_pair(wheel, rail, cant=c.rail_cant, gauge=c.gauge, flange_back_spacing=c.flange_back_spacing,
                         wheel_radius=g.wheel_radius, half_rolling_circle_distance=g.half_rolling_circle_distance)
    except FlexrailError as exc:
        raise ProfileError(f"contact.wheel_profile = {c.wheel_profile!r}, contact.rail_profile = {c.rail_profile!r}: "
                           f"the pair cannot be placed: {exc}") from None
    except (ValueError, IndexError, ArithmeticError) as exc:
        raise ProfileError(
            f"contact.wheel_profile = {c.wheel_profile!r}, contact.rail_profile = {c.rail_profile!r}: the pair cannot "
            f"be placed at contact.gauge = {c.gauge:g} m, contact.rail_cant = {c.rail_cant:g} ({exc})") from None
    out.append(geo)
    return f"wheel {c.wheel_profile}, rail {c.rail_profile}, placed at gauge {c.gauge:g} m"


def _table_range(spec, geo) -> str:
    from flexrail.contact.geometry import F_GAP, NO_CONTACT_GAP, P_R0, contact_points

    c = spec.contact
    r0 = geo.params[P_R0]
    for q in (-c.table_lateral_range, 0.0, c.table_lateral_range):
        for roll in (-c.table_roll_range, c.table_roll_range):
            try:
                out = contact_points(geo, 1, q + r0 * math.sin(roll), roll)
            except (ValueError, IndexError, ArithmeticError) as exc:
                out = np.full((2, F_GAP + 1), np.nan)
                cause = f" ({exc})"
            else:
                cause = ""
            gaps = out[:, F_GAP]
            if not (np.all(np.isfinite(out[:, : F_GAP + 1])) and np.any(gaps < 0.5 * NO_CONTACT_GAP)):
                raise ConfigError(
                    f"contact.table_lateral_range = {c.table_lateral_range:g} m, contact.table_roll_range = "
                    f"{c.table_roll_range:g} rad: at the table corner dy = {q * 1e3:+.1f} mm, roll = {roll * 1e3:+.1f} "
                    f"mrad the wheel has no contact on the rail profile{cause}; lower the ranges or use profiles "
                    "that cover them")
    return (f"+-{c.table_lateral_range * 1e3:g} mm x +-{c.table_roll_range * 1e3:g} mrad, contact found at the "
            "corners")


def _measured(spec) -> str:
    from flexrail.excitation.measured import load_measured

    irr = spec.excitation.irregularity
    if irr.kind != "measured":
        return f"not used (kind = {irr.kind})"
    key = "excitation.irregularity.file"
    if "\x00" in irr.file:
        raise InputFileError(f"{key} = {irr.file!r}: a file name cannot contain a NUL character")
    try:
        meas = load_measured(irr.file, irr.measured_value_unit)
        meas.covers(0.0, run_end(spec))
    except FlexrailError as exc:
        raise InputFileError(f"{key} = {irr.file!r}: {exc}") from None
    except (OSError, ValueError, IndexError, ArithmeticError) as exc:
        raise InputFileError(f"{key} = {irr.file!r}: the file cannot be used ({type(exc).__name__}: {exc})") from None
    return f"{irr.file}: {meas.distance.size} rows covering x = {meas.distance[0]:g}..{meas.distance[-1]:g} m"


def check_output_path(path: str | Path, kind: str = "file") -> str:
    """Refuse an output ``path`` that cannot be written, before any work is done.

    ``kind='file'``: ``path`` must not be a folder, and its folder must exist and be writable or be
    creatable (its nearest existing parent is a writable folder). ``kind='directory'``: ``path``
    must be a writable folder or creatable. Writability is tried with a temporary file (removed),
    so read-only file systems and /proc are caught as well as permissions.
    """
    text = str(path)
    what = "output file" if kind == "file" else "output folder"
    if not text.strip() or "\x00" in text:
        raise InputFileError(f"{what} {text!r}: give a file name" + (" without NUL characters" if text.strip() else ""))
    p = Path(path).expanduser()
    try:
        if kind == "file" and p.is_dir():
            raise InputFileError(f"{what} {text!r} is a folder; give a file name such as {str(p / 'results.nc')!r}")
        if kind == "directory" and p.exists() and not p.is_dir():
            raise InputFileError(f"{what} {text!r} exists and is not a folder")
        folder = p if kind == "directory" else p.parent
        existing = folder
        while not existing.exists():
            if existing.parent == existing:
                break
            existing = existing.parent
        if not existing.is_dir():
            raise InputFileError(f"{what} {text!r}: {str(existing)!r} is a file, not a folder, so it cannot be created")
        try:
            fd, tmp = tempfile.mkstemp(prefix=".flexrail-write-test.", dir=existing)
        except OSError as exc:
            raise InputFileError(f"{what} {text!r} cannot be written: folder {str(existing)!r} is not writable "
                                 f"({exc.strerror or exc}); choose another path with -o/--output or output.path") from None
        os.close(fd)
        os.unlink(tmp)
    except InputFileError:
        raise
    except (OSError, ValueError) as exc:
        raise InputFileError(f"{what} {text!r} cannot be used: {exc}") from None
    return f"{text} can be written" + ("" if existing == folder else f" (folder {str(folder)!r} will be created)")


def _numerically(spec, what: str, fn, *args):
    """``fn(*args)``; a numerical failure (not a FlexrailError) becomes a clear message naming ``what``."""
    try:
        return fn(*args)
    except FlexrailError:
        raise
    except (ValueError, IndexError, ArithmeticError, MemoryError, np.linalg.LinAlgError) as exc:
        raise numerical_failure(spec, what, exc) from None


def _stability(spec, report: ValidationReport) -> str:
    from flexrail.solver.build import build_simulation
    from flexrail.solver.stability import check_time_step

    sim = _numerically(spec, "building the model", build_simulation, spec)
    report.simulation = sim
    bound = _numerically(spec, "the stability bound", check_time_step, sim)
    report.stability = bound
    return (f"solver.time_step = {spec.solver.time_step:g} s <= dt_max = {bound.dt_max:.4g} s "
            f"(set by the {bound.source}; omega_max = {bound.omega_max / 2 / math.pi:.4g} Hz)")


# --- naming the suspect values of a numerical failure ---------------------------------------------

@lru_cache(maxsize=1)
def _reference_values() -> dict[str, Any]:
    from flexrail.config import load_config
    from flexrail.config.introspect import leaf_values

    return dict(leaf_values(load_config()))


def suspect_values(spec, factor: float = FAR_FACTOR) -> list[str]:
    """``path = value (preset: ref)`` of the numbers furthest (more than ``factor`` x) from the default preset."""
    from flexrail.config.introspect import leaf_values

    ref = _reference_values()
    far = []
    for path, value in leaf_values(spec):
        r = ref.get(path)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not isinstance(r, (int, float)):
            continue
        if value == r:
            continue
        if r == 0 or value == 0:
            score = math.inf if abs(value - r) > 0 else 0.0
        else:
            score = abs(math.log10(abs(value / r)))
        if score >= math.log10(factor):
            far.append((score, f"{path} = {value:g} (preset: {r:g})"))
    far.sort(key=lambda t: -t[0])
    return [text for _, text in far[:4]]


def numerical_failure(spec, stage: str, exc: BaseException) -> ConfigError:
    """A :class:`ConfigError` for a numerical failure while preparing a run, naming the suspect values."""
    suspects = suspect_values(spec)
    if suspects:
        cause = "most likely an unphysical value, far from the default preset: " + "; ".join(suspects)
    else:
        cause = "no value is more than 1000x from the default preset's"
    return ConfigError(
        f"{stage} failed numerically ({type(exc).__name__}: {exc}); {cause}. Check these values; if they are "
        "physical, this is a bug: please report it with --debug output")
