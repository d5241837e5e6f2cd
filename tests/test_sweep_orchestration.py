"""Sweeps: a process pool and a Dask cluster give the same index; kills lose and duplicate nothing."""
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pandas as pd
import pytest

from rockfrag.config import load_sweep_file
from rockfrag.sweeper import SweepError, rebuild_index, sweep

DATA = Path(__file__).parent / "data"
SWEEP = DATA / "sweep_tiny.toml"
N_RUNS = 6


def _comparable(frame: pd.DataFrame) -> pd.DataFrame:
    return frame.drop(columns=["wall_s"]).reset_index(drop=True)


def _run_dirs(out: Path) -> list[str]:
    return sorted(p.name for p in (out / "runs").iterdir())


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("pool")
    return sweep(SWEEP, out, workers=2, progress=False), out


def test_pool_sweep_runs_every_run_once(pool_sweep):
    index, out = pool_sweep
    runs = load_sweep_file(SWEEP).runs()
    assert list(index["run_id"]) == [r.run_id for r in runs] == _run_dirs(out)
    assert list(index["drop.height"]) == [2.0] * 3 + [10.0] * 3
    assert list(index["seed"]) == [r.seed for r in runs]
    assert (out / "sweep.json").exists()
    assert len(list((out / "beds").glob("bed-*.npz"))) == 3       # one bed per repeat, shared by both heights
    for r in index.itertuples():
        assert (out / r.path / "result.json").exists()


def test_restart_of_a_finished_sweep_runs_nothing(pool_sweep):
    index, out = pool_sweep
    before = {p: (out / "runs" / p / "result.json").stat().st_mtime_ns for p in _run_dirs(out)}
    again = sweep(SWEEP, out, workers=2, progress=False)
    pd.testing.assert_frame_equal(again, index)
    assert before == {p: (out / "runs" / p / "result.json").stat().st_mtime_ns for p in _run_dirs(out)}


def test_another_sweep_in_the_same_folder_is_refused(pool_sweep, tmp_path):
    _, out = pool_sweep
    other = tmp_path / "other.toml"
    other.write_text(SWEEP.read_text().replace("seed = 11", "seed = 12"))
    with pytest.raises(ValueError, match="holds another sweep"):
        sweep(other, out, workers=1, progress=False)


def test_dask_local_cluster_gives_the_same_index(pool_sweep, tmp_path):
    distributed = pytest.importorskip("distributed")
    index, _ = pool_sweep
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        dask_index = sweep(SWEEP, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False)
    pd.testing.assert_frame_equal(_comparable(dask_index), _comparable(index))


def test_sweep_killed_with_sigkill_and_restarted_has_every_run_once(pool_sweep, tmp_path):
    index, _ = pool_sweep
    out = tmp_path / "killed"
    command = [sys.executable, "-m", "rockfrag.cli", "sweep", str(SWEEP), "--out", str(out),
               "--workers", "2", "--quiet"]
    proc = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        done = [p for p in (out / "runs").glob("p*") if p.is_dir()] if (out / "runs").exists() else []
        if len(done) >= 2:
            break
        time.sleep(0.05)
    assert proc.poll() is None, f"the sweep ended before it was killed: {proc.stderr.read()}"
    os.killpg(proc.pid, signal.SIGKILL)       # the CLI and its workers: a power loss
    proc.wait()
    finished = [p.name for p in (out / "runs").glob("p*")]
    assert 2 <= len(finished) < N_RUNS
    restarted = subprocess.run(command, capture_output=True, text=True)
    assert restarted.returncode == 0, restarted.stderr
    final = pd.read_parquet(out / "runs.parquet")
    assert sorted(final["run_id"]) == sorted(set(final["run_id"])) == _run_dirs(out)
    assert len(final) == N_RUNS
    pd.testing.assert_frame_equal(_comparable(final), _comparable(index))


def test_dask_worker_killed_mid_run_does_not_lose_the_sweep(pool_sweep, tmp_path):
    distributed = pytest.importorskip("distributed")
    index, _ = pool_sweep
    out = tmp_path / "dask-killed"
    killed = []

    def kill_a_worker_mid_run():
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not killed:
            for tmp in (out / "runs").glob(".tmp-p*") if (out / "runs").exists() else []:
                pid = int(tmp.name.rsplit("-", 1)[1])
                os.kill(pid, signal.SIGKILL)
                killed.append((tmp.name, pid))
                return
            time.sleep(0.01)

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        killer = threading.Thread(target=kill_a_worker_mid_run)
        killer.start()
        result = sweep(SWEEP, out, scheduler=cluster.scheduler_address, retries=3, progress=False)
        killer.join()
    assert killed, "no run was seen in progress"
    assert list(result["run_id"]) == _run_dirs(out)
    pd.testing.assert_frame_equal(_comparable(result), _comparable(index))


def test_rebuild_index_reads_only_finished_runs(pool_sweep, tmp_path):
    import shutil
    _, out = pool_sweep
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    shutil.rmtree(copy / "runs" / "p0001-r002")
    (copy / "runs" / ".tmp-p0001-r002-host-1").mkdir()
    frame = rebuild_index(load_sweep_file(SWEEP), copy)
    assert len(frame) == N_RUNS - 1 and "p0001-r002" not in set(frame["run_id"])


def test_failed_runs_are_reported_and_the_others_kept(tmp_path):
    bad = tmp_path / "bad.toml"
    # a time step far above the stability bound: the engine refuses it in every run
    bad.write_text(SWEEP.read_text().replace("[output]", "[output]\n").replace(
        "[solver]", "[solver]\ndt = 0.001"))
    with pytest.raises(SweepError) as info:
        sweep(bad, tmp_path / "failing", workers=1, progress=False)
    assert len(info.value.failures) == N_RUNS
    assert pd.read_parquet(tmp_path / "failing" / "runs.parquet").empty


def test_the_analysis_reads_a_real_sweep(pool_sweep, tmp_path):
    # The sweep's files as written by the runner, analysed end to end: P per grid point, the
    # fit of k, size distributions, force chains and the report.
    from rockfrag.analysis.pipeline import AnalysisSettings, analyze_sweep

    index, out = pool_sweep
    result = analyze_sweep(out, tmp_path / "analysis", AnalysisSettings(n_bootstrap=20))
    names = {p.name for p in result.files}
    assert {"report.html", "k.json", "points.csv", "grading.csv"} <= names
    assert any(n.startswith("force_chains") for n in names), result.notes
    points = result.tables["points"]
    broke = index.groupby("drop.height")["broke"].sum()
    assert list(points["drop_height"]) == [2.0, 10.0] and list(points["repeats"]) == [3, 3]
    assert list(points["broken"]) == [broke[2.0], broke[10.0]]
    assert list(points["probability"]) == [broke[2.0] / 3, broke[10.0] / 3]
    runs = result.tables["runs_breakage"]
    assert list(runs["n_fragments"]) == list(index["n_fragments"])
    assert result.fit.n_points == 2 and result.fit.k > 0
