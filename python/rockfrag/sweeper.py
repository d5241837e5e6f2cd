"""Sweeps: ``rockfrag.sweep(sweep_file, out)`` runs every run of a grid on a local process pool
or a Dask cluster, each run into its own directory, and keeps ``runs.parquet`` as the index.

Restartable by construction (docs/results.md): a run is written into a temporary directory
renamed to ``runs/<run_id>/`` when complete, finished runs are skipped when the same sweep is
started again, and ``runs.parquet`` is rebuilt from the finished run directories. The beds are
deposited first, once per distinct bed (same inputs and seed), into the bed cache
(``SWEEP_DIR/beds`` unless ``bed.cache_dir`` is given), and the runs read them from there.
On Dask, a task whose worker dies is run again elsewhere (``retries``); a second attempt of a
run that already finished is discarded.
"""
from __future__ import annotations

import json
import multiprocessing
import os
import time
import uuid
from concurrent import futures as _futures
from pathlib import Path

import pandas as pd

from rockfrag.config import Scenario, SweepSpec, load_sweep_file
from rockfrag.results import (commit_run_dir, index_frame, is_finished, load_sweep, read_result,
                              remove_stale_temporaries, run_row, temporary_run_dir, write_json, write_parquet)

#: Seconds between two rebuilds of runs.parquet while runs finish.
_INDEX_EVERY = 30.0
#: Job-queue systems of ``--cluster`` (dask-jobqueue class names).
CLUSTERS = {"slurm": "SLURMCluster", "pbs": "PBSCluster", "sge": "SGECluster", "lsf": "LSFCluster",
            "htcondor": "HTCondorCluster"}


class SweepError(RuntimeError):
    """Runs of a sweep failed; ``failures`` maps run_id to the error message."""

    def __init__(self, failures: dict):
        self.failures = failures
        super().__init__(f"{len(failures)} run(s) failed: " +
                         "; ".join(f"{k}: {v}" for k, v in sorted(failures.items())))


def _single_thread_engine() -> None:
    """One engine thread per worker process (the engine's rayon pool reads it when first used)."""
    os.environ.setdefault("RAYON_NUM_THREADS", "1")


def _deposit_task(given: dict, cache_dir: str) -> str:
    """Deposit (or find in the cache) the bed of a run; returns the cache folder."""
    _single_thread_engine()
    from rockfrag.runner import deposit
    deposit(Scenario(given), cache_dir)
    return cache_dir


def _run_task(run_id: str, given: dict, sweep_dir: str, cache_dir: str) -> str:
    """Run one run of a sweep into ``runs/<run_id>/`` (atomically); "done" or "exists"."""
    _single_thread_engine()
    from rockfrag.runner import run
    runs_dir = Path(sweep_dir) / "runs"
    final = runs_dir / run_id
    if is_finished(final):
        return "exists"
    tmp = temporary_run_dir(runs_dir, run_id)
    run(Scenario(given), out=tmp, progress=False, cache_dir=cache_dir)
    return "done" if commit_run_dir(tmp, final) else "exists"


def _bed_key(scenario: Scenario) -> str:
    """What makes two runs' beds the same (the inputs of the deposition)."""
    keys = [k for k in scenario.values if k.startswith(("bed.", "material.")) and k != "bed.cache_dir"]
    keys += ["solver.stiffness_scale", "solver.contact_energy", "drop.gravity"]
    from rockfrag.runner import bed_seed
    return json.dumps({**{k: scenario[k] for k in keys}, "bed.seed": bed_seed(scenario)}, sort_keys=True)


class _Pool:
    """A local process pool (spawn context: a fresh interpreter per worker)."""

    def __init__(self, workers: int):
        self.executor = _futures.ProcessPoolExecutor(max_workers=workers,
                                                     mp_context=multiprocessing.get_context("spawn"))

    def submit(self, fn, *args, key: str):
        return self.executor.submit(fn, *args)

    def as_completed(self, futures):
        return _futures.as_completed(futures)

    def close(self):
        self.executor.shutdown(wait=True, cancel_futures=True)


class _Dask:
    """A Dask distributed client: an existing scheduler, or a job-queue cluster it starts."""

    def __init__(self, scheduler: str | None, cluster: str | None, workers: int, retries: int):
        try:
            import distributed
        except ImportError:
            raise ValueError("--scheduler/--cluster need Dask: pip install 'rockfrag[dask]'") from None
        self.cluster = _job_queue_cluster(cluster, workers) if cluster else None
        self.client = distributed.Client(self.cluster if self.cluster is not None else scheduler)
        self.retries, self.token = retries, uuid.uuid4().hex[:8]
        self._as_completed = distributed.as_completed

    def submit(self, fn, *args, key: str):
        return self.client.submit(fn, *args, key=f"rockfrag-{key}-{self.token}", pure=False,
                                  retries=self.retries)

    def as_completed(self, futures):
        return self._as_completed(futures)

    def close(self):
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _job_queue_cluster(name: str, workers: int):
    """A dask-jobqueue cluster of ``workers`` single-core jobs, configured by the user's
    dask-jobqueue configuration (~/.config/dask/jobqueue.yaml: queue, account, memory, ...)."""
    if name not in CLUSTERS:
        raise ValueError(f"--cluster {name}: not known; must be one of {', '.join(CLUSTERS)}")
    try:
        import dask_jobqueue
    except ImportError:
        raise ValueError(f"--cluster {name} needs dask-jobqueue: pip install 'rockfrag[cluster]'") from None
    cluster = getattr(dask_jobqueue, CLUSTERS[name])(cores=1, processes=1)
    cluster.scale(jobs=workers)
    return cluster


def _prepare(spec: SweepSpec, out: Path) -> None:
    """Create the sweep directory with its sweep.json, or check it holds this same sweep."""
    (out / "runs").mkdir(parents=True, exist_ok=True)
    description = json.loads(json.dumps(spec.describe()))
    path = out / "sweep.json"
    if path.exists():
        try:
            with open(path) as f:
                held = json.load(f)
        except json.JSONDecodeError as err:
            raise ValueError(f"{path} is not readable JSON ({err}): it was changed or damaged; "
                             "restore it or use another --out") from None
        if held != description:
            differ = sorted(k for k in set(held) | set(description) if held.get(k) != description.get(k))
            raise ValueError(f"{out} holds another sweep: its sweep.json differs from "
                             f"{spec.source or 'this sweep'} in {', '.join(differ)} (the sweep file changed "
                             "since the sweep started?): use another --out, or restore the sweep file")
    else:
        write_json(path, description)


def rebuild_index(spec: SweepSpec, out: str | os.PathLike) -> pd.DataFrame:
    """Write ``runs.parquet`` from the finished run directories of ``spec`` and return it."""
    out = Path(out)
    rows = []
    for r in spec.runs():
        if is_finished(out / "runs" / r.run_id):
            result = read_result(out / "runs" / r.run_id)
            rows.append(run_row(result, r.swept, r.run_id, r.point, r.repeat, f"runs/{r.run_id}"))
    frame = index_frame(rows, list(spec.swept))
    write_parquet(out / "runs.parquet", frame)
    return frame


def sweep(spec: SweepSpec | str | os.PathLike, out: str | os.PathLike, *, workers: int | None = None,
          scheduler: str | None = None, cluster: str | None = None, retries: int = 3,
          progress: bool = True, points: list[int] | None = None,
          repeats: list[int] | None = None) -> pd.DataFrame:
    """Run the sweep ``spec`` (a SweepSpec or a sweep file) into ``out``; return runs.parquet.

    Parameters
    ----------
    spec : SweepSpec or path
    out : path
        Sweep directory (docs/results.md). Started again with the same sweep, it skips the
        finished runs and reruns the unfinished ones.
    workers : int, optional
        Local worker processes (default: the number of CPUs), or job-queue jobs with ``cluster``.
    scheduler : str, optional
        Address of a running Dask scheduler (e.g. ``tcp://host:8786``): run there instead.
    cluster : str, optional
        Start a dask-jobqueue cluster (``slurm``, ``pbs``, ``sge``, ``lsf``, ``htcondor``).
    retries : int
        Dask: how many times a task is run again after its worker died or it failed.
    progress : bool
        Show progress bars over beds and runs.
    points : list of int, optional
        Run only these grid points (a part of the sweep: parts run on other machines into
        their own directories are joined by :func:`merge_sweeps`).
    repeats : list of int, optional
        Run only these repeats of each point (a study grown a few repeats at a time over all
        its points; the same command with more repeats resumes it).

    Raises
    ------
    SweepError
        when runs failed (the others are kept and indexed; starting again retries the failed).
    """
    if not isinstance(spec, SweepSpec):
        spec = load_sweep_file(spec)
    out = Path(out).resolve()
    _prepare(spec, out)
    remove_stale_temporaries(out / "runs")
    runs = spec.runs()
    if points is not None:
        grid = len(spec.points())
        bad = sorted({p for p in points if not 0 <= p < grid})
        if bad:
            raise ValueError(f"points {bad}: the sweep has grid points 0 … {grid - 1}")
        runs = [r for r in runs if r.point in set(points)]
    if repeats is not None:
        bad = sorted({r for r in repeats if not 0 <= r < spec.repeats})
        if bad:
            raise ValueError(f"repeats {bad}: the sweep has repeats 0 … {spec.repeats - 1}")
        runs = [r for r in runs if r.repeat in set(repeats)]
    pending = [r for r in runs if not is_finished(out / "runs" / r.run_id)]
    rebuild_index(spec, out)
    if not pending:
        return load_sweep(out)
    workers = workers or os.cpu_count() or 1
    backend = _Dask(scheduler, cluster, workers, retries) if (scheduler or cluster) else _Pool(workers)
    failures: dict = {}
    try:
        _deposit_beds(backend, pending, out, failures, progress)
        _run_all(backend, spec, pending, out, failures, progress, len(runs))
    finally:
        backend.close()
        remove_stale_temporaries(out / "runs")
        rebuild_index(spec, out)
    if failures:
        raise SweepError(failures)
    return load_sweep(out)


def _cache_dir(scenario: Scenario, out: Path) -> str:
    return str(Path(scenario["bed.cache_dir"]).resolve()) if scenario["bed.cache_dir"] else str(out / "beds")


def _bar(progress: bool, **kwargs):
    from tqdm import tqdm
    return tqdm(disable=not progress, **kwargs)


def _deposit_beds(backend, pending, out: Path, failures: dict, progress: bool) -> None:
    """Deposit every distinct bed of the pending runs once, before the runs are dispatched."""
    beds: dict = {}
    for r in pending:
        beds.setdefault(_bed_key(r.scenario), r)
    jobs = {backend.submit(_deposit_task, r.scenario.given, _cache_dir(r.scenario, out), key=f"bed-{r.run_id}"): r
            for r in beds.values()}
    with _bar(progress, total=len(jobs), desc="beds", unit="bed") as bar:
        for job in backend.as_completed(list(jobs)):
            try:
                job.result()
            except Exception as err:  # the runs that need this bed will fail and say why
                failures[f"bed of {jobs[job].run_id}"] = f"{type(err).__name__}: {err}"
            bar.update(1)


def _run_all(backend, spec, pending, out: Path, failures: dict, progress: bool, total: int) -> None:
    jobs = {backend.submit(_run_task, r.run_id, r.scenario.given, str(out), _cache_dir(r.scenario, out),
                           key=r.run_id): r for r in pending}
    last_index = time.monotonic()
    with _bar(progress, total=total, initial=total - len(pending), desc="runs", unit="run") as bar:
        for job in backend.as_completed(list(jobs)):
            try:
                job.result()
            except Exception as err:
                failures[jobs[job].run_id] = f"{type(err).__name__}: {err}"
            bar.update(1)
            if time.monotonic() - last_index > _INDEX_EVERY:
                rebuild_index(spec, out)
                last_index = time.monotonic()


def merge_sweeps(out: str | os.PathLike, parts: list[str | os.PathLike]) -> pd.DataFrame:
    """Join the finished runs of ``parts`` (directories of the same sweep, e.g. run in parts on
    several machines with ``points``) into ``out``; return its rebuilt runs.parquet.

    Every part must hold the same sweep.json (``out``, when it exists, too). A run already in
    ``out`` is kept; the others are copied to a temporary directory and renamed, so an
    interrupted merge is started again safely.
    """
    import shutil

    out = Path(out).resolve()
    metas = []
    for part in parts:
        path = Path(part) / "sweep.json"
        if not path.is_file():
            raise ValueError(f"{part}: no sweep.json; not a sweep directory")
        metas.append((path, json.loads(path.read_text())))
    first_path, meta = metas[0]
    for path, other in metas[1:] + ([(out / "sweep.json", json.loads((out / "sweep.json").read_text()))]
                                    if (out / "sweep.json").is_file() else []):
        if other != meta:
            raise ValueError(f"{path} and {first_path} hold different sweeps: only parts of one sweep merge")
    spec = SweepSpec.from_dict(meta["sweep_file"])
    if meta.get("common_seeds"):
        from dataclasses import replace
        spec = replace(spec, common=tuple(meta["common_seeds"]))
    (out / "runs").mkdir(parents=True, exist_ok=True)
    if not (out / "sweep.json").exists():
        write_json(out / "sweep.json", meta)
    for part in parts:
        for run_dir in sorted((Path(part) / "runs").glob("p*")):
            final = out / "runs" / run_dir.name
            if is_finished(run_dir) and not is_finished(final):
                tmp = temporary_run_dir(out / "runs", run_dir.name)
                shutil.copytree(run_dir, tmp, dirs_exist_ok=True)
                commit_run_dir(tmp, final)
    return rebuild_index(spec, out)


__all__ = ["sweep", "merge_sweeps", "rebuild_index", "SweepError", "CLUSTERS", "load_sweep"]
