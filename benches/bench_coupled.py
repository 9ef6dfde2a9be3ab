"""Benchmark of the coupled time loop (issue 6): real-time factor and speed-up over NumPy.

Run:  python benches/bench_coupled.py [--duration 2.0] [--json OUT] [--skip-sweep] [--skip-compile] [--skip-accuracy]

Reports, in one process on one core:
* the real-time factor RTF = wall seconds per simulated second of the compiled loop for the
  zhong2014 paper case (300 km/h, random irregularity), flexible (2 modes per plane) and rigid, and the
  flexible case in a curve (the R = 7000 m layout of tests/curve, the car in its transition: the curve's
  terms cost the same anywhere along a layout);
* the per-step cost of the plain NumPy implementation of the same equations
  (flexrail.solver.reference) and the speed ratio against the kernel;
* the model sizes and the dt-convergence of the wheel-rail forces: the largest difference of the
  front wheels' vertical and lateral forces between dt and dt/4, relative to the largest force;
* the accuracy of the default, the fine preset and rigid wheelsets (issue 12): the sleeper-passing
  lines fs and 2fs of the vertical wheel-rail force on the ideal track (the mean amplitude over the
  eight wheels, 0.3-1.0 s) against a converged run of the same vehicle (a 4 kHz / 3.5 kHz rail basis
  at dt = 2.5e-5 s), and the standard deviation of the front wheelset's lateral forces on the random
  track (0.5-1.5 s) against the same model at dt/10;
* end to end (issue 12), each in a fresh subprocess of ``flexrail run``: the marginal RTF (wall
  seconds per simulated second between 0.5 s and 4.5 s runs, so start-up and set-up cancel), the
  start-up and set-up time of a 0.5 s run, and the peak RSS of both runs (os.wait4);
* the first-run compile time: ``flexrail run`` of 0.2 s in a fresh subprocess with an empty
  NUMBA_CACHE_DIR and an empty set-up cache (benches/bench_compile.py has the per-function table);
* the Monte Carlo throughput: a sweep of 16 cases (seeds 1-16) on 2 Dask workers against 1 worker,
  as cases per wall minute and the ratio of the wall times (``flexrail sweep``, docs/studies.md), for
  cases of 0.2 s (the issue's case; the sweep's fixed cost of processes, imports and the Dask
  cluster dominates) and of 2 s (a case's own work dominates).
Timings are reported, never asserted.
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import subprocess
import sys
import tempfile
import textwrap
import time

import numpy as np

import flexrail

from bench_util import timed_cli_run
from flexrail.solver.build import build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.solver.reference import run_numpy
from flexrail.solver.simulate import _run, data_of
from flexrail.solver.stability import check_time_step


CONVERGED = ["track.cutoff_frequency=4000", "track.cutoff_frequency_lateral=3500", "solver.time_step=2.5e-5"]
FORCES = 'output.channels=["wheel_rail_vertical_force","wheel_rail_lateral_force"]'
CURVE = ["axle.n_modes=2", 'track.layout=[{kind="straight",length=30.0},{kind="transition",length=300.0},'
         '{kind="curve",length=5000.0,radius=7000.0,direction="right",cant=0.175}]']


def loop_rtf(overrides: list[str], preset: str = "zhong2014") -> tuple[float, dict]:
    spec = flexrail.load_config(preset=preset, overrides=overrides)
    sim = build_simulation(spec)
    bound = check_time_step(sim)
    st, ws, _ = initial_state(sim)
    t0 = time.perf_counter()
    _run(sim, data_of(sim, st, ws), False)
    wall = time.perf_counter() - t0
    sizes = {"vehicle_dof": int(st.xv.size), "track_dof": int(st.xt.size), "sleepers_on_ring": sim.track.n_sleepers,
             "ring_length_m": sim.track.ring_length, "bending_modes_per_plane": spec.axle.n_modes,
             "dt_s": spec.solver.time_step, "stable_dt_s": bound.dt_max}
    return wall / spec.solver.duration, sizes


def numpy_step_cost(overrides: list[str], n_steps: int = 60) -> float:
    spec = flexrail.load_config(overrides=overrides)
    sim = build_simulation(spec)
    st, ws, _ = initial_state(sim)
    data = data_of(sim, st, ws)
    t0 = time.perf_counter()
    run_numpy(sim, copy.deepcopy(st), n_steps, dampers=(ws.yd_e.copy(), ws.yd_f.copy()), lateral_creep=ws.ty.copy(),
              track=(data.track.force.copy(), ws.wheel_x.copy(), ws.fz.copy(), ws.fy.copy(), ws.mx.copy()))
    return (time.perf_counter() - t0) / n_steps


def dt_convergence(overrides: list[str], duration: float = 0.6) -> dict:
    out = {}
    base = overrides + [f"solver.duration={duration}"]
    runs = {}
    for dt, dec in ((1e-4, 4), (2.5e-5, 16)):
        runs[dt] = flexrail.simulate(flexrail.load_config(overrides=base + [f"solver.time_step={dt}", f"output.decimation={dec}"]))
    for name in ("wheel_rail_vertical_force", "wheel_rail_lateral_force"):
        a = runs[1e-4][name].isel(wheelset=0).values
        b = runs[2.5e-5][name].isel(wheelset=0).values
        q = runs[1e-4]["wheel_rail_vertical_force"].isel(wheelset=0).values
        out[name] = float(np.max(np.abs(a - b)) / np.max(np.abs(q)))
    return out


def _line(x: np.ndarray, dt: float, freq: float) -> float:
    """Amplitude of the component at ``freq`` over a whole number of its periods at the end of ``x``."""
    n = int(np.floor(x.size * freq * dt) / (freq * dt))
    y = x[-n:] - x[-n:].mean()
    return float(2.0 / n * abs(np.sum(y * np.exp(-2j * np.pi * freq * dt * np.arange(n)))))


def _simulate(preset: str, overrides: list[str]):
    return flexrail.simulate(flexrail.load_config(preset=preset, overrides=[FORCES, "output.decimation=1", *overrides]))


def _lines(ds, spec) -> np.ndarray:
    fs = spec.solver.speed / spec.track.sleeper.spacing
    q = ds.wheel_rail_vertical_force.sel(time=slice(0.3, None)).values.reshape(ds.time.sel(time=slice(0.3, None)).size, -1)
    dt = spec.solver.time_step
    return np.array([np.mean([_line(q[:, w], dt, k * fs) for w in range(q.shape[1])]) for k in (1, 2)])


def accuracy(preset: str, overrides: list[str]) -> dict:
    """Sleeper-passing lines against a converged run, lateral-force std against dt/10 (see the module doc)."""
    spec = flexrail.load_config(preset=preset, overrides=overrides)
    dt = spec.solver.time_step
    ideal = ["excitation.irregularity.kind=none", "solver.duration=1.0"]
    mine = _lines(_simulate(preset, [*overrides, *ideal]), spec)
    ref_spec = flexrail.load_config(overrides=[*overrides, *CONVERGED])
    ref = _lines(_simulate("zhong2014", [*overrides, *ideal, *CONVERGED]), ref_spec)
    rand = ["solver.duration=1.5"]
    std = []
    for step in (dt, dt / 10):
        ds = _simulate(preset, [*overrides, *rand, f"solver.time_step={step}"])
        y = ds.wheel_rail_lateral_force.isel(wheelset=0).sel(time=slice(0.5, None))
        std.append(float(np.mean([y.isel(side=k).std() for k in (0, 1)])))
    return {"fs_N": mine[0], "fs_converged_N": ref[0], "fs_error": mine[0] / ref[0] - 1,
            "2fs_N": mine[1], "2fs_converged_N": ref[1], "2fs_error": mine[1] / ref[1] - 1,
            "lateral_std_N": std[0], "lateral_std_dt10_N": std[1], "lateral_std_error": std[0] / std[1] - 1}


def cli_run(duration: float, env_extra: dict | None = None) -> dict:
    """``flexrail run --quiet`` of ``duration`` s in a fresh subprocess: wall time and peak RSS."""
    env = dict(os.environ, **(env_extra or {}))
    with tempfile.TemporaryDirectory() as tmp:
        wall, rss = timed_cli_run(["run", "--quiet", "--set", f"solver.duration={duration}", "-o",
                                   os.path.join(tmp, "r.nc")], env)
    return {"duration_s": duration, "wall_s": wall, "peak_rss_mb": rss}


def end_to_end() -> dict:
    """Marginal RTF of ``flexrail run`` between 0.5 s and 4.5 s, and the fixed cost of a run."""
    cli_run(0.05)  # warm the Numba and set-up caches
    short, long_ = cli_run(0.5), cli_run(4.5)
    rtf = (long_["wall_s"] - short["wall_s"]) / 4.0
    return {"marginal_rtf": rtf, "fixed_cost_s": short["wall_s"] - 0.5 * rtf, "runs": [short, long_]}


def compile_time() -> dict:
    """First ``flexrail run`` of 0.2 s with empty Numba and set-up caches, then the same run warm."""
    with tempfile.TemporaryDirectory() as tmp:
        env = {"NUMBA_CACHE_DIR": os.path.join(tmp, "numba"), "FLEXRAIL_CACHE_DIR": os.path.join(tmp, "setup")}
        cold = cli_run(0.2, env)
        warm = cli_run(0.2, env)
    return {"cold_wall_s": cold["wall_s"], "warm_wall_s": warm["wall_s"], "compile_s": cold["wall_s"] - warm["wall_s"]}


STUDY = textwrap.dedent("""
    name = "bench_throughput"
    [base]
    preset = "zhong2014"
    overrides = ["solver.duration=0.2", "solver.settling_time=0.05"]
    [monte_carlo]
    seeds = 16
    [[metrics]]
    name = "max_Q"
    variable = "wheel_rail_vertical_force"
    stat = "max"
""")


def sweep_throughput(n_cases: int = 16, duration: float = 0.2) -> dict:
    """``n_cases`` cases of ``duration`` s on 1 and on 2 local Dask workers: cases per wall minute, the ratio
    of the wall times (2 workers / 1) and the speed-up (its inverse)."""
    out = {"duration_s": duration, "cases": n_cases}
    with tempfile.TemporaryDirectory() as tmp:
        study = os.path.join(tmp, "study.toml")
        with open(study, "w") as fh:
            fh.write(STUDY.replace("seeds = 16", f"seeds = {n_cases}").replace("solver.duration=0.2",
                                                                                f"solver.duration={duration}"))
        for workers in (1, 2):
            cmd = [sys.executable, "-m", "flexrail.cli.main", "sweep", study, "-o", os.path.join(tmp, f"w{workers}"),
                   "--workers", str(workers), "--no-plots", "--quiet"]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - t0
            out[f"workers_{workers}"] = {"wall_s": wall, "cases_per_minute": 60 * n_cases / wall}
    out["time_ratio_2_over_1"] = out["workers_2"]["wall_s"] / out["workers_1"]["wall_s"]
    out["speedup_2_over_1"] = 1.0 / out["time_ratio_2_over_1"]
    out["cores"] = os.cpu_count()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=2.0, help="simulated seconds per timed run (default 2)")
    parser.add_argument("--json", help="write the results as JSON here")
    parser.add_argument("--skip-loop", action="store_true", help="skip the in-process loop and NumPy timings")
    parser.add_argument("--skip-compile", action="store_true", help="skip the cold-cache compile measurement (~1 min)")
    parser.add_argument("--skip-sweep", action="store_true", help="skip the Monte Carlo throughput (~2-3 min)")
    parser.add_argument("--skip-accuracy", action="store_true", help="skip the accuracy runs (~2 min)")
    args = parser.parse_args()
    results = {}
    if not args.skip_compile:
        results["compile"] = compile_time()
    results["end_to_end"] = end_to_end()
    if not args.skip_sweep:
        results["sweep_throughput"] = [sweep_throughput(duration=d) for d in (0.2, 2.0)]
    _print_extra(results)
    if args.skip_loop:
        if args.json:
            with open(args.json, "w") as fh:
                json.dump(results, fh, indent=2)
        return
    base = [f"solver.duration={args.duration}"]
    loop_rtf(["solver.duration=0.05"])  # compile / load the Numba cache
    cases = (("flexible", "zhong2014", ["axle.n_modes=2"]), ("fine", "zhong2014_fine", ["axle.n_modes=2"]),
             ("rigid", "zhong2014", ["axle.n_modes=0"]), ("curve", "zhong2014", CURVE))
    for label, preset, extra in cases:
        rtf, sizes = loop_rtf(base + extra, preset)
        step_numpy = numpy_step_cost(base + extra) if label in ("flexible", "rigid") else float("nan")
        rtf_numpy = step_numpy / sizes["dt_s"]
        results[label] = {"rtf": rtf, "us_per_step": rtf * sizes["dt_s"] * 1e6, "numpy_rtf": rtf_numpy,
                          "speedup_over_numpy": rtf_numpy / rtf, **sizes}
    results["dt_convergence_flexible"] = dt_convergence(["axle.n_modes=2"])
    if not args.skip_accuracy:
        for label, preset, extra in cases[:3]:
            results[label]["accuracy"] = accuracy(preset, extra)
    print("| case | RTF (wall s / sim s) | us per step | NumPy RTF | speed-up | vehicle DOF | track DOF | dt | stable dt |")
    print("|---|---|---|---|---|---|---|---|---|")
    for label, _, _ in cases:
        r = results[label]
        print(f"| {label} | {r['rtf']:.3f} | {r['us_per_step']:.1f} | {r['numpy_rtf']:.0f} | {r['speedup_over_numpy']:.0f}x "
              f"| {r['vehicle_dof']} | {r['track_dof']} | {r['dt_s']:g} | {r['stable_dt_s']:.3g} |")
    if not args.skip_accuracy:
        print("| case | fs line [N] (converged) | error | 2fs line [N] (converged) | error | lateral std [N] (dt/10) | error |")
        print("|---|---|---|---|---|---|---|")
        for label, _, _ in cases[:3]:
            a = results[label]["accuracy"]
            print(f"| {label} | {a['fs_N']:.1f} ({a['fs_converged_N']:.1f}) | {100 * a['fs_error']:+.2f} % "
                  f"| {a['2fs_N']:.1f} ({a['2fs_converged_N']:.1f}) | {100 * a['2fs_error']:+.2f} % "
                  f"| {a['lateral_std_N']:.1f} ({a['lateral_std_dt10_N']:.1f}) | {100 * a['lateral_std_error']:+.2f} % |")
    conv = results["dt_convergence_flexible"]
    print(f"dt = 1e-4 vs 2.5e-5 s (0.6 s random irregularity): max |dQ| / max Q = {conv['wheel_rail_vertical_force']:.4f}, "
          f"max |dY| / max Q = {conv['wheel_rail_lateral_force']:.4f}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(results, fh, indent=2)


def _print_extra(r: dict) -> None:
    if "compile" in r:
        c = r["compile"]
        print(f"first run (empty Numba and set-up caches), 0.2 s: {c['cold_wall_s']:.1f} s wall; warm: "
              f"{c['warm_wall_s']:.1f} s; difference (compile + set-up build): {c['compile_s']:.1f} s")
    e = r["end_to_end"]
    s, l_ = e["runs"]
    print(f"flexrail run end to end: marginal RTF {e['marginal_rtf']:.3f} (0.5 s: {s['wall_s']:.1f} s wall, "
          f"4.5 s: {l_['wall_s']:.1f} s wall), fixed cost per run {e['fixed_cost_s']:.1f} s; "
          f"peak RSS {s['peak_rss_mb']:.0f} / {l_['peak_rss_mb']:.0f} MB")
    for w in r.get("sweep_throughput", []):
        print(f"Monte Carlo, {w['cases']} cases of {w['duration_s']:g} s: 1 worker {w['workers_1']['wall_s']:.1f} s "
              f"({w['workers_1']['cases_per_minute']:.1f} cases/min), 2 workers {w['workers_2']['wall_s']:.1f} s "
              f"({w['workers_2']['cases_per_minute']:.1f} cases/min): time ratio {w['time_ratio_2_over_1']:.2f} "
              f"(speed-up {w['speedup_2_over_1']:.2f}) on {w['cores']} cores")


if __name__ == "__main__":
    main()
