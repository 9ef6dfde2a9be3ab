"""xarray accessors: ``ds.flexrail.psd("wheel_rail_vertical_force", ...)`` and ``da.flexrail.psd(...)``.

Thin wrappers over the pure functions of :mod:`flexrail.post`; registered on import of flexrail.post
(and of flexrail.results, so every Dataset that flexrail returns has it). The post modules (SciPy)
are imported on the first call of a method, not when the accessor is registered.
"""

from __future__ import annotations

import importlib

import xarray as xr


class _LazyModule:
    """``flexrail.post.NAME``, imported on first attribute access."""

    def __init__(self, name: str):
        self._name = f"flexrail.post.{name}"

    def __getattr__(self, attr: str):
        return getattr(importlib.import_module(self._name), attr)


comfort, curving_summary, filters, indices, safety, spectra, stages = (_LazyModule(m) for m in (
    "comfort", "curving_summary", "filters", "indices", "safety", "spectra", "stages"))
_checks = _LazyModule("_checks")


def limits_of(ds):
    return _checks.limits_of(ds)


def require_var(ds, name):
    return _checks.require_var(ds, name)


@xr.register_dataarray_accessor("flexrail")
class FlexrailDataArrayAccessor:
    """Spectra and filters of one result variable."""

    def __init__(self, da: xr.DataArray):
        self._da = da

    def amplitude_spectrum(self, **kw) -> xr.DataArray:
        return spectra.amplitude_spectrum(self._da, **kw)

    def psd(self, **kw) -> xr.DataArray:
        return spectra.psd(self._da, **kw)

    def component_at(self, frequency: float, **kw) -> xr.DataArray:
        return spectra.component_at(self._da, frequency, **kw)

    def lowpass(self, cutoff: float, order: int = 4) -> xr.DataArray:
        return filters.lowpass(self._da, cutoff, order)

    def bandpass(self, low: float, high: float, order: int = 4) -> xr.DataArray:
        return filters.bandpass(self._da, low, high, order)

    def sliding_mean(self, length: float, by: str = "distance") -> xr.DataArray:
        return filters.sliding_mean(self._da, length, by)

    def window(self, start=None, stop=None, by: str = "time") -> xr.DataArray:
        return stages.window(self._da, start, stop, by=by)


@xr.register_dataset_accessor("flexrail")
class FlexrailDatasetAccessor:
    """Result-level helpers that need the run's attributes (config, static load)."""

    def __init__(self, ds: xr.Dataset):
        self._ds = ds

    def _var(self, name: str) -> xr.DataArray:
        return require_var(self._ds, name)

    def psd(self, name: str, **kw) -> xr.DataArray:
        return spectra.psd(self._var(name), **kw)

    def amplitude_spectrum(self, name: str, **kw) -> xr.DataArray:
        return spectra.amplitude_spectrum(self._var(name), **kw)

    def component_at(self, name: str, frequency: float | str, **kw) -> xr.DataArray:
        """``frequency`` in Hz, or a name of :meth:`frequencies` ('fs', '2fs', 'fb1', 'fb2')."""
        f = self.frequencies()[frequency] if isinstance(frequency, str) else frequency
        return spectra.component_at(self._var(name), f, **kw)

    def frequencies(self) -> dict[str, float]:
        return stages.characteristic_frequencies(self._ds)

    @property
    def limits(self):
        return limits_of(self._ds)

    def stage(self, which: str, boundary: float | None = None) -> xr.Dataset:
        b = stages.stage_boundary(self._ds, self.limits) if boundary is None else boundary
        return stages.stage(self._ds, which, b)

    def window(self, start=None, stop=None, by: str = "distance") -> xr.Dataset:
        return stages.window(self._ds, start, stop, by=by)

    def derailment_quotient(self, signed: bool = False) -> xr.DataArray:
        return safety.derailment_quotient(self._var("wheel_rail_lateral_force"),
                                          self._var("wheel_rail_vertical_force"), signed=signed)

    def wheel_unloading_ratio(self, form: str = "static") -> xr.DataArray:
        return safety.wheel_unloading_ratio(self._var("wheel_rail_vertical_force"),
                                            safety.static_wheel_load(self._ds), form=form)

    def lateral_axle_force(self) -> xr.DataArray:
        return safety.lateral_axle_force(self._var("wheel_rail_lateral_force"))

    def carbody_acceleration(self, direction: str, **point) -> xr.DataArray:
        return comfort.carbody_acceleration(self._ds, direction, **point)

    def sperling(self, direction: str, **point) -> xr.DataArray:
        acc = comfort.carbody_acceleration(self._ds, direction, **point)
        return comfort.sperling_index(acc, direction, self.limits.sperling_band)

    def indices(self) -> list:
        return indices.safety_indices(self._ds) + indices.comfort_indices(self._ds)

    def warnings(self) -> list[str]:
        return indices.record_warnings(self._ds) + indices.exceeded_warnings(self.indices())

    def curving(self, trim: float | None = None) -> list:
        """The curving summary of a run on a curved layout (flexrail.post.curving_summary)."""
        return curving_summary.curving_summary(self._ds, self.limits, trim)
