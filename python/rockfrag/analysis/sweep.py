"""Reading a sweep directory as laid out in docs/results.md (written by ``rockfrag sweep``)."""
from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from rockfrag.results import load_sweep

#: Standard gravity of the spec (m/s²): v_imp = sqrt(2 g h).
GRAVITY = 9.81

#: runs.parquet columns (dotted scenario keys) -> the result.json ``outcome`` field with the
#: same value, used when a key was not swept and so is not a column.
_GRID_KEYS = {"block.size": "block_size", "drop.height": "drop_height",
              "bed.particle_size": "bed_particle_size"}
_REQUIRED = ("run_id", "point", "repeat", "broke", "path")
_SNAPSHOT = re.compile(r"^contacts_(\d+)\.parquet$")


@dataclass
class Sweep:
    """A sweep on disk.

    Attributes
    ----------
    path : Path
        The sweep directory.
    runs : pandas.DataFrame
        runs.parquet, one row per finished run, with the columns of docs/results.md plus
        ``block_size``, ``drop_height``, ``bed_size`` (m; from the swept keys or from each run's
        result.json), ``impact_velocity`` (m/s, sqrt(2 g h)) and ``run_dir`` (absolute Path).
    meta : dict
        sweep.json (the sweep file, the expanded grid and the sweep seed).
    """

    path: Path
    runs: pd.DataFrame
    meta: dict = field(default_factory=dict)


def _read_outcome(run_dir: Path) -> dict:
    path = run_dir / "result.json"
    try:
        return json.loads(path.read_text())["outcome"]
    except FileNotFoundError:
        raise ValueError(f"{path}: missing (needed for block/bed size or drop height, which "
                         "are not columns of runs.parquet)") from None
    except (json.JSONDecodeError, KeyError) as exc:
        raise ValueError(f"{path}: not a result.json with an 'outcome' ({exc})") from None


def _run_scenarios(meta: dict, run_ids) -> list | None:
    """Each run's scenario, rebuilt from the sweep file kept in sweep.json (the grid and the seeds
    fix every run): the values of keys that were not swept, so that a sweep's compact results
    (runs.parquet and sweep.json, without the run directories) can be analysed on their own.
    None when sweep.json has no sweep file this version reads, or a run is not of its grid."""
    from rockfrag.config import ConfigError, SweepSpec
    try:
        spec = SweepSpec.from_dict(meta["sweep_file"])
    except (KeyError, TypeError, ConfigError):
        return None
    by_id = {r.run_id: r.scenario for r in spec.runs()}
    found = [by_id.get(i) for i in run_ids]
    return None if any(sc is None for sc in found) else found


def read_sweep(sweep_dir) -> Sweep:
    """Read ``SWEEP_DIR/runs.parquet`` (:func:`rockfrag.load_sweep`) and ``sweep.json`` for the analysis.

    Parameters
    ----------
    sweep_dir : str or Path
        A sweep directory (docs/results.md, "A sweep").

    Returns
    -------
    Sweep

    Raises
    ------
    ValueError
        If the directory, runs.parquet or a required column is missing (the message names it).
    """
    path = Path(sweep_dir)
    if not path.is_dir():
        raise ValueError(f"sweep directory {str(path)!r}: no such directory")
    runs_file = path / "runs.parquet"
    runs = load_sweep(path)
    missing = [c for c in _REQUIRED if c not in runs.columns]
    if missing:
        raise ValueError(f"{runs_file}: column(s) {', '.join(missing)} missing "
                         f"(has: {', '.join(runs.columns)})")
    if runs.empty:
        raise ValueError(f"{runs_file}: no runs")
    meta_file = path / "sweep.json"
    meta = json.loads(meta_file.read_text()) if meta_file.is_file() else {}
    runs = runs.copy()
    runs["run_dir"] = [path / p for p in runs["path"]]
    runs["broke"] = runs["broke"].astype(bool)
    outcomes = None
    scenarios = _run_scenarios(meta, runs["run_id"])
    for key, outcome_key in _GRID_KEYS.items():
        name = "bed_size" if key == "bed.particle_size" else outcome_key
        if key in runs.columns:
            runs[name] = runs[key].astype(float)
        elif scenarios is not None:
            runs[name] = [float(sc[key]) for sc in scenarios]
        else:
            if outcomes is None:
                outcomes = [_read_outcome(d) for d in runs["run_dir"]]
            runs[name] = [float(o[outcome_key]) for o in outcomes]
    for col in ("t_imp", "t_frac", "p_run", "strength", "t_would_break"):
        runs[col] = runs[col].astype(float) if col in runs.columns else np.nan
    runs["probe"] = runs["probe"].astype(bool) if "probe" in runs.columns else False
    runs["would_break"] = runs["would_break"].astype(bool) if "would_break" in runs.columns else runs["broke"]
    runs["impact_velocity"] = np.sqrt(2.0 * GRAVITY * runs["drop_height"])
    return Sweep(path, runs.sort_values(["point", "repeat"]).reset_index(drop=True), meta)


def contact_snapshots(run_dir) -> list[tuple[int, Path]]:
    """The force-chain snapshots ``contacts_<k>.parquet`` of a run directory, sorted by k."""
    found = []
    for p in Path(run_dir).glob("contacts_*.parquet"):
        m = _SNAPSHOT.match(p.name)
        if m:
            found.append((int(m.group(1)), p))
    return sorted(found)
