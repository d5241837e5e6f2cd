"""The engineer's wall chart: breakage probability against drop height for several block sizes."""
from __future__ import annotations

import numpy as np

from rockfrag.model import DEFAULT_K, bed_factor, height_for_probability, raw_probability


def probability_chart(bed_size: float, block_sizes, height_max: float = 25.0, k: float = DEFAULT_K,
                      n_points: int = 400):
    """P(h) of the engineering model for each block size D at one bed size d.

    Draws P = min(1, k·sqrt(2h/D)·[1 − exp(−D/d)]) for 0 <= h <= ``height_max``; where the
    formula reaches 1 (it is clipped above) a marker shows the height and the legend says it.

    Parameters
    ----------
    bed_size : float
        Bed particle size d in m, > 0.
    block_sizes : sequence of float
        Block sizes D in m, > 0 (one curve each).
    height_max : float
        Largest drop height on the chart, m, > 0.
    k : float
        Model slope (0.1 in the study; a fitted k from ``rockfrag analyze`` may replace it).
    n_points : int
        Points per curve.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    if not np.isfinite(height_max) or height_max <= 0:
        raise ValueError(f"height_max = {height_max:g} m: must be a finite number > 0")
    blocks = np.atleast_1d(np.asarray(block_sizes, dtype=float))
    if blocks.size == 0:
        raise ValueError("block_sizes: give at least one block size")
    bed_factor(blocks, bed_size)  # validates the sizes with the model's messages
    h = np.linspace(0.0, height_max, n_points)
    fig = Figure(figsize=(7.5, 5.0), layout="constrained")
    ax = fig.add_subplot()
    for D in np.sort(blocks):
        label = f"D = {D:g} m (D/d = {D / bed_size:.3g})"
        h_one = height_for_probability(1.0, D, bed_size, k)
        if h_one < height_max:
            label += f", P = 1 from h = {h_one:.3g} m"
        line, = ax.plot(h, np.minimum(raw_probability(h, D, bed_size, k), 1.0), lw=2, label=label)
        if h_one < height_max:
            ax.plot([h_one], [1.0], "o", color=line.get_color())
    ax.axhline(1.0, color="0.5", lw=0.8)
    ax.set_xlim(0, height_max)
    ax.set_ylim(0, 1.05)
    ax.set_xlabel("drop height h (m)")
    ax.set_ylabel("breakage probability P (–)")
    ax.set_title(f"P = {k:g}·√(2h/D)·[1 − exp(−D/d)],  bed size d = {bed_size:g} m")
    ax.grid(True, alpha=0.3)
    ax.legend(title="block size", loc="lower right")
    return fig
