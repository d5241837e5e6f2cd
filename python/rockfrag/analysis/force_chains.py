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


def sequence_snapshots(snapshots: list[tuple[int, pd.DataFrame]], t_imp: float | None,
                       count: int = 4) -> list[tuple[int, pd.DataFrame]]:
    """``count`` snapshots from first contact to quasi-static, as the study's Fig. 6 shows them:
    the first at or after ``t_imp``, the one of largest total normal force, the last, and the
    others evenly spaced in time between the peak and the last (fewer when fewer exist).
    Snapshots without a contact (the one at t = 0, written before the first step has computed
    any force) have nothing to draw and are passed over.

    Parameters
    ----------
    snapshots : list of (k, table)
        The run's snapshots (:func:`read_snapshot`), in time order.
    t_imp : float or None
        The block's first-contact time (None: from the first snapshot on).
    count : int
        How many to choose (at least 3).
    """
    if count < 3:
        raise ValueError(f"count = {count}: at least 3 (first contact, peak, last)")
    after = [(k, t) for k, t in snapshots if len(t) and (t_imp is None or t["time"].iloc[0] >= t_imp - 1e-12)]
    if len(after) <= count:
        return after
    times = np.array([t["time"].iloc[0] for _, t in after])
    peak = max(range(len(after)), key=lambda i: after[i][1]["normal_force"].sum())
    chosen = {0, peak, len(after) - 1}
    for target in np.linspace(times[peak], times[-1], count - len(chosen) + 2)[1:-1]:
        chosen.add(min((i for i in range(len(after)) if i not in chosen), key=lambda i: abs(times[i] - target)))
    return [after[i] for i in sorted(chosen)]


def force_chain_sequence_figure(snapshots: list[tuple[int, pd.DataFrame]], plane: str = "xz",
                                max_width: float = 4.0):
    """Panels of the contact network at several instants (:func:`sequence_snapshots`), one
    force scale for all: line width max_width · F_n / max F_n over every panel, so that the
    build-up and the relaxation of the chains compare.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    if not snapshots:
        raise ValueError("no snapshot to draw: the run recorded no contacts_<k>.parquet")
    fmax = max((float(t["normal_force"].max()) for _, t in snapshots if len(t)), default=0.0) or 1.0
    fig = Figure(figsize=(3.6 * len(snapshots) + 1.0, 4.2), layout="constrained")
    axes = fig.subplots(1, len(snapshots), sharex=True, sharey=True, squeeze=False)[0]
    norm = Normalize(0.0, fmax)
    for ax, (k, table) in zip(axes, snapshots):
        _draw_chains(ax, table, plane, max_width, fmax, norm)
        ax.set_title(f"t = {table['time'].iloc[0] * 1e3:.1f} ms, {len(table)} contacts", fontsize=9)
    fig.colorbar(ScalarMappable(norm=norm, cmap="viridis"), ax=list(axes), label="normal force (N)")
    return fig


def _draw_chains(ax, contacts: pd.DataFrame, plane: str, max_width: float, fmax: float, norm) -> None:
    """One snapshot's contacts as lines on ``ax``: width max_width · F_n / fmax, colour F_n."""
    from matplotlib.collections import LineCollection

    if len(plane) != 2 or any(a not in _AXES for a in plane) or plane[0] == plane[1]:
        raise ValueError(f"plane = {plane!r}: must be two different letters of x, y, z (e.g. 'xz')")
    (ua, ub), (va, vb) = _AXES[plane[0]], _AXES[plane[1]]
    force = contacts["normal_force"].to_numpy(float)
    segs = np.stack([np.column_stack([contacts[ua], contacts[va]]),
                     np.column_stack([contacts[ub], contacts[vb]])], axis=1)
    lines = LineCollection(segs, linewidths=max_width * force / fmax, cmap="viridis",
                           norm=norm, capstyle="round")
    lines.set_array(force)
    ax.add_collection(lines)
    ax.autoscale()
    ax.set_aspect("equal")
    ax.set_xlabel(f"{plane[0]} (m)")
    ax.set_ylabel(f"{plane[1]} (m)")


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
    from matplotlib.colors import Normalize
    from matplotlib.figure import Figure

    force = contacts["normal_force"].to_numpy(float)
    fmax = force.max() if force.size and force.max() > 0 else 1.0
    fig = Figure(figsize=(7.0, 5.5), layout="constrained")
    ax = fig.add_subplot()
    norm = Normalize(0.0, fmax)
    _draw_chains(ax, contacts, plane, max_width, fmax, norm)
    fig.colorbar(ScalarMappable(norm=norm, cmap="viridis"), ax=ax, label="normal force (N)")
    ax.set_title(title or f"force chains: {len(contacts)} contacts\nline width ∝ normal force", fontsize=10)
    return fig
