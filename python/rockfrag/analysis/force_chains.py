"""Contact force chains from a recorded snapshot (``contacts_<k>.parquet``, docs/results.md)."""
from __future__ import annotations

import numpy as np
import pandas as pd

from rockfrag.analysis.sweep import contact_snapshots

#: Columns a snapshot needs.
SNAPSHOT_COLUMNS = ("time", "body_a", "body_b", "xa", "ya", "za", "xb", "yb", "zb", "normal_force")
_AXES = {"x": ("xa", "xb"), "y": ("ya", "yb"), "z": ("za", "zb")}


def read_snapshot(path) -> pd.DataFrame:
    """A contacts snapshot, checked for the columns of docs/results.md."""
    table = pd.read_parquet(path)
    missing = [c for c in SNAPSHOT_COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(f"{path}: column(s) {', '.join(missing)} missing")
    return table


def strongest_snapshot(run_dirs) -> tuple[object, int, pd.DataFrame] | None:
    """The snapshot with the largest total normal force in the first run that has snapshots.

    Parameters
    ----------
    run_dirs : iterable of Path
        Run directories in order of preference (e.g. broken runs first).

    Returns
    -------
    (run_dir, k, table) or None when no run recorded a snapshot.
    """
    for run_dir in run_dirs:
        snaps = contact_snapshots(run_dir)
        if snaps:
            tables = [(k, read_snapshot(p)) for k, p in snaps]
            k, table = max(tables, key=lambda kt: kt[1]["normal_force"].sum())
            return run_dir, k, table
    return None


def force_chain_figure(contacts: pd.DataFrame, plane: str = "xz", max_width: float = 6.0,
                       title: str | None = None):
    """Draw the contact network projected on a vertical plane, line width ∝ normal force.

    Each contact is a line between the two body centres (for a wall contact, body_b = −1,
    from the body centre to the contact point), its width max_width · F_n / max F_n (points)
    and its colour the normal force.

    Parameters
    ----------
    contacts : pandas.DataFrame
        A snapshot (:func:`read_snapshot`).
    plane : str
        Two of "x", "y", "z": horizontal then vertical axis, e.g. "xz".
    max_width : float
        Line width of the largest force (points).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    if len(plane) != 2 or any(a not in _AXES for a in plane) or plane[0] == plane[1]:
        raise ValueError(f"plane = {plane!r}: must be two different letters of x, y, z (e.g. 'xz')")
    (ua, ub), (va, vb) = _AXES[plane[0]], _AXES[plane[1]]
    force = contacts["normal_force"].to_numpy(float)
    segs = np.stack([np.column_stack([contacts[ua], contacts[va]]),
                     np.column_stack([contacts[ub], contacts[vb]])], axis=1)
    fmax = force.max() if force.size and force.max() > 0 else 1.0
    fig = Figure(figsize=(7.0, 5.5), layout="constrained")
    ax = fig.add_subplot()
    norm = Normalize(0.0, fmax)
    lines = LineCollection(segs, linewidths=max_width * force / fmax, cmap="viridis",
                           norm=norm, capstyle="round")
    lines.set_array(force)
    ax.add_collection(lines)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xlabel(f"{plane[0]} (m)")
    ax.set_ylabel(f"{plane[1]} (m)")
    fig.colorbar(ScalarMappable(norm=norm, cmap="viridis"), ax=ax, label="normal force (N)")
    ax.set_title(title or f"force chains: {len(contacts)} contacts\nline width ∝ normal force", fontsize=10)
    return fig
