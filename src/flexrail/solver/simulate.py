"""``flexrail.simulate(spec)``: the coupled run, from static equilibrium to the result Dataset."""

from __future__ import annotations

import logging
import time as _time
from pathlib import Path
from typing import NamedTuple

import numpy as np
import xarray as xr

from flexrail.config.root import FlexrailSpec
from flexrail.errors import SimulationDiverged
from flexrail.results.store import ArraySink, NetCDFSink, PartialSink
from flexrail.solver import kernel as K
from flexrail.solver.build import Simulation, build_simulation
from flexrail.solver.equilibrium import initial_state
from flexrail.solver.integrators import get_scheme
from flexrail.results.record_layout import record_width
from flexrail.solver.stability import check_time_step
from flexrail.solver.state import Data
from flexrail.track.model import new_track_work
from flexrail.vehicle.layout import VehicleLayout

log = logging.getLogger("flexrail")
CHUNK_STEPS = 2000
LIFT_TIME = 0.02  # [s] a wheel may lose contact this long before the run stops


class RunResult(NamedTuple):
    """What :func:`simulate_to_file` returns: the file, its global attributes and summary statistics."""

    path: Path
    attrs: dict
    stats: dict  # q_mean, q_max, y_absmax [N] (None where the channel is not recorded)


def simulate(spec: FlexrailSpec, progress: bool = False) -> xr.Dataset:
    """Run the coupled vehicle-track simulation of ``spec`` and return its results (in memory).

    The record is streamed chunk by chunk into arrays of the final size: only the rows after
    ``solver.settling_time`` and the variables of ``output.channels`` are ever held. For long runs
    use :func:`simulate_to_file`, whose memory does not grow with the duration.
    """
    sim, data, extra = _prepare(spec)
    sink = ArraySink(spec, sim.vehicle.n_modes, _n_fields(data.state), sim.n_steps // spec.output.decimation, sim.x_start,
                     extra)
    _run(sim, data, progress, sink)
    return sink.dataset()


def simulate_to_file(spec: FlexrailSpec, path: str | Path, progress: bool = False, checkpoint: str | Path | None = None,
                     checkpoint_every: int = 1) -> RunResult:
    """Run ``spec`` and write its result file to ``path`` chunk by chunk (memory flat in duration).

    The file is written to a temporary file next to ``path`` and renamed when the run is complete;
    a failed run leaves ``path`` as it was. ``open_results(path)`` equals ``simulate(spec)``.
    With ``checkpoint``, the run's Data is saved there every ``checkpoint_every`` chunks
    (flexrail.solver.checkpoint) and the result streams into ``<path>.partial``; :func:`resume`
    continues a run that stopped.
    """
    sim, data, extra = _prepare(spec)
    args = (path, spec, sim.vehicle.n_modes, _n_fields(data.state), sim.x_start, extra)
    sink = NetCDFSink(*args) if checkpoint is None else PartialSink(*args, folder=_partial(path))
    with sink:
        _run(sim, data, progress, sink, on_chunk=_checkpointer(checkpoint, checkpoint_every, spec, path, data, sink,
                                                               sim.n_steps, extra))
    return RunResult(Path(path), sink.attrs, sink.stats.summary())


def resume(checkpoint: str | Path, progress: bool = False, checkpoint_every: int = 1) -> RunResult:
    """Continue the run saved in ``checkpoint`` (by :func:`simulate_to_file`) to its end.

    The result is bit-identical to the uninterrupted run's; it is written where the original run
    would have written it, and the checkpoint goes on being updated.
    """
    from flexrail.config.root import FlexrailSpec
    from flexrail.solver import checkpoint as C
    from flexrail.solver.state import new_state, new_workspace

    meta, arrays = C.load(checkpoint)
    spec = FlexrailSpec.model_validate_json(meta["spec"])
    path, partial = Path(meta["output"]), _partial(meta["output"])
    if not partial.exists():
        raise SimulationDiverged(f"cannot resume from {checkpoint}: the partial result file {partial} is gone")
    sim = build_simulation(spec)
    nv = sim.kvehicle.inv_mass.size
    data = data_of(sim, new_state(nv, sim.track.n_dof), new_workspace(nv))
    C.restore(data, arrays, checkpoint)
    extra = meta["attrs"]
    with PartialSink(path, spec, sim.vehicle.n_modes, _n_fields(data.state), sim.x_start, extra, folder=partial,
                     resume_rows=meta["kept"]) as sink:
        _run(sim, data, progress, sink, start=(meta["done"], meta["rows"]),
             on_chunk=_checkpointer(checkpoint, checkpoint_every, spec, path, data, sink, sim.n_steps, extra))
    return RunResult(path, sink.attrs, sink.stats.summary())


def _partial(path) -> Path:
    p = Path(path)
    return p.with_name(p.name + ".partial")


def _checkpointer(checkpoint, every: int, spec, path, data, sink, n_steps: int, attrs: dict):
    if checkpoint is None:
        return None
    from flexrail.solver import checkpoint as C

    count = [0]

    def on_chunk(done: int, rows: int) -> None:
        count[0] += 1
        if count[0] % every == 0 and done < n_steps:
            sink.flush()
            C.save(checkpoint, spec, path, data, done, rows, sink.n, attrs)

    return on_chunk


def _prepare(spec: FlexrailSpec):
    sim = build_simulation(spec)
    stability = check_time_step(sim)
    st, ws, static = initial_state(sim)
    extra = {"stable_time_step": stability.dt_max, "omega_max": stability.omega_max,
             "static_wheel_load": sim.vehicle.static_wheel_load, "static_iterations": static.iterations,
             "start": spec.solver.start, "x_start": sim.x_start}
    return sim, data_of(sim, st, ws), extra


def data_of(sim: Simulation, st, ws) -> Data:
    """The run's Data from a state and workspace (e.g. from ``initial_state``) and its track work:
    the pad forces of the state and the wheel loads of the last evaluation in ``ws`` (``fz``, ``fy``, ``mx``)
    recorded for the left-out field at the pads and the other wheels,
    (flexrail.track.residual)."""
    from flexrail.track.kernels import set_wheel_loads, track_pads

    tw = new_track_work(sim.track)
    set_wheel_loads(sim.track, tw, ws.fz, ws.fy, ws.mx, 0.0)
    track_pads(sim.track, tw, st.xt, st.vt, ws.wheel_x, ws.wheel_rail, 0.0, 0.0, np.zeros(sim.track.n_dof))
    return Data(st, ws, tw)


def _n_fields(st) -> int:
    return record_width(st.xv.size)


class MemorySink:
    """The whole record in one array, as the loop kept it before streaming (tests, benchmarks)."""

    def __init__(self, n_rows: int, n_fields: int):
        self.record = np.zeros((n_rows, n_fields))
        self.n = 0

    def append(self, block: np.ndarray, row0: int) -> None:
        self.record[row0: row0 + block.shape[0]] = block
        self.n = row0 + block.shape[0]


def _run(sim: Simulation, data: Data, progress: bool, sink=None, start: tuple[int, int] = (0, 0),
         on_chunk=None) -> int:
    """Advance the whole run; each chunk's record rows go to ``sink.append(rows, first_row)``.

    ``sink=None`` discards the rows (timing, divergence checks). ``start`` = (steps done, rows
    written) resumes a run from a checkpoint; ``on_chunk(done, rows)`` is called after every chunk
    (checkpoint writing).

    Returns the number of record rows (row i is at t = (i + 1) * decimation * dt).
    """
    spec = sim.spec
    scheme = get_scheme(spec.solver.scheme)
    dt = spec.solver.time_step
    every = spec.output.decimation
    st, ws = data.state, data.work
    nv = st.xv.size
    buffer = np.zeros((CHUNK_STEPS // every + 1, _n_fields(st)))  # one chunk's rows, reused
    lift_steps = int(LIFT_TIME / dt)
    done, row = start
    bar = _progress(progress, sim.n_steps)
    t0 = _time.perf_counter()
    while done < sim.n_steps:
        n = min(CHUNK_STEPS, sim.n_steps - done)
        status, steps, rows = K.run_chunk(sim.model, data, n, done, dt, scheme.psi, scheme.phi, lift_steps, buffer,
                                          every, 0)
        done += steps
        if status != K.STATUS_OK:
            raise _diagnose(sim, status, int(ws.bad_dof[0]), done * dt)
        if not np.all(np.isfinite(st.xt)):
            bad = int(np.flatnonzero(~np.isfinite(st.xt))[0])
            raise _diagnose(sim, K.STATUS_NONFINITE, nv + bad, done * dt)
        if rows and sink is not None:
            sink.append(buffer[:rows], row)
        row += rows
        if on_chunk is not None:
            on_chunk(done, row)
        if bar is not None:
            bar.update(steps)
    if bar is not None:
        bar.close()
    wall = _time.perf_counter() - t0
    log.info("%d steps in %.2f s wall: real-time factor %.3f", sim.n_steps, wall, wall / (sim.n_steps * dt))
    return row


def _progress(enabled: bool, total: int):
    if not enabled:
        return None
    from flexrail.solver.progress import StepProgress

    return StepProgress(total)


def _diagnose(sim: Simulation, status: int, index: int, t: float) -> SimulationDiverged:
    dt = sim.spec.solver.time_step
    nv = sim.kvehicle.inv_mass.size
    if status == K.STATUS_LIFTED:
        j, side = divmod(index, 2)
        return SimulationDiverged(
            f"wheel {'left' if side == 0 else 'right'} of wheelset {j + 1} lost contact for more than "
            f"{LIFT_TIME * 1e3:.0f} ms at t = {t:.4f} s (distance {sim.x_start + sim.spec.solver.speed * t:.2f} m). "
            "Likely causes: an irregularity or defect too severe for the speed, a wrong profile pair, or a "
            f"time step near the stability bound (dt = {dt:g} s).")
    if status == K.STATUS_TABLE:
        j, side = divmod(index, 2)
        c = sim.spec.contact
        return SimulationDiverged(
            f"wheel {'left' if side == 0 else 'right'} of wheelset {j + 1} left the contact table's range at "
            f"t = {t:.4f} s (distance {sim.x_start + sim.spec.solver.speed * t:.2f} m): its lateral displacement "
            f"relative to the rail exceeds contact.table_lateral_range = {c.table_lateral_range * 1e3:g} mm or its "
            f"roll relative to the rail contact.table_roll_range = {c.table_roll_range:g} rad. Likely causes: flange climbing or rail rollover "
            "(derailment) at this speed and excitation, or a table too small for the study: raise "
            "contact.table_lateral_range (up to 50 mm).")
    if status == K.STATUS_NYQUIST:
        j, side = divmod(index, 2)
        return SimulationDiverged(
            f"the lateral force of wheel {'left' if side == 0 else 'right'} of wheelset {j + 1} oscillates within a few "
            f"steps (near-Nyquist oscillation for {K.NYQUIST_STEPS} steps) at t = {t:.4f} s (distance "
            f"{sim.x_start + sim.spec.solver.speed * t:.2f} m): the explicit step dt = {dt:g} s is unstable for this "
            "contact. Likely causes: flange contact (the flange's normal force on the rail head's small effective "
            "lateral mass is stiffer than the step check assumes: it checks the centred tread contact), or "
            "saturated creep at low speed; flange contact (tight curves) needs solver.time_step <= 5e-5 s with "
            "track.cutoff_frequency_lateral <= 1000 Hz, or <= 2.5e-5 s with the 1.5 kHz default basis "
            "(docs/theory/curves.md, 'Flange contact and the step').")
    names = VehicleLayout(sim.vehicle.n_modes).names()
    dof = names[index] if index < nv else f"track DOF {index - nv}"
    return SimulationDiverged(
        f"non-finite acceleration of {dof} at t = {t:.4f} s (step {int(round(t / dt))}). Likely causes: a time "
        f"step dt = {dt:g} s at or above the stability bound, an unphysical parameter (zero mass, huge "
        "stiffness), or a wheel pose outside the contact table (dy or roll beyond its range).")
