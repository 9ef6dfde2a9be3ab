"""Post-processing of result Datasets: spectra, stages, filters, safety and comfort indices.

Pure functions on xarray DataArrays (SI in, SI out); importing this package also registers the
``.flexrail`` accessor on Datasets and DataArrays. Definitions and sources: docs/theory/post.md.

The functions are imported lazily (SciPy's signal module alone takes about a second to import):
``flexrail.post.psd`` or ``from flexrail.post import psd`` loads :mod:`flexrail.post.spectra` then.
"""

from flexrail._lazy import attach as _attach
from flexrail.post import accessor as _accessor  # noqa: F401  (registers ds.flexrail / da.flexrail)

_NAMES = {
    "PostSpec": "config.post",
    "PostError": "_checks", "limits_of": "_checks",
    "carbody_acceleration": "comfort", "sperling_grade": "comfort", "sperling_index": "comfort",
    "sperling_weighting": "comfort",
    "angle_of_attack": "curving", "quasi_static_value": "curving", "sliding_derailment_quotient": "curving",
    "sum_y_ratio": "curving", "wheelset_positions": "curving",
    "CurvingRow": "curving_summary", "curving_summary": "curving_summary", "quasi_static_means": "curving_summary",
    "curving_rows": "curving_table",
    "bandpass": "filters", "lowpass": "filters", "sliding_mean": "filters", "sliding_rms": "filters",
    "IndexResult": "indices", "comfort_indices": "indices", "exceeded_warnings": "indices",
    "record_warnings": "indices", "safety_indices": "indices",
    "derailment_quotient": "safety", "lateral_axle_force": "safety", "nadal_limit": "safety",
    "outward_lateral_force": "safety", "prudhomme_limit": "safety", "static_wheel_load": "safety",
    "wheel_unloading_ratio": "safety",
    "amplitude_spectrum": "spectra", "component_at": "spectra", "psd": "spectra",
    "characteristic_frequencies": "stages", "settling_time": "stages", "stage": "stages",
    "stage_boundary": "stages", "window": "stages",
    "markdown_table": "summary", "signal_statistics": "summary", "summary_table": "summary", "write_csv": "summary",
}
__getattr__, __dir__ = _attach(
    __name__, {k: ("flexrail.config.post" if v == "config.post" else f"flexrail.post.{v}") for k, v in _NAMES.items()},
    submodules=("accessor", "comfort", "curving", "curving_summary", "curving_table", "filters", "indices", "safety", "spectra", "stages", "summary"))

__all__ = sorted(_NAMES)
