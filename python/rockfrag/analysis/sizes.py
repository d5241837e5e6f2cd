"""Fragment size distributions: mass-weighted cumulative passing, characteristic sizes d_x and
the uniformity coefficient Cu = d60 / d10 (spec §5).

Convention for a list of fragments (size s_i, mass m_i): the passing curve F(s) is the mass
fraction of fragments with size <= s. At each distinct fragment size it takes the value
F_i = Σ_{s_j <= s_i} m_j / Σ m_j; between two fragment sizes it is interpolated linearly in
log s; below the smallest fragment it is 0 (it rises to F_1 at s_1); above the largest it is
1. d_x is the generalised inverse of that curve: the smallest size with F >= x, found by the
same log interpolation (d_x = s_1 when x <= F_1). Sizes are volume-equivalent diameters
(docs/results.md, ``size``) unless the sweep says otherwise.
"""
from __future__ import annotations

import numpy as np


def fragment_arrays(sizes, masses) -> tuple[np.ndarray, np.ndarray]:
    """Validated flat float arrays (sizes > 0 m, masses >= 0 kg, not all zero) of a fragment list."""
    s = np.asarray(sizes, float).ravel()
    m = np.asarray(masses, float).ravel()
    if s.shape != m.shape or s.size == 0:
        raise ValueError(f"sizes and masses: need equal, non-empty lengths (got {s.size}, {m.size})")
    if np.any(~np.isfinite(s) | (s <= 0)):
        raise ValueError(f"sizes: must be finite and > 0 (got {s[~np.isfinite(s) | (s <= 0)][0]!r})")
    if np.any(~np.isfinite(m) | (m < 0)) or m.sum() <= 0:
        raise ValueError("masses: must be finite, >= 0 and not all zero")
    return s, m


def passing_curve(sizes, masses) -> tuple[np.ndarray, np.ndarray]:
    """Knots of the cumulative passing curve of a set of fragments.

    Parameters
    ----------
    sizes : array
        Fragment sizes (m), > 0.
    masses : array
        Fragment masses (kg), >= 0.

    Returns
    -------
    (size, passing) : ndarrays
        The distinct sizes in increasing order and the mass fraction passing each (the last
        is 1).
    """
    s, m = fragment_arrays(sizes, masses)
    unique, inverse = np.unique(s, return_inverse=True)
    mass = np.bincount(inverse, weights=m)
    return unique, np.cumsum(mass) / mass.sum()


def passing_at(size, knot_size, knot_passing):
    """Evaluate the passing curve given by its knots (:func:`passing_curve`) at ``size`` (m).

    0 below the first knot, linear in log size between knots, 1 above the last.
    """
    x = np.log(np.asarray(size, float))
    lx = np.log(knot_size)
    F = np.interp(x, lx, knot_passing, left=0.0, right=1.0)
    return np.where(x < lx[0], 0.0, F)


def characteristic_size(knot_size, knot_passing, fraction):
    """d_x: the size with a mass fraction ``fraction`` passing, by log interpolation.

    Parameters
    ----------
    knot_size : array
        Increasing sizes (m) of a passing curve (from :func:`passing_curve` or a size grid).
    knot_passing : array
        Non-decreasing passing fractions at those sizes.
    fraction : float or array
        x in (0, 1], e.g. 0.1 for d10.

    Returns
    -------
    float or ndarray: d_x (m); the first knot size when x <= its passing fraction; NaN when x
    exceeds the largest passing fraction of the curve.
    """
    s = np.asarray(knot_size, float)
    F = np.asarray(knot_passing, float)
    x0 = np.asarray(fraction, float)
    if np.any((x0 <= 0) | (x0 > 1)):
        raise ValueError(f"fraction = {x0!r}: must be in (0, 1]")
    x = np.atleast_1d(x0)
    j = np.searchsorted(F, x, side="left")  # first knot with F >= x, so F[j-1] < x <= F[j]
    out = np.full(x.shape, np.nan)
    out[j == 0] = s[0]
    mid = (j > 0) & (j < F.size)
    jm = j[mid]
    t = (x[mid] - F[jm - 1]) / (F[jm] - F[jm - 1])
    out[mid] = np.exp(np.log(s[jm - 1]) + t * np.log(s[jm] / s[jm - 1]))
    return float(out[0]) if x0.ndim == 0 else out


def grading_statistics(knot_size, knot_passing) -> dict:
    """d10, d50, d60 (m) and Cu = d60/d10 of a passing curve (see :func:`characteristic_size`)."""
    d10, d50, d60 = characteristic_size(knot_size, knot_passing, [0.1, 0.5, 0.6])
    return {"d10": float(d10), "d50": float(d50), "d60": float(d60), "cu": float(d60 / d10)}


def relative_size_grid(smallest: float = 1e-3, n: int = 241) -> np.ndarray:
    """Log-spaced sizes relative to the block size, from ``smallest`` to 1 (for averaging)."""
    if not 0 < smallest < 1 or n < 2:
        raise ValueError(f"smallest = {smallest!r}, n = {n!r}: need 0 < smallest < 1 and n >= 2")
    return np.geomspace(smallest, 1.0, n)


def mean_passing(grid, fragment_sets, block_sizes) -> np.ndarray:
    """Mean passing curve of several runs on a grid of relative sizes s/D.

    Each run's curve (:func:`passing_curve` of its fragments, sizes divided by its block size)
    is evaluated on ``grid`` and the curves are averaged with equal weight per run.

    Parameters
    ----------
    grid : array
        Relative sizes s/D (:func:`relative_size_grid`).
    fragment_sets : sequence of (sizes, masses)
        The fragments of each run (m, kg).
    block_sizes : sequence of float
        The block size D of each run (m).

    Returns
    -------
    ndarray of the mean passing fraction at each grid size (NaN if no runs).
    """
    curves = [passing_at(grid, *passing_curve(np.asarray(s) / D, m))
              for (s, m), D in zip(fragment_sets, block_sizes)]
    return np.mean(curves, axis=0) if curves else np.full(np.shape(grid), np.nan)
