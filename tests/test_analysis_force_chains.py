"""Force-chain snapshots: choice of snapshot and the picture (line width ∝ normal force)."""
import numpy as np
import pandas as pd
import pytest
from matplotlib.collections import LineCollection

from rockfrag.analysis.force_chains import force_chain_figure, read_snapshot, strongest_snapshot


def _snapshot(forces, t=0.0):
    n = len(forces)
    return pd.DataFrame({"time": np.full(n, t), "body_a": np.arange(n), "body_b": np.full(n, -1),
                         "xa": np.arange(n, dtype=float), "ya": 0.0, "za": 1.0,
                         "xb": np.arange(n, dtype=float), "yb": 0.0, "zb": 0.0,
                         "px": 0.0, "py": 0.0, "pz": 0.0, "normal_force": forces,
                         "tangential_force": 0.0})


def test_strongest_snapshot(tmp_path):
    empty, run = tmp_path / "a", tmp_path / "b"
    empty.mkdir()
    run.mkdir()
    _snapshot([1.0, 2.0]).to_parquet(run / "contacts_0.parquet")
    _snapshot([5.0, 1.0], t=0.1).to_parquet(run / "contacts_1.parquet")
    _snapshot([0.5]).to_parquet(run / "contacts_10.parquet")
    run_dir, k, table = strongest_snapshot([empty, run])
    assert run_dir == run and k == 1 and table["time"].iloc[0] == 0.1
    assert strongest_snapshot([empty]) is None


def test_line_width_proportional_to_force():
    forces = np.array([1.0, 2.0, 4.0, 8.0])
    fig = force_chain_figure(_snapshot(forces), max_width=6.0)
    lines = [c for c in fig.axes[0].collections if isinstance(c, LineCollection)][0]
    np.testing.assert_allclose(lines.get_linewidths(), 6.0 * forces / 8.0)
    segs = lines.get_segments()
    np.testing.assert_allclose(segs[2], [[2.0, 1.0], [2.0, 0.0]])  # (x, z) of a and b
    assert fig.axes[0].get_xlabel() == "x (m)" and fig.axes[0].get_ylabel() == "z (m)"


def test_bad_plane_and_columns(tmp_path):
    with pytest.raises(ValueError, match="plane = 'xx'"):
        force_chain_figure(_snapshot([1.0]), plane="xx")
    _snapshot([1.0]).drop(columns=["normal_force"]).to_parquet(tmp_path / "contacts_0.parquet")
    with pytest.raises(ValueError, match="normal_force missing"):
        read_snapshot(tmp_path / "contacts_0.parquet")
