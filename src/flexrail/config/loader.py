"""Loading configurations: presets, TOML files and dotted-key overrides, with clear errors.

A preset is a TOML file in ``flexrail/config/presets``. Its ``[sources]`` table maps each dotted
key to the citation of its value; it is metadata and not part of the spec. A user file may start
from a preset with a top-level ``preset = "NAME"`` key and change any field.
"""

from __future__ import annotations

import copy
import difflib
import tomllib
import typing
from importlib import resources
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from flexrail.config.names import DEFAULT_PRESET  # noqa: F401  (re-exported)
from flexrail.config.root import FlexrailSpec
from flexrail.errors import ConfigError



def preset_names() -> list[str]:
    """Names of the presets shipped with flexrail."""
    folder = resources.files("flexrail.config") / "presets"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".toml"))


def read_preset(name: str) -> dict[str, Any]:
    """The raw TOML table of a preset, ``sources`` included.

    A preset may start from another one with ``preset = "BASE"``: the base's tables (and sources)
    are merged under its own values.
    """
    if name not in preset_names():
        raise ConfigError(f"unknown preset {name!r}; available presets: {', '.join(preset_names())}")
    text = (resources.files("flexrail.config") / "presets" / f"{name}.toml").read_text()
    table = tomllib.loads(text)
    base_name = table.pop("preset", None)
    if base_name is None:
        return table
    if base_name == name:
        raise ConfigError(f"preset {name!r} names itself as its base")
    return _merge(read_preset(base_name), table)


def preset_sources(name: str) -> dict[str, str]:
    """The citation of each value of a preset, keyed by dotted path."""
    return dict(read_preset(name).get("sources", {}))


def parse_override(text: str) -> tuple[str, Any]:
    """Split ``dotted.key=value``; the value is read as TOML (number, string, bool, array)."""
    if "=" not in text:
        raise ConfigError(f"override {text!r} must have the form dotted.key=value")
    key, raw = (s.strip() for s in text.split("=", 1))
    if not key:
        raise ConfigError(f"override {text!r} has an empty key")
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw  # a bare string such as 300 km/h or S1002
    return key, value


def set_dotted(table: dict[str, Any], key: str, value: Any) -> None:
    """Set ``table[a][b][c] = value`` for ``key = 'a.b.c'``, creating sub-tables."""
    parts = key.split(".")
    node = table
    for part in parts[:-1]:
        child = node.setdefault(part, {})
        if not isinstance(child, dict):
            raise ConfigError(f"cannot set {key!r}: {part!r} is a value, not a table")
        node = child
    node[parts[-1]] = value


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    """The spec classes an annotation can hold: itself, the items of a tuple or list, the members of a union."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    for arg in typing.get_args(annotation):
        if arg is not Ellipsis:
            out += _models_in(arg)
    return out


def _known_fields(model: type[BaseModel], path: tuple[str | int, ...]) -> list[str]:
    """The field names of the spec at ``path`` (pydantic's error location): through sub-specs, list items
    (an int in the path) and tagged unions (the tag, e.g. 'weld_dip', in the path)."""
    candidates = [model]
    for part in path:
        if isinstance(part, int):
            continue
        nxt = []
        for m in candidates:
            if part in m.model_fields:
                nxt += _models_in(m.model_fields[part].annotation)
        if not nxt:  # a tagged union's tag (e.g. 'weld_dip'): the member whose kind is that tag
            nxt = [m for m in candidates
                   if "kind" in m.model_fields and part in typing.get_args(m.model_fields["kind"].annotation)]
        if not nxt:
            return []
        candidates = nxt
    return list(candidates[0].model_fields) if len(candidates) == 1 else []


def format_validation_error(exc: ValidationError, source: str) -> str:
    """One line per problem: the dotted field, the value given and what is allowed."""
    lines = [f"invalid configuration ({source}):"]
    for err in exc.errors():
        loc = tuple(err["loc"])
        dotted = ".".join(str(p) for p in loc)
        if err["type"] == "extra_forbidden":
            known = _known_fields(FlexrailSpec, loc[:-1])
            hint = difflib.get_close_matches(str(loc[-1]), known, n=1)
            extra = f"; did you mean {hint[0]!r}?" if hint else f"; known keys here: {', '.join(known)}"
            lines.append(f"  {dotted}: unknown key{extra}")
            continue
        msg = err["msg"].removeprefix("Value error, ")
        value = err.get("input")
        shown = "" if isinstance(value, dict) else f" = {value!r}"
        unit = _field_unit(loc)
        head = f"{dotted}{shown}: " if dotted else ""
        lines.append(f"  {head}{msg}" + (f" [unit {unit}]" if unit else ""))
    return "\n".join(lines)


def _field_unit(loc: tuple[Any, ...]) -> str | None:
    model: type[BaseModel] = FlexrailSpec
    for i, part in enumerate(loc):
        field = model.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return None
        annotation = field.annotation
        if i == len(loc) - 1 or not (isinstance(annotation, type) and issubclass(annotation, BaseModel)):
            extra = field.json_schema_extra
            return extra.get("unit") if isinstance(extra, dict) else None
        model = annotation
    return None


def build_spec(table: dict[str, Any], source: str) -> FlexrailSpec:
    """Validate a raw table into a :class:`FlexrailSpec`, turning errors into :class:`ConfigError`."""
    try:
        return FlexrailSpec.model_validate(table)
    except ValidationError as exc:
        raise ConfigError(format_validation_error(exc, source)) from None


def load_config(
    preset: str | None = None,
    path: str | Path | None = None,
    overrides: list[str] | tuple[str, ...] = (),
) -> FlexrailSpec:
    """Resolve a configuration from a preset or a file, then apply ``key=value`` overrides.

    With neither ``preset`` nor ``path`` the default preset (``zhong2014``) is used. A file may
    name its own base preset with ``preset = "NAME"``.
    """
    if preset is not None and path is not None:
        raise ConfigError("give either a preset or a config file, not both")
    if path is not None:
        table = _read_user_file(Path(path))
        source = str(path)
    else:
        name = preset or DEFAULT_PRESET
        table = read_preset(name)
        source = f"preset {name}"
    table = copy.deepcopy(table)
    table.pop("sources", None)
    for item in overrides:
        key, value = parse_override(item)
        set_dotted(table, key, value)
    if overrides:
        source += " with overrides " + ", ".join(overrides)
    return build_spec(table, source)


def _read_user_file(path: Path) -> dict[str, Any]:
    if not path.is_file():
        raise ConfigError(f"config file {str(path)!r} does not exist")
    try:
        user = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"config file {str(path)!r} is not valid TOML: {exc}") from None
    base_name = user.pop("preset", None)
    if base_name is None:
        return user
    if not isinstance(base_name, str):
        raise ConfigError(f"{path}: 'preset' must be a preset name string, got {base_name!r}")
    base = read_preset(base_name)
    base.pop("sources", None)
    return _merge(base, user)


def _merge(base: dict[str, Any], top: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge(out[key], value)
        else:
            out[key] = value
    return out
