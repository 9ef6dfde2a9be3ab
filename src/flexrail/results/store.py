"""Streaming of the kernel's record rows into the result, chunk by chunk (memory flat in duration).

The time loop hands each chunk of record rows (all fields, ``CHUNK_STEPS`` steps) to a sink. A sink
keeps only the rows after ``solver.settling_time`` and only the variables of ``output.channels``:

* :class:`ArraySink` fills preallocated arrays of the final size (``flexrail.simulate``: the
  returned Dataset is in memory, so it holds what the Dataset holds and no more);
* :class:`NetCDFSink` appends to a netCDF file with an unlimited ``time`` dimension, written to a
  temporary file next to the target and renamed when complete (``flexrail run``): its memory does
  not grow with the duration.

Both produce exactly the values of :func:`flexrail.results.dataset.build_dataset` on the full record.
On a curved layout every sink adds the per-wheelset track quantities of
:mod:`flexrail.results.track_channels` (computed from each kept row's ``distance``) after the record's
variables, whatever ``output.channels`` selects.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path

import numpy as np
import xarray as xr

from flexrail.results.dataset import DISTANCE_ATTRS, Variable, dataset_from_variables, record_variables
from flexrail.results.io import ENGINE, _umask
from flexrail.results.track_channels import TrackChannels

CHUNK_BYTES = 1 << 18  # [B] target size of one HDF5 chunk of a variable (the last chunk is padded)
WRITE_BYTES = 1 << 24  # [B] kept rows gathered before one append to the netCDF file (a bound, not a growth)


class _Layout:
    """What every sink needs: the settling filter, the time and distance of a row, the variables."""

    def __init__(self, spec, n_modes: int, n_fields: int, x_start: float, extra_attrs: dict):
        self.spec, self.n_modes, self.x_start, self.extra_attrs = spec, n_modes, x_start, extra_attrs
        self.every, self.dt = spec.output.decimation, spec.solver.time_step
        self.channels = spec.output.channels
        self.track = TrackChannels(spec)
        self.empty = self.variables(np.zeros((0, n_fields)), np.zeros(0))

    def variables(self, block: np.ndarray, distance: np.ndarray) -> dict[str, Variable]:
        """The kept variables of record rows ``block`` whose front wheelset is at ``distance`` [m]."""
        return {**record_variables(block, self.n_modes, self.channels), **self.track.variables(distance)}

    def times(self, row0: int, n: int) -> np.ndarray:
        """Times of record rows row0 ... row0 + n - 1 (as ``(np.arange(rows) + 1) * every * dt``)."""
        return (np.arange(row0, row0 + n) + 1) * self.every * self.dt

    def kept(self, block: np.ndarray, row0: int):
        """(time, distance, variables) of the rows of ``block`` at or after the settling time, or None."""
        t = self.times(row0, block.shape[0])
        keep = t >= self.spec.solver.settling_time
        if not keep.any():
            return None
        if not keep.all():
            block, t = block[keep], t[keep]
        distance = self.distance(t)
        return t, distance, self.variables(block, distance)

    def distance(self, t: np.ndarray) -> np.ndarray:
        return self.x_start + self.spec.solver.speed * t

    def dataset(self, variables: dict[str, Variable], t: np.ndarray) -> xr.Dataset:
        ds = dataset_from_variables(variables, t, self.n_modes, self.spec, self.extra_attrs)
        return ds.assign_coords(distance=("time", self.distance(t), dict(DISTANCE_ATTRS)))


def kept_row_count(n_rows: int, every: int, dt: float, settling_time: float) -> int:
    """How many of ``n_rows`` record rows lie at or after ``settling_time``."""
    return int(np.count_nonzero((np.arange(n_rows) + 1) * every * dt >= settling_time))


class ArraySink:
    """Record rows -> preallocated arrays of the selected variables -> an in-memory Dataset."""

    def __init__(self, spec, n_modes: int, n_fields: int, n_rows: int, x_start: float, extra_attrs: dict):
        self.layout = _Layout(spec, n_modes, n_fields, x_start, extra_attrs)
        n_kept = kept_row_count(n_rows, self.layout.every, self.layout.dt, spec.solver.settling_time)
        self.time = np.empty(n_kept)
        self.arrays = {name: np.empty((n_kept, *v.data.shape[1:]), v.data.dtype) for name, v in self.layout.empty.items()}
        self.n = 0

    def append(self, block: np.ndarray, row0: int) -> None:
        got = self.layout.kept(block, row0)
        if got is None:
            return
        t, _, variables = got
        a, b = self.n, self.n + t.size
        self.time[a:b] = t
        for name, var in variables.items():
            self.arrays[name][a:b] = var.data
        self.n = b

    def dataset(self) -> xr.Dataset:
        n = self.n  # fewer rows than allocated only if the loop stopped early
        variables = {name: Variable(v.dims, self.arrays[name][:n], v.attrs) for name, v in self.layout.empty.items()}
        return self.layout.dataset(variables, self.time[:n])


class NetCDFSink:
    """Record rows -> a netCDF result file, appended chunk by chunk and renamed into place at the end.

    Use as a context manager: on an exception the temporary file is removed and ``path`` is left as
    it was; on success the file gets the usual permissions and replaces ``path`` atomically.
    """

    def __init__(self, path: str | Path, spec, n_modes: int, n_fields: int, x_start: float, extra_attrs: dict):
        self.path = Path(path)
        self.layout = _Layout(spec, n_modes, n_fields, x_start, extra_attrs)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".tmp", dir=self.path.parent)
        os.close(fd)
        self.tmp = Path(tmp)
        self.n = 0
        self._file = None
        self.stats = _Stats()
        self._pending: list[tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]] = []  # (time, distance, data)
        self._pending_bytes = 0

    def __enter__(self) -> NetCDFSink:
        import h5netcdf

        try:
            template = self.layout.dataset(self.layout.empty, np.zeros(0))
            self.attrs = dict(template.attrs)
            encoding = {name: {"chunksizes": _chunks(v.data.shape[1:])} for name, v in self.layout.empty.items()}
            template.to_netcdf(self.tmp, engine=ENGINE, unlimited_dims=["time"], encoding=encoding)
            self._file = h5netcdf.File(self.tmp, "a")
        except BaseException:
            self.tmp.unlink(missing_ok=True)
            raise
        return self

    def append(self, block: np.ndarray, row0: int) -> None:
        got = self.layout.kept(block, row0)
        if got is None:
            return
        self.append_variables(*got)

    def append_variables(self, t: np.ndarray, distance: np.ndarray, variables: dict[str, Variable]) -> None:
        """Append kept rows given as their times, distances and variables.

        The rows are copied (they may be views of the time loop's reused buffer) and gathered up to
        :data:`WRITE_BYTES`, then appended in one go: each append to an HDF5 variable costs about a
        millisecond whatever its size, which at one append per chunk of steps was 10 % of a run."""
        self.stats.add(variables)
        self._pending.append((t.copy(), distance.copy(), {k: v.data.copy() for k, v in variables.items()}))
        self._pending_bytes += t.nbytes + sum(v.data.nbytes for v in variables.values())
        if self._pending_bytes >= WRITE_BYTES:
            self._write_pending()

    def _write_pending(self) -> None:
        if not self._pending:
            return
        t = np.concatenate([p[0] for p in self._pending])
        a, b = self.n, self.n + t.size
        f = self._file
        f.resize_dimension("time", b)
        f["time"][a:b] = t
        f["distance"][a:b] = np.concatenate([p[1] for p in self._pending])
        for name in self._pending[0][2]:
            f[name][a:b] = np.concatenate([p[2][name] for p in self._pending])
        self._pending, self._pending_bytes = [], 0
        self.n = b

    def __exit__(self, exc_type, exc, tb) -> None:
        try:
            if self._file is not None:
                if exc_type is None:
                    self._write_pending()
                self._file.close()
            if exc_type is None:
                os.chmod(self.tmp, 0o666 & ~_umask())  # mkstemp makes 0600
                os.replace(self.tmp, self.path)
        finally:
            self.tmp.unlink(missing_ok=True)


class PartialSink:
    """Record rows -> raw append-only files in ``folder`` (checkpointed runs), -> the netCDF at the end.

    HDF5 files are not crash-safe: a process killed while one is open can leave it unreadable. A
    checkpointed run therefore appends each kept variable's rows to its own flat binary file
    (``<name>.bin``, C order, float64 or the variable's dtype), which a kill can only leave with
    extra rows at its end. ``resume_rows`` reopens the folder and cuts every file back to the rows
    written at the checkpoint. On success the netCDF is written from the files block by block
    (:class:`NetCDFSink`: atomic, memory flat) and the folder is removed; on failure it is kept.
    """

    COPY_ROWS = 20000  # rows per block of the final copy

    def __init__(self, path: str | Path, spec, n_modes: int, n_fields: int, x_start: float, extra_attrs: dict,
                 folder: str | Path, resume_rows: int | None = None):
        self.args = (path, spec, n_modes, n_fields, x_start, extra_attrs)
        self.layout = _Layout(spec, n_modes, n_fields, x_start, extra_attrs)
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.names = ["time", *self.layout.empty]
        self.n = 0 if resume_rows is None else resume_rows
        self._files = {}
        for name in self.names:
            f = open(self.folder / f"{name}.bin", "r+b" if resume_rows is not None else "w+b")  # read back at the end
            f.truncate(self.n * self._row_bytes(name))
            f.seek(0, os.SEEK_END)
            self._files[name] = f
        self.stats = _Stats()
        self.attrs: dict = {}

    def _row_shape(self, name: str) -> tuple[int, ...]:
        return () if name == "time" else self.layout.empty[name].data.shape[1:]

    def _dtype(self, name: str):
        return np.dtype(np.float64) if name == "time" else self.layout.empty[name].data.dtype

    def _row_bytes(self, name: str) -> int:
        return self._dtype(name).itemsize * math.prod(self._row_shape(name))

    def __enter__(self) -> PartialSink:
        return self

    def append(self, block: np.ndarray, row0: int) -> None:
        got = self.layout.kept(block, row0)
        if got is None:
            return
        t, _, variables = got
        self._files["time"].write(np.ascontiguousarray(t, np.float64).tobytes())
        for name, var in variables.items():
            self._files[name].write(np.ascontiguousarray(var.data).tobytes())
        self.n += t.size

    def flush(self) -> None:
        """Hand the rows written so far to the operating system (they survive a killed process)."""
        for f in self._files.values():
            f.flush()

    def _read(self, name: str, a: int, b: int) -> np.ndarray:
        f, width = self._files[name], self._row_bytes(name)
        f.seek(a * width)
        out = np.frombuffer(f.read((b - a) * width), dtype=self._dtype(name)).reshape(b - a, *self._row_shape(name))
        return out

    def __exit__(self, exc_type, exc, tb) -> None:
        self.flush()
        if exc_type is not None:
            for f in self._files.values():
                f.close()
            return
        try:
            with NetCDFSink(*self.args) as final:
                for a in range(0, self.n, self.COPY_ROWS):
                    b = min(self.n, a + self.COPY_ROWS)
                    t = self._read("time", a, b)
                    variables = {name: Variable(v.dims, self._read(name, a, b), v.attrs)
                                 for name, v in self.layout.empty.items()}
                    final.append_variables(t, self.layout.distance(t), variables)
            self.attrs, self.stats = final.attrs, final.stats
        finally:
            for f in self._files.values():
                f.close()
        for name in self.names:
            (self.folder / f"{name}.bin").unlink(missing_ok=True)
        self.folder.rmdir()


def _chunks(shape: tuple[int, ...]) -> tuple[int, ...]:
    per_row = 8 * math.prod(shape)
    return (max(1, CHUNK_BYTES // per_row), *shape)


class _Stats:
    """Running statistics for the run summary (vertical force mean and max, largest |lateral force|)."""

    def __init__(self):
        self.q_sum, self.q_n, self.q_max, self.y_n, self.y_absmax = 0.0, 0, -math.inf, 0, 0.0

    def add(self, variables: dict[str, Variable]) -> None:
        q = variables.get("wheel_rail_vertical_force")
        if q is not None and q.data.size:
            self.q_sum += float(q.data.sum())
            self.q_n += q.data.size
            self.q_max = max(self.q_max, float(q.data.max()))
        y = variables.get("wheel_rail_lateral_force")
        if y is not None and y.data.size:
            self.y_n += y.data.size
            self.y_absmax = max(self.y_absmax, float(np.abs(y.data).max()))

    def summary(self) -> dict:
        """Mean and max vertical force and max |lateral force| [N] (None where not recorded)."""
        return {"q_mean": self.q_sum / self.q_n if self.q_n else None, "q_max": self.q_max if self.q_n else None,
                "y_absmax": self.y_absmax if self.y_n else None}
