"""The study file: a base configuration, axes, a combination rule, Monte Carlo seeds and metrics.

A study is a TOML file read into the frozen pydantic models below; every field has a one-line
description and errors name the field, the value and what is allowed (docs/studies.md is the
reference). Example::

    name = "speed_sweep"
    combine = "grid"

    [base]
    preset = "zhong2014"
    overrides = ["solver.duration=0.5"]

    [[axes]]
    key = "solver.speed"
    start = 200
    stop = 350
    step = 50
    unit = "km/h"

    [monte_carlo]
    seeds = 8

    [[metrics]]
    name = "max_Q"
    variable = "wheel_rail_vertical_force"
    stat = "max"
    wheelset = 1
"""

from __future__ import annotations

import difflib
import math
import re
import tomllib
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from flexrail.config.root import FlexrailSpec
from flexrail.errors import ConfigError

SEED_KEY = "excitation.irregularity.seed"
RESERVED_DIMS = ("seed", "point")
Scalar = float | int | str | bool
_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


class StudyModel(BaseModel):
    """Frozen, unknown keys refused."""

    model_config = ConfigDict(frozen=True, extra="forbid")


def D(default: Any = ..., description: str = "", **kw: Any) -> Any:
    """A study field with its one-line description (read by docs/studies.md)."""
    return Field(default, description=description, **kw)


class BaseCase(StudyModel):
    """The configuration every case starts from."""

    preset: str | None = D(None, "built-in preset name (default zhong2014 when no config is given)")
    config: str | None = D(None, "TOML config file, relative to the study file (may itself start from a preset)")
    overrides: tuple[str, ...] = D((), "dotted-key overrides applied to every case, e.g. 'solver.duration=0.5'")

    @model_validator(mode="after")
    def _one_source(self) -> "BaseCase":
        if self.preset is not None and self.config is not None:
            raise ValueError("give either base.preset or base.config, not both")
        return self


def config_field_check(key: str) -> None:
    """Refuse a dotted key that is not a field of :class:`FlexrailSpec`, suggesting the nearest."""
    model: type[BaseModel] = FlexrailSpec
    parts = key.split(".")
    for i, part in enumerate(parts):
        fields = model.model_fields
        if part not in fields:
            where = ".".join(parts[:i]) or "the top level"
            hint = difflib.get_close_matches(part, list(fields), n=1)
            extra = f"did you mean {'.'.join(parts[:i] + [hint[0]])!r}?" if hint else f"known keys at {where}: {', '.join(fields)}"
            raise ValueError(f"{key!r} is not a config field; {extra}")
        annotation = fields[part].annotation
        if not (isinstance(annotation, type) and issubclass(annotation, BaseModel)):
            if i < len(parts) - 1 and not isinstance(annotation, type):
                return  # a list or union below here: the case validation checks the rest
            if i < len(parts) - 1:
                raise ValueError(f"{key!r}: {'.'.join(parts[: i + 1])!r} is a value, not a table")
            return
        model = annotation
    raise ValueError(f"{key!r} is a table of the config; an axis needs a leaf field such as {key}.{next(iter(model.model_fields))}")


class Axis(StudyModel):
    """One study axis: a dotted config key and its values (a list, or a range)."""

    key: str = D(..., "dotted config key, e.g. solver.speed or vehicle.primary.kz")
    name: str | None = D(None, "dimension name in the metrics table (default: the last part of key)")
    values: tuple[Scalar, ...] | None = D(None, "the values, as numbers (SI, or in `unit`) or quantity strings such as '250 km/h'")
    start: float | None = D(None, "range: first value (in `unit` when given)")
    stop: float | None = D(None, "range: last value, included when the steps reach it")
    step: float | None = D(None, "range: increment (give step or num)", gt=0)
    num: int | None = D(None, "range: number of evenly spaced values from start to stop, both included", ge=2)
    unit: str | None = D(None, "unit appended to numeric values, e.g. 'km/h'; the config converts it to SI")

    @field_validator("key")
    @classmethod
    def _key(cls, key: str) -> str:
        if key == SEED_KEY:
            raise ValueError(f"{SEED_KEY!r} is set by [monte_carlo] (seeds = N or a list); do not use it as an axis")
        config_field_check(key)
        return key

    @model_validator(mode="after")
    def _values_or_range(self) -> "Axis":
        ranged = [f for f in ("start", "stop", "step", "num") if getattr(self, f) is not None]
        if self.values is not None and ranged:
            raise ValueError(f"axis {self.key!r}: give values or a range (start, stop, step|num), not both; got values and {', '.join(ranged)}")
        if self.values is None:
            if self.start is None or self.stop is None or (self.step is None) == (self.num is None):
                raise ValueError(f"axis {self.key!r}: a range needs start, stop and exactly one of step or num; got {', '.join(ranged) or 'nothing'}")
        elif not self.values:
            raise ValueError(f"axis {self.key!r}: values is empty")
        for v in self.values or ():
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(f"axis {self.key!r}: value {v!r} is not finite")
        if self.name is not None and not _NAME.match(self.name):
            raise ValueError(f"axis name {self.name!r} must be an identifier (letters, digits, _)")
        self.raw_values()  # an empty range is refused here
        return self

    @property
    def dim(self) -> str:
        """Dimension name of this axis in the metrics table."""
        return self.name or self.key.split(".")[-1]

    def raw_values(self) -> list[Scalar]:
        """The values as written (a range expanded, rounded to 12 significant digits)."""
        if self.values is not None:
            return list(self.values)
        if self.num is not None:
            grid = np.linspace(self.start, self.stop, self.num)
        else:
            n = int(math.floor((self.stop - self.start) / self.step * (1 + 1e-12) + 1e-9)) + 1
            if n < 1:
                raise ConfigError(f"axis {self.key!r}: the range start={self.start:g}, stop={self.stop:g} is empty")
            grid = self.start + self.step * np.arange(n)
        return [float(f"{v:.12g}") for v in grid]

    def override_values(self) -> list[Any]:
        """The values handed to the config: numbers get `unit` appended as a quantity string."""
        out = []
        for v in self.raw_values():
            if self.unit and isinstance(v, (int, float)) and not isinstance(v, bool):
                out.append(f"{v!r} {self.unit}")
            else:
                out.append(v)
        return out

    def labels(self) -> list[str]:
        """Human-readable value labels, e.g. '250.0 km/h'."""
        return [str(v) for v in self.override_values()]


class MonteCarlo(StudyModel):
    """Random irregularity realisations: N seeds per point, or an explicit list."""

    seeds: int | tuple[int, ...] = D(..., f"N (seeds first_seed .. first_seed+N-1) or an explicit list; sets {SEED_KEY}")
    first_seed: int = D(1, "first seed when seeds = N", ge=0)
    confidence: float = D(0.95, "level of the confidence interval of the mean over seeds (Student t)", gt=0, lt=1)

    @field_validator("seeds")
    @classmethod
    def _seeds(cls, seeds: int | tuple[int, ...]) -> int | tuple[int, ...]:
        if isinstance(seeds, int):
            if seeds < 1:
                raise ValueError(f"seeds = {seeds}: N must be >= 1")
            return seeds
        if not seeds:
            raise ValueError("seeds = []: give at least one seed")
        if any(s < 0 for s in seeds) or len(set(seeds)) != len(seeds):
            raise ValueError(f"seeds = {list(seeds)}: seeds must be distinct integers >= 0")
        return seeds

    def seed_list(self) -> list[int]:
        """The seeds, in order."""
        if isinstance(self.seeds, int):
            return list(range(self.first_seed, self.first_seed + self.seeds))
        return list(self.seeds)


class IndexInput(StudyModel):
    """An input of an index function: a result variable (with a selection), or another index of the Dataset."""

    variable: str | None = D(None, "result variable, e.g. body_acceleration")
    index: str | None = D(None, "an index called on the Dataset, e.g. carbody_acceleration")
    args: dict[str, Any] = D({}, "keyword arguments of that index ('$fb1', '@static_wheel_load' as for the metric)")
    select: dict[str, Scalar | tuple[Scalar, ...]] = D({}, "selection applied to the input, e.g. {body = 'carbody', dof = 'z'}")

    @model_validator(mode="after")
    def _one(self) -> "IndexInput":
        if (self.variable is None) == (self.index is None):
            raise ValueError("an index input needs exactly one of variable or index")
        return self


class MetricSpec(StudyModel):
    """One number per case: a statistic of a result variable, or of a flexrail.post index."""

    name: str = D(..., "column name in the metrics table (an identifier)")
    variable: str | None = D(None, "result variable, e.g. wheel_rail_vertical_force")
    ratio_to: str | None = D(None, "divide `variable` by this variable first (e.g. Y/Q: lateral by vertical force); zero denominators give NaN")
    index: str | None = D(None, "post-processing index: a function name in flexrail.post, or 'module:function'")
    args: dict[str, Any] = D({}, "keyword arguments of the index; '$fb1' (also $fs, $2fs, $fb2) is the case's characteristic frequency, '@NAME' a result attribute")
    inputs: dict[str, str | IndexInput] = D({}, "index parameters fed with result variables, e.g. {lateral = 'wheel_rail_lateral_force'}; empty: the Dataset is passed")
    output: str | None = D(None, "the output to keep when the index returns several (a Dataset or dict)")
    stat: str = D("max", "statistic over the remaining dimensions: max, min, mean, rms, std, abs_max, or any registered one")
    wheelset: int | tuple[int, ...] | None = D(None, "wheelset(s) to keep (1 = front); default all")
    side: Literal["left", "right"] | tuple[Literal["left", "right"], ...] | None = D(None, "side(s) to keep; default both")
    select: dict[str, Scalar | tuple[Scalar, ...]] = D({}, "other selections by coordinate, e.g. {body = 'carbody', dof = 'z'}")
    time_min: float | None = D(None, "[s] start of the time window (default: whole record)", ge=0)
    time_max: float | None = D(None, "[s] end of the time window", gt=0)
    units: str | None = D(None, "unit of the metric (default: from the variable's attrs)")
    description: str = D("", "free text, copied to the table attributes")

    @model_validator(mode="after")
    def _check(self) -> "MetricSpec":
        if not _NAME.match(self.name):
            raise ValueError(f"metric name {self.name!r} must be an identifier (letters, digits, _)")
        if (self.variable is None) == (self.index is None):
            raise ValueError(f"metric {self.name!r}: give exactly one of variable or index")
        if self.ratio_to is not None and self.variable is None:
            raise ValueError(f"metric {self.name!r}: ratio_to needs variable")
        if self.variable is not None and (self.args or self.inputs or self.output):
            raise ValueError(f"metric {self.name!r}: args, inputs and output belong to an index metric")
        if self.time_min is not None and self.time_max is not None and self.time_max <= self.time_min:
            raise ValueError(f"metric {self.name!r}: time_max {self.time_max} must exceed time_min {self.time_min}")
        from flexrail.sweep.metrics import STATISTICS

        if self.stat not in STATISTICS:
            raise ValueError(f"metric {self.name!r}: stat {self.stat!r} is not known; allowed: {', '.join(STATISTICS)}")
        return self


class Study(StudyModel):
    """A parameter study: base configuration x axes x seeds, and the metrics to extract."""

    name: str = D("study", "study name (default: the file name)")
    description: str = D("", "free text")
    base: BaseCase = D(BaseCase(), "the configuration every case starts from")
    axes: tuple[Axis, ...] = D((), "the study axes (none: a Monte Carlo study of the base case)")
    combine: Literal["grid", "zip"] = D("grid", "grid: every combination of the axes' values; zip: the i-th value of every axis together")
    monte_carlo: MonteCarlo | None = D(None, "seeds of the random irregularity; without it each point runs once with the base seed")
    metrics: tuple[MetricSpec, ...] = D(..., "the metrics extracted from each case", min_length=1)
    keep_results: bool = D(True, "keep each case's full result file (false: the file keeps the config and metrics only)")
    output_dir: str | None = D(None, "output folder, relative to the study file (default: NAME_results)")
    source_dir: str = D(".", "folder of the study file (set by load_study; relative paths start here)")

    @model_validator(mode="after")
    def _check(self) -> "Study":
        dims = [a.dim for a in self.axes]
        for d in dims:
            if dims.count(d) > 1:
                raise ValueError(f"two axes have the dimension name {d!r}; give one of them name = '...'")
            if d in RESERVED_DIMS:
                raise ValueError(f"axis dimension name {d!r} is reserved; give the axis another name")
        keys = [a.key for a in self.axes]
        if len(set(keys)) != len(keys):
            raise ValueError(f"an axis key appears twice in {keys}")
        if self.combine == "zip" and len({len(a.raw_values()) for a in self.axes}) > 1:
            lengths = ", ".join(f"{a.key}: {len(a.raw_values())}" for a in self.axes)
            raise ValueError(f"combine = 'zip' needs axes of equal length; got {lengths}")
        names = [m.name for m in self.metrics]
        for n in names:
            if names.count(n) > 1:
                raise ValueError(f"metric name {n!r} appears twice")
            if n in ("case_id", "status") or n in dims:
                raise ValueError(f"metric name {n!r} is reserved (case_id, status, axis names)")
        return self

    def seeds(self) -> list[int] | None:
        """The Monte Carlo seeds, or None (each point runs with the base config's seed)."""
        return self.monte_carlo.seed_list() if self.monte_carlo else None

    @property
    def confidence(self) -> float:
        return self.monte_carlo.confidence if self.monte_carlo else 0.95

    def resolve_path(self, path: str) -> Path:
        """A path of the study file, relative to its folder."""
        p = Path(path).expanduser()
        return p if p.is_absolute() else Path(self.source_dir) / p

    def default_output(self) -> Path:
        return self.resolve_path(self.output_dir or f"{self.name}_results")


def _format_error(exc: ValidationError, source: str) -> str:
    lines = [f"invalid study ({source}):"]
    errors = exc.errors()
    # an error inside a list also fails the list's length rule (pydantic drops the bad item): keep the inner one
    inner = [tuple(e["loc"]) for e in errors]
    errors = [e for e in errors if not (e["type"] == "too_short"
                                        and any(len(o) > len(e["loc"]) and o[:len(e["loc"])] == tuple(e["loc"]) for o in inner))]
    for err in errors:
        dotted = ".".join(str(p) for p in err["loc"]) or "(top level)"
        msg = err["msg"].removeprefix("Value error, ")
        if err["type"] == "extra_forbidden":
            lines.append(f"  {dotted}: unknown key")
            continue
        value = err.get("input")
        shown = "" if isinstance(value, dict) else f" = {value!r}"
        lines.append(f"  {dotted}{shown}: {msg}")
    return "\n".join(lines)


def study_from_dict(table: dict[str, Any], source: str = "study", source_dir: str | Path = ".") -> Study:
    """Validate a study table, raising :class:`ConfigError` with one line per problem."""
    table = dict(table)
    table.setdefault("source_dir", str(source_dir))
    try:
        return Study.model_validate(table)
    except ValidationError as exc:
        raise ConfigError(_format_error(exc, source)) from None


def load_study(path: str | Path) -> Study:
    """Read a study TOML file."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"study file {str(path)!r} does not exist")
    try:
        table = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"study file {str(path)!r} is not valid TOML: {exc}") from None
    table.setdefault("name", path.stem)
    return study_from_dict(table, source=str(path), source_dir=path.parent.resolve())
