"""A sweep run in parts (``rockfrag sweep --points``) and joined (``rockfrag merge``) is the
sweep run whole: the same runs, seeds and index."""
from pathlib import Path

import pandas as pd
import pytest

from rockfrag.cli import main
from rockfrag.cli.sweep import point_list

SWEEP = Path(__file__).parent / "data" / "sweep_tiny.toml"


def test_point_lists():
    assert point_list("0-2,5") == [0, 1, 2, 5] and point_list("3") == [3]
    with pytest.raises(Exception, match="indices and ranges"):
        point_list("a-b")


def test_parts_merge_into_the_whole_sweep(tmp_path):
    whole, a, b, merged = (tmp_path / n for n in ("whole", "a", "b", "merged"))
    assert main(["sweep", str(SWEEP), "--out", str(a), "--points", "0", "--workers", "2", "--quiet"]) == 0
    assert main(["sweep", str(SWEEP), "--out", str(b), "--points", "1", "--workers", "2", "--quiet"]) == 0
    assert set(pd.read_parquet(a / "runs.parquet")["point"]) == {0}
    assert main(["merge", str(a), str(b), "--out", str(merged)]) == 0
    # the whole sweep started in the merged directory has nothing left to run
    assert main(["sweep", str(SWEEP), "--out", str(merged), "--quiet"]) == 0
    index = pd.read_parquet(merged / "runs.parquet")
    assert list(index["point"]) == [0, 0, 0, 1, 1, 1]
    assert main(["sweep", str(SWEEP), "--out", str(whole), "--workers", "2", "--quiet"]) == 0
    cols = [c for c in index.columns if c != "wall_s"]
    pd.testing.assert_frame_equal(index[cols], pd.read_parquet(whole / "runs.parquet")[cols])


def test_merge_refuses_parts_of_other_sweeps(tmp_path, capsys):
    a, other = tmp_path / "a", tmp_path / "other"
    assert main(["sweep", str(SWEEP), "--out", str(a), "--points", "0", "--quiet"]) == 0
    changed = tmp_path / "changed.toml"
    changed.write_text(SWEEP.read_text().replace("seed = 11", "seed = 12"))
    assert main(["sweep", str(changed), "--out", str(other), "--points", "0", "--quiet"]) == 0
    assert main(["merge", str(a), str(other), "--out", str(tmp_path / "m")]) == 2
    assert "hold different sweeps" in capsys.readouterr().err
    assert main(["sweep", str(SWEEP), "--out", str(a), "--points", "7", "--quiet"]) == 2
    assert "points [7]: the sweep has grid points 0 … 1" in capsys.readouterr().err


def test_repeats_grow_a_sweep_a_few_at_a_time(tmp_path, capsys):
    out = tmp_path / "grown"
    assert main(["sweep", str(SWEEP), "--out", str(out), "--repeats", "0", "--quiet"]) == 0
    first = pd.read_parquet(out / "runs.parquet")
    assert sorted(first["repeat"]) == [0, 0]
    # the rest of the repeats later, with the same seeds as the sweep run whole
    assert main(["sweep", str(SWEEP), "--out", str(out), "--repeats", "1-2", "--quiet"]) == 0
    index = pd.read_parquet(out / "runs.parquet")
    assert sorted(index["repeat"]) == [0, 0, 1, 1, 2, 2]
    from rockfrag.config import load_sweep_file
    seeds = {r.run_id: r.seed for r in load_sweep_file(SWEEP).runs()}
    assert all(seeds[i] == s for i, s in zip(index["run_id"], index["seed"]))
    assert main(["sweep", str(SWEEP), "--out", str(out), "--repeats", "3", "--quiet"]) == 2
    assert "repeats [3]: the sweep has repeats 0 … 2" in capsys.readouterr().err
