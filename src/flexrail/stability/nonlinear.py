"""Nonlinear critical speed: runs at a sequence of speeds from a lateral kink onto ideal track.

Each run (docs/theory/stability.md): the coupled model of the spec (flexible track, the nonlinear
contact and creep law, the nonlinear yaw dampers) at one speed, on an ideal track that carries a
single lateral kink (``excitation.defects`` kind ``lateral_kink``, both rails, a cosine bump of
amplitude A and length L) just after the start. After the whole vehicle has passed the kink the
wheelsets' lateral motion either decays or settles on a limit cycle:

* ``limit_cycle_amplitude``: half the peak-to-peak lateral displacement of the wheelsets (the
  largest of the four) in the last ``window`` seconds of the run;
* ``decay_ratio``: that amplitude over the one in the window before it (< 1: decaying);
* a run *hunts* when the amplitude is at least ``HUNTING_AMPLITUDE`` and the ratio at least
  ``HUNTING_RATIO`` (a settled or growing oscillation);
* ``sum_y_rms``: EN 14363's running-stability quantity, the sum of the guiding forces of a wheelset
  Sigma Y = Y_left + Y_right, band-pass filtered f0 +- 2 Hz about the run's hunting frequency f0
  (``frequency``: the spectral peak of the wheelsets' lateral motion after the kink), its sliding
  rms over 100 m of track, the largest over the wheelsets and the record after the kink; its limit
  is (Sigma Y)_rms,lim = (10 + 2 Q0 / 3) / 2 kN, Q0 the static wheel load in kN (half of the
  track-shifting limit 10 + 2 Q0 / 3 kN on Sigma Y over 2 m; docs/references.md [EN14363]).

The nonlinear critical speed is the lowest speed of the sequence at which the vehicle hunts, all
lower speeds decaying (``refine`` bisects further between the two). The runs go through the Dask
study runner (:func:`flexrail.sweep.run`), one case per speed; ``workers=0`` runs them in this process.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HUNTING_AMPLITUDE = 0.5e-3  # [m] least limit-cycle amplitude counted as hunting
HUNTING_RATIO = 0.95  # least ratio of the last window's amplitude to the one before
HALF_BAND = 2.0  # [Hz] EN 14363: Sigma Y band-passed f0 +- 2 Hz about the hunting frequency f0
SLIDING = 100.0  # [m] EN 14363 sliding window of the rms
METRICS = ("amplitude", "decay", "sum_y_rms", "frequency")
FLANGE_TIME_STEP = 5e-5  # [s] step of the reruns of runs that broke down (flange contact)
FLANGE_TABLE = (0.05, 0.08)  # [m], [rad] least contact-table ranges of those reruns (0.03 / 0.04 is too small at 275-300 km/h)


# --- the metrics (called by the study runner on each case's Dataset) ----------------------------
def _lateral(ds):
    return ds.wheelset_displacement.sel(wheelset_dof="y")


def _amplitude(y, t0, t1) -> float:
    w = y.sel(time=slice(t0, t1))
    if w.sizes["time"] < 2:
        return float("nan")
    return float(((w.max("time") - w.min("time")) / 2).max())


def limit_cycle_amplitude(ds, window: float = 1.0):
    """Half peak-to-peak lateral displacement [m] of the wheelsets in the last ``window`` s (largest)."""
    import xarray as xr

    t = ds.time.values
    return xr.DataArray(_amplitude(_lateral(ds), t[-1] - window, t[-1]), attrs={"units": "m"})


def decay_ratio(ds, window: float = 1.0):
    """Amplitude in the last ``window`` s over the amplitude in the ``window`` s before [1]."""
    import xarray as xr

    t = ds.time.values
    y = _lateral(ds)
    late, early = _amplitude(y, t[-1] - window, t[-1]), _amplitude(y, t[-1] - 2 * window, t[-1] - window)
    return xr.DataArray(late / early if early > 0 else float("nan"), attrs={"units": "1"})


def hunting_frequency(ds, after: float = 0.0, lo: float = 0.5, hi: float = 20.0) -> float:
    """f0 [Hz]: the peak of the spectrum of the lateral displacement of the wheelset that moves most,
    over the record where the front wheelset is beyond ``after`` [m] (Hann window, 16x zero padding,
    peak searched in ``lo``-``hi`` Hz). NaN when the record is too short or still."""
    y = _lateral(ds).where(ds.distance >= after, drop=True)
    t = y.time.values
    if t.size < 16:
        return float("nan")
    x = np.asarray(y.transpose("time", ...).values, dtype=float).reshape(t.size, -1)
    x = x - x.mean(axis=0)
    x = x[:, int(np.argmax(x.std(axis=0)))]
    if not np.any(x):
        return float("nan")
    dt = float(np.median(np.diff(t)))
    n = 16 * t.size
    spec = np.abs(np.fft.rfft(x * np.hanning(t.size), n))
    f = np.fft.rfftfreq(n, dt)
    band = (f >= lo) & (f <= hi)
    if not band.any():
        return float("nan")
    return float(f[band][np.argmax(spec[band])])


def sum_y_rms(ds, after: float = 0.0, low: float | None = None, high: float | None = None, length: float = SLIDING,
              half_width: float = HALF_BAND):
    """Largest sliding rms [N] of Sigma Y (band-passed, over ``length`` m) of the wheelsets, over the
    record where the front wheelset is beyond ``after`` [m], the record's last 1 / low left out (the
    filter's end transient). The band is EN 14363's f0 +- ``half_width``
    Hz about the hunting frequency f0 of the run (:func:`hunting_frequency`; the lower edge kept at
    0.2 Hz or above), unless ``low`` and ``high`` [Hz] are given."""
    import xarray as xr

    from flexrail.post.filters import bandpass, sliding_rms

    if low is None or high is None:
        f0 = hunting_frequency(ds, after)
        if not np.isfinite(f0):
            return xr.DataArray(float("nan"), attrs={"units": "N"})
        low, high = max(0.2, f0 - half_width), f0 + half_width
    sy = ds.wheel_rail_lateral_force.sum("side")
    rms = sliding_rms(bandpass(sy, low, high), length)
    # the sliding rms is left out over the record's last 1 / low: the band-pass filter's impulse response
    # lasts about that long (its lowest pole), and so does its end transient (zero phase, odd extension)
    rms = rms.where((ds.distance >= after) & (ds.time <= float(ds.time[-1]) - 1.0 / low))
    value = float(rms.max()) if np.isfinite(rms).any() else float("nan")
    return xr.DataArray(value, attrs={"units": "N", "band_hz": [float(low), float(high)]})


def frequency(ds, after: float = 0.0):
    """The study metric of :func:`hunting_frequency` [Hz]."""
    import xarray as xr

    return xr.DataArray(hunting_frequency(ds, after), attrs={"units": "Hz"})


def en14363_limit(static_wheel_load: float) -> float:
    """(Sigma Y)_rms,lim = (10 + 2 Q0 / 3) / 2 kN [N] for the static wheel load Q0 [N]."""
    return 0.5 * (10e3 + 2.0 * static_wheel_load / 3.0)


# --- the run plan ---------------------------------------------------------------------------------
@dataclass
class Disturbance:
    """The lateral kink and the run length."""

    amplitude: float = 3e-3  # [m]
    length: float = 20.0  # [m]
    duration: float = 8.0  # [s] of each run
    # [s] judged at the end of the run: two windows; 2 s spans the beating of the wheelsets' irregular
    # limit cycles in flange contact (a 1 s window aliases it: ratios 0.5 - 1.9 window to window)
    window: float = 2.0
    time_step: float | None = None  # [s] None: the spec's
    # a run that breaks down at that step (SimulationDiverged, e.g. the near-Nyquist diagnosis of flange
    # contact at an explicit step too coarse for it) is run again once at this step; flange contact is
    # converged at 5e-5 s with the rail basis below (docs/validation/robustness.md). None: no rerun
    flange_time_step: float | None = FLANGE_TIME_STEP  # [s]
    # ... and with the contact table widened to at least these ranges (lateral [m], roll [rad]): in a
    # limit cycle in flange contact the flange force (~140 kN) moves and rolls the rail head, and the
    # wheel's pose relative to the rail leaves the default 20 mm / 0.02 rad table. None: the spec's
    flange_table: tuple[float, float] | None = FLANGE_TABLE
    # a run judged decaying at a speed above a hunting one, its amplitude at least HUNTING_AMPLITUDE, is
    # run again this many times as long (windows too) and judged on that run (None or 1: no recheck)
    recheck_factor: float | None = 2.0
    # the rail basis of the runs: hunting lives below 20 Hz, and the flange contacts of a limit cycle
    # couple the lateral creep force to the rail head more stiffly than the centred tread the step
    # check assumes; a lower lateral cutoff keeps dt = 1e-4 s stable there (None: the spec's)
    cutoff_frequency: float | None = 1000.0  # [Hz]
    cutoff_frequency_lateral: float | None = 800.0  # [Hz]


def run_overrides(spec, disturbance: Disturbance) -> tuple[dict, float]:
    """(changes to the spec's table, distance after which the whole vehicle is past the kink [m])."""
    from flexrail.solver.build import defect_region_start

    x0 = defect_region_start(spec) + 0.5 * disturbance.length + 1.0
    kink = {"kind": "lateral_kink", "rails": "both", "position": x0, "length": disturbance.length,
            "amplitude": disturbance.amplitude}
    after = x0 + 0.5 * disturbance.length + spec.vehicle.geometry.wheelset_span
    changes = {"excitation": {"irregularity": {"kind": "none"}, "defects": [kink]},
               "solver": {"duration": disturbance.duration, "settling_time": 0.0}}
    if disturbance.time_step:
        changes["solver"]["time_step"] = disturbance.time_step
    track = {}
    if disturbance.cutoff_frequency:
        track["cutoff_frequency"] = disturbance.cutoff_frequency
    if disturbance.cutoff_frequency_lateral:
        track["cutoff_frequency_lateral"] = disturbance.cutoff_frequency_lateral
    if track:
        changes["track"] = track
    return changes, after


def _merge(base: dict, top: dict) -> dict:
    out = dict(base)
    for k, v in top.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        if isinstance(v, float) and not math.isfinite(v):
            raise ValueError(f"cannot write {v} to TOML")
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items() if x is not None) + "}"
    raise ValueError(f"cannot write {v!r} to TOML")


def to_toml(table: dict, prefix: str = "") -> str:
    """A plain TOML writer for a configuration table (None values are left out: their defaults apply)."""
    lines, subs = [], []
    for k, v in table.items():
        if v is None:
            continue
        if isinstance(v, dict):
            subs.append((k, v))
        else:
            lines.append(f"{k} = {_toml_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in subs:
        name = f"{prefix}.{k}" if prefix else k
        out += f"\n[{name}]\n" + to_toml(v, name)
    return out


def case_table(spec, disturbance: Disturbance) -> tuple[dict, float]:
    changes, after = run_overrides(spec, disturbance)
    table = spec.model_dump(mode="json")
    return _merge(table, changes), after


# --- the result -------------------------------------------------------------------------------------
@dataclass
class NonlinearResult:
    speeds: np.ndarray  # [m/s]
    amplitude: np.ndarray  # [m] limit-cycle amplitude (0 where the motion decays)
    raw_amplitude: np.ndarray  # [m] amplitude in the last window, whatever the judgement
    decay: np.ndarray  # [1]
    hunting: np.ndarray  # bool
    sum_y_rms: np.ndarray  # [N]
    limit: float  # [N] EN 14363 rms limit
    critical_speed: float | None  # [m/s]
    bracket: tuple[float, float] | None  # [m/s] last decaying and first hunting speed
    disturbance: Disturbance
    notes: list[str] = field(default_factory=list)
    diverged: np.ndarray | None = None  # bool: the run broke down (counted as hunting)
    time_step: np.ndarray | None = None  # [s] the step each speed's result was run at
    frequency: np.ndarray | None = None  # [Hz] hunting frequency f0 of each run (centre of the Sigma Y band)
    duration: np.ndarray | None = None  # [s] length of the run each speed's result comes from

    def as_json(self) -> dict:
        """The interface of ``flexrail stability nonlinear --json``."""
        return {"speeds_kmh": [float(v * 3.6) for v in self.speeds],
                "limit_cycle_amplitude_m": [None if not np.isfinite(a) else float(a) for a in self.amplitude],
                "critical_speed_kmh": None if self.critical_speed is None else float(self.critical_speed * 3.6),
                "en14363_sum_y_rms_kN": [None if not np.isfinite(s) else float(s / 1e3) for s in self.sum_y_rms],
                "en14363_limit_kN": float(self.limit / 1e3)}


def judge(amplitude: float, ratio: float) -> bool:
    """Hunting: a limit cycle (or a growing motion) of at least HUNTING_AMPLITUDE."""
    return bool(np.isfinite(amplitude) and amplitude >= HUNTING_AMPLITUDE and (not np.isfinite(ratio) or ratio >= HUNTING_RATIO))


def critical_from(speeds, hunting) -> tuple[float | None, tuple[float, float] | None]:
    """Lowest hunting speed with every lower speed decaying, and the bracket (last decaying, it)."""
    for i, h in enumerate(hunting):
        if h:
            if i == 0:
                return float(speeds[0]), None
            return float(speeds[i]), (float(speeds[i - 1]), float(speeds[i]))
    return None, None


# --- running the cases ---------------------------------------------------------------------------
def _metric_specs(after: float, window: float) -> list[dict]:
    mod = "flexrail.stability.nonlinear"
    return [{"name": "amplitude", "index": f"{mod}:limit_cycle_amplitude", "args": {"window": window}, "stat": "max", "units": "m"},
            {"name": "decay", "index": f"{mod}:decay_ratio", "args": {"window": window}, "stat": "max", "units": "1"},
            {"name": "sum_y_rms", "index": f"{mod}:sum_y_rms", "args": {"after": after}, "stat": "max", "units": "N"},
            {"name": "frequency", "index": f"{mod}:frequency", "args": {"after": after}, "stat": "max", "units": "Hz"}]


def _run_serial(table: dict, speeds, after: float, window: float) -> dict[str, np.ndarray]:
    from flexrail.config import FlexrailSpec
    from flexrail.solver.simulate import simulate

    from flexrail.errors import SimulationDiverged

    out = {"amplitude": [], "decay": [], "sum_y_rms": [], "frequency": [], "diverged": [], "reason": []}
    for v in speeds:
        t = _merge(table, {"solver": {"speed": float(v)}})
        try:
            ds = simulate(FlexrailSpec.model_validate(t))
        except SimulationDiverged as err:
            for k in METRICS:
                out[k].append(float("nan"))
            out["diverged"].append(True)
            out["reason"].append(str(err))
            continue
        out["diverged"].append(False)
        out["reason"].append("")
        out["amplitude"].append(float(limit_cycle_amplitude(ds, window)))
        out["decay"].append(float(decay_ratio(ds, window)))
        out["sum_y_rms"].append(float(sum_y_rms(ds, after)))
        out["frequency"].append(hunting_frequency(ds, after))
    return {k: np.array(v, dtype=object if k == "reason" else None) for k, v in out.items()}


def _run_study(table: dict, speeds, after: float, window: float, workers: int | None, client, output_dir) -> dict[str, np.ndarray]:
    import flexrail.sweep
    from flexrail.sweep.study import study_from_dict

    with tempfile.TemporaryDirectory(prefix="flexrail-stability-") as tmp:
        cfg = Path(tmp) / "stability_case.toml"
        cfg.write_text(to_toml(table))
        out = Path(output_dir) if output_dir else Path(tmp) / "runs"
        study = study_from_dict({
            "name": "nonlinear_stability", "base": {"config": str(cfg)},
            "axes": [{"key": "solver.speed", "name": "speed", "values": [float(v) for v in speeds]}],
            "metrics": _metric_specs(after, window), "keep_results": output_dir is not None,
        }, source="stability", source_dir=tmp)
        ds = flexrail.sweep.run(study, client, output_dir=out, workers=workers, plots=False)
        vals = {}
        for k in METRICS + ("status",):
            da = ds[k]
            if "seed" in da.dims:
                da = da.isel(seed=0)
            vals[k] = np.asarray(da.values).reshape(-1)
        failures = {}
        path = out / "failures.json"
        if path.exists():
            import json

            for f in json.loads(path.read_text()):
                failures[f.get("case_id")] = f"{f.get('error_type', '')}: {f.get('message', '')}"
        ids = np.asarray(ds["case_id"].isel(seed=0) if "seed" in ds["case_id"].dims else ds["case_id"]).reshape(-1)
        status = vals.pop("status")
        vals["diverged"] = np.array([str(st) != "ok" and "SimulationDiverged" in failures.get(str(i), "")
                                     for st, i in zip(status, ids)])
        vals["reason"] = np.array([failures.get(str(i), "") if str(st) != "ok" else "" for st, i in zip(status, ids)],
                                  dtype=object)
        for k in METRICS:
            vals[k] = vals[k].astype(float)
        return vals


def nonlinear_critical_speed(spec, speeds, *, disturbance: Disturbance | None = None, workers: int | None = None,
                             client=None, output_dir=None, refine: int = 0) -> NonlinearResult:
    """Run ``spec`` at each speed [m/s] (increasing) from a lateral kink; judge decay or limit cycle.

    ``workers=0`` runs in this process (no Dask); otherwise the Dask study runner with ``workers``
    local workers (None: one per core) or the given ``client``. ``refine``: that many bisection runs
    between the last decaying and the first hunting speed.
    """
    from flexrail.vehicle.model import static_wheel_load

    speeds = np.asarray(speeds, dtype=float)
    if speeds.ndim != 1 or speeds.size == 0 or np.any(speeds <= 0) or np.any(np.diff(speeds) <= 0):
        raise ValueError("speeds must be positive and increasing")
    dist = disturbance or Disturbance()
    if dist.duration < 2 * dist.window + 0.5:
        raise ValueError(f"duration {dist.duration} s is too short for two judging windows of {dist.window} s")
    if dist.flange_time_step is not None and not 1e-7 <= dist.flange_time_step <= 1e-2:
        raise ValueError(f"Disturbance.flange_time_step = {dist.flange_time_step!r} s: allowed 1e-7 to 1e-2 s, or None "
                         "(no rerun)")
    if dist.flange_table is not None:
        lat, roll = dist.flange_table
        if not (0 < lat <= 0.05 and 0 < roll <= 0.1):
            raise ValueError(f"Disturbance.flange_table = {dist.flange_table!r}: the contact table's lateral range must lie "
                             "in (0, 0.05] m and its roll range in (0, 0.1] rad (contact.table_lateral_range, "
                             "contact.table_roll_range), or None")
    table, after = case_table(spec, dist)
    base_step = float(table["solver"]["time_step"])
    fine = dist.flange_time_step if dist.flange_time_step is not None and dist.flange_time_step < base_step else None
    fine_table = None
    if fine or dist.flange_table is not None:
        fine = fine or base_step
        rerun = {"solver": {"time_step": fine}}
        if dist.flange_table is not None:
            c = table["contact"]
            lat, roll = dist.flange_table
            rerun["contact"] = {"table_lateral_range": max(float(c["table_lateral_range"]), lat),
                                "table_roll_range": max(float(c["table_roll_range"]), roll)}
        fine_table = _merge(table, rerun)

    def run_at(tab, vs, out_dir, window):
        if workers == 0:
            return _run_serial(tab, vs, after, window)
        return _run_study(tab, vs, after, window, workers, client, out_dir)

    def run(vs, scale: float = 1.0) -> list[dict]:
        """One record per speed: runs at the spec's step; those that broke down again (once) at the flange
        step with the widened contact table. ``scale``: duration and window times this."""
        vs = np.asarray(vs, dtype=float)
        window = dist.window * scale
        first, second = table, fine_table
        if scale != 1.0:
            longer = {"solver": {"duration": dist.duration * scale}}
            first = _merge(table, longer)
            second = None if fine_table is None else _merge(fine_table, longer)
        vals = run_at(first, vs, output_dir, window)
        recs = [{"speed": float(v), "time_step": base_step, "redone": False, "scale": scale,
                 **{k: vals[k][i] for k in METRICS + ("diverged", "reason")}} for i, v in enumerate(vs)]
        redo = [i for i, r in enumerate(recs) if r["diverged"]]
        if second is not None and redo:
            sub = None if output_dir is None else Path(output_dir) / f"flange_rerun_{vs[redo[0]]:.3f}_{scale:g}"
            again = run_at(second, vs[redo], sub, window)
            for n, i in enumerate(redo):
                recs[i].update({k: again[k][n] for k in METRICS + ("diverged", "reason")}, time_step=fine, redone=True)
        return recs

    def verdicts(recs):
        return [judge(r["amplitude"], r["decay"]) or bool(r["diverged"]) for r in recs]

    recs = run(speeds)
    for _ in range(refine):
        _, bracket = critical_from([r["speed"] for r in recs], verdicts(recs))
        if bracket is None:
            break
        recs = sorted(recs + run([0.5 * sum(bracket)]), key=lambda r: r["speed"])
    # a run judged decaying above a hunting speed, still oscillating, is judged again on a run twice as
    # long (irregular limit cycles in flange contact beat over several seconds)
    hunt = verdicts(recs)
    recheck = [i for i, r in enumerate(recs) if not hunt[i] and any(hunt[:i]) and np.isfinite(r["amplitude"])
               and r["amplitude"] >= HUNTING_AMPLITUDE]
    if recheck and dist.recheck_factor and dist.recheck_factor > 1:
        again = run([recs[i]["speed"] for i in recheck], dist.recheck_factor)
        for i, r in zip(recheck, again):
            recs[i] = r
    sp = np.array([r["speed"] for r in recs])
    amp, dec, sy, step, fq = (np.array([float(r[k]) for r in recs]) for k in ("amplitude", "decay", "sum_y_rms", "time_step", "frequency"))
    div = np.array([bool(r["diverged"]) for r in recs])
    hunting = np.array(verdicts(recs))
    crit, bracket = critical_from(sp, hunting)
    from flexrail.stability.linear import preset_notes

    notes = preset_notes(spec)
    if crit is not None and bracket is None:
        notes.append("hunting already at the lowest speed: the critical speed is below it")
    redone = np.array([r["redone"] for r in recs])
    if redone.any():
        c = fine_table["contact"]
        notes.append("runs at " + ", ".join(f"{v * 3.6:.0f}" for v in sp[redone]) + f" km/h broke down at "
                     f"dt = {base_step:g} s and were run again at dt = {fine:g} s with the contact table over "
                     f"+-{c['table_lateral_range'] * 1e3:g} mm / +-{c['table_roll_range']:g} rad (flange contact)")
    longer = np.array([r["scale"] != 1.0 for r in recs])
    if longer.any():
        notes.append("runs at " + ", ".join(f"{v * 3.6:.0f}" for v in sp[longer]) + " km/h were judged decaying above a "
                     f"hunting speed and were judged again on runs {dist.recheck_factor:g} times as long "
                     f"({dist.duration * dist.recheck_factor:g} s, windows {dist.window * dist.recheck_factor:g} s): "
                     + ", ".join("hunting" if h else "decays" for h in hunting[longer]))
    for r in recs:
        if r["diverged"]:
            notes.append(f"the run at {r['speed'] * 3.6:.0f} km/h broke down (SimulationDiverged) after the kink: counted as "
                         f"hunting, amplitude and Sigma Y unknown (null); diagnosis: {str(r['reason'])[:300]}")
    return NonlinearResult(sp, np.where(hunting, amp, 0.0), amp, dec, hunting, sy,
                           en14363_limit(static_wheel_load(spec)), crit, bracket, dist, notes, div, step, fq,
                           np.array([r["scale"] * dist.duration for r in recs]))
