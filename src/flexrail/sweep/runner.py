"""``flexrail.sweep.run(study, client=None)``: plan, check what is done, run the rest on Dask, tabulate.

Without a client a :class:`distributed.LocalCluster` of single-threaded process workers is
started on this machine (``workers`` of them, default one per core) and closed at the end;
``scheduler='tcp://host:8786'`` connects to a running cluster instead; a given ``client`` is
used as it is and left open. Workers write the case files themselves, so on a cluster the output
folder must be on a file system that the workers share with the client.
"""

from __future__ import annotations

import contextlib
import json
import time
import uuid
from pathlib import Path
from typing import Any, Iterator

import xarray as xr

from flexrail.sweep import store
from flexrail.sweep.cases import Plan, plan_study
from flexrail.sweep.metrics import check_metrics, metrics_hash
from flexrail.sweep.study import Study, load_study
from flexrail.sweep.table import metrics_dataset, write_tables


def prepare(study: Study | str | Path, output_dir: str | Path | None = None) -> tuple[Plan, Path, dict[str, store.Stored]]:
    """The plan, the output folder and the checked state of every distinct valid case (nothing runs)."""
    if not isinstance(study, Study):
        study = load_study(study)
    check_metrics(study.metrics)
    plan = plan_study(study)
    out = Path(output_dir) if output_dir is not None else study.default_output()
    sha, names = metrics_hash(study.metrics), [m.name for m in study.metrics]
    stored = {cid: store.check_stored(out, case, sha, names) for cid, case in plan.runnable().items()}
    return plan, out, stored


@contextlib.contextmanager
def _client(client, workers: int | None, scheduler: str | None, warm_config: str | None) -> Iterator[Any]:
    from distributed import Client, LocalCluster

    if client is not None:
        yield client
        return
    if scheduler is not None:
        with Client(scheduler) as c:
            yield c
        return
    from flexrail.solver.compiled import kernels_cached
    from flexrail.sweep.worker import warm_kernels

    if warm_config is not None and not kernels_cached():
        warm_kernels(warm_config)  # fills the on-disk Numba cache once, so the workers only load it
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0") as cluster:
        with Client(cluster) as c:
            yield c


def _task(plan: Plan, out: Path, case, mode: str, sha: str) -> dict[str, Any]:
    study = plan.study
    return {"case_id": case.case_id, "config": case.config_json, "mode": mode, "study": study.name,
            "path": str(store.case_path(out, case.case_id).resolve()), "point": case.describe(),
            "metrics": [m.model_dump(mode="json") for m in study.metrics], "metrics_sha256": sha,
            "keep_results": study.keep_results}


def _progress_bar(enabled: bool, total: int):
    if not enabled:
        return contextlib.nullcontext(None)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn, TimeRemainingColumn

    return Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                    TextColumn("ETA"), TimeRemainingColumn(), transient=False)


def _collect(client, tasks: list[dict[str, Any]], progress: bool, records: dict[str, dict]) -> list[dict]:
    """Run the tasks, adding each finished case to ``records`` as it arrives (kept on interruption)."""
    from distributed import as_completed

    from flexrail.sweep.worker import KernelWarmup, run_case, worker_report

    runs = [t for t in tasks if t["mode"] == "run"]
    if runs:  # recomputing metrics from stored files needs no kernels
        client.register_plugin(KernelWarmup(runs[0]["config"]), name="flexrail-kernel-warmup")
    token = uuid.uuid4().hex[:8]
    futures = [client.submit(run_case, t, key=f"flexrail-case-{t['case_id']}-{token}", pure=False) for t in tasks]
    by_key = {f.key: t for f, t in zip(futures, tasks)}
    n_bad = 0
    try:
        with _progress_bar(progress, len(tasks)) as bar:
            job = bar.add_task("cases", total=len(tasks)) if bar else None
            for fut in as_completed(futures):
                task = by_key[fut.key]
                try:
                    rec = fut.result()
                except Exception as exc:  # e.g. KilledWorker after repeated worker deaths
                    rec = {"case_id": task["case_id"], "status": "failed", "error_type": type(exc).__name__,
                           "message": str(exc), "source": task["mode"], "wall_s": 0.0, "pid": None}
                records[task["case_id"]] = rec
                fut.release()
                n_bad += rec["status"] != "ok"
                if bar:
                    bar.update(job, advance=1, description=f"cases ({n_bad} failed)" if n_bad else "cases")
    except BaseException:
        client.cancel(futures)
        raise
    return list(client.run(worker_report).values())


def run(study: Study | str | Path, client=None, *, output_dir: str | Path | None = None, workers: int | None = None,
        scheduler: str | None = None, progress: bool = False, plots: bool = True) -> xr.Dataset:
    """Run a study and return its metrics Dataset (also written to ``output_dir``).

    Complete cases found in ``output_dir`` (checked: readable, same configuration, same metric
    definitions) are reused; failed and invalid cases are logged in ``failures.json`` and do not
    stop the others. Interrupting the run keeps every finished case: run again to resume.
    """
    t0 = time.perf_counter()
    plan, out, stored = prepare(study, output_dir)
    (out / store.CASES).mkdir(parents=True, exist_ok=True)
    store.remove_stale_temporaries(out)
    store.write_json(out / "study.json", json.loads(plan.study.model_dump_json()))
    records = {cid: s.record for cid, s in stored.items() if s.state == "complete"}
    sha = metrics_hash(plan.study.metrics)
    runnable = plan.runnable()
    tasks = [_task(plan, out, runnable[cid], "recompute" if s.state == "recompute" else "run", sha)
             for cid, s in stored.items() if s.state != "complete"]
    reports: list[dict] = []
    try:
        if tasks:
            warm = next((t["config"] for t in tasks if t["mode"] == "run"), None)
            with _client(client, workers, scheduler, warm) as c:
                reports = _collect(c, tasks, progress, records)
    finally:
        ds = _write_outputs(plan, out, records, stored, reports, time.perf_counter() - t0, plots)
    return ds


def _write_outputs(plan: Plan, out: Path, records, stored, reports, wall: float, plots: bool) -> xr.Dataset:
    ds = metrics_dataset(plan, records)
    write_tables(ds, out)
    store.write_json(out / "failures.json", store.failure_entries(plan, records))
    store.write_case_log(out / "cases.csv", plan, records)
    sources = [r.get("source") for r in records.values()]
    summary = {
        "study": plan.study.name, "cases": len(plan.cases), "distinct_runs": len(plan.runnable()),
        "invalid": len(plan.invalid()), "reused": sources.count("reused"), "ran": sources.count("run"),
        "recomputed": sources.count("recompute"), "failed": sum(r["status"] == "failed" for r in records.values()),
        "pending": len(plan.runnable()) - len(records), "wall_s": round(wall, 3),
        "ran_ids": sorted(cid for cid, r in records.items() if r.get("source") == "run"),
        "stored_states": {cid: {"state": s.state, "reason": s.reason} for cid, s in stored.items()},
        "workers": reports,
    }
    store.write_json(out / "run.json", summary)
    if plots:
        from flexrail.sweep.plot import save_figures

        save_figures(ds, out)
    return ds
