"""A sweep's compact results (runs.parquet and sweep.json, without the run directories, as
results/paper/ keeps them) are analysed on their own: the values of keys that were not swept
come from the sweep file kept in sweep.json, each run's scenario rebuilt from its grid and seed."""
import json

import pandas as pd
import pytest

from rockfrag.analysis.sweep import read_sweep
from rockfrag.config import SweepSpec

SWEEP = {"sweep": {"seed": 7, "repeats": 2}, "bed": {"particle_size": 0.25, "length": 3.0},
         "block": {"size": [0.5, 1.0]}, "drop": {"height": [2.0, 5.0]}}


def _compact(root, run_ids=None):
    spec = SweepSpec.from_dict(SWEEP)
    (root / "sweep.json").write_text(json.dumps(spec.describe()))
    rows = [{"run_id": r.run_id, "point": r.point, "repeat": r.repeat, "seed": r.seed,
             "block.size": r.swept["block.size"], "drop.height": r.swept["drop.height"], "broke": False,
             "p_run": 0.1, "probe": True, "path": f"runs/{r.run_id}"} for r in spec.runs()]
    runs = pd.DataFrame(rows)
    if run_ids is not None:
        runs["run_id"] = run_ids
    runs.to_parquet(root / "runs.parquet", index=False)
    return runs


def test_the_unswept_bed_size_comes_from_the_sweep_file(tmp_path):
    _compact(tmp_path)
    sweep = read_sweep(tmp_path)
    assert len(sweep.runs) == 8 and not (tmp_path / "runs").exists()
    assert (sweep.runs["bed_size"] == 0.25).all()
    assert sorted(set(sweep.runs["block_size"])) == [0.5, 1.0]


def test_runs_not_of_the_grid_need_their_result_files(tmp_path):
    _compact(tmp_path, run_ids=[f"x{k}" for k in range(8)])
    with pytest.raises(ValueError, match="result.json: missing"):
        read_sweep(tmp_path)
